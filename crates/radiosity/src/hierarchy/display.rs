//! The leaves as a [`PatchMesh`] for display: vertices shared between neighbouring leaves of
//! one object, and T-vertices (a finer neighbour's corners on a leaf's edge) triangulated in.

use std::collections::HashMap;

use glam::{I64Vec3, IVec3, Vec3};

use super::element::Tree;
use crate::mesh::PatchMesh;

/// The display mesh of `trees` and, per display patch, the number of its leaf in the trees'
/// leaf order (tree by tree, element order).
pub(super) fn mesh(trees: &[Tree], objects: usize, point_lights: usize) -> (PatchMesh, Vec<u32>) {
    let mut out = PatchMesh::empty(point_lights);
    let mut leaf_of = Vec::new();
    let mut pending: Vec<Pending> = Vec::new();
    // Leaf numbers in the flat order, per tree.
    let mut first_leaf = Vec::with_capacity(trees.len());
    let mut count = 0_u32;
    for t in trees {
        first_leaf.push(count);
        count += t.leaves().count() as u32;
    }
    let extent = trees
        .iter()
        .flat_map(|t| t.elements[0].polygon().iter().copied())
        .fold(strahl_geometry::Aabb::EMPTY, |b, p| b.grow(p))
        .extent()
        .length();
    let tol = 1e-5 * extent.max(f32::MIN_POSITIVE);
    let planes = planes(trees, tol);
    let groups = planes.iter().copied().max().map_or(0, |g| g + 1);
    let mut members: Vec<Vec<usize>> = vec![Vec::new(); objects];
    for (t, tree) in trees.iter().enumerate() {
        members[tree.object as usize].push(t);
    }
    for object in 0..objects as u32 {
        let start = out.positions.len() as u32;
        let mut welder = Welder::new(tol);
        // Vertices are shared within one plane of the object, not across its creases.
        for plane in 0..groups {
            let group: Vec<usize> = members[object as usize]
                .iter()
                .copied()
                .filter(|&t| planes[t] == plane)
                .collect();
            if !group.is_empty() {
                welder.index.clear();
                plane_patches(trees, &group, &first_leaf, &mut welder, tol, &mut pending);
            }
        }
        out.positions.extend(welder.positions);
        for (tri, t, leaf) in pending.drain(..) {
            let tri = tri.map(|i| start + i);
            out.push(object, tri, None);
            out.reflectance.push(trees[t].reflectance);
            out.emission.push(trees[t].emission);
            leaf_of.push(leaf);
        }
        out.object_vertices.push(start..out.positions.len() as u32);
    }
    (out, leaf_of)
}

/// A triangle to emit: corners (object-local), the tree and the leaf number.
type Pending = ([u32; 3], usize, u32);

/// Each tree's plane: trees of one object with the same plane (normals within 0.8°, offsets
/// within `tol`) share a number.
fn planes(trees: &[Tree], tol: f32) -> Vec<usize> {
    let mut seen: Vec<(u32, Vec3, f32)> = Vec::new();
    trees
        .iter()
        .map(|t| {
            let d = t.normal.dot(t.elements[0].verts[0]);
            let found = seen.iter().position(|&(o, n, e)| {
                o == t.object && n.dot(t.normal) > 1.0 - 1e-4 && (e - d).abs() <= 10.0 * tol
            });
            found.unwrap_or_else(|| {
                seen.push((t.object, t.normal, d));
                seen.len() - 1
            })
        })
        .collect()
}

/// The leaves of the trees `group` (one plane of one object) as patches: welded corners, and
/// the T-vertices on their edges triangulated in.
fn plane_patches(
    trees: &[Tree],
    group: &[usize],
    first_leaf: &[u32],
    welder: &mut Welder,
    tol: f32,
    pending: &mut Vec<Pending>,
) {
    {
        // (tree, element, leaf number, corner vertex ids)
        let mut leaves = Vec::new();
        for &t in group {
            let tree = &trees[t];
            for (k, e) in tree.leaves().enumerate() {
                let el = &tree.elements[e as usize];
                let hidden = tree.links[e as usize].is_empty() && tree.emission == Vec3::ZERO;
                let ids: Vec<u32> = el
                    .polygon()
                    .iter()
                    .map(|&p| {
                        if hidden {
                            welder.fresh(p)
                        } else {
                            welder.weld(p)
                        }
                    })
                    .collect();
                leaves.push((t, e, first_leaf[t] + k as u32, ids, hidden));
            }
        }
        let grid = Grid::new(&welder.positions, &leaves, tol);
        for (t, e, leaf, ids, hidden) in leaves {
            let tree = &trees[t];
            let el = &tree.elements[e as usize];
            let mut ring: Vec<u32> = Vec::with_capacity(ids.len() * 2);
            for k in 0..ids.len() {
                let (a, b) = (ids[k], ids[(k + 1) % ids.len()]);
                ring.push(a);
                if !hidden {
                    ring.extend(grid.on_edge(&welder.positions, a, b));
                }
            }
            // A fan about the centre, whose vertex only this leaf touches: it shows the leaf's
            // own radiosity (drawing a quad as two triangles of its corners alone measured
            // 1.41 % MAE against 1.27 % for the fans on the Cornell box).
            let centre = welder.fresh(el.centre);
            for k in 0..ring.len() {
                pending.push(([centre, ring[k], ring[(k + 1) % ring.len()]], t, leaf));
            }
        }
    }
}

