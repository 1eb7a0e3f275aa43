//! Ideal reflection and refraction, and the Fresnel equations for dielectrics.
//!
//! With a unit direction d arriving at a surface of unit normal n (n · d < 0):
//!
//! ```text
//! reflection  r = d − 2 (d · n) n
//! refraction  t = η d + (η cos θᵢ − cos θₜ) n,   cos θᵢ = −d · n,   η = η₁ / η₂,
//!             cos θₜ = √(1 − η² (1 − cos² θᵢ))   (Snell: η₁ sin θᵢ = η₂ sin θₜ)
//! ```
//!
//! and total internal reflection when `η² (1 − cos² θᵢ) > 1`. The unpolarised Fresnel
//! reflectance of a dielectric interface is the mean of its s and p parts,
//!
//! ```text
//! R_s = ((η₁ cos θᵢ − η₂ cos θₜ) / (η₁ cos θᵢ + η₂ cos θₜ))²
//! R_p = ((η₂ cos θᵢ − η₁ cos θₜ) / (η₂ cos θᵢ + η₁ cos θₜ))²,   F = (R_s + R_p) / 2
//! ```
//!
//! (Born and Wolf; pbrt-v4 §9.5). At normal incidence `F = ((η₁ − η₂)/(η₁ + η₂))²`.

use glam::Vec3;

/// The mirror direction of `d` about the unit normal `n`.
#[inline]
#[must_use]
pub fn reflect(d: Vec3, n: Vec3) -> Vec3 {
    d - 2.0 * d.dot(n) * n
}

/// The refracted direction of the unit direction `d` through a surface of unit normal `n`
/// facing `d` (n · d ≤ 0), with `eta = η₁ / η₂` (from the side `d` comes from to the other);
/// `None` for total internal reflection.
#[inline]
#[must_use]
pub fn refract(d: Vec3, n: Vec3, eta: f32) -> Option<Vec3> {
    let cos_i = -d.dot(n);
    let sin2_t = eta * eta * (1.0 - cos_i * cos_i).max(0.0);
    if sin2_t > 1.0 {
        return None;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    Some(eta * d + (eta * cos_i - cos_t) * n)
}

/// The unpolarised Fresnel reflectance for light arriving at angle θᵢ (`cos_i` ≥ 0) in a
/// medium of index `eta_i` at a medium of index `eta_t`; 1 for total internal reflection.
#[inline]
#[must_use]
pub fn fresnel_dielectric(cos_i: f32, eta_i: f32, eta_t: f32) -> f32 {
    let cos_i = cos_i.clamp(0.0, 1.0);
    let sin2_t = (eta_i / eta_t).powi(2) * (1.0 - cos_i * cos_i);
    if sin2_t >= 1.0 {
        return 1.0;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    let rs = (eta_i * cos_i - eta_t * cos_t) / (eta_i * cos_i + eta_t * cos_t);
    let rp = (eta_t * cos_i - eta_i * cos_t) / (eta_t * cos_i + eta_i * cos_t);
    0.5 * (rs * rs + rp * rp)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn snell_and_total_internal_reflection() {
        let n = Vec3::Y;
        let theta = 0.6f32;
        let d = Vec3::new(theta.sin(), -theta.cos(), 0.0);
        let t = refract(d, n, 1.0 / 1.5).unwrap();
        assert!((t.length() - 1.0).abs() < 1e-6);
        // η₁ sin θᵢ = η₂ sin θₜ.
        assert!((theta.sin() - 1.5 * t.x).abs() < 1e-6);
        // From glass to air beyond the critical angle asin(1/1.5) = 41.8°: none.
        let steep = 0.75f32;
        let up = Vec3::new(steep.sin(), steep.cos(), 0.0);
        assert!(refract(up, -n, 1.5).is_none());
        assert!(refract(Vec3::new(0.7f32.sin(), 0.7f32.cos(), 0.0), -n, 1.5).is_some());
        assert_eq!(fresnel_dielectric(0.75f32.cos(), 1.5, 1.0), 1.0);
        // Normal incidence: ((1 − 1.5)/(1 + 1.5))² = 0.04.
        assert!((fresnel_dielectric(1.0, 1.0, 1.5) - 0.04).abs() < 1e-7);
        assert!((reflect(d, n) - Vec3::new(d.x, -d.y, 0.0)).length() < 1e-7);
    }
}
