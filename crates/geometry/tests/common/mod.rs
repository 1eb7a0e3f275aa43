//! Helpers shared by the geometry tests: a seeded RNG and closed meshes with shared vertices.
#![allow(dead_code, unreachable_pub)]

use std::collections::HashMap;

use glam::{DVec3, Vec3};
use strahl_geometry::Triangle;

/// SplitMix64 (Steele, Lea and Flood 2014): a small, fixed-seed generator for test inputs.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn f32(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 * (1.0 / (1u64 << 24) as f32)
    }
    pub fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.f32()
    }
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
    /// Log-uniform in [lo, hi].
    pub fn log_range(&mut self, lo: f32, hi: f32) -> f32 {
        (lo.ln() + (hi.ln() - lo.ln()) * self.f32()).exp()
    }
    /// Uniform on the unit sphere.
    pub fn unit(&mut self) -> Vec3 {
        let z = 1.0 - 2.0 * self.f32();
        let r = (1.0 - z * z).max(0.0).sqrt();
        let phi = 2.0 * std::f32::consts::PI * self.f32();
        Vec3::new(r * phi.cos(), r * phi.sin(), z)
    }
    /// Uniform in the cube [-s, s]³.
    pub fn cube(&mut self, s: f32) -> Vec3 {
        Vec3::new(self.range(-s, s), self.range(-s, s), self.range(-s, s))
    }
}

/// An indexed triangle mesh. Shared vertices are the same `Vec3` in every triangle using them,
/// bit for bit, as in any mesh loaded from an indexed file.
pub struct Mesh {
    pub vertices: Vec<Vec3>,
    pub faces: Vec<[u32; 3]>,
}

impl Mesh {
    pub fn triangle(&self, f: usize) -> Triangle {
        let [a, b, c] = self.faces[f];
        Triangle::new(
            self.vertices[a as usize],
            self.vertices[b as usize],
            self.vertices[c as usize],
        )
    }
    pub fn triangles(&self) -> Vec<Triangle> {
        (0..self.faces.len()).map(|f| self.triangle(f)).collect()
    }
    /// The outward (winding) normal of face `f`, in f64.
    pub fn normal64(&self, f: usize) -> DVec3 {
        let t = self.triangle(f);
        let (a, b, c) = (t.v0.as_dvec3(), t.v1.as_dvec3(), t.v2.as_dvec3());
        (b - a).cross(c - a).normalize()
    }
    /// Faces around each vertex.
    pub fn vertex_faces(&self) -> Vec<Vec<usize>> {
        let mut out = vec![Vec::new(); self.vertices.len()];
        for (f, face) in self.faces.iter().enumerate() {
            for &v in face {
                out[v as usize].push(f);
            }
        }
        out
    }
    /// Each undirected edge with the faces that share it (exactly two on a closed mesh).
    pub fn edges(&self) -> Vec<([u32; 2], Vec<usize>)> {
        let mut map: HashMap<[u32; 2], Vec<usize>> = HashMap::new();
        for (f, &[a, b, c]) in self.faces.iter().enumerate() {
            for (x, y) in [(a, b), (b, c), (c, a)] {
                map.entry([x.min(y), x.max(y)]).or_default().push(f);
            }
        }
        let mut edges: Vec<_> = map.into_iter().collect();
        edges.sort();
        edges
    }
}

/// The icosahedron subdivided `level` times, vertices pushed onto the unit sphere; wound so the
/// normals point outward. 20 · 4^level triangles.
pub fn icosphere(level: u32) -> Mesh {
    let t = (1.0 + 5.0_f32.sqrt()) / 2.0;
    let mut vertices: Vec<Vec3> = [
        (-1.0, t, 0.0),
        (1.0, t, 0.0),
        (-1.0, -t, 0.0),
        (1.0, -t, 0.0),
        (0.0, -1.0, t),
        (0.0, 1.0, t),
        (0.0, -1.0, -t),
        (0.0, 1.0, -t),
        (t, 0.0, -1.0),
        (t, 0.0, 1.0),
        (-t, 0.0, -1.0),
        (-t, 0.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| Vec3::new(x, y, z).normalize())
    .collect();
    let mut faces: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..level {
        let mut cache: HashMap<(u32, u32), u32> = HashMap::new();
        let mut mid = |a: u32, b: u32, vertices: &mut Vec<Vec3>| -> u32 {
            *cache.entry((a.min(b), a.max(b))).or_insert_with(|| {
                let m = (vertices[a as usize] + vertices[b as usize]).normalize();
                vertices.push(m);
                (vertices.len() - 1) as u32
            })
        };
        let mut next = Vec::with_capacity(faces.len() * 4);
        for [a, b, c] in faces {
            let ab = mid(a, b, &mut vertices);
            let bc = mid(b, c, &mut vertices);
            let ca = mid(c, a, &mut vertices);
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        faces = next;
    }
    Mesh { vertices, faces }
}

/// The cube [-1, 1]³ with each face split into an `n × n` grid of quads, two triangles each,
/// wound outward. Grid vertices are exactly representable (n a power of two), so axis-aligned
/// rays through them give exact zeros in the edge functions.
pub fn grid_cube(n: u32) -> Mesh {
    let mut index: HashMap<[i32; 3], u32> = HashMap::new();
    let mut vertices = Vec::new();
    let mut faces = Vec::new();
    let n = n as i32;
    let mut vid = |p: [i32; 3], vertices: &mut Vec<Vec3>| -> u32 {
        *index.entry(p).or_insert_with(|| {
            let f = |i: i32| 2.0 * i as f32 / n as f32 - 1.0;
            vertices.push(Vec3::new(f(p[0]), f(p[1]), f(p[2])));
            (vertices.len() - 1) as u32
        })
    };
    for axis in 0..3 {
        for side in [0, n] {
            let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
            for i in 0..n {
                for j in 0..n {
                    let corner = |di: i32, dj: i32| {
                        let mut p = [0; 3];
                        p[axis] = side;
                        p[u] = i + di;
                        p[v] = j + dj;
                        p
                    };
                    let q = [corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)];
                    let q: Vec<u32> = q.iter().map(|&p| vid(p, &mut vertices)).collect();
                    // (u, v, axis) is right-handed: counter-clockwise in (u, v) faces +axis.
                    if side == n {
                        faces.push([q[0], q[1], q[2]]);
                        faces.push([q[0], q[2], q[3]]);
                    } else {
                        faces.push([q[0], q[2], q[1]]);
                        faces.push([q[0], q[3], q[2]]);
                    }
                }
            }
        }
    }
    Mesh { vertices, faces }
}
