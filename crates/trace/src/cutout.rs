//! Alpha cut-outs: the scene's geometry with the cut-out points skipped, as an `Intersect`.

use strahl_geometry::{Hit, Intersect, Ray};

use crate::view::View;

/// The most cut-out surfaces one ray passes through before it counts as blocked (a guard
/// against a pathological stack of cut-outs; real foliage stays far below).
const MAX_LAYERS: u32 = 256;

/// `view`'s geometry with the cut-out points skipped: a hit there restarts the query just
/// beyond it (`t_min = t`, hits at `t ≤ t_min` are ignored), for closest hits and shadow rays
/// alike.
pub(crate) struct Cutouts<'v, 'a>(pub(crate) &'v View<'a>);

impl Cutouts<'_, '_> {
    /// The first hit along `ray` that is not cut out, or the last one met if `MAX_LAYERS`
    /// cut-outs come first.
    fn first_solid(&self, ray: &Ray, closest: bool) -> Option<Hit> {
        let mut r = *ray;
        for _ in 0..MAX_LAYERS {
            let hit = self.0.geometry.intersect(&r)?;
            if !self.0.is_cut(&hit) {
                return Some(hit);
            }
            if hit.t.is_nan() || hit.t <= r.t_min {
                return closest.then_some(hit);
            }
            r.t_min = hit.t;
        }
        None
    }
}

impl Intersect for Cutouts<'_, '_> {
    fn intersect(&self, ray: &Ray) -> Option<Hit> {
        self.first_solid(ray, true)
    }

    fn occluded(&self, ray: &Ray) -> bool {
        self.first_solid(ray, false).is_some()
    }
}
