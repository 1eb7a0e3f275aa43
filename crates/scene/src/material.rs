//! Materials: the lecture's coefficients, in radiometric form.
//!
//! - Lambertian diffuse reflectance ρ, BRDF `f_d = ρ / π`;
//! - Phong specular `kₛ` with exponent `n`, normalised (Lewis 1994, "Making Shaders More
//!   Physically Plausible"): `f_s(ω_i, ω_o) = kₛ (n + 2) / (2π) · cosⁿ α` with α the angle between
//!   the mirror direction of `ω_i` and `ω_o`. Its directional albedo
//!   `∫ f_s cos θ_o dω_o ≤ kₛ (n + 2)/(2π) · 2π/(n + 2) = kₛ` never exceeds `kₛ`, for every n;
//! - ideal (or glossy) mirror `k_r`, ideal (or glossy) transmission `k_t` with index of
//!   refraction η; `gloss` = 0 is ideal, `gloss` = n > 0 spreads reflected and refracted rays
//!   over a cosⁿ lobe around the ideal direction;
//! - emitted radiance `L_e` of a Lambertian emitter (its radiosity is `π L_e`).
//!
//! **Textures** ([`Maps`]): where a material takes a colour it may also take a texture
//! ([`crate::Texture`]), which multiplies the coefficient per channel at each surface point,
//! and a mesh's vertex colours multiply ρ (glTF's `baseColorFactor × baseColorTexture ×
//! COLOR_0`). At a point with texture coordinates `uv`:
//!
//! ```text
//! ρ(uv) = min(ρ ⊙ T_d(uv) ⊙ c, 0.999),   kₛ(uv) = min(kₛ ⊙ T_s(uv), 1),   L_e(uv) = L_e ⊙ T_e(uv)
//! ```
//!
//! with `c` the interpolated vertex colour (1 without). The clamp keeps a bright texture
//! (linear values above 1, e.g. from an HDR image) from making the surface reflect more than it
//! receives. A textured material on a surface without texture coordinates takes each texture's
//! mean ([`crate::Texture::average`]). [`crate::Scene::material_at`] evaluates all this.
//!
//! **Alpha cut-outs**: a material with `alpha_cutoff > 0` is cut out where its coverage
//! `α · T_α(uv) · c_α` (its opacity, the alpha of its alpha map, of the vertex colour) is below
//! the cutoff; rays and shadow rays pass through such points as if nothing were there
//! ([`crate::Scene::is_cut`]).

use std::f32::consts::PI;

use glam::Vec3;

use crate::SceneError;
use crate::error::{finite3, range};

/// A surface's reflection, transmission and emission. All colours are linear RGB.
///
/// ```
/// use strahl_scene::Material;
/// use glam::Vec3;
///
/// let white = Material::diffuse(Vec3::new(0.725, 0.71, 0.68));
/// assert!(white.validate("white").is_ok());
/// let glass = Material::default().with_transmission(Vec3::ONE, 1.5);
/// assert!(glass.is_transparent());
/// assert!(Material::diffuse(Vec3::ONE).validate("too white").is_err()); // ρ must stay below 1
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Lambertian reflectance ρ ∈ [0, 1) per channel; the BRDF is ρ/π.
    pub diffuse: Vec3,
    /// Phong specular coefficient kₛ ∈ [0, 1] (normalised lobe, see the [module docs](self)).
    pub specular: Vec3,
    /// Phong exponent n ≥ 0.
    pub shininess: f32,
    /// Mirror coefficient k_r ∈ [0, 1].
    pub mirror: Vec3,
    /// Transmission coefficient k_t ∈ [0, 1].
    pub transmission: Vec3,
    /// Index of refraction η > 0 of the medium behind the surface (relative to outside).
    pub ior: f32,
    /// 0: ideal reflection and refraction; n > 0: a cosⁿ lobe around the ideal direction.
    pub gloss: f32,
    /// Emitted radiance L_e ≥ 0 (a Lambertian emitter on the side the normal faces).
    pub emission: Vec3,
    /// Textures that multiply `diffuse`, `specular` and `emission` (see the [module
    /// docs](self)).
    pub maps: Maps,
    /// The coverage factor α ∈ [0, 1] of an alpha cut-out (1: opaque).
    pub opacity: f32,
    /// Where the coverage `α · T_α(uv) · c_α` is below this, the surface is cut out: rays and
    /// shadow rays pass through it (glTF `alphaMode: MASK` with its `alphaCutoff`). 0, the
    /// default, never cuts.
    pub alpha_cutoff: f32,
    /// Scales the x and y of the normal map's vectors (glTF `normalTexture.scale`; default 1).
    pub normal_scale: f32,
}

