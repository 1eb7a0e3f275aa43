//! The emitter table, the light tree and the direct-light estimator against ground truth:
//! the density a sample reports against the one [`Emitter::pdf`] recomputes (what multiple
//! importance sampling relies on), the tree's probabilities against each other and against
//! sampled frequencies, and the estimator against Lambert's formula (f64) in the numerically
//! hard places: on the light's plane, at its edge, 10⁻⁶ of its size away, for lights 10⁻³
//! and 10⁴ large. All random numbers come from fixed PCG32 streams.

use std::f64::consts::PI;

use glam::{DVec3, Vec2, Vec3};
use strahl_geometry::{Primitive, PrimitiveList, SurfacePoint, Triangle};
use strahl_sampling::Pcg32;
use strahl_scene::{Camera, Material, Mesh, ObjectDesc, Scene};

use super::emitter::{Emitter, Receiver, Shape};
use super::lambert::clipped_polygon_irradiance;
use super::{DirectLight, EmitterSampling, LightSelection, Lights, Shading, Strategy, direct};
use crate::sampler::Dist;
use crate::stats::RenderStats;

fn rng_vec(rng: &mut Pcg32, lo: f32, hi: f32) -> Vec3 {
    Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * (hi - lo) + Vec3::splat(lo)
}

fn unit(rng: &mut Pcg32) -> Vec3 {
    loop {
        let v = rng_vec(rng, -1.0, 1.0);
        if let Some(u) = v.try_normalize().filter(|_| v.length() <= 1.0) {
            return u;
        }
    }
}

/// A random emitter of size about `scale`: triangle, rectangle or sphere.
fn random_emitter(rng: &mut Pcg32, scale: f32, kind: u32) -> Emitter {
    let c = rng_vec(rng, -scale, scale);
    let shape = match kind % 3 {
        0 => Shape::Triangle(Triangle::new(
            c,
            c + rng_vec(rng, -scale, scale),
            c + rng_vec(rng, -scale, scale),
        )),
        1 => {
            let e0 = unit(rng) * scale * (0.2 + rng.next_f32());
            let e1 = e0.cross(unit(rng)).normalize() * scale * (0.2 + rng.next_f32());
            Shape::Rectangle {
                corner: c,
                edge0: e0,
                edge1: e1,
            }
        }
        _ => Shape::Sphere(strahl_geometry::Sphere::new(
            c,
            scale * (0.1 + rng.next_f32()),
        )),
    };
    Emitter::new(shape, Vec3::new(1.0, 2.0, 3.0), Vec3::ZERO)
}

/// Every sample's reported density equals the one recomputed from its direction and point
/// (the forward map against the inverse), is finite and positive, and the point lies on the
/// light; across emitters 10⁻³ to 10⁴ large and receivers near and far.
#[test]
fn sampled_density_matches_recomputed_density() {
    let mut rng = Pcg32::new(1, 2);
    let mut checked = 0;
    let mut worst = 0.0f32;
    for scale in [1e-3f32, 1.0, 1e4] {
        for case in 0..300 {
            let e = random_emitter(&mut rng, scale, case);
            let near = if case % 2 == 0 { 0.05 } else { 3.0 };
            let rx = Receiver {
                point: rng_vec(&mut rng, -near * scale, near * scale),
                normal: unit(&mut rng),
                time: 0.0,
            };
            for mode in [
                EmitterSampling::Area,
                EmitterSampling::SolidAngle,
                EmitterSampling::Projected,
            ] {
                for _ in 0..8 {
                    let u = Vec2::new(rng.next_f32(), rng.next_f32());
                    let Some(ls) = e.sample(&rx, u, mode) else {
                        continue;
                    };
                    assert!(ls.pdf.is_finite() && ls.pdf > 0.0, "{ls:?}");
                    assert!((ls.direction.length() - 1.0).abs() < 1e-5);
                    let again = e.pdf(&rx, ls.direction, ls.at.point, mode);
                    let rel = (again / ls.pdf - 1.0).abs();
                    worst = worst.max(rel);
                    assert!(
                        rel < 1e-2,
                        "{mode:?} {:?}: {} vs {again}",
                        ls.method,
                        ls.pdf
                    );
                    checked += 1;
                }
            }
        }
    }
    eprintln!("{checked} samples, worst relative density mismatch {worst:.2e}");
    assert!(checked > 5000);
}

