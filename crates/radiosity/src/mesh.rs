//! Meshing: the scene's surfaces cut into patches.
//!
//! Each planar face of an object is meshed on its own, as in Cohen et al. (1988): a quad (two
//! consecutive coplanar triangles `(a, b, c)`, `(a, c, d)`, the way quads are stored) becomes an
//! `m × n` grid of bilinear cells, `m = ⌈|b − a| / h⌉`, `n = ⌈|d − a| / h⌉` for the maximum edge
//! `h`; any other triangle becomes `k²` similar triangles, `k = ⌈longest edge / h⌉`. The
//! patches of a face share their vertices, so vertex radiosities interpolate without cracks
//! inside the face (faces meet at creases, where radiosity is discontinuous anyway). Spheres
//! are tessellated first (`strahl_raster::front::tessellate`), one patch per triangle.
//!
//! An emitter that reflects nothing (`ρ = 0`) is not subdivided: its radiosity is its
//! emission, uniform over each face.
//!
//! A patch's reflectance is its material's diffuse `ρ` (the radiosity method treats every
//! surface as Lambertian) and its emission the exitance `E = π L_e` of the material's radiance.
//! Patches are one-sided: they emit and receive on the side their normal (by the right-hand
//! rule of the winding) faces.
//!
//! # Textured surfaces and vertex colours
//!
//! Where a material's diffuse or emission map, or a mesh's vertex colours, vary over a surface
//! (the formulas of [`strahl_scene::material`]: `ρ(uv) = min(ρ ⊙ T_d(uv) ⊙ c, 0.999)`,
//! `L_e(uv) = L_e ⊙ T_e(uv)`), a patch takes the *average* over its area, integrated, not
//! sampled at a point:
//!
//! ```text
//! ρₚ = min(ρ ⊙ T̄_d ⊙ c̄, 0.999),   Eₚ = π L_e ⊙ T̄_e,
//! T̄ = (1/Aₚ) ∫ₚ T(uv(x)) dA = Σₖ Aₖ T̄ₖ / Σₖ Aₖ,   c̄ = Σₖ Aₖ (c₀ + c₁ + c₂)ₖ/3 / Σₖ Aₖ
//! ```
//!
//! over the pieces `k` of the patch (below), `Aₖ` their world areas, `T̄ₖ` the exact mean of
//! the texture's nearest (piecewise-constant) reconstruction, with its wrap mode, over the
//! piece's uv triangle ([`strahl_scene::Texture::triangle_average`]), and `(c₀, c₁, c₂)ₖ` the
//! colours at the piece's corners: a linearly interpolated colour's mean over a triangle is
//! the mean of its three vertex values, exactly.
//!
//! - **Where the uv come from.** Patches subdivide the input faces, so every patch vertex lies
//!   on its face and takes the face's uv and colour by its barycentrics there (a face's uv are
//!   affine over it). A triangle's `k²` sub-triangles lie inside it: one piece each. A quad's
//!   grid cells do not respect its diagonal `a c` (the cells are bilinear, and `m ≠ n` cells
//!   straddle it), and the two faces `(a, b, c)`, `(a, c, d)` may carry different affine uv
//!   maps (a uv seam along the diagonal, or a quad textured non-affinely): each of a cell's two
//!   triangles is therefore clipped by the diagonal, and each part is interpolated in its own
//!   face, which is exact where assigning each patch *vertex* to a face would not be. Inside
//!   one face uv is affine, so a piece's uv area is a fixed multiple of its world area and the
//!   uv-area-weighted mean equals the world-area-weighted one; across the two faces of a quad
//!   only the world areas are right, and they are used. A nearly planar quad's (within 0.8°)
//!   cell corners are projected onto the face for their barycentrics.
//! - **Spheres** are tessellated; a patch vertex takes [`strahl_geometry::Sphere::uv`] of its
//!   direction from the centre, `(φ/2π, θ/π)` about +z. A patch straddling the seam (its `u`
//!   spanning more than ½) is unwrapped (1 added to the small `u`), split at `u = 1` and the
//!   part beyond shifted back by one period, which is exact for every wrap mode; a vertex at a
//!   pole, where `u` is undefined, becomes the segment from its neighbours' `u` (the edges
//!   there are meridians). This stays an approximation: uv is not affine over a sphere's
//!   patch, and uv area is not the sphere's area element `sin θ dθ dφ`.
//! - **Products of means.** `T̄_d ⊙ c̄` is not the mean of `T_d ⊙ c` when both vary over a
//!   patch (their covariance is missing); it is exact when only one of them varies (or
//!   neither). Likewise the clamp to 0.999 is taken of the mean: where a bright texture
//!   exceeds it pointwise, `min(mean, 0.999)` is at least the mean of the clamped values.
//! - The texture means use the nearest reconstruction, whatever the texture's filter: over a
//!   patch a bilinear filter's mean differs from it only near texel edges, and over a whole
//!   period not at all. A textured surface without texture coordinates takes the texture's
//!   mean over a period ([`strahl_scene::Texture::average`]), as the scene does. Specular
//!   maps do not matter (radiosity is diffuse).
//! - A textured emitter that reflects nothing is subdivided like any other surface (its
//!   emission varies over each face).
//! - Without diffuse or emission maps (that matter: a map on ρ = 0 or L_e = 0 does not) and
//!   without vertex colours, a patch has the material's `ρ` and `E` exactly as they are, and
//!   nothing of this is computed.
//!
//! How a solution with textures is displayed is in [`crate::display`].

