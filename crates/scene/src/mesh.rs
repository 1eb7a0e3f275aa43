//! Triangle meshes, and the vertex attributes real assets carry: shading normals, one set of
//! texture coordinates and colours.
//!
//! # Shading normals
//!
//! A mesh's faces are flat; its *shading normals* (one per vertex, from the file or from
//! [`Mesh::smoothed`]) are interpolated across a face with the hit's barycentrics, Phong's
//! normal interpolation:
//!
//! ```text
//! n_s = (b₀ n₀ + b₁ n₁ + b₂ n₂) / ‖b₀ n₀ + b₁ n₁ + b₂ n₂‖
//! ```
//!
//! A transform `x ↦ M x + t` maps a normal by the inverse transpose, `n ↦ (M⁻¹)ᵀ n`, normalised;
//! a mirroring transform (det M < 0) also reverses each face's winding, so that the geometric
//! normal and the shading normals stay on the same side of the surface.
//!
//! The renderers use the shading normal for shading only (the cosines, the BRDF, the mirror and
//! refraction directions). What side of the surface a direction lies on is decided by the
//! geometric normal: a light sample or shadow ray below the geometric surface carries no light,
//! even where the shading normal would let it through, and a mirror or refracted direction
//! that ends up on the wrong geometric side is taken about the geometric normal instead.
//!
//! # The shadow terminator
//!
//! On a coarse smooth mesh the shading normal can face a light that the flat face itself turns
//! away from (`n_s · l > 0 > n_g · l`). As in pbrt (whose BSDFs reflect only where both
//! directions lie on the same side of the geometric surface), that light is not received: the
//! lit region ends at the faces' own terminator, a band at most a face wide whose error is of
//! first order in the tessellation (measured by the facade's `tests/shading_normals.rs`: at
//! 16 rings up to 5 % of the light's scale there, against 0.8 % elsewhere).
//!
//! Where the face does turn toward the light, a shadow ray from the flat point itself can still
//! graze or hit the neighbouring faces that the vertex normals say bulge above it (in concave
//! regions, and at grazing light). [`Mesh::terminator_point`] moves the point where shadow rays
//! start onto the curved surface the vertex normals describe (Hanika, "Hacking the Shadow
//! Terminator", Ray Tracing Gems II, ch. 4, 2021): with `p` the point on the face,
//!
//! ```text
//! qᵢ = p − min(0, (p − vᵢ) · nᵢ) nᵢ,   p′ = b₀ q₀ + b₁ q₁ + b₂ q₂
//! ```
//!
//! (each `qᵢ` is `p` lifted onto vertex i's tangent plane where it lies below it). Shadow rays
//! start at `p′`; on a flat region (all nᵢ equal to the face normal) `p′ = p`. On a convex mesh
//! lit from outside, no neighbouring face can block a face that turns toward the light, so
//! there the lift changes little.
//!
//! # Texture coordinates and colours
//!
//! `uvs` follow glTF's convention: u runs left to right and v top to bottom across the image
//! ([`crate::Texture::lookup`]); the OBJ loader flips OBJ's upward v. Colours are linear RGBA
//! and multiply the material's base colour, as glTF's `COLOR_0` does.
//!
//! # Tangents
//!
//! A normal map's texel is a direction in the frame (t, b, n) of the tangent t (along
//! increasing u), the bitangent `b = w (n × t)` (up in the image) and the shading normal n
//! ([`Mesh::mapped_normal`]). Files may bring tangents (glTF `TANGENT`); where they do not,
//! [`Mesh::with_generated_tangents`] computes MikkTSpace's (Mikkelsen, "Simulation of
//! Wrinkled Surfaces Revisited", 2008), the frame normal maps are baked in. Per face with uv
//! edges Δt₁, Δt₂ and position edges d₁, d₂, `Oₛ = Δt₂ᵥ d₁ − Δt₁ᵥ d₂` (∂p/∂u up to scale) and
//! the orientation sign (Δt₁ × Δt₂); at each vertex, the faces around it that share edges and
//! agree in orientation sum their `Oₛ` projected onto the plane ⟂ n, each weighted by its
//! angle at the vertex, normalised:
//!
//! ```text
//! t = normalize(Σ_f α_f · normalize(Oₛ,f − (n · Oₛ,f) n)),   w = ±1 (the orientation)
//! ```
//!
//! As in the reference implementation, corners of equal position, normal and uv are one
//! vertex, faces without defined derivatives join whatever fan reaches them, and faces with two
//! equal positions copy their vertices' tangents; `crates/scene/tests/mikktspace.rs` checks
//! every corner against the reference's own output (`tools/mikktspace-reference`).

