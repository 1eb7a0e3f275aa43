//! The photon pass of radiosity + ray tracing (Jensen's multi-pass method): the light the
//! patches cannot see, documented on [`Caustics`].

use glam::Vec3;
use strahl_bvh::Accelerator;
use strahl_geometry::{Intersect, Ray};
use strahl_radiosity::{PatchMesh, RadiosityError};
use strahl_scene::Scene;
use strahl_trace::photon::{LightKind, Photon, PhotonMap, Photons};
use strahl_trace::{Ambient, Distributed, PathTracer};

use super::IndirectLight;

/// The photon pass of [`RadiosityTrace`](super::RadiosityTrace): photons from every light to
/// their first diffuse (or Phong) surface, straight or through mirrors, glass and glossy
/// reflections (L S* D), carry what the radiosity pass cannot: caustics (L S⁺ D, from any
/// light), and the light of point lights and the environment, which patches do not emit.
///
/// - **Into the radiosity pass.** Each such photon's flux, except an area light's straight
///   hits (the form factors carry those), is added to the irradiance H of the patch it
///   lands on ([`Radiosity::solve_received`](strahl_radiosity::Radiosity::solve_received)):
///   the patch leaves with E + ρ (H + Σ F B), so its reflection of caustics and of the
///   environment travels on through the diffuse interreflection. The indirect light the
///   tracer reads subtracts only the patches' own emission E.
/// - **At the eye's hits.** The caustic photons (at least one bounce) give the irradiance
///   E_c(x) = Σ Φ_p / (N π r²) within the radius r, added as ρ/π · E_c.
///
/// - **Glass in the radiosity pass** is not meshed into patches. The ray-cast form factors'
///   rays refract through it (Snell's law, total internal reflection), so a patch receives
///   what it sees through the glass, focused as it is (D S D: a ceiling sees the caustic on
///   the floor through a glass sphere); shadow rays toward emitters stop at it, and the light
///   that comes through it is the area lights' photons (L S⁺ D, focused).
///
/// So each path is counted once: the tracer's shadow rays carry L D (area lights, point
/// lights, the environment, unoccluded), the caustic estimate L S⁺ D at the eye's hit, the
/// radiosity solution every path with a diffuse bounce before the eye's hit, and the traced
/// mirror and glass rays the eye's specular paths. Not carried: light from a diffuse surface
/// off a mirror onto another (D S D by mirrors): mirrors are black occluders in the radiosity
/// pass; and glass's focusing of diffuse light (the radiosity pass sees through it straight):
/// on the caustic scene the ceiling above the sphere, which sees the bright caustic through
/// it, comes out 4 % too dark near the light. With hierarchical radiosity (solved on the input polygons, with uniform emission per
/// polygon) only the eye's caustics are added, and glass stays an occluder.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Caustics {
    /// Photons shot (N).
    pub photons: u32,
    /// The caustic estimate's radius r in scene units; `None`: [`CAUSTIC_RADIUS`] times the
    /// diagonal of the scene's bounding box.
    pub radius: Option<f32>,
}

/// The caustic estimate's default radius, as a share of the scene's bounding-box diagonal.
pub const CAUSTIC_RADIUS: f32 = 0.005;

impl Default for Caustics {
    /// 2²¹ photons, the automatic radius.
    fn default() -> Self {
        Self {
            photons: 1 << 21,
            radius: None,
        }
    }
}

impl Caustics {
    /// Whether `scene` has light the radiosity pass cannot see: mirrors or glass, point
    /// lights, an environment.
    #[must_use]
    pub fn needed(scene: &Scene) -> bool {
        let specular = scene.objects().iter().any(|o| {
            let m = scene.material(o.material);
            m.mirror != Vec3::ZERO || m.transmission != Vec3::ZERO
        });
        specular || !scene.lights().is_empty() || scene.environment().is_some()
    }