/// A texture of a scene: an index into [`crate::Scene::textures`], as returned by
/// [`crate::SceneBuilder::add_texture`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct TextureId(pub u32);

/// The textures of a [`Material`], each multiplying a coefficient (see the [module
/// docs](self)); `None` leaves the coefficient constant.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Maps {
    /// Multiplies the diffuse reflectance ρ (glTF `baseColorTexture`, MTL `map_Kd`).
    pub diffuse: Option<TextureId>,
    /// Multiplies the Phong coefficient kₛ (MTL `map_Ks`; glTF's metallic-roughness mapping).
    pub specular: Option<TextureId>,
    /// Multiplies the emitted radiance L_e (glTF `emissiveTexture`, MTL `map_Ke`).
    pub emission: Option<TextureId>,
    /// Its alpha channel multiplies the coverage of an alpha cut-out
    /// ([`Material::alpha_cutoff`]; glTF's `baseColorTexture` alpha).
    pub alpha: Option<TextureId>,
    /// A tangent-space normal map (linear RGB, `n = 2 T(uv) − 1`, +x along u, +y up in the
    /// image, +z out of the surface; glTF `normalTexture`), bending the shading normal of
    /// meshes with normals and texture coordinates ([`crate::Mesh::mapped_normal`]).
    pub normal: Option<TextureId>,
}

impl Maps {
    /// Whether no texture is set.
    #[inline]
    #[must_use]
    pub fn is_empty(&self) -> bool {
        *self == Self::default()
    }

    /// The textures that are set.
    pub fn iter(&self) -> impl Iterator<Item = TextureId> {
        [
            self.diffuse,
            self.specular,
            self.emission,
            self.alpha,
            self.normal,
        ]
        .into_iter()
        .flatten()
    }
}

impl Default for Material {
    /// Black: reflects, transmits and emits nothing; η = 1.
    fn default() -> Self {
        Self {
            diffuse: Vec3::ZERO,
            specular: Vec3::ZERO,
            shininess: 0.0,
            mirror: Vec3::ZERO,
            transmission: Vec3::ZERO,
            ior: 1.0,
            gloss: 0.0,
            emission: Vec3::ZERO,
            maps: Maps::default(),
            opacity: 1.0,
            alpha_cutoff: 0.0,
            normal_scale: 1.0,
        }
    }
}

impl Material {
    /// A Lambertian material of reflectance ρ.
    #[must_use]
    pub fn diffuse(rho: Vec3) -> Self {
        Self {
            diffuse: rho,
            ..Self::default()
        }
    }

    /// A Lambertian emitter of radiance `emission` that reflects nothing.
    #[must_use]
    pub fn emissive(emission: Vec3) -> Self {
        Self {
            emission,
            ..Self::default()
        }
    }

    /// The same material with a Phong specular lobe `ks`, exponent `n`.
    #[must_use]
    pub fn with_specular(self, ks: Vec3, n: f32) -> Self {
        Self {
            specular: ks,
            shininess: n,
            ..self
        }
    }

    /// The same material with mirror coefficient `kr`.
    #[must_use]
    pub fn with_mirror(self, kr: Vec3) -> Self {
        Self { mirror: kr, ..self }
    }

    /// The same material with transmission `kt` into a medium of index `ior`.
    #[must_use]
    pub fn with_transmission(self, kt: Vec3, ior: f32) -> Self {
        Self {
            transmission: kt,
            ior,
            ..self
        }
    }

    /// The same material with a glossy lobe of exponent `gloss` (0 for ideal).
    #[must_use]
    pub fn with_gloss(self, gloss: f32) -> Self {
        Self { gloss, ..self }
    }

    /// The same material emitting radiance `emission`.
    #[must_use]
    pub fn with_emission(self, emission: Vec3) -> Self {
        Self { emission, ..self }
    }

    /// The same material with its diffuse reflectance ρ multiplied by `texture`.
    #[must_use]
    pub fn with_diffuse_map(mut self, texture: TextureId) -> Self {
        self.maps.diffuse = Some(texture);
        self
    }

    /// The same material with its Phong coefficient kₛ multiplied by `texture`.
    #[must_use]
    pub fn with_specular_map(mut self, texture: TextureId) -> Self {
        self.maps.specular = Some(texture);
        self
    }

    /// The same material with its emitted radiance multiplied by `texture`.
    #[must_use]
    pub fn with_emission_map(mut self, texture: TextureId) -> Self {
        self.maps.emission = Some(texture);
        self
    }

