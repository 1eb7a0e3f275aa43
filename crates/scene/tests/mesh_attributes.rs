//! Vertex attributes through transforms: normals by the inverse transpose (an ellipsoid's
//! exact normals from a sphere's), tangents by the matrix, a mirror keeping the facing, and
//! the attributes interpolated as the barycentrics say.

use glam::{Affine3A, Mat3, Vec2, Vec3, Vec4};
use strahl_scene::{Camera, Material, Mesh, ObjectDesc, Scene, Shape};

fn octahedron() -> Mesh {
    let p = vec![
        Vec3::X,
        Vec3::Y,
        Vec3::Z,
        Vec3::NEG_X,
        Vec3::NEG_Y,
        Vec3::NEG_Z,
    ];
    let faces = vec![
        [0, 1, 2],
        [1, 3, 2],
        [3, 4, 2],
        [4, 0, 2],
        [1, 0, 5],
        [3, 1, 5],
        [4, 3, 5],
        [0, 4, 5],
    ];
    let uvs = p.iter().map(|v| Vec2::new(v.x, v.y) * 0.5 + 0.5).collect();
    let tangents = p
        .iter()
        .map(|v| v.cross(Vec3::Z).normalize_or(Vec3::X).extend(1.0))
        .collect();
    Mesh::new(p.clone(), faces)
        .with_normals(p)
        .with_uvs(uvs)
        .with_colors(vec![Vec4::ONE; 6])
        .with_tangents(tangents)
}

fn placed(t: Affine3A) -> Mesh {
    let s = Scene::builder()
        .camera(Camera::new(
            Vec3::new(0.0, 0.0, -9.0),
            Vec3::ZERO,
            Vec3::Y,
            40.0,
            8,
            8,
        ))
        .material("m", Material::diffuse(Vec3::splat(0.5)))
        .object(ObjectDesc::mesh("o", octahedron(), "m").transformed(t))
        .build()
        .unwrap();
    match &s.objects()[0].shape {
        Shape::Mesh(m) => m.clone(),
        Shape::Sphere(_) => unreachable!(),
    }
}

/// The unit sphere's normal at p is p; under x ↦ M x the surface is the ellipsoid
/// |M⁻¹ y| = 1, whose normal at y = M p is ∇|M⁻¹ y|² ∝ M⁻ᵀ M⁻¹ y = M⁻ᵀ p.
#[test]
fn normals_follow_the_inverse_transpose_and_tangents_the_matrix() {
    let m = Mat3::from_cols(
        Vec3::new(2.0, 0.0, 0.0),
        Vec3::new(0.5, 0.5, 0.0),
        Vec3::new(0.0, 0.0, 3.0),
    );
    let t = Affine3A::from_mat3_translation(m, Vec3::new(1.0, 2.0, 3.0));
    let mesh = placed(t);
    let inv_t = m.inverse().transpose();
    for (k, p) in octahedron().positions.iter().enumerate() {
        let expected = (inv_t * *p).normalize();
        assert!((mesh.normals[k] - expected).length() < 1e-6, "vertex {k}");
        let tangent = octahedron().tangents[k];
        let mapped = (m * tangent.truncate()).normalize();
        assert!(
            (mesh.tangents[k].truncate() - mapped).length() < 1e-6 && mesh.tangents[k].w == 1.0
        );
        // A tangent stays in the tangent plane: orthogonal to the normal.
        assert!(
            mesh.normals[k].dot(mesh.tangents[k].truncate()).abs() < 1e-6,
            "vertex {k}"
        );
        assert_eq!(mesh.uvs[k], octahedron().uvs[k]);
    }
}

/// A mirror reverses the winding: the geometric normal of each face and its vertex normals
/// stay on the same side (outward), and the tangents' handedness flips.
#[test]
fn a_mirror_keeps_normals_on_the_faces_side() {
    let mesh = placed(Affine3A::from_scale(Vec3::new(-1.0, 1.0, 1.0)));
    for f in 0..mesh.len() {
        let n = mesh.triangle(f).normal().unwrap();
        let centroid = mesh.triangle(f).centroid();
        assert!(n.dot(centroid) > 0.0, "face {f} turned inward");
        let b = Vec3::splat(1.0 / 3.0);
        assert!(mesh.shading_normal(f, b).unwrap().dot(n) > 0.5, "face {f}");
    }
    assert!(mesh.tangents.iter().all(|t| t.w == -1.0));
}

/// Interpolation: at barycentrics b the attribute is b₀ a₀ + b₁ a₁ + b₂ a₂ (normals then
/// normalised).
#[test]
fn attributes_interpolate_with_the_barycentrics() {
    let mesh = octahedron();
    let b = Vec3::new(0.2, 0.3, 0.5);
    let [i, j, k] = mesh.indices[0].map(|v| v as usize);
    let uv = mesh.uvs[i] * b.x + mesh.uvs[j] * b.y + mesh.uvs[k] * b.z;
    assert_eq!(mesh.uv(0, b), Some(uv));
    let n = (mesh.normals[i] * b.x + mesh.normals[j] * b.y + mesh.normals[k] * b.z).normalize();
    assert!((mesh.shading_normal(0, b).unwrap() - n).length() < 1e-7);
}