use std::ops::Range;

use glam::Vec3;
use strahl_geometry::{Primitive, Triangle};
use strahl_raster::front::tessellate;
use strahl_scene::{Mesh, ObjectDesc, Scene, Shape};

use crate::RadiosityError;

mod average;
mod contact;

use average::{Face, Surface};

/// The most patches a mesh may have: 2¹⁸. Ray-cast rows hold up to one entry per ray, so the
/// matrix at 1024 rays per patch stays within ~2.7·10⁸ entries (a few GiB); the O(n²) methods
/// are far slower long before this.
pub const MAX_PATCHES: usize = 1 << 18;

/// How finely surfaces are cut.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Meshing {
    /// About this many patches over the scene's surface area `A`: patches of at most
    /// `√(A / count)` a side, whatever the scene's unit (the real count is somewhat higher, as
    /// faces round their grids up: 2645 on the Cornell box for 2000).
    PatchCount(u32),
    /// Patches of at most this many scene units a side.
    MaxEdge(f32),
}

impl Default for Meshing {
    /// About 2000 patches ([`Meshing::PatchCount`]), scale-free.
    fn default() -> Self {
        Self::PatchCount(2000)
    }
}

impl Meshing {
    /// Patches of about `area` each (`max_edge = √area`).
    #[must_use]
    pub fn for_patch_area(area: f32) -> Self {
        Self::MaxEdge(area.sqrt())
    }

    /// The longest side a patch of `scene` may have.
    #[must_use]
    pub fn max_edge(&self, scene: &Scene) -> f32 {
        match *self {
            Self::MaxEdge(e) => e,
            Self::PatchCount(count) => {
                let area: f32 = scene.objects().iter().map(|o| o.area()).sum();
                (area / count.max(1) as f32).sqrt()
            }
        }
    }
}

/// A patch: a planar triangle or (nearly planar) quad of the mesh.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Patch {
    /// Index of its object in [`Scene::objects`].
    pub object: u32,
    /// Its vertices, counter-clockwise seen from the front; a triangle repeats its last one.
    pub corners: [u32; 4],
    /// Whether it is a quad (else `corners[3] == corners[2]`).
    pub quad: bool,
    /// The unit normal (of the diagonals' cross product for a quad).
    pub normal: Vec3,
    /// The centroid.
    pub centre: Vec3,
    /// The area (the two triangles' for a quad).
    pub area: f32,
}

