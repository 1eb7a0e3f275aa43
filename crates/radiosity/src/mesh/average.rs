//! The means over each patch of what varies across a surface: the diffuse and emission
//! textures and the vertex colours (the formulas and what is exact are in the [mesh
//! docs](super#textured-surfaces-and-vertex-colours)).

use glam::{DVec2, DVec3, Vec2, Vec3};
use strahl_geometry::Sphere;
use strahl_scene::{Material, Mesh, Scene, Shape, Texture};

/// The largest diffuse reflectance a texture or colour may raise ρ to: the clamp of the
/// scene's `ρ(uv) = min(ρ ⊙ T_d(uv) ⊙ c, 0.999)` ([`strahl_scene::material`]).
pub(super) const MAX_DIFFUSE: f32 = 0.999;

/// Where in its mesh a patch lies: which faces its vertices' attributes interpolate.
#[derive(Clone, Copy, Debug)]
pub(super) enum Face {
    /// Inside face `f`.
    Triangle(usize),
    /// Inside the quad of faces `f` = `(a, b, c)` and `f + 1` = `(a, c, d)`, on either side of
    /// the diagonal `a c`.
    Quad(usize),
}

/// The means over one patch: of the diffuse texture, of the vertex colour and of the emission
/// texture (1 for each that is absent).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Means {
    diffuse: Vec3,
    color: Vec3,
    emission: Vec3,
}

/// A triangle of a patch on one face: its world area and its vertices' texture coordinates and
/// colours.
struct Piece {
    area: f64,
    uv: [Vec2; 3],
    color: [Vec3; 3],
}

/// What varies across one object's surface, for its patches' means.
pub(super) struct Surface<'a> {
    material: Material,
    /// The diffuse texture, when it matters (ρ ≠ 0).
    diffuse: Option<&'a Texture>,
    /// The emission texture, when it matters (L_e ≠ 0).
    emission: Option<&'a Texture>,
    /// The means of the textures over one period, for a surface without texture coordinates.
    constant: Means,
    shape: Param<'a>,
}

/// How a surface's points get their texture coordinates and colours.
enum Param<'a> {
    /// A mesh's vertex attributes, interpolated with barycentrics; `uvs` and `colors` say
    /// whether they are used.
    Mesh {
        mesh: &'a Mesh,
        uvs: bool,
        colors: bool,
    },
    /// A sphere's `(φ/2π, θ/π)` ([`Sphere::uv`]).
    Sphere(&'a Sphere),
}

impl<'a> Surface<'a> {
    /// The varying part of `material` on `shape`; `None` when nothing varies (no diffuse map on
    /// a reflecting material, no emission map on an emitter, no colours on a reflecting mesh):
    /// then every patch has the material's own ρ and E.
    pub(super) fn new(scene: &'a Scene, material: &Material, shape: &'a Shape) -> Option<Self> {
        let reflects = material.diffuse != Vec3::ZERO;
        let diffuse = material
            .maps
            .diffuse
            .filter(|_| reflects)
            .map(|id| scene.texture(id));
        let emission = material
            .maps
            .emission
            .filter(|_| material.is_emissive())
            .map(|id| scene.texture(id));
        let shape = match shape {
            Shape::Mesh(m) => Param::Mesh {
                mesh: m,
                uvs: m.has_uvs() && (diffuse.is_some() || emission.is_some()),
                colors: m.has_colors() && reflects,
            },
            Shape::Sphere(s) => Param::Sphere(s),
        };
        let colors = matches!(shape, Param::Mesh { colors: true, .. });
        if diffuse.is_none() && emission.is_none() && !colors {
            return None;
        }
        let mean = |t: Option<&Texture>| t.map_or(Vec3::ONE, |t| t.average().truncate());
        Some(Self {
            material: *material,
            diffuse,
            emission,
            constant: Means {
                diffuse: mean(diffuse),
                color: Vec3::ONE,
                emission: mean(emission),
            },
            shape,
        })
    }

    /// Whether the emission varies over a face: an emission map with texture coordinates.
    pub(super) fn emission_varies(&self) -> bool {
        self.emission.is_some()
            && match self.shape {
                Param::Mesh { uvs, .. } => uvs,
                Param::Sphere(_) => true,
            }
    }

    /// The patch's diffuse reflectance and emitted exitance from its means:
    /// `(min(ρ ⊙ T̄_d ⊙ c̄, 0.999), π L_e ⊙ T̄_e)`; `Err` with the unclamped reflectance or the
    /// exitance when one is negative or not finite (a [`Texture::constant`] is unchecked).
    pub(super) fn values(&self, m: &Means) -> Result<(Vec3, Vec3), (Option<Vec3>, Vec3)> {
        let rho = self.material.diffuse * m.diffuse * m.color;
        let e = std::f32::consts::PI * self.material.emission * m.emission;
        if !rho.is_finite() || rho.min_element() < 0.0 {
            return Err((Some(rho), e));
        }
        if !e.is_finite() || e.min_element() < 0.0 {
            return Err((None, e));
        }
        Ok((rho.min(Vec3::splat(MAX_DIFFUSE)), e))
    }

