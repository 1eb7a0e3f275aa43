//! The spherical warps (Arvo's triangle, Ureña's rectangle) and the bilinear warp composed
//! before them, against ground truth: (a) the solid angle against an independent f64 formula
//! and the density's integral over the light's area, (b) χ² of 2 × 10⁵ samples binned on the
//! light's surface against the density that solid-angle sampling induces there,
//! p(ω) cos θ_y / r², (c) the inverse maps back to u, (d) wrong densities are rejected, and
//! (e) the f32 maps against the same maps in f64, over solid angles from 10⁻⁸ to nearly 2π:
//! the measurement behind `MIN_SOLID_ANGLE` and `MAX_SOLID_ANGLE` of both maps.

mod common;

use common::{chi2_test, uniform_points};
use glam::{DVec3, Vec2, Vec3};
use strahl_sampling::warp::{self, SphericalRectangle, SphericalTriangle};

const N: usize = 200_000;
const RES: usize = 20;

/// The solid angle of the triangle `v` from `p` by Girard's theorem in f64 (angle sum − π),
/// independent of the f32 code's Van Oosterom–Strackee formula.
fn girard(p: DVec3, v: [DVec3; 3]) -> f64 {
    let u = v.map(|q| (q - p).normalize());
    let angle = |a: DVec3, b: DVec3, c: DVec3| {
        let (n1, n2) = (a.cross(b).normalize(), a.cross(c).normalize());
        n1.dot(n2).clamp(-1.0, 1.0).acos()
    };
    angle(u[0], u[1], u[2]) + angle(u[1], u[2], u[0]) + angle(u[2], u[0], u[1])
        - std::f64::consts::PI
}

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

// ---------------------------------------------------------------------------------------------
// f32 against f64: where the maps are accurate

/// Arvo's map in f64, written from the paper: the reference for the f32 map (with the same
/// choice of the longest side as AC).
fn arvo64(p: DVec3, v: [DVec3; 3], u: [f64; 2]) -> DVec3 {
    let [a, b, c] = v.map(|q| (q - p).normalize());
    let (ab, bc, ca) = (
        (a - b).length_squared(),
        (b - c).length_squared(),
        (c - a).length_squared(),
    );
    let (a, b, c) = if ab >= bc && ab >= ca {
        (b, c, a)
    } else if bc >= ca {
        (c, a, b)
    } else {
        (a, b, c)
    };
    let alpha = {
        let (n1, n2) = (a.cross(b).normalize(), a.cross(c).normalize());
        n1.dot(n2).clamp(-1.0, 1.0).acos()
    };
    let area = u[0] * girard(p, v);
    let _ = &v;
    let (s, t) = (area - alpha).sin_cos();
    let (uu, vv) = (t - alpha.cos(), s + alpha.sin() * a.dot(b));
    let q = (((vv * t - uu * s) * alpha.cos() - vv) / ((vv * s + uu * t) * alpha.sin()))
        .clamp(-1.0, 1.0);
    let cp = q * a + (1.0 - q * q).max(0.0).sqrt() * (c - c.dot(a) * a).normalize();
    let z = 1.0 - u[1] * (1.0 - cp.dot(b));
    z * b + (1.0 - z * z).max(0.0).sqrt() * (cp - cp.dot(b) * b).normalize()
}

/// For the unit right triangle seen from heights h above the point (0.25, 0.25) of its
/// plane: Ω, and the largest angular error of the f32 map against f64 over 4000 u, relative
/// to the triangle's angular size √Ω.
fn triangle_accuracy(h: f64) -> (f64, f64) {
    let v = [
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(1.0, 0.0, 0.0),
        DVec3::new(0.0, 1.0, 0.0),
    ];
    let p = DVec3::new(0.25, 0.25, h);
    let omega = girard(p, v);
    let (p32, v32) = (p.as_vec3(), v.map(|x| x.as_vec3()));
    let tri = SphericalTriangle::new(p32, v32[0], v32[1], v32[2]).unwrap();
    let mut worst = 0.0f64;
    for u in uniform_points(4000, 11) {
        let w32 = tri.sample(u).as_dvec3();
        // The f32 inputs as the f32 map sees them.
        let w64 = arvo64(
            p32.as_dvec3(),
            v32.map(|x| x.as_dvec3()),
            [f64::from(u.x), f64::from(u.y)],
        );
        worst = worst.max(w32.normalize().cross(w64).length() / omega.sqrt());
    }
    (omega, worst)
}

