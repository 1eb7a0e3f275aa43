//! D0 discontinuity meshing: faces cut along the segments where another surface stands on
//! them (the lines of [`crate::hierarchy`]'s module docs, "Contact lines").

use glam::DVec3;
#[cfg(test)]
use glam::Vec3;

use strahl_scene::Scene;

use super::PatchMesh;
use super::average::split;
use crate::RadiosityError;

impl PatchMesh {
    /// The input polygons of hierarchical radiosity: [`PatchMesh::new`] with patches of at
    /// most `max_edge` a side (`f32::INFINITY`: each quad and triangle of the scene's meshes as
    /// it is, spheres tessellated), each cut along the lines where another surface stands on it
    /// (D0 discontinuity meshing: the contact lines of [`crate::hierarchy`]) when
    /// `contact_lines` is set.
    ///
    /// # Errors
    /// As [`PatchMesh::new`] (`max_edge` must be positive; it may be infinite).
    pub fn faces(
        scene: &Scene,
        max_edge: f32,
        contact_lines: bool,
    ) -> Result<Self, RadiosityError> {
        if max_edge.is_nan() || max_edge <= 0.0 {
            return Err(RadiosityError::Meshing(format!(
                "max_edge must be positive, got {max_edge}"
            )));
        }
        let faces = Self::build(scene, max_edge)?;
        if !contact_lines {
            return Ok(faces);
        }
        let extent = faces
            .positions
            .iter()
            .fold(strahl_geometry::Aabb::EMPTY, |b, p| b.grow(*p))
            .extent()
            .length();
        Ok(split_contacts(&faces, 1e-5 * extent).0)
    }
}

/// `mesh` (one patch per face) with every patch cut along its contact segments into convex
/// pieces, each a triangle or a quad; `tolerance` is the distance (scene units) within which
/// an edge counts as lying in a patch's plane. The second value is the patch of `mesh` each
/// new patch came from, and the third the number of segments found.
pub(crate) fn split_contacts(mesh: &PatchMesh, tolerance: f32) -> (PatchMesh, Vec<u32>, usize) {
    let tol = f64::from(tolerance);
    let polygons: Vec<Vec<DVec3>> = (0..mesh.len())
        .map(|i| mesh.polygon(i).iter().map(|v| v.as_dvec3()).collect())
        .collect();
    let mut out = PatchMesh::empty(mesh.point_lights);
    let (mut origin, mut found) = (Vec::new(), 0);
    for (object, range) in mesh.object_vertices.iter().enumerate() {
        let start = out.positions.len() as u32;
        for (p, patch) in mesh.patches.iter().enumerate() {
            if patch.object as usize != object {
                continue;
            }
            let n = patch.normal.as_dvec3();
            let segments = segments(&polygons, p, n, tol);
            found += segments.len();
            // A quad with contacts is first cut into a grid of cells about as long as its
            // shortest contact segment, so that the lines through the segments cut only the
            // cells they cross, and no piece is a sliver across the whole face.
            let mut pieces = match (polygons[p].len(), shortest(&segments)) {
                (4, Some(length)) => grid(&polygons[p], length),
                _ => vec![polygons[p].clone()],
            };
            for (a, b) in segments {
                let m = n.cross(b - a).normalize();
                let mut next = Vec::with_capacity(pieces.len() + 1);
                for piece in pieces {
                    if clip(&piece, n, a, b).is_some_and(|(s, t)| (t - s) * (b - a).length() > tol)
                        && piece.iter().any(|v| m.dot(*v - a) > tol)
                        && piece.iter().any(|v| m.dot(*v - a) < -tol)
                    {
                        let (mut pos, mut neg) = (Vec::new(), Vec::new());
                        split(&piece, |v| m.dot(v - a), &mut pos, &mut neg);
                        next.extend([pos, neg].into_iter().filter(|q| q.len() >= 3));
                    } else {
                        next.push(piece);
                    }
                }
                pieces = next;
            }
            for piece in pieces {
                let piece = simplified(&piece, n, tol);
                if piece.len() < 3 {
                    continue;
                }
                for part in convex_parts(piece.len()) {
                    let base = out.positions.len() as u32;
                    out.positions
                        .extend(part.iter().map(|&k| piece[k].as_vec3()));
                    let fourth = (part.len() == 4).then_some(base + 3);
                    out.push(patch.object, [base, base + 1, base + 2], fourth);
                    out.reflectance.push(mesh.reflectance[p]);
                    out.emission.push(mesh.emission[p]);
                    origin.push(p as u32);
                }
            }
        }
        let _ = range;
        out.object_vertices.push(start..out.positions.len() as u32);
    }
    (out, origin, found)
}

