//! Tests of the composed pipeline against closed forms and independent computations.

use super::*;
use crate::shade::local_model;
use glam::{Affine3A, Vec2};
use std::f32::consts::PI;
use strahl_scene::{Camera, Light, Material, Mesh, ObjectDesc, SceneBuilder};

fn quad(z: f32, half: f32) -> Mesh {
    Mesh::new(
        vec![
            Vec3::new(-half, -half, z),
            Vec3::new(half, -half, z),
            Vec3::new(half, half, z),
            Vec3::new(-half, half, z),
        ],
        vec![[0, 1, 2], [0, 2, 3]],
    )
}

fn camera() -> Camera {
    Camera::new(Vec3::new(0.2, -0.1, 3.0), Vec3::ZERO, Vec3::Y, 50.0, 40, 30)
}

fn base() -> SceneBuilder {
    Scene::builder()
        .camera(camera())
        .material("m", Material::diffuse(Vec3::new(0.5, 0.3, 0.7)))
        .background(Vec3::new(0.01, 0.02, 0.03))
}

/// The exact hit of the pixel-centre ray with the plane z = `z`.
fn hit_plane(cam: &Camera, x: u32, y: u32, z: f32) -> Vec3 {
    let ray = cam.ray(Vec2::new(x as f32 + 0.5, y as f32 + 0.5), Vec2::ZERO, 0.0);
    ray.origin + ray.direction * ((z - ray.origin.z) / ray.direction.z)
}

/// The local model written out independently for the plane's normal +z.
fn closed_form(
    m: &Material,
    ambient: Vec3,
    light: Vec3,
    intensity: Vec3,
    p: Vec3,
    eye: Vec3,
) -> Vec3 {
    let n = Vec3::Z;
    let to = light - p;
    let r2 = to.length_squared();
    let l = to / r2.sqrt();
    let v = (eye - p).normalize();
    let cos_a = (2.0 * n.dot(l) * n - l).dot(v).max(0.0);
    let spec = m.specular * (m.shininess + 2.0) / (2.0 * PI) * cos_a.powf(m.shininess);
    ambient * m.diffuse + (m.diffuse / PI + spec) * intensity * n.dot(l) / r2
}

/// Phong shading equals the local model at the exact surface point of every pixel centre,
/// and covers exactly the pixels whose ray hits the quad (up to pixels at its rim).
#[test]
fn phong_matches_closed_form() {
    let m = Material::diffuse(Vec3::new(0.5, 0.3, 0.7)).with_specular(Vec3::splat(0.3), 20.0);
    let (light, intensity, ambient) = (
        Vec3::new(0.3, 0.2, 1.0),
        Vec3::splat(2.0),
        Vec3::splat(0.05),
    );
    let scene = Scene::builder()
        .camera(camera())
        .material("m", m)
        .object(ObjectDesc::mesh("q", quad(0.0, 1.0), "m"))
        .light(Light::point(light, intensity))
        .ambient(ambient)
        .build()
        .expect("valid scene");
    let pipeline = Pipeline {
        shading: Shading::Phong,
        ..Pipeline::default()
    };
    let out = pipeline.render(&scene).expect("renders");
    let cam = camera();
    let (mut covered, mut rim, mut max_rel) = (0, 0, 0.0_f32);
    for y in 0..30 {
        for x in 0..40 {
            let p = hit_plane(&cam, x, y, 0.0);
            let inside = p.x.abs() < 1.0 && p.y.abs() < 1.0;
            let drawn = out.items.get(x, y) != ItemBuffer::NONE;
            if inside != drawn {
                // Allowed only within the vertex snapping (1/512 pixel ≈ 2·10⁻⁴ here) of the rim.
                assert!((p.x.abs() - 1.0).abs().min((p.y.abs() - 1.0).abs()) < 1e-3);
                rim += 1;
                continue;
            }
            if !drawn {
                assert_eq!(out.image.get(x, y), scene.background());
                continue;
            }
            covered += 1;
            let want = closed_form(&m, ambient, light, intensity, p, cam.position);
            let got = out.image.get(x, y);
            max_rel = max_rel.max(((got - want).abs() / want).max_element());
        }
    }
    assert!(
        covered > 300 && rim <= 2,
        "{covered} covered, {rim} at the rim"
    );
    // The interpolated position is off by ≲ 5·10⁻⁴ of the distance (see the raster tests);
    // the radiance's relative gradient here is ≲ 2/r + n·|∂α/∂p| ≈ 20, so ≲ 3·10⁻²
    // (measured: 1.1·10⁻³).
    assert!(max_rel < 3e-2, "max relative error {max_rel}");
}