#[test]
fn f32_accuracy_across_solid_angles() {
    eprintln!("| h | Ω (sr) | worst angular error / √Ω |");
    let mut rows = Vec::new();
    for h in [
        1e4, 3e3, 1e3, 3e2, 100.0, 30.0, 10.0, 3.0, 1.0, 0.3, 0.1, 0.05, 0.03, 0.01, 3e-3, 1e-3,
        3e-4,
    ] {
        let (omega, err) = triangle_accuracy(h);
        eprintln!("| {h:e} | {omega:.3e} | {err:.2e} |");
        rows.push((omega, err));
    }
    // Inside the range the renderers use, the f32 map is within 10⁻⁴ of the triangle's size.
    let range = f64::from(SphericalTriangle::MIN_SOLID_ANGLE)
        ..=f64::from(SphericalTriangle::MAX_SOLID_ANGLE);
    for &(omega, err) in &rows {
        if range.contains(&omega) {
            assert!(err < 1e-4, "Ω = {omega:e}: relative error {err:e}");
        }
    }
}

/// Ureña's map in f64, written from the paper: the reference for the f32 map. The
/// rectangle is [x₀, x₁] × [y₀, y₁] at height z₀ < 0 in its own frame, seen from the origin.
fn urena64(r: [f64; 5], u: [f64; 2]) -> DVec3 {
    let [x0, x1, y0, y1, z0] = r;
    let v = [
        DVec3::new(x0, y0, z0),
        DVec3::new(x1, y0, z0),
        DVec3::new(x1, y1, z0),
        DVec3::new(x0, y1, z0),
    ];
    let n: Vec<DVec3> = (0..4)
        .map(|i| v[i].cross(v[(i + 1) % 4]).normalize())
        .collect();
    let g: Vec<f64> = (0..4)
        .map(|i| (-n[i]).dot(n[(i + 1) % 4]).clamp(-1.0, 1.0).acos())
        .collect();
    let (b0, b1) = (n[0].z, n[2].z);
    let k = std::f64::consts::TAU - g[2] - g[3];
    let s = g[0] + g[1] + g[2] + g[3] - std::f64::consts::TAU;
    let au = u[0] * s + k;
    let fu = (au.cos() * b0 - b1) / au.sin();
    let cu = (1.0 / (fu * fu + b0 * b0).sqrt()).copysign(fu);
    let xu = (-(cu * z0) / (1.0 - cu * cu).sqrt()).clamp(x0, x1);
    let d = (xu * xu + z0 * z0).sqrt();
    let h0 = y0 / (d * d + y0 * y0).sqrt();
    let h1 = y1 / (d * d + y1 * y1).sqrt();
    let hv = h0 + u[1] * (h1 - h0);
    DVec3::new(xu, (hv * d / (1.0 - hv * hv).sqrt()).clamp(y0, y1), z0)
}

/// For the unit square seen from heights h above its point (0.3, 0.4): Ω, and the largest
/// position error of the f32 map against f64 over 4000 u, relative to the square's size as
/// seen from p (the angular error over √Ω).
fn rectangle_accuracy(h: f64) -> (f64, f64) {
    let p = DVec3::new(0.3, 0.4, h);
    let r = SphericalRectangle::new(p.as_vec3(), Vec3::ZERO, Vec3::X, Vec3::Y).unwrap();
    let local = [-0.3, 0.7, -0.4, 0.6, -h];
    let omega = f64::from(r.solid_angle());
    let mut worst = 0.0f64;
    for u in uniform_points(4000, 13) {
        let y32 = r.sample(u).as_dvec3() - p;
        let y64 = urena64(local, [f64::from(u.x), f64::from(u.y)]);
        worst = worst.max(y32.normalize().cross(y64.normalize()).length() / omega.sqrt());
    }
    (omega, worst)
}

