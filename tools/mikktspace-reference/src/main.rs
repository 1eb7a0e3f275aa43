//! Writes test meshes and the MikkTSpace tangents of every corner as the reference
//! implementation computes them (the `mikktspace` crate, a line-by-line translation of
//! `mikktspace.c`), for `crates/scene/tests/mikktspace.rs`.
//!
//! `cargo run --release --manifest-path tools/mikktspace-reference/Cargo.toml > \
//!     crates/scene/tests/data/mikktspace.txt`
//!
//! Texture coordinates are written as strahl keeps them (v down); the reference is given
//! `(u, 1 − v)`, as `Mesh::with_generated_tangents` documents. Numbers are printed in Rust's
//! shortest round-trip form, so they parse back to the same `f32`.

/// A mesh: positions, normals, uvs (v down) and triangles.
#[derive(Default)]
struct Mesh {
    name: &'static str,
    p: Vec<[f32; 3]>,
    n: Vec<[f32; 3]>,
    t: Vec<[f32; 2]>,
    f: Vec<[u32; 3]>,
    tangents: Vec<[[f32; 4]; 3]>,
}

impl mikktspace::Geometry for Mesh {
    fn num_faces(&self) -> usize {
        self.f.len()
    }
    fn num_vertices_of_face(&self, _: usize) -> usize {
        3
    }
    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.p[self.f[face][vert] as usize]
    }
    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        self.n[self.f[face][vert] as usize]
    }
    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        let [u, v] = self.t[self.f[face][vert] as usize];
        [u, 1.0 - v]
    }
    fn set_tangent_encoded(&mut self, tangent: [f32; 4], face: usize, vert: usize) {
        self.tangents[face][vert] = tangent;
    }
}

/// A small deterministic generator (xorshift32) in [0, 1).
struct Rng(u32);

impl Rng {
    fn next(&mut self) -> f32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 17;
        self.0 ^= self.0 << 5;
        (self.0 >> 8) as f32 / (1u32 << 24) as f32
    }
}

fn normalize(v: [f32; 3]) -> [f32; 3] {
    let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] / l, v[1] / l, v[2] / l]
}

/// A UV sphere: rings × segments quads, the seam's and the poles' vertices repeated with
/// their own uvs (so the poles' quads hold degenerate triangles).
fn sphere(rings: u32, segments: u32) -> Mesh {
    let mut m = Mesh {
        name: "uv_sphere",
        ..Mesh::default()
    };
    for r in 0..=rings {
        for s in 0..=segments {
            let (u, v) = (s as f32 / segments as f32, r as f32 / rings as f32);
            let (theta, phi) = (v * std::f32::consts::PI, u * std::f32::consts::TAU);
            let n = [theta.sin() * phi.cos(), theta.cos(), -theta.sin() * phi.sin()];
            m.p.push(n);
            m.n.push(n);
            m.t.push([u, v]);
        }
    }
    let at = |r: u32, s: u32| r * (segments + 1) + s;
    for r in 0..rings {
        for s in 0..segments {
            m.f.push([at(r, s), at(r + 1, s), at(r + 1, s + 1)]);
            m.f.push([at(r, s), at(r + 1, s + 1), at(r, s + 1)]);
        }
    }
    m
}

/// A bumpy grid in the xy plane whose u mirrors at its middle column (u = |2x − 1|), and
/// whose vertex normals lean with the bumps.
fn mirrored() -> Mesh {
    let mut m = Mesh {
        name: "mirrored",
        ..Mesh::default()
    };
    let (w, h) = (7u32, 5u32);
    for j in 0..h {
        for i in 0..w {
            let (x, y) = (i as f32 / (w - 1) as f32, j as f32 / (h - 1) as f32);
            let z = 0.1 * (3.0 * x).sin() * (2.0 * y).cos();
            m.p.push([x, y, z]);
            m.n.push(normalize([-0.3 * (3.0 * x).cos(), 0.2 * (2.0 * y).sin(), 1.0]));
            m.t.push([(2.0 * x - 1.0).abs(), 1.0 - y]);
        }
    }
    for j in 0..h - 1 {
        for i in 0..w - 1 {
            let a = j * w + i;
            m.f.push([a, a + 1, a + w + 1]);
            m.f.push([a, a + w + 1, a + w]);
        }
    }
    m
}

