//! Scene validation: every kind of bad input gives a typed error naming what is wrong, and
//! zero-area triangles are dropped and counted.

use glam::{Affine3A, Quat, Vec3};
use strahl_scene::{
    Camera, Light, Material, Mesh, ObjectDesc, Scene, SceneBuilder, SceneError, Shape,
};

fn base() -> SceneBuilder {
    Scene::builder()
        .camera(Camera::new(
            Vec3::new(0.0, 0.0, -5.0),
            Vec3::ZERO,
            Vec3::Y,
            40.0,
            32,
            32,
        ))
        .material("grey", Material::diffuse(Vec3::splat(0.5)))
}

fn quad() -> Mesh {
    Mesh::new(
        vec![Vec3::ZERO, Vec3::X, Vec3::ONE.with_z(0.0), Vec3::Y],
        vec![[0, 1, 2], [0, 2, 3]],
    )
}

#[test]
fn a_valid_scene_builds() {
    let s = base()
        .object(ObjectDesc::mesh("quad", quad(), "grey"))
        .build()
        .unwrap();
    assert_eq!((s.primitive_count(), s.dropped_triangles()), (2, 0));
}

#[test]
fn bad_materials_are_rejected() {
    let m = Material::default();
    let cases = [
        (
            Material {
                diffuse: Vec3::new(1.0, 0.5, 0.5),
                ..m
            },
            "diffuse",
        ),
        (
            Material {
                diffuse: Vec3::new(0.5, 1.2, 0.5),
                ..m
            },
            "diffuse",
        ),
        (
            Material {
                diffuse: Vec3::new(-0.1, 0.5, 0.5),
                ..m
            },
            "diffuse",
        ),
        (
            Material {
                specular: Vec3::splat(1.01),
                ..m
            },
            "specular",
        ),
        (
            Material {
                mirror: Vec3::splat(f32::NAN),
                ..m
            },
            "mirror",
        ),
        (
            Material {
                transmission: Vec3::splat(2.0),
                ..m
            },
            "transmission",
        ),
        (
            Material {
                emission: Vec3::new(1.0, -1.0, 1.0),
                ..m
            },
            "emission",
        ),
        (
            Material {
                emission: Vec3::splat(f32::INFINITY),
                ..m
            },
            "emission",
        ),
        (Material { ior: 0.0, ..m }, "ior"),
        (
            Material {
                shininess: -1.0,
                ..m
            },
            "shininess",
        ),
        (
            Material {
                gloss: f32::NAN,
                ..m
            },
            "gloss",
        ),
    ];
    for (bad, field) in cases {
        let err = base()
            .material("bad", bad)
            .object(ObjectDesc::mesh("q", quad(), "bad"))
            .build()
            .unwrap_err();
        let text = err.to_string();
        assert!(text.contains("`bad`") && text.contains(field), "{text}");
    }
    // Just below 1 is a valid diffuse reflectance.
    assert!(Material::diffuse(Vec3::splat(0.999)).validate("x").is_ok());
}

#[test]
fn bad_objects_are_rejected() {
    let q = || ObjectDesc::mesh("q", quad(), "grey");
    let err = |b: SceneBuilder| b.build().unwrap_err();
    assert!(matches!(
        err(base().object(q()).object(q())),
        SceneError::DuplicateName { kind: "object", .. }
    ));
    assert!(matches!(
        err(base().material("grey", Material::default()).object(q())),
        SceneError::DuplicateName {
            kind: "material",
            ..
        }
    ));
    assert!(matches!(
        err(base().object(ObjectDesc::mesh("q", quad(), "nope"))),
        SceneError::UnknownMaterial { .. }
    ));
    let bad_index = Mesh::new(vec![Vec3::ZERO, Vec3::X, Vec3::Y], vec![[0, 1, 3]]);
    assert!(matches!(
        err(base().object(ObjectDesc::mesh("q", bad_index, "grey"))),
        SceneError::BadIndex {
            face: 0,
            index: 3,
            ..
        }
    ));
    let nan = Mesh::new(
        vec![Vec3::ZERO, Vec3::X, Vec3::splat(f32::NAN)],
        vec![[0, 1, 2]],
    );
    assert!(
        err(base().object(ObjectDesc::mesh("q", nan, "grey")))
            .to_string()
            .contains("vertex 2")
    );
    for r in [0.0, -1.0, f32::NAN] {
        assert!(
            err(base().object(ObjectDesc::sphere("s", Vec3::ZERO, r, "grey")))
                .to_string()
                .contains("radius")
        );
    }
    let squash = Affine3A::from_scale(Vec3::new(1.0, 2.0, 1.0));
    assert!(matches!(
        err(base().object(ObjectDesc::sphere("s", Vec3::ZERO, 1.0, "grey").transformed(squash))),
        SceneError::BadTransform { .. }
    ));
    assert!(matches!(
        err(base().object(q().transformed(Affine3A::from_scale(Vec3::ZERO)))),
        SceneError::BadTransform { .. }
    ));
    assert!(
        err(base().object(q().moving(Vec3::splat(f32::NAN))))
            .to_string()
            .contains("motion")
    );
    assert!(matches!(err(base()), SceneError::Empty));
    assert!(matches!(
        err(Scene::builder()
            .material("grey", Material::default())
            .object(q())),
        SceneError::Camera(_)
    ));
    let light = Light::point(Vec3::ZERO, Vec3::new(1.0, -1.0, 0.0));
    assert!(
        err(base().object(q()).light(light))
            .to_string()
            .contains("light 0")
    );
    assert!(
        err(base().object(q()).background(Vec3::splat(f32::NAN)))
            .to_string()
            .contains("background")
    );
}

