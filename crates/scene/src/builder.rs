//! Collecting a scene's parts and validating them once.

use std::collections::{HashMap, HashSet};

use glam::{Affine3A, Vec3};
use strahl_geometry::Sphere;

use crate::error::finite3;
use crate::scene::MAX_PRIMITIVES;
use crate::{
    Camera, Environment, Light, Material, Object, ObjectDesc, Scene, SceneError, Shape, Texture,
    TextureId,
};

/// The largest diffuse reflectance a texture or vertex colour may produce: ρ stays below 1.
pub(crate) const MAX_DIFFUSE: f32 = 0.999;

/// Collects a scene's parts; [`SceneBuilder::build`] validates them all.
#[derive(Clone, Debug, Default)]
pub struct SceneBuilder {
    pub(crate) camera: Option<Camera>,
    pub(crate) materials: Vec<(String, Material)>,
    pub(crate) textures: Vec<(String, Texture)>,
    pub(crate) objects: Vec<ObjectDesc>,
    pub(crate) lights: Vec<Light>,
    pub(crate) background: Vec3,
    pub(crate) environment: Option<Environment>,
    pub(crate) ambient: Vec3,
}

impl SceneBuilder {
    /// Sets the camera (required).
    #[must_use]
    pub fn camera(mut self, camera: Camera) -> Self {
        self.camera = Some(camera);
        self
    }

    /// Defines a material under `name`.
    #[must_use]
    pub fn material(mut self, name: impl Into<String>, material: Material) -> Self {
        self.materials.push((name.into(), material));
        self
    }

    /// Adds a texture under `name` and returns its id, for [`Material::maps`].
    ///
    /// ```
    /// use strahl_scene::{Material, Texture, presets};
    /// use glam::{Vec3, Vec4};
    ///
    /// let mut b = presets::cornell_box().to_builder();
    /// let red = b.add_texture("red", Texture::constant(Vec4::new(1.0, 0.0, 0.0, 1.0)));
    /// let scene = b.material("painted", Material::diffuse(Vec3::splat(0.5)).with_diffuse_map(red)).build()?;
    /// assert_eq!(scene.textures()[0].0, "red");
    /// # Ok::<(), strahl_scene::SceneError>(())
    /// ```
    pub fn add_texture(&mut self, name: impl Into<String>, texture: Texture) -> TextureId {
        self.textures.push((name.into(), texture));
        TextureId(self.textures.len() as u32 - 1)
    }

    /// Adds an object.
    #[must_use]
    pub fn object(mut self, object: ObjectDesc) -> Self {
        self.objects.push(object);
        self
    }

    /// Keeps only the objects for which `keep` is true.
    #[must_use]
    pub fn retain_objects(mut self, keep: impl FnMut(&ObjectDesc) -> bool) -> Self {
        self.objects.retain(keep);
        self
    }

    /// Adds a point light.
    #[must_use]
    pub fn light(mut self, light: Light) -> Self {
        self.lights.push(light);
        self
    }

    /// Sets the background radiance (default black).
    #[must_use]
    pub fn background(mut self, radiance: Vec3) -> Self {
        self.background = radiance;
        self
    }

    /// Sets the environment (default none): the radiance escaping rays see, in place of the
    /// background, and a light (see [`crate::environment`]).
    #[must_use]
    pub fn environment(mut self, environment: Environment) -> Self {
        self.environment = Some(environment);
        self
    }

    /// Sets the ambient term (default zero).
    #[must_use]
    pub fn ambient(mut self, ambient: Vec3) -> Self {
        self.ambient = ambient;
        self
    }

