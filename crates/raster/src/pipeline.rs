//! The pipeline: the stages composed over a [`Scene`].
//!
//! 1. *Scene traversal* and *modeling transform*: [`Scene::objects`] in order; the scene
//!    already holds world coordinates (transforms are applied when it is built), so the
//!    modeling transform is the identity here. Spheres are tessellated ([`tessellate`]).
//! 2. *Trivial accept/reject* ([`classify_box`]): the object's bounding box in clip space; with
//!    outcodes `c_k` of its eight corners, `⋀ c_k ≠ 0` rejects, `⋁ c_k = 0` accepts.
//! 3. *Back-face culling* (optional): a triangle is back-facing when `(v₀ − e) · N ≥ 0`, `N`
//!    its geometric normal `(v₁ − v₀) × (v₂ − v₀)` and `e` the eye.
//! 4. *Lighting* ([`local_model`]) per triangle, vertex or pixel, by the [`Shading`] mode.
//! 5. *Viewing transform* ([`View`]) and *clipping* ([`clip_triangle`]).
//! 6. *Rasterization* with the z-buffer and item buffer ([`rasterize`]), *shading*, *display*
//!    (an [`Image`] of linear radiance, the background where nothing is visible).
//!
//! The primitive ids in the item buffer are those of [`Scene::primitives`]: faces of meshes
//! and one id per sphere, counted over the objects in order.

use std::f32::consts::PI;
use std::fmt;

use glam::Vec3;
use strahl_geometry::{Aabb, Sphere};
use strahl_scene::{Image, Object, Scene, Shape};

use crate::clip::{ATTRS, ClipOutcome, Vertex, clip_triangle, outcode};
use crate::raster::{DepthBuffer, ItemBuffer, ScreenVertex, rasterize};
use crate::shade::{Shading, local_model};
use crate::view::View;

/// The renderer's configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct Pipeline {
    /// How pixel colours are computed.
    pub shading: Shading,
    /// Whether back-facing triangles are discarded before clipping.
    pub cull_back_faces: bool,
    /// Rings of a sphere's tessellation (it has twice as many segments around).
    pub sphere_rings: u32,
}

impl Default for Pipeline {
    /// Gouraud shading, no culling, 24 rings per sphere.
    fn default() -> Self {
        Self {
            shading: Shading::Gouraud,
            cull_back_faces: false,
            sphere_rings: 24,
        }
    }
}

/// Counts per stage.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Objects whose box lies outside the view volume (skipped whole).
    pub objects_rejected: usize,
    /// Objects whose box lies inside it (their triangles skip clipping).
    pub objects_accepted: usize,
    /// Triangles that entered the pipeline (of objects not rejected).
    pub triangles: usize,
    /// Back-facing triangles culled.
    pub triangles_culled: usize,
    /// Triangles cut by the clipping planes.
    pub triangles_clipped: usize,
    /// Triangles found outside the view volume by clipping.
    pub triangles_rejected: usize,
    /// Triangles created by clipping (replacing the ones cut).
    pub triangles_created: usize,
    /// Pixel centres covered by rasterized triangles.
    pub fragments: usize,
    /// Fragments that passed the depth test and were shaded.
    pub fragments_shaded: usize,
    /// Fragments that failed the depth test.
    pub depth_failures: usize,
}

/// The pipeline's output.
#[derive(Clone, Debug, PartialEq)]
pub struct Render {
    /// The image (linear radiance).
    pub image: Image,
    /// The z-buffer (depth ∈ [0, 1], +∞ where nothing is visible).
    pub depth: DepthBuffer,
    /// The primitive visible at each pixel.
    pub items: ItemBuffer,
    /// Counts per stage.
    pub stats: Stats,
}

/// Bad input to [`Pipeline::render`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PipelineError {
    /// [`Shading::Baked`] colours that do not match the scene.
    BakedColours {
        /// The object (or `"<objects>"` for the number of lists).
        object: String,
        /// How many were needed.
        expected: usize,
        /// How many were given.
        got: usize,
    },
}

impl fmt::Display for PipelineError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::BakedColours {
                object,
                expected,
                got,
            } => write!(
                f,
                "baked colours of {object}: expected {expected} colours, got {got}"
            ),
        }
    }
}

