//! Homogeneous clipping of triangles (Sutherland and Hodgman 1974, in clip space as in
//! Blinn and Newell 1978).
//!
//! A clip-space point `c = (x, y, z, w)` is inside the view volume when it lies on the
//! non-negative side of all six planes, i.e. every signed distance
//!
//! ```text
//! d₁ = w + x,  d₂ = w − x,  d₃ = w + y,  d₄ = w − y,  d₅ = w + z,  d₆ = w − z
//! ```
//!
//! is ≥ 0. Clipping in clip space, before the divide by w, keeps the near plane exact and never
//! divides by w ≤ 0. Sutherland–Hodgman clips the polygon against one plane after another; an
//! edge `a → b` with `dₐ · d_b < 0` is cut at `t = dₐ / (dₐ − d_b)`, the new vertex
//! `a + t (b − a)` for the position and every attribute (attributes are linear in clip space).
//! The convex result, at most 3 + 6 = 9 vertices, is returned as a fan `(v₀, vᵢ, vᵢ₊₁)`.
//! Trivial accept: all dᵢ ≥ 0 at all three vertices; trivial reject: some dᵢ < 0 at all three.

use glam::Vec4;

/// The number of per-vertex attributes carried through clipping and rasterization.
pub const ATTRS: usize = 8;

/// The largest polygon Sutherland–Hodgman can produce from a triangle and six planes.
const MAX_POLY: usize = 3 + 6;

/// A vertex in clip space with its attributes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Vertex {
    /// Homogeneous clip-space position.
    pub clip: Vec4,
    /// Attributes, interpolated linearly in clip space (perspective-correctly on screen).
    pub attrs: [f32; ATTRS],
}

impl Vertex {
    /// The vertex at `clip` with `attrs`.
    #[must_use]
    pub const fn new(clip: Vec4, attrs: [f32; ATTRS]) -> Self {
        Self { clip, attrs }
    }

    /// `self + t (other − self)`, position and attributes.
    #[must_use]
    pub fn lerp(&self, other: &Self, t: f32) -> Self {
        let mut attrs = self.attrs;
        for (a, b) in attrs.iter_mut().zip(other.attrs) {
            *a += t * (b - *a);
        }
        Self {
            clip: self.clip.lerp(other.clip, t),
            attrs,
        }
    }
}

/// The six signed plane distances `dᵢ` of a clip-space point (≥ 0 inside).
#[must_use]
pub fn plane_distances(c: Vec4) -> [f32; 6] {
    [
        c.w + c.x,
        c.w - c.x,
        c.w + c.y,
        c.w - c.y,
        c.w + c.z,
        c.w - c.z,
    ]
}

/// The outcode of a clip-space point: bit i set when plane i has `dᵢ < 0`.
#[must_use]
pub fn outcode(c: Vec4) -> u8 {
    plane_distances(c)
        .iter()
        .enumerate()
        .fold(0, |code, (i, &d)| code | (u8::from(d < 0.0) << i))
}

/// What clipping did to one triangle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ClipOutcome {
    /// Entirely inside: pushed unchanged.
    Inside,
    /// Entirely outside (trivially, or nothing remained): nothing pushed.
    Rejected,
    /// Cut by at least one plane: `triangles` (≥ 1) pushed in its place.
    Clipped {
        /// How many triangles the clipped polygon was split into.
        triangles: usize,
    },
}