/// The irradiance per unit radiance at `p` (normal `n`) from the polygon `v` in f64,
/// clipped to the upper hemisphere by bisection-free Sutherland–Hodgman: the reference for
/// the f32 importance and the estimator.
fn lambert64(p: DVec3, n: DVec3, v: &[DVec3]) -> f64 {
    let mut c = Vec::new();
    for i in 0..v.len() {
        let (a, b) = (v[i] - p, v[(i + 1) % v.len()] - p);
        let (ha, hb) = (n.dot(a), n.dot(b));
        if ha >= 0.0 {
            c.push(a);
        }
        if (ha >= 0.0) != (hb >= 0.0) {
            c.push(a + (b - a) * (ha / (ha - hb)));
        }
    }
    let mut sum = 0.0;
    for i in 0..c.len() {
        let (a, b) = (c[i].normalize(), c[(i + 1) % c.len()].normalize());
        let x = a.cross(b);
        if x.length() > 0.0 {
            sum += a.dot(b).clamp(-1.0, 1.0).acos() * n.dot(x) / x.length();
        }
    }
    0.5 * sum.abs()
}

#[test]
fn importance_is_lamberts_formula() {
    let mut rng = Pcg32::new(3, 4);
    for _ in 0..500 {
        let v = [
            rng_vec(&mut rng, -1.0, 1.0),
            rng_vec(&mut rng, -1.0, 1.0),
            rng_vec(&mut rng, -1.0, 1.0),
        ];
        let (p, n) = (rng_vec(&mut rng, -2.0, 2.0), unit(&mut rng));
        let f32v = clipped_polygon_irradiance(p, n, &v);
        let f64v = lambert64(p.as_dvec3(), n.as_dvec3(), &v.map(|x| x.as_dvec3()));
        assert!(
            (f64::from(f32v) - f64v).abs() <= 1e-4 * f64v.max(1e-3),
            "{f32v} vs {f64v}"
        );
    }
}

/// A scene of `n` emitting squares (and nothing else) for the light tree.
fn many_lights(n: usize, seed: u64) -> Scene {
    let mut rng = Pcg32::new(seed, 5);
    let mut b = Scene::builder().camera(Camera::new(
        Vec3::new(0.0, 1.0, -3.0),
        Vec3::ZERO,
        Vec3::Y,
        45.0,
        4,
        4,
    ));
    for i in 0..n {
        let c = rng_vec(&mut rng, -5.0, 5.0);
        let (e0, e1) = {
            let a = unit(&mut rng);
            let b = a.cross(unit(&mut rng)).normalize();
            (a * (0.1 + rng.next_f32()), b * (0.1 + rng.next_f32()))
        };
        let name = format!("m{i}");
        b = b
            .material(
                name.clone(),
                Material::emissive(Vec3::splat(0.5 + 3.0 * rng.next_f32())),
            )
            .object(ObjectDesc::mesh(
                format!("l{i}"),
                Mesh::new(
                    vec![c, c + e0, c + e0 + e1, c + e1],
                    vec![[0, 1, 2], [0, 2, 3]],
                ),
                name,
            ));
    }
    b.build().unwrap()
}

