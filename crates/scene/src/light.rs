//! Lights. Point lights are given; area lights are the emissive surfaces of the scene.

use glam::Vec3;

use crate::SceneError;
use crate::error::finite3;

/// A light source that is not a surface.
///
/// A point light of radiant intensity `I` gives irradiance `E = I cos θ / r²` at distance r and
/// incidence angle θ. Emissive surfaces are the area lights: see [`crate::Scene::area_lights`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Light {
    /// An isotropic point light.
    Point {
        /// Where it is.
        position: Vec3,
        /// Radiant intensity I (W/sr per channel, in the scene's unit).
        intensity: Vec3,
    },
}

impl Light {
    /// A point light.
    #[must_use]
    pub const fn point(position: Vec3, intensity: Vec3) -> Self {
        Self::Point {
            position,
            intensity,
        }
    }

    /// Checks that the position and intensity are finite and the intensity is ≥ 0.
    ///
    /// # Errors
    /// [`SceneError::NonFinite`] or [`SceneError::OutOfRange`] naming light `index`.
    pub fn validate(&self, index: usize) -> Result<(), SceneError> {
        match *self {
            Self::Point {
                position,
                intensity,
            } => {
                finite3(|| format!("light {index}: position"), position)?;
                finite3(|| format!("light {index}: intensity"), intensity)?;
                if let Some(&value) = intensity.to_array().iter().find(|c| **c < 0.0) {
                    return Err(SceneError::OutOfRange {
                        what: format!("light {index}: intensity"),
                        value,
                        range: "[0, ∞)",
                    });
                }
                Ok(())
            }
        }
    }
}