/// The scene as patches: the radiosity method's geometry.
#[derive(Clone, Debug, PartialEq)]
pub struct PatchMesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// The patches.
    pub patches: Vec<Patch>,
    /// Diffuse reflectance ρ per patch, each channel in [0, 1): the mean over the patch where
    /// textures or vertex colours vary (see the [module
    /// docs](self#textured-surfaces-and-vertex-colours)).
    pub reflectance: Vec<Vec3>,
    /// Emitted exitance E = π L_e per patch (W/m² per channel), the mean over the patch where
    /// an emission map varies.
    pub emission: Vec<Vec3>,
    /// The vertices of each object of the scene, in order.
    pub object_vertices: Vec<Range<u32>>,
    /// The scene's point lights, which radiosity ignores (it knows emitting surfaces only);
    /// counted for [`crate::Solved::unlit`].
    pub point_lights: usize,
}

impl PatchMesh {
    /// Meshes `scene` with `meshing`.
    ///
    /// # Errors
    /// [`RadiosityError::Meshing`] for a non-finite or non-positive `max_edge`, a patch count
    /// of 0 or more than
    /// [`MAX_PATCHES`] patches; [`RadiosityError::Reflectance`] for a diffuse reflectance of 1
    /// or more (the system would not converge), or a patch's textured reflectance that is
    /// negative or not finite; [`RadiosityError::Emission`] for a negative or non-finite
    /// emission, also a patch's textured one (an unchecked [`strahl_scene::Texture::constant`]
    /// can cause both).
    pub fn new(scene: &Scene, meshing: &Meshing) -> Result<Self, RadiosityError> {
        if *meshing == Meshing::PatchCount(0) {
            return Err(RadiosityError::Meshing("a patch count of 0".into()));
        }
        let h = meshing.max_edge(scene);
        if !(h.is_finite() && h > 0.0) {
            return Err(RadiosityError::Meshing(format!(
                "max_edge must be finite and positive, got {h}"
            )));
        }
        Self::build(scene, h)
    }

    /// No patches, and the count of the scene's point lights.
    pub(crate) fn empty(point_lights: usize) -> Self {
        Self {
            positions: Vec::new(),
            patches: Vec::new(),
            reflectance: Vec::new(),
            emission: Vec::new(),
            object_vertices: Vec::new(),
            point_lights,
        }
    }

    /// [`PatchMesh::new`] with patches of at most `h` a side (`h` may be infinite).
    fn build(scene: &Scene, h: f32) -> Result<Self, RadiosityError> {
        let mut mesh = Self::empty(scene.lights().len());
        for (index, object) in scene.objects().iter().enumerate() {
            let material = scene.material(object.material);
            let name = &object.name;
            for (c, v) in material.diffuse.to_array().into_iter().enumerate() {
                if !(0.0..1.0).contains(&v) {
                    return Err(RadiosityError::Reflectance {
                        object: name.clone(),
                        channel: c,
                        value: v,
                    });
                }
            }
            let e = material.emission;
            if !e.is_finite() || e.min_element() < 0.0 {
                return Err(RadiosityError::Emission {
                    object: name.clone(),
                    value: e,
                });
            }
            let start = mesh.positions.len() as u32;
            let before = mesh.patches.len();
            let surface = Surface::new(scene, material, &object.shape);
            // An emitter that reflects nothing has B = E, uniform: one patch per face (unless
            // an emission map varies E over it).
            let h = if e.max_element() > 0.0
                && material.diffuse == Vec3::ZERO
                && !surface.as_ref().is_some_and(Surface::emission_varies)
            {
                f32::INFINITY
            } else {
                h
            };
            let mut faces = Vec::new();
            match &object.shape {
                Shape::Mesh(m) => mesh.add_mesh(index as u32, m, h, &mut faces)?,
                Shape::Sphere(_) => {
                    let t = tessellate(object, 16);
                    mesh.check_size(t.indices.len() as f32)?;
                    let base = mesh.positions.len() as u32;
                    mesh.positions.extend(&t.positions);
                    for f in &t.indices {
                        mesh.push(index as u32, f.map(|i| base + i), None);
                    }
                    faces.push((before..mesh.patches.len(), Face::Triangle(0)));
                }
            }
            if let Some(surface) = surface {
                for (patches, face) in faces {
                    for i in patches {
                        let means = surface.means(face, &mesh.polygon(i));
                        let (rho, e) = surface.values(&means).map_err(|bad| match bad {
                            (Some(rho), _) => {
                                let (channel, value) = rho
                                    .to_array()
                                    .into_iter()
                                    .enumerate()
                                    .find(|(_, v)| !(v.is_finite() && *v >= 0.0))
                                    .unwrap_or((0, rho.x));
                                RadiosityError::Reflectance {
                                    object: name.clone(),
                                    channel,
                                    value,
                                }
                            }
                            (None, value) => RadiosityError::Emission {
                                object: name.clone(),
                                value,
                            },
                        })?;
                        mesh.reflectance.push(rho);
                        mesh.emission.push(e);
                    }
                }
            } else {
                let added = mesh.patches.len() - before;
                mesh.reflectance
                    .extend(std::iter::repeat_n(material.diffuse, added));
                mesh.emission
                    .extend(std::iter::repeat_n(std::f32::consts::PI * e, added));
            }
            mesh.object_vertices
                .push(start..mesh.positions.len() as u32);
        }
        Ok(mesh)
    }

