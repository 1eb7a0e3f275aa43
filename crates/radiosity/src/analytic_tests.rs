//! Tests for the analytic form factors against the closed forms of the sibling `closed_form`
//! module (themselves checked against numerical integration in their own tests).
//!
//! Tolerances. `point_to_polygon` works in `f64` and rounds once to `f32`: for `F ≤ 1` that is at
//! most half an `f32` ulp of 1, 6e-8. Where all coordinates are exactly representable in `f32`
//! (dyadic values like 0.75) that is the whole error, and [`EXACT_TOL`] = 2e-7 (about three ulps)
//! applies. Where coordinates are rounded (rotations, 0.3, …) each vertex moves by up to half an
//! ulp of its magnitude, ≲ 3e-7 here, and `F` moves by that over the distance to `p` times an
//! `O(1)` factor; [`ROUNDED_TOL`] = 2e-6 covers it.

use super::super::closed_form::{
    differential_to_coaxial_disk, differential_to_parallel_rectangle, parallel_rectangles,
    perpendicular_rectangles_common_edge,
};
use super::*;
use glam::{Quat, Vec3};
use std::f64::consts::PI;

const EXACT_TOL: f64 = 2e-7;
const ROUNDED_TOL: f64 = 2e-6;

/// The rectangle `o, o+u, o+u+v, o+v`: its front (right-hand normal) is `u × v`.
fn rect(o: Vec3, u: Vec3, v: Vec3) -> [Vec3; 4] {
    [o, o + u, o + u + v, o + v]
}

/// The factor from the origin with normal +z, the receiver most tests use.
fn seen(poly: &[Vec3]) -> f32 {
    point_to_polygon(Vec3::ZERO, Vec3::Z, poly)
}

fn check(what: &str, got: f32, want: f64, tol: f64) {
    let err = f64::from(got) - want;
    eprintln!("{what}: got {got:.9}, want {want:.9}, error {err:.2e}");
    assert!(err.abs() <= tol, "{what}: {got} vs {want} ({tol:e})");
}

/// Factor from the origin (normal +z) to the parallel rectangle `[x0,x1] × [y0,y1]` at height
/// `c`, by inclusion–exclusion of corner rectangles with signed extents.
fn parallel_rect_superposed(x0: f64, x1: f64, y0: f64, y1: f64, c: f64) -> f64 {
    let g = |u: f64, v: f64| {
        u.signum() * v.signum() * differential_to_parallel_rectangle(u.abs(), v.abs(), c)
    };
    g(x1, y1) - g(x0, y1) - g(x1, y0) + g(x0, y0)
}

/// Factor from the origin (normal +z) to the rectangle `{x = c, 0 ≤ y ≤ b, 0 ≤ z ≤ a}` in a
/// perpendicular plane, one corner on the foot of the element's perpendicular to it (Howell's
/// Section B, "element to a rectangle in a perpendicular plane"). Derivation:
/// `F = (1/π) ∫₀ᵇ∫₀ᵃ c z/(c²+y²+z²)² dz dy = (c/2π) ∫₀ᵇ [1/(c²+y²) − 1/(c²+a²+y²)] dy`, so
/// `F = (1/2π) [atan(b/c) − c/√(c²+a²) · atan(b/√(c²+a²))]`. Checked numerically below.
fn perpendicular_rect(a: f64, b: f64, c: f64) -> f64 {
    let d = a.hypot(c);
    ((b / c).atan() - c / d * (b / d).atan()) / (2.0 * PI)
}

#[test]
fn perpendicular_rect_helper_matches_integral() {
    // Tensor midpoint rule, 2000² cells, on a smooth integrand: error O(h²) ≈ 1e-8.
    let (a, b, c) = (0.7_f64, 1.3_f64, 0.9_f64);
    let m = 2000;
    let (hy, hz) = (b / f64::from(m), a / f64::from(m));
    let mut sum = 0.0;
    for i in 0..m {
        let y = (f64::from(i) + 0.5) * hy;
        for j in 0..m {
            let z = (f64::from(j) + 0.5) * hz;
            sum += c * z / (c * c + y * y + z * z).powi(2);
        }
    }
    let num = sum * hy * hz / PI;
    assert!((perpendicular_rect(a, b, c) - num).abs() < 1e-7);
}

