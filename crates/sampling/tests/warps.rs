//! Ground-truth tests of every warp: (a) its density integrates to 1 by deterministic
//! quadrature, (b) 2 × 10⁵ samples (fixed seed) pass a χ² goodness-of-fit test at α = 0.01
//! against bin counts integrated from the density, (c) every sample lies in the domain with
//! a positive density there. Triangle and parallelogram also get a moment test.

mod common;

use std::f64::consts::{PI, TAU};

use common::{
    azimuth, chi2_test, direction, integrate_sphere, one_minus_cos, uniform_points, unit,
};
use glam::{DVec3, Vec2, Vec3};
use strahl_sampling::warp;

/// Samples per χ² test: with 20 × 40 bins, ≈ 250 expected per bin for a uniform density.
const N: usize = 200_000;
const RES_S: usize = 20;
const RES_T: usize = 40;

fn assert_unit(w: Vec3) {
    assert!((w.length() - 1.0).abs() < 1e-5, "not a unit vector: {w}");
}

// ---------------------------------------------------------------------------------------------
// Disk

#[test]
fn disk_density_integrates_to_one() {
    // Polar midpoint rule ∫∫ p(r, φ) r dr dφ over r ∈ [0, 1.5], split at the rim r = 1 so the
    // integrand is smooth (linear in r) on each piece: the rule is then exact up to rounding.
    let (n_r, n_phi) = (500, 64);
    let mut total = 0.0;
    for (r0, r1) in [(0.0, 1.0), (1.0, 1.5)] {
        let h = (r1 - r0) / n_r as f64;
        for i in 0..n_r {
            let r = r0 + (i as f64 + 0.5) * h;
            for k in 0..n_phi {
                let phi = (k as f64 + 0.5) * TAU / n_phi as f64;
                let p = Vec2::new((r * phi.cos()) as f32, (r * phi.sin()) as f32);
                total += f64::from(warp::disk_pdf(p)) * r * h * TAU / n_phi as f64;
            }
        }
    }
    assert!((total - 1.0).abs() < 1e-5, "∫ p dA = {total}");
}

#[test]
fn disk_chi2_and_domain() {
    let samples: Vec<Vec2> = uniform_points(N, 1)
        .map(warp::square_to_disk_concentric)
        .collect();
    for &p in &samples {
        assert!(p.length() <= 1.0 + 1e-6, "outside the disk: {p}");
        assert!(warp::disk_pdf(p) > 0.0);
    }
    // Bins in (s, t) = (r², φ/2π): dA = r dr dφ = π ds dt, so the density in bin space is
    // π·p(x).
    let chi2 = chi2_test(
        RES_S,
        RES_T,
        samples.iter().map(|p| {
            let q = p.as_dvec2();
            [q.length_squared(), (q.y.atan2(q.x) / TAU).rem_euclid(1.0)]
        }),
        |s, t| {
            let r = s.sqrt();
            let p = Vec2::new((r * (TAU * t).cos()) as f32, (r * (TAU * t).sin()) as f32);
            PI * f64::from(warp::disk_pdf(p))
        },
    );
    chi2.assert_pass("concentric disk");
}

// ---------------------------------------------------------------------------------------------
// Spherical warps with rotational symmetry about +z

/// χ² test of directions binned by (s(1 − cos θ), φ/2π), `s_of` mapping 1 − cos θ to [0, 1]
/// and `density` giving the bin-space density at (s, t).
fn chi2_directions(
    what: &str,
    samples: &[Vec3],
    s_of: impl Fn(f64) -> f64,
    density: impl Fn(f64, f64) -> f64,
) {
    let chi2 = chi2_test(
        RES_S,
        RES_T,
        samples.iter().map(|&w| {
            let w = unit(w);
            [s_of(one_minus_cos(w)), azimuth(w)]
        }),
        density,
    );
    chi2.assert_pass(what);
}

/// Quadrature tolerance for the sphere integrals: the midpoint error −h²/24·[g′] is below
/// 2·10⁻⁵ for every integrand here (the largest, the n = 100 Phong lobe, has |g′| ≤ 101 with
/// h = π/8000), and f32 evaluation of the densities adds < 10⁻⁶.
const SPHERE_QUADRATURE_TOL: f64 = 1e-4;