/// The segments where another patch touches patch `p` (normal `n`) from its front: an edge of
/// the other patch lying in `p`'s plane, the rest of that patch in front, clipped to `p`.
fn segments(polygons: &[Vec<DVec3>], p: usize, n: DVec3, tol: f64) -> Vec<(DVec3, DVec3)> {
    let own = &polygons[p];
    let d = n.dot(own[0]);
    let (lo, hi) = bounds(own);
    let mut out = Vec::new();
    for (q, other) in polygons.iter().enumerate() {
        let (olo, ohi) = bounds(other);
        if q == p || (olo - hi).max_element() > tol || (lo - ohi).max_element() > tol {
            continue;
        }
        let dist: Vec<f64> = other.iter().map(|v| n.dot(*v) - d).collect();
        if dist.iter().any(|&h| h < -tol) || dist.iter().all(|&h| h <= tol) {
            continue;
        }
        for k in 0..other.len() {
            let l = (k + 1) % other.len();
            if dist[k].abs() > tol || dist[l].abs() > tol {
                continue;
            }
            let (a, b) = (other[k] - dist[k] * n, other[l] - dist[l] * n);
            if let Some((s, t)) = clip(own, n, a, b)
                && (t - s) * (b - a).length() > tol
            {
                let (a, b) = (a + s * (b - a), a + t * (b - a));
                // Along the face's own outline (a wall meeting it at an edge): no cut.
                if !on_outline(own, 0.5 * (a + b), tol) {
                    out.push((a, b));
                }
            }
        }
    }
    out
}