#[test]
fn f32_rectangle_accuracy_across_solid_angles() {
    eprintln!("| h | Ω (sr) | worst angular error / √Ω |");
    let range = f64::from(SphericalRectangle::MIN_SOLID_ANGLE)
        ..=f64::from(SphericalRectangle::MAX_SOLID_ANGLE);
    for h in [
        1e4, 3e3, 1e3, 3e2, 100.0, 30.0, 20.0, 10.0, 3.0, 1.0, 0.3, 0.1, 0.03, 0.01, 3e-3, 1e-3,
        3e-4,
    ] {
        let (omega, err) = rectangle_accuracy(h);
        eprintln!("| {h:e} | {omega:.3e} | {err:.2e} |");
        if range.contains(&omega) {
            assert!(err < 1e-4, "Ω = {omega:e}: relative error {err:e}");
        }
    }
}
/// Grazing and near-edge points, where the maps' worst f32 position errors (up to 10⁻² rad
/// at the ends of the rectangle's x range, where the density is tiny) live: the maps still
/// integrate. A 2000 × 2000 midpoint rule over u of (n · ω) Ω, the projected solid angle
/// that uniform sampling estimates, matches Lambert's formula in f64 to 10⁻⁴.
#[test]
fn maps_integrate_the_cosine_at_grazing_points() {
    let square = [DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y];
    let cases = [
        ("above the edge", DVec3::new(0.5, 0.0, 1e-3), -DVec3::Z),
        (
            "beside the edge, perpendicular",
            DVec3::new(0.5, -1e-3, 1e-3),
            DVec3::Y,
        ),
        (
            "beside the corner",
            DVec3::new(-1e-3, -1e-3, 1e-3),
            DVec3::new(1.0, 1.0, -0.5).normalize(),
        ),
        (
            "grazing, far",
            DVec3::new(3.0, 0.5, 1e-2),
            DVec3::new(-1.0, 0.0, -0.2).normalize(),
        ),
    ];
    let m = 2000;
    let grid = || {
        (0..m * m).map(move |k| {
            Vec2::new(
                ((k % m) as f32 + 0.5) / m as f32,
                ((k / m) as f32 + 0.5) / m as f32,
            )
        })
    };
    for (what, p, n) in cases {
        let exact = common_projected_clipped(p, n, &square);
        let (p32, n32) = (p.as_vec3(), n.as_vec3());
        let r = SphericalRectangle::new(p32, Vec3::ZERO, Vec3::X, Vec3::Y).unwrap();
        let rect: f64 = grid()
            .map(|u| f64::from(n32.dot((r.sample(u) - p32).normalize()).max(0.0) * r.solid_angle()))
            .sum::<f64>()
            / (m * m) as f64;
        let v = square.map(|x| x.as_vec3());
        let tris = [
            SphericalTriangle::new(p32, v[0], v[1], v[2]).unwrap(),
            SphericalTriangle::new(p32, v[0], v[2], v[3]).unwrap(),
        ];
        let tri: f64 = tris
            .iter()
            .map(|t| {
                grid()
                    .map(|u| f64::from(n32.dot(t.sample(u)).max(0.0) * t.solid_angle()))
                    .sum::<f64>()
                    / (m * m) as f64
            })
            .sum();
        eprintln!(
            "{what}: rectangle {:.2e}, triangles {:.2e} relative to {exact:.6}",
            rect / exact - 1.0,
            tri / exact - 1.0
        );
        assert!(
            (rect / exact - 1.0).abs() < 1e-4 && (tri / exact - 1.0).abs() < 1e-4,
            "{what}"
        );
    }
}

/// ∫ max(0, n · ω) dω over the polygon `v` seen from `p`: the polygon clipped to the upper
/// hemisphere of n, then Lambert's formula (f64).
fn common_projected_clipped(p: DVec3, n: DVec3, v: &[DVec3]) -> f64 {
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
