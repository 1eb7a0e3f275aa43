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
//! with `l` the unit direction to a light of intensity `I` at distance `r`, `L_a` the scene's
//! ambient term and `L_e` the emission ([`Material::diffuse_brdf`], [`Material::phong_brdf`]).
//! No shadows. The lights are the scene's [`PointSource`]s, as for the Whitted tracer: the
//! point lights, and each emitting object (area light) in the lecture's approximation, a point
//! at its centroid with the emitter's radiant intensity `I(ω) = L_e Σᵢ Aᵢ max(0, nᵢ · ω)`
//! ([`Scene::point_sources`]), so a scene lit by area lights only is lit here too.
//!
//! Shading modes (Gouraud 1971; Phong 1975): [`Shading::Flat`] evaluates `L` once per
//! triangle at its centroid with the face normal, [`Shading::Gouraud`] at the vertices with the
//! vertex normals and interpolates the colours, [`Shading::Phong`] interpolates position and
//! normal and evaluates `L` per pixel, [`Shading::Baked`] interpolates given vertex colours
//! (e.g. radiosities). [`SceneShader`] implements them as a [`Shader`].

use glam::Vec3;
use strahl_scene::{Material, PointSource, Scene};

use crate::clip::ATTRS;
use crate::front::Batch;
use crate::shader::{ShadeInput, Shader};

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
    /// vertices of [`crate::front::tessellate`]).
    Baked(Vec<Vec<Vec3>>),
}

/// The radiance leaving `p` with unit normal `n` toward `eye`, by the local model above, lit
/// by `lights` (e.g. [`Scene::point_sources`]) and the ambient radiance `ambient`.
#[must_use]
pub fn local_model(
    lights: &[PointSource],
    ambient: Vec3,
    material: &Material,
    p: Vec3,
    n: Vec3,
    eye: Vec3,
) -> Vec3 {
    let v = (eye - p).normalize_or_zero();
    let n = if n.dot(v) < 0.0 { -n } else { n };
    let mut radiance = material.emission + ambient * material.diffuse;
    for light in lights {
        let to_light = light.position() - p;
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
        radiance += brdf * light.intensity(-l) * (cos_theta / r2);
    }
    radiance
}

/// The built-in [`Shading`] modes with the scene's materials and lights.
///
/// Attributes: Gouraud and baked carry the colour in `attrs[0..3]`; Phong the world position
/// in `attrs[0..3]` and the normal in `attrs[3..6]`; flat shading uses [`Shader::face`].
#[derive(Clone, Copy, Debug)]
pub struct SceneShader<'a> {
    /// The scene whose materials and ambient term are used.
    pub scene: &'a Scene,
    /// The lights: [`Scene::point_sources`] of the scene, or others.
    pub lights: &'a [PointSource],
    /// The mode (baked colours must match the batches: [`crate::Pipeline::render`] checks).
    pub shading: &'a Shading,
    /// The eye.
    pub eye: Vec3,
}

impl SceneShader<'_> {
    fn material(&self, batch: &Batch) -> &Material {
        self.scene
            .material(self.scene.objects()[batch.object].material)
    }

    fn shade(&self, batch: &Batch, p: Vec3, n: Vec3) -> Vec3 {
        let m = self.material(batch);
        local_model(self.lights, self.scene.ambient(), m, p, n, self.eye)
    }
}

fn pack(a: Vec3, b: Vec3) -> [f32; ATTRS] {
    let mut attrs = [0.0; ATTRS];
    attrs[..3].copy_from_slice(&a.to_array());
    attrs[3..6].copy_from_slice(&b.to_array());
    attrs
}

impl Shader for SceneShader<'_> {
    fn vertex(&self, batch: &Batch, vertex: usize) -> [f32; ATTRS] {
        let (p, n) = (batch.mesh.positions[vertex], batch.mesh.normals[vertex]);
        match self.shading {
            Shading::Flat => [0.0; ATTRS],
            Shading::Gouraud => pack(self.shade(batch, p, n), Vec3::ZERO),
            Shading::Phong => pack(p, n),
            Shading::Baked(colours) => pack(colours[batch.object][vertex], Vec3::ZERO),
        }
    }

    fn face(&self, batch: &Batch, face: usize) -> Vec3 {
        if *self.shading != Shading::Flat {
            return Vec3::ZERO;
        }
        let p = batch.mesh.indices[face].map(|i| batch.mesh.positions[i as usize]);
        let n = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
        self.shade(batch, (p[0] + p[1] + p[2]) / 3.0, n)
    }

    fn fragment(&self, f: &ShadeInput<'_>) -> Vec3 {
        let a = f.attrs;
        match self.shading {
            Shading::Flat => f.face_constant,
            Shading::Phong => self.shade(
                f.batch,
                Vec3::from_slice(&a[..3]),
                Vec3::from_slice(&a[3..6]).normalize_or_zero(),
            ),
            Shading::Gouraud | Shading::Baked(_) => Vec3::from_slice(&a[..3]),
        }
    }
}
