//! The ray tree: its shape for known scenes, total internal reflection, and adaptive depth
//! control (Hall and Greenberg 1983) against the full-depth image.

mod common;

use common::{geometry, lambert, quad, rel_err};
use glam::{DVec3, Vec3};
use strahl_scene::{Camera, Light, Material, Mesh, ObjectDesc, Scene};
use strahl_trace::{RayKind, RayTree, Stop, Whitted};

/// The cube [−1, 1]³ with outward normals.
fn cube() -> Mesh {
    let faces = [
        (
            Vec3::new(-1.0, -1.0, 1.0),
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(0.0, 2.0, 0.0),
        ),
        (
            Vec3::new(-1.0, -1.0, -1.0),
            Vec3::new(0.0, 2.0, 0.0),
            Vec3::new(2.0, 0.0, 0.0),
        ),
        (
            Vec3::new(1.0, -1.0, -1.0),
            Vec3::new(0.0, 2.0, 0.0),
            Vec3::new(0.0, 0.0, 2.0),
        ),
        (
            Vec3::new(-1.0, -1.0, -1.0),
            Vec3::new(0.0, 0.0, 2.0),
            Vec3::new(0.0, 2.0, 0.0),
        ),
        (
            Vec3::new(-1.0, 1.0, -1.0),
            Vec3::new(0.0, 0.0, 2.0),
            Vec3::new(2.0, 0.0, 0.0),
        ),
        (
            Vec3::new(-1.0, -1.0, -1.0),
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(0.0, 0.0, 2.0),
        ),
    ];
    let mut mesh = Mesh::default();
    for (p, e0, e1) in faces {
        let q = quad(p, e0, e1);
        let base = mesh.positions.len() as u32;
        mesh.positions.extend(q.positions);
        mesh.indices
            .extend(q.indices.iter().map(|f| f.map(|i| i + base)));
    }
    assert!(
        (0..mesh.len()).all(|f| {
            let t = mesh.triangle(f);
            t.normal().unwrap().dot(t.centroid()) > 0.0
        }),
        "the cube's normals point outward"
    );
    mesh
}

/// Unpolarised Fresnel reflectance in f64, from glass (η) to air at incidence θ (radians).
fn fresnel_out(theta: f64, eta: f64) -> f64 {
    let (ci, st) = (theta.cos(), eta * theta.sin());
    let ct = (1.0 - st * st).sqrt();
    let rs = (eta * ci - ct) / (eta * ci + ct);
    let rp = (ci - eta * ct) / (ci + eta * ct);
    0.5 * (rs * rs + rp * rp)
}

/// A 1 × 1 camera at the centre of a glass cube (k_r = 0.1, k_t = 0.7, η = 1.5) whose only
/// ray meets the face z = 1 from inside at `theta` degrees.
fn inside_glass(theta: f32) -> Scene {
    let t = theta.to_radians();
    Scene::builder()
        .camera(Camera::new(
            Vec3::ZERO,
            Vec3::new(t.sin(), 0.0, t.cos()),
            Vec3::Y,
            30.0,
            1,
            1,
        ))
        .material(
            "glass",
            Material::default()
                .with_mirror(Vec3::splat(0.1))
                .with_transmission(Vec3::splat(0.7), 1.5),
        )
        .object(ObjectDesc::mesh("cube", cube(), "glass"))
        .build()
        .unwrap()
}

/// The first-level children of the eye ray, as (reflection, refraction) nodes.
fn children(tree: &RayTree) -> (Vec<usize>, Vec<usize>) {
    let kids: Vec<usize> = tree.children(0).collect();
    let of = |k: RayKind| {
        kids.iter()
            .copied()
            .filter(|&i| tree.nodes[i].kind == k)
            .collect()
    };
    (of(RayKind::Reflection), of(RayKind::Refraction))
}

