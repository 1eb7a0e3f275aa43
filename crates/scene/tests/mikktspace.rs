//! `Mesh::with_generated_tangents` is MikkTSpace: every corner's tangent equals, bit for bit,
//! the one the reference implementation computes (`tests/data/mikktspace.txt`, written by
//! `tools/mikktspace-reference` from the `mikktspace` crate, a translation of
//! `mikktspace.c`), on a UV sphere (seams, degenerate pole faces), a mirrored uv layout, an
//! irregular mesh (uv folds, faces without derivatives, a repeated vertex, a non-manifold
//! edge, a degenerate face) and a cube. And on a plane with an affine uv map the tangent is
//! the map's exact ∂p/∂u.

use glam::{Mat2, Vec2, Vec3, Vec4};
use strahl_scene::Mesh;

/// A mesh of the data file and the reference tangents of its corners.
struct Case {
    name: String,
    mesh: Mesh,
    tangents: Vec<[Vec4; 3]>,
}

fn cases() -> Vec<Case> {
    let text = include_str!("data/mikktspace.txt");
    let mut cases: Vec<Case> = Vec::new();
    for line in text.lines().filter(|l| !l.starts_with('#')) {
        let mut words = line.split_whitespace();
        let kind = words.next().unwrap();
        if kind == "mesh" {
            cases.push(Case {
                name: words.next().unwrap().into(),
                mesh: Mesh::default(),
                tangents: Vec::new(),
            });
            continue;
        }
        let numbers: Vec<f32> = words.map(|w| w.parse().unwrap()).collect();
        let case = cases.last_mut().unwrap();
        let m = &mut case.mesh;
        match kind {
            "v" => {
                m.positions.push(Vec3::from_slice(&numbers[0..3]));
                m.normals.push(Vec3::from_slice(&numbers[3..6]));
                m.uvs.push(Vec2::from_slice(&numbers[6..8]));
            }
            "f" => m.indices.push(std::array::from_fn(|k| numbers[k] as u32)),
            "t" => {
                let (f, c) = (numbers[0] as usize, numbers[1] as usize);
                if case.tangents.len() <= f {
                    case.tangents.resize(f + 1, [Vec4::ZERO; 3]);
                }
                case.tangents[f][c] = Vec4::from_slice(&numbers[2..6]);
            }
            _ => panic!("unknown line {line}"),
        }
    }
    cases
}

#[test]
fn every_corner_matches_the_reference_implementation() {
    let cases = cases();
    assert_eq!(cases.len(), 4);
    for case in cases {
        let name = &case.name;
        let out = case.mesh.clone().with_generated_tangents();
        assert_eq!(out.indices.len(), case.mesh.indices.len(), "{name}");
        assert_eq!(out.tangents.len(), out.positions.len(), "{name}");
        let mut mirrored = 0;
        for (f, (face, corners)) in out.indices.iter().zip(&case.tangents).enumerate() {
            for c in 0..3 {
                let (v, original) = (face[c] as usize, case.mesh.indices[f][c] as usize);
                // A split vertex keeps the original's attributes.
                assert_eq!(out.positions[v], case.mesh.positions[original], "{name}");
                assert_eq!(out.normals[v], case.mesh.normals[original], "{name}");
                assert_eq!(out.uvs[v], case.mesh.uvs[original], "{name}");
                assert_eq!(
                    out.tangents[v], corners[c],
                    "{name}: face {f} corner {c} (vertex {original})"
                );
                let [a, b, d] = case.mesh.indices[f].map(|i| case.mesh.positions[i as usize]);
                let degenerate = a == b || b == d || a == d;
                // On the sphere and the cube only a pole's degenerate face, at a vertex no
                // other face uses, has the reference's default frame (x, w = −1).
                mirrored += usize::from(corners[c].w < 0.0 && !degenerate);
            }
        }
        // The layouts that mirror have faces of both handednesses; their shared vertices split.
        let split = out.positions.len() - case.mesh.positions.len();
        match name.as_str() {
            "mirrored" | "irregular" => {
                assert!(mirrored > 0 && split > 0, "{name}: {mirrored} {split}")
            }
            "cube" | "uv_sphere" => assert_eq!((mirrored, split), (0, 0), "{name}"),
            _ => {}
        }
    }
}

#[test]
fn an_affine_uv_map_gives_its_exact_derivative() {
    // A plane tilted out of xy, its uv an affine map of the plane's coordinates (x, y) ↦
    // M (x, y) + c, one map with det M > 0 and one that mirrors (det M < 0).
    let (e1, e2) = (Vec3::new(1.0, 0.0, 0.5).normalize(), Vec3::Y);
    let normal = e1.cross(e2);
    for m in [
        Mat2::from_cols_array(&[0.8, 0.3, -0.2, 0.6]),
        Mat2::from_cols_array(&[-0.5, 0.4, 0.3, 0.7]),
    ] {
        let c = Vec2::new(0.1, 0.2);
        let (mut positions, mut uvs) = (Vec::new(), Vec::new());
        for j in 0..4 {
            for i in 0..4 {
                // A jittered grid, so faces differ in shape and angle.
                let xy = Vec2::new(i as f32 + 0.1 * ((i * j) % 3) as f32, j as f32);
                positions.push(e1 * xy.x + e2 * xy.y);
                uvs.push(m * xy + c);
            }
        }
        let indices = (0..3)
            .flat_map(|j| (0..3).map(move |i| j * 4 + i))
            .flat_map(|a| [[a, a + 1, a + 5], [a, a + 5, a + 4]])
            .collect();
        let mesh = Mesh::new(positions, indices)
            .with_normals(vec![normal; 16])
            .with_uvs(uvs)
            .with_generated_tangents();
        // With v' = 1 − v: p = e₁ x + e₂ y and (u, v') = (M (x, y) + c) flipped, so ∂p/∂u =
        // [e₁ e₂] (M⁻¹ column 0); the handedness is the sign of the flipped map's determinant.
        let inverse = m.inverse();
        let dpdu = (e1 * inverse.x_axis.x + e2 * inverse.x_axis.y).normalize();
        let w = -m.determinant().signum();
        assert_eq!(mesh.positions.len(), 16, "no vertex splits on a plane");
        for t in &mesh.tangents {
            assert!((t.truncate() - dpdu).length() < 1e-6, "{t} against {dpdu}");
            assert_eq!(t.w, w);
        }
    }
}
