//! MikkTSpace tangents for triangles, as the reference implementation (`mikktspace.c`, default
//! angular threshold 180°) computes them: the math is in the [`mesh`](super#tangents) docs.

use std::collections::HashMap;

use glam::{Vec2, Vec3, Vec4};

/// One non-degenerate input triangle.
struct Tri {
    /// The welded vertex of each corner.
    v: [u32; 3],
    /// The face it came from.
    face: usize,
    /// `Oₛ` and `Oₜ`, normalised and signed (zero where undefined).
    os: Vec3,
    ot: Vec3,
    /// Joins any group (no defined derivatives) and preserves orientation.
    any: bool,
    preserving: bool,
    /// The triangle across edge i → i + 1, and the group each corner belongs to.
    neighbour: [Option<u32>; 3],
    group: [Option<u32>; 3],
}

/// A vertex's fan of faces that agree in orientation.
struct Group {
    vertex: u32,
    preserving: bool,
    tris: Vec<u32>,
}

/// A corner's tangent space (only the tangent and the orientation are kept).
#[derive(Clone, Copy)]
struct Space {
    os: Vec3,
    preserving: bool,
}

/// `mikktspace.c`'s test for a non-zero float: larger in magnitude than the least normal.
fn nonzero(x: f32) -> bool {
    x.abs() > f32::MIN_POSITIVE
}

fn nonzero3(v: Vec3) -> bool {
    nonzero(v.x) || nonzero(v.y) || nonzero(v.z)
}

fn normalize(v: Vec3) -> Vec3 {
    (1.0 / v.length()) * v
}

/// `v` projected onto the plane ⟂ `n` and normalised where non-zero.
fn project(v: Vec3, n: Vec3) -> Vec3 {
    let p = v - n.dot(v) * n;
    if nonzero3(p) { normalize(p) } else { p }
}

/// The MikkTSpace tangent (`xyz`, `w` the handedness) of every corner of `indices`, computed
/// from `uvs` as given (u right, v up, as the algorithm's callers pass them).
pub(super) fn corner_tangents(
    positions: &[Vec3],
    normals: &[Vec3],
    uvs: &[Vec2],
    indices: &[[u32; 3]],
) -> Vec<[Vec4; 3]> {
    let default = Space {
        os: Vec3::X,
        preserving: false,
    };
    let mut spaces = vec![[default; 3]; indices.len()];
    // Weld corners of equal position, normal and uv (as `==` compares floats: 0 = −0).
    let bits = |v: &[f32]| v.iter().map(|x| (x + 0.0).to_bits()).collect::<Vec<u32>>();
    let mut first = HashMap::new();
    let weld: Vec<u32> = (0..positions.len())
        .map(|i| {
            let key = [
                bits(&positions[i].to_array()),
                bits(&normals[i].to_array()),
                bits(&uvs[i].to_array()),
            ];
            *first.entry(key).or_insert(i as u32)
        })
        .collect();
    let (p, n, t) = (
        |v: u32| positions[v as usize],
        |v: u32| normals[v as usize],
        |v: u32| uvs[v as usize],
    );
    let mut tris = Vec::with_capacity(indices.len());
    let mut degenerate = Vec::new();
    for (face, corners) in indices.iter().enumerate() {
        let v = corners.map(|c| weld[c as usize]);
        if p(v[0]) == p(v[1]) || p(v[0]) == p(v[2]) || p(v[1]) == p(v[2]) {
            degenerate.push((face, v));
            continue;
        }
        let (t21, t31) = (t(v[1]) - t(v[0]), t(v[2]) - t(v[0]));
        let (d1, d2) = (p(v[1]) - p(v[0]), p(v[2]) - p(v[0]));
        let area = t21.x * t31.y - t21.y * t31.x;
        let os = t31.y * d1 - t21.y * d2;
        let ot = -t31.x * d1 + t21.x * d2;
        let preserving = area > 0.0;
        let mut tri = Tri {
            v,
            face,
            os: Vec3::ZERO,
            ot: Vec3::ZERO,
            any: true,
            preserving,
            neighbour: [None; 3],
            group: [None; 3],
        };
        if nonzero(area) {
            let (len_s, len_t) = (os.length(), ot.length());
            let sign = if preserving { 1.0 } else { -1.0 };
            if nonzero(len_s) {
                tri.os = (sign / len_s) * os;
            }
            if nonzero(len_t) {
                tri.ot = (sign / len_t) * ot;
            }
            tri.any = !(nonzero(len_s / area.abs()) && nonzero(len_t / area.abs()));
        }
        tris.push(tri);
    }
    connect(&mut tris);
    let groups = build_groups(&mut tris);
    // cos(180°) as the reference computes it (−1 in f32).
    let threshold = (180.0f32 * std::f64::consts::PI as f32 / 180.0) as f64;
    let threshold = threshold.cos() as f32;
    for (g, group) in groups.iter().enumerate() {
        let mut subgroups: Vec<(Vec<u32>, Vec3)> = Vec::new();
        for &f in &group.tris {
            let tf = &tris[f as usize];
            let corner = (0..3).find(|&c| tf.group[c] == Some(g as u32)).unwrap_or(0);
            let normal = n(tf.v[corner]);
            let (os, ot) = (project(tf.os, normal), project(tf.ot, normal));
            let mut members: Vec<u32> = group
                .tris
                .iter()
                .copied()
                .filter(|&m| {
                    let tm = &tris[m as usize];
                    let (os2, ot2) = (project(tm.os, normal), project(tm.ot, normal));
                    tf.any
                        || tm.any
                        || tf.face == tm.face
                        || (os.dot(os2) > threshold && ot.dot(ot2) > threshold)
                })
                .collect();
            members.sort_unstable();
            let tangent = match subgroups.iter().find(|(m, _)| *m == members) {
                Some(&(_, tangent)) => tangent,
                None => {
                    let tangent = eval(&tris, &members, group.vertex, &p, &n);
                    subgroups.push((members, tangent));
                    tangent
                }
            };
            spaces[tf.face][corner] = Space {
                os: tangent,
                preserving: group.preserving,
            };
        }
    }
    // A degenerate face's corner copies the first good corner at its vertex.
    let mut first_corner = HashMap::new();
    for tri in &tris {
        for (c, &v) in tri.v.iter().enumerate() {
            first_corner.entry(v).or_insert((tri.face, c));
        }
    }
    for (face, v) in degenerate {
        for c in 0..3 {
            if let Some(&(f, k)) = first_corner.get(&v[c]) {
                spaces[face][c] = spaces[f][k];
            }
        }
    }
    spaces
        .iter()
        .map(|s| s.map(|s| s.os.extend(if s.preserving { 1.0 } else { -1.0 })))
        .collect()
}