    /// The radius for `scene`.
    #[must_use]
    pub fn radius_for(&self, scene: &Scene) -> f32 {
        self.radius.unwrap_or_else(|| {
            let b = scene.bounds();
            CAUSTIC_RADIUS * (b.max - b.min).length()
        })
    }

    /// Shoots the photons with `tracer`'s seed, Fresnel weighting and depth cap.
    pub(crate) fn shoot(
        &self,
        scene: &Scene,
        geometry: &dyn Intersect,
        tracer: &Distributed,
    ) -> PhotonMap {
        let path = PathTracer {
            base: *tracer,
            ..PathTracer::default()
        };
        let r = self.radius_for(scene);
        PhotonMap::shoot(scene, geometry, &path, Photons::First, self.photons, r)
    }
}

/// Whether the radiosity pass takes `p`: all but an area light's straight hits (the form
/// factors').
fn for_radiosity(p: &Photon) -> bool {
    p.light != LightKind::Area || p.bounces > 0
}

/// `scene` without its transmissive objects (the radiosity pass does not mesh glass: its
/// form-factor rays refract through it), or `None` if it has none.
pub(crate) fn without_glass(scene: &Scene) -> Result<Option<Scene>, RadiosityError> {
    let glass: Vec<&str> = scene
        .materials()
        .iter()
        .filter(|(_, m)| m.transmission != Vec3::ZERO)
        .map(|(name, _)| name.as_str())
        .collect();
    if glass.is_empty() {
        return Ok(None);
    }
    scene
        .to_builder()
        .retain_objects(|o| !glass.contains(&o.material.as_str()))
        .build()
        .map(Some)
        .map_err(|e| RadiosityError::Meshing(format!("the scene without its glass: {e}")))
}

/// The irradiance the photons bring each patch they land on (found along the direction each
/// came from, among `patches`, built over `mesh.primitives()`), on its front side.
pub(crate) fn received(mesh: &PatchMesh, patches: &Accelerator, map: &PhotonMap) -> Vec<Vec3> {
    let (_, owner) = mesh.triangles();
    let reach = 1e-3 * super::extent(mesh);
    let mut h = vec![Vec3::ZERO; mesh.len()];
    for p in map.photons().iter().filter(|p| for_radiosity(p)) {
        let ray = Ray::new(p.point + reach * p.from, -p.from).with_range(0.0, 2.0 * reach);
        if let Some(hit) = patches.intersect(&ray) {
            // Patches receive on their front side only (they are one-sided).
            let i = owner[hit.primitive as usize] as usize;
            if mesh.patches[i].normal.dot(p.from) > 0.0 {
                h[i] += p.flux;
            }
        }
    }
    let shot = map.shot().max(1) as f32;
    for (hi, p) in h.iter_mut().zip(&mesh.patches) {
        *hi = if p.area > 0.0 {
            *hi / (shot * p.area)
        } else {
            Vec3::ZERO
        };
    }
    h
}

/// The radiosity solution's indirect light plus the caustic estimate, as the tracer's
/// ambient term.
pub(crate) struct WithCaustics<'a> {
    pub(crate) indirect: &'a IndirectLight,
    pub(crate) caustics: Option<PhotonMap>,
}

impl<'a> WithCaustics<'a> {
    /// The caustic photons of `map` (at least one bounce) over `indirect`.
    pub(crate) fn new(indirect: &'a IndirectLight, map: Option<&PhotonMap>) -> Self {
        let caustics = map.map(|m| {
            let photons: Vec<Photon> = m
                .photons()
                .iter()
                .filter(|p| p.bounces > 0)
                .copied()
                .collect();
            PhotonMap::from_photons(&photons, m.shot(), m.radius())
        });
        Self { indirect, caustics }
    }
}

impl Ambient for WithCaustics<'_> {
    fn ambient(&self, point: Vec3, normal: Vec3, primitive: u32) -> Vec3 {
        let a = self.indirect.ambient(point, normal, primitive);
        match &self.caustics {
            Some(m) => a + m.irradiance(point, normal) / std::f32::consts::PI,
            None => a,
        }
    }
}
