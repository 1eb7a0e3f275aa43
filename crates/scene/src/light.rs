//! Lights. Point lights are given; area lights are the emissive surfaces of the scene.

use std::fmt;

use glam::Vec3;
use strahl_geometry::SurfacePoint;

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

/// A light as a point, the way the Whitted tracer and the rasterizer see every light: a point
/// light as it is, and an emitting object in the lecture's approximation, a point at its
/// area-weighted centroid whose radiant intensity toward the unit direction ω is the far-field
/// intensity of the whole Lambertian emitter,
///
/// ```text
/// I(ω) = L_e Σᵢ Aᵢ max(0, nᵢ · ω)      (facets i of a mesh; a sphere: L_e π r²)
/// ```
///
/// so that a receiver far from the emitter gets its exact irradiance `E = I(ω) cos θ / r²`;
/// near it (r comparable to the emitter's size) the approximation gives hard shadows and
/// misses the solid angle's shape. Made by [`crate::Scene::point_sources`].
#[derive(Clone, Debug, PartialEq)]
pub enum PointSource {
    /// A point light of the scene ([`Light::Point`]).
    Point {
        /// Where it is.
        position: Vec3,
        /// Its radiant intensity, the same in every direction.
        intensity: Vec3,
    },
    /// An emitting object ([`crate::Scene::area_lights`]) as a point.
    Emitter {
        /// The object's index in [`crate::Scene::objects`].
        object: usize,
        /// The centroid, with the mean facet normal (zero for a sphere) and the largest
        /// coordinate, for the offset of shadow rays ([`SurfacePoint::spawn_between`]).
        at: SurfacePoint,
        /// The emitted radiance L_e.
        radiance: Vec3,
        /// Each facet's unit normal and area (empty for a sphere).
        facets: Vec<(Vec3, f32)>,
        /// A sphere's projected area π r² (0 for a mesh).
        sphere_area: f32,
    },
}

impl PointSource {
    /// Where the light is (where shadow rays go).
    #[must_use]
    pub fn position(&self) -> Vec3 {
        match self {
            Self::Point { position, .. } => *position,
            Self::Emitter { at, .. } => at.point,
        }
    }

    /// The radiant intensity toward the unit direction `w` (pointing away from the light).
    #[must_use]
    pub fn intensity(&self, w: Vec3) -> Vec3 {
        match self {
            Self::Point { intensity, .. } => *intensity,
            Self::Emitter {
                radiance,
                facets,
                sphere_area,
                ..
            } => {
                let projected: f32 = facets
                    .iter()
                    .map(|(n, a)| a * n.dot(w).max(0.0))
                    .sum::<f32>()
                    + sphere_area;
                *radiance * projected
            }
        }
    }
}

/// Why a renderer will render a scene without light: only emitting surfaces, the ambient term
/// and the background can show, so the image is black where there is geometry. Renders report
/// it in their statistics (the library never prints); the command-line tool prints it as a
/// warning. Found by [`crate::Scene::unlit`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Unlit {
    /// The scene has no light the renderer can use: no point light and no emitting surface
    /// (and, for the tracers and the rasterizer, no ambient term).
    NoLight,
    /// The renderer (radiosity) uses emitting surfaces only, and the scene's lights are
    /// `count` point lights.
    PointLightsOnly {
        /// How many point lights the scene has.
        count: usize,
    },
}

impl Unlit {
    /// A short machine-readable name: `"no_light"` or `"point_lights_only"` (the value of
    /// `unlit` in the renders' JSON statistics).
    #[must_use]
    pub const fn name(&self) -> &'static str {
        match self {
            Self::NoLight => "no_light",
            Self::PointLightsOnly { .. } => "point_lights_only",
        }
    }
}

impl fmt::Display for Unlit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NoLight => f.write_str(
                "the scene has no light (no point light and no emitting surface): the image \
                 will be black but for the background",
            ),
            Self::PointLightsOnly { count } => write!(
                f,
                "radiosity uses emitting surfaces only, and the scene's lights are {count} point \
                 light{}: the image will be black",
                if *count == 1 { "" } else { "s" }
            ),
        }
    }
}

/// Which lights a renderer uses, for [`crate::Scene::unlit`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LightUse {
    /// Point lights, emitting surfaces and the ambient term (the tracers and the rasterizer).
    All,
    /// Emitting surfaces only (radiosity).
    Emitters,
}
