//! A photon's walk from its light through the scene: where it is stored, how it scatters;
//! documented on the public [`photon`](crate::photon) module.

use glam::{UVec2, Vec3};
use strahl_geometry::Intersect;

use crate::bounce::{self, Choice, Vertex, Walk};
use crate::cutout::Cutouts;
use crate::light::{Lobes, Mis};
use crate::path::Roulette;
use crate::sampler::Dist;
use crate::stats::RenderStats;
use crate::view::{View, facing};
use crate::whitted::Whitted;

use super::emit::Sources;

/// The seed's tag for photons' random numbers (photon i of pass p is sample 0 of "pixel"
/// (i, p)).
const PHOTON_TAG: u64 = 0x5048_4f54_4f4e;

/// A photon stored on a surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Photon {
    /// Where it landed.
    pub point: Vec3,
    /// The unit direction it came from.
    pub from: Vec3,
    /// The flux it carries (per photon shot: a density estimate divides by the photons shot).
    pub flux: Vec3,
    /// The scene primitive it landed on (of [`Scene::primitives`](strahl_scene::Scene::primitives)).
    pub primitive: u32,
    /// The bounces before it landed (0: straight from its light).
    pub bounces: u32,
    /// The kind of light it came from.
    pub light: LightKind,
}

/// The kind of light a photon came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LightKind {
    /// An emitting surface.
    Area,
    /// A point light.
    Point,
    /// The environment.
    Environment,
}

/// Which photons are stored: at surfaces with a local model (ρ or kₛ), whose light the
/// density estimate carries.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Photons {
    /// At every such surface a photon reaches, the first one too: the whole light that
    /// surfaces receive (in a closed box of albedo ρ, Φ / (1 − ρ) in all).
    All,
    /// At every such surface after the photon's first bounce: the indirect light (the direct
    /// light is the direct-light estimator's). Photon mapping's [`Sppm`](super::Sppm).
    Indirect,
    /// Caustic photons (Jensen 1996): at such a surface reached after mirror, glass and
    /// glossy bounces only, at least one (L S⁺ D paths); the walk ends where the local model
    /// scatters it.
    Caustic,
    /// At the first such surface, straight from the light or after mirror, glass and glossy
    /// bounces (L S* D paths); the walk ends there. Radiosity + ray tracing takes from these
    /// the light its patches cannot see (point lights, the environment, caustics).
    First,
}

/// What photon tracing needs besides the view.
pub(crate) struct Tracer<'a> {
    pub(crate) whitted: &'a Whitted,
    pub(crate) sources: &'a Sources,
    pub(crate) roulette: Roulette,
    pub(crate) seed: u64,
    pub(crate) keep: Photons,
}

impl Tracer<'_> {
    /// Traces photon `i` of pass `pass` (a pure function of them and the seed), appending
    /// what it stores to `out`; returns whether a photon left a light.
    pub(crate) fn trace(
        &self,
        view: &View<'_>,
        pass: u32,
        i: u32,
        out: &mut Vec<Photon>,
        stats: &mut RenderStats,
    ) -> bool {
        let mut dist = Dist::new(UVec2::new(i, pass), 0, self.seed ^ PHOTON_TAG, 1, 0, None);
        let Some(emitted) = self.sources.emit(view, &mut dist) else {
            return false;
        };
        let masked = Cutouts(view);
        let geometry: &dyn Intersect = if view.cutouts { &masked } else { view.geometry };
        // The relative throughput rides in the walk (the roulette plays on it); the flux
        // scales it.
        let mut walk = Walk::new(Vec3::ONE);
        let mut ray = emitted.ray;
        let mut scratch = RenderStats::default();
        let mut specular_only = true;
        for depth in 0.. {
            // A caustic photon's path ends where the local model scattered it.
            if matches!(self.keep, Photons::Caustic | Photons::First) && !specular_only {
                break;
            }
            stats.photons.rays += 1;
            let Some(hit) = geometry.intersect(&ray) else {
                break;
            };
            let (at, shift) = view.locate(&ray, &hit);
            let d = ray.direction.normalize();
            let (material, shading, _) = view.surface(&hit, &at, shift, &ray, depth);
            let (front, g, n) = facing(at.normal, shading, d);
            let local = material.diffuse != Vec3::ZERO || material.specular != Vec3::ZERO;
            let store = match self.keep {
                Photons::All => true,
                Photons::Indirect => depth > 0,
                Photons::Caustic => depth > 0 && specular_only,
                Photons::First => specular_only,
            };
            if local && store {
                out.push(Photon {
                    point: at.point,
                    from: -d,
                    flux: emitted.flux * walk.throughput,
                    primitive: hit.primitive,
                    bounces: depth,
                    light: emitted.light,
                });
                stats.photons.stored += 1;
            }
            let smooth = shading.is_some();
            let (kr, kt, mirror, refracted) =
                self.whitted.shares(&material, d, n, g, front, smooth);
            let Some(choice) = Choice::new(&material, kr, kt) else {
                break;
            };
            if depth >= self.whitted.max_depth {
                break;
            }
            let v = Vertex {
                at: &at,
                lit: &at,
                n,
                g,
                d,
                material: &material,
                time: ray.time,
                depth,
                kr,
                kt,
                mirror,
                refracted,
                lobes: Lobes::new(&material, n, d),
                mis: Mis::default(),
                env_samples: 0,
            };
            match bounce::next(
                &v,
                choice,
                self.roulette,
                &mut walk,
                &mut dist,
                &mut scratch,
            ) {
                Ok(next) => ray = next,
                Err(_) => break,
            }
            // The local model's lobe leaves a bounce record; mirror and glass do not.
            specular_only &= walk.bounce.is_none();
        }
        stats.photons.emitted += 1;
        true
    }
}
