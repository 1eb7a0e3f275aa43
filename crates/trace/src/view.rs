//! What a render needs from the scene, gathered once: the flattened primitives with their
//! materials, and the lights as points.

use glam::Vec3;
use strahl_geometry::{Intersect, Primitive};
use strahl_scene::{CameraRays, Material, PointSource, Scene};

use crate::light::{DirectLight, Lights};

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
}

/// The scene as seen by a render.
pub(crate) struct View<'a> {
    pub(crate) scene: &'a Scene,
    pub(crate) geometry: &'a dyn Intersect,
    /// The camera's constants.
    pub(crate) camera: CameraRays,
    pub(crate) primitives: Vec<Primitive>,
    pub(crate) owner: Vec<u32>,
    /// Every light as a point (Whitted's; the distributed tracer samples the emitters instead).
    pub(crate) lights: Vec<PointSource>,
    /// The area lights as the distributed tracer samples them (empty for Whitted).
    pub(crate) area: Lights,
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
        let blur = scene.features().motion && shutter[0] < shutter[1];
        Self {
            scene,
            geometry,
            camera: scene.camera().rays(),
            primitives,
            owner,
            lights,
            area: if dist.is_some() {
                Lights::new(scene)
            } else {
                Lights::default()
            },
            motion,
            dist,
            blur,
            ambient: None,
        }
    }

    /// The material of primitive `p`.
    pub(crate) fn material(&self, p: u32) -> &Material {
        self.scene
            .material(self.scene.objects()[self.owner[p as usize] as usize].material)
    }

    /// The name of the object of primitive `p`.
    pub(crate) fn object_name(&self, p: u32) -> &str {
        &self.scene.objects()[self.owner[p as usize] as usize].name
    }
}