/// With ambient light only, every mode yields exactly `L_a ⊙ ρ` on the surface.
#[test]
fn ambient_only_is_constant_in_every_mode() {
    let scene = base()
        .object(ObjectDesc::mesh("q", quad(0.0, 1.0), "m"))
        .ambient(Vec3::splat(0.4))
        .build()
        .expect("valid scene");
    let want = Vec3::splat(0.4) * Vec3::new(0.5, 0.3, 0.7);
    for shading in [Shading::Flat, Shading::Gouraud, Shading::Phong] {
        let out = Pipeline {
            shading,
            ..Pipeline::default()
        }
        .render(&scene)
        .expect("renders");
        for (i, &id) in out.items.ids().iter().enumerate() {
            let c = out.image.pixels()[i];
            if id == ItemBuffer::NONE {
                assert_eq!(c, scene.background());
            } else {
                assert!((c - want).abs().max_element() < 1e-6, "{c} vs {want}");
            }
        }
    }
}

/// Flat shading is constant per face and equals the local model at the face's centroid;
/// Gouraud stays within the range of its vertices' colours (the local model at the vertices)
/// and differs from Phong where a close light's highlight falls inside a face.
#[test]
fn flat_and_gouraud_against_local_model() {
    let light = Light::point(Vec3::new(0.1, 0.1, 0.4), Vec3::splat(1.0));
    let scene = base()
        .object(ObjectDesc::mesh("q", quad(0.0, 1.0), "m"))
        .light(light)
        .build()
        .expect("valid scene");
    let mesh = quad(0.0, 1.0);
    let m = scene.material(0);
    let lights = scene.point_sources();
    let eye = camera().position;
    let render = |shading| {
        Pipeline {
            shading,
            ..Pipeline::default()
        }
        .render(&scene)
        .expect("renders")
    };
    let (flat, gouraud, phong) = (
        render(Shading::Flat),
        render(Shading::Gouraud),
        render(Shading::Phong),
    );
    let mut most = 0.0_f32;
    for (i, &id) in flat.items.ids().iter().enumerate() {
        if id == ItemBuffer::NONE {
            continue;
        }
        let face = mesh.indices[id as usize].map(|k| mesh.positions[k as usize]);
        let centroid = (face[0] + face[1] + face[2]) / 3.0;
        let want = local_model(&lights, scene.ambient(), m, centroid, Vec3::Z, eye);
        assert!((flat.image.pixels()[i] - want).abs().max_element() < 1e-6);
        let at = face.map(|p| local_model(&lights, scene.ambient(), m, p, Vec3::Z, eye));
        let (lo, hi) = (at[0].min(at[1]).min(at[2]), at[0].max(at[1]).max(at[2]));
        let g = gouraud.image.pixels()[i];
        assert!(
            g.cmpge(lo - 1e-6).all() && g.cmple(hi + 1e-6).all(),
            "{g} outside {lo}..{hi}"
        );
        most = most.max((phong.image.pixels()[i] - g).max_element());
    }
    assert!(most > 0.1, "Gouraud and Phong differ by only {most}");
}

/// Baked colours that are an affine function of position, interpolated perspective-correctly,
/// equal that function at the exact surface point of each pixel centre; mismatched counts are
/// an error naming the object.
#[test]
fn baked_colours_interpolate_exactly() {
    let scene = base()
        .object(ObjectDesc::mesh("q", quad(0.0, 1.0), "m"))
        .build()
        .expect("valid");
    let colour = |p: Vec3| Vec3::new(0.5 + 0.5 * p.x, 0.5 - 0.25 * p.y, 0.2 + 0.1 * p.x);
    let colours = vec![
        quad(0.0, 1.0)
            .positions
            .iter()
            .map(|&p| colour(p))
            .collect(),
    ];
    let out = Pipeline {
        shading: Shading::Baked(colours),
        ..Pipeline::default()
    }
    .render(&scene)
    .expect("renders");
    let cam = camera();
    for y in 0..30 {
        for x in 0..40 {
            if out.items.get(x, y) != ItemBuffer::NONE {
                let want = colour(hit_plane(&cam, x, y, 0.0));
                // Position error ≲ 5·10⁻⁴ · 3.2 (distance), times the gradient ½.
                assert!((out.image.get(x, y) - want).abs().max_element() < 1e-3);
            }
        }
    }
    let none = Pipeline {
        shading: Shading::Baked(Vec::new()),
        ..Pipeline::default()
    };
    assert_eq!(
        none.render(&scene),
        Err(PipelineError::BakedColours {
            object: "<objects>".into(),
            expected: 1,
            got: 0
        })
    );
    let bad = Pipeline {
        shading: Shading::Baked(vec![vec![Vec3::ONE; 3]]),
        ..Pipeline::default()
    };
    assert_eq!(
        bad.render(&scene),
        Err(PipelineError::BakedColours {
            object: "q".into(),
            expected: 4,
            got: 3
        })
    );
}