    /// The means over the patch `polygon` (3 or 4 vertices, its triangles `(0, 1, 2)` and
    /// `(0, 2, 3)`), which lies on `face` of a mesh or on a sphere (`face` ignored).
    pub(super) fn means(&self, face: Face, polygon: &[Vec3]) -> Means {
        match self.shape {
            Param::Mesh { mesh, uvs, colors } => {
                if !uvs && !colors {
                    return self.constant;
                }
                let mut pieces = Vec::new();
                for tri in triangles(polygon) {
                    mesh_pieces(mesh, face, tri, &mut pieces);
                }
                self.combine(&pieces, uvs, colors)
            }
            Param::Sphere(s) => self.sphere_means(s, polygon),
        }
    }

    /// The area-weighted means over `pieces` (the first piece's own where they have no area).
    fn combine(&self, pieces: &[Piece], uvs: bool, colors: bool) -> Means {
        let (mut total, mut d, mut c, mut e) = (0.0, DVec3::ZERO, DVec3::ZERO, DVec3::ZERO);
        let tex = |t: Option<&Texture>, p: &Piece| {
            t.map_or(DVec3::ONE, |t| {
                t.triangle_average(p.uv[0], p.uv[1], p.uv[2])
                    .truncate()
                    .as_dvec3()
            })
        };
        let color = |p: &Piece| (p.color[0] + p.color[1] + p.color[2]).as_dvec3() / 3.0;
        for p in pieces.iter().filter(|p| p.area > 0.0) {
            total += p.area;
            if uvs {
                d += p.area * tex(self.diffuse, p);
                e += p.area * tex(self.emission, p);
            }
            if colors {
                c += p.area * color(p);
            }
        }
        let (d, c, e) = if total > 0.0 {
            (d / total, c / total, e / total)
        } else if let Some(p) = pieces.first() {
            (tex(self.diffuse, p), color(p), tex(self.emission, p))
        } else {
            return self.constant;
        };
        Means {
            diffuse: if uvs {
                d.as_vec3()
            } else {
                self.constant.diffuse
            },
            color: if colors { c.as_vec3() } else { Vec3::ONE },
            emission: if uvs {
                e.as_vec3()
            } else {
                self.constant.emission
            },
        }
    }

    /// The texture means over a sphere's patch: the uv polygon of its vertices, unwrapped
    /// across the seam `u = 0 ≡ 1` and with a pole vertex widened to the pole's segment, split
    /// at `u = 1` with the part beyond shifted back by one period, weighted by uv area.
    fn sphere_means(&self, s: &Sphere, polygon: &[Vec3]) -> Means {
        let n: Vec<Vec3> = polygon.iter().map(|&p| s.normal(p)).collect();
        let mut uv: Vec<DVec2> = n.iter().map(|&n| Sphere::uv(n).as_dvec2()).collect();
        // At a pole (of the +z axis) u is undefined: the edges there are meridians, so the
        // vertex stands for the segment from its predecessor's u to its successor's.
        let pole = |n: Vec3| n.x * n.x + n.y * n.y < 1e-8;
        // Unwrap: a polygon spanning more than half a turn straddles the seam.
        let regular: Vec<f64> = (0..uv.len())
            .filter(|&k| !pole(n[k]))
            .map(|k| uv[k].x)
            .collect();
        let lo = regular.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = regular.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if hi - lo > 0.5 {
            for (k, q) in uv.iter_mut().enumerate() {
                if !pole(n[k]) && q.x < 0.5 {
                    q.x += 1.0;
                }
            }
        }
        let mut outline = Vec::with_capacity(2 * uv.len());
        for k in 0..uv.len() {
            if pole(n[k]) {
                let len = uv.len();
                let (prev, next) = (uv[(k + len - 1) % len], uv[(k + 1) % len]);
                outline.push(DVec2::new(prev.x, uv[k].y));
                outline.push(DVec2::new(next.x, uv[k].y));
            } else {
                outline.push(uv[k]);
            }
        }
        // Split at u = 1: the part beyond is the texture's first period again.
        let (mut inside, mut beyond) = (Vec::new(), Vec::new());
        split(&outline, |q| 1.0 - q.x, &mut inside, &mut beyond);
        let mut pieces = Vec::new();
        for (poly, shift) in [(inside, 0.0), (beyond, -1.0)] {
            for k in 1..poly.len().saturating_sub(1) {
                let t = [poly[0], poly[k], poly[k + 1]].map(|q| DVec2::new(q.x + shift, q.y));
                pieces.push(Piece {
                    area: 0.5 * (t[1] - t[0]).perp_dot(t[2] - t[0]).abs(),
                    uv: t.map(DVec2::as_vec2),
                    color: [Vec3::ONE; 3],
                });
            }
        }
        self.combine(&pieces, true, false)
    }
}

