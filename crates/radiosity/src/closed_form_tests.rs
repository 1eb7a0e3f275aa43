//! Tests for the closed forms: each against an independent numerical integration of the
//! form-factor kernel `cos θ₁ cos θ₂ / (π s²)`, against published tabulated values, and against
//! its limits.
//!
//! The integrations reduce the kernel analytically only by elementary, re-derived steps (stated at
//! each helper) to a smooth 1-D or 2-D integrand, then use composite Simpson's rule, whose error
//! is `O(h⁴)`. With the grid sizes below that is below 1e-11, so a tolerance of 1e-9 on the
//! comparison leaves a wide margin while still catching any wrong term in a formula (a wrong
//! coefficient or exponent moves the value by far more than 1e-9).

use super::*;

/// Composite Simpson's rule on `[a, b]` with `n` (even) intervals.
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    assert!(n >= 2 && n.is_multiple_of(2));
    let h = (b - a) / n as f64;
    let mut sum = f(a) + f(b);
    for i in 1..n {
        let w = if i % 2 == 1 { 4.0 } else { 2.0 };
        sum += w * f(a + h * i as f64);
    }
    sum * h / 3.0
}

/// Tensor-product Simpson on `[0, a] × [0, b]`.
fn simpson2(f: impl Fn(f64, f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    simpson(|x| simpson(|y| f(x, y), 0.0, b, n), 0.0, a, n)
}

/// `F` from a point at height `c` above a corner of an `a × b` rectangle: the kernel is
/// `cos θ₁ cos θ₂/(π s²) = c²/(π (x²+y²+c²)²)` over the rectangle.
fn numeric_differential_rectangle(a: f64, b: f64, c: f64) -> f64 {
    simpson2(
        |x, y| c * c / (PI * (x * x + y * y + c * c).powi(2)),
        a,
        b,
        400,
    )
}

/// Identical opposed `a × b` rectangles at distance `c`. The kernel depends only on the offsets
/// `u = x′ − x`, `v = y′ − y`, and `∫₀ᵃ∫₀ᵃ g(x′ − x) dx dx′ = ∫₋ₐᵃ (a − |u|) g(u) du`, so
/// `A₁F₁₂ = (4/π) ∫₀ᵃ∫₀ᵇ (a−u)(b−v) c² / (u²+v²+c²)² du dv` (the integrand is even in `u`, `v`).
fn numeric_parallel_rectangles(a: f64, b: f64, c: f64) -> f64 {
    let k = |u: f64, v: f64| (a - u) * (b - v) * c * c / (u * u + v * v + c * c).powi(2);
    4.0 / PI * simpson2(k, a, b, 400) / (a * b)
}

/// Rectangle 1 = `[0,w] × [0,l]` in the plane `z = 0` (normal `+z`), rectangle 2 =
/// `{x = 0, 0 ≤ y ≤ l, 0 ≤ z ≤ h}` (normal `+x`). For points `(x, y, 0)` and `(0, y′, z)`,
/// `cos θ₁ = z/s`, `cos θ₂ = x/s`, `s² = x² + z² + t²`, `t = y′ − y`, so
/// `A₁F₁₂ = (1/π) ∫∫ x z g(x²+z²) dx dz` with `g(q) = ∫₋ₗˡ (l − |t|)/(q + t²)² dt`.
/// From `∫ dt/(q+t²)² = t/(2q(q+t²)) + atan(t/√q)/(2q^{3/2})` and
/// `∫ t dt/(q+t²)² = −1/(2(q+t²))`, the rational parts cancel and `g(q) = l atan(l/√q)/q^{3/2}`.
/// In polar coordinates `x = ρ cos φ`, `z = ρ sin φ` the integrand becomes
/// `l cos φ sin φ atan(l/ρ)`, and `∫₀^P atan(l/ρ) dρ = P atan(l/P) + (l/2) ln(1 + P²/l²)`, so
/// `A₁F₁₂ = (l/π) ∫₀^{π/2} cos φ sin φ [P atan(l/P) + (l/2) ln(1+P²/l²)] dφ` with
/// `P(φ) = min(w/cos φ, h/sin φ)`: smooth on each side of the kink `φ₀ = atan2(h, w)`.
fn numeric_perpendicular(l: f64, w: f64, h: f64) -> f64 {
    let inner = |phi: f64| {
        let (s, c) = phi.sin_cos();
        let p = if c * h >= s * w { w / c } else { h / s };
        c * s * (p * (l / p).atan() + 0.5 * l * (p * p / (l * l)).ln_1p())
    };
    let phi0 = h.atan2(w);
    let i = simpson(inner, 0.0, phi0, 2000) + simpson(inner, phi0, PI / 2.0, 2000);
    l / PI * i / (l * w)
}

/// Coaxial disks: a ring of radius `ρ` on disk 1 and a point `(σ, ψ)` on disk 2 are
/// `s² = h² + ρ² + σ² − 2ρσ cos ψ` apart, the kernel is `h²/(π s⁴)`, and
/// `∫₀^{2π} dψ/(A − B cos ψ)² = 2πA/(A² − B²)^{3/2}`, so
/// `F₁₂ = (4/r₁²) ∫₀^{r₁}∫₀^{r₂} ρ σ h² A / (A² − B²)^{3/2} dσ dρ`, `A = h²+ρ²+σ²`, `B = 2ρσ`.
fn numeric_disks(r1: f64, r2: f64, h: f64) -> f64 {
    let k = |rho: f64, sig: f64| {
        let a = h * h + rho * rho + sig * sig;
        let b = 2.0 * rho * sig;
        rho * sig * h * h * a / (a * a - b * b).powf(1.5)
    };
    4.0 / (r1 * r1) * simpson2(k, r1, r2, 400)
}

/// Tolerance against the Simpson integrations above (their error is below 1e-11).
const NUMERIC_TOL: f64 = 1e-9;

fn assert_close(what: &str, got: f64, want: f64, tol: f64) {
    eprintln!(
        "{what}: closed form {got:.12}, reference {want:.12}, error {:.3e}",
        got - want
    );
    assert!(
        (got - want).abs() <= tol,
        "{what}: {got} vs {want} (tolerance {tol})"
    );
}

#[test]
fn differential_to_coaxial_disk_matches_integral_and_limits() {
    for (r, h) in [(1.0, 1.0), (0.3, 2.0), (5.0, 0.5)] {
        // Rings of radius σ: F = (1/π) ∫ 2πσ h²/(h²+σ²)² dσ.
        let num = simpson(|s| 2.0 * s * h * h / (h * h + s * s).powi(2), 0.0, r, 4000);
        assert_close(
            "dA→disk",
            differential_to_coaxial_disk(r, h),
            num,
            NUMERIC_TOL,
        );
    }
    assert_eq!(differential_to_coaxial_disk(0.0, 1.0), 0.0);
    assert_eq!(differential_to_coaxial_disk(1.0, 0.0), 1.0);
    assert!(differential_to_coaxial_disk(-1.0, 1.0).is_nan());
}

#[test]
fn disk_to_disk_matches_integral_published_value_and_limits() {
    for (r1, r2, h) in [(1.0, 1.0, 1.0), (0.5, 2.0, 1.5), (2.0, 0.7, 0.8)] {
        let num = numeric_disks(r1, r2, h);
        assert_close(
            "disk→disk",
            disk_to_coaxial_parallel_disk(r1, r2, h),
            num,
            NUMERIC_TOL,
        );
    }
    // Published example (Siegel & Howell, as tabulated by EES F3D_3): r₁ = 0.1, r₂ = 0.2,
    // h = 0.5 → 0.1339 (four digits, so tolerance 5e-5).
    assert_close(
        "disk→disk table",
        disk_to_coaxial_parallel_disk(0.1, 0.2, 0.5),
        0.1339,
        5e-5,
    );
    // Small source disk → the differential factor; touching disks → min(1, r₂²/r₁²).
    let (small, diff) = (disk_to_coaxial_parallel_disk(1e-6, 1.0, 1.0), 0.5);
    assert_close("r₁ → 0", small, diff, 1e-12);
    assert_close(
        "h = 0, r₂ > r₁",
        disk_to_coaxial_parallel_disk(1.0, 2.0, 0.0),
        1.0,
        1e-15,
    );
    assert_close(
        "h = 0, r₂ < r₁",
        disk_to_coaxial_parallel_disk(2.0, 1.0, 0.0),
        0.25,
        1e-15,
    );
    // The catalogue's form, evaluated naively, agrees where it does not cancel.
    let (r1, r2, h) = (0.8_f64, 1.3_f64, 0.6_f64);
    let (big1, big2) = (r1 / h, r2 / h);
    let x = 1.0 + (1.0 + big2 * big2) / (big1 * big1);
    let naive = 0.5 * (x - (x * x - 4.0 * (big2 / big1).powi(2)).sqrt());
    assert_close(
        "catalogue form",
        disk_to_coaxial_parallel_disk(r1, r2, h),
        naive,
        1e-14,
    );
}

#[test]
fn differential_to_parallel_rectangle_matches_integral_and_limits() {
    for (a, b, c) in [(1.0, 1.0, 1.0), (2.0, 0.5, 1.0), (0.3, 3.0, 0.7)] {
        let num = numeric_differential_rectangle(a, b, c);
        assert_close(
            "dA→rect",
            differential_to_parallel_rectangle(a, b, c),
            num,
            NUMERIC_TOL,
        );
    }
    // On the plane (c = 0) the corner rectangle fills a quarter of the hemisphere.
    assert_close(
        "c = 0",
        differential_to_parallel_rectangle(1.0, 2.0, 0.0),
        0.25,
        1e-15,
    );
    // Far away: F → ab/(π c²).
    let far = differential_to_parallel_rectangle(1.0, 1.0, 1e3);
    assert_close("far", far, 1.0 / (PI * 1e6), 1e-12);
    assert_eq!(differential_to_parallel_rectangle(0.0, 1.0, 1.0), 0.0);
}

#[test]
fn parallel_rectangles_matches_integral_and_published_values() {
    for (a, b, c) in [(1.0, 1.0, 1.0), (1.0, 1.5, 0.5), (0.4, 2.5, 1.2)] {
        let num = numeric_parallel_rectangles(a, b, c);
        assert_close("rect∥rect", parallel_rectangles(a, b, c), num, NUMERIC_TOL);
    }
    // Published: unit squares a unit apart ≈ 0.1998 (Howell C-11 table), and a = 1, b = 1.5,
    // c = 0.5 → 0.4756 (EES F3D_1 example, four digits).
    assert_close(
        "C-11 table",
        parallel_rectangles(1.0, 1.0, 1.0),
        0.1998,
        5e-5,
    );
    assert_close("F3D_1", parallel_rectangles(1.0, 1.5, 0.5), 0.4756, 5e-5);
    // Limits: close plates → 1; small plates → XY/π (relative error O(X² + Y²) = 2e-4 here).
    assert!(parallel_rectangles(1.0, 1.0, 1e-4) > 0.999);
    let tiny = parallel_rectangles(1e-2, 1e-2, 1.0);
    assert!((tiny / (1e-4 / PI) - 1.0).abs() < 1e-3, "{tiny}");
}

#[test]
fn perpendicular_rectangles_matches_integral_and_published_values() {
    for (l, w, h) in [
        (1.0, 1.0, 1.0),
        (2.0, 1.0, 0.5),
        (0.5, 1.5, 3.0),
        (1.0, 0.1, 4.0),
    ] {
        let num = numeric_perpendicular(l, w, h);
        let f = perpendicular_rectangles_common_edge(l, w, h);
        assert_close("rect⟂rect", f, num, NUMERIC_TOL);
        // Reciprocity: A₁F₁₂ = A₂F₂₁.
        let back = perpendicular_rectangles_common_edge(l, h, w);
        assert_close("reciprocity", l * w * f, l * h * back, 1e-14);
    }
    // Published: unit squares sharing an edge ≈ 0.2000 (Howell C-14 table).
    assert_close(
        "C-14 table",
        perpendicular_rectangles_common_edge(1.0, 1.0, 1.0),
        0.2,
        5e-5,
    );
    // Long rectangles (l → ∞) tend to the 2-D crossed-strings result of Hottel,
    // F₁₂ = (w + h − √(w² + h²)) / (2w); end effects are O(w/l) = 1e-4 here.
    let (w, h) = (1.0_f64, 2.0_f64);
    let crossed = (w + h - w.hypot(h)) / (2.0 * w);
    assert_close(
        "l → ∞",
        perpendicular_rectangles_common_edge(1e4, w, h),
        crossed,
        1e-3,
    );
    assert_eq!(perpendicular_rectangles_common_edge(1.0, 1.0, 0.0), 0.0);
}
