//! Brute force or a BVH: the scene-level choice, by a measured primitive count.

use glam::Vec3;
use strahl_geometry::{Hit, Intersect, Primitive, PrimitiveList, Ray, TraversalStats};

use crate::{Bvh, Quality};

/// Up to this many primitives brute force answers queries faster than a BVH, so
/// [`Accelerator::new`] uses it ("skip what a scene does not need").
///
/// Measured by the `bvh` benchmark (`cargo bench --bench bvh -- crossover`): camera rays
/// through random triangle soups, 1 thread, medians of 4 scenes × 5 rounds, with the wide
/// layout's AVX2 kernels (AMD EPYC, 2 cores). Brute force was 1.43× the BVH's rate at 1
/// triangle, 1.06× at 2, 0.72× at 4, 0.55× at 8 and 0.03× at 256: the crossover lies between
/// 2 and 4 (one 8-wide node test and one four-triangle leaf test cost about what two scalar
/// triangle tests do). With obvhs's compressed layout it lay between 4 and 8.
pub const BRUTE_FORCE_MAX_PRIMITIVES: usize = 2;

/// The geometry of a scene behind one [`Intersect`]: brute force for a handful of primitives,
/// a [`Bvh`] otherwise.
///
/// ```
/// use strahl_bvh::Accelerator;
/// use strahl_geometry::{Intersect, Primitive, Ray, Sphere};
/// use glam::Vec3;
///
/// let few: Vec<Primitive> = vec![Sphere::new(Vec3::ZERO, 1.0).into()];
/// assert!(matches!(Accelerator::new(few), Accelerator::BruteForce(_)));
/// let many: Vec<Primitive> = (0..1000).map(|i| Sphere::new(Vec3::X * i as f32, 0.4).into()).collect();
/// let acc = Accelerator::new(many);
/// assert!(matches!(acc, Accelerator::Bvh(_)));
/// assert_eq!(acc.intersect(&Ray::new(Vec3::new(7.0, 0.0, -2.0), Vec3::Z)).unwrap().primitive, 7);
/// ```
#[derive(Clone, Debug)]
pub enum Accelerator {
    /// Every ray against every primitive.
    BruteForce(PrimitiveList),
    /// A bounding volume hierarchy.
    Bvh(Box<Bvh>),
}

impl Accelerator {
    /// Brute force up to [`BRUTE_FORCE_MAX_PRIMITIVES`] primitives, else a BVH of default
    /// quality.
    #[must_use]
    pub fn new(primitives: Vec<Primitive>) -> Self {
        if primitives.len() <= BRUTE_FORCE_MAX_PRIMITIVES {
            Self::BruteForce(PrimitiveList::new(primitives))
        } else {
            Self::Bvh(Box::new(Bvh::new(&primitives)))
        }
    }

    /// As [`Accelerator::new`] for moving primitives (`motion[i]` over the shutter interval):
    /// a BVH whenever anything moves, since brute force places no primitive in time.
    ///
    /// # Panics
    /// If `motion.len() != primitives.len()`.
    #[must_use]
    pub fn with_motion(primitives: Vec<Primitive>, motion: &[Vec3]) -> Self {
        assert_eq!(
            motion.len(),
            primitives.len(),
            "one displacement per primitive"
        );
        if motion.iter().all(|m| *m == Vec3::ZERO) {
            Self::new(primitives)
        } else {
            Self::Bvh(Box::new(Bvh::with_motion(
                &primitives,
                motion,
                Quality::default(),
            )))
        }
    }
}

impl Intersect for Accelerator {
    fn intersect(&self, ray: &Ray) -> Option<Hit> {
        match self {
            Self::BruteForce(l) => l.intersect(ray),
            Self::Bvh(b) => b.intersect(ray),
        }
    }
    fn occluded(&self, ray: &Ray) -> bool {
        match self {
            Self::BruteForce(l) => l.occluded(ray),
            Self::Bvh(b) => b.occluded(ray),
        }
    }
    fn intersect_counted(&self, ray: &Ray, stats: &mut TraversalStats) -> Option<Hit> {
        match self {
            Self::BruteForce(l) => l.intersect_counted(ray, stats),
            Self::Bvh(b) => b.intersect_counted(ray, stats),
        }
    }
    fn occluded_counted(&self, ray: &Ray, stats: &mut TraversalStats) -> bool {
        match self {
            Self::BruteForce(l) => l.occluded_counted(ray, stats),
            Self::Bvh(b) => b.occluded_counted(ray, stats),
        }
    }
}