use std::collections::HashMap;

use glam::{Affine3A, Vec2, Vec3, Vec4};
use strahl_geometry::Triangle;

mod mikktspace;

use crate::SceneError;
use crate::error::finite3;

/// An indexed triangle mesh in the object's own coordinates, with optional per-vertex shading
/// normals, texture coordinates and colours (each either empty or one per position; see the
/// [module docs](self)).
///
/// ```
/// use strahl_scene::Mesh;
/// use glam::{Vec2, Vec3};
///
/// let quad = Mesh::new(vec![Vec3::ZERO, Vec3::X, Vec3::ONE, Vec3::Y], vec![[0, 1, 2], [0, 2, 3]])
///     .with_uvs(vec![Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y]);
/// assert_eq!(quad.triangle(1).v2, Vec3::Y);
/// assert_eq!(quad.uv(0, Vec3::new(0.0, 1.0, 0.0)), Some(Vec2::X));
/// assert!(!quad.has_normals());
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Faces: three indices into `positions`, counter-clockwise seen from the side the surface
    /// faces (its geometric normal).
    pub indices: Vec<[u32; 3]>,
    /// Unit shading normals per vertex, on the side the geometric normal faces; empty for a
    /// faceted mesh. A zero normal (a repaired bad one) falls back to the face's normal.
    pub normals: Vec<Vec3>,
    /// Texture coordinates per vertex (u right, v down); empty if none.
    pub uvs: Vec<Vec2>,
    /// Linear RGBA colours per vertex; empty if none.
    pub colors: Vec<Vec4>,
    /// Tangents per vertex for normal maps: `xyz` along increasing u, `w = ±1` the handedness
    /// (the bitangent is `w (n × t)`, toward decreasing v: "up" in the image); empty if none
    /// ([`Mesh::with_generated_tangents`] makes them).
    pub tangents: Vec<Vec4>,
}

impl Mesh {
    /// The mesh of `positions` and `indices`, without vertex attributes.
    #[must_use]
    pub fn new(positions: Vec<Vec3>, indices: Vec<[u32; 3]>) -> Self {
        Self {
            positions,
            indices,
            ..Self::default()
        }
    }

    /// A mesh of separate triangles (three vertices each, no sharing).
    #[must_use]
    pub fn from_triangles(triangles: &[Triangle]) -> Self {
        let positions = triangles.iter().flat_map(|t| [t.v0, t.v1, t.v2]).collect();
        let indices = (0..triangles.len() as u32)
            .map(|i| [3 * i, 3 * i + 1, 3 * i + 2])
            .collect();
        Self::new(positions, indices)
    }

    /// The same mesh with shading normals, one per position.
    #[must_use]
    pub fn with_normals(self, normals: Vec<Vec3>) -> Self {
        Self { normals, ..self }
    }

    /// The same mesh with texture coordinates, one per position.
    #[must_use]
    pub fn with_uvs(self, uvs: Vec<Vec2>) -> Self {
        Self { uvs, ..self }
    }

    /// The same mesh with linear RGBA colours, one per position.
    #[must_use]
    pub fn with_colors(self, colors: Vec<Vec4>) -> Self {
        Self { colors, ..self }
    }

    /// The same mesh with tangents, one per position (see [`Mesh::tangents`]).
    #[must_use]
    pub fn with_tangents(self, tangents: Vec<Vec4>) -> Self {
        Self { tangents, ..self }
    }

