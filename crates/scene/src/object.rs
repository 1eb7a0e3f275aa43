//! Objects: triangle meshes and analytic spheres, placed by an affine transform, moving
//! linearly over the shutter interval.

use glam::{Affine3A, Vec2, Vec3, Vec4};
use strahl_geometry::Sphere;

use crate::Mesh;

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

    /// The shading attributes at a hit of the object's primitive `face` (0 for a sphere) with
    /// the hit's surface parameters `uv` ([`strahl_geometry::Hit::uv`]).
    ///
    /// A mesh interpolates its vertex attributes with the barycentrics (see [`Mesh`]); a sphere
    /// has no shading normal (its geometric normal is exact) and its texture coordinates are
    /// the hit's `(φ/2π, θ/π)`.
    ///
    /// # Panics
    /// If `face` is out of range.
    #[must_use]
    pub fn attributes(&self, face: usize, uv: Vec2) -> Attributes {
        match &self.shape {
            Shape::Mesh(m) => {
                let b = Vec3::new(1.0 - uv.x - uv.y, uv.x, uv.y);
                Attributes {
                    normal: m.shading_normal(face, b),
                    uv: m.uv(face, b),
                    color: m.color(face, b),
                }
            }
            Shape::Sphere(_) => Attributes {
                normal: None,
                uv: Some(uv),
                color: None,
            },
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

/// What a surface point carries beyond its geometry ([`Object::attributes`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Attributes {
    /// The interpolated unit shading normal, on the geometric normal's side; `None` where the
    /// geometric normal shades.
    pub normal: Option<Vec3>,
    /// Texture coordinates (u right, v down).
    pub uv: Option<Vec2>,
    /// The interpolated linear RGBA vertex colour.
    pub color: Option<Vec4>,
}

/// An object as given to [`crate::SceneBuilder::object`]: geometry in its own coordinates, a
/// material by name, a transform and a motion.
///
/// ```
/// use strahl_scene::ObjectDesc;
/// use glam::{Affine3A, Vec2, Vec3, Vec4};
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
