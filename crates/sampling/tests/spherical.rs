//! The spherical warps (Arvo's triangle, Ureña's rectangle) and the bilinear warp composed
//! before them, against ground truth: (a) the solid angle against an independent f64 formula
//! and the density's integral over the light's area, (b) χ² of 2 × 10⁵ samples binned on the
//! light's surface against the density that solid-angle sampling induces there,
//! p(ω) cos θ_y / r², (c) the inverse maps back to u, (d) wrong densities are rejected, and
//! and (e) the f32 maps' accuracy, in `spherical_accuracy.rs`.

mod common;

use common::{chi2_test, girard, uniform_points};
use glam::{DVec3, Vec2, Vec3};
use strahl_sampling::warp::{self, SphericalRectangle, SphericalTriangle};

const N: usize = 200_000;
const RES: usize = 20;

/// Where the ray from `p` along `w` meets the plane of `v` (f64).
fn on_plane(p: DVec3, w: DVec3, v0: DVec3, n: DVec3) -> DVec3 {
    p + w * (n.dot(v0 - p) / n.dot(w))
}

/// Barycentric bin coordinates (s, t) = (b₀, b₁/(1 − b₀)) of the point `y` of triangle `v`.
fn tri_bins(y: DVec3, v: [DVec3; 3]) -> [f64; 2] {
    let (e1, e2, d) = (v[1] - v[0], v[2] - v[0], y - v[0]);
    let (d11, d12, d22) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
    let (d1, d2) = (d.dot(e1), d.dot(e2));
    let det = d11 * d22 - d12 * d12;
    let b1 = (d22 * d1 - d12 * d2) / det;
    let b2 = (d11 * d2 - d12 * d1) / det;
    let b0 = 1.0 - b1 - b2;
    [b0, if b0 < 1.0 { b1 / (1.0 - b0) } else { 0.0 }]
}

/// The point of triangle `v` at bin coordinates (s, t), and dA/(ds dt) there.
fn tri_point(v: [DVec3; 3], s: f64, t: f64) -> (DVec3, f64) {
    let area2 = (v[1] - v[0]).cross(v[2] - v[0]).length();
    (
        v[0] * s + (1.0 - s) * (v[1] * t + v[2] * (1.0 - t)),
        area2 * (1.0 - s),
    )
}

/// cos θ_y / r² at the light point `y` (normal `n`) seen from `p`: dω/dA.
fn jacobian(p: DVec3, y: DVec3, n: DVec3) -> f64 {
    let d = y - p;
    n.dot(d).abs() / d.length_squared().powf(1.5)
}

/// Test triangles: (name, p, vertices).
fn triangles() -> Vec<(&'static str, Vec3, [Vec3; 3])> {
    let v = [
        Vec3::new(0.0, 0.0, 1.0),
        Vec3::new(2.0, 0.3, 1.2),
        Vec3::new(0.4, 1.5, 0.8),
    ];
    vec![
        ("moderate", Vec3::new(0.5, 0.4, -0.5), v),
        ("close", Vec3::new(0.8, 0.6, 0.9), v),
        ("far", Vec3::new(-3.0, 4.0, -6.0), v),
        ("grazing", Vec3::new(3.0, 2.0, 1.05), v),
    ]
}

fn d3(v: [Vec3; 3]) -> [DVec3; 3] {
    v.map(|x| x.as_dvec3())
}