#[test]
fn zero_area_triangles_are_dropped_and_counted() {
    let mesh = Mesh::new(
        vec![Vec3::ZERO, Vec3::X, Vec3::Y, 2.0 * Vec3::X],
        vec![[0, 1, 2], [0, 1, 3], [2, 2, 2]],
    );
    let s = base()
        .object(ObjectDesc::mesh("m", mesh, "grey"))
        .build()
        .unwrap();
    assert_eq!((s.primitive_count(), s.dropped_triangles()), (1, 2));
    // A scene of nothing but degenerate triangles has nothing to render.
    let flat = Mesh::new(vec![Vec3::ZERO, Vec3::X, 2.0 * Vec3::X], vec![[0, 1, 2]]);
    assert!(matches!(
        base().object(ObjectDesc::mesh("m", flat, "grey")).build(),
        Err(SceneError::Empty)
    ));
}

#[test]
fn transforms_place_objects_and_keep_their_facing() {
    let t = Affine3A::from_scale_rotation_translation(
        Vec3::splat(2.0),
        Quat::from_rotation_y(0.5),
        Vec3::new(1.0, 2.0, 3.0),
    );
    let s = base()
        .object(ObjectDesc::mesh("q", quad(), "grey").transformed(t))
        .object(
            ObjectDesc::mesh("mirrored", quad(), "grey")
                .transformed(Affine3A::from_scale(Vec3::new(-1.0, 1.0, 1.0))),
        )
        .object(ObjectDesc::sphere("s", Vec3::X, 0.5, "grey").transformed(t))
        .build()
        .unwrap();
    let Shape::Mesh(m) = &s.objects()[0].shape else {
        unreachable!()
    };
    assert!((m.positions[1] - t.transform_point3(Vec3::X)).length() < 1e-6);
    // A mirror image keeps facing +z: the winding is reversed with the handedness.
    let Shape::Mesh(mirrored) = &s.objects()[1].shape else {
        unreachable!()
    };
    assert!(mirrored.triangle(0).normal().unwrap().z > 0.999);
    let Shape::Sphere(sphere) = &s.objects()[2].shape else {
        unreachable!()
    };
    assert!(
        (sphere.center - t.transform_point3(Vec3::X)).length() < 1e-6
            && (sphere.radius - 1.0).abs() < 1e-6
    );
}

#[test]
fn features_report_what_the_scene_needs() {
    let glass = Material::default().with_transmission(Vec3::ONE, 1.5);
    let glossy = Material::default()
        .with_mirror(Vec3::splat(0.8))
        .with_gloss(100.0);
    let q = |name: &str, m: &str| ObjectDesc::mesh(name, quad(), m);
    let plain = base().object(q("a", "grey")).build().unwrap().features();
    assert_eq!(plain, Default::default());
    let all = base()
        .camera(
            Camera::new(Vec3::new(0.0, 0.0, -5.0), Vec3::ZERO, Vec3::Y, 40.0, 32, 32)
                .with_thin_lens(0.1, 5.0),
        )
        .material("glass", glass)
        .material("glossy", glossy)
        .material("lamp", Material::emissive(Vec3::ONE))
        .object(q("a", "glass"))
        .object(q("b", "glossy"))
        .object(q("c", "lamp").moving(Vec3::X))
        .build()
        .unwrap()
        .features();
    assert!(all.transparency && all.gloss && all.area_lights && all.aperture && all.motion);
    // An unused glossy material needs nothing.
    assert!(
        !base()
            .material("glossy", glossy)
            .object(q("a", "grey"))
            .build()
            .unwrap()
            .features()
            .gloss
    );
}

/// The normalised Phong lobe reflects at most kₛ: its directional albedo
/// ∫ f_s cos θ_o dω_o, by a midpoint rule over the hemisphere, equals kₛ at normal incidence
/// (closed form kₛ · (n + 2)/(2π) · 2π/(n + 2)) and is below it at oblique incidence, where
/// the horizon clips the lobe.
#[test]
fn phong_lobe_albedo_never_exceeds_ks() {
    let m = Material::default().with_specular(Vec3::splat(0.6), 0.0);
    for n in [0.0f32, 1.0, 10.0, 100.0] {
        let m = Material { shininess: n, ..m };
        for incidence in [0.0f64, 0.5, 1.0, 1.4] {
            let mirror = glam::DVec3::new(incidence.sin(), 0.0, incidence.cos());
            let (nt, np) = (2000, 400);
            let mut albedo = 0.0;
            for i in 0..nt {
                let theta = (i as f64 + 0.5) / nt as f64 * std::f64::consts::FRAC_PI_2;
                for j in 0..np {
                    let phi = (j as f64 + 0.5) / np as f64 * std::f64::consts::TAU;
                    let w = glam::DVec3::new(
                        theta.sin() * phi.cos(),
                        theta.sin() * phi.sin(),
                        theta.cos(),
                    );
                    let f = f64::from(m.phong_brdf(w.dot(mirror) as f32).x);
                    albedo += f * theta.cos() * theta.sin();
                }
            }
            albedo *= std::f64::consts::FRAC_PI_2 / nt as f64 * std::f64::consts::TAU / np as f64;
            // The midpoint rule's error for the sharpest lobe (n = 100) is below 1e-3 here.
            if incidence == 0.0 {
                assert!((albedo - 0.6).abs() < 2e-3, "n {n}: albedo {albedo}");
            }
            assert!(
                albedo <= 0.6 + 2e-3,
                "n {n}, incidence {incidence}: albedo {albedo}"
            );
        }
    }
}