impl std::error::Error for PipelineError {}

/// Where a bounding box lies relative to the view volume.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BoxClass {
    /// Entirely outside one clipping plane.
    Outside,
    /// Entirely inside all six.
    Inside,
    /// Neither: its triangles must be clipped.
    Straddling,
}

/// Trivial accept/reject of `bounds` by the outcodes of its corners in clip space.
#[must_use]
pub fn classify_box(view: &View, bounds: Aabb) -> BoxClass {
    let (mut all, mut any) = (0x3f_u8, 0_u8);
    for k in 0..8 {
        let corner = Vec3::new(
            if k & 1 == 0 {
                bounds.min.x
            } else {
                bounds.max.x
            },
            if k & 2 == 0 {
                bounds.min.y
            } else {
                bounds.max.y
            },
            if k & 4 == 0 {
                bounds.min.z
            } else {
                bounds.max.z
            },
        );
        let code = outcode(view.to_clip(corner));
        all &= code;
        any |= code;
    }
    match (all, any) {
        (0, 0) => BoxClass::Inside,
        (0, _) => BoxClass::Straddling,
        _ => BoxClass::Outside,
    }
}

/// A triangle mesh with per-vertex unit normals.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ShadedMesh {
    /// World positions.
    pub positions: Vec<Vec3>,
    /// Unit vertex normals.
    pub normals: Vec<Vec3>,
    /// Counter-clockwise faces seen from the front.
    pub indices: Vec<[u32; 3]>,
}

/// The triangles of `object`: a mesh with area-weighted vertex normals `Σ (v₁ − v₀) × (v₂ − v₀)`
/// over the faces at a vertex, normalised; or a sphere as `rings` rings of `2 · rings` segments
/// with the exact normals `(p − c)/r`.
#[must_use]
pub fn tessellate(object: &Object, rings: u32) -> ShadedMesh {
    match &object.shape {
        Shape::Mesh(m) => {
            let mut normals = vec![Vec3::ZERO; m.positions.len()];
            for f in 0..m.len() {
                let cross = m.triangle(f).cross();
                for i in m.indices[f] {
                    normals[i as usize] += cross;
                }
            }
            ShadedMesh {
                positions: m.positions.clone(),
                normals: normals
                    .into_iter()
                    .map(|n| n.normalize_or(Vec3::Z))
                    .collect(),
                indices: m.indices.clone(),
            }
        }
        Shape::Sphere(s) => sphere_mesh(s, rings.max(2)),
    }
}

fn sphere_mesh(s: &Sphere, rings: u32) -> ShadedMesh {
    let segments = 2 * rings;
    let mut mesh = ShadedMesh::default();
    for j in 0..=rings {
        let theta = PI * j as f32 / rings as f32;
        for i in 0..=segments {
            let phi = 2.0 * PI * i as f32 / segments as f32;
            let n = Vec3::new(
                theta.sin() * phi.cos(),
                theta.cos(),
                -theta.sin() * phi.sin(),
            );
            mesh.positions.push(s.center + s.radius * n);
            mesh.normals.push(n);
        }
    }
    let at = |i: u32, j: u32| j * (segments + 1) + i;
    for j in 0..rings {
        for i in 0..segments {
            let (a, b, c, d) = (at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j));
            if j > 0 {
                mesh.indices.push([a, b, d]);
            }
            if j + 1 < rings {
                mesh.indices.push([b, c, d]);
            }
        }
    }
    mesh
}