#[test]
fn triangle_solid_angle_density_and_chi2() {
    for (k, (what, p, v)) in triangles().into_iter().enumerate() {
        let (pd, vd) = (p.as_dvec3(), d3(v));
        let n = (vd[1] - vd[0]).cross(vd[2] - vd[0]).normalize();
        let omega = girard(pd, vd);
        let tri = SphericalTriangle::new(p, v[0], v[1], v[2]).unwrap();
        let rel = f64::from(tri.solid_angle()) / omega - 1.0;
        assert!(
            rel.abs() < 1e-5,
            "{what}: Ω {} vs {omega}",
            tri.solid_angle()
        );
        assert!(
            (f64::from(warp::triangle_solid_angle(p, v[0], v[1], v[2])) / omega - 1.0).abs() < 1e-5
        );

        // ∫ p(ω) dω = ∫ (1/Ω) cos θ_y/r² dA over the triangle (midpoint rule in (s, t)).
        let m = 400;
        let mut total = 0.0;
        for i in 0..m {
            for j in 0..m {
                let (s, t) = ((i as f64 + 0.5) / m as f64, (j as f64 + 0.5) / m as f64);
                let (y, da) = tri_point(vd, s, t);
                total += f64::from(tri.pdf()) * jacobian(pd, y, n) * da / (m * m) as f64;
            }
        }
        assert!((total - 1.0).abs() < 2e-3, "{what}: ∫ p dω = {total}");

        let samples: Vec<[f64; 2]> = uniform_points(N, 100 + k as u64)
            .map(|u| {
                let w = tri.sample(u).as_dvec3();
                assert!(((w.length()) - 1.0).abs() < 1e-5);
                let y = on_plane(pd, w, vd[0], n);
                let b = tri_bins(y, vd);
                assert!(
                    b[0] > -1e-4 && b[1] > -1e-4 && b[1] < 1.0 + 1e-4,
                    "{what}: {b:?}"
                );
                b.map(|x| x.clamp(0.0, 1.0))
            })
            .collect();
        let density = |s: f64, t: f64| {
            let (y, da) = tri_point(vd, s, t);
            jacobian(pd, y, n) * da / omega
        };
        chi2_test(RES, RES, samples.iter().copied(), density)
            .assert_pass(&format!("spherical triangle ({what})"));

        // The same samples against the area density (uniform on the triangle) fail, except
        // where the two nearly agree (far away).
        if what != "far" {
            let area = chi2_test(RES, RES, samples.iter().copied(), |s, _| 2.0 * (1.0 - s));
            assert!(area.statistic > area.threshold, "{what}: {area:?}");
        }
    }
}

/// The inverse finds u again, as far as it matters: renderers evaluate the cosine warp's
/// density at the inverted u, so the test is the relative error of that density (weights
/// from a receiver's cosines, floored at 0.01 as in the renderers), which must stay below
/// 10⁻³. (Near B, u₀ is recovered only to ∝ 1/u₁, but the weights at (0, 0) and (1, 0) are
/// equal there; for a thin sliver seen at grazing, whose great circles meet at a shallow
/// angle, C′ and so u₁ are found to ~3·10⁻⁴.)
#[test]
fn triangle_inverse_round_trips() {
    let mut rng = strahl_sampling::Pcg32::new(5, 6);
    for (what, p, v) in triangles() {
        let tri = SphericalTriangle::new(p, v[0], v[1], v[2]).unwrap();
        let [a, b, c] = tri.vertices();
        let (mut worst, mut raw) = (0.0f32, 0.0f32);
        for _ in 0..20 {
            let n = Vec3::new(
                rng.next_f32() - 0.5,
                rng.next_f32() - 0.5,
                rng.next_f32() - 0.5,
            )
            .normalize();
            let w = [b, b, a, c].map(|x| n.dot(x).max(0.01));
            for u in uniform_points(1000, 7) {
                let back = tri.invert(tri.sample(u));
                raw = raw.max((back - u).abs().max_element());
                worst =
                    worst.max((warp::bilinear_pdf(back, w) / warp::bilinear_pdf(u, w) - 1.0).abs());
            }
        }
        eprintln!("{what}: worst |Δu| = {raw:.2e}, worst relative density error {worst:.2e}");
        assert!(worst < 1e-3, "{what}: {worst}");
    }
}

/// 4 × 3 rectangles from `p`: (name, p, corner, edge0, edge1).
fn rectangles() -> Vec<(&'static str, Vec3, Vec3, Vec3, Vec3)> {
    let (c, e0, e1) = (
        Vec3::new(-1.0, 2.0, 0.5),
        Vec3::new(4.0, 0.0, 0.0),
        Vec3::new(0.0, 1.8, 2.4),
    );
    vec![
        ("moderate", Vec3::new(0.5, -1.0, 0.0), c, e0, e1),
        ("close", Vec3::new(1.0, 3.0, 1.0), c, e0, e1),
        ("far", Vec3::new(10.0, -20.0, 5.0), c, e0, e1),
        ("beside", Vec3::new(4.0, 4.5, 3.0), c, e0, e1),
    ]
}

