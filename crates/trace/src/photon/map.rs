//! A photon map (Jensen 1996): photons shot from a scene's lights and stored on its surfaces,
//! with the density estimate of the irradiance they carry; documented on [`PhotonMap`].

use std::f32::consts::PI;

use glam::Vec3;
use strahl_geometry::Intersect;
use strahl_scene::Scene;

use super::emit::Sources;
use super::grid::Grid;
use super::shoot;
use super::walk::{Photon, Photons, Tracer};
use crate::path::PathTracer;
use crate::stats::RenderStats;
use crate::view::{DistSettings, View};

/// Photons shot from a scene's lights and stored on its surfaces ([`Photons`] says which),
/// looked up within a fixed radius r. The irradiance at x on a surface of normal n is the
/// density estimate
///
/// ```text
/// E(x) ≈ Σ Φ_p / (N π r²)     over the photons p within r of x that arrived from n's side
/// ```
///
/// with N the photons shot. It is what radiosity + ray tracing adds for caustics
/// (`strahl::combined`), and the photon tracer's own test: in a closed box whose surfaces
/// all reflect ρ, the photons of [`Photons::All`] carry Φ / (1 − ρ) in all.
///
/// ```
/// use strahl_geometry::PrimitiveList;
/// use strahl_trace::photon::{PhotonMap, Photons};
/// use strahl_trace::PathTracer;
///
/// let scene = strahl_scene::presets::cornell_box();
/// let geometry = PrimitiveList::new(scene.primitives().0);
/// let map = PhotonMap::shoot(&scene, &geometry, &PathTracer::default(), Photons::All, 1000, 50.0);
/// assert_eq!(map.shot(), 1000);
/// // The floor under the light receives light.
/// let e = map.irradiance(glam::Vec3::new(278.0, 0.0, 280.0), glam::Vec3::Y);
/// assert!(e.x > 0.0);
/// ```
pub struct PhotonMap {
    grid: Grid,
    shot: u64,
    radius: f32,
    stats: RenderStats,
}

impl std::fmt::Debug for PhotonMap {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PhotonMap")
            .field("photons", &self.grid.photons().len())
            .field("shot", &self.shot)
            .field("radius", &self.radius)
            .finish_non_exhaustive()
    }
}

impl PhotonMap {
    /// Shoots `count` photons from `scene`'s lights through `geometry` (built over
    /// `scene.primitives()` in order) with `tracer`'s seed, Fresnel weighting, roulette and
    /// depth cap, keeping `which`, for lookups within `radius`. Photon i is a pure function
    /// of i and the seed: the map is the same for any thread count.
    ///
    /// # Panics
    /// If `radius` is not positive and finite.
    #[must_use]
    pub fn shoot(
        scene: &Scene,
        geometry: &dyn Intersect,
        tracer: &PathTracer,
        which: Photons,
        count: u32,
        radius: f32,
    ) -> Self {
        assert!(
            radius > 0.0 && radius.is_finite(),
            "the radius must be positive"
        );
        let settings = DistSettings {
            light_samples: 1,
            spp: 0,
            sobol: None,
            direct: tracer.base.direct,
            path: Some(tracer.roulette),
        };
        let view = View::new(scene, geometry, Some(settings));
        let sources = Sources::new(&view);
        let whitted = &tracer.base.base;
        let photon_tracer = Tracer {
            whitted,
            sources: &sources,
            roulette: tracer.roulette,
            seed: whitted.seed,
            keep: which,
        };
        let (photons, stats) = if sources.is_empty() || count == 0 {
            (Vec::new(), RenderStats::default())
        } else {
            shoot(&photon_tracer, &view, 0, count)
        };
        let mut map = Self::from_photons(&photons, u64::from(count), radius);
        map.stats = stats;
        map
    }

    /// A map of `photons` (some of a map's, say) out of `shot` photons shot, for lookups
    /// within `radius`.
    ///
    /// # Panics
    /// If `radius` is not positive and finite.
    #[must_use]
    pub fn from_photons(photons: &[Photon], shot: u64, radius: f32) -> Self {
        assert!(
            radius > 0.0 && radius.is_finite(),
            "the radius must be positive"
        );
        let mut grid = Grid::new();
        grid.build(photons, 2.0 * radius);
        Self {
            grid,
            shot,
            radius,
            stats: RenderStats::default(),
        }
    }

    /// The stored photons (in the grid's order).
    #[must_use]
    pub fn photons(&self) -> &[Photon] {
        self.grid.photons()
    }

    /// The photons shot (N), those whose sample carried nothing included.
    #[must_use]
    pub fn shot(&self) -> u64 {
        self.shot
    }

    /// The lookup radius r.
    #[must_use]
    pub fn radius(&self) -> f32 {
        self.radius
    }

    /// What shooting took: photon rays, photons emitted and stored.
    #[must_use]
    pub fn stats(&self) -> &RenderStats {
        &self.stats
    }

    /// The irradiance at `point` on a surface of unit normal `normal` (the side whose light
    /// is wanted): Σ Φ_p / (N π r²) over the photons within r that arrived from that side.
    #[must_use]
    pub fn irradiance(&self, point: Vec3, normal: Vec3) -> Vec3 {
        if self.shot == 0 {
            return Vec3::ZERO;
        }
        let r2 = self.radius * self.radius;
        // Summed in the order shot, whatever the grid's cells.
        let mut found: Vec<(u32, Vec3)> = Vec::new();
        self.grid.visit(point, self.radius, |i, p| {
            if p.point.distance_squared(point) < r2 && p.from.dot(normal) > 0.0 {
                found.push((i, p.flux));
            }
        });
        found.sort_unstable_by_key(|f| f.0);
        let sum: Vec3 = found.iter().map(|f| f.1).sum();
        sum / (self.shot as f32 * PI * r2)
    }
}