    /// The same mesh with MikkTSpace tangents (see the [module docs](self#tangents)) where it has
    /// none, as glTF prescribes for a normal map whose file brings no `TANGENT`. They are
    /// computed on the texture coordinates `(u, 1 − v)`, a modelling tool's upward v, as
    /// Blender's glTF exporter computes the tangents it writes, so that the bitangent
    /// `w (n × t)` points up in the image, glTF's convention for normal maps. A vertex whose
    /// faces get different tangents (where the uv layout mirrors, or a fan's faces disagree in
    /// orientation) is split into one vertex per tangent. Without normals or texture
    /// coordinates, or with tangents already, the mesh is returned as it is.
    ///
    /// ```
    /// use strahl_scene::Mesh;
    /// use glam::{Vec2, Vec3, Vec4};
    ///
    /// // A quad in the xy plane facing +z, its image upright (v down, y up).
    /// let quad = Mesh::new(vec![Vec3::ZERO, Vec3::X, Vec3::ONE.with_z(0.0), Vec3::Y], vec![[0, 1, 2], [0, 2, 3]])
    ///     .with_normals(vec![Vec3::Z; 4])
    ///     .with_uvs(vec![Vec2::Y, Vec2::ONE, Vec2::X, Vec2::ZERO])
    ///     .with_generated_tangents();
    /// assert!(quad.tangents.iter().all(|&t| t == Vec4::new(1.0, 0.0, 0.0, 1.0)));
    /// ```
    #[must_use]
    pub fn with_generated_tangents(mut self) -> Self {
        if !self.tangents.is_empty() || self.normals.is_empty() || self.uvs.is_empty() {
            return self;
        }
        let up: Vec<Vec2> = self.uvs.iter().map(|t| Vec2::new(t.x, 1.0 - t.y)).collect();
        let corners =
            mikktspace::corner_tangents(&self.positions, &self.normals, &up, &self.indices);
        let bits = |t: Vec4| t.to_array().map(f32::to_bits);
        let mut tangents: Vec<Option<Vec4>> = vec![None; self.positions.len()];
        let mut split: HashMap<(u32, [u32; 4]), u32> = HashMap::new();
        for (face, corner) in self.indices.iter_mut().zip(&corners) {
            for (v, &t) in face.iter_mut().zip(corner) {
                match tangents[*v as usize] {
                    None => tangents[*v as usize] = Some(t),
                    Some(first) if bits(first) == bits(t) => {}
                    Some(_) => {
                        let i = *v as usize;
                        *v = *split.entry((*v, bits(t))).or_insert_with(|| {
                            self.positions.push(self.positions[i]);
                            self.normals.push(self.normals[i]);
                            self.uvs.push(self.uvs[i]);
                            if !self.colors.is_empty() {
                                self.colors.push(self.colors[i]);
                            }
                            tangents.push(Some(t));
                            self.positions.len() as u32 - 1
                        });
                    }
                }
            }
        }
        self.tangents = tangents
            .into_iter()
            .map(|t| t.unwrap_or(Vec4::new(1.0, 0.0, 0.0, 1.0)))
            .collect();
        self
    }

    /// The unit shading normal at barycentrics `b` of `face` bent by the tangent-space normal
    /// `m` (a normal map's `2 T(uv) − 1`, `m.xy` already scaled): `normalize(mₓ t + m_y b + m_z n)`
    /// in the interpolated frame of the vertex normals and tangents (t made orthogonal to n,
    /// `b = w (n × t)`). `None` without normals and tangents, or where the frame degenerates.
    ///
    /// # Panics
    /// If `face` is out of range.
    #[must_use]
    pub fn mapped_normal(&self, face: usize, b: Vec3, m: Vec3) -> Option<Vec3> {
        let n = self.shading_normal(face, b)?;
        let t4 = self.interpolate(&self.tangents, face, b, Vec4::ZERO)?;
        let t = (t4.truncate() - n * n.dot(t4.truncate())).normalize_or_zero();
        if t == Vec3::ZERO {
            return Some(n);
        }
        let bt = n.cross(t) * if t4.w < 0.0 { -1.0 } else { 1.0 };
        let bent = (t * m.x + bt * m.y + n * m.z).normalize_or_zero();
        Some(if bent == Vec3::ZERO { n } else { bent })
    }

