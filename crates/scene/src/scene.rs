//! The scene: camera, materials, objects and lights, built and validated in one place.

use std::collections::{HashMap, HashSet};

use glam::{Affine3A, Vec3};
use strahl_geometry::{Primitive, Sphere, SurfacePoint};

use crate::error::finite3;
use crate::{
    Camera, Light, LightUse, Material, Mesh, Object, ObjectDesc, PointSource, SceneError, Shape,
    Unlit,
};

/// The largest number of primitives a scene may hold (2²⁸).
pub const MAX_PRIMITIVES: usize = 1 << 28;

/// What a scene needs from a renderer, so that renderers can skip the rest ("skip what a
/// scene does not need": no lens samples without an aperture, no time samples without motion,
/// no refraction rays without transparency).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Features {
    /// Some material transmits light.
    pub transparency: bool,
    /// Some material spreads its mirror or transmission rays over a lobe.
    pub gloss: bool,
    /// Some object emits light (area lights to sample).
    pub area_lights: bool,
    /// The camera has a lens aperture.
    pub aperture: bool,
    /// Some object or the camera moves (rays sample the shutter when it is open over an
    /// interval).
    pub motion: bool,
}

/// A validated scene. Build one with [`Scene::builder`], load one with `strahl-io`, or take
/// the built-in [`crate::presets::cornell_box`].
///
/// ```
/// use strahl_scene::{Camera, Light, Material, Mesh, ObjectDesc, Scene};
/// use glam::Vec3;
///
/// let floor = Mesh::new(
///     vec![Vec3::new(-1.0, 0.0, -1.0), Vec3::new(1.0, 0.0, -1.0), Vec3::new(1.0, 0.0, 1.0), Vec3::new(-1.0, 0.0, 1.0)],
///     vec![[0, 2, 1], [0, 3, 2]],
/// );
/// let scene = Scene::builder()
///     .camera(Camera::new(Vec3::new(0.0, 1.0, -3.0), Vec3::ZERO, Vec3::Y, 45.0, 64, 48))
///     .material("grey", Material::diffuse(Vec3::splat(0.5)))
///     .object(ObjectDesc::mesh("floor", floor, "grey"))
///     .object(ObjectDesc::sphere("ball", Vec3::new(0.0, 0.5, 0.0), 0.5, "grey"))
///     .light(Light::point(Vec3::new(0.0, 3.0, 0.0), Vec3::splat(10.0)))
///     .build()?;
/// assert_eq!(scene.primitive_count(), 3);
/// assert!(!scene.features().area_lights);
/// # Ok::<(), strahl_scene::SceneError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    camera: Camera,
    materials: Vec<(String, Material)>,
    objects: Vec<Object>,
    lights: Vec<Light>,
    background: Vec3,
    ambient: Vec3,
    dropped_triangles: usize,
}

impl Scene {
    /// An empty builder.
    #[must_use]
    pub fn builder() -> SceneBuilder {
        SceneBuilder::default()
    }

    /// A builder holding everything of this scene (objects in world coordinates), to extend
    /// or change it and build again, e.g. a preset with objects added.
    ///
    /// ```
    /// use strahl_scene::{Material, ObjectDesc, presets};
    /// use glam::Vec3;
    ///
    /// let with_ball = presets::cornell_box()
    ///     .to_builder()
    ///     .retain_objects(|o| o.name != "tall_block")
    ///     .material("mirror", Material::default().with_mirror(Vec3::splat(0.9)))
    ///     .object(ObjectDesc::sphere("ball", Vec3::new(370.0, 90.0, 350.0), 90.0, "mirror"))
    ///     .build()?;
    /// assert_eq!(with_ball.primitive_count(), 38 - 10 + 1);
    /// # Ok::<(), strahl_scene::SceneError>(())
    /// ```
    #[must_use]
    pub fn to_builder(&self) -> SceneBuilder {
        let objects = self
            .objects
            .iter()
            .map(|o| ObjectDesc {
                name: o.name.clone(),
                shape: o.shape.clone(),
                material: self.materials[o.material].0.clone(),
                transform: Affine3A::IDENTITY,
                motion: o.motion,
            })
            .collect();
        SceneBuilder {
            camera: Some(self.camera),
            materials: self.materials.clone(),
            objects,
            lights: self.lights.clone(),
            background: self.background,
            ambient: self.ambient,
        }
    }

    /// The camera.
    #[must_use]
    pub fn camera(&self) -> &Camera {
        &self.camera
    }

    /// The same scene seen through another camera.
    ///
    /// # Errors
    /// If the camera is invalid.
    pub fn with_camera(mut self, camera: Camera) -> Result<Self, SceneError> {
        camera.validate()?;
        self.camera = camera;
        Ok(self)
    }