/// One object's vertices, equal positions (within the tolerance's grid) merged.
struct Welder {
    positions: Vec<Vec3>,
    index: HashMap<I64Vec3, u32>,
    cell: f32,
}

impl Welder {
    fn new(tol: f32) -> Self {
        Self {
            positions: Vec::new(),
            index: HashMap::new(),
            cell: tol,
        }
    }

    fn key(&self, p: Vec3) -> I64Vec3 {
        (p.as_dvec3() / f64::from(self.cell)).round().as_i64vec3()
    }

    fn weld(&mut self, p: Vec3) -> u32 {
        let key = self.key(p);
        if let Some(&i) = self.index.get(&key) {
            return i;
        }
        let i = self.fresh(p);
        self.index.insert(key, i);
        i
    }

    fn fresh(&mut self, p: Vec3) -> u32 {
        self.positions.push(p);
        self.positions.len() as u32 - 1
    }
}

/// A uniform grid of one object's welded vertices, for the T-vertices on an edge.
struct Grid {
    cell: f32,
    cells: HashMap<IVec3, Vec<u32>>,
    tol: f32,
}

impl Grid {
    fn new(positions: &[Vec3], leaves: &[(usize, u32, u32, Vec<u32>, bool)], tol: f32) -> Self {
        // Cells about the size of the smallest leaves' edges.
        let edge = leaves
            .iter()
            .filter(|l| !l.4)
            .map(|l| (positions[l.3[0] as usize] - positions[l.3[1] as usize]).length())
            .fold(f32::INFINITY, f32::min);
        let cell = if edge.is_finite() && edge > 0.0 {
            edge
        } else {
            1.0
        };
        let mut cells: HashMap<IVec3, Vec<u32>> = HashMap::new();
        let mut seen = vec![false; positions.len()];
        for l in leaves.iter().filter(|l| !l.4) {
            for &i in &l.3 {
                if !std::mem::replace(&mut seen[i as usize], true) {
                    let key = (positions[i as usize] / cell).floor().as_ivec3();
                    cells.entry(key).or_default().push(i);
                }
            }
        }
        Self { cell, cells, tol }
    }

    /// The vertices strictly inside the segment from vertex `a` to `b`, from `a` on.
    fn on_edge(&self, positions: &[Vec3], a: u32, b: u32) -> Vec<u32> {
        let (pa, pb) = (positions[a as usize], positions[b as usize]);
        let d = pb - pa;
        let len2 = d.length_squared();
        if len2 == 0.0 {
            return Vec::new();
        }
        let lo = ((pa.min(pb) - self.tol) / self.cell).floor().as_ivec3();
        let hi = ((pa.max(pb) + self.tol) / self.cell).floor().as_ivec3();
        let span = (hi - lo + 1).as_i64vec3();
        let mut found: Vec<(f32, u32)> = Vec::new();
        let mut test = |i: u32| {
            if i == a || i == b {
                return;
            }
            let p = positions[i as usize];
            let t = (p - pa).dot(d) / len2;
            let off = (pa + t * d - p).length();
            let margin = self.tol / len2.sqrt();
            if t > margin && t < 1.0 - margin && off <= self.tol {
                found.push((t, i));
            }
        };
        if span.x * span.y * span.z > self.cells.len() as i64 {
            self.cells.values().flatten().for_each(|&i| test(i));
        } else {
            for x in lo.x..=hi.x {
                for y in lo.y..=hi.y {
                    for z in lo.z..=hi.z {
                        if let Some(v) = self.cells.get(&IVec3::new(x, y, z)) {
                            v.iter().for_each(|&i| test(i));
                        }
                    }
                }
            }
        }
        found.sort_by(|p, q| p.0.total_cmp(&q.0));
        found.dedup_by_key(|f| f.1);
        found.into_iter().map(|f| f.1).collect()
    }
}
