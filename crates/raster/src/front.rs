//! The front end (geometry processing): scene traversal, modeling transform, trivial
//! accept/reject, back-face culling, lighting, viewing transform and clipping.
//!
//! 1. *Scene traversal* and *modeling transform* ([`traverse`]): [`Scene::objects`] in order,
//!    one [`Batch`] each. The scene already holds world coordinates (transforms are applied
//!    when it is built), so the modeling transform is the identity; spheres are tessellated
//!    ([`tessellate`]).
//! 2. *Trivial accept/reject* ([`classify_box`]): the batch's bounding box in clip space; with
//!    outcodes `c_k` of its eight corners, `⋀ c_k ≠ 0` rejects, `⋁ c_k = 0` accepts.
//! 3. *Back-face culling* (optional): a triangle is back-facing when `(v₀ − e) · N ≥ 0`, `N`
//!    its geometric normal `(v₁ − v₀) × (v₂ − v₀)` and `e` the eye.
//! 4. *Lighting*: [`Shader::vertex`] per vertex, [`Shader::face`] per triangle.
//! 5. *Viewing transform* ([`View`]) and *clipping* ([`clip_triangle`]) of the triangles of
//!    straddling batches, then the perspective divide and viewport: [`ScreenTriangle`]s.
//!
//! Batches are processed in order and, with the `parallel` feature, their vertices and faces
//! in parallel chunks whose results are concatenated in order: the output does not depend on
//! the thread count.

use std::f32::consts::PI;

use glam::Vec3;
use strahl_geometry::{Aabb, Sphere};
use strahl_scene::{Object, Scene, Shape};

use crate::clip::{ClipOutcome, Vertex, clip_triangle, outcode};
use crate::par;
use crate::pipeline::Stats;
use crate::raster::ScreenVertex;
use crate::shader::Shader;
use crate::view::View;

/// One object of the scene as triangles: the data between traversal and the later stages.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Batch {
    /// Index of the object in [`Scene::objects`].
    pub object: usize,
    /// The object's first primitive id in [`Scene::primitives`] order.
    pub first_id: u32,
    /// Whether the whole batch is one primitive (a tessellated sphere).
    pub single_id: bool,
    /// The triangles.
    pub mesh: ShadedMesh,
}

impl Batch {
    /// The primitive id of face `face`, as the item buffer stores it.
    #[must_use]
    pub fn primitive(&self, face: usize) -> u32 {
        if self.single_id {
            self.first_id
        } else {
            self.first_id + face as u32
        }
    }
}

/// Scene traversal and modeling transform: one [`Batch`] per object, in order, spheres as
/// `sphere_rings` rings ([`tessellate`]).
#[must_use]
pub fn traverse(scene: &Scene, sphere_rings: u32) -> Vec<Batch> {
    let mut first_id = 0_u32;
    let mut batches = Vec::with_capacity(scene.objects().len());
    for (object, o) in scene.objects().iter().enumerate() {
        batches.push(Batch {
            object,
            first_id,
            single_id: matches!(o.shape, Shape::Sphere(_)),
            mesh: tessellate(o, sphere_rings),
        });
        first_id += o.primitive_count() as u32;
    }
    batches
}

/// A triangle on the screen: the data between the front end and rasterization.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ScreenTriangle {
    /// The vertices after clipping, the divide by w and the viewport.
    pub vertices: [ScreenVertex; 3],
    /// Index of the batch in the list given to [`front_end`].
    pub batch: u32,
    /// The face of the batch (a clipped face yields several triangles with the same face).
    pub face: u32,
    /// [`Shader::face`] of the face.
    pub face_constant: Vec3,
}

/// The front end's output.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Geometry {
    /// The triangles to rasterize, in batch and face order.
    pub triangles: Vec<ScreenTriangle>,
    /// The front end's counts (the fragment counts are zero).
    pub stats: Stats,
}

/// Faces per parallel chunk of the front end.
const CHUNK: usize = 4096;

/// Runs stages 2–5 on `batches`: trivial accept/reject, culling (when `cull_back_faces`),
/// lighting by `shader`, viewing transform and clipping.
///
/// # Complexity
/// O(vertices + faces) of the batches not rejected.
#[must_use]
pub fn front_end(
    view: &View,
    batches: &[Batch],
    shader: &dyn Shader,
    cull_back_faces: bool,
) -> Geometry {
    let mut out = Geometry::default();
    for (b, batch) in batches.iter().enumerate() {
        let mesh = &batch.mesh;
        let class = classify_box(view, Aabb::from_points(mesh.positions.iter().copied()));
        if class == BoxClass::Outside {
            out.stats.objects_rejected += 1;
            continue;
        }
        out.stats.objects_accepted += usize::from(class == BoxClass::Inside);
        let lit = par::map(mesh.positions.len(), |v| {
            Vertex::new(view.to_clip(mesh.positions[v]), shader.vertex(batch, v))
        });
        let chunks = mesh.indices.len().div_ceil(CHUNK);
        let parts = par::map(chunks, |c| {
            let mut stats = Stats::default();
            let mut tris = Vec::new();
            let mut pieces = Vec::new();
            let faces = c * CHUNK..((c + 1) * CHUNK).min(mesh.indices.len());
            for f in faces {
                let face = mesh.indices[f];
                stats.triangles += 1;
                if cull_back_faces {
                    let p = face.map(|i| mesh.positions[i as usize]);
                    if (p[0] - view.eye).dot((p[1] - p[0]).cross(p[2] - p[0])) >= 0.0 {
                        stats.triangles_culled += 1;
                        continue;
                    }
                }
                let verts = face.map(|i| lit[i as usize]);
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
                if pieces.is_empty() {
                    continue;
                }
                let face_constant = shader.face(batch, f);
                tris.extend(pieces.iter().map(|piece| ScreenTriangle {
                    vertices: piece.map(|v| ScreenVertex::from_clip(&v, view)),
                    batch: b as u32,
                    face: f as u32,
                    face_constant,
                }));
            }
            (tris, stats)
        });
        for (tris, stats) in parts {
            out.triangles.extend(tris);
            out.stats += stats;
        }
    }
    out
}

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

/// The triangles of `object`: a mesh with its own shading normals ([`strahl_scene::Mesh::normals`])
/// or, where it has none (or a repaired zero one), area-weighted vertex normals
/// `Σ (v₁ − v₀) × (v₂ − v₀)` over the faces at a vertex, normalised; or a sphere as `rings`
/// rings of `2 · rings` segments with the exact normals `(p − c)/r`. A mesh keeps its vertex
/// order, so the faces are the scene mesh's.
#[must_use]
pub fn tessellate(object: &Object, rings: u32) -> ShadedMesh {
    match &object.shape {
        Shape::Mesh(m) => {
            let mut normals = vec![Vec3::ZERO; m.positions.len()];
            if m.normals.is_empty() || m.normals.contains(&Vec3::ZERO) {
                for f in 0..m.len() {
                    let cross = m.triangle(f).cross();
                    for i in m.indices[f] {
                        normals[i as usize] += cross;
                    }
                }
            }
            for (n, &given) in normals.iter_mut().zip(&m.normals) {
                if given != Vec3::ZERO {
                    *n = given;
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