    /// The same scene rendered at `width` × `height` pixels (the camera's
    /// [`Camera::with_resolution`]).
    ///
    /// ```
    /// let scene = strahl_scene::presets::cornell_box().with_resolution(64, 48)?;
    /// assert_eq!((scene.camera().width(), scene.camera().height()), (64, 48));
    /// # Ok::<(), strahl_scene::SceneError>(())
    /// ```
    ///
    /// # Errors
    /// [`SceneError`] if the size is 0 or above [`crate::MAX_RESOLUTION`].
    pub fn with_resolution(self, width: u32, height: u32) -> Result<Self, SceneError> {
        let camera = self.camera.with_resolution(width, height);
        self.with_camera(camera)
    }

    /// The named materials, in definition order; objects refer to them by index.
    #[must_use]
    pub fn materials(&self) -> &[(String, Material)] {
        &self.materials
    }

    /// The material of index `index`.
    ///
    /// # Panics
    /// If `index` is out of range.
    #[must_use]
    pub fn material(&self, index: usize) -> &Material {
        &self.materials[index].1
    }

    /// The objects, in definition order.
    #[must_use]
    pub fn objects(&self) -> &[Object] {
        &self.objects
    }

    /// The object named `name`.
    #[must_use]
    pub fn object(&self, name: &str) -> Option<&Object> {
        self.objects.iter().find(|o| o.name == name)
    }

    /// The point lights.
    #[must_use]
    pub fn lights(&self) -> &[Light] {
        &self.lights
    }

    /// The indices of the objects whose material emits: the area lights.
    #[must_use]
    pub fn area_lights(&self) -> Vec<usize> {
        (0..self.objects.len())
            .filter(|&i| self.material(self.objects[i].material).is_emissive())
            .collect()
    }

    /// Every light as a point ([`PointSource`]): the point lights, then the emitting objects
    /// ([`Scene::area_lights`]) in the lecture's approximation, a point at the centroid with
    /// the emitter's radiant intensity. The Whitted tracer and the rasterizer light with these.
    ///
    /// ```
    /// use glam::Vec3;
    /// use strahl_scene::{PointSource, presets};
    ///
    /// let scene = presets::cornell_box();
    /// let sources = scene.point_sources();
    /// assert_eq!(sources.len(), 1); // the ceiling light
    /// // It shines down (L_e · A toward −y), not up.
    /// assert!(sources[0].intensity(-Vec3::Y).x > 0.0);
    /// assert_eq!(sources[0].intensity(Vec3::Y), Vec3::ZERO);
    /// assert!(matches!(sources[0], PointSource::Emitter { .. }));
    /// ```
    #[must_use]
    pub fn point_sources(&self) -> Vec<PointSource> {
        let mut sources: Vec<PointSource> = self
            .lights
            .iter()
            .map(|l| match *l {
                Light::Point {
                    position,
                    intensity,
                } => PointSource::Point {
                    position,
                    intensity,
                },
            })
            .collect();
        for object in self.area_lights() {
            let radiance = self.material(self.objects[object].material).emission;
            sources.push(match &self.objects[object].shape {
                Shape::Sphere(s) => PointSource::Emitter {
                    object,
                    at: SurfacePoint {
                        point: s.center,
                        normal: Vec3::ZERO,
                        magnitude: s.center.abs().max_element() + s.radius,
                    },
                    radiance,
                    facets: Vec::new(),
                    sphere_area: std::f32::consts::PI * s.radius * s.radius,
                },
                Shape::Mesh(m) => {
                    let (mut centroid, mut normal, mut area) = (Vec3::ZERO, Vec3::ZERO, 0.0f32);
                    let mut facets = Vec::with_capacity(m.len());
                    let mut magnitude = 0.0f32;
                    for f in 0..m.len() {
                        let t = m.triangle(f);
                        let a = t.area();
                        centroid += a * t.centroid();
                        normal += t.cross() * 0.5;
                        area += a;
                        facets.push((t.normal().unwrap_or(Vec3::ZERO), a));
                        let b = t.aabb();
                        magnitude = magnitude.max(b.min.abs().max(b.max.abs()).max_element());
                    }
                    PointSource::Emitter {
                        object,
                        at: SurfacePoint {
                            point: centroid / area.max(f32::MIN_POSITIVE),
                            normal: normal.normalize_or_zero(),
                            magnitude,
                        },
                        radiance,
                        facets,
                        sphere_area: 0.0,
                    }
                }
            });
        }
        sources
    }

