//! What a render needs from the scene, gathered once: the flattened primitives with their
//! materials, and the lights as points.

use glam::Vec3;
use strahl_geometry::{Hit, Intersect, Primitive, Ray, SurfacePoint};
use strahl_scene::{CameraRays, Environment, Filter, Material, PointSource, Scene, Shape};

use crate::light::{DirectLight, EnvLight, Lights};
use crate::path::Roulette;

/// What the distributed tracer adds to a render.
#[derive(Clone, Copy, Debug)]
pub(crate) struct DistSettings {
    /// Samples per shading point of each direct-light estimator.
    pub(crate) light_samples: u32,
    /// The samples per pixel to stratify across (0: none).
    pub(crate) spp: u32,
    /// The padded Sobol' sampler's points per pixel, if it draws every dimension.
    pub(crate) sobol: Option<u32>,
    pub(crate) direct: DirectLight,
    /// The path tracer's Russian roulette; `None` for the distributed tracer.
    pub(crate) path: Option<Roulette>,
}

/// Which side of a surface of geometric normal `normal` the unit direction `d` arrives at
/// (`true`: the front), and the geometric and shading normals turned toward where `d` comes
/// from: `g` decides sides, `n` shades (the shading normal turned the same way, unless it
/// faces away from the viewer).
#[inline(always)]
pub(crate) fn facing(normal: Vec3, shading: Option<Vec3>, d: Vec3) -> (bool, Vec3, Vec3) {
    let front = normal.dot(d) < 0.0;
    let g = if front { normal } else { -normal };
    let n = match shading {
        Some(s) => {
            let s = if front { s } else { -s };
            if s.dot(d) < 0.0 { s } else { g }
        }
        None => g,
    };
    (front, g, n)
}

/// The scene as seen by a render.
pub(crate) struct View<'a> {
    pub(crate) scene: &'a Scene,
    pub(crate) geometry: &'a dyn Intersect,
    /// The camera's constants.
    pub(crate) camera: CameraRays,
    pub(crate) primitives: Vec<Primitive>,
    pub(crate) owner: Vec<u32>,
    /// Each object's first primitive.
    first: Vec<u32>,
    /// Whether materials vary over surfaces (textures, vertex colours).
    textured: bool,
    /// Whether some mesh has shading normals.
    smooth: bool,
    /// The scene's environment.
    pub(crate) environment: Option<&'a Environment>,
    /// Whether some material is an alpha cut-out (queries then skip its cut points).
    pub(crate) cutouts: bool,
    /// Per material, whether a texture of it is mip-mapped (needs a footprint).
    mip: Vec<bool>,
    /// The angle a pixel subtends at the centre of the image, divided by √spp (the ray cone's
    /// spread of one camera sample).
    pub(crate) spread: f32,
    /// Every light as a point (Whitted's; the distributed tracer samples the emitters instead).
    pub(crate) lights: Vec<PointSource>,
    /// The area lights as the distributed tracer samples them (empty for Whitted).
    pub(crate) area: Lights,
    /// The environment as the distributed tracer samples it.
    pub(crate) env: Option<EnvLight>,
    /// Each primitive's displacement over the shutter interval; empty if nothing moves.
    pub(crate) motion: Vec<Vec3>,
    /// The distributed tracer's settings; `None` for Whitted.
    pub(crate) dist: Option<DistSettings>,
    /// Whether rays sample the shutter: something moves and the shutter is open over an
    /// interval.
    pub(crate) blur: bool,
    /// The ambient term per point, if not the scene's constant.
    pub(crate) ambient: Option<&'a dyn crate::Ambient>,
}

impl<'a> View<'a> {
    /// Gathers `scene`; `geometry` must have been built over `scene.primitives()` in order.
    pub(crate) fn new(
        scene: &'a Scene,
        geometry: &'a dyn Intersect,
        dist: Option<DistSettings>,
    ) -> Self {
        let (primitives, owner, motion) = scene.primitives();
        let motion = if motion.iter().all(|m| *m == Vec3::ZERO) {
            Vec::new()
        } else {
            motion
        };
        let lights = scene.point_sources();
        let shutter = scene.camera().shutter;
        let features = scene.features();
        let blur = features.motion && shutter[0] < shutter[1];
        let mut first = Vec::with_capacity(scene.objects().len());
        let mut n = 0;
        for o in scene.objects() {
            first.push(n);
            n += o.primitive_count() as u32;
        }
        let camera = scene.camera();
        let tan = (camera.vertical_fov_degrees.to_radians() * 0.5).tan();
        let spp = dist.map_or(1, |d| d.spp.max(1));
        let spread = 2.0 * tan / camera.height() as f32 / (spp as f32).sqrt();
        Self {
            scene,
            geometry,
            camera: scene.camera().rays(),
            primitives,
            owner,
            first,
            textured: features.textures,
            smooth: features.shading_normals,
            environment: scene.environment(),
            cutouts: features.cutouts,
            mip: scene
                .materials()
                .iter()
                .map(|(_, m)| {
                    m.maps
                        .iter()
                        .any(|id| scene.texture(id).filter() == Filter::Trilinear)
                })
                .collect(),
            spread,
            lights,
            area: if dist.is_some() {
                Lights::new(scene)
            } else {
                Lights::default()
            },
            env: scene
                .environment()
                .filter(|_| dist.is_some())
                .map(EnvLight::new),
            motion,
            dist,
            blur,
            ambient: None,
        }
    }