/// Clips `triangle` against the view volume, appending the result to `out` as a fan.
///
/// # Complexity
/// O(1): at most six passes over at most nine vertices.
pub fn clip_triangle(triangle: [Vertex; 3], out: &mut Vec<[Vertex; 3]>) -> ClipOutcome {
    let codes = triangle.map(|v| outcode(v.clip));
    if codes.iter().all(|&c| c == 0) {
        out.push(triangle);
        return ClipOutcome::Inside;
    }
    if codes[0] & codes[1] & codes[2] != 0 {
        return ClipOutcome::Rejected;
    }
    let mut poly = [Vertex::default(); MAX_POLY];
    let mut next = [Vertex::default(); MAX_POLY];
    poly[..3].copy_from_slice(&triangle);
    let mut n = 3;
    let spanning = codes[0] | codes[1] | codes[2];
    for plane in 0..6 {
        if spanning & (1 << plane) == 0 {
            continue;
        }
        let mut m = 0;
        for i in 0..n {
            let (a, b) = (poly[i], poly[(i + 1) % n]);
            let (da, db) = (
                plane_distances(a.clip)[plane],
                plane_distances(b.clip)[plane],
            );
            if da >= 0.0 {
                next[m] = a;
                m += 1;
            }
            if (da >= 0.0) != (db >= 0.0) {
                next[m] = a.lerp(&b, da / (da - db));
                m += 1;
            }
        }
        n = m;
        std::mem::swap(&mut poly, &mut next);
        if n < 3 {
            return ClipOutcome::Rejected;
        }
    }
    for i in 1..n - 1 {
        out.push([poly[0], poly[i], poly[i + 1]]);
    }
    ClipOutcome::Clipped { triangles: n - 2 }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A vertex whose attributes are linear functions of its clip position.
    fn v(x: f32, y: f32, z: f32, w: f32) -> Vertex {
        let c = Vec4::new(x, y, z, w);
        let mut attrs = [0.0; ATTRS];
        attrs[0] = 2.0 * x - y + 0.5 * w;
        attrs[1] = z + 3.0;
        Vertex::new(c, attrs)
    }

    /// The polygon area in NDC of a list of triangles (after the divide).
    fn ndc_area(tris: &[[Vertex; 3]]) -> f32 {
        tris.iter()
            .map(|t| {
                let p = t.map(|v| v.clip.truncate() / v.clip.w);
                0.5 * (p[1] - p[0]).truncate().perp_dot((p[2] - p[0]).truncate())
            })
            .sum()
    }

    #[test]
    fn inside_triangle_is_unchanged() {
        let t = [
            v(-0.5, -0.5, 0.0, 1.0),
            v(0.5, -0.5, 0.2, 1.0),
            v(0.0, 0.5, 0.5, 2.0),
        ];
        let mut out = Vec::new();
        assert_eq!(clip_triangle(t, &mut out), ClipOutcome::Inside);
        assert_eq!(out, vec![t]);
    }

    #[test]
    fn outside_triangle_is_rejected() {
        let mut out = Vec::new();
        // Entirely beyond x = w.
        let t = [
            v(2.0, 0.0, 0.0, 1.0),
            v(3.0, 0.0, 0.0, 1.0),
            v(2.5, 0.5, 0.0, 1.0),
        ];
        assert_eq!(clip_triangle(t, &mut out), ClipOutcome::Rejected);
        // Not trivially rejected (outcodes share no bit) but outside the corner x + y > 2w.
        let t = [
            v(1.5, 0.9, 0.0, 1.0),
            v(0.9, 1.5, 0.0, 1.0),
            v(1.5, 1.5, 0.0, 1.0),
        ];
        assert_eq!(t.iter().fold(0xff, |c, v| c & outcode(v.clip)), 0);
        assert_eq!(clip_triangle(t, &mut out), ClipOutcome::Rejected);
        assert!(out.is_empty());
    }

    /// One vertex behind the near plane (w + z < 0): the remaining quadrilateral becomes two
    /// triangles, every vertex is inside, the new vertices lie on the near plane, attributes stay
    /// the same linear function of position, and the NDC area is that of the exact polygon.
    #[test]
    fn triangle_crossing_near_plane() {
        // In view terms: w = −z_view; z_clip = −w at the near plane. Two vertices inside,
        // one with z = −2, w = 1 (d₅ = −1).
        let t = [
            v(-0.5, -0.5, 0.0, 1.0),
            v(0.5, -0.5, 0.0, 1.0),
            v(0.0, 0.0, -2.0, 1.0),
        ];
        let mut out = Vec::new();
        assert_eq!(
            clip_triangle(t, &mut out),
            ClipOutcome::Clipped { triangles: 2 }
        );
        assert_eq!(out.len(), 2);
        let mut on_near = 0;
        for vert in out.iter().flatten() {
            let d = plane_distances(vert.clip);
            assert!(d.iter().all(|&d| d >= -1e-6), "{d:?}");
            on_near += usize::from(d[4].abs() < 1e-6);
            let c = vert.clip;
            assert!((vert.attrs[0] - (2.0 * c.x - c.y + 0.5 * c.w)).abs() < 1e-5);
            assert!((vert.attrs[1] - (c.z + 3.0)).abs() < 1e-5);
        }
        assert!(on_near >= 2);
        // All w = 1, so NDC = clip: the cut is at t = 1/2 along both edges to the third
        // vertex: quadrilateral (−½,−½), (½,−½), (¼,−¼), (−¼,−¼) of area ½·(1 + ½)·¼ = 3/16.
        assert!((ndc_area(&out) - 3.0 / 16.0).abs() < 1e-6);
    }
}