#[test]
fn rectangle_solid_angle_density_and_chi2() {
    for (k, (what, p, c, e0, e1)) in rectangles().into_iter().enumerate() {
        let (pd, cd, e0d, e1d) = (p.as_dvec3(), c.as_dvec3(), e0.as_dvec3(), e1.as_dvec3());
        let n = e0d.cross(e1d).normalize();
        let omega =
            girard(pd, [cd, cd + e0d, cd + e0d + e1d]) + girard(pd, [cd, cd + e0d + e1d, cd + e1d]);
        let rect = SphericalRectangle::new(p, c, e0, e1).unwrap();
        let rel = f64::from(rect.solid_angle()) / omega - 1.0;
        assert!(
            rel.abs() < 1e-5,
            "{what}: Ω {} vs {omega}",
            rect.solid_angle()
        );
        let area = e0d.length() * e1d.length();
        let point = |s: f64, t: f64| cd + s * e0d + t * e1d;
        let m = 400;
        let mut total = 0.0;
        for i in 0..m {
            for j in 0..m {
                let y = point((i as f64 + 0.5) / m as f64, (j as f64 + 0.5) / m as f64);
                total += f64::from(rect.pdf()) * jacobian(pd, y, n) * area / (m * m) as f64;
            }
        }
        assert!((total - 1.0).abs() < 2e-3, "{what}: ∫ p dω = {total}");

        let samples: Vec<[f64; 2]> = uniform_points(N, 200 + k as u64)
            .map(|u| {
                let y = rect.sample(u).as_dvec3() - cd;
                assert!(
                    (y.dot(n)).abs() < 1e-5 * cd.length().max(1.0),
                    "{what}: off the plane"
                );
                let st = [
                    y.dot(e0d) / e0d.length_squared(),
                    y.dot(e1d) / e1d.length_squared(),
                ];
                assert!(
                    st.iter().all(|x| (-1e-5..=1.0 + 1e-5).contains(x)),
                    "{what}: {st:?}"
                );
                st.map(|x| x.clamp(0.0, 1.0))
            })
            .collect();
        chi2_test(RES, RES, samples.iter().copied(), |s, t| {
            jacobian(pd, point(s, t), n) * area / omega
        })
        .assert_pass(&format!("spherical rectangle ({what})"));
        if what != "far" {
            let uniform = chi2_test(RES, RES, samples.iter().copied(), |_, _| 1.0);
            assert!(uniform.statistic > uniform.threshold, "{what}: {uniform:?}");
        }

        let mut worst = 0.0f32;
        for u in uniform_points(20_000, 9) {
            worst = worst.max((rect.invert(rect.sample(u)) - u).abs().max_element());
        }
        eprintln!("{what}: worst |invert(sample(u)) − u| = {worst:.2e}");
        assert!(worst < 1e-4, "{what}: {worst}");
    }
}

#[test]
fn bilinear_density_chi2_and_inverse() {
    for (k, w) in [
        [1.0f32, 2.0, 3.0, 4.0],
        [0.01, 1.0, 0.5, 0.01],
        [1.0, 1.0, 1.0, 1.0],
        [0.0, 0.0, 1.0, 0.2],
    ]
    .into_iter()
    .enumerate()
    {
        let m = 200;
        let total: f64 = (0..m * m)
            .map(|i| {
                let p = Vec2::new(
                    ((i % m) as f32 + 0.5) / m as f32,
                    ((i / m) as f32 + 0.5) / m as f32,
                );
                f64::from(warp::bilinear_pdf(p, w)) / (m * m) as f64
            })
            .sum();
        assert!((total - 1.0).abs() < 1e-5, "{w:?}: ∫ p = {total}");
        let pts: Vec<Vec2> = uniform_points(N, 300 + k as u64)
            .map(|u| warp::square_to_bilinear(u, w))
            .collect();
        let mut worst = 0.0f32;
        for (u, p) in uniform_points(N, 300 + k as u64).zip(&pts) {
            assert!(
                (0.0..1.0).contains(&p.x) && (0.0..1.0).contains(&p.y),
                "{p}"
            );
            worst = worst.max((warp::bilinear_inverse(*p, w) - u).abs().max_element());
        }
        assert!(worst < 1e-4, "{w:?}: inverse off by {worst}");
        let binned = || pts.iter().map(|p| [f64::from(p.x), f64::from(p.y)]);
        let density =
            |s: f64, t: f64| f64::from(warp::bilinear_pdf(Vec2::new(s as f32, t as f32), w));
        chi2_test(RES, RES, binned(), density).assert_pass(&format!("bilinear {w:?}"));
        if w != [1.0; 4] {
            let flat = chi2_test(RES, RES, binned(), |_, _| 1.0);
            assert!(flat.statistic > flat.threshold, "{w:?}: {flat:?}");
        }
    }
}