#[test]
fn total_internal_reflection_beyond_the_critical_angle() {
    let critical = (1.0f64 / 1.5).asin().to_degrees(); // 41.81°
    let mut theta = 30.0f32;
    let (mut tir, mut refracted) = (0, 0);
    while theta < 44.5 {
        if (f64::from(theta) - critical).abs() > 0.05 {
            for fresnel in [false, true] {
                let w = Whitted {
                    max_depth: 1,
                    fresnel,
                    ..Whitted::default()
                };
                let scene = inside_glass(theta);
                let (tree, _) = w.ray_tree(&scene, &geometry(&scene), 0, 0);
                assert_eq!(tree.nodes[0].stop, Stop::Hit);
                assert_eq!(tree.nodes[0].object.as_deref(), Some("cube"));
                let (refl, refr) = children(&tree);
                assert_eq!(refl.len(), 1, "θ = {theta}°: one reflection child");
                let r = &tree.nodes[refl[0]];
                let t = f64::from(theta).to_radians();
                let mirror = DVec3::new(t.sin(), 0.0, -t.cos());
                assert!((r.direction.as_dvec3() - mirror).length() < 1e-6);
                if f64::from(theta) > critical {
                    // All of k_r + k_t goes to the reflection.
                    assert!(refr.is_empty(), "θ = {theta}° > θ_c: no refraction child");
                    assert!(rel_err(r.weight, DVec3::splat(0.8)) < 1e-6, "{}", r.weight);
                    tir += 1;
                } else {
                    assert_eq!(refr.len(), 1, "θ = {theta}° < θ_c: a refraction child");
                    let f = if fresnel { fresnel_out(t, 1.5) } else { 0.0 };
                    assert!(rel_err(r.weight, DVec3::splat(0.1 + f * 0.7)) < 1e-5);
                    let tr = &tree.nodes[refr[0]];
                    // Tolerance: f32 Fresnel near grazing refraction (cos θₜ → 0) loses digits.
                    assert!(
                        rel_err(tr.weight, DVec3::splat((1.0 - f) * 0.7)) < 1e-4,
                        "θ = {theta}°: {} vs {}",
                        tr.weight,
                        (1.0 - f) * 0.7
                    );
                    // Snell: sin θₜ = η sin θᵢ, leaving through z = 1.
                    let d = tr.direction.normalize().as_dvec3();
                    assert!((d.x - 1.5 * t.sin()).abs() < 1e-5 && d.z > 0.0);
                    refracted += 1;
                }
            }
        }
        theta += 0.25;
    }
    assert!(
        tir >= 8 && refracted >= 40,
        "{tir} TIR and {refracted} refraction cases"
    );
}

/// Eye → mirror (ρ = 0.1, k_r = 0.8) → diffuse wall (ρ = 0.5), one point light; optionally a
/// black card that shadows the mirror's hit point from the light.
fn mirror_wall(blocker: bool, camera: Camera) -> Scene {
    let mut b = Scene::builder()
        .camera(camera)
        .background(Vec3::new(0.1, 0.2, 0.3))
        .material(
            "mirror",
            Material::diffuse(Vec3::splat(0.1)).with_mirror(Vec3::splat(0.8)),
        )
        .material("wall", Material::diffuse(Vec3::splat(0.5)))
        .material("black", Material::default())
        .object(ObjectDesc::mesh(
            "mirror",
            quad(
                Vec3::new(-2.0, 0.0, 0.0),
                Vec3::new(0.0, 2.0, 0.0),
                Vec3::new(4.0, 0.0, 0.0),
            ),
            "mirror",
        ))
        .object(ObjectDesc::mesh(
            "wall",
            quad(
                Vec3::new(-3.0, -1.0, -10.0),
                Vec3::new(0.0, 4.0, 0.0),
                Vec3::new(0.0, 0.0, 11.0),
            ),
            "wall",
        ))
        .light(Light::point(Vec3::new(-1.0, 1.5, -3.0), Vec3::splat(10.0)));
    if blocker {
        b = b.object(ObjectDesc::mesh(
            "card",
            quad(
                Vec3::new(-1.2, 1.05, -1.5),
                Vec3::new(0.4, 0.0, 0.0),
                Vec3::new(0.0, 0.4, 0.0),
            ),
            "black",
        ));
    }
    b.build().unwrap()
}

fn eye() -> Camera {
    Camera::new(
        Vec3::new(0.0, 1.0, -4.0),
        Vec3::new(-1.0, 1.0, 0.0),
        Vec3::Y,
        30.0,
        1,
        1,
    )
}

