//! What a render needs from the scene, gathered once: the flattened primitives with their
//! materials, and the lights as points.

use glam::Vec3;
use strahl_geometry::{Intersect, Primitive, SurfacePoint};
use strahl_scene::{Light, Material, Scene, Shape};

use crate::light::{DirectLight, Lights};

/// What the distributed tracer adds to a render.
#[derive(Clone, Copy, Debug)]
pub(crate) struct DistSettings {
    /// Samples per shading point of each direct-light estimator.
    pub(crate) light_samples: u32,
    /// The samples per pixel to stratify across (0: none).
    pub(crate) spp: u32,
    pub(crate) direct: DirectLight,
}

/// A light as the Whitted tracer sees it: a point.
#[derive(Clone, Debug)]
pub(crate) enum PointLight {
    /// A point light of intensity I.
    Point { position: Vec3, intensity: Vec3 },
    /// An emissive object treated as a point at its area-weighted centroid, with the radiant
    /// intensity of the whole emitter toward ω: `I(ω) = L_e Σᵢ Aᵢ max(0, nᵢ · ω)` over its
    /// facets (a sphere: `L_e π r²`), the far-field intensity of a Lambertian emitter.
    Area {
        at: SurfacePoint,
        radiance: Vec3,
        facets: Vec<(Vec3, f32)>,
        sphere_area: f32,
    },
}

impl PointLight {
    /// Where the shadow ray goes.
    pub(crate) fn position(&self) -> Vec3 {
        match self {
            Self::Point { position, .. } => *position,
            Self::Area { at, .. } => at.point,
        }
    }

    /// Radiant intensity toward the unit direction `w` (from the light).
    pub(crate) fn intensity(&self, w: Vec3) -> Vec3 {
        match self {
            Self::Point { intensity, .. } => *intensity,
            Self::Area {
                radiance,
                facets,
                sphere_area,
                ..
            } => {
                let projected: f32 = facets
                    .iter()
                    .map(|(n, a)| a * n.dot(w).max(0.0))
                    .sum::<f32>()
                    + sphere_area;
                *radiance * projected
            }
        }
    }
}

/// The scene as seen by a render.
pub(crate) struct View<'a> {
    pub(crate) scene: &'a Scene,
    pub(crate) geometry: &'a dyn Intersect,
    pub(crate) primitives: Vec<Primitive>,
    pub(crate) owner: Vec<u32>,
    pub(crate) lights: Vec<PointLight>,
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
        let mut lights: Vec<PointLight> = scene
            .lights()
            .iter()
            .map(|l| match *l {
                Light::Point {
                    position,
                    intensity,
                } => PointLight::Point {
                    position,
                    intensity,
                },
            })
            .collect();
        for i in scene.area_lights() {
            let object = &scene.objects()[i];
            let radiance = scene.material(object.material).emission;
            let light = match &object.shape {
                Shape::Sphere(s) => PointLight::Area {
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
                        magnitude =
                            magnitude.max(t.aabb().min.abs().max(t.aabb().max.abs()).max_element());
                    }
                    let point = centroid / area.max(f32::MIN_POSITIVE);
                    PointLight::Area {
                        at: SurfacePoint {
                            point,
                            normal: normal.normalize_or_zero(),
                            magnitude,
                        },
                        radiance,
                        facets,
                        sphere_area: 0.0,
                    }
                }
            };
            lights.push(light);
        }
        let shutter = scene.camera().shutter;
        let blur = scene.features().motion && shutter[0] < shutter[1];
        Self {
            scene,
            geometry,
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
