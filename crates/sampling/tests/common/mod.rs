//! Shared statistics for the warp tests: a χ² goodness-of-fit test modelled on Mitsuba 3's
//! `mitsuba.chi2.ChiSquareTest`, and midpoint-rule quadratures.

#![allow(dead_code)]

use glam::{DVec3, Vec2, Vec3};
use strahl_sampling::Pcg32;

/// The standard normal quantile z₀.₉₉ = Φ⁻¹(1 − α) for the significance α = 0.01.
pub(crate) const Z_ALPHA_001: f64 = 2.3263;

/// The (1 − α) quantile of the χ² distribution with `dof` degrees of freedom by the
/// Wilson–Hilferty approximation, χ²ₖ,₁₋α ≈ k·(1 − 2/(9k) + z·√(2/(9k)))³ with z = 2.3263
/// (α = 0.01). Its relative error is below 10⁻³ for k ≥ 30, far under the test's margins.
pub(crate) fn chi2_quantile(dof: usize) -> f64 {
    let k = dof as f64;
    let c = 2.0 / (9.0 * k);
    k * (1.0 - c + Z_ALPHA_001 * c.sqrt()).powi(3)
}

/// The outcome of a χ² test.
#[derive(Debug)]
pub(crate) struct Chi2 {
    /// Σ (O − E)²/E over the (pooled) cells.
    pub(crate) statistic: f64,
    /// Number of cells after pooling, minus one.
    pub(crate) dof: usize,
    /// The χ² quantile at α = 0.01 for `dof`.
    pub(crate) threshold: f64,
    /// Number of samples.
    pub(crate) samples: usize,
    /// Σ E / N: the bin integrals of the density, which must add up to 1.
    pub(crate) expected_total: f64,
}

impl Chi2 {
    /// Panics with the details unless the statistic is below the α = 0.01 quantile and the bin
    /// integrals of the density add up to 1 (within the 5-point Gauss rule's error, < 10⁻⁶ for
    /// these smooth integrands; 10⁻⁴ allows for f32 evaluation of the densities).
    pub(crate) fn assert_pass(&self, what: &str) {
        println!(
            "{what}: χ² = {:.1}, threshold {:.1}, dof {}",
            self.statistic, self.threshold, self.dof
        );
        assert!(
            (self.expected_total - 1.0).abs() < 1e-4,
            "{what}: bin integrals of the density add up to {} instead of 1",
            self.expected_total
        );
        assert!(
            self.statistic < self.threshold,
            "{what}: χ² = {} ≥ {} (dof {}, α = 0.01, {} samples)",
            self.statistic,
            self.threshold,
            self.dof,
            self.samples
        );
    }
}

/// 5-point Gauss–Legendre nodes and weights on [0, 1].
const GAUSS5: [(f64, f64); 5] = [
    (0.046_910_077_030_668, 0.118_463_442_528_095),
    (0.230_765_344_947_158, 0.239_314_335_249_683),
    (0.5, 0.284_444_444_444_444),
    (0.769_234_655_052_841, 0.239_314_335_249_683),
    (0.953_089_922_969_332, 0.118_463_442_528_095),
];

/// χ² test of `points` (coordinates in the bin space [0, 1]²) against `density`, the density
/// of the warp expressed in bin coordinates (the warp's pdf times the Jacobian of the map from
/// bin coordinates to the warp's domain).
///
/// The square is cut into `res_x` × `res_y` bins; the expected count of a bin is N times the
/// integral of `density` over it by a 5 × 5-point Gauss–Legendre rule (interior nodes only, so
/// densities with a jump on a bin edge integrate exactly). As in Mitsuba 3, cells are taken in
/// increasing order of expected count, and those with an expected count below 5 are pooled
/// (until the pool reaches 5); a sample in a bin of zero expected count fails outright.
pub(crate) fn chi2_test(
    res_x: usize,
    res_y: usize,
    points: impl IntoIterator<Item = [f64; 2]>,
    density: impl Fn(f64, f64) -> f64,
) -> Chi2 {
    let mut observed = vec![0u64; res_x * res_y];
    let mut n = 0usize;
    for [s, t] in points {
        // Rounding may put a sample a hair outside [0, 1]; anything more is a bug.
        assert!(
            (-1e-6..=1.0 + 1e-6).contains(&s) && (-1e-6..=1.0 + 1e-6).contains(&t),
            "sample outside the bin space: ({s}, {t})"
        );
        let i = ((s * res_x as f64) as usize).min(res_x - 1);
        let j = ((t * res_y as f64) as usize).min(res_y - 1);
        observed[j * res_x + i] += 1;
        n += 1;
    }

    let (hx, hy) = (1.0 / res_x as f64, 1.0 / res_y as f64);
    let mut expected = vec![0.0f64; res_x * res_y];
    for j in 0..res_y {
        for i in 0..res_x {
            let mut integral = 0.0;
            for (a, wa) in GAUSS5 {
                for (b, wb) in GAUSS5 {
                    integral += wa * wb * density((i as f64 + a) * hx, (j as f64 + b) * hy);
                }
            }
            expected[j * res_x + i] = integral * hx * hy * n as f64;
        }
    }
    let expected_total = expected.iter().sum::<f64>() / n as f64;

    let mut order: Vec<usize> = (0..expected.len()).collect();
    order.sort_by(|&a, &b| expected[a].total_cmp(&expected[b]));
    let (mut statistic, mut cells) = (0.0, 0usize);
    let (mut pool_obs, mut pool_exp, mut pooled) = (0.0, 0.0, 0usize);
    for k in order {
        let (o, e) = (observed[k] as f64, expected[k]);
        if e == 0.0 {
            if o > 0.0 {
                statistic = f64::INFINITY;
            }
        } else if e < 5.0 || (pooled > 0 && pool_exp < 5.0) {
            pool_obs += o;
            pool_exp += e;
            pooled += 1;
        } else {
            statistic += (o - e) * (o - e) / e;
            cells += 1;
        }
    }
    if pooled > 0 && pool_exp > 0.0 {
        statistic += (pool_obs - pool_exp) * (pool_obs - pool_exp) / pool_exp;
        cells += 1;
    }
    let dof = cells.saturating_sub(1).max(1);
    Chi2 {
        statistic,
        dof,
        threshold: chi2_quantile(dof),
        samples: n,
        expected_total,
    }
}

