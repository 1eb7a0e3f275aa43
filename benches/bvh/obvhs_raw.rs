//! Raw obvhs: its own builders, traversal and (non-watertight) triangle test, on the same
//! triangles and rays; the baseline for the wrapper's overhead.

use std::time::Duration;

use obvhs::{BvhBuildParams, ray::RayHit};
use strahl::geometry::{Ray, Triangle};

pub(crate) struct Raw {
    cw: obvhs::cwbvh::CwBvh,
    cw_tris: Vec<obvhs::triangle::Triangle>,
}

fn convert(t: &Triangle) -> obvhs::triangle::Triangle {
    obvhs::triangle::Triangle {
        v0: t.v0.into(),
        v1: t.v1.into(),
        v2: t.v2.into(),
    }
}

pub(crate) fn build_cwbvh(tris: &[Triangle], params: BvhBuildParams) -> obvhs::cwbvh::CwBvh {
    let o: Vec<_> = tris.iter().map(convert).collect();
    obvhs::cwbvh::builder::build_cwbvh_from_tris(&o, params, &mut Duration::default())
}

pub(crate) fn build_bvh2(tris: &[Triangle], params: BvhBuildParams) -> obvhs::bvh2::Bvh2 {
    let o: Vec<_> = tris.iter().map(convert).collect();
    obvhs::bvh2::builder::build_bvh2_from_tris(&o, params, &mut Duration::default())
}

impl Raw {
    pub(crate) fn new(tris: &[Triangle], params: BvhBuildParams) -> Self {
        let o: Vec<_> = tris.iter().map(convert).collect();
        let cw = obvhs::cwbvh::builder::build_cwbvh_from_tris(&o, params, &mut Duration::default());
        // Re-laid in leaf order, as obvhs's documentation recommends.
        let cw_tris = cw
            .primitive_indices
            .iter()
            .map(|&i| o[i as usize])
            .collect();
        Self { cw, cw_tris }
    }

    fn ray(r: &Ray) -> obvhs::ray::Ray {
        obvhs::ray::Ray::new(r.origin.into(), r.direction.into(), r.t_min, r.t_max)
    }

    pub(crate) fn cw_closest(&self, r: &Ray) -> bool {
        let mut hit = RayHit::none();
        self.cw.ray_traverse(Self::ray(r), &mut hit, |ray, id| {
            self.cw_tris[id].intersect(ray)
        })
    }

    pub(crate) fn cw_occluded(&self, r: &Ray) -> bool {
        !self
            .cw
            .ray_traverse_miss(Self::ray(r), |ray, id| self.cw_tris[id].intersect(ray))
    }
}
