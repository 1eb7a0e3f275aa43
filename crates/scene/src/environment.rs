//! The environment: radiance arriving from infinitely far away, seen by every ray that escapes
//! the scene, and a light for scenes that bring none (most glTF models).
//!
//! An environment is a radiance `L(ω)` per direction: uniform, or an equirectangular
//! (latitude–longitude) image scaled by a colour. The image's texel coordinates map to
//! directions by
//!
//! ```text
//! φ = 2π u,  θ = π v,  ω = (sin θ sin φ, cos θ, −sin θ cos φ)
//! ```
//!
//! so the top row looks up (+y), the image's left edge toward −z and u = ¼ toward +x; the
//! solid angle of a texel of a `w × h` image in row `j` is `(2π/w)(cos θⱼ − cos θⱼ₊₁)`, and the
//! density of directions per unit (u, v) is `dω = 2π² sin θ du dv`.
//!
//! **Irradiance.** [`Environment::irradiance`] is `E(n) = ∫ L(ω) max(0, n · ω) dω` from the
//! environment's projection onto the first nine spherical harmonics (Ramamoorthi and Hanrahan,
//! "An Efficient Representation for Irradiance Environment Maps", SIGGRAPH 2001):
//!
//! ```text
//! E(n) ≈ Σ_{l ≤ 2} Âₗ Σₘ L_lm Y_lm(n),   Â₀ = π, Â₁ = 2π/3, Â₂ = π/4,   L_lm = ∫ L(ω) Y_lm(ω) dω
//! ```
//!
//! exact for a uniform environment (`E = π L`) and within a few per cent for smooth images (the
//! cosine lobe's energy above l = 2 is below 1 %). The Whitted tracer and the rasterizer, which
//! trace no rays into the environment, light diffuse surfaces by `ρ E(n)/π` without
//! occlusion, the documented approximation of an "ambient" environment; the distributed tracer
//! samples the environment with shadow rays ([`strahl_trace`'s docs](https://docs.rs/strahl-trace)).

use std::f32::consts::PI;

use glam::{Vec2, Vec3, Vec4};

use crate::error::finite3;
use crate::{SceneError, Texture};

/// Radiance from infinitely far away (see the [module docs](self)).
///
/// ```
/// use strahl_scene::Environment;
/// use glam::Vec3;
///
/// let sky = Environment::uniform(Vec3::splat(0.5));
/// assert_eq!(sky.radiance(Vec3::Y), Vec3::splat(0.5));
/// // Irradiance π L on any plane.
/// let e = sky.irradiance(Vec3::X);
/// assert!((e - Vec3::splat(0.5 * std::f32::consts::PI)).abs().max_element() < 1e-5);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Environment {
    /// The image; `None` for a uniform environment.
    map: Option<Texture>,
    scale: Vec3,
    /// The nine spherical-harmonic coefficients L_lm of the radiance, per channel.
    sh: [Vec3; 9],
}

impl Environment {
    /// The same radiance `radiance` from every direction.
    #[must_use]
    pub fn uniform(radiance: Vec3) -> Self {
        let mut sh = [Vec3::ZERO; 9];
        // ∫ L Y₀₀ dω = L · 0.282095 · 4π; every other band integrates to zero.
        sh[0] = radiance * (Y0 * 4.0 * PI);
        Self {
            map: None,
            scale: radiance,
            sh,
        }
    }

    /// The equirectangular image `map` (linear radiance per texel, RGB; alpha is ignored)
    /// times `scale`.
    #[must_use]
    pub fn map(map: Texture, scale: Vec3) -> Self {
        let [w, h] = map.resolution();
        let mut sh = [Vec3::ZERO; 9];
        for j in 0..h {
            let (t0, t1) = (PI * j as f32 / h as f32, PI * (j + 1) as f32 / h as f32);
            let d_omega = 2.0 * PI / w as f32 * (t0.cos() - t1.cos());
            for i in 0..w {
                let uv = Vec2::new((i as f32 + 0.5) / w as f32, (j as f32 + 0.5) / h as f32);
                let l = map.texel(0, i64::from(i), i64::from(j)).truncate() * scale;
                for (c, y) in sh.iter_mut().zip(basis(direction(uv))) {
                    *c += l * (y * d_omega);
                }
            }
        }
        Self {
            map: Some(map),
            scale,
            sh,
        }
    }