impl Pipeline {
    /// Renders `scene` from its camera.
    ///
    /// # Errors
    /// [`PipelineError::BakedColours`] when baked colours do not match the scene's objects.
    pub fn render(&self, scene: &Scene) -> Result<Render, PipelineError> {
        let camera = scene.camera();
        let view = View::for_bounds(camera, scene.bounds());
        let (w, h) = (camera.width(), camera.height());
        let eye = camera.position;
        let mut image = Image::new(w, h);
        image.pixels_mut().fill(scene.background());
        let (mut depth, mut items) = (DepthBuffer::new(w, h), ItemBuffer::new(w, h));
        let mut stats = Stats::default();
        let lists = match &self.shading {
            Shading::Baked(colours) => colours.len(),
            _ => scene.objects().len(),
        };
        if lists != scene.objects().len() {
            return Err(PipelineError::BakedColours {
                object: "<objects>".into(),
                expected: scene.objects().len(),
                got: lists,
            });
        }
        let mut first_id = 0_u32;
        let mut pieces = Vec::new();
        for (index, object) in scene.objects().iter().enumerate() {
            let id0 = first_id;
            first_id += object.primitive_count() as u32;
            let mesh = tessellate(object, self.sphere_rings);
            let class = classify_box(&view, Aabb::from_points(mesh.positions.iter().copied()));
            if class == BoxClass::Outside {
                stats.objects_rejected += 1;
                continue;
            }
            stats.objects_accepted += usize::from(class == BoxClass::Inside);
            let baked = match &self.shading {
                Shading::Baked(c) if c[index].len() != mesh.positions.len() => {
                    return Err(PipelineError::BakedColours {
                        object: object.name.clone(),
                        expected: mesh.positions.len(),
                        got: c[index].len(),
                    });
                }
                Shading::Baked(c) => Some(&c[index]),
                _ => None,
            };
            let material = scene.material(object.material);
            let shade = |p: Vec3, n: Vec3| local_model(scene, material, p, n, eye);
            let vertex_colours: Vec<Vec3> = match (&self.shading, baked) {
                (_, Some(c)) => c.clone(),
                (Shading::Gouraud, _) => (mesh.positions.iter().zip(&mesh.normals))
                    .map(|(&p, &n)| shade(p, n))
                    .collect(),
                _ => Vec::new(),
            };
            for (f, face) in mesh.indices.iter().enumerate() {
                stats.triangles += 1;
                let p = face.map(|i| mesh.positions[i as usize]);
                let cross = (p[1] - p[0]).cross(p[2] - p[0]);
                if self.cull_back_faces && (p[0] - eye).dot(cross) >= 0.0 {
                    stats.triangles_culled += 1;
                    continue;
                }
                let flat = match self.shading {
                    Shading::Flat => shade((p[0] + p[1] + p[2]) / 3.0, cross.normalize_or_zero()),
                    _ => Vec3::ZERO,
                };
                let verts = [0, 1, 2].map(|k| {
                    let i = face[k] as usize;
                    let mut attrs = [0.0; ATTRS];
                    if vertex_colours.is_empty() {
                        attrs[..3].copy_from_slice(&p[k].to_array());
                        attrs[3..6].copy_from_slice(&mesh.normals[i].to_array());
                    } else {
                        attrs[..3].copy_from_slice(&vertex_colours[i].to_array());
                    }
                    Vertex::new(view.to_clip(p[k]), attrs)
                });
                pieces.clear();
                if class == BoxClass::Inside {
                    pieces.push(verts);
                } else {
                    match clip_triangle(verts, &mut pieces) {
                        ClipOutcome::Inside => {}
                        ClipOutcome::Rejected => stats.triangles_rejected += 1,
                        ClipOutcome::Clipped { triangles } => {
                            stats.triangles_clipped += 1;
                            stats.triangles_created += triangles;
                        }
                    }
                }
                let id = match object.shape {
                    Shape::Mesh(_) => id0 + f as u32,
                    Shape::Sphere(_) => id0,
                };
                for piece in &pieces {
                    let screen = piece.map(|v| ScreenVertex::from_clip(&v, &view));
                    stats.fragments += rasterize(&screen, w, h, |frag| {
                        if !depth.test_and_set(frag.x, frag.y, frag.depth) {
                            stats.depth_failures += 1;
                            return;
                        }
                        stats.fragments_shaded += 1;
                        items.set(frag.x, frag.y, id);
                        let a = &frag.attrs;
                        let colour = match self.shading {
                            Shading::Flat => flat,
                            Shading::Phong => shade(
                                Vec3::from_slice(&a[..3]),
                                Vec3::from_slice(&a[3..6]).normalize_or_zero(),
                            ),
                            Shading::Gouraud | Shading::Baked(_) => Vec3::from_slice(&a[..3]),
                        };
                        image.set(frag.x, frag.y, colour);
                    });
                }
            }
        }
        Ok(Render {
            image,
            depth,
            items,
            stats,
        })
    }
}

#[cfg(test)]
#[path = "pipeline_tests.rs"]
mod tests;