#[test]
fn cosine_hemisphere() {
    let total = integrate_sphere(&[PI / 2.0], 2000, 16, |w| {
        f64::from(warp::cosine_hemisphere_pdf(w))
    });
    assert!(
        (total - 1.0).abs() < SPHERE_QUADRATURE_TOL,
        "∫ p dω = {total}"
    );

    let samples: Vec<Vec3> = uniform_points(N, 2)
        .map(warp::square_to_cosine_hemisphere)
        .collect();
    for &w in &samples {
        assert_unit(w);
        assert!(w.z >= 0.0 && warp::cosine_hemisphere_pdf(w) > 0.0, "{w}");
    }
    // Bins in (s, t) = (cos θ, φ/2π); dω = d(cos θ) dφ, so the bin density is 2π·p(ω).
    chi2_directions(
        "cosine hemisphere",
        &samples,
        |omc| 1.0 - omc,
        |s, t| TAU * f64::from(warp::cosine_hemisphere_pdf(direction(s, t))),
    );
}

#[test]
fn uniform_hemisphere() {
    let total = integrate_sphere(&[PI / 2.0], 2000, 16, |w| {
        f64::from(warp::uniform_hemisphere_pdf(w))
    });
    assert!(
        (total - 1.0).abs() < SPHERE_QUADRATURE_TOL,
        "∫ p dω = {total}"
    );

    let samples: Vec<Vec3> = uniform_points(N, 3)
        .map(warp::square_to_uniform_hemisphere)
        .collect();
    for &w in &samples {
        assert_unit(w);
        assert!(w.z >= 0.0 && warp::uniform_hemisphere_pdf(w) > 0.0, "{w}");
    }
    chi2_directions(
        "uniform hemisphere",
        &samples,
        |omc| 1.0 - omc,
        |s, t| TAU * f64::from(warp::uniform_hemisphere_pdf(direction(s, t))),
    );
}

#[test]
fn uniform_sphere() {
    let total = integrate_sphere(&[], 4000, 16, |_| f64::from(warp::uniform_sphere_pdf()));
    assert!(
        (total - 1.0).abs() < SPHERE_QUADRATURE_TOL,
        "∫ p dω = {total}"
    );

    let samples: Vec<Vec3> = uniform_points(N, 4)
        .map(warp::square_to_uniform_sphere)
        .collect();
    for &w in &samples {
        assert_unit(w);
    }
    // Bins in (s, t) = ((1 − cos θ)/2, φ/2π): bin density 4π·p(ω).
    chi2_directions(
        "uniform sphere",
        &samples,
        |omc| omc / 2.0,
        |_, _| 4.0 * PI * f64::from(warp::uniform_sphere_pdf()),
    );
}

#[test]
fn phong_lobe() {
    for (k, n) in [1.0f32, 10.0, 100.0].into_iter().enumerate() {
        let total = integrate_sphere(&[PI / 2.0], 4000, 16, |w| {
            f64::from(warp::phong_lobe_pdf(w, n))
        });
        assert!(
            (total - 1.0).abs() < SPHERE_QUADRATURE_TOL,
            "n = {n}: ∫ p dω = {total}"
        );

        let samples: Vec<Vec3> = uniform_points(N, 10 + k as u64)
            .map(|u| warp::square_to_phong_lobe(u, n))
            .collect();
        for &w in &samples {
            assert_unit(w);
            assert!(
                w.z > 0.0 && warp::phong_lobe_pdf(w, n) > 0.0,
                "n = {n}: {w}"
            );
        }
        // Bins in (s, t) = (cosⁿ⁺¹θ, φ/2π), which resolves even the narrow n = 100 lobe (bins
        // uniform in cos θ would put nearly all of it in one row). With z = s^{1/(n+1)},
        // dω = dz dφ = z/((n + 1)s) ds · 2π dt, so the bin density is
        // 2π·p(ω)·z/((n + 1)s), evaluated from `phong_lobe_pdf`, not from the sampler.
        let m = f64::from(n) + 1.0;
        chi2_directions(
            &format!("Phong lobe n = {n}"),
            &samples,
            |omc| (1.0 - omc).max(0.0).powf(m),
            |s, t| {
                let z = s.powf(1.0 / m);
                TAU * f64::from(warp::phong_lobe_pdf(direction(z, t), n)) * z / (m * s)
            },
        );
    }
}