    /// Whether a renderer that uses the lights `uses` renders this scene without light
    /// ([`Unlit`]), and why; `None` if it has light to render with.
    ///
    /// ```
    /// use glam::Vec3;
    /// use strahl_scene::{LightUse, Light, Unlit, presets};
    ///
    /// let lit = presets::cornell_box();
    /// assert_eq!(lit.unlit(LightUse::All), None);
    /// let dark = lit.to_builder().retain_objects(|o| o.name != "light").build()?;
    /// assert_eq!(dark.unlit(LightUse::All), Some(Unlit::NoLight));
    /// let points = dark.to_builder().light(Light::point(Vec3::splat(270.0), Vec3::ONE)).build()?;
    /// assert_eq!(points.unlit(LightUse::All), None);
    /// assert_eq!(points.unlit(LightUse::Emitters), Some(Unlit::PointLightsOnly { count: 1 }));
    /// # Ok::<(), strahl_scene::SceneError>(())
    /// ```
    #[must_use]
    pub fn unlit(&self, uses: LightUse) -> Option<Unlit> {
        if self.features().area_lights {
            return None;
        }
        match uses {
            LightUse::All if !self.lights.is_empty() || self.ambient.max_element() > 0.0 => None,
            LightUse::Emitters if !self.lights.is_empty() => Some(Unlit::PointLightsOnly {
                count: self.lights.len(),
            }),
            LightUse::All | LightUse::Emitters => Some(Unlit::NoLight),
        }
    }

    /// Radiance of rays that hit nothing.
    #[must_use]
    pub fn background(&self) -> Vec3 {
        self.background
    }

    /// The classic ambient term, added as `ambient · diffuse` at every hit.
    #[must_use]
    pub fn ambient(&self) -> Vec3 {
        self.ambient
    }

    /// How many zero-area triangles were dropped while building (they could never be hit, and
    /// have no normal). Dropping is a warning, not an error; loaders report the count.
    #[must_use]
    pub fn dropped_triangles(&self) -> usize {
        self.dropped_triangles
    }

    /// The bounding box of all objects (at shutter open and close).
    #[must_use]
    pub fn bounds(&self) -> strahl_geometry::Aabb {
        let (prims, _, motion) = self.primitives();
        prims
            .iter()
            .zip(&motion)
            .fold(strahl_geometry::Aabb::EMPTY, |b, (p, m)| {
                let a = p.aabb();
                b.union(a)
                    .union(strahl_geometry::Aabb::new(a.min + *m, a.max + *m))
            })
    }

    /// The total number of primitives (faces and spheres).
    #[must_use]
    pub fn primitive_count(&self) -> usize {
        self.objects.iter().map(Object::primitive_count).sum()
    }

    /// What the scene needs from a renderer.
    #[must_use]
    pub fn features(&self) -> Features {
        let used =
            |f: fn(&Material) -> bool| self.objects.iter().any(|o| f(self.material(o.material)));
        let moving =
            self.camera.motion != Vec3::ZERO || self.objects.iter().any(|o| o.motion != Vec3::ZERO);
        Features {
            transparency: used(Material::is_transparent),
            gloss: used(Material::is_glossy),
            area_lights: used(Material::is_emissive),
            aperture: self.camera.is_thin_lens(),
            motion: moving,
        }
    }

    /// The scene's primitives for an accelerator, with the object each came from and its
    /// motion: `(primitives, objects, motion)`, three vectors of equal length.
    #[must_use]
    pub fn primitives(&self) -> (Vec<Primitive>, Vec<u32>, Vec<Vec3>) {
        let n = self.primitive_count();
        let (mut prims, mut owner, mut motion) = (
            Vec::with_capacity(n),
            Vec::with_capacity(n),
            Vec::with_capacity(n),
        );
        for (i, o) in self.objects.iter().enumerate() {
            match &o.shape {
                Shape::Mesh(m) => {
                    prims.extend((0..m.len()).map(|f| Primitive::Triangle(m.triangle(f))))
                }
                Shape::Sphere(s) => prims.push(Primitive::Sphere(*s)),
            }
            owner.resize(prims.len(), i as u32);
            motion.resize(prims.len(), o.motion);
        }
        (prims, owner, motion)
    }
}

/// Collects a scene's parts; [`SceneBuilder::build`] validates them all.
#[derive(Clone, Debug, Default)]
pub struct SceneBuilder {
    camera: Option<Camera>,
    materials: Vec<(String, Material)>,
    objects: Vec<ObjectDesc>,
    lights: Vec<Light>,
    background: Vec3,
    ambient: Vec3,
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
        finite3(|| "ambient".into(), self.ambient)?;
        let mut objects = Vec::with_capacity(self.objects.len());
        let mut dropped = 0;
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
            let (shape, removed) = place(d)?;
            dropped += removed;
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
        Ok(Scene {
            camera,
            materials: self.materials,
            objects,
            lights: self.lights,
            background: self.background,
            ambient: self.ambient,
            dropped_triangles: dropped,
        })
    }
}

/// The shape in world coordinates, and how many degenerate faces were dropped.
fn place(d: &ObjectDesc) -> Result<(Shape, usize), SceneError> {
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
            let world = mesh.transformed(t);
            let keep: Vec<[u32; 3]> = (0..world.len())
                .filter(|&f| !world.triangle(f).is_degenerate())
                .map(|f| world.indices[f])
                .collect();
            let dropped = world.len() - keep.len();
            Ok((
                Shape::Mesh(Mesh {
                    positions: world.positions,
                    indices: keep,
                }),
                dropped,
            ))
        }
    }
}