#[test]
fn corner_rectangle_matches_closed_form() {
    for (a, b, c) in [
        (1.0, 1.0, 1.0),
        (2.0, 0.5, 1.0),
        (0.25, 3.0, 0.75),
        (8.0, 8.0, 0.125),
    ] {
        let poly = rect(
            Vec3::new(0.0, 0.0, c),
            Vec3::new(a, 0.0, 0.0),
            Vec3::new(0.0, b, 0.0),
        );
        let want = differential_to_parallel_rectangle(f64::from(a), f64::from(b), f64::from(c));
        check("corner", seen(&poly), want, EXACT_TOL);
        // Either winding, any normal length: same value.
        let mut rev = poly;
        rev.reverse();
        check(
            "reversed",
            point_to_polygon(Vec3::ZERO, 3.0 * Vec3::Z, &rev),
            want,
            EXACT_TOL,
        );
    }
}

#[test]
fn general_position_matches_superposition() {
    // Foot point inside (four positive corner rectangles) and outside (signed superposition).
    let cases = [
        (-0.5, 1.5, -1.0, 0.25, 1.0),
        (0.5, 2.0, -0.75, 1.25, 0.5),
        (1.0, 3.0, 2.0, 2.5, 1.5),
    ];
    for (x0, x1, y0, y1, c) in cases {
        let o = Vec3::new(x0, y0, c);
        let poly = rect(
            o,
            Vec3::new(x1 - x0, 0.0, 0.0),
            Vec3::new(0.0, y1 - y0, 0.0),
        );
        let [x0, x1, y0, y1, c] = [x0, x1, y0, y1, c].map(f64::from);
        let want = parallel_rect_superposed(x0, x1, y0, y1, c);
        check("general", seen(&poly), want, EXACT_TOL);
        // The same configuration rotated and moved: rounded coordinates.
        let q = Quat::from_axis_angle(Vec3::new(1.0, -2.0, 0.5).normalize(), 1.1);
        let t = Vec3::new(3.0, -1.0, 2.0);
        let moved = poly.map(|v| q * v + t);
        check(
            "moved",
            point_to_polygon(t, q * Vec3::Z, &moved),
            want,
            ROUNDED_TOL,
        );
    }
}

#[test]
fn coaxial_disk_from_regular_polygon() {
    // A regular 256-gon with circumradius R has area (n/2) R² sin(2π/n). Inscribed in the circle
    // of radius r it misses a relative area (2π/n)²/6 ≈ 1.0e-4, so it is bracketed by the disks
    // of radius r cos(π/n) and r (F is monotone in the region): here that bracket is 3.8e-5
    // wide. Scaled to the disk's area (R = r·√((2π/n)/sin(2π/n))) its boundary oscillates about
    // the circle by ~r(π/n)²/2 = 7.5e-5 with zero mean area, so the F error is second order,
    // ~1e-8, below the f32 tolerance.
    let n = 256;
    let (r, h) = (1.0_f64, 1.0_f64);
    let step = 2.0 * PI / f64::from(n);
    let ngon = |radius: f64| -> Vec<Vec3> {
        (0..n)
            .map(|i| {
                let (s, c) = (step * f64::from(i)).sin_cos();
                Vec3::new((radius * c) as f32, (radius * s) as f32, h as f32)
            })
            .collect()
    };
    let inscribed = point_to_polygon(Vec3::ZERO, Vec3::Z, &ngon(r));
    let lower = differential_to_coaxial_disk(r * (PI / f64::from(n)).cos(), h);
    let upper = differential_to_coaxial_disk(r, h);
    eprintln!("inscribed 256-gon {inscribed:.9} in [{lower:.9}, {upper:.9}]");
    assert!(lower - ROUNDED_TOL <= f64::from(inscribed));
    assert!(f64::from(inscribed) <= upper + ROUNDED_TOL);
    let equal_area = ngon(r * (step / step.sin()).sqrt());
    let f = point_to_polygon(Vec3::ZERO, Vec3::Z, &equal_area);
    check(
        "equal-area 256-gon",
        f,
        differential_to_coaxial_disk(r, h),
        ROUNDED_TOL,
    );
}