    /// Validates everything and applies the objects' transforms. Zero-area triangles are
    /// dropped and counted ([`Scene::dropped_triangles`]).
    ///
    /// # Errors
    /// The first problem found: a missing or invalid camera, an invalid material or light, an
    /// object with an undefined material, a duplicate name, a face index out of range, a
    /// non-finite vertex, a sphere under a non-uniform scale, too many primitives, or no
    /// surface at all ([`SceneError::Empty`]).
    pub fn build(self) -> Result<Scene, SceneError> {
        let camera = self
            .camera
            .ok_or_else(|| SceneError::Camera("no camera".into()))?;
        camera.validate()?;
        let mut material_index = HashMap::with_capacity(self.materials.len());
        for (i, (name, m)) in self.materials.iter().enumerate() {
            m.validate(name)?;
            if let Some(id) = m
                .maps
                .iter()
                .find(|id| id.0 as usize >= self.textures.len())
            {
                return Err(SceneError::UnknownTexture {
                    material: name.clone(),
                    index: id.0,
                    textures: self.textures.len(),
                });
            }
            if material_index.insert(name.as_str(), i).is_some() {
                return Err(SceneError::DuplicateName {
                    kind: "material",
                    name: name.clone(),
                });
            }
        }
        for (i, l) in self.lights.iter().enumerate() {
            l.validate(i)?;
        }
        finite3(|| "background".into(), self.background)?;
        if let Some(e) = &self.environment {
            e.validate()?;
        }
        finite3(|| "ambient".into(), self.ambient)?;
        let mut objects = Vec::with_capacity(self.objects.len());
        let mut dropped = 0;
        let mut repaired = 0;
        let mut total = 0usize;
        let mut names = HashSet::with_capacity(self.objects.len());
        for d in &self.objects {
            if !names.insert(d.name.as_str()) {
                return Err(SceneError::DuplicateName {
                    kind: "object",
                    name: d.name.clone(),
                });
            }
            let material = *material_index.get(d.material.as_str()).ok_or_else(|| {
                SceneError::UnknownMaterial {
                    object: d.name.clone(),
                    material: d.material.clone(),
                }
            })?;
            let (mut shape, removed, fixed) = place(d)?;
            // A normal map needs tangents: made where the mesh has none.
            if let Shape::Mesh(m) = &mut shape {
                if self.materials[material].1.maps.normal.is_some() {
                    *m = std::mem::take(m).with_generated_tangents();
                }
            }
            dropped += removed;
            repaired += fixed;
            finite3(|| format!("object `{}`: motion", d.name), d.motion)?;
            let object = Object {
                name: d.name.clone(),
                shape,
                material,
                motion: d.motion,
            };
            total += object.primitive_count();
            if total > MAX_PRIMITIVES {
                return Err(SceneError::TooLarge {
                    what: "primitives".into(),
                    value: total as u64,
                    limit: MAX_PRIMITIVES as u64,
                });
            }
            objects.push(object);
        }
        if total == 0 {
            return Err(SceneError::Empty);
        }
        let mut scene = Scene {
            camera,
            materials: self.materials,
            textures: self.textures,
            objects,
            lights: self.lights,
            background: self.background,
            environment: self.environment,
            ambient: self.ambient,
            dropped_triangles: dropped,
            repaired_normals: repaired,
            textured: false,
            cutouts: false,
        };
        scene.textured = scene.find_textured();
        scene.cutouts = scene.find_cutouts();
        Ok(scene)
    }
}

/// The shape in world coordinates, how many degenerate faces were dropped and how many bad
/// shading normals were repaired.
fn place(d: &ObjectDesc) -> Result<(Shape, usize, usize), SceneError> {
    let t: &Affine3A = &d.transform;
    if !t.is_finite() || t.matrix3.determinant() == 0.0 {
        return Err(SceneError::BadTransform {
            object: d.name.clone(),
            reason: "the transform is singular or not finite",
        });
    }
    match &d.shape {
        Shape::Sphere(s) => {
            finite3(|| format!("object `{}`: sphere center", d.name), s.center)?;
            if !(s.radius > 0.0 && s.radius.is_finite()) {
                return Err(SceneError::OutOfRange {
                    what: format!("object `{}`: sphere radius", d.name),
                    value: s.radius,
                    range: "(0, ∞)",
                });
            }
            let m = t.matrix3;
            let (a, b, c) = (m.x_axis.length(), m.y_axis.length(), m.z_axis.length());
            let ortho = m.x_axis.dot(m.y_axis).abs()
                + m.y_axis.dot(m.z_axis).abs()
                + m.z_axis.dot(m.x_axis).abs();
            if (a - b).abs() > 1e-5 * a || (a - c).abs() > 1e-5 * a || ortho > 1e-5 * a * a {
                return Err(SceneError::BadTransform {
                    object: d.name.clone(),
                    reason: "an analytic sphere takes only uniform scales, rotations and translations",
                });
            }
            Ok((
                Shape::Sphere(Sphere::new(t.transform_point3(s.center), s.radius * a)),
                0,
                0,
            ))
        }
        Shape::Mesh(mesh) => {
            for (f, face) in mesh.indices.iter().enumerate() {
                if let Some(&index) = face.iter().find(|&&i| i as usize >= mesh.positions.len()) {
                    return Err(SceneError::BadIndex {
                        object: d.name.clone(),
                        face: f,
                        index,
                        vertices: mesh.positions.len(),
                    });
                }
            }
            for (k, &p) in mesh.positions.iter().enumerate() {
                finite3(|| format!("object `{}`: vertex {k}", d.name), p)?;
            }
            let mut world = mesh.transformed(t);
            let repaired = world.check_attributes(&d.name)?;
            let keep: Vec<[u32; 3]> = (0..world.len())
                .filter(|&f| !world.triangle(f).is_degenerate())
                .map(|f| world.indices[f])
                .collect();
            let dropped = world.len() - keep.len();
            world.indices = keep;
            Ok((Shape::Mesh(world), dropped, repaired))
        }
    }
}