/// The cosine-warped spherical triangle: u warped by the bilinear interpolation of the
/// receiver's cosines at the corners' images, then mapped; its density bilinear_pdf(u)/Ω, with
/// u found by the inverse map, integrates to 1 over the light and matches the samples. With
/// it, the irradiance estimator cos θ/p(ω) of a diffuse receiver is nearly constant.
#[test]
fn cosine_warped_triangle() {
    let (p, v) = (Vec3::new(0.5, 0.4, -0.5), triangles()[0].2);
    let normal = Vec3::new(0.3, 0.5, 1.0).normalize();
    let (pd, vd) = (p.as_dvec3(), d3(v));
    let n = (vd[1] - vd[0]).cross(vd[2] - vd[0]).normalize();
    let tri = SphericalTriangle::new(p, v[0], v[1], v[2]).unwrap();
    let [a, b, c] = tri.vertices();
    let w = [b, b, a, c].map(|x| normal.dot(x).max(0.01));
    let pdf = |dir: Vec3| warp::bilinear_pdf(tri.invert(dir), w) * tri.pdf();

    let m = 400;
    let mut total = 0.0;
    for i in 0..m {
        for j in 0..m {
            let (y, da) = tri_point(vd, (i as f64 + 0.5) / m as f64, (j as f64 + 0.5) / m as f64);
            let dir = (y - pd).normalize().as_vec3();
            total += f64::from(pdf(dir)) * jacobian(pd, y, n) * da / (m * m) as f64;
        }
    }
    assert!((total - 1.0).abs() < 2e-3, "∫ p dω = {total}");

    let (mut plain, mut warped) = (Vec::new(), Vec::new());
    let samples: Vec<[f64; 2]> = uniform_points(N, 400)
        .map(|u| {
            let uw = warp::square_to_bilinear(u, w);
            let dir = tri.sample(uw);
            // The density known at sampling time and the one found by inversion agree.
            let known = warp::bilinear_pdf(uw, w) * tri.pdf();
            assert!(
                (pdf(dir) / known - 1.0).abs() < 1e-2,
                "{} vs {known}",
                pdf(dir)
            );
            warped.push(f64::from(normal.dot(dir) / known));
            let d0 = tri.sample(u);
            plain.push(f64::from(normal.dot(d0) * tri.solid_angle()));
            tri_bins(on_plane(pd, dir.as_dvec3(), vd[0], n), vd).map(|x| x.clamp(0.0, 1.0))
        })
        .collect();
    chi2_test(RES, RES, samples.iter().copied(), |s, t| {
        let (y, da) = tri_point(vd, s, t);
        let dir = (y - pd).normalize().as_vec3();
        f64::from(pdf(dir)) * jacobian(pd, y, n) * da
    })
    .assert_pass("cosine-warped spherical triangle");
    let unwarped = chi2_test(RES, RES, samples.iter().copied(), |s, t| {
        let (y, da) = tri_point(vd, s, t);
        jacobian(pd, y, n) * da * f64::from(tri.pdf())
    });
    assert!(unwarped.statistic > unwarped.threshold, "{unwarped:?}");

    // Both estimate ∫ cos θ dω (Lambert's formula for the projected solid angle): same mean,
    // and the warp cuts the variance.
    let stats = |x: &[f64]| {
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (x.len() - 1) as f64;
        (mean, var)
    };
    let projected = common_projected(pd, normal.as_dvec3(), vd);
    let ((mp, vp), (mw, vw)) = (stats(&plain), stats(&warped));
    eprintln!(
        "projected solid angle {projected:.6}: plain {mp:.6} (var {vp:.3e}), warped {mw:.6} (var {vw:.3e})"
    );
    for (mean, var) in [(mp, vp), (mw, vw)] {
        assert!(
            (mean - projected).abs() < 4.0 * (var / N as f64).sqrt(),
            "{mean} vs {projected}"
        );
    }
    // The variance estimates from 2·10⁵ samples are good to well under 1 %: a 10 % reduction
    // is far beyond their noise.
    assert!(vw < 0.9 * vp, "warped variance {vw} vs plain {vp}");
}

/// ∫ n · ω dω over the spherical triangle (all above the receiver's horizon): Lambert's
/// formula Σ βᵢ n · (uᵢ × uᵢ₊₁)/|uᵢ × uᵢ₊₁| / 2 in f64.
fn common_projected(p: DVec3, n: DVec3, v: [DVec3; 3]) -> f64 {
    let u = v.map(|q| (q - p).normalize());
    let mut sum = 0.0;
    for i in 0..3 {
        let (a, b) = (u[i], u[(i + 1) % 3]);
        sum += a.dot(b).clamp(-1.0, 1.0).acos() * n.dot(a.cross(b).normalize());
    }
    0.5 * sum.abs()
}