/// The tree's probabilities are 0 exactly where an emitter cannot light the point (or is the
/// point's own), and 10⁵ draws follow them, the rest of the probability going to draws that
/// find no emitter (a subtree whose bound is positive but none of whose emitters can light
/// the point; the power selection's probabilities add up to 1).
#[test]
fn tree_probabilities_are_consistent() {
    let scene = many_lights(150, 9);
    let lights = Lights::new(&scene);
    assert_eq!(lights.emitters.len(), 150, "each square one rectangle");
    let mut rng = Pcg32::new(7, 8);
    for case in 0..20 {
        let rx = Receiver {
            point: rng_vec(&mut rng, -6.0, 6.0),
            normal: unit(&mut rng),
            time: 0.0,
        };
        let exclude = (case % 3 == 0).then_some(case as u32);
        for selection in [LightSelection::Tree, LightSelection::Power] {
            let sel = lights.selector(selection, rx, exclude);
            let pmf: Vec<f64> = (0..150).map(|j| f64::from(sel.pmf(j))).collect();
            let total: f64 = pmf.iter().sum();
            assert!(total <= 1.0 + 1e-4, "{selection:?}: Σ pmf = {total}");
            if selection == LightSelection::Power {
                assert!((total - 1.0).abs() < 1e-4, "{selection:?}: Σ pmf = {total}");
            }
            if selection == LightSelection::Tree {
                for (j, &p) in pmf.iter().enumerate() {
                    let can = lights.emitters[j].can_light(&rx) && Some(j as u32) != exclude;
                    assert_eq!(p > 0.0, can, "emitter {j}: pmf {p}, can light {can}");
                }
            }
            let draws = 100_000;
            let mut counts = vec![0u32; 151];
            for _ in 0..draws {
                match sel.select(rng.next_f32()) {
                    Some((j, p)) => {
                        assert!(
                            (f64::from(p) / pmf[j as usize] - 1.0).abs() < 1e-4,
                            "{selection:?} case {case} {j}: {p} vs {}",
                            pmf[j as usize]
                        );
                        counts[j as usize] += 1;
                    }
                    None => counts[150] += 1,
                }
            }
            // Binomial counts: within 5 standard deviations of the expectation.
            let expected = pmf.iter().copied().chain([(1.0 - total).max(0.0)]);
            for (j, (&c, p)) in counts.iter().zip(expected).enumerate() {
                let (m, sd) = (p * draws as f64, (p * (1.0 - p) * draws as f64).sqrt());
                assert!(
                    (f64::from(c) - m).abs() <= 5.0 * sd + 1.0,
                    "{selection:?} {j}: {c} vs {m:.1} ± {sd:.1}"
                );
            }
        }
    }
}

/// A diffuse receiver of normal `n` at `p` under one emitting square of side `size`
/// (corner at the origin, in the plane z = 0, emitting toward +z), by the estimator with
/// `config`: the mean and standard error over `samples` independent estimates, the drawn
/// statistics, and Lambert's value ρ/π · L · E.
fn estimate(
    size: f32,
    p: Vec3,
    n: Vec3,
    config: DirectLight,
    samples: u32,
) -> (f64, f64, f64, RenderStats) {
    let square = [
        Vec3::ZERO,
        Vec3::new(size, 0.0, 0.0),
        Vec3::new(size, size, 0.0),
        Vec3::new(0.0, size, 0.0),
    ];
    let scene = Scene::builder()
        .camera(Camera::new(
            Vec3::new(0.0, 0.0, 5.0),
            Vec3::ZERO,
            Vec3::Y,
            45.0,
            4,
            4,
        ))
        .material("lamp", Material::emissive(Vec3::ONE))
        .object(ObjectDesc::mesh(
            "lamp",
            Mesh::new(square.to_vec(), vec![[0, 1, 2], [0, 2, 3]]),
            "lamp",
        ))
        .build()
        .unwrap();
    let lights = Lights::new(&scene);
    let geometry = PrimitiveList::new(scene.primitives().0);
    let material = Material::diffuse(Vec3::splat(0.5));
    let at = SurfacePoint {
        point: p,
        normal: n,
        magnitude: Primitive::Triangle(Triangle::new(square[0], square[1], square[2])).magnitude(),
    };
    let mut stats = RenderStats::default();
    let mut values = Vec::new();
    for i in 0..samples {
        let mut dist = Dist::new(glam::UVec2::new(i, 3), 0, 11, 1, 0, None);
        let s = Shading {
            at: &at,
            normal: n,
            geometric: n,
            eye: -n,
            material: &material,
            primitive: u32::MAX,
            time: 0.0,
            depth: 1,
            lobes: super::Lobes::new(&material, n, -n),
        };
        let v = direct(&lights, config, &geometry, &s, &mut dist, &mut stats, None);
        assert!(v.is_finite() && v.min_element() >= 0.0, "{v}");
        values.push(f64::from(v.x));
    }
    let mean = values.iter().sum::<f64>() / f64::from(samples);
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / f64::from(samples - 1);
    // On the light's plane the one-sided light sends nothing (Lambert's formula there is the
    // limit from the lit side).
    let exact = if p.z > 0.0 {
        0.5 / PI * lambert64(p.as_dvec3(), n.as_dvec3(), &square.map(|x| x.as_dvec3()))
    } else {
        0.0
    };
    (mean, (var / f64::from(samples)).sqrt(), exact, stats)
}