#[test]
fn phong_lobe_pdf_closed_form() {
    // p(ω) = (n + 1)/(2π)·cosⁿθ at a few directions.
    for n in [0.0f32, 1.0, 10.0, 100.0] {
        for z in [0.1f64, 0.5, 0.9, 0.999] {
            let w = direction(z, 0.3);
            let expected = (f64::from(n) + 1.0) / TAU * f64::from(w.z).powf(f64::from(n));
            if expected < 1e-30 {
                continue; // 0.1¹⁰⁰ is below f32's range: the f32 density underflows to 0.
            }
            let got = f64::from(warp::phong_lobe_pdf(w, n));
            assert!((got - expected).abs() <= 1e-5 * expected, "{n} {z}");
        }
        assert_eq!(
            warp::phong_lobe_pdf(Vec3::new(0.0, 1.0, -0.1).normalize(), n),
            0.0
        );
    }
}

#[test]
fn uniform_cone() {
    for (k, cos_max) in [0.9999f32, 0.9, 0.0, -0.5].into_iter().enumerate() {
        let theta_max = f64::from(cos_max).acos();
        // Break the quadrature at θmax, where the density jumps; 400 cells per piece keep the
        // first midpoint past θmax more than an f32 ulp of cos θ away from cos θmax.
        let total = integrate_sphere(&[theta_max], 400, 16, |w| {
            f64::from(warp::uniform_cone_pdf_at(w, cos_max))
        });
        assert!(
            (total - 1.0).abs() < SPHERE_QUADRATURE_TOL,
            "cos θmax = {cos_max}: ∫ p dω = {total}"
        );

        let samples: Vec<Vec3> = uniform_points(N, 20 + k as u64)
            .map(|u| warp::square_to_uniform_cone(u, cos_max))
            .collect();
        // 1 − cos θmax in f64 from the f32 input.
        let width = 1.0 - f64::from(cos_max);
        for &w in &samples {
            assert_unit(w);
            assert!(w.z >= cos_max, "cos θmax = {cos_max}: {w}");
            assert!(warp::uniform_cone_pdf_at(w, cos_max) > 0.0);
        }
        // Bins in (s, t) = ((1 − cos θ)/(1 − cos θmax), φ/2π): bin density
        // 2π(1 − cos θmax)·p(ω).
        chi2_directions(
            &format!("uniform cone cos θmax = {cos_max}"),
            &samples,
            |omc| omc / width,
            |s, t| {
                let w = direction(1.0 - s * width, t);
                TAU * width * f64::from(warp::uniform_cone_pdf_at(w, cos_max))
            },
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Triangle and parallelogram

/// The moment tolerance: 4 standard errors, a two-sided 6·10⁻⁵ probability per coordinate of
/// failing by chance.
const MOMENT_SIGMAS: f64 = 4.0;

#[test]
fn triangle() {
    let v = [
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(3.0, 0.5, -1.0),
        Vec3::new(1.0, 2.0, 4.0),
    ];
    let area = 0.5 * f64::from((v[1] - v[0]).cross(v[2] - v[0]).length());
    let pdf = f64::from(warp::triangle_pdf(area as f32));

    // Bin coordinates (s, t) with b₀ = s, b₁ = (1 − s)t map the square onto the barycentric
    // triangle with db₀ db₁ = (1 − s) ds dt, and the barycentric triangle (area ½) maps onto
    // the triangle (area A) with dA = 2A db₀ db₁: the bin density is p·2A·(1 − s), and
    // ∫ p dA is its integral over the square, which the midpoint rule computes exactly (it is
    // linear in s) up to rounding.
    let density = |s: f64, _t: f64| pdf * 2.0 * area * (1.0 - s);
    let m = 200;
    let total: f64 = (0..m * m)
        .map(|k| density(((k % m) as f64 + 0.5) / m as f64, 0.0) / (m * m) as f64)
        .sum();
    assert!((total - 1.0).abs() < 1e-6, "∫ p dA = {total}");

    let bary: Vec<Vec3> = uniform_points(N, 30)
        .map(warp::square_to_triangle)
        .collect();
    for &b in &bary {
        assert!(b.min_element() >= 0.0, "{b}");
        assert!((b.element_sum() - 1.0).abs() < 1e-6, "{b}");
    }
    let chi2 = chi2_test(
        RES_S,
        RES_T,
        bary.iter().map(|b| {
            let b = b.as_dvec3();
            let t = if b.x < 1.0 { b.y / (1.0 - b.x) } else { 0.0 };
            [b.x, t]
        }),
        density,
    );
    chi2.assert_pass("triangle");

    // Moment test: the mean of the points is the centroid. Uniform barycentrics are
    // Dirichlet(1, 1, 1): Var bᵢ = 1/18, Cov(bᵢ, bⱼ) = −1/36, so Var x = Σᵢⱼ xᵢxⱼ Cov(bᵢ, bⱼ).
    let vd: Vec<DVec3> = v.iter().map(|p| p.as_dvec3()).collect();
    let centroid = (vd[0] + vd[1] + vd[2]) / 3.0;
    let mean = bary
        .iter()
        .map(|b| {
            let b = b.as_dvec3();
            b.x * vd[0] + b.y * vd[1] + b.z * vd[2]
        })
        .sum::<DVec3>()
        / N as f64;
    for axis in 0..3 {
        let mut var = 0.0;
        for i in 0..3 {
            for j in 0..3 {
                let cov = if i == j { 1.0 / 18.0 } else { -1.0 / 36.0 };
                var += vd[i][axis] * vd[j][axis] * cov;
            }
        }
        let se = (var / N as f64).sqrt();
        assert!(
            (mean[axis] - centroid[axis]).abs() <= MOMENT_SIGMAS * se,
            "axis {axis}: mean {} vs centroid {} (se {se})",
            mean[axis],
            centroid[axis]
        );
    }
}

#[test]
fn parallelogram() {
    let (o, e0, e1) = (
        Vec3::new(1.0, -2.0, 0.5),
        Vec3::new(2.0, 0.5, 0.0),
        Vec3::new(-0.5, 1.0, 1.5),
    );
    let area = e0.as_dvec3().cross(e1.as_dvec3()).length();
    let pdf = f64::from(warp::parallelogram_pdf(e0, e1));
    // Parameter space (a, b) ∈ [0, 1]² maps to the parallelogram with constant Jacobian
    // ‖e₀ × e₁‖ (computed here in f64), so ∫ p dA = p·‖e₀ × e₁‖, and the bin density in
    // parameter space is that same constant.
    assert!((pdf * area - 1.0).abs() < 1e-6, "∫ p dA = {}", pdf * area);

    let points: Vec<Vec3> = uniform_points(N, 40)
        .map(|u| warp::square_to_parallelogram(u, o, e0, e1))
        .collect();
    // Recover (a, b) from x − o = a·e₀ + b·e₁ with the dual basis of (e₀, e₁) in their plane.
    let (od, e0d, e1d) = (o.as_dvec3(), e0.as_dvec3(), e1.as_dvec3());
    let n = e0d.cross(e1d);
    let (d0, d1) = (
        e1d.cross(n) / e0d.dot(e1d.cross(n)),
        n.cross(e0d) / e1d.dot(n.cross(e0d)),
    );
    let params: Vec<[f64; 2]> = points
        .iter()
        .map(|x| {
            let r = x.as_dvec3() - od;
            assert!(r.dot(n).abs() < 1e-5 * n.length(), "off the plane: {x}");
            [r.dot(d0), r.dot(d1)]
        })
        .collect();
    for p in &params {
        assert!(p.iter().all(|c| (-1e-6..=1.0 + 1e-6).contains(c)), "{p:?}");
    }
    let chi2 = chi2_test(RES_S, RES_T, params, |_, _| pdf * area);
    chi2.assert_pass("parallelogram");

    // Moment test: mean = o + (e₀ + e₁)/2; a, b ~ U(0, 1) independent, so
    // Var x = (e₀ₓ² + e₁ₓ²)/12 per coordinate.
    let centre = od + 0.5 * (e0d + e1d);
    let mean = points.iter().map(|p| p.as_dvec3()).sum::<DVec3>() / N as f64;
    for axis in 0..3 {
        let se = ((e0d[axis].powi(2) + e1d[axis].powi(2)) / 12.0 / N as f64).sqrt();
        assert!(
            (mean[axis] - centre[axis]).abs() <= MOMENT_SIGMAS * se,
            "axis {axis}: mean {} vs centre {} (se {se})",
            mean[axis],
            centre[axis]
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Solid angle of a sphere

/// 1 − cos θmax for a sphere of radius r at distance d, in f64 (the plain formula is accurate
/// to ~10⁻⁸ relative at f64 precision for the distances tested).
fn one_minus_cos_max(d: f64, r: f64) -> f64 {
    1.0 - (1.0 - (r / d).powi(2)).sqrt()
}

#[test]
fn sphere_solid_angle() {
    let center = Vec3::new(0.5, -1.0, 2.0);
    let cases = [
        ("near", Vec3::new(1.2, -0.4, 2.7), 1.0f32),
        ("far", Vec3::new(-10.0, 12.0, -9.0), 0.5),
    ];
    for (k, (what, p, radius)) in cases.into_iter().enumerate() {
        let (pd, cd, rd) = (p.as_dvec3(), center.as_dvec3(), f64::from(radius));
        let d = (cd - pd).length();
        assert!(d > rd);
        let axis = (cd - pd) / d;
        let width = one_minus_cos_max(d, rd);
        let pdf = warp::sphere_solid_angle_pdf(p, center, radius);

        // The analytic solid angle 2π(1 − cos θmax) is 1/pdf.
        assert!(
            (1.0 / (f64::from(pdf) * TAU * width) - 1.0).abs() < 1e-5,
            "{what}: 1/pdf = {} vs Ω = {}",
            1.0 / pdf,
            TAU * width
        );

        // ∫ p(ω)·[ray hits sphere] dω over the sphere of directions around the axis, with
        // the hit test done by an f64 ray–sphere discriminant; split at θmax.
        let theta_max = (rd / d).asin();
        let (t1, t2) = axis.any_orthonormal_pair();
        let total = integrate_sphere(&[theta_max], 400, 16, |w| {
            let dir = w.x as f64 * t1 + w.y as f64 * t2 + w.z as f64 * axis;
            let b = dir.dot(cd - pd);
            let hits = b > 0.0 && b * b - (d * d - rd * rd) >= 0.0;
            if hits { f64::from(pdf) } else { 0.0 }
        });
        assert!(
            (total - 1.0).abs() < SPHERE_QUADRATURE_TOL,
            "{what}: ∫ p dω = {total}"
        );

        let samples: Vec<Vec3> = uniform_points(N, 50 + k as u64)
            .map(|u| warp::sample_sphere_solid_angle(u, p, center, radius).unwrap())
            .collect();
        for &w in &samples {
            assert_unit(w);
            // Every direction hits the sphere: the ray passes within r of the centre. f32
            // directions carry ~10⁻⁷ rad of error, i.e. ~10⁻⁷·d at the sphere; allow 10⁻⁵·d.
            let w = unit(w);
            assert!(w.dot(cd - pd) > 0.0, "{what}: points away");
            let miss = w.cross(cd - pd).length();
            assert!(
                miss <= rd + 1e-5 * d,
                "{what}: passes {miss} from the centre"
            );
        }
        // Bins in the cone's own frame (t1, t2, axis), computed here in f64:
        // (s, t) = ((1 − cos θ)/(1 − cos θmax), φ/2π), bin density 2π(1 − cos θmax)·p.
        let chi2 = chi2_test(
            RES_S,
            RES_T,
            samples.iter().map(|&w| {
                let w = unit(w);
                let local = DVec3::new(w.dot(t1), w.dot(t2), w.dot(axis));
                [one_minus_cos(local) / width, azimuth(local)]
            }),
            |_, _| TAU * width * f64::from(pdf),
        );
        chi2.assert_pass(&format!("sphere solid angle ({what})"));
    }
}

#[test]
fn sphere_solid_angle_pdf_is_stable_for_tiny_spheres() {
    // For r/d = 10⁻³ … 10⁻⁴, 1 − cos θmax = 5·10⁻⁷ … 5·10⁻⁹ cancels completely in f32 if
    // computed as 1 − √(1 − r²/d²); the stable form keeps 1/pdf = Ω to f32 precision.
    for d in [1e3f32, 1e4] {
        let pdf = warp::sphere_solid_angle_pdf(Vec3::ZERO, Vec3::new(0.0, d, 0.0), 1.0);
        let omega = TAU * one_minus_cos_max(f64::from(d), 1.0);
        assert!(
            (1.0 / (f64::from(pdf) * omega) - 1.0).abs() < 1e-5,
            "d = {d}: 1/pdf = {} vs Ω = {omega}",
            1.0 / pdf
        );
    }
}

#[test]
fn sphere_solid_angle_inside_or_on() {
    let center = Vec3::new(1.0, 2.0, 3.0);
    let u = Vec2::splat(0.5);
    for p in [center, center + Vec3::new(0.5, 0.0, 0.0), center + Vec3::X] {
        assert_eq!(warp::sample_sphere_solid_angle(u, p, center, 1.0), None);
        assert_eq!(warp::sphere_solid_angle_pdf(p, center, 1.0), 0.0);
    }
}

// ---------------------------------------------------------------------------------------------
// The χ² test has power

#[test]
fn chi2_rejects_wrong_densities() {
    // Cosine-weighted samples tested against the uniform hemisphere density, and n = 10 Phong
    // samples against the n = 11 density: both must fail the same α = 0.01 test.
    let cosine: Vec<Vec3> = uniform_points(N, 60)
        .map(warp::square_to_cosine_hemisphere)
        .collect();
    let chi2 = chi2_test(
        RES_S,
        RES_T,
        cosine.iter().map(|&w| {
            let w = unit(w);
            [1.0 - one_minus_cos(w), azimuth(w)]
        }),
        |s, t| TAU * f64::from(warp::uniform_hemisphere_pdf(direction(s, t))),
    );
    assert!(chi2.statistic > chi2.threshold, "{chi2:?}");

    let phong: Vec<Vec3> = uniform_points(N, 61)
        .map(|u| warp::square_to_phong_lobe(u, 10.0))
        .collect();
    let chi2 = chi2_test(
        RES_S,
        RES_T,
        phong.iter().map(|&w| {
            let w = unit(w);
            [1.0 - one_minus_cos(w), azimuth(w)]
        }),
        |s, t| TAU * f64::from(warp::phong_lobe_pdf(direction(s, t), 11.0)),
    );
    assert!(chi2.statistic > chi2.threshold, "{chi2:?}");
}

#[test]
fn extreme_inputs_stay_in_domain() {
    // The corners of [0, 1)² (with 1 − 2⁻²⁴, the largest `next_f32`), where rounding is
    // most likely to leave the domain.
    let top = 1.0 - 1.0 / 16_777_216.0;
    for x in [0.0, 0.5, top] {
        for y in [0.0, 0.5, top] {
            let u = Vec2::new(x, y);
            let d = warp::square_to_disk_concentric(u);
            assert!(warp::disk_pdf(d) > 0.0, "disk {u}: {d}");
            let w = warp::square_to_cosine_hemisphere(u);
            assert_unit(w);
            assert!(w.z >= 0.0, "cosine {u}: {w}");
            assert_unit(warp::square_to_uniform_sphere(u));
            let w = warp::square_to_uniform_hemisphere(u);
            assert!(w.z >= 0.0 && warp::uniform_hemisphere_pdf(w) > 0.0);
            for c in [-0.9f32, 0.1, 0.3, 0.7, 0.999_999] {
                let w = warp::square_to_uniform_cone(u, c);
                assert!(warp::uniform_cone_pdf_at(w, c) > 0.0, "cone {c} {u}: {w}");
            }
            let b = warp::square_to_triangle(u);
            assert!(b.min_element() >= 0.0 && (b.element_sum() - 1.0).abs() < 1e-6);
        }
    }
    assert_eq!(warp::square_to_cosine_hemisphere(Vec2::splat(0.5)), Vec3::Z);
}
