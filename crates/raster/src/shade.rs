//! Lighting and shading: the lecture's Phong local model in radiometric form.
//!
//! At a surface point `p` with unit normal `n` (turned toward the eye, so surfaces are lit from
//! both sides), viewed from the eye `e` (`v = normalize(e − p)`), the outgoing radiance is
//!
//! ```text
//! L = L_e + L_a ⊙ ρ + Σ_lights (ρ/π + f_s(cos α)) ⊙ I · max(n · l, 0) / r²
//! f_s(cos α) = kₛ (n_s + 2)/(2π) · cosⁿˢ α,   cos α = (2 (n · l) n − l) · v
//! ```
//!
//! with `l` the unit direction to a point light of intensity `I` at distance `r`, `L_a` the
//! scene's ambient term and `L_e` the emission ([`Material::diffuse_brdf`],
//! [`Material::phong_brdf`]). Point lights only, no shadows.
//!
//! Shading modes (Gouraud 1971; Phong 1975): [`Shading::Flat`] evaluates `L` once per
//! triangle at its centroid with the face normal, [`Shading::Gouraud`] at the vertices with the
//! vertex normals and interpolates the colours, [`Shading::Phong`] interpolates position and
//! normal and evaluates `L` per pixel, [`Shading::Baked`] interpolates given vertex colours
//! (e.g. radiosities).

use glam::Vec3;
use strahl_scene::{Light, Material, Scene};

/// How the pipeline computes pixel colours.
#[derive(Clone, Debug, PartialEq)]
pub enum Shading {
    /// One evaluation of the local model per triangle (centroid, face normal).
    Flat,
    /// The local model at the vertices, colours interpolated.
    Gouraud,
    /// Position and normal interpolated, the local model per pixel.
    Phong,
    /// Given vertex colours, interpolated: one list per object of [`Scene::objects`], one
    /// colour per vertex of the object's tessellation (a mesh's `positions`; for a sphere the
    /// vertices of [`crate::pipeline::tessellate`]).
    Baked(Vec<Vec<Vec3>>),
}

/// The radiance leaving `p` with unit normal `n` toward `eye`, by the local model above.
#[must_use]
pub fn local_model(scene: &Scene, material: &Material, p: Vec3, n: Vec3, eye: Vec3) -> Vec3 {
    let v = (eye - p).normalize_or_zero();
    let n = if n.dot(v) < 0.0 { -n } else { n };
    let mut radiance = material.emission + scene.ambient() * material.diffuse;
    for light in scene.lights() {
        let Light::Point {
            position,
            intensity,
        } = *light;
        let to_light = position - p;
        let r2 = to_light.length_squared();
        if r2 == 0.0 {
            continue;
        }
        let l = to_light / r2.sqrt();
        let cos_theta = n.dot(l);
        if cos_theta <= 0.0 {
            continue;
        }
        let mirror = 2.0 * cos_theta * n - l;
        let brdf = material.diffuse_brdf() + material.phong_brdf(mirror.dot(v));
        radiance += brdf * intensity * (cos_theta / r2);
    }
    radiance
}
