//! Hemicube form factors (Cohen and Greenberg 1985): the scene rendered five times around a
//! patch into `strahl-raster`'s item buffer, each cell adding its delta form factor to the
//! patch it shows.
//!
//! At the centre of patch `i`, in its frame `(t, b, n)`, the unit hemicube has a top face
//! `z = 1` and four half side faces. A top cell at `(x, y)` ∈ [−1, 1]² of area `ΔA = (2/R)²`
//! and a side cell at `(x, z)`, `z` ∈ [0, 1] the height above the patch plane, subtend
//!
//! ```text
//! ΔF_top = ΔA / (π (x² + y² + 1)²),     ΔF_side = z ΔA / (π (x² + z² + 1)²),
//! ```
//!
//! (the differential form factor to the cell, cos θᵢ cos θ_cell / (π r²) ΔA), and
//! `Fᵢⱼ ≈ Σ_{cells showing j} ΔF`: the differential form factor at the centre, taken for the
//! patch's (Nusselt's analogue). Each face is a 90° view rendered by the pipeline's
//! [`front_end`] and [`back_end`] (clipping, z-buffer, item buffer) at `R × R`, the side faces'
//! lower halves unused. A cell showing a patch's back counts for none.
//!
//! # Error and cost
//! Aliasing of the cells (a patch smaller than a cell's solid angle can be missed or doubled),
//! the centre-point approximation (poor for near, large neighbours), and `Σ ΔF = 1 − O(1/R²)`.
//! Each row rasterizes every patch five times: O(n) per row, O(n²) in all, with `3R²` cells.

use glam::{Vec2, Vec3};
use strahl_geometry::{Aabb, Frame};
use strahl_raster::back::back_end;
use strahl_raster::front::{Batch, front_end};
use strahl_raster::{ATTRS, ItemBuffer, ShadeInput, ShadedMesh, Shader, View};
use strahl_scene::Camera;

use crate::mesh::PatchMesh;

/// Shading nothing: only the item buffer is used.
struct Ids;

impl Shader for Ids {
    fn vertex(&self, _: &Batch, _: usize) -> [f32; ATTRS] {
        [0.0; ATTRS]
    }
    fn fragment(&self, _: &ShadeInput<'_>) -> Vec3 {
        Vec3::ZERO
    }
}

/// The patches' triangles as one batch for the rasterizer (primitive id = triangle index), and
/// the extent of the mesh that bounds every view's depth range.
#[derive(Clone, Debug)]
pub struct Hemicube {
    batch: Batch,
    extent: f32,
}

impl Hemicube {
    /// The hemicube renderer of `mesh`.
    #[must_use]
    pub fn new(mesh: &PatchMesh) -> Self {
        let (indices, _) = mesh.triangles();
        let bounds = mesh.positions.iter().fold(Aabb::EMPTY, |b, p| b.grow(*p));
        let extent = if bounds.is_empty() {
            0.0
        } else {
            bounds.extent().length()
        };
        Self {
            batch: Batch {
                object: 0,
                first_id: 0,
                single_id: false,
                mesh: ShadedMesh {
                    positions: mesh.positions.clone(),
                    normals: vec![Vec3::Z; mesh.positions.len()],
                    indices,
                },
            },
            extent,
        }
    }

    /// Row `i` of `mesh` (the mesh given to [`Hemicube::new`]) by a hemicube of `resolution`
    /// cells across its top face, triangle `k` belonging to patch `owner[k]`. Entries
    /// `(j, Fᵢⱼ)` in increasing `j`, zeros left out.
    #[must_use]
    pub fn row(
        &self,
        mesh: &PatchMesh,
        owner: &[u32],
        i: usize,
        resolution: u32,
    ) -> Vec<(u32, f32)> {
        let batch = &self.batch;
        let patch = &mesh.patches[i];
        let r = resolution.max(2) & !1;
        if patch.area <= 0.0 || patch.normal == Vec3::ZERO {
            return Vec::new();
        }
        // The box's diagonal bounds the distance from any patch to any other.
        let extent = self.extent;
        let (near, far) = (1e-5 * extent.max(1e-30), 2.0 * extent.max(1e-30));
        let frame = Frame::from_z(patch.normal);
        let (t, b, n) = (
            frame.to_world(Vec3::X),
            frame.to_world(Vec3::Y),
            patch.normal,
        );
        let eye = patch.centre;
        let faces = [
            (n, b, false),
            (t, n, true),
            (-t, n, true),
            (b, n, true),
            (-b, n, true),
        ];
        let cell_area = (2.0 / r as f32).powi(2);
        let mut sums = vec![0.0_f64; mesh.len()];
        let mut touched = Vec::new();
        for (dir, up, side) in faces {
            let camera = Camera::new(eye, eye + dir, up, 90.0, r, r);
            let view = View::new(&camera, near, far);
            let (cr, cu, cw) = camera.frame();
            let geometry = front_end(&view, std::slice::from_ref(batch), &Ids, false);
            let render = back_end(
                &geometry,
                std::slice::from_ref(batch),
                &Ids,
                r,
                r,
                Vec3::ZERO,
                None,
                r,
            );
            let rows = if side { r / 2 } else { r };
            for y in 0..rows {
                for x in 0..r {
                    let id = render.items.get(x, y);
                    if id == ItemBuffer::NONE {
                        continue;
                    }
                    let j = owner[id as usize] as usize;
                    let s = Vec2::new(
                        2.0 * (x as f32 + 0.5) / r as f32 - 1.0,
                        1.0 - 2.0 * (y as f32 + 0.5) / r as f32,
                    );
                    let d = cw + s.x * cr + s.y * cu;
                    if j == i || mesh.patches[j].normal.dot(d) >= 0.0 {
                        continue;
                    }
                    let q = 1.0 + s.length_squared();
                    let df =
                        if side { s.y } else { 1.0 } * cell_area / (std::f32::consts::PI * q * q);
                    if sums[j] == 0.0 {
                        touched.push(j as u32);
                    }
                    sums[j] += f64::from(df);
                }
            }
        }
        touched.sort_unstable();
        touched
            .into_iter()
            .map(|j| (j, sums[j as usize] as f32))
            .collect()
    }
}