    /// The image, if not uniform.
    #[must_use]
    pub fn texture(&self) -> Option<&Texture> {
        self.map.as_ref()
    }

    /// The colour the image is multiplied by (the radiance itself when uniform).
    #[must_use]
    pub fn scale(&self) -> Vec3 {
        self.scale
    }

    /// The radiance arriving from direction `toward` (the direction a ray escapes in; need
    /// not be unit).
    #[must_use]
    pub fn radiance(&self, toward: Vec3) -> Vec3 {
        match &self.map {
            None => self.scale,
            Some(t) => t.lookup(uv(toward)).truncate() * self.scale,
        }
    }

    /// The irradiance `E(n)` on a surface with unit normal `n` from the environment alone,
    /// unoccluded, by nine spherical harmonics (see the [module docs](self)).
    #[must_use]
    pub fn irradiance(&self, n: Vec3) -> Vec3 {
        const A: [f32; 9] = [
            PI,
            2.0 * PI / 3.0,
            2.0 * PI / 3.0,
            2.0 * PI / 3.0,
            PI / 4.0,
            PI / 4.0,
            PI / 4.0,
            PI / 4.0,
            PI / 4.0,
        ];
        let y = basis(n);
        (0..9)
            .map(|k| self.sh[k] * (A[k] * y[k]))
            .sum::<Vec3>()
            .max(Vec3::ZERO)
    }

    /// Checks the scale (finite, non-negative).
    ///
    /// # Errors
    /// [`SceneError::NonFinite`] or [`SceneError::OutOfRange`] naming `environment`.
    pub fn validate(&self) -> Result<(), SceneError> {
        finite3(|| "environment: radiance".into(), self.scale)?;
        if let Some(&value) = self.scale.to_array().iter().find(|c| **c < 0.0) {
            return Err(SceneError::OutOfRange {
                what: "environment: radiance".into(),
                value,
                range: "[0, ∞)",
            });
        }
        Ok(())
    }

    /// The mean radiance over all directions, `(1/4π) ∫ L(ω) dω`.
    #[must_use]
    pub fn mean_radiance(&self) -> Vec3 {
        self.sh[0] / (Y0 * 4.0 * PI)
    }

    /// The largest radiance of any direction (the scale times the brightest texel).
    #[must_use]
    pub fn max_radiance(&self) -> f32 {
        let brightest = self.map.as_ref().map_or(Vec4::ONE, Texture::max_texel);
        (brightest.truncate() * self.scale).max_element()
    }
}

/// The unit direction of texture coordinates `uv` of an equirectangular map.
#[must_use]
pub fn direction(uv: Vec2) -> Vec3 {
    let (phi, theta) = (2.0 * PI * uv.x, PI * uv.y);
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = phi.sin_cos();
    Vec3::new(st * sp, ct, -st * cp)
}

/// The texture coordinates of direction `d` (need not be unit) in an equirectangular map: the
/// inverse of [`direction`].
#[must_use]
pub fn uv(d: Vec3) -> Vec2 {
    let d = d.normalize_or(Vec3::Y);
    let phi = d.x.atan2(-d.z);
    let u = if phi < 0.0 {
        phi / (2.0 * PI) + 1.0
    } else {
        phi / (2.0 * PI)
    };
    Vec2::new(u.min(1.0), d.y.clamp(-1.0, 1.0).acos() / PI)
}

const Y0: f32 = 0.282_095;

/// The real spherical harmonics of bands 0–2 at the unit direction `n`.
fn basis(n: Vec3) -> [f32; 9] {
    let (x, y, z) = (n.x, n.y, n.z);
    [
        Y0,
        0.488_603 * y,
        0.488_603 * z,
        0.488_603 * x,
        1.092_548 * x * y,
        1.092_548 * y * z,
        0.315_392 * (3.0 * z * z - 1.0),
        1.092_548 * x * z,
        0.546_274 * (x * x - y * y),
    ]
}
