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
//!
//! An environment ([`strahl_scene::Environment`]) lights diffuse surfaces by its unoccluded
//! irradiance, `L_a = E(n)/π` added to the ambient term, and is the background of pixels no
//! triangle covers.
//!
//! Textures and vertex colours ([`strahl_scene::material`]): Phong shading evaluates the
//! material per pixel, at the texture coordinates and colour interpolated with the
//! barycentrics of the pixel's world position in its face (a sphere's texture coordinates are
//! its `(φ/2π, θ/π)` at that point, as the tracers'), and mip-maps with the footprint of the
//! pixel's ray cone, as the tracers' camera rays do: the pixel's angle times the distance over
//! the cosine, in texture units ([`strahl_scene::Mesh::uv_scale`]). Gouraud shading evaluates
//! the lighting at the vertices with ρ untextured, interpolates it with the texture
//! coordinates, and multiplies by the diffuse texture per pixel (OpenGL's "modulate"): exact
//! for the diffuse term at the vertices, since the local model is linear in ρ; specular and
//! emission textures are taken at the vertices, and the lookup is bilinear (no footprint). On a
//! tessellated sphere, whose texture coordinates jump at the seam, Gouraud takes the whole
//! textured material at the vertices.

use glam::{Vec2, Vec3, Vec4};
use strahl_geometry::Sphere;
use strahl_scene::{Attributes, Material, Object, PointSource, Scene, Shape};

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

    #[inline(always)]
    fn shade(&self, batch: &Batch, p: Vec3, n: Vec3) -> Vec3 {
        let m = self.material(batch);
        local_model(self.lights, self.ambient(p, n), m, p, n, self.eye)
    }

    /// The ambient radiance at `p` with normal `n`: the scene's ambient term, plus an
    /// environment's unoccluded irradiance `E(n)/π` on the side facing the eye (the
    /// documented approximation of [`strahl_scene::environment`]).
    #[inline(always)]
    fn ambient(&self, p: Vec3, n: Vec3) -> Vec3 {
        let a = self.scene.ambient();
        match self.scene.environment() {
            Some(e) => {
                let n = if n.dot(self.eye - p) < 0.0 { -n } else { n };
                a + e.irradiance(n) / std::f32::consts::PI
            }
            None => a,
        }
    }

    /// The object of `batch`, if its material varies over its surface.
    #[inline]
    fn textured(&self, batch: &Batch) -> Option<&Object> {
        if !self.scene.is_textured() {
            return None;
        }
        let o = &self.scene.objects()[batch.object];
        let colours = matches!(&o.shape, Shape::Mesh(m) if m.has_colors());
        (colours || !self.scene.material(o.material).maps.is_empty()).then_some(o)
    }

    /// The local model at `p` with normal `n` on face `face` of `batch` of the textured
    /// object `o` (out of line: the untextured path stays small).
    #[inline(never)]
    fn shade_textured(&self, o: &Object, batch: &Batch, face: usize, p: Vec3, n: Vec3) -> Vec3 {
        let face = if batch.single_id { 0 } else { face };
        let (m, n) = self.material_at(o, face, p, n);
        local_model(self.lights, self.ambient(p, n), &m, p, n, self.eye)
    }

    /// Gouraud's textured fragment: the diffuse lighting times the diffuse texture at the
    /// interpolated texture coordinates, plus the rest.
    #[inline(never)]
    fn modulate(&self, o: &Object, a: &[f32; ATTRS]) -> Vec3 {
        let m = self.scene.material(o.material);
        let uv = Vec2::new(a[6], a[7]);
        let t = m
            .maps
            .diffuse
            .map_or(Vec3::ONE, |id| self.scene.texture(id).lookup(uv).truncate());
        Vec3::from_slice(&a[..3]) * t + Vec3::from_slice(&a[3..6])
    }

    /// The material at world point `p` with normal `n` on face `face` of a textured object,
    /// and the normal bent by its normal map, if any.
    fn material_at(&self, o: &Object, face: usize, p: Vec3, n: Vec3) -> (Material, Vec3) {
        let (attrs, scale, b) = match &o.shape {
            Shape::Mesh(m) => {
                let t = m.triangle(face);
                let c = t.cross();
                let area = |a: Vec3, b: Vec3| (a - p).cross(b - p).dot(c);
                let b = Vec2::new(area(t.v2, t.v0), area(t.v0, t.v1)) / c.length_squared();
                (o.attributes(face, b), m.uv_scale(face), b)
            }
            Shape::Sphere(s) => {
                let uv = Sphere::uv((p - s.center) / s.radius);
                (o.attributes(0, uv), None, uv)
            }
        };
        let footprint = scale.map(|k| {
            let v = self.eye - p;
            let distance = v.length();
            let cos = (n.dot(v) / distance).abs().max(0.1);
            let camera = self.scene.camera();
            let tan = (camera.vertical_fov_degrees.to_radians() * 0.5).tan();
            distance * (2.0 * tan / camera.height() as f32) / cos * k
        });
        let material = self.scene.material_at(o.material, &attrs, footprint);
        // A normal map bends the interpolated normal, as in the tracers.
        let bent = self
            .scene
            .material(o.material)
            .maps
            .normal
            .and_then(|_| self.scene.shading_normal(o, face, b, &attrs, footprint));
        (material, bent.unwrap_or(n))
    }

    /// Gouraud's vertex attributes on a textured object: the diffuse lighting with ρ
    /// untextured in `[0..3]`, the rest in `[3..6]`, the texture coordinates in `[6..8]`.
    #[inline(never)]
    fn gouraud_textured(&self, o: &Object, batch: &Batch, vertex: usize) -> [f32; ATTRS] {
        let (p, n) = (batch.mesh.positions[vertex], batch.mesh.normals[vertex]);
        let ambient = self.ambient(p, n);
        let Shape::Mesh(m) = &o.shape else {
            let attrs = Attributes {
                uv: Some(Sphere::uv(n)),
                ..Attributes::default()
            };
            let material = self.scene.material_at(o.material, &attrs, None);
            return pack(
                local_model(self.lights, ambient, &material, p, n, self.eye),
                Vec3::ZERO,
            );
        };
        let attrs = Attributes {
            normal: None,
            uv: m.uvs.get(vertex).copied(),
            color: m.colors.get(vertex).copied(),
        };
        let textured = self.scene.material_at(o.material, &attrs, None);
        let base = self.scene.material(o.material);
        let colour = attrs.color.map_or(Vec3::ONE, Vec4::truncate);
        let diffuse = Material {
            diffuse: base.diffuse * colour,
            ..Material::default()
        };
        let rest = Material {
            diffuse: Vec3::ZERO,
            ..textured
        };
        let mut a = pack(
            local_model(self.lights, ambient, &diffuse, p, n, self.eye),
            local_model(self.lights, ambient, &rest, p, n, self.eye),
        );
        a[6..8].copy_from_slice(&attrs.uv.unwrap_or(Vec2::ZERO).to_array());
        a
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
            Shading::Gouraud => match self.textured(batch) {
                Some(o) => self.gouraud_textured(o, batch, vertex),
                None => pack(self.shade(batch, p, n), Vec3::ZERO),
            },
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
        let centroid = (p[0] + p[1] + p[2]) / 3.0;
        match self.textured(batch) {
            Some(o) => self.shade_textured(o, batch, face, centroid, n),
            None => self.shade(batch, centroid, n),
        }
    }

    fn discards(&self) -> bool {
        self.scene.has_cutouts()
    }

    /// The alpha test of a cut-out material, at the texture coordinates of the fragment: from
    /// its world position (Phong), its interpolated coordinates (Gouraud on a mesh), or, for
    /// flat shading and Gouraud on a sphere (which carry no per-pixel coordinates), never.
    fn discard(&self, f: &ShadeInput<'_>) -> bool {
        let o = &self.scene.objects()[f.batch.object];
        if !self.scene.material(o.material).is_cut_out() {
            return false;
        }
        let a = f.attrs;
        let attrs = match (self.shading, &o.shape) {
            (Shading::Phong, Shape::Mesh(m)) => {
                let face = f.face as usize;
                let p = Vec3::from_slice(&a[..3]);
                let t = m.triangle(face);
                let c = t.cross();
                let area = |u: Vec3, v: Vec3| (u - p).cross(v - p).dot(c);
                let b = Vec2::new(area(t.v2, t.v0), area(t.v0, t.v1)) / c.length_squared();
                o.attributes(face, b)
            }
            (Shading::Phong, Shape::Sphere(s)) => {
                let p = Vec3::from_slice(&a[..3]);
                o.attributes(0, Sphere::uv((p - s.center) / s.radius))
            }
            (Shading::Gouraud, Shape::Mesh(_)) => Attributes {
                uv: Some(Vec2::new(a[6], a[7])),
                ..Attributes::default()
            },
            _ => return false,
        };
        self.scene.is_cut(o.material, &attrs)
    }

    fn fragment(&self, f: &ShadeInput<'_>) -> Vec3 {
        let a = f.attrs;
        match self.shading {
            Shading::Flat => f.face_constant,
            Shading::Phong => {
                let p = Vec3::from_slice(&a[..3]);
                let n = Vec3::from_slice(&a[3..6]).normalize_or_zero();
                match self.textured(f.batch) {
                    Some(o) => self.shade_textured(o, f.batch, f.face as usize, p, n),
                    None => self.shade(f.batch, p, n),
                }
            }
            Shading::Gouraud => match self.textured(f.batch) {
                Some(o) if matches!(o.shape, Shape::Mesh(_)) => self.modulate(o, a),
                _ => Vec3::from_slice(&a[..3]),
            },
            Shading::Baked(_) => Vec3::from_slice(&a[..3]),
        }
    }
}
