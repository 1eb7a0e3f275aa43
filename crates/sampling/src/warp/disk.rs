//! Uniform sampling of the unit disk by Shirley and Chiu's concentric map.
//!
//! The map sends concentric squares of [−1, 1]² to concentric circles: with
//! (a, b) = 2u − 1, for |a| > |b| it takes r = a, φ = (π/4)·(b/a), otherwise r = b,
//! φ = π/2 − (π/4)·(a/b), and returns (r cos φ, r sin φ). It is area-preserving up to the
//! constant factor π/4, so the density is uniform with respect to area,
//!
//! p(x) = 1/π for ‖x‖ ≤ 1, 0 outside,
//!
//! and it distorts strata far less than the polar map r = √u₀, φ = 2πu₁.
//!
//! Source: P. Shirley and K. Chiu, "A Low Distortion Map Between Disk and Square", Journal of
//! Graphics Tools 2(3), 1997; pbrt-v4 `SampleUniformDiskConcentric`.

use std::f32::consts::{FRAC_1_PI, FRAC_PI_2, FRAC_PI_4};

use glam::Vec2;

/// Maps u ∈ [0, 1)² to the unit disk, uniformly in area (density [`disk_pdf`]).
#[must_use]
#[inline]
pub fn square_to_disk_concentric(u: Vec2) -> Vec2 {
    let o = 2.0 * u - Vec2::ONE;
    if o.x == 0.0 && o.y == 0.0 {
        return Vec2::ZERO;
    }
    let (r, phi) = if o.x.abs() > o.y.abs() {
        (o.x, FRAC_PI_4 * (o.y / o.x))
    } else {
        (o.y, FRAC_PI_2 - FRAC_PI_4 * (o.x / o.y))
    };
    let (s, c) = phi.sin_cos();
    r * Vec2::new(c, s)
}

/// The area density of [`square_to_disk_concentric`]: p(x) = 1/π for ‖x‖ ≤ 1, else 0.
///
/// The test ‖x‖² ≤ 1 has a slack of 4 ulps, so that rim points (u₀ or u₁ = 0), whose rounded
/// norm may exceed 1 by an ulp, still get the density of the disk.
#[must_use]
#[inline]
pub fn disk_pdf(p: Vec2) -> f32 {
    if p.length_squared() <= 1.0 + 4.0 * f32::EPSILON {
        FRAC_1_PI
    } else {
        0.0
    }
}
