//! Warps: maps from the unit square u ∈ [0, 1)² to a domain, each paired with its density.
//!
//! Each `square_to_*` function maps uniformly distributed u to points distributed with the
//! density returned by the matching `*_pdf` function, stated in the measure of its domain:
//! area for the disk, triangle and parallelogram, solid angle (steradians) for directions.
//! Monte Carlo estimators divide by that density, so the pair must agree exactly; the
//! tests check that each density integrates to 1 and that samples follow it (χ²).
//!
//! Directions are returned in a local frame with +z the axis of symmetry (the normal, the
//! lobe axis, the cone axis) unless stated otherwise; callers rotate them into world space.
//!
//! The general method, inversion of the cumulative distribution, and most of the maps follow
//! Pharr, Jakob and Humphreys, *Physically Based Rendering*, 4th ed. (2023), ch. A.5 and 4.
//!
//! | warp | density |
//! |------|---------|
//! | [`square_to_disk_concentric`] | p(x) = 1/π on the unit disk (area) |
//! | [`square_to_cosine_hemisphere`] | p(ω) = cos θ / π (solid angle) |
//! | [`square_to_uniform_hemisphere`] | p(ω) = 1 / (2π) |
//! | [`square_to_phong_lobe`] | p(ω) = (n + 1)/(2π) · cosⁿθ |
//! | [`square_to_uniform_cone`] | p(ω) = 1 / (2π(1 − cos θmax)) |
//! | [`square_to_uniform_sphere`] | p(ω) = 1 / (4π) |
//! | [`square_to_triangle`] | p(x) = 1 / A (area) |
//! | [`square_to_parallelogram`] | p(x) = 1 / ‖e₀ × e₁‖ (area) |
//! | [`sample_sphere_solid_angle`] | p(ω) = 1 / (2π(1 − cos θmax)), sin θmax = r/‖c − p‖ |
//! | [`SphericalTriangle::sample`] | p(ω) = 1/Ω over the triangle's solid angle Ω (Arvo 1995) |
//! | [`SphericalRectangle::sample`] | p(ω) = 1/Ω over the rectangle's solid angle (Ureña et al. 2013) |
//! | [`square_to_bilinear`] | p(u) = 4 · bilinear(w, u) / Σw on [0, 1]² (composed before another warp) |
//!
//! A warp composed after [`square_to_bilinear`] has the product density: for the spherical
//! maps, p(ω) = bilinear_pdf(u)/Ω with u = `invert(ω)`. Renderers choose the corner weights
//! as the receiver's cosine toward the corners (pbrt-v4's warp product sampling).

pub mod bilinear;
pub mod cone;
pub mod disk;
pub mod hemisphere;
pub mod parallelogram;
pub mod phong;
pub mod sphere;
pub mod sphere_solid_angle;
pub mod spherical_rectangle;
pub mod spherical_triangle;
pub mod triangle;

pub use bilinear::{bilinear_inverse, bilinear_pdf, square_to_bilinear};
pub use cone::{square_to_uniform_cone, uniform_cone_pdf, uniform_cone_pdf_at};
pub use disk::{disk_pdf, square_to_disk_concentric};
pub use hemisphere::{
    cosine_hemisphere_pdf, square_to_cosine_hemisphere, square_to_uniform_hemisphere,
    uniform_hemisphere_pdf,
};
pub use parallelogram::{parallelogram_pdf, square_to_parallelogram};
pub use phong::{phong_lobe_pdf, square_to_phong_lobe};
pub use sphere::{square_to_uniform_sphere, uniform_sphere_pdf};
pub use sphere_solid_angle::{sample_sphere_solid_angle, sphere_solid_angle_pdf};
pub use spherical_rectangle::SphericalRectangle;
pub use spherical_triangle::{SphericalTriangle, angle_between, triangle_solid_angle};
pub use triangle::{square_to_triangle, triangle_pdf};

use glam::Vec3;

/// An orthonormal basis (t, b) completing the unit vector `n` to a right-handed frame
/// (t × b = n), branch-free and continuous except across n.z = 0's sign flip.
///
/// Duff, Burgess, Christensen, Hery, Kensler, Liani and Villemin, "Building an Orthonormal
/// Basis, Revisited", JCGT 6(1), 2017, listing 3.
#[inline]
fn orthonormal_basis(n: Vec3) -> (Vec3, Vec3) {
    let sign = 1.0f32.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    (
        Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x),
        Vec3::new(b, sign + n.y * n.y * a, -n.y),
    )
}

/// The direction with polar angle θ around +z given by cos θ and sin θ, and azimuth 2π·u.
#[inline]
fn spherical_direction(sin_theta: f32, cos_theta: f32, u: f32) -> Vec3 {
    let (sin_phi, cos_phi) = (std::f32::consts::TAU * u).sin_cos();
    Vec3::new(sin_theta * cos_phi, sin_theta * sin_phi, cos_theta)
}

/// A direction within angle θmax of +z, uniform in solid angle, from u and 1 − cos θmax
/// (passed directly so that narrow cones lose no precision): 1 − cos θ = u₀·(1 − cos θmax),
/// sin θ = √((1 − cos θ)(1 + cos θ)).
#[inline]
fn cone_direction(u: glam::Vec2, one_minus_cos_max: f32) -> Vec3 {
    let t = u.x * one_minus_cos_max;
    let sin_theta = (t * (2.0 - t)).max(0.0).sqrt();
    spherical_direction(sin_theta, 1.0 - t, u.y)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn basis_is_orthonormal() {
        for n in [
            Vec3::Z,
            -Vec3::Z,
            Vec3::X,
            Vec3::new(1.0, 2.0, -3.0).normalize(),
            Vec3::new(-0.3, 0.1, 0.9).normalize(),
        ] {
            let (t, b) = orthonormal_basis(n);
            assert!((t.length() - 1.0).abs() < 1e-6);
            assert!((b.length() - 1.0).abs() < 1e-6);
            assert!(t.dot(b).abs() < 1e-6 && t.dot(n).abs() < 1e-6 && b.dot(n).abs() < 1e-6);
            assert!((t.cross(b) - n).length() < 1e-6);
        }
    }
}