/// Whether `x` is within `tol` of the polygon's outline.
fn on_outline(polygon: &[DVec3], x: DVec3, tol: f64) -> bool {
    (0..polygon.len()).any(|k| {
        let (a, b) = (polygon[k], polygon[(k + 1) % polygon.len()]);
        let t = ((x - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
        (a + t * (b - a) - x).length() <= tol
    })
}

/// The length of the shortest segment.
fn shortest(segments: &[(DVec3, DVec3)]) -> Option<f64> {
    segments
        .iter()
        .map(|(a, b)| (*b - *a).length())
        .min_by(f64::total_cmp)
}

/// The quad `q` as an `m × n` grid of bilinear cells at most about `length` a side (and at
/// most 16 × 16).
fn grid(q: &[DVec3], length: f64) -> Vec<Vec<DVec3>> {
    let count = |a: DVec3, b: DVec3, c: DVec3, d: DVec3| {
        ((b - a).length().max((c - d).length()) / length)
            .ceil()
            .clamp(1.0, 16.0) as usize
    };
    let (m, n) = (count(q[0], q[1], q[2], q[3]), count(q[0], q[3], q[2], q[1]));
    let at = |i: usize, j: usize| {
        let (u, v) = (i as f64 / m as f64, j as f64 / n as f64);
        q[0].lerp(q[1], u).lerp(q[3].lerp(q[2], u), v)
    };
    let mut cells = Vec::with_capacity(m * n);
    for j in 0..n {
        for i in 0..m {
            cells.push(vec![at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    cells
}

fn bounds(polygon: &[DVec3]) -> (DVec3, DVec3) {
    polygon.iter().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), v| (lo.min(*v), hi.max(*v)),
    )
}

/// The parameter range `[s, t]` of the segment `a b` inside the convex polygon (counter-
/// clockwise about `n`), if any (Cyrus–Beck).
fn clip(polygon: &[DVec3], n: DVec3, a: DVec3, b: DVec3) -> Option<(f64, f64)> {
    let (mut s, mut t) = (0.0_f64, 1.0_f64);
    for k in 0..polygon.len() {
        let (p, q) = (polygon[k], polygon[(k + 1) % polygon.len()]);
        let inward = n.cross(q - p);
        let (start, rate) = (inward.dot(a - p), inward.dot(b - a));
        if rate.abs() < 1e-300 {
            if start < 0.0 {
                return None;
            }
        } else if rate > 0.0 {
            s = s.max(-start / rate);
        } else {
            t = t.min(-start / rate);
        }
    }
    (s < t).then_some((s, t))
}

/// `polygon` without repeated vertices and vertices on a straight line through their
/// neighbours (within `tol`).
fn simplified(polygon: &[DVec3], n: DVec3, tol: f64) -> Vec<DVec3> {
    let mut v: Vec<DVec3> = polygon.to_vec();
    loop {
        let len = v.len();
        let drop = (0..len).find(|&k| {
            let (p, c, q) = (v[(k + len - 1) % len], v[k], v[(k + 1) % len]);
            let base = (q - p).length();
            base <= tol || (c - p).cross(q - c).dot(n).abs() <= tol * base
        });
        match drop {
            Some(k) if len > 3 => {
                v.remove(k);
            }
            _ => return v,
        }
    }
}

/// A convex polygon of `len` vertices as a fan of quads (and one triangle if `len` is odd):
/// the vertex indices of each part.
fn convex_parts(len: usize) -> Vec<Vec<usize>> {
    let mut parts = Vec::new();
    let mut k = 1;
    while k + 1 < len {
        if k + 2 < len {
            parts.push(vec![0, k, k + 1, k + 2]);
            k += 2;
        } else {
            parts.push(vec![0, k, k + 1]);
            k += 1;
        }
    }
    parts
}

/// The patch's polygon area, for tests.
#[cfg(test)]
fn area(polygon: &[Vec3]) -> f32 {
    (1..polygon.len() - 1)
        .map(|k| {
            0.5 * (polygon[k] - polygon[0])
                .cross(polygon[k + 1] - polygon[0])
                .length()
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Meshing;
    use strahl_scene::presets;

    /// The Cornell box's floor is cut along the eight base edges of the two blocks: every
    /// piece lies wholly inside or wholly outside each block's footprint, and the pieces'
    /// areas add up to the floor's.
    #[test]
    fn cornell_floor_follows_the_blocks() {
        let scene = presets::cornell_box();
        let faces = PatchMesh::build(&scene, f32::INFINITY).expect("meshes");
        let (split, origin, found) = split_contacts(&faces, 1e-3);
        assert!(found >= 8, "{found} contact segments");
        let floor = scene
            .objects()
            .iter()
            .position(|o| o.name == "floor")
            .expect("floor") as u32;
        let before: f32 = (0..faces.len())
            .filter(|&i| faces.patches[i].object == floor)
            .map(|i| faces.patches[i].area)
            .sum();
        let pieces: Vec<usize> = (0..split.len())
            .filter(|&i| split.patches[i].object == floor)
            .collect();
        let after: f32 = pieces.iter().map(|&i| area(&split.polygon(i))).sum();
        assert!(
            (after / before - 1.0).abs() < 1e-5,
            "{after} against {before}"
        );
        assert!(pieces.len() > 2);
        assert!(origin.iter().all(|&o| (o as usize) < faces.len()));
        // Each block's footprint: its faces' vertices at y = 0, a convex quad.
        for block in ["short_block", "tall_block"] {
            let k = scene
                .objects()
                .iter()
                .position(|o| o.name == block)
                .expect("block");
            let r = faces.object_vertices[k].clone();
            let base: Vec<Vec3> = faces.positions[r.start as usize..r.end as usize]
                .iter()
                .filter(|p| p.y.abs() < 1e-3)
                .copied()
                .collect();
            let c = base.iter().copied().sum::<Vec3>() / base.len() as f32;
            let inside = |x: Vec3| {
                // Inside the convex hull of the base points: within the ring of points sorted
                // by angle about the centre.
                let mut ring = base.clone();
                ring.sort_by(|a, b| {
                    (a.z - c.z)
                        .atan2(a.x - c.x)
                        .total_cmp(&(b.z - c.z).atan2(b.x - c.x))
                });
                ring.dedup_by(|a, b| (*a - *b).length() < 1e-3);
                (0..ring.len()).all(|k| {
                    let (p, q) = (ring[k], ring[(k + 1) % ring.len()]);
                    (q - p).cross(x - p).y.signum() == (q - p).cross(c - p).y.signum()
                })
            };
            for &i in &pieces {
                let poly = split.polygon(i);
                let centre = poly.iter().copied().sum::<Vec3>() / poly.len() as f32;
                let centre_in = inside(centre);
                for v in &poly {
                    // A vertex strictly inside the footprint belongs to an inside piece.
                    let pulled = centre + 0.999 * (*v - centre);
                    assert_eq!(inside(pulled), centre_in, "{block}: piece {i} straddles");
                }
            }
        }
    }

    #[test]
    fn a_face_nothing_touches_is_kept() {
        let scene = presets::cornell_box();
        let faces = PatchMesh::new(&scene, &Meshing::MaxEdge(1e9)).expect("meshes");
        let (split, _, _) = split_contacts(&faces, 1e-3);
        let back = scene
            .objects()
            .iter()
            .position(|o| o.name == "back_wall")
            .expect("back wall") as u32;
        let count = |m: &PatchMesh| m.patches.iter().filter(|p| p.object == back).count();
        assert_eq!(count(&split), count(&faces));
    }
}