#[test]
fn ray_tree_of_eye_mirror_wall_has_the_known_shape() {
    for blocker in [false, true] {
        let scene = mirror_wall(blocker, eye());
        let geo = geometry(&scene);
        let w = Whitted::default();
        let (tree, l) = w.ray_tree(&scene, &geo, 0, 0);
        let shape: Vec<_> = tree
            .nodes
            .iter()
            .map(|n| (n.kind, n.depth, n.parent, n.stop, n.object.as_deref()))
            .collect();
        let first_shadow = if blocker {
            Stop::Blocked
        } else {
            Stop::Visible
        };
        assert_eq!(
            shape,
            [
                (RayKind::Primary, 0, None, Stop::Hit, Some("mirror")),
                (RayKind::Shadow, 1, Some(0), first_shadow, None),
                (RayKind::Reflection, 1, Some(0), Stop::Hit, Some("wall")),
                (RayKind::Shadow, 2, Some(2), Stop::Visible, None),
            ],
            "blocker {blocker}"
        );
        let light = DVec3::new(-1.0, 1.5, -3.0);
        let n = &tree.nodes;
        // The hit points, in f64: the mirror at (−1, 1, 0); the reflection leaves it from
        // z = −δ, δ = 2 · 2⁻¹⁵ (the documented spawn offset: 2⁻¹⁵ of the largest coordinate,
        // 2 here), along (−1, 0, −4), so it meets the wall at (−3, 1, −8 − δ).
        let delta = 2.0 / 32768.0;
        let (pm, pw) = (
            DVec3::new(-1.0, 1.0, 0.0),
            DVec3::new(-3.0, 1.0, -8.0 - delta),
        );
        assert!((n[0].hit.unwrap().as_dvec3() - pm).length() < 1e-5);
        assert!((n[2].hit.unwrap().as_dvec3() - pw).length() < 1e-5);
        assert_eq!(n[1].hit.unwrap(), light.as_vec3());
        assert_eq!(n[2].weight, Vec3::splat(0.8));
        let at_mirror = lambert(DVec3::splat(0.1), DVec3::splat(10.0), light, pm, -DVec3::Z);
        let at_wall = lambert(DVec3::splat(0.5), DVec3::splat(10.0), light, pw, DVec3::X);
        if blocker {
            assert_eq!(n[1].radiance, Vec3::ZERO);
        } else {
            assert!(rel_err(n[1].radiance, at_mirror) < 1e-5);
        }
        assert!(rel_err(n[3].radiance, at_wall) < 1e-5);
        // Each node's radiance is its local term plus k times its children's; contributions are
        // weight × radiance.
        assert_eq!(n[2].radiance, n[3].radiance);
        assert_eq!(n[0].radiance, n[1].radiance + 0.8 * n[2].radiance);
        assert_eq!(n[2].contribution, 0.8 * n[2].radiance);
        assert_eq!(l, n[0].radiance);
        let expected = if blocker {
            0.8 * at_wall
        } else {
            at_mirror + 0.8 * at_wall
        };
        assert!(rel_err(l, expected) < 1e-5);
        // The render of the one pixel traces the same rays and says so.
        let r = w.render(&scene, &geo);
        assert_eq!(r.film.mean(0, 0), l);
        let (rays, stops) = (r.stats.rays, r.stats.stops);
        assert_eq!(
            (rays.primary, rays.shadow, rays.reflection, rays.refraction),
            (1, 2, 1, 0)
        );
        assert_eq!((stops.no_hit, stops.max_depth, stops.min_weight), (0, 0, 0));
    }

    // Max depth 0: the reflection is recorded but not traced.
    let scene = mirror_wall(false, eye());
    let geo = geometry(&scene);
    let w = Whitted {
        max_depth: 0,
        ..Whitted::default()
    };
    let (tree, l) = w.ray_tree(&scene, &geo, 0, 0);
    let shape: Vec<_> = tree.nodes.iter().map(|n| (n.kind, n.stop)).collect();
    assert_eq!(
        shape,
        [
            (RayKind::Primary, Stop::Hit),
            (RayKind::Shadow, Stop::Visible),
            (RayKind::Reflection, Stop::MaxDepth),
        ]
    );
    assert_eq!(l, tree.nodes[1].radiance);
    let s = w.render(&scene, &geo).stats;
    assert_eq!((s.rays.reflection, s.stops.max_depth), (0, 1));
}