    /// An error if `more` patches (a float: a grid's count may overflow any integer) would
    /// exceed [`MAX_PATCHES`].
    fn check_size(&self, more: f32) -> Result<(), RadiosityError> {
        if self.patches.len() as f32 + more > MAX_PATCHES as f32 {
            return Err(RadiosityError::Meshing(format!(
                "more than {MAX_PATCHES} patches: raise max_edge"
            )));
        }
        Ok(())
    }

    /// Meshes `m`'s faces, recording the patches each one (or each quad) became in `faces`.
    fn add_mesh(
        &mut self,
        object: u32,
        m: &Mesh,
        h: f32,
        faces: &mut Vec<(Range<usize>, Face)>,
    ) -> Result<(), RadiosityError> {
        let mut f = 0;
        while f < m.len() {
            let t = m.indices[f].map(|i| m.positions[i as usize]);
            let before = self.patches.len();
            if f + 1 < m.len() {
                let u = m.indices[f + 1].map(|i| m.positions[i as usize]);
                if let Some(quad) = as_quad(t, u) {
                    self.add_quad(object, quad, h)?;
                    faces.push((before..self.patches.len(), Face::Quad(f)));
                    f += 2;
                    continue;
                }
            }
            self.add_triangle(object, t, h)?;
            faces.push((before..self.patches.len(), Face::Triangle(f)));
            f += 1;
        }
        Ok(())
    }