    /// The same material cut out where its coverage, `opacity` times the alpha of `texture`
    /// (if any) and of the vertex colour, is below `cutoff`.
    #[must_use]
    pub fn with_cutout(mut self, opacity: f32, texture: Option<TextureId>, cutoff: f32) -> Self {
        self.opacity = opacity;
        self.maps.alpha = texture;
        self.alpha_cutoff = cutoff;
        self
    }

    /// The same material with the tangent-space normal map `texture` (linear), its x and y
    /// scaled by `scale`.
    #[must_use]
    pub fn with_normal_map(mut self, texture: TextureId, scale: f32) -> Self {
        self.maps.normal = Some(texture);
        self.normal_scale = scale;
        self
    }

    /// Whether it is an alpha cut-out somewhere (rays must test its coverage).
    #[inline]
    #[must_use]
    pub fn is_cut_out(&self) -> bool {
        self.alpha_cutoff > 0.0
    }

    /// Whether it emits light (an area light when on a surface).
    #[inline]
    #[must_use]
    pub fn is_emissive(&self) -> bool {
        self.emission.max_element() > 0.0
    }

    /// Whether it transmits light.
    #[must_use]
    pub fn is_transparent(&self) -> bool {
        self.transmission.max_element() > 0.0
    }

    /// Whether its mirror or transmission rays are spread over a lobe.
    #[must_use]
    pub fn is_glossy(&self) -> bool {
        self.gloss > 0.0 && (self.mirror.max_element() > 0.0 || self.is_transparent())
    }

    /// The diffuse BRDF ρ/π.
    #[inline]
    #[must_use]
    pub fn diffuse_brdf(&self) -> Vec3 {
        self.diffuse / PI
    }

    /// The normalised Phong specular BRDF `kₛ (n + 2)/(2π) cosⁿ α` for `cos α` between the
    /// mirror direction of the incident light and the outgoing direction (0 for cos α ≤ 0).
    #[inline]
    #[must_use]
    pub fn phong_brdf(&self, cos_alpha: f32) -> Vec3 {
        if cos_alpha <= 0.0 || self.specular == Vec3::ZERO {
            return Vec3::ZERO;
        }
        self.specular * ((self.shininess + 2.0) / (2.0 * PI) * cos_alpha.powf(self.shininess))
    }

    /// Checks the ranges of the format: coefficients in [0, 1], diffuse below 1, emission ≥ 0,
    /// exponents ≥ 0, η > 0, all finite. `name` is used in the error.
    ///
    /// # Errors
    /// [`SceneError::NonFinite`] or [`SceneError::OutOfRange`] naming the material and field.
    pub fn validate(&self, name: &str) -> Result<(), SceneError> {
        let what = |field: &str| format!("material `{name}`: {field}");
        let channels = |field: &str, v: Vec3, hi: f32, open: bool, r: &'static str| {
            finite3(|| what(field), v)?;
            for c in v.to_array() {
                range(|| what(field), c, 0.0, hi, open, r)?;
            }
            Ok::<(), SceneError>(())
        };
        channels("diffuse", self.diffuse, 1.0, true, "[0, 1)")?;
        channels("specular", self.specular, 1.0, false, "[0, 1]")?;
        channels("mirror", self.mirror, 1.0, false, "[0, 1]")?;
        channels("transmission", self.transmission, 1.0, false, "[0, 1]")?;
        channels("emission", self.emission, f32::INFINITY, false, "[0, ∞)")?;
        range(
            || what("shininess"),
            self.shininess,
            0.0,
            f32::INFINITY,
            false,
            "[0, ∞)",
        )?;
        range(|| what("opacity"), self.opacity, 0.0, 1.0, false, "[0, 1]")?;
        if !self.normal_scale.is_finite() {
            return Err(SceneError::NonFinite {
                what: what("normal_scale"),
                value: self.normal_scale,
            });
        }
        range(
            || what("alpha_cutoff"),
            self.alpha_cutoff,
            0.0,
            1.0,
            false,
            "[0, 1]",
        )?;
        range(
            || what("gloss"),
            self.gloss,
            0.0,
            f32::INFINITY,
            false,
            "[0, ∞)",
        )?;
        if self.ior.is_nan() || self.ior <= 0.0 || !self.ior.is_finite() {
            return Err(SceneError::OutOfRange {
                what: what("ior"),
                value: self.ior,
                range: "(0, ∞)",
            });
        }
        Ok(())
    }
}