    /// Whether the mesh has shading normals.
    #[inline]
    #[must_use]
    pub fn has_normals(&self) -> bool {
        !self.normals.is_empty()
    }

    /// Whether the mesh has texture coordinates.
    #[inline]
    #[must_use]
    pub fn has_uvs(&self) -> bool {
        !self.uvs.is_empty()
    }

    /// Whether the mesh has vertex colours.
    #[inline]
    #[must_use]
    pub fn has_colors(&self) -> bool {
        !self.colors.is_empty()
    }

    /// Face `face` as a triangle.
    ///
    /// # Panics
    /// If `face` or one of its indices is out of range.
    #[must_use]
    pub fn triangle(&self, face: usize) -> Triangle {
        let [a, b, c] = self.indices[face];
        let p = |i: u32| self.positions[i as usize];
        Triangle::new(p(a), p(b), p(c))
    }

    /// The number of faces.
    #[must_use]
    pub fn len(&self) -> usize {
        self.indices.len()
    }

    /// Whether the mesh has no faces.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.indices.is_empty()
    }

    /// The total area of the faces.
    #[must_use]
    pub fn area(&self) -> f32 {
        (0..self.len())
            .map(|f| f64::from(self.triangle(f).area()))
            .sum::<f64>() as f32
    }

    /// The interpolated unit shading normal at barycentrics `b` of `face`; `None` without
    /// normals or where the interpolation vanishes (then the geometric normal is used).
    ///
    /// # Panics
    /// If `face` is out of range.
    #[must_use]
    pub fn shading_normal(&self, face: usize, b: Vec3) -> Option<Vec3> {
        let n = self.interpolate(&self.normals, face, b, Vec3::ZERO)?;
        let len2 = n.length_squared();
        (len2 > 1e-12 && len2.is_finite()).then(|| n / len2.sqrt())
    }

    /// The interpolated texture coordinates at barycentrics `b` of `face`, if it has them.
    ///
    /// # Panics
    /// If `face` is out of range.
    #[must_use]
    pub fn uv(&self, face: usize, b: Vec3) -> Option<Vec2> {
        self.interpolate(&self.uvs, face, b, Vec2::ZERO)
    }

    /// The interpolated colour at barycentrics `b` of `face`, if it has colours.
    ///
    /// # Panics
    /// If `face` is out of range.
    #[must_use]
    pub fn color(&self, face: usize, b: Vec3) -> Option<Vec4> {
        self.interpolate(&self.colors, face, b, Vec4::ZERO)
    }

    /// Texture units per unit length on `face`, `√(uv area / area)`: how a length on the
    /// surface maps to a texture footprint (for mip-mapping); `None` without texture
    /// coordinates or for a face without uv area.
    ///
    /// # Panics
    /// If `face` is out of range.
    #[must_use]
    pub fn uv_scale(&self, face: usize) -> Option<f32> {
        if self.uvs.is_empty() {
            return None;
        }
        let [a, b, c] = self.indices[face].map(|i| self.uvs[i as usize]);
        let uv_area = 0.5 * (b - a).perp_dot(c - a).abs();
        let s = (uv_area / self.triangle(face).area()).sqrt();
        (s.is_finite() && s > 0.0).then_some(s)
    }

    fn interpolate<T>(&self, values: &[T], face: usize, b: Vec3, zero: T) -> Option<T>
    where
        T: Copy + std::ops::Add<Output = T> + std::ops::Mul<f32, Output = T>,
    {
        if values.is_empty() {
            return None;
        }
        let [i, j, k] = self.indices[face];
        let v = |i: u32| values[i as usize];
        Some(zero + v(i) * b.x + v(j) * b.y + v(k) * b.z)
    }

    /// The point `p` (on `face`, at barycentrics `b`) moved onto the curved surface the vertex
    /// normals describe, where shadow rays start (Hanika 2021, see the [module
    /// docs](self#the-shadow-terminator)); `p` itself without normals.
    ///
    /// # Panics
    /// If `face` is out of range.
    #[must_use]
    pub fn terminator_point(&self, face: usize, b: Vec3, p: Vec3) -> Vec3 {
        if self.normals.is_empty() {
            return p;
        }
        let [i, j, k] = self.indices[face];
        let lift = |i: u32| {
            let (v, n) = (self.positions[i as usize], self.normals[i as usize]);
            p - (p - v).dot(n).min(0.0) * n
        };
        let q = lift(i) * b.x + lift(j) * b.y + lift(k) * b.z;
        if q.is_finite() { q } else { p }
    }

    /// The mesh with `transform` applied: positions, normals by the inverse transpose (see the
    /// [module docs](self)); a mirroring transform reverses the winding.
    #[must_use]
    pub fn transformed(&self, transform: &Affine3A) -> Self {
        let positions = self
            .positions
            .iter()
            .map(|&p| transform.transform_point3(p))
            .collect();
        let normal_matrix = transform.matrix3.inverse().transpose();
        let normals = self
            .normals
            .iter()
            .map(|&n| (normal_matrix * n).normalize_or_zero())
            .collect();
        // A mirroring transform reverses the winding; keep the faces facing their side.
        let flip = transform.matrix3.determinant() < 0.0;
        let indices = self
            .indices
            .iter()
            .map(|&[a, b, c]| if flip { [a, c, b] } else { [a, b, c] })
            .collect();
        // Tangents are directions in the surface: mapped by M itself; a mirror flips the
        // handedness.
        let sign = if flip { -1.0 } else { 1.0 };
        let tangents = self
            .tangents
            .iter()
            .map(|t| {
                (transform.matrix3 * t.truncate())
                    .normalize_or_zero()
                    .extend(t.w * sign)
            })
            .collect();
        Self {
            positions,
            indices,
            normals,
            uvs: self.uvs.clone(),
            colors: self.colors.clone(),
            tangents,
        }
    }

    /// The mesh with shading normals made by smoothing across edges whose faces meet at less
    /// than `crease_degrees` (as modelling tools' "smooth by angle" or "auto smooth" do).
    ///
    /// Vertices at the same position are welded for the purpose: a face corner's normal is the
    /// area-weighted sum `Σ (v₁ − v₀) × (v₂ − v₀)` of the faces at its position whose normals
    /// are within the crease angle of its own face's, normalised. A vertex whose corners get
    /// different normals is split, so faces across a crease keep their own. 180° smooths
    /// everything; 0° keeps every face flat. Existing normals are replaced; texture coordinates
    /// and colours go with their vertices.
    ///
    /// ```
    /// use strahl_scene::Mesh;
    /// use glam::Vec3;
    ///
    /// // Two faces of a cube's corner at 90°: a crease at 60°, smooth at 120°.
    /// let m = Mesh::new(
    ///     vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y, Vec3::new(0.0, 0.0, -1.0), Vec3::new(1.0, 0.0, -1.0)],
    ///     vec![[0, 1, 2], [0, 2, 3], [0, 4, 5], [0, 5, 1]],
    /// );
    /// let creased = m.smoothed(60.0);
    /// assert_eq!(creased.shading_normal(0, Vec3::X), Some(Vec3::Z));
    /// let smooth = m.smoothed(120.0);
    /// assert!(smooth.shading_normal(0, Vec3::X).unwrap().y < 0.0);
    /// ```
    #[must_use]
    pub fn smoothed(&self, crease_degrees: f32) -> Self {
        let cos_crease = crease_degrees.clamp(0.0, 180.0).to_radians().cos() - 1e-6;
        let mut weld = HashMap::with_capacity(self.positions.len());
        let id: Vec<u32> = self
            .positions
            .iter()
            .map(|p| {
                let next = weld.len() as u32;
                *weld.entry(p.to_array().map(f32::to_bits)).or_insert(next)
            })
            .collect();
        let cross: Vec<Vec3> = (0..self.len()).map(|f| self.triangle(f).cross()).collect();
        let unit: Vec<Vec3> = cross.iter().map(|c| c.normalize_or_zero()).collect();
        // The faces at each welded position, compressed rows.
        let mut start = vec![0u32; weld.len() + 1];
        for face in &self.indices {
            for &v in face {
                start[id[v as usize] as usize + 1] += 1;
            }
        }
        for i in 1..start.len() {
            start[i] += start[i - 1];
        }
        let mut fill = start.clone();
        let mut around = vec![0u32; start[weld.len()] as usize];
        for (f, face) in self.indices.iter().enumerate() {
            for &v in face {
                let w = id[v as usize] as usize;
                around[fill[w] as usize] = f as u32;
                fill[w] += 1;
            }
        }
        let mut out = Self::default();
        let mut split: HashMap<(u32, [u32; 3]), u32> = HashMap::new();
        for (f, face) in self.indices.iter().enumerate() {
            let mut corners = [0u32; 3];
            for (c, &v) in face.iter().enumerate() {
                let w = id[v as usize] as usize;
                let faces = &around[start[w] as usize..start[w + 1] as usize];
                let n = faces
                    .iter()
                    .filter(|&&g| unit[g as usize].dot(unit[f]) >= cos_crease)
                    .fold(Vec3::ZERO, |s, &g| s + cross[g as usize])
                    .normalize_or_zero();
                let key = (v, n.to_array().map(f32::to_bits));
                corners[c] = *split.entry(key).or_insert_with(|| {
                    out.positions.push(self.positions[v as usize]);
                    out.normals.push(n);
                    if let Some(&uv) = self.uvs.get(v as usize) {
                        out.uvs.push(uv);
                    }
                    if let Some(&c) = self.colors.get(v as usize) {
                        out.colors.push(c);
                    }
                    if let Some(&t) = self.tangents.get(v as usize) {
                        out.tangents.push(t);
                    }
                    out.positions.len() as u32 - 1
                });
            }
            out.indices.push(corners);
        }
        out
    }

    /// Checks the attributes of the mesh of object `name`: each set empty or one per position,
    /// finite texture coordinates, finite non-negative colours. Shading normals are normalised;
    /// a normal that is not finite or has zero length is set to zero (the face's normal is used
    /// there) and counted: the returned number.
    pub(crate) fn check_attributes(&mut self, name: &str) -> Result<usize, SceneError> {
        let vertices = self.positions.len();
        for (attribute, count) in [
            ("normals", self.normals.len()),
            ("texture coordinates", self.uvs.len()),
            ("colours", self.colors.len()),
            ("tangents", self.tangents.len()),
        ] {
            if count != 0 && count != vertices {
                return Err(SceneError::AttributeCount {
                    object: name.into(),
                    attribute,
                    count,
                    vertices,
                });
            }
        }
        for (k, uv) in self.uvs.iter().enumerate() {
            finite3(
                || format!("object `{name}`: texture coordinate {k}"),
                uv.extend(0.0),
            )?;
        }
        for (k, c) in self.colors.iter().enumerate() {
            let what = || format!("object `{name}`: colour {k}");
            finite3(what, c.truncate())?;
            finite3(what, Vec3::splat(c.w))?;
            if let Some(&value) = c.to_array().iter().find(|v| **v < 0.0) {
                return Err(SceneError::OutOfRange {
                    what: what(),
                    value,
                    range: "[0, ∞)",
                });
            }
        }
        for (k, t) in self.tangents.iter().enumerate() {
            let what = || format!("object `{name}`: tangent {k}");
            finite3(what, t.truncate())?;
            if t.w.abs() != 1.0 {
                return Err(SceneError::OutOfRange {
                    what: what(),
                    value: t.w,
                    range: "{−1, 1} (the handedness)",
                });
            }
        }
        let mut repaired = 0;
        for n in &mut self.normals {
            // Scaled first, so that a huge or tiny normal is normalised without overflow.
            let m = n.abs().max_element();
            if m.is_finite() && m > 0.0 {
                *n = (*n / m).normalize();
            } else {
                *n = Vec3::ZERO;
                repaired += 1;
            }
        }
        Ok(repaired)
    }
}