    fn add_quad(&mut self, object: u32, q: [Vec3; 4], h: f32) -> Result<(), RadiosityError> {
        let cells = |a: Vec3, b: Vec3, c: Vec3, d: Vec3| {
            (((b - a).length().max((c - d).length())) / h)
                .ceil()
                .max(1.0)
        };
        let (m, n) = (cells(q[0], q[1], q[2], q[3]), cells(q[0], q[3], q[2], q[1]));
        self.check_size(m * n)?;
        let (m, n) = (m as u32, n as u32);
        let base = self.positions.len() as u32;
        for j in 0..=n {
            let v = j as f32 / n as f32;
            for i in 0..=m {
                let u = i as f32 / m as f32;
                let bottom = q[0].lerp(q[1], u);
                let top = q[3].lerp(q[2], u);
                self.positions.push(bottom.lerp(top, v));
            }
        }
        let at = |i: u32, j: u32| base + j * (m + 1) + i;
        for j in 0..n {
            for i in 0..m {
                let c = [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)];
                self.push(object, [c[0], c[1], c[2]], Some(c[3]));
            }
        }
        Ok(())
    }

    fn add_triangle(&mut self, object: u32, t: [Vec3; 3], h: f32) -> Result<(), RadiosityError> {
        let longest = (t[1] - t[0])
            .length()
            .max((t[2] - t[1]).length())
            .max((t[0] - t[2]).length());
        let k = (longest / h).ceil().max(1.0);
        self.check_size(k * k)?;
        let k = k as u32;
        let base = self.positions.len() as u32;
        // Lattice point (i, j), i + j ≤ k: t₀ + (i/k)(t₁ − t₀) + (j/k)(t₂ − t₀); row j holds
        // k − j + 1 points.
        let mut row_start = Vec::with_capacity(k as usize + 1);
        for j in 0..=k {
            row_start.push(self.positions.len() as u32 - base);
            for i in 0..=(k - j) {
                let (a, b) = (i as f32 / k as f32, j as f32 / k as f32);
                self.positions
                    .push(t[0] + a * (t[1] - t[0]) + b * (t[2] - t[0]));
            }
        }
        let at = |i: u32, j: u32| base + row_start[j as usize] + i;
        for j in 0..k {
            for i in 0..(k - j) {
                self.push(object, [at(i, j), at(i + 1, j), at(i, j + 1)], None);
                if i + j + 1 < k {
                    self.push(object, [at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)], None);
                }
            }
        }
        Ok(())
    }

    pub(crate) fn push(&mut self, object: u32, tri: [u32; 3], fourth: Option<u32>) {
        let p = |i: u32| self.positions[i as usize];
        let (a, b, c) = (p(tri[0]), p(tri[1]), p(tri[2]));
        let (corners, quad, cross, area, centre) = match fourth {
            Some(d) => {
                let d4 = p(d);
                let (t0, t1) = ((b - a).cross(c - a), (c - a).cross(d4 - a));
                let area = 0.5 * (t0.length() + t1.length());
                let centre = if area > 0.0 {
                    ((a + b + c) * t0.length() + (a + c + d4) * t1.length()) / (6.0 * area)
                } else {
                    (a + b + c + d4) / 4.0
                };
                (
                    [tri[0], tri[1], tri[2], d],
                    true,
                    (c - a).cross(d4 - b),
                    area,
                    centre,
                )
            }
            None => {
                let cross = (b - a).cross(c - a);
                (
                    [tri[0], tri[1], tri[2], tri[2]],
                    false,
                    cross,
                    0.5 * cross.length(),
                    (a + b + c) / 3.0,
                )
            }
        };
        self.patches.push(Patch {
            object,
            corners,
            quad,
            normal: cross.normalize_or_zero(),
            centre,
            area,
        });
    }

    /// The number of patches.
    #[must_use]
    pub fn len(&self) -> usize {
        self.patches.len()
    }

    /// Whether there are no patches.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.patches.is_empty()
    }

    /// Patch `i`'s polygon: 3 or 4 vertices, counter-clockwise from the front.
    #[must_use]
    pub fn polygon(&self, i: usize) -> Vec<Vec3> {
        let p = &self.patches[i];
        let n = if p.quad { 4 } else { 3 };
        p.corners[..n]
            .iter()
            .map(|&c| self.positions[c as usize])
            .collect()
    }

    /// The triangles of the patches (two per quad), in patch order, with the patch of each:
    /// build the [`strahl_geometry::Intersect`] structure of the form factors from
    /// [`PatchMesh::primitives`], whose primitive ids index this list.
    #[must_use]
    pub fn triangles(&self) -> (Vec<[u32; 3]>, Vec<u32>) {
        let mut tris = Vec::with_capacity(2 * self.patches.len());
        let mut owner = Vec::with_capacity(2 * self.patches.len());
        for (i, p) in self.patches.iter().enumerate() {
            let c = p.corners;
            tris.push([c[0], c[1], c[2]]);
            owner.push(i as u32);
            if p.quad {
                tris.push([c[0], c[2], c[3]]);
                owner.push(i as u32);
            }
        }
        (tris, owner)
    }

    /// The triangles of [`PatchMesh::triangles`] as primitives.
    #[must_use]
    pub fn primitives(&self) -> Vec<Primitive> {
        let p = |i: u32| self.positions[i as usize];
        self.triangles()
            .0
            .iter()
            .map(|t| Primitive::Triangle(Triangle::new(p(t[0]), p(t[1]), p(t[2]))))
            .collect()
    }

    /// Per-vertex values from per-patch `values` by area-weighted averaging over the patches
    /// sharing each vertex: `v = Σ Aₚ xₚ / Σ Aₚ`.
    ///
    /// # Panics
    /// If `values.len()` is not the number of patches.
    #[must_use]
    pub fn vertex_values(&self, values: &[Vec3]) -> Vec<Vec3> {
        assert_eq!(values.len(), self.patches.len(), "one value per patch");
        let mut sum = vec![Vec3::ZERO; self.positions.len()];
        let mut weight = vec![0.0_f32; self.positions.len()];
        for (p, &x) in self.patches.iter().zip(values) {
            let n = if p.quad { 4 } else { 3 };
            for &c in &p.corners[..n] {
                sum[c as usize] += p.area * x;
                weight[c as usize] += p.area;
            }
        }
        sum.iter()
            .zip(&weight)
            .map(|(&s, &w)| if w > 0.0 { s / w } else { Vec3::ZERO })
            .collect()
    }

    /// The "new database" of the lecture: `scene` with each object replaced by its patches'
    /// triangles (same names and materials), for display by the rasterizer's baked shading
    /// with [`PatchMesh::vertex_values`] split per object by [`PatchMesh::per_object`].
    ///
    /// # Errors
    /// Only if the scene rejects the meshed objects (it accepted the originals).
    pub fn to_scene(&self, scene: &Scene) -> Result<Scene, RadiosityError> {
        let (tris, owner) = self.triangles();
        let mut per_object: Vec<Vec<[u32; 3]>> = vec![Vec::new(); self.object_vertices.len()];
        for (t, &o) in tris.iter().zip(&owner) {
            let object = self.patches[o as usize].object as usize;
            let start = self.object_vertices[object].start;
            per_object[object].push(t.map(|i| i - start));
        }
        let mut b = scene.to_builder().retain_objects(|_| false);
        for (k, object) in scene.objects().iter().enumerate() {
            let range = self.object_vertices[k].clone();
            let positions = self.positions[range.start as usize..range.end as usize].to_vec();
            let mesh = Mesh::new(positions, std::mem::take(&mut per_object[k]));
            let material = scene.materials()[object.material].0.clone();
            b = b.object(ObjectDesc::mesh(object.name.clone(), mesh, material));
        }
        b.build()
            .map_err(|e| RadiosityError::Meshing(format!("the meshed scene: {e}")))
    }

    /// Per-vertex `values` (as from [`PatchMesh::vertex_values`]) split into one list per object,
    /// the shape [`strahl_raster::Shading::Baked`] takes for the scene of [`PatchMesh::to_scene`].
    #[must_use]
    pub fn per_object(&self, values: &[Vec3]) -> Vec<Vec<Vec3>> {
        self.object_vertices
            .iter()
            .map(|r| values[r.start as usize..r.end as usize].to_vec())
            .collect()
    }
}

/// `(a, b, c)` and `(a, c, d)` as the quad `(a, b, c, d)` when they are nearly coplanar
/// (normals within 0.8°, `1 − cos < 10⁻⁴`: the Cornell box's left wall is 0.47° out of plane)
/// and convex.
fn as_quad(t: [Vec3; 3], u: [Vec3; 3]) -> Option<[Vec3; 4]> {
    if t[0] != u[0] || t[2] != u[1] {
        return None;
    }
    let q = [t[0], t[1], t[2], u[2]];
    let (n0, n1) = (
        (q[1] - q[0]).cross(q[2] - q[0]),
        (q[2] - q[0]).cross(q[3] - q[0]),
    );
    let n = n0.normalize_or_zero();
    if n == Vec3::ZERO || n.dot(n1.normalize_or_zero()) < 1.0 - 1e-4 {
        return None;
    }
    // Convex: every corner turns the same way about n.
    let convex = (0..4).all(|k| {
        let (a, b, c) = (q[k], q[(k + 1) % 4], q[(k + 2) % 4]);
        (b - a).cross(c - b).dot(n) > 0.0
    });
    convex.then_some(q)
}