#[test]
fn ray_into_the_void_is_one_no_hit_node() {
    let up = Camera::new(
        Vec3::new(0.0, 1.0, -4.0),
        Vec3::new(0.0, 10.0, -4.0),
        Vec3::Z,
        30.0,
        1,
        1,
    );
    let scene = mirror_wall(false, up);
    let geo = geometry(&scene);
    let (tree, l) = Whitted::default().ray_tree(&scene, &geo, 0, 0);
    assert_eq!(tree.nodes.len(), 1);
    let n = &tree.nodes[0];
    assert_eq!(
        (n.kind, n.stop, n.hit, n.object.as_deref()),
        (RayKind::Primary, Stop::NoHit, None, None)
    );
    assert_eq!(l, scene.background());
    assert_eq!(n.radiance, scene.background());
    let s = Whitted::default().render(&scene, &geo).stats;
    assert_eq!((s.rays.primary, s.stops.no_hit, s.total_rays()), (1, 1, 1));
}

/// A hall of two facing mirrors (ρ = 0.3, k_r = 0.6) over a floor (ρ = 0.4, k_r = 0.3) with a
/// glass ball (k_r = 0.05, k_t = 0.9, η = 1.5, Fresnel), lit by one point light of I = 20 at
/// distance ≥ 2 from every diffuse surface.
fn hall(size: u32) -> Scene {
    Scene::builder()
        .camera(Camera::new(
            Vec3::new(0.3, 1.6, -1.9),
            Vec3::new(0.0, 0.8, 2.0),
            Vec3::Y,
            60.0,
            size,
            size,
        ))
        .material(
            "mirror",
            Material::diffuse(Vec3::splat(0.3)).with_mirror(Vec3::splat(0.6)),
        )
        .material(
            "floor",
            Material::diffuse(Vec3::splat(0.4)).with_mirror(Vec3::splat(0.3)),
        )
        .material(
            "glass",
            Material::default()
                .with_mirror(Vec3::splat(0.05))
                .with_transmission(Vec3::splat(0.9), 1.5),
        )
        .object(ObjectDesc::mesh(
            "front",
            quad(
                Vec3::new(-3.0, 0.0, 2.0),
                Vec3::new(0.0, 3.0, 0.0),
                Vec3::new(6.0, 0.0, 0.0),
            ),
            "mirror",
        ))
        .object(ObjectDesc::mesh(
            "back",
            quad(
                Vec3::new(-3.0, 0.0, -2.0),
                Vec3::new(6.0, 0.0, 0.0),
                Vec3::new(0.0, 3.0, 0.0),
            ),
            "mirror",
        ))
        .object(ObjectDesc::mesh(
            "floor",
            quad(
                Vec3::new(-3.0, 0.0, -2.0),
                Vec3::new(0.0, 0.0, 4.0),
                Vec3::new(6.0, 0.0, 0.0),
            ),
            "floor",
        ))
        .object(ObjectDesc::sphere(
            "ball",
            Vec3::new(0.0, 0.8, 0.3),
            0.7,
            "glass",
        ))
        .light(Light::point(Vec3::new(0.0, 3.0, 0.0), Vec3::splat(20.0)))
        .build()
        .unwrap()
}