#[test]
fn straddling_rectangle_counts_only_its_upper_part() {
    // Receiver at the origin facing +z; a rectangle in the plane x = c reaching from z = −1.5
    // below the horizon to z = a above it. Only 0 ≤ z ≤ a is seen.
    let (a, b, c) = (0.75_f32, 1.25_f32, 0.5_f32);
    let poly = rect(
        Vec3::new(c, 0.0, -1.5),
        Vec3::new(0.0, b, 0.0),
        Vec3::new(0.0, 0.0, a + 1.5),
    );
    let want = perpendicular_rect(f64::from(a), f64::from(b), f64::from(c));
    check("straddle", seen(&poly), want, EXACT_TOL);
    // Straddling on a slant: the same rectangle seen by a receiver whose tangent plane is tilted
    // about the y axis, against the upper part cut by hand (a trapezoid) — checks the clipping
    // point, not the formula.
    let tilt = Vec3::new(0.5, 0.0, 1.0).normalize();
    let full = point_to_polygon(Vec3::ZERO, tilt, &poly);
    // Plane 0.5 x + z = 0 meets x = c at z = −c/2 for every y.
    let zc = -0.5 * c;
    let upper = rect(
        Vec3::new(c, 0.0, zc),
        Vec3::new(0.0, b, 0.0),
        Vec3::new(0.0, 0.0, a - zc),
    );
    let cut = point_to_polygon(Vec3::ZERO, tilt, &upper);
    check("slanted straddle", full, f64::from(cut), ROUNDED_TOL);
}

#[test]
fn polygon_below_the_horizon_gives_zero() {
    let below = rect(Vec3::new(-1.0, -1.0, -0.5), Vec3::X * 2.0, Vec3::Y * 2.0);
    assert_eq!(point_to_polygon(Vec3::ZERO, Vec3::Z, &below), 0.0);
    // Touching the horizon plane from below along an edge: still nothing above it.
    let touching = rect(Vec3::new(1.0, -1.0, -1.0), Vec3::Y * 2.0, Vec3::Z);
    assert_eq!(point_to_polygon(Vec3::ZERO, Vec3::Z, &touching), 0.0);
}

#[test]
fn huge_polygons_fill_the_hemisphere_or_a_lune() {
    // A square of half-size L at height 1: F = 1 − (1 + 2/π)/(2L²) + … → 1 within 1e-12.
    let l = 1e6_f32;
    let sky = rect(Vec3::new(-l, -l, 1.0), Vec3::X * 2.0 * l, Vec3::Y * 2.0 * l);
    check("hemisphere", seen(&sky), 1.0, EXACT_TOL);
    // A huge plane m·x = 1 with unit normal m tilted by θ from +z, straddling the horizon: it
    // covers the directions ω with m·ω > 0, a lune of the hemisphere whose projection on the
    // base disk is a half disk plus a half ellipse of semi-axis cos θ (signed), so
    // F = (1 + cos θ)/2. The rim missing beyond the square's edge is O(1/L) = 1e-6.
    for theta in [PI / 3.0, PI / 2.0, 0.6 * PI] {
        let (s, c) = (theta.sin() as f32, theta.cos() as f32);
        let (m, u, v) = (Vec3::new(s, 0.0, c), Vec3::new(c, 0.0, -s), Vec3::Y);
        let plane = rect(m - (u + v) * l, u * 2.0 * l, v * 2.0 * l);
        let want = (1.0 + theta.cos()) / 2.0;
        check("lune", seen(&plane), want, 1e-5);
    }
}

#[test]
fn polygons_touching_the_point_or_degenerate_give_zero() {
    let p = Vec3::ZERO;
    // In the receiver's plane, containing p, with a vertex at p, with p on an edge.
    let around = rect(Vec3::new(-1.0, -1.0, 0.0), Vec3::X * 2.0, Vec3::Y * 2.0);
    let at_vertex = rect(Vec3::ZERO, Vec3::X, Vec3::Y);
    let on_edge = rect(Vec3::new(-1.0, 0.0, 0.0), Vec3::X * 2.0, Vec3::Y);
    // Tilted out of the receiver's plane but through p: seen edge-on.
    let tilted = [
        Vec3::ZERO,
        Vec3::new(1.0, 0.0, 1.0),
        Vec3::new(0.0, 1.0, 1.0),
    ];
    let tilted_edge = [
        Vec3::new(-1.0, 0.0, 0.0),
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(0.0, 1.0, 1.0),
    ];
    for poly in [&around[..], &at_vertex, &on_edge, &tilted, &tilted_edge] {
        assert_eq!(point_to_polygon(p, Vec3::Z, poly), 0.0, "{poly:?}");
    }
    // Degenerate: collinear, too few vertices, a zero-length polygon.
    let collinear = [
        Vec3::new(0.0, 0.0, 1.0),
        Vec3::new(1.0, 1.0, 1.0),
        Vec3::new(2.0, 2.0, 1.0),
    ];
    assert_eq!(point_to_polygon(p, Vec3::Z, &collinear), 0.0);
    assert_eq!(point_to_polygon(p, Vec3::Z, &collinear[..2]), 0.0);
    assert_eq!(point_to_polygon(p, Vec3::Z, &[Vec3::Z; 4]), 0.0);
    assert_eq!(point_to_polygon(p, Vec3::Z, &[]), 0.0);
    // Repeated vertices do not change a valid polygon's factor.
    let square = rect(Vec3::new(0.0, 0.0, 1.0), Vec3::X, Vec3::Y);
    let doubled = [
        square[0], square[1], square[1], square[2], square[3], square[3],
    ];
    let (f, g) = (
        point_to_polygon(p, Vec3::Z, &square),
        point_to_polygon(p, Vec3::Z, &doubled),
    );
    assert!((f - g).abs() <= 6e-8, "{f} vs {g}");
    // Invalid input.
    assert!(point_to_polygon(p, Vec3::ZERO, &square).is_nan());
    assert!(point_to_polygon(Vec3::NAN, Vec3::Z, &square).is_nan());
}