/// Finds each triangle's neighbour across each edge: the first later triangle (in input order)
/// with the same edge in the opposite direction whose edge is still free.
fn connect(tris: &mut [Tri]) {
    let mut edges: HashMap<(u32, u32), Vec<(u32, usize)>> = HashMap::new();
    for (f, tri) in tris.iter().enumerate() {
        for e in 0..3 {
            let (a, b) = (tri.v[e], tri.v[(e + 1) % 3]);
            edges
                .entry((a.min(b), a.max(b)))
                .or_default()
                .push((f as u32, e));
        }
    }
    for list in edges.values() {
        for (k, &(fa, ea)) in list.iter().enumerate() {
            if tris[fa as usize].neighbour[ea].is_some() {
                continue;
            }
            let a = &tris[fa as usize];
            let (a0, a1) = (a.v[ea], a.v[(ea + 1) % 3]);
            let found = list[k + 1..].iter().copied().find(|&(fb, eb)| {
                let b = &tris[fb as usize];
                (b.v[(eb + 1) % 3], b.v[eb]) == (a0, a1) && b.neighbour[eb].is_none()
            });
            if let Some((fb, eb)) = found {
                tris[fa as usize].neighbour[ea] = Some(fb);
                tris[fb as usize].neighbour[eb] = Some(fa);
            }
        }
    }
}

/// Gathers the groups: from each corner not yet in one (of a triangle with defined
/// derivatives), the fan of faces reached through the two edges at the vertex, in depth-first
/// order, as long as their orientation agrees.
fn build_groups(tris: &mut [Tri]) -> Vec<Group> {
    let mut groups = Vec::new();
    for f in 0..tris.len() {
        for c in 0..3 {
            if tris[f].any || tris[f].group[c].is_some() {
                continue;
            }
            let g = groups.len() as u32;
            let mut group = Group {
                vertex: tris[f].v[c],
                preserving: tris[f].preserving,
                tris: vec![f as u32],
            };
            tris[f].group[c] = Some(g);
            let mut stack: Vec<u32> = [tris[f].neighbour[(c + 2) % 3], tris[f].neighbour[c]]
                .into_iter()
                .flatten()
                .collect();
            while let Some(t) = stack.pop() {
                let tri = &mut tris[t as usize];
                let Some(k) = tri.v.iter().position(|&v| v == group.vertex) else {
                    continue;
                };
                if tri.group[k].is_some() {
                    continue;
                }
                if tri.any && tri.group.iter().all(Option::is_none) {
                    tri.preserving = group.preserving;
                }
                if tri.preserving != group.preserving {
                    continue;
                }
                group.tris.push(t);
                tri.group[k] = Some(g);
                stack.extend(
                    [tri.neighbour[(k + 2) % 3], tri.neighbour[k]]
                        .into_iter()
                        .flatten(),
                );
            }
            groups.push(group);
        }
    }
    groups
}

/// The tangent of the faces `members` at welded vertex `vertex`: their projected `Oₛ`
/// weighted by their angles there, normalised.
fn eval(
    tris: &[Tri],
    members: &[u32],
    vertex: u32,
    p: &impl Fn(u32) -> Vec3,
    n: &impl Fn(u32) -> Vec3,
) -> Vec3 {
    let mut sum = Vec3::ZERO;
    for &f in members {
        let tri = &tris[f as usize];
        if tri.any {
            continue;
        }
        let i = tri.v.iter().position(|&v| v == vertex).unwrap_or(0);
        let normal = n(tri.v[i]);
        let os = project(tri.os, normal);
        let (prev, here, next) = (p(tri.v[(i + 2) % 3]), p(tri.v[i]), p(tri.v[(i + 1) % 3]));
        let (v1, v2) = (project(prev - here, normal), project(next - here, normal));
        let angle = (f64::from(v1.dot(v2).clamp(-1.0, 1.0))).acos() as f32;
        sum += angle * os;
    }
    if nonzero3(sum) { normalize(sum) } else { sum }
}
