//! Objects: triangle meshes and analytic spheres, placed by an affine transform, moving
//! linearly over the shutter interval.

use glam::{Affine3A, Vec3};
use strahl_geometry::{Sphere, Triangle};

/// An indexed triangle mesh in the object's own coordinates.
///
/// ```
/// use strahl_scene::Mesh;
/// use glam::Vec3;
///
/// let quad = Mesh::new(vec![Vec3::ZERO, Vec3::X, Vec3::ONE, Vec3::Y], vec![[0, 1, 2], [0, 2, 3]]);
/// assert_eq!(quad.triangle(1).v2, Vec3::Y);
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Faces: three indices into `positions`, counter-clockwise seen from the side the surface
    /// faces (its geometric normal).
    pub indices: Vec<[u32; 3]>,
}

impl Mesh {
    /// The mesh of `positions` and `indices`.
    #[must_use]
    pub fn new(positions: Vec<Vec3>, indices: Vec<[u32; 3]>) -> Self {
        Self { positions, indices }
    }

    /// A mesh of separate triangles (three vertices each, no sharing).
    #[must_use]
    pub fn from_triangles(triangles: &[Triangle]) -> Self {
        let positions = triangles.iter().flat_map(|t| [t.v0, t.v1, t.v2]).collect();
        let indices = (0..triangles.len() as u32)
            .map(|i| [3 * i, 3 * i + 1, 3 * i + 2])
            .collect();
        Self { positions, indices }
    }

    /// Face `face` as a triangle.
    ///
    /// # Panics
    /// If `face` or one of its indices is out of range.
    #[must_use]
    pub fn triangle(&self, face: usize) -> Triangle {
        let [a, b, c] = self.indices[face];
        let p = |i: u32| self.positions[i as usize];
        Triangle::new(p(a), p(b), p(c))
    }

    /// The number of faces.
    #[must_use]
    pub fn len(&self) -> usize {
        self.indices.len()
    }

    /// Whether the mesh has no faces.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.indices.is_empty()
    }

    /// The total area of the faces.
    #[must_use]
    pub fn area(&self) -> f32 {
        (0..self.len())
            .map(|f| f64::from(self.triangle(f).area()))
            .sum::<f64>() as f32
    }

    /// The mesh with `transform` applied to every vertex.
    #[must_use]
    pub fn transformed(&self, transform: &Affine3A) -> Self {
        let positions = self
            .positions
            .iter()
            .map(|&p| transform.transform_point3(p))
            .collect();
        // A mirroring transform reverses the winding; keep the faces facing their side.
        let flip = transform.matrix3.determinant() < 0.0;
        let indices = self
            .indices
            .iter()
            .map(|&[a, b, c]| if flip { [a, c, b] } else { [a, b, c] })
            .collect();
        Self { positions, indices }
    }
}

/// The geometry of an object.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A triangle mesh.
    Mesh(Mesh),
    /// An analytic sphere.
    Sphere(Sphere),
}

/// An object of the scene: a named shape in world coordinates with a material and a motion.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// Unique within the scene.
    pub name: String,
    /// The geometry, in world coordinates (transforms are applied when the scene is built).
    pub shape: Shape,
    /// Index into [`crate::Scene::materials`].
    pub material: usize,
    /// The displacement from shutter open to shutter close (linear motion).
    pub motion: Vec3,
}

impl Object {
    /// The surface area.
    #[must_use]
    pub fn area(&self) -> f32 {
        match &self.shape {
            Shape::Mesh(m) => m.area(),
            Shape::Sphere(s) => s.area(),
        }
    }

    /// The number of primitives the object contributes (faces, or 1 for a sphere).
    #[must_use]
    pub fn primitive_count(&self) -> usize {
        match &self.shape {
            Shape::Mesh(m) => m.len(),
            Shape::Sphere(_) => 1,
        }
    }
}

/// An object as given to [`crate::SceneBuilder::object`]: geometry in its own coordinates, a
/// material by name, a transform and a motion.
///
/// ```
/// use strahl_scene::ObjectDesc;
/// use glam::{Affine3A, Vec3};
///
/// let ball = ObjectDesc::sphere("ball", Vec3::ZERO, 1.0, "glass")
///     .transformed(Affine3A::from_translation(Vec3::new(0.0, 1.0, 0.0)))
///     .moving(Vec3::new(0.5, 0.0, 0.0));
/// assert_eq!(ball.motion, Vec3::new(0.5, 0.0, 0.0));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectDesc {
    /// Unique within the scene.
    pub name: String,
    /// The geometry in object coordinates.
    pub shape: Shape,
    /// The material's name.
    pub material: String,
    /// Object to world.
    pub transform: Affine3A,
    /// World-space displacement over the shutter interval.
    pub motion: Vec3,
}

impl ObjectDesc {
    /// A mesh object.
    #[must_use]
    pub fn mesh(name: impl Into<String>, mesh: Mesh, material: impl Into<String>) -> Self {
        Self::new(name, Shape::Mesh(mesh), material)
    }

    /// A sphere object.
    #[must_use]
    pub fn sphere(
        name: impl Into<String>,
        center: Vec3,
        radius: f32,
        material: impl Into<String>,
    ) -> Self {
        Self::new(name, Shape::Sphere(Sphere::new(center, radius)), material)
    }

    fn new(name: impl Into<String>, shape: Shape, material: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            shape,
            material: material.into(),
            transform: Affine3A::IDENTITY,
            motion: Vec3::ZERO,
        }
    }

    /// The same object placed by `transform` (applied after any earlier one).
    #[must_use]
    pub fn transformed(self, transform: Affine3A) -> Self {
        Self {
            transform: transform * self.transform,
            ..self
        }
    }

    /// The same object moving by `motion` over the shutter interval.
    #[must_use]
    pub fn moving(self, motion: Vec3) -> Self {
        Self { motion, ..self }
    }
}