    /// The surface point of `hit` along `ray`, where its primitive is at the ray's time (a
    /// moving primitive is shifted), and that shift.
    #[inline(always)]
    pub(crate) fn locate(&self, ray: &Ray, hit: &Hit) -> (SurfacePoint, Vec3) {
        let prim = &self.primitives[hit.primitive as usize];
        let shift = match self.motion.get(hit.primitive as usize) {
            Some(&m) if m != Vec3::ZERO => ray.time * m,
            _ => Vec3::ZERO,
        };
        let at = if shift == Vec3::ZERO {
            prim.surface(ray, hit)
        } else {
            prim.translated(shift).surface(ray, hit)
        };
        (at, shift)
    }

    /// The material of primitive `p`.
    pub(crate) fn material(&self, p: u32) -> &Material {
        self.scene
            .material(self.scene.objects()[self.owner[p as usize] as usize].material)
    }

    /// The material and the shading normal at a hit, and the point where shadow rays start.
    ///
    /// `at` is the hit's surface point, `shift` the primitive's displacement at the ray's time,
    /// `ray` the ray of depth `depth` that hit. The shading normal is on the geometric normal's
    /// side; `None` where the geometric normal shades. Scenes without textures, colours and
    /// normals take none of this work.
    #[inline]
    pub(crate) fn surface(
        &self,
        hit: &Hit,
        at: &SurfacePoint,
        shift: Vec3,
        ray: &Ray,
        depth: u32,
    ) -> (Material, Option<Vec3>, Vec3) {
        let p = hit.primitive;
        if !self.textured && !self.smooth {
            return (*self.material(p), None, at.point);
        }
        self.varying(hit, at, shift, ray, depth)
    }

    /// [`View::surface`] where materials or normals vary.
    fn varying(
        &self,
        hit: &Hit,
        at: &SurfacePoint,
        shift: Vec3,
        ray: &Ray,
        depth: u32,
    ) -> (Material, Option<Vec3>, Vec3) {
        let p = hit.primitive;
        let o = self.owner[p as usize] as usize;
        let object = &self.scene.objects()[o];
        let face = (p - self.first[o]) as usize;
        let attrs = object.attributes(face, hit.uv);
        let (normal, lit) = match &object.shape {
            Shape::Mesh(m) if attrs.normal.is_some() => {
                let b = hit.barycentrics();
                let lifted = m.terminator_point(face, b, at.point - shift) + shift;
                (attrs.normal, lifted)
            }
            _ => (None, at.point),
        };
        if !self.textured {
            return (*self.scene.material(object.material), normal, lit);
        }
        // The ray cone of a camera ray (Akenine-Möller et al. 2019): its width at the hit is
        // the distance times the spread of one camera sample, over the cosine.
        let footprint = match &object.shape {
            Shape::Mesh(m) if depth == 0 && self.mip[object.material] => {
                let len = ray.direction.length();
                let cos = (at.normal.dot(ray.direction) / len).abs().max(0.1);
                let cone = hit.t * len * self.spread / cos;
                m.uv_scale(face).map(|s| cone * s)
            }
            _ => None,
        };
        let material = self.scene.material_at(object.material, &attrs, footprint);
        // A normal map bends the shading normal (the terminator point stays the vertex
        // normals': it follows the geometry, not the map).
        let normal = if self.scene.material(object.material).maps.normal.is_some() {
            self.scene
                .shading_normal(object, face, hit.uv, &attrs, footprint)
        } else {
            normal
        };
        (material, normal, lit)
    }

    /// Whether `hit` (on the geometry at the ray's time) lies where its surface is cut out.
    pub(crate) fn is_cut(&self, hit: &Hit) -> bool {
        let p = hit.primitive;
        let o = self.owner[p as usize] as usize;
        let object = &self.scene.objects()[o];
        if !self.scene.material(object.material).is_cut_out() {
            return false;
        }
        let face = (p - self.first[o]) as usize;
        self.scene
            .is_cut(object.material, &object.attributes(face, hit.uv))
    }

    /// The name of the object of primitive `p`.
    pub(crate) fn object_name(&self, p: u32) -> &str {
        &self.scene.objects()[self.owner[p as usize] as usize].name
    }
}
