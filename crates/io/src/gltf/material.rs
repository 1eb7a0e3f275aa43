//! glTF's metallic-roughness materials onto strahl's [`Material`] (the table is in the module
//! docs of [`crate::gltf`]).

use std::path::Path;

use glam::Vec3;
use strahl_scene::{Maps, Material};

use super::file::invalid;
use crate::error::LoadError;

/// The largest diffuse reflectance produced: strahl requires ρ < 1 per channel.
pub(super) const MAX_DIFFUSE: f32 = 0.999;
/// The largest Phong and gloss exponent produced; a roughness at which `2/α² − 2` reaches it
/// (r ≤ 0.119) gives ideal (gloss 0) mirror and transmission rays.
pub(super) const MAX_EXPONENT: f32 = 1.0e4;
/// The smallest exponent produced (the widest lobe, cos¹), reached at roughness 1.
pub(super) const MIN_EXPONENT: f32 = 1.0;

/// The inputs of the mapping, with the glTF defaults already applied.
#[derive(Clone, Copy, Debug)]
pub(super) struct Pbr {
    pub(super) base_color: Vec3,
    pub(super) metallic: f32,
    pub(super) roughness: f32,
    pub(super) transmission: f32,
    pub(super) ior: f32,
    pub(super) emissive: Vec3,
    pub(super) emissive_strength: f32,
}

impl Pbr {
    /// The glTF default material (white, fully metallic, fully rough), used for primitives
    /// without a material, as the glTF specification prescribes.
    pub(super) const DEFAULT: Self = Self {
        base_color: Vec3::ONE,
        metallic: 1.0,
        roughness: 1.0,
        transmission: 0.0,
        ior: 1.5,
        emissive: Vec3::ZERO,
        emissive_strength: 1.0,
    };

    /// Reads and range-checks a glTF material's factors; `table` names it in errors. The
    /// colour and metallic-roughness textures are read by [`super::texture::Images::maps`];
    /// the returned notes list what is not read at all (normal, occlusion and transmission
    /// textures, a non-opaque alpha mode).
    pub(super) fn read(
        path: &Path,
        table: &str,
        m: &gltf::Material<'_>,
    ) -> Result<(Self, Vec<String>), LoadError> {
        let pbr = m.pbr_metallic_roughness();
        let [r, g, b, _alpha] = pbr.base_color_factor();
        let check = |key: &str, v: f32, lo: f32, hi: f32| {
            if v.is_finite() && v >= lo && v <= hi {
                Ok(v)
            } else {
                Err(invalid(
                    path,
                    table,
                    key,
                    format!("{v} is outside [{lo}, {hi}]"),
                ))
            }
        };
        for v in [r, g, b] {
            check("baseColorFactor", v, 0.0, 1.0)?;
        }
        for v in m.emissive_factor() {
            check("emissiveFactor", v, 0.0, 1.0)?;
        }
        let ior = m.ior().unwrap_or(1.5);
        if !(ior == 0.0 || (ior.is_finite() && ior >= 1.0)) {
            return Err(invalid(
                path,
                table,
                "KHR_materials_ior.ior",
                format!("{ior} is neither 0 nor in [1, ∞)"),
            ));
        }
        let out = Self {
            base_color: Vec3::new(r, g, b),
            metallic: check("metallicFactor", pbr.metallic_factor(), 0.0, 1.0)?,
            roughness: check("roughnessFactor", pbr.roughness_factor(), 0.0, 1.0)?,
            transmission: check(
                "KHR_materials_transmission.transmissionFactor",
                m.transmission().map_or(0.0, |t| t.transmission_factor()),
                0.0,
                1.0,
            )?,
            ior,
            emissive: Vec3::from(m.emissive_factor()),
            emissive_strength: check(
                "KHR_materials_emissive_strength.emissiveStrength",
                m.emissive_strength().unwrap_or(1.0),
                0.0,
                f32::MAX,
            )?,
        };
        let mut notes = Vec::new();
        let mut texture = |name: &str, present: bool| {
            if present {
                notes.push(format!(
                    "{table}: {name} (not supported; the factor alone is used)"
                ));
            }
        };
        texture("occlusionTexture", m.occlusion_texture().is_some());
        texture(
            "transmissionTexture",
            m.transmission()
                .is_some_and(|t| t.transmission_texture().is_some()),
        );
        if m.alpha_mode() == gltf::material::AlphaMode::Blend {
            notes.push(format!(
                "{table}: alphaMode Blend (surfaces are opaque; MASK cut-outs are read)"
            ));
        }
        Ok((out, notes))
    }

    /// The strahl material (see the table in the module docs).
    pub(super) fn to_material(self) -> Material {
        let c = self.base_color;
        let m = self.metallic;
        let f0 = if self.ior == 0.0 {
            1.0
        } else {
            ((self.ior - 1.0) / (self.ior + 1.0)).powi(2)
        };
        let dielectric = (1.0 - f0) * (1.0 - m) * c;
        let (exponent, gloss) = exponent(self.roughness);
        Material {
            diffuse: ((1.0 - self.transmission) * dielectric).min(Vec3::splat(MAX_DIFFUSE)),
            specular: Vec3::splat(f0 * (1.0 - m)) + m * c,
            shininess: exponent,
            mirror: m * c,
            transmission: self.transmission * dielectric,
            ior: if self.ior == 0.0 { 1.0 } else { self.ior },
            gloss,
            emission: self.emissive * self.emissive_strength,
            maps: Maps::default(),
            opacity: 1.0,
            alpha_cutoff: 0.0,
            normal_scale: 1.0,
        }
    }
}

/// `(shininess, gloss)` for perceptual roughness `r`: `n = 2/α² − 2` with `α = r²` (the
/// Beckmann / Blinn-Phong correspondence of Walter et al. 2007), clamped to
/// [[`MIN_EXPONENT`], [`MAX_EXPONENT`]]; gloss is 0 (ideal) where `n` reaches the maximum.
pub(super) fn exponent(r: f32) -> (f32, f32) {
    let alpha2 = f64::from(r).powi(4);
    let n = if alpha2 == 0.0 {
        f64::INFINITY
    } else {
        2.0 / alpha2 - 2.0
    };
    if n >= f64::from(MAX_EXPONENT) {
        (MAX_EXPONENT, 0.0)
    } else {
        let n = (n as f32).max(MIN_EXPONENT);
        (n, n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The roughness below which `2/α² − 2` exceeds [`MAX_EXPONENT`]: `(2 / (MAX_EXPONENT + 2))^¼`.
    const IDEAL_ROUGHNESS: f32 = 0.118_9;

    #[test]
    fn ideal_roughness_is_where_the_exponent_saturates() {
        let r = (2.0 / (f64::from(MAX_EXPONENT) + 2.0)).powf(0.25) as f32;
        assert!((r - IDEAL_ROUGHNESS).abs() < 1e-4);
        assert_eq!(exponent(IDEAL_ROUGHNESS - 1e-3).1, 0.0);
        assert!(exponent(IDEAL_ROUGHNESS + 1e-3).1 > 0.0);
        assert_eq!(exponent(0.0), (MAX_EXPONENT, 0.0));
        assert_eq!(exponent(1.0), (MIN_EXPONENT, MIN_EXPONENT));
        // r = 0.5: α = 0.25, n = 2/0.0625 − 2 = 30.
        assert!((exponent(0.5).0 - 30.0).abs() < 1e-4);
    }

    #[test]
    fn default_material_is_valid() {
        Pbr::DEFAULT.to_material().validate("default").unwrap();
    }
}