/// A jittered grid with random uvs (folds: faces of both orientations around a vertex),
/// faces whose uvs collapse to a point or a line (no derivatives), a repeated vertex, a
/// non-manifold edge and a degenerate face.
fn irregular() -> Mesh {
    let mut m = Mesh {
        name: "irregular",
        ..Mesh::default()
    };
    let mut rng = Rng(0x9e37_79b9);
    let w = 6u32;
    for j in 0..w {
        for i in 0..w {
            let (x, y) = (i as f32 + 0.3 * rng.next(), j as f32 + 0.3 * rng.next());
            m.p.push([x, y, 0.5 * rng.next()]);
            m.n.push(normalize([rng.next() - 0.5, rng.next() - 0.5, 2.0]));
            m.t.push([0.2 * x + 0.15 * rng.next(), 0.2 * y + 0.15 * rng.next()]);
        }
    }
    for j in 0..w - 1 {
        for i in 0..w - 1 {
            let a = j * w + i;
            m.f.push([a, a + 1, a + w + 1]);
            m.f.push([a, a + w + 1, a + w]);
        }
    }
    // Faces 10 and 11 share their uvs at one point, face 20's lie on a line.
    for v in m.f[10].iter().chain(&m.f[11]).copied().collect::<Vec<_>>() {
        m.t[v as usize] = [0.5, 0.5];
    }
    let [a, b, c] = m.f[20];
    let (ta, tb) = (m.t[a as usize], m.t[b as usize]);
    m.t[c as usize] = [2.0 * tb[0] - ta[0], 2.0 * tb[1] - ta[1]];
    // A copy of vertex 14 (same attributes) used by face 30; a third face on edge 0–1; a
    // face with two equal positions.
    let copy = m.p.len() as u32;
    m.p.push(m.p[14]);
    m.n.push(m.n[14]);
    m.t.push(m.t[14]);
    for k in 0..3 {
        if m.f[30][k] == 14 {
            m.f[30][k] = copy;
        }
    }
    let top = m.p.len() as u32;
    m.p.push([0.5, -0.5, 1.0]);
    m.n.push([0.0, -1.0, 0.0]);
    m.t.push([0.1, 0.9]);
    m.f.push([0, 1, top]);
    m.f.push([7, 8, 7]);
    m
}

/// A cube of 24 vertices: per-face normals and uvs covering each face.
fn cube() -> Mesh {
    let mut m = Mesh {
        name: "cube",
        ..Mesh::default()
    };
    let axes: [([f32; 3], [f32; 3], [f32; 3]); 6] = [
        ([1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]),
        ([-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]),
        ([0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]),
        ([0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        ([0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        ([0.0, 0.0, -1.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
    ];
    for (n, u, v) in axes {
        let base = m.p.len() as u32;
        for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            m.p.push(std::array::from_fn(|k| n[k] + su * u[k] + sv * v[k]));
            m.n.push(n);
            m.t.push([(su + 1.0) / 2.0, (1.0 - sv) / 2.0]);
        }
        m.f.push([base, base + 1, base + 2]);
        m.f.push([base, base + 2, base + 3]);
    }
    m
}

fn main() {
    println!("# MikkTSpace reference tangents: tools/mikktspace-reference (mikktspace 0.3.0).");
    println!("# mesh NAME | v px py pz nx ny nz u v (v down) | f a b c | t face corner x y z w");
    for mut m in [sphere(8, 12), mirrored(), irregular(), cube()] {
        m.tangents = vec![[[0.0; 4]; 3]; m.f.len()];
        assert!(mikktspace::generate_tangents(&mut m), "{}", m.name);
        println!("mesh {}", m.name);
        for k in 0..m.p.len() {
            let ([px, py, pz], [nx, ny, nz], [u, v]) = (m.p[k], m.n[k], m.t[k]);
            println!("v {px} {py} {pz} {nx} {ny} {nz} {u} {v}");
        }
        for [a, b, c] in &m.f {
            println!("f {a} {b} {c}");
        }
        for (f, corners) in m.tangents.iter().enumerate() {
            for (c, [x, y, z, w]) in corners.iter().enumerate() {
                println!("t {f} {c} {x} {y} {z} {w}");
            }
        }
    }
}