/// Numerical stress: receivers on the light's plane, at its edge, 10⁻³ and 10⁻⁶ of its size
/// away, lights 10⁻³, 1 and 10⁴ large. No estimate is NaN, infinite or negative, and none is
/// dropped. At 10⁻³ of the size (and far away, and on the plane, where the one-sided light
/// sends nothing) the means match Lambert's formula within 4 standard errors plus 10⁻⁴ of the
/// value (f32 geometry); BRDF sampling is left out far away, where it almost never finds the
/// 10⁻⁶ sr light. At 10⁻⁶ of the size the point is closer to the light than the rays'
/// origin offset (2⁻¹⁵ of the coordinates' magnitude, `strahl_geometry::offset_ray_origin`):
/// two surfaces that close are not told apart, and the values are only printed.
#[test]
fn numerical_stress_near_and_on_the_light() {
    for size in [1e-3f32, 1.0, 1e4] {
        for (h, resolved) in [(1e-3 * size, true), (1e-6 * size, false)] {
            let cases = [
                (
                    "above the centre",
                    Vec3::new(0.5, 0.5, 0.0) * size + Vec3::Z * h,
                    -Vec3::Z,
                ),
                ("above the edge", Vec3::new(0.5 * size, 0.0, h), -Vec3::Z),
                (
                    "perpendicular at the edge",
                    Vec3::new(0.5 * size, -h, h),
                    Vec3::Y,
                ),
                (
                    "tilted",
                    Vec3::new(0.2 * size, 0.7 * size, h),
                    Vec3::new(0.5, 0.1, -1.0).normalize(),
                ),
                (
                    "on the plane, outside",
                    Vec3::new(0.5 * size, -0.5 * size, 0.0),
                    Vec3::Y,
                ),
                (
                    "on the plane, inside",
                    Vec3::new(0.3, 0.4, 0.0) * size,
                    -Vec3::Z,
                ),
                (
                    "far",
                    Vec3::new(20.0, -30.0, 50.0) * size,
                    Vec3::new(-0.2, 0.3, -1.0).normalize(),
                ),
            ];
            for (what, p, n) in cases {
                for strategy in [Strategy::Light, Strategy::Brdf, Strategy::Mis] {
                    let config = DirectLight {
                        strategy,
                        ..DirectLight::default()
                    };
                    let (mean, se, exact, stats) = estimate(size, p, n, config, 20_000);
                    eprintln!(
                        "size {size:e}, {h:.0e} away, {what}, {strategy:?}: {mean:.6} ± {se:.1e} vs {exact:.6}"
                    );
                    assert_eq!(stats.drawn.dropped, 0);
                    let checked = (resolved || what.starts_with("on the plane") || what == "far")
                        && !(what == "far" && strategy == Strategy::Brdf);
                    if checked {
                        assert!(
                            (mean - exact).abs() <= 4.0 * se + 1e-4 * exact,
                            "size {size}, {h} away, {what}, {strategy:?}: {mean} ± {se} vs {exact}"
                        );
                    }
                }
            }
        }
    }
}
