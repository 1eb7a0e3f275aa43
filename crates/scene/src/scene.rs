//! The scene: camera, materials, objects and lights, built and validated in one place.

use glam::{Affine3A, Vec2, Vec3, Vec4};
use strahl_geometry::{Primitive, SurfacePoint};

use crate::builder::MAX_DIFFUSE;
use crate::{
    Attributes, Camera, Environment, Light, LightUse, Maps, Material, Mesh, Object, ObjectDesc,
    PointSource, SceneBuilder, SceneError, Shape, Texture, TextureId, Unlit,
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
    /// Some material has a texture, or some mesh vertex colours: materials vary over surfaces
    /// ([`Scene::material_at`]).
    pub textures: bool,
    /// Some mesh has shading normals.
    pub shading_normals: bool,
    /// Some material is an alpha cut-out ([`Scene::is_cut`]).
    pub cutouts: bool,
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
    pub(crate) camera: Camera,
    pub(crate) materials: Vec<(String, Material)>,
    pub(crate) textures: Vec<(String, Texture)>,
    pub(crate) objects: Vec<Object>,
    pub(crate) lights: Vec<Light>,
    pub(crate) background: Vec3,
    pub(crate) environment: Option<Environment>,
    pub(crate) ambient: Vec3,
    pub(crate) dropped_triangles: usize,
    /// [`Scene::is_textured`], found once.
    pub(crate) textured: bool,
    /// [`Scene::has_cutouts`], found once.
    pub(crate) cutouts: bool,
    pub(crate) repaired_normals: usize,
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
            textures: self.textures.clone(),
            objects,
            lights: self.lights.clone(),
            background: self.background,
            environment: self.environment.clone(),
            ambient: self.ambient,
        }
    }

    /// The camera.
    #[inline]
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
    #[inline]
    #[must_use]
    pub fn materials(&self) -> &[(String, Material)] {
        &self.materials
    }

    /// The named textures, in the order they were added; [`TextureId`] `k` is the `k`-th.
    #[inline]
    #[must_use]
    pub fn textures(&self) -> &[(String, Texture)] {
        &self.textures
    }

    /// The texture `id`.
    ///
    /// # Panics
    /// If `id` is not a texture of this scene.
    #[inline]
    #[must_use]
    pub fn texture(&self, id: TextureId) -> &Texture {
        &self.textures[id.0 as usize].1
    }

    /// The material `index` where a surface has the attributes `at` ([`Object::attributes`]):
    /// its textures looked up at the texture coordinates (with the filter width `footprint` in
    /// texture units where one is known, for mip-mapping) and ρ multiplied by the vertex
    /// colour, by the formulas of the [material docs](crate::material). The result has no
    /// textures. A material without textures on a surface without colours is returned as it
    /// is.
    ///
    /// # Panics
    /// If `index` is not a material of this scene.
    #[must_use]
    pub fn material_at(&self, index: usize, at: &Attributes, footprint: Option<f32>) -> Material {
        let m = self.materials[index].1;
        if m.maps.is_empty() && at.color.is_none() {
            return m;
        }
        let look = |id: Option<TextureId>| -> Vec3 {
            let Some(id) = id else { return Vec3::ONE };
            let t = self.texture(id);
            match (at.uv, footprint) {
                (Some(uv), Some(w)) => t.lookup_footprint(uv, w),
                (Some(uv), None) => t.lookup(uv),
                (None, _) => t.average(),
            }
            .truncate()
        };
        let color = at.color.map_or(Vec3::ONE, Vec4::truncate);
        Material {
            diffuse: (m.diffuse * look(m.maps.diffuse) * color).min(Vec3::splat(MAX_DIFFUSE)),
            specular: (m.specular * look(m.maps.specular)).min(Vec3::ONE),
            emission: m.emission * look(m.maps.emission),
            maps: Maps::default(),
            ..m
        }
    }

    /// The shading normal at a hit of `object`'s primitive `face` with surface parameters
    /// `uv` ([`strahl_geometry::Hit::uv`]) and attributes `at`: bent by its material's normal
    /// map where it has one and the mesh has normals, texture coordinates and tangents
    /// ([`crate::Mesh::mapped_normal`], with the filter width `footprint` in texture units
    /// where known), else `at.normal`.
    #[must_use]
    pub fn shading_normal(
        &self,
        object: &Object,
        face: usize,
        uv: Vec2,
        at: &Attributes,
        footprint: Option<f32>,
    ) -> Option<Vec3> {
        let m = &self.materials[object.material].1;
        let (Some(id), Shape::Mesh(mesh), Some(st)) = (m.maps.normal, &object.shape, at.uv) else {
            return at.normal;
        };
        let t = self.texture(id);
        let v = match footprint {
            Some(w) => t.lookup_footprint(st, w),
            None => t.lookup(st),
        }
        .truncate()
            * 2.0
            - Vec3::ONE;
        let s = m.normal_scale;
        let b = Vec3::new(1.0 - uv.x - uv.y, uv.x, uv.y);
        mesh.mapped_normal(face, b, Vec3::new(v.x * s, v.y * s, v.z))
            .or(at.normal)
    }

    /// Whether a surface of material `index` with the attributes `at` is cut out (its
    /// coverage below the material's `alpha_cutoff`, see the [material
    /// docs](crate::material)): rays pass through it.
    ///
    /// # Panics
    /// If `index` is not a material of this scene.
    #[must_use]
    pub fn is_cut(&self, index: usize, at: &Attributes) -> bool {
        let m = &self.materials[index].1;
        if !m.is_cut_out() {
            return false;
        }
        let texture = m.maps.alpha.map_or(1.0, |id| {
            let t = self.texture(id);
            at.uv.map_or_else(|| t.average(), |uv| t.lookup(uv)).w
        });
        let colour = at.color.map_or(1.0, |c| c.w);
        m.opacity * texture * colour < m.alpha_cutoff
    }

    /// The material of index `index`.
    ///
    /// # Panics
    /// If `index` is out of range.
    #[inline]
    #[must_use]
    pub fn material(&self, index: usize) -> &Material {
        &self.materials[index].1
    }

    /// The objects, in definition order.
    #[inline]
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
            LightUse::All
                if !self.lights.is_empty()
                    || self.ambient.max_element() > 0.0
                    || self
                        .environment
                        .as_ref()
                        .is_some_and(|e| e.max_radiance() > 0.0) =>
            {
                None
            }
            LightUse::Emitters if !self.lights.is_empty() => Some(Unlit::PointLightsOnly {
                count: self.lights.len(),
            }),
            LightUse::All | LightUse::Emitters => Some(Unlit::NoLight),
        }
    }

    /// Radiance of rays that hit nothing.
    #[inline]
    #[must_use]
    pub fn background(&self) -> Vec3 {
        self.background
    }

    /// The environment, if any: what escaping rays see in place of [`Scene::background`], and
    /// a light.
    #[inline]
    #[must_use]
    pub fn environment(&self) -> Option<&Environment> {
        self.environment.as_ref()
    }

    /// The radiance a ray escaping in direction `d` sees: the environment's, or the background.
    #[inline]
    #[must_use]
    pub fn escaped(&self, d: Vec3) -> Vec3 {
        match &self.environment {
            Some(e) => e.radiance(d),
            None => self.background,
        }
    }

    /// The classic ambient term, added as `ambient · diffuse` at every hit.
    #[inline]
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

    /// How many shading normals were not finite or of zero length, and were set to zero while
    /// building (the face's geometric normal is used there, see [`crate::Mesh`]). A repair is a
    /// warning, not an error; loaders report the count.
    #[must_use]
    pub fn repaired_normals(&self) -> usize {
        self.repaired_normals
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
    #[inline]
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
            textures: self.textured,
            shading_normals: self.meshes().any(Mesh::has_normals),
            cutouts: self.cutouts,
        }
    }

    /// Whether materials vary over surfaces: some material has a texture or some mesh vertex
    /// colours ([`Features::textures`]; O(1), for per-pixel checks).
    #[inline]
    #[must_use]
    pub fn is_textured(&self) -> bool {
        self.textured
    }

    /// Whether some object's material is an alpha cut-out ([`Features::cutouts`]; O(1)).
    #[inline]
    #[must_use]
    pub fn has_cutouts(&self) -> bool {
        self.cutouts
    }

    /// Whether some object's material is an alpha cut-out, from scratch.
    pub(crate) fn find_cutouts(&self) -> bool {
        self.objects
            .iter()
            .any(|o| self.materials[o.material].1.is_cut_out())
    }

    /// Whether some material has a texture or some mesh vertex colours, from scratch.
    pub(crate) fn find_textured(&self) -> bool {
        let maps = self
            .objects
            .iter()
            .any(|o| !self.materials[o.material].1.maps.is_empty());
        maps || self.meshes().any(Mesh::has_colors)
    }

    /// The meshes of the objects.
    fn meshes(&self) -> impl Iterator<Item = &Mesh> {
        self.objects.iter().filter_map(|o| match &o.shape {
            Shape::Mesh(m) => Some(m),
            Shape::Sphere(_) => None,
        })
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
