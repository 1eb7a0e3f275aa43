//! Recursive ray tracing: Whitted, "An Improved Illumination Model for Shaded Display"
//! (CACM 23(6), 1980), with adaptive depth control after Hall and Greenberg (1983).
//!
//! From the eye a ray through each pixel; at its nearest hit the radiance is
//!
//! ```text
//! L = L_e + k_a ρ + Σ_lights V · (ρ/π + kₛ (n + 2)/(2π) cosⁿ α) · I cos θ / r²
//!       + k_r L(reflected ray) + k_t L(refracted ray)
//! ```
//!
//! with V the visibility of the light along a shadow ray, α the angle between the light's
//! mirror direction and the eye, Snell's law for the refracted ray and total internal
//! reflection (the refracted share then joins the reflected one). With `fresnel` on, the
//! reflected and refracted shares of k_t follow the dielectric Fresnel reflectance F:
//! reflect `k_r + F k_t`, refract `(1 − F) k_t`. Rays that hit nothing return the background.
//!
//! The ray tree stops where a ray hits nothing, at `max_depth`, or where the weight of a
//! reflection or refraction ray — the product of the coefficients along its path, the largest
//! channel — falls below `min_weight`: such a ray would change the pixel by less than
//! `min_weight` times the radiance it could bring back (POV-Ray's `adc_bailout`).
//!
//! Area lights (emissive surfaces) are treated as points at their centroid with the radiant
//! intensity of the whole emitter, `I(ω) = L_e Σ Aᵢ max(0, nᵢ·ω)`; emissive surfaces seen
//! directly return their emission. The distributed tracer samples them properly. The camera is
//! used as a pinhole (no lens, no motion): those belong to the distributed tracer too.

use strahl_sampling::Pattern;
use strahl_scene::Part;

/// Adaptive supersampling (POV-Ray's method 2, Radiance's `-ps/-pt`): trace the corners of the
/// pixel, and where they differ by more than `threshold` (largest channel of the difference
/// from their mean), split the square in four and recurse, down to `max_level`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Adaptive {
    /// The radiance difference that triggers a subdivision.
    pub threshold: f32,
    /// The deepest subdivision (0: just the four corners).
    pub max_level: u32,
}

impl Default for Adaptive {
    /// POV-Ray's defaults: threshold 0.3, depth 3.
    fn default() -> Self {
        Self {
            threshold: 0.3,
            max_level: 3,
        }
    }
}

/// The Whitted ray tracer: a plain configuration; [`Whitted::render`] renders a scene.
///
/// ```
/// use strahl_geometry::PrimitiveList;
/// use strahl_trace::Whitted;
///
/// let scene = strahl_scene::presets::cornell_box();
/// let scene = scene.clone().with_resolution(16, 16).unwrap();
/// let geometry = PrimitiveList::new(scene.primitives().0);
/// let image = Whitted::default().render(&scene, &geometry).film.to_image();
/// assert!(image.mean().max_element() > 0.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Whitted {
    /// The deepest reflection or refraction ray traced (0: the eye ray only).
    pub max_depth: u32,
    /// Adaptive depth control: reflection and refraction rays with a weight below this are
    /// not traced (0 traces everything up to `max_depth`).
    pub min_weight: f32,
    /// Samples per pixel (without adaptive supersampling).
    pub samples_per_pixel: u32,
    /// Where in the pixel the samples go.
    pub pattern: Pattern,
    /// Adaptive supersampling instead of a fixed number of samples.
    pub adaptive: Option<Adaptive>,
    /// Split k_t by the Fresnel reflectance instead of the fixed k_r / k_t.
    pub fresnel: bool,
    /// The sample patterns' seed.
    pub seed: u64,
    /// The side of the square tiles rendered in parallel.
    pub tile_size: u32,
    /// The share of the render to do ([`Part::WHOLE`] for all of it): the film of each part
    /// holds only that part's samples, and the films of all parts added together equal the
    /// whole render's bit for bit.
    pub part: Part,
}

impl Default for Whitted {
    /// Rays to depth 5 with adaptive depth control at weight 1/255, one sample per pixel at its
    /// centre ([`Pattern::Grid`]), no adaptive supersampling, no Fresnel weighting, seed 0,
    /// tiles of 16 × 16 pixels, the whole render. The command-line tool's `--pipeline whitted` has the same
    /// defaults.
    fn default() -> Self {
        Self {
            max_depth: 5,
            min_weight: 1.0 / 255.0,
            samples_per_pixel: 1,
            pattern: Pattern::Grid,
            adaptive: None,
            fresnel: false,
            seed: 0,
            tile_size: 16,
            part: Part::WHOLE,
        }
    }
}