#[test]
fn adaptive_depth_control_skips_only_light_rays_and_stays_within_its_bound() {
    const SIZE: u32 = 24;
    const MIN_WEIGHT: f32 = 0.05;
    let scene = hall(SIZE);
    let geo = geometry(&scene);
    let full = Whitted {
        max_depth: 10,
        min_weight: 0.0,
        fresnel: true,
        ..Whitted::default()
    };
    let adc = Whitted {
        min_weight: MIN_WEIGHT,
        ..full
    };
    let (rf, ra) = (full.render(&scene, &geo), adc.render(&scene, &geo));

    // The largest radiance any ray can return, from the scene: the local term is at most
    // A = max ρ/π · I / d² over the diffuse surfaces (mirrors: 0.3·20/(4π) = 0.477 at d = 2;
    // floor: 0.4·20/(9π) = 0.283 at d = 3; the ball has no local term), and each hit passes on
    // at most K = max(k_r + k_t) = 0.95 of its children (the Fresnel split and total internal
    // reflection keep k_r + k_t), so L ≤ A (1 + K + K² + …) = A / (1 − K).
    let a =
        (0.3 * 20.0 / (4.0 * std::f64::consts::PI)).max(0.4 * 20.0 / (9.0 * std::f64::consts::PI));
    let l_bound = a / (1.0 - 0.95);

    let mut measured_max = 0.0f32;
    let mut trees = Vec::new();
    for y in 0..SIZE {
        for x in 0..SIZE {
            let (tf, lf) = full.ray_tree(&scene, &geo, x, y);
            let (ta, la) = adc.ray_tree(&scene, &geo, x, y);
            // spp 1 on the grid is the pixel centre: the trees are the render's rays.
            assert_eq!(lf, rf.film.mean(x, y));
            assert_eq!(la, ra.film.mean(x, y));
            measured_max = tf
                .nodes
                .iter()
                .map(|n| n.radiance.max_element())
                .fold(measured_max, f32::max);
            trees.push((x, y, ta));
        }
    }
    assert!(
        f64::from(measured_max) <= l_bound,
        "{measured_max} > {l_bound}"
    );

    let (mut stopped, mut traced_secondary, mut differs, mut worst_ratio) = (0u64, 0u64, 0, 0.0f64);
    for (x, y, tree) in &trees {
        let mut omitted = 0.0f64;
        for n in &tree.nodes {
            let wmax = n.weight.max_element();
            match (n.kind, n.stop) {
                (RayKind::Reflection | RayKind::Refraction, Stop::MinWeight) => {
                    assert!(wmax < MIN_WEIGHT, "stopped at weight {wmax}");
                    omitted += f64::from(wmax);
                    stopped += 1;
                }
                (RayKind::Reflection | RayKind::Refraction, Stop::MaxDepth) => {}
                (RayKind::Reflection | RayKind::Refraction, _) => {
                    assert!(wmax >= MIN_WEIGHT, "traced at weight {wmax}");
                    traced_secondary += 1;
                }
                (RayKind::Shadow, _) => assert!(wmax >= MIN_WEIGHT),
                (RayKind::Primary, _) => assert_eq!(n.weight, Vec3::ONE),
            }
        }
        // The full image adds, for each stopped ray, its weight times what it would have
        // returned: at most Σ wᵢ · L_max. Rounding: the sums associate differently (10⁻⁶).
        let (lf, la) = (rf.film.mean(*x, *y), ra.film.mean(*x, *y));
        let diff = f64::from((lf - la).abs().max_element());
        let slack = 1e-6 * f64::from(lf.max_element());
        assert!(
            diff <= omitted * l_bound + slack,
            "({x}, {y}): {diff} > {omitted} · {l_bound}"
        );
        assert!(
            diff <= omitted * f64::from(measured_max) + slack,
            "({x}, {y}): {diff} > {omitted} · {measured_max}"
        );
        if diff > 0.0 {
            differs += 1;
            worst_ratio = worst_ratio.max(diff / (omitted * f64::from(measured_max)));
        }
    }
    let (sf, sa) = (rf.stats, ra.stats);
    assert_eq!(stopped, sa.stops.min_weight);
    assert_eq!(traced_secondary, sa.rays.reflection + sa.rays.refraction);
    assert_eq!(sf.stops.min_weight, 0);
    assert!(sa.stops.min_weight > 0 && sa.total_rays() < sf.total_rays());
    assert!(differs > 0, "the bound is not vacuous: some pixels change");
    eprintln!(
        "adaptive depth control (w = {MIN_WEIGHT}): {} of {} rays ({:.1} %), {} min-weight stops, \
         {differs} pixels differ, max |Δ| / (Σw · L_max measured {measured_max}) = {worst_ratio:.3}, \
         analytic L_max {l_bound:.2}",
        sa.total_rays(),
        sf.total_rays(),
        100.0 * sa.total_rays() as f64 / sf.total_rays() as f64,
        sa.stops.min_weight
    );
}
