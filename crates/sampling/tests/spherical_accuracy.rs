//! The spherical maps in f32 against the same maps in f64, over solid angles from 10⁻⁸ to
//! nearly 2π: the measurement behind `MIN_SOLID_ANGLE` and `MAX_SOLID_ANGLE` of both maps,
//! and their integration of the cosine at grazing and near-edge points.

mod common;

use common::{girard, uniform_points};
use glam::{DVec3, Vec2, Vec3};
use strahl_sampling::warp::{SphericalRectangle, SphericalTriangle};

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
