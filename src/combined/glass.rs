//! The radiosity pass's view of glass with a photon pass: form-factor rays refract through it,
//! shadow rays stop at it; documented on [`Caustics`](super::Caustics).

use glam::Vec3;
use strahl_bvh::Accelerator;
use strahl_geometry::{Hit, Intersect, Primitive, Ray};
use strahl_scene::Scene;
use strahl_trace::optics::{reflect, refract};

/// The most glass surfaces a form-factor ray passes before it counts as lost.
const MAX_INTERFACES: u32 = 8;

/// The patches' geometry (their triangles, in order) with the scene's glass apart: a ray that
/// meets glass before a patch goes on refracted (by Snell's law with the glass's η; inside
/// beyond the critical angle, reflected), so that a patch's ray-cast form factors reach the
/// patches it sees through the glass, focused as they are; a shadow ray stops at glass (the
/// photon pass brings the light through it).
pub(crate) struct ThroughGlass<'a> {
    patches: &'a Accelerator,
    glass: Accelerator,
    primitives: Vec<Primitive>,
    /// η of each glass primitive.
    ior: Vec<f32>,
}

impl<'a> ThroughGlass<'a> {
    /// `scene`'s transmissive objects beside `patches`; `None` if it has none.
    pub(crate) fn new(scene: &Scene, patches: &'a Accelerator) -> Option<Self> {
        let (prims, owner, _) = scene.primitives();
        let (mut primitives, mut ior) = (Vec::new(), Vec::new());
        for (p, o) in prims.into_iter().zip(owner) {
            let m = scene.material(scene.objects()[o as usize].material);
            if m.transmission != Vec3::ZERO {
                primitives.push(p);
                ior.push(m.ior);
            }
        }
        if primitives.is_empty() {
            return None;
        }
        Some(Self {
            patches,
            glass: Accelerator::new(primitives.clone()),
            primitives,
            ior,
        })
    }
}

impl Intersect for ThroughGlass<'_> {
    fn intersect(&self, ray: &Ray) -> Option<Hit> {
        let mut r = *ray;
        for _ in 0..MAX_INTERFACES {
            let patch = self.patches.intersect(&r);
            let limit = patch.map_or(r.t_max, |h| h.t);
            let Some(g) = self.glass.intersect(&r.with_range(r.t_min, limit)) else {
                return patch;
            };
            let at = self.primitives[g.primitive as usize].surface(&r, &g);
            let d = r.direction.normalize();
            let front = at.normal.dot(d) < 0.0;
            let (n, eta) = if front {
                (at.normal, 1.0 / self.ior[g.primitive as usize])
            } else {
                (-at.normal, self.ior[g.primitive as usize])
            };
            let dir = refract(d, n, eta).unwrap_or_else(|| reflect(d, n));
            r = at.spawn(dir);
        }
        None
    }

    fn occluded(&self, ray: &Ray) -> bool {
        self.patches.occluded(ray) || self.glass.occluded(ray)
    }
}