/// The triangles of a patch polygon: `(0, 1, 2)` and, for a quad, `(0, 2, 3)`.
fn triangles(polygon: &[Vec3]) -> impl Iterator<Item = [Vec3; 3]> + '_ {
    (1..polygon.len() - 1).map(|k| [polygon[0], polygon[k], polygon[k + 1]])
}

/// The pieces of the patch triangle `tri` on `face` of `mesh`, with their vertex attributes: the
/// triangle itself inside a face, or its parts on either side of a quad's diagonal.
fn mesh_pieces(mesh: &Mesh, face: Face, tri: [Vec3; 3], out: &mut Vec<Piece>) {
    let tri = tri.map(Vec3::as_dvec3);
    match face {
        Face::Triangle(f) => push_pieces(mesh, f, &tri, out),
        Face::Quad(f) => {
            let [a, b, c] = corners(mesh, f);
            let normal = (b - a).cross(c - a);
            // > 0 on b's side (face f), < 0 on d's (face f + 1).
            let side = (c - a).cross(normal);
            let (mut first, mut second) = (Vec::new(), Vec::new());
            split(&tri, |x| side.dot(x - a), &mut first, &mut second);
            push_pieces(mesh, f, &first, out);
            push_pieces(mesh, f + 1, &second, out);
        }
    }
}

/// The positions of `face`'s corners, in f64.
fn corners(mesh: &Mesh, face: usize) -> [DVec3; 3] {
    mesh.indices[face].map(|i| mesh.positions[i as usize].as_dvec3())
}

/// The convex `polygon` (lying on `face`) as a fan of pieces with `face`'s attributes
/// interpolated at its vertices.
fn push_pieces(mesh: &Mesh, face: usize, polygon: &[DVec3], out: &mut Vec<Piece>) {
    let t = corners(mesh, face);
    let idx = mesh.indices[face];
    let uv = |b: DVec3| {
        if mesh.uvs.is_empty() {
            return Vec2::ZERO;
        }
        let v = idx.map(|i| mesh.uvs[i as usize].as_dvec2());
        (v[0] * b.x + v[1] * b.y + v[2] * b.z).as_vec2()
    };
    let color = |b: DVec3| {
        if mesh.colors.is_empty() {
            return Vec3::ONE;
        }
        let v = idx.map(|i| mesh.colors[i as usize].truncate().as_dvec3());
        (v[0] * b.x + v[1] * b.y + v[2] * b.z).as_vec3()
    };
    for k in 1..polygon.len().saturating_sub(1) {
        let p = [polygon[0], polygon[k], polygon[k + 1]];
        let b = p.map(|x| barycentrics(&t, x));
        out.push(Piece {
            area: 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).length(),
            uv: b.map(uv),
            color: b.map(color),
        });
    }
}

/// The barycentrics of `x` (projected onto the plane of `t`) in the triangle `t`; the centroid's
/// for a degenerate triangle.
fn barycentrics(t: &[DVec3; 3], x: DVec3) -> DVec3 {
    let (e1, e2, d) = (t[1] - t[0], t[2] - t[0], x - t[0]);
    let (d11, d12, d22) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
    let (dx1, dx2) = (d.dot(e1), d.dot(e2));
    let det = d11 * d22 - d12 * d12;
    if det == 0.0 || !det.is_finite() {
        return DVec3::splat(1.0 / 3.0);
    }
    let v = (d22 * dx1 - d12 * dx2) / det;
    let w = (d11 * dx2 - d12 * dx1) / det;
    DVec3::new(1.0 - v - w, v, w)
}

/// The convex `polygon` split by the line (or plane) where the affine `side` is zero: the part
/// where it is ≥ 0 into `pos`, ≤ 0 into `neg` (Sutherland–Hodgman against each half-space).
pub(super) fn split<P>(polygon: &[P], side: impl Fn(P) -> f64, pos: &mut Vec<P>, neg: &mut Vec<P>)
where
    P: Copy
        + std::ops::Add<Output = P>
        + std::ops::Sub<Output = P>
        + std::ops::Mul<f64, Output = P>,
{
    let s: Vec<f64> = polygon.iter().map(|&p| side(p)).collect();
    if s.iter().all(|&v| v >= 0.0) {
        pos.extend_from_slice(polygon);
        return;
    }
    if s.iter().all(|&v| v <= 0.0) {
        neg.extend_from_slice(polygon);
        return;
    }
    let n = polygon.len();
    for k in 0..n {
        let (p, q) = (polygon[k], polygon[(k + 1) % n]);
        let (sp, sq) = (s[k], s[(k + 1) % n]);
        if sp >= 0.0 {
            pos.push(p);
        }
        if sp <= 0.0 {
            neg.push(p);
        }
        if (sp > 0.0 && sq < 0.0) || (sp < 0.0 && sq > 0.0) {
            let x = p + (q - p) * (sp / (sp - sq));
            pos.push(x);
            neg.push(x);
        }
    }
}