/// Prints the error of `polygon_to_polygon` against `want` for a sequence of `points` and returns
/// the error at [`DEFAULT_POINTS`].
fn convergence(what: &str, receiver: &[Vec3], emitter: &[Vec3], want: f64) -> f64 {
    let mut at_default = f64::NAN;
    for points in [1, 2, 4, 8, 16, 32, 64] {
        let err = f64::from(polygon_to_polygon(receiver, emitter, points)) - want;
        eprintln!("{what}: points = {points:2}: error {err:+.3e}");
        if points == DEFAULT_POINTS {
            at_default = err;
        }
    }
    at_default
}

#[test]
fn polygon_to_polygon_parallel_rectangles() {
    // Receiver at z = 0 facing +z; emitter at z = c wound to face −z.
    for (a, b, c) in [(1.0_f32, 1.0_f32, 1.0_f32), (1.0, 1.5, 0.5)] {
        let receiver = rect(Vec3::ZERO, Vec3::X * a, Vec3::Y * b);
        let emitter = rect(Vec3::new(0.0, 0.0, c), Vec3::Y * b, Vec3::X * a);
        let want = parallel_rectangles(f64::from(a), f64::from(b), f64::from(c));
        let err = convergence(
            &format!("parallel {a}×{b} at {c}"),
            &receiver,
            &emitter,
            want,
        );
        // Analytic integrand, geometric convergence: measured 4e-9 and 1e-7 at the default.
        assert!(err.abs() < 1e-6, "error {err:e}");
    }
}

#[test]
fn polygon_to_polygon_perpendicular_common_edge() {
    // Receiver (floor, width w) in z = 0 facing +z; emitter (wall, height h) in x = 0 facing +x;
    // common edge of length l along y.
    for (l, w, h) in [(1.0_f32, 1.0_f32, 1.0_f32), (2.0, 1.0, 0.5)] {
        let receiver = rect(Vec3::ZERO, Vec3::X * w, Vec3::Y * l);
        let emitter = rect(Vec3::ZERO, Vec3::Y * l, Vec3::Z * h);
        let want = perpendicular_rectangles_common_edge(f64::from(l), f64::from(w), f64::from(h));
        let err = convergence(
            &format!("common edge l={l} w={w} h={h}"),
            &receiver,
            &emitter,
            want,
        );
        // The integrand is bounded but its derivatives are singular at the ends of the shared
        // edge; convergence is about points⁻⁴ and the measured error at the default is 7e-7
        // and 1.9e-5. The bound is the 1e-4 that DEFAULT_POINTS is chosen to meet.
        assert!(err.abs() < 1e-4, "error {err:e}");
        // The wall extended below the floor's plane: the part below is clipped away, so the
        // factor is unchanged (same integrand, same quadrature, up to rounding).
        let deep = rect(Vec3::new(0.0, 0.0, -0.5), Vec3::Y * l, Vec3::Z * (h + 0.5));
        let (f, g) = (
            polygon_to_polygon(&receiver, &emitter, DEFAULT_POINTS),
            polygon_to_polygon(&receiver, &deep, DEFAULT_POINTS),
        );
        assert!((f - g).abs() <= 1e-7, "{f} vs {g}");
        // The floor extended behind the wall (x < 0): that part receives nothing, so the factor
        // is diluted by the area ratio w/(w + 0.5).
        let long = rect(Vec3::new(-0.5, 0.0, 0.0), Vec3::X * (w + 0.5), Vec3::Y * l);
        let diluted = want * f64::from(w) / f64::from(w + 0.5);
        let got = f64::from(polygon_to_polygon(&long, &emitter, DEFAULT_POINTS));
        assert!((got - diluted).abs() < 1e-4, "{got} vs {diluted}");
    }
}