/// `n` uniform points of [0, 1)² from a fixed PCG32 stream.
pub(crate) fn uniform_points(n: usize, seed: u64) -> impl Iterator<Item = Vec2> {
    let mut rng = Pcg32::new(seed, 0x5eed);
    (0..n).map(move |_| {
        let x = rng.next_f32();
        Vec2::new(x, rng.next_f32())
    })
}

/// The unit vector of `w` in f64.
pub(crate) fn unit(w: Vec3) -> DVec3 {
    w.as_dvec3().normalize()
}

/// 1 − cos θ of the unit vector `w` relative to +z, computed without cancellation as
/// (x² + y²)/(1 + z).
pub(crate) fn one_minus_cos(w: DVec3) -> f64 {
    (w.x * w.x + w.y * w.y) / (1.0 + w.z)
}

/// The azimuth of `w` around +z as a fraction of a turn, in [0, 1).
pub(crate) fn azimuth(w: DVec3) -> f64 {
    (w.y.atan2(w.x) / std::f64::consts::TAU).rem_euclid(1.0)
}

/// The f32 unit direction with cos θ = `z` and azimuth 2π·`t`.
pub(crate) fn direction(z: f64, t: f64) -> Vec3 {
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = std::f64::consts::TAU * t;
    DVec3::new(r * phi.cos(), r * phi.sin(), z).as_vec3()
}

/// ∫ f(ω) dω over the unit sphere by the midpoint rule in (θ, φ) with the Jacobian sin θ.
///
/// θ ∈ [0, π] is split at `theta_breaks` (where f may jump) and each piece gets `n_theta`
/// cells; φ gets `n_phi` cells. On each piece the error is ≈ −h²/24·[g′]ₐᵇ for the smooth
/// integrand g(θ) = sin θ ∫f dφ, and the φ rule is exact for integrands independent of φ.
pub(crate) fn integrate_sphere(
    theta_breaks: &[f64],
    n_theta: usize,
    n_phi: usize,
    f: impl Fn(Vec3) -> f64,
) -> f64 {
    let mut edges = vec![0.0];
    edges.extend_from_slice(theta_breaks);
    edges.push(std::f64::consts::PI);
    let hp = std::f64::consts::TAU / n_phi as f64;
    let mut total = 0.0;
    for piece in edges.windows(2) {
        let h = (piece[1] - piece[0]) / n_theta as f64;
        for i in 0..n_theta {
            let theta = piece[0] + (i as f64 + 0.5) * h;
            let (st, ct) = theta.sin_cos();
            let mut ring = 0.0;
            for k in 0..n_phi {
                let phi = (k as f64 + 0.5) * hp;
                let w = DVec3::new(st * phi.cos(), st * phi.sin(), ct).as_vec3();
                ring += f(w);
            }
            total += ring * hp * st * h;
        }
    }
    total
}

/// The solid angle of the triangle `v` from `p` by Girard's theorem in f64 (angle sum − π),
/// independent of the f32 code's Van Oosterom–Strackee formula.
pub(crate) fn girard(p: DVec3, v: [DVec3; 3]) -> f64 {
    let u = v.map(|q| (q - p).normalize());
    let angle = |a: DVec3, b: DVec3, c: DVec3| {
        let (n1, n2) = (a.cross(b).normalize(), a.cross(c).normalize());
        n1.dot(n2).clamp(-1.0, 1.0).acos()
    };
    angle(u[0], u[1], u[2]) + angle(u[1], u[2], u[0]) + angle(u[2], u[0], u[1])
        - std::f64::consts::PI
}
