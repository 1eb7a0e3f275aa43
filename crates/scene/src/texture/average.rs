//! [`Texture::triangle_average`]: the exact mean of the nearest reconstruction over a uv
//! triangle, by clipping it to the texel cells (Sutherland and Hodgman 1974).

use glam::{DVec2, DVec4, Vec2, Vec4};

use super::Texture;

/// The most texel cells [`Texture::triangle_average`] clips exactly: 2²².
const MAX_CELLS: usize = 1 << 22;

/// The sub-triangles per edge of [`Texture::triangle_average`]'s fallback quadrature: 2¹¹, so
/// 2²² sub-triangles.
const QUADRATURE: usize = 1 << 11;

impl Texture {
    /// The exact mean over the uv triangle `(a, b, c)` of the nearest (piecewise-constant)
    /// reconstruction of level 0 with the wrap mode applied, whatever the filter: the triangle
    /// is clipped to each texel cell it overlaps, row strips first, then the cells of each strip
    /// (Sutherland–Hodgman), and `Σ t(x, y) · area` is divided by `Σ area`, all in f64.
    ///
    /// A zero-area (or non-finite) triangle gives the nearest lookup at its centroid.
    ///
    /// **Limit.** The work is one clip per overlapped cell. A triangle that overlaps more than
    /// 2²² cells (its strips' cell ranges summed) is not clipped; its mean is then the
    /// equal-area quadrature of nearest lookups at the centroids of the 2²² congruent
    /// sub-triangles of a 2048-per-edge subdivision. That estimate is approximate, not exact:
    /// only sub-triangles straddling a texel edge are in error, each by at most the range of
    /// the texel values, so its error is at most that range times the fraction of straddling
    /// sub-triangles.
    #[must_use]
    pub fn triangle_average(&self, a: Vec2, b: Vec2, c: Vec2) -> Vec4 {
        let [w, h] = self.resolution();
        let scale = DVec2::new(f64::from(w), f64::from(h));
        let p = [a, b, c].map(|q| q.as_dvec2() * scale);
        let area2 = (p[1] - p[0]).perp_dot(p[2] - p[0]);
        if !area2.is_finite() || area2 == 0.0 {
            let m = (p[0] + p[1] + p[2]) / 3.0;
            return self.nearest_texel(m);
        }
        // Local coordinates: the cell (i, j) is texel (ox + i, oy + j).
        let lo = p[0].min(p[1]).min(p[2]).floor();
        let hi = p[0].max(p[1]).max(p[2]);
        let tri = p.map(|q| q - lo);
        let rows = (hi.y - lo.y).ceil().max(1.0);
        // Beyond 2⁵² texels the cell indices are no longer exact in f64.
        if rows > MAX_CELLS as f64 || lo.abs().max(hi.abs()).max_element() > 2f64.powi(52) {
            return self.quadrature(p);
        }
        let rows = rows as usize;
        let (mut strip, mut tmp, mut cell) = (Vec::new(), Vec::new(), Vec::new());
        let mut cells = 0.0;
        for j in 0..rows {
            if let Some((x0, x1)) = clip_strip(&tri, 1, j as f64, &mut tmp, &mut strip) {
                cells += x1 - x0;
            }
        }
        if cells > MAX_CELLS as f64 {
            return self.quadrature(p);
        }
        let (ox, oy) = (lo.x as i64, lo.y as i64);
        let (mut sum, mut total) = (DVec4::ZERO, 0.0);
        for j in 0..rows {
            let Some((x0, x1)) = clip_strip(&tri, 1, j as f64, &mut tmp, &mut strip) else {
                continue;
            };
            for i in x0 as i64..x1 as i64 {
                if clip_strip(&strip, 0, i as f64, &mut tmp, &mut cell).is_none() {
                    continue;
                }
                let area = polygon_area(&cell);
                sum += self.texel(0, ox + i, oy + j as i64).as_dvec4() * area;
                total += area;
            }
        }
        if total > 0.0 {
            (sum / total).as_vec4()
        } else {
            self.nearest_texel((p[0] + p[1] + p[2]) / 3.0)
        }
    }

    /// [`Texture::triangle_average`]'s fallback: nearest lookups at the centroids of the
    /// `QUADRATURE²` congruent sub-triangles of the triangle `p` (texel units).
    fn quadrature(&self, p: [DVec2; 3]) -> Vec4 {
        let n = QUADRATURE;
        let (e1, e2) = ((p[1] - p[0]) / n as f64, (p[2] - p[0]) / n as f64);
        let mut sum = DVec4::ZERO;
        for j in 0..n {
            for i in 0..n - j {
                let (fi, fj) = (i as f64, j as f64);
                let at = |d: f64| self.nearest_texel(p[0] + e1 * (fi + d) + e2 * (fj + d));
                sum += at(1.0 / 3.0).as_dvec4();
                if i + j + 1 < n {
                    sum += at(2.0 / 3.0).as_dvec4();
                }
            }
        }
        (sum / (n * n) as f64).as_vec4()
    }
}

/// Clips `poly` to the slab `k ≤ coordinate[axis] ≤ k + 1` into `out` (using `tmp`); returns the
/// range of unit cells `[⌊min⌋, ⌈max⌉)` the result spans along the other axis, or `None` if
/// it is empty.
fn clip_strip(
    poly: &[DVec2],
    axis: usize,
    k: f64,
    tmp: &mut Vec<DVec2>,
    out: &mut Vec<DVec2>,
) -> Option<(f64, f64)> {
    clip(poly, axis, k, 1.0, tmp);
    clip(tmp, axis, k + 1.0, -1.0, out);
    if out.len() < 3 {
        return None;
    }
    let other = 1 - axis;
    let (lo, hi) = out
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), q| {
            (lo.min(q[other]), hi.max(q[other]))
        });
    Some((lo.floor(), hi.ceil().max(lo.floor() + 1.0)))
}

/// Sutherland–Hodgman: the part of `poly` where `side · (coordinate[axis] − bound) ≥ 0`.
fn clip(poly: &[DVec2], axis: usize, bound: f64, side: f64, out: &mut Vec<DVec2>) {
    out.clear();
    let Some(&last) = poly.last() else { return };
    let (mut prev, mut dp) = (last, side * (last[axis] - bound));
    for &q in poly {
        let d = side * (q[axis] - bound);
        if (d > 0.0 && dp < 0.0) || (d < 0.0 && dp > 0.0) {
            let mut x = prev + (q - prev) * (dp / (dp - d));
            x[axis] = bound;
            out.push(x);
        }
        if d >= 0.0 {
            out.push(q);
        }
        (prev, dp) = (q, d);
    }
}

/// The unsigned area of a simple polygon (shoelace formula).
fn polygon_area(poly: &[DVec2]) -> f64 {
    let mut s = 0.0;
    for (k, &q) in poly.iter().enumerate() {
        s += q.perp_dot(poly[(k + 1) % poly.len()]);
    }
    0.5 * s.abs()
}