#[test]
fn polygon_to_polygon_is_reciprocal() {
    // Two unequal rectangles in general position, facing each other: a 1 × 2 floor and a
    // 0.5 × 1.5 panel tilted by 30° above it, offset sideways.
    let floor = rect(Vec3::ZERO, Vec3::X, Vec3::Y * 2.0);
    let q = Quat::from_rotation_y(std::f32::consts::FRAC_PI_6);
    let panel = rect(
        Vec3::new(0.3, 0.2, 0.8),
        q * (Vec3::Y * 1.5),
        q * (Vec3::X * 0.5),
    );
    let (a1, a2) = (2.0, 0.75);
    for points in [1, 2, 4, 8, 16] {
        let f12 = f64::from(polygon_to_polygon(&floor, &panel, points));
        let f21 = f64::from(polygon_to_polygon(&panel, &floor, points));
        let rel = (a1 * f12 - a2 * f21) / (a1 * f12);
        eprintln!(
            "reciprocity, points = {points}: F12 {f12:.7}, F21 {f21:.7}, rel. diff {rel:+.2e}"
        );
        if points == DEFAULT_POINTS {
            // Both directions converge geometrically (analytic integrands); measured 3.3e-6.
            assert!(rel.abs() < 1e-5, "{rel:e}");
        }
    }
}

#[test]
fn polygon_to_polygon_is_reciprocal_when_planes_cut_each_other() {
    // A panel leaning at 60° whose plane cuts the floor's plane along x = 0.6, the panel itself
    // starting 0.2 above that line: the floor at x < 0.6 is behind the panel and receives
    // nothing, and the panel's tangent planes cut the floor. The integrands are continuous (a
    // point on the panel's plane sees it edge-on), but the panel's lower edge 0.2 above the
    // floor makes F₁₂'s integrand steep there, so convergence is slower than in the last test.
    let floor = rect(Vec3::ZERO, Vec3::X, Vec3::Y * 2.0);
    let up = Vec3::new(0.5, 0.0, 0.866_025_4);
    let panel = rect(Vec3::new(0.6, 0.5, 0.0) + up * 0.2, Vec3::Y, up);
    let (a1, a2) = (2.0, 1.0);
    for points in [1, 2, 4, 8, 16, 32] {
        let f12 = f64::from(polygon_to_polygon(&floor, &panel, points));
        let f21 = f64::from(polygon_to_polygon(&panel, &floor, points));
        let rel = (a1 * f12 - a2 * f21) / (a1 * f12);
        eprintln!(
            "cut reciprocity, points = {points}: F12 {f12:.7}, F21 {f21:.7}, rel. diff {rel:+.2e}"
        );
        // Measured: 2e-3 at the default 8, 3e-5 at 16, 1e-7 at 32.
        if points == 16 {
            assert!(rel.abs() < 1e-4, "{rel:e}");
        }
    }
}

#[test]
fn polygon_to_polygon_is_one_sided_and_handles_degenerates() {
    let receiver = rect(Vec3::ZERO, Vec3::X, Vec3::Y);
    let facing = rect(Vec3::Z, Vec3::Y, Vec3::X);
    let away = rect(Vec3::Z, Vec3::X, Vec3::Y);
    assert!(polygon_to_polygon(&receiver, &facing, 4) > 0.19);
    assert_eq!(polygon_to_polygon(&receiver, &away, 4), 0.0, "faces away");
    let below = rect(-Vec3::Z, Vec3::X, Vec3::Y);
    assert_eq!(polygon_to_polygon(&receiver, &below, 4), 0.0, "behind");
    let mut flipped = receiver;
    flipped.reverse();
    assert_eq!(
        polygon_to_polygon(&flipped, &facing, 4),
        0.0,
        "receiver flipped"
    );
    let line = [Vec3::ZERO, Vec3::X, Vec3::X * 2.0];
    assert_eq!(polygon_to_polygon(&line, &facing, 4), 0.0);
    assert_eq!(polygon_to_polygon(&receiver, &line, 4), 0.0);
    assert_eq!(
        polygon_to_polygon(&receiver, &facing, 0),
        polygon_to_polygon(&receiver, &facing, 1)
    );
    // A triangle receiver: half the square, by symmetry of the opposed squares about the
    // diagonal its factor equals the square's.
    let tri = [receiver[0], receiver[1], receiver[2]];
    let (ft, fs) = (
        polygon_to_polygon(&tri, &facing, 32),
        polygon_to_polygon(&receiver, &facing, 32),
    );
    assert!((ft - fs).abs() < 1e-5, "{ft} vs {fs}");
}