/// The nearer of two overlapping quads is visible in either definition order; every fragment
/// is either shaded or fails the depth test; the item buffer holds the near quad's face ids.
#[test]
fn occlusion_and_item_ids() {
    for near_first in [false, true] {
        let (near, far) = (
            ObjectDesc::mesh("near", quad(0.5, 0.4), "m"),
            ObjectDesc::mesh("far", quad(0.0, 1.0), "m"),
        );
        let b = base().ambient(Vec3::splat(0.5));
        let b = if near_first {
            b.object(near).object(far)
        } else {
            b.object(far).object(near)
        };
        let scene = b.build().expect("valid");
        let out = Pipeline::default().render(&scene).expect("renders");
        let s = out.stats;
        assert_eq!(s.fragments, s.fragments_shaded + s.depth_failures);
        assert_eq!(s.depth_failures > 0, near_first);
        let near_ids = if near_first { [0, 1] } else { [2, 3] };
        let cam = camera();
        for y in 0..30 {
            for x in 0..40 {
                let p = hit_plane(&cam, x, y, 0.5);
                if p.x.abs() < 0.39 && p.y.abs() < 0.39 {
                    assert!(near_ids.contains(&out.items.get(x, y)));
                }
            }
        }
    }
}

/// Trivial reject of an object behind the eye, trivial accept of one well inside, clipping of
/// a floor that crosses the near plane and the sides.
#[test]
fn stage_stats() {
    let scene = base()
        .object(ObjectDesc::mesh("behind", quad(5.0, 1.0), "m"))
        .object(ObjectDesc::mesh("small", quad(0.0, 0.2), "m"))
        .object(
            ObjectDesc::mesh("floor", quad(0.0, 50.0), "m")
                .transformed(Affine3A::from_rotation_x(-PI / 2.0))
                .transformed(Affine3A::from_translation(Vec3::new(0.0, -0.5, 0.0))),
        )
        .ambient(Vec3::splat(0.5))
        .build()
        .expect("valid");
    let s = Pipeline::default().render(&scene).expect("renders").stats;
    assert_eq!(s.objects_rejected, 1);
    assert_eq!(s.objects_accepted, 1);
    assert_eq!(s.triangles, 4);
    assert!(s.triangles_clipped >= 1 && s.triangles_created >= s.triangles_clipped);
    assert_eq!(s.triangles_culled, 0);
}

/// Culling back faces of a closed sphere removes more than half its triangles and changes no
/// pixel;
/// a quad seen from behind disappears when culled.
#[test]
fn back_face_culling() {
    let scene = base()
        .object(ObjectDesc::sphere("ball", Vec3::ZERO, 0.8, "m"))
        .light(Light::point(Vec3::new(1.0, 2.0, 3.0), Vec3::splat(5.0)))
        .build()
        .expect("valid");
    let all = Pipeline {
        shading: Shading::Phong,
        ..Pipeline::default()
    };
    let culled = Pipeline {
        cull_back_faces: true,
        ..all.clone()
    };
    let (a, b) = (
        all.render(&scene).expect("renders"),
        culled.render(&scene).expect("renders"),
    );
    assert_eq!(a.image, b.image);
    assert_eq!(a.items, b.items);
    let frac = b.stats.triangles_culled as f32 / b.stats.triangles as f32;
    // From distance d a sphere of radius r shows the cap of area fraction (1 − r/d)/2 < ½:
    // more than half is culled, and not all.
    assert!(frac > 0.5 && frac < 1.0, "culled fraction {frac}");
    assert_eq!(
        b.stats.depth_failures, 0,
        "a convex solid's front faces never overlap"
    );
    let flipped = Mesh {
        indices: vec![[0, 2, 1], [0, 3, 2]],
        ..quad(0.0, 1.0)
    };
    let scene = base()
        .object(ObjectDesc::mesh("q", flipped, "m"))
        .build()
        .expect("valid");
    let out = culled.render(&scene).expect("renders");
    assert_eq!(out.stats.triangles_culled, 2);
    assert!(out.items.ids().iter().all(|&i| i == ItemBuffer::NONE));
}

/// The tessellated sphere is inscribed in the exact one: every covered pixel's ray hits the
/// sphere (closest approach to the centre ≤ r), and every ray that hits it but is not covered
/// passes within the shell between the inradius bound r·cos(π/rings) and r.
#[test]
fn sphere_coverage_matches_exact_silhouette() {
    let (c, r) = (Vec3::new(0.1, 0.0, 0.0), 0.9);
    let scene = base()
        .object(ObjectDesc::sphere("ball", c, r, "m"))
        .build()
        .expect("valid");
    let pipeline = Pipeline {
        sphere_rings: 16,
        ..Pipeline::default()
    };
    let out = pipeline.render(&scene).expect("renders");
    let cam = camera();
    let inner = r * (PI / 16.0).cos();
    let mut hits = 0;
    for y in 0..30 {
        for x in 0..40 {
            let ray = cam.ray(Vec2::new(x as f32 + 0.5, y as f32 + 0.5), Vec2::ZERO, 0.0);
            let to = c - ray.origin;
            let closest = (to - ray.direction * to.dot(ray.direction)).length();
            let covered = out.items.get(x, y) == 0;
            if covered {
                hits += 1;
                // Snapping (≲ 1/512 pixel ≈ 3·10⁻⁵ rad · 3.4) may push the rim out slightly.
                assert!(closest <= r + 1e-3, "({x}, {y}) covered at {closest}");
            } else if closest < r {
                assert!(closest >= inner - 1e-3, "({x}, {y}) missed at {closest}");
            }
        }
    }
    assert!(hits > 200, "{hits}");
}