/// The contour sums' arctangent against `f64::atan2`: the fit's relative error (≤ 1.0e-7, so
/// ≤ 8e-8 rad below π/4), the polynomial's `f32` rounding (a few ulps of ≤ π/4, ≤ 2e-7) and the
/// reflection's one rounding near π (half an ulp of π, 1.2e-7) stay under 5e-7.
#[test]
fn angle_matches_atan2() {
    let mut worst = 0.0_f64;
    for i in 0..=400 {
        for j in -400..=400 {
            for scale in [1e-6_f32, 1.0, 3e5] {
                let (y, x) = (scale * i as f32 / 400.0, scale * j as f32 / 400.0);
                let want = f64::from(y).atan2(f64::from(x));
                let got = f64::from(angle(y, x));
                worst = worst.max((got - want).abs());
            }
        }
    }
    eprintln!("angle: worst error {worst:.2e} rad");
    assert!(worst <= 5e-7, "{worst}");
    assert_eq!(angle(0.0, 0.0), 0.0);
}

/// The `f32` routine against the closed forms (its product rule over a quad converges like the
/// fan rule, so the `f64` routine's bounds at 8 points apply), against the `f64` routine in
/// general position, both at 16 points (converged: what differs is the `f32` contour sums'
/// rounding, about 10⁻⁶ relative), and bit-equal to it
/// where it falls back (planes that cut the polygons).
#[test]
fn polygon_to_polygon_f32_matches_f64() {
    let receiver = rect(Vec3::ZERO, Vec3::X, Vec3::Y);
    let emitter = rect(Vec3::Z, Vec3::Y, Vec3::X);
    let got = f64::from(polygon_to_polygon_f32(&receiver, &emitter, 8));
    let want = parallel_rectangles(1.0, 1.0, 1.0);
    assert!((got - want).abs() < 1e-6, "parallel: {got} vs {want}");
    let wall = rect(Vec3::ZERO, Vec3::Y, Vec3::Z);
    let got = f64::from(polygon_to_polygon_f32(&receiver, &wall, 8));
    let want = perpendicular_rectangles_common_edge(1.0, 1.0, 1.0);
    assert!((got - want).abs() < 1e-4, "common edge: {got} vs {want}");
    let mut rng = strahl_sampling::Pcg32::new(7, 1);
    let mut u = || rng.next_f32();
    let mut compared = 0;
    for _ in 0..400 {
        let tilt =
            Quat::from_rotation_x(0.3 * (u() - 0.5)) * Quat::from_rotation_y(0.3 * (u() - 0.5));
        let r = rect(
            Vec3::new(u(), u(), 0.0),
            Vec3::X * (0.2 + u()),
            Vec3::Y * (0.2 + u()),
        );
        let o = Vec3::new(2.0 * u() - 1.0, 2.0 * u() - 1.0, 0.3 + 2.0 * u());
        let e = rect(
            o,
            tilt * Vec3::Y * (0.2 + u()),
            tilt * Vec3::X * (0.2 + u()),
        );
        let tri = [e[0], e[1], e[2]];
        for emitter in [&e[..], &tri[..]] {
            let fast = f64::from(polygon_to_polygon_f32(&r, emitter, 16));
            let exact = f64::from(polygon_to_polygon(&r, emitter, 16));
            assert!(
                (fast - exact).abs() <= 1e-5 * exact + 1e-7,
                "{r:?} → {emitter:?}: {fast} vs {exact}"
            );
            compared += 1;
        }
    }
    assert_eq!(compared, 800);
    // A wall reaching below the floor's plane: clipped, by the f64 routine.
    let deep = rect(Vec3::new(0.3, 0.0, -0.5), Vec3::Y, Vec3::Z);
    assert_eq!(
        polygon_to_polygon_f32(&receiver, &deep, 4),
        polygon_to_polygon(&receiver, &deep, 4)
    );
}
