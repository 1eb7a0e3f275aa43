//! The octree against brute force: same closest hit (bit-equal t, same primitive except for
//! exact ties), same occlusion answer, sane counters, no panics on degenerate input.

mod common;

use common::{Rng, degenerate_scene, random_ray, random_scene, transform_all};
use glam::Vec3;
use proptest::prelude::*;
use strahl_bvh::{Octree, OctreeParams};
use strahl_geometry::{
    Disk, Intersect, Primitive, PrimitiveList, Quad, Ray, Sphere, TraversalStats, Triangle,
};

/// Compares the octree with brute force over `rays` random rays; returns (hits, ties).
fn agree(
    prims: Vec<Primitive>,
    params: OctreeParams,
    rays: usize,
    half: f32,
    seed: u64,
) -> (usize, usize) {
    let octree = Octree::with_params(prims.clone(), params);
    let brute = PrimitiveList::new(prims);
    let mut rng = Rng::new(seed);
    let (mut hits, mut ties) = (0, 0);
    for k in 0..rays {
        let ray = random_ray(&mut rng, half, true);
        let (a, b) = (octree.intersect(&ray), brute.intersect(&ray));
        match (a, b) {
            (None, None) => {}
            (Some(a), Some(b)) => {
                hits += 1;
                assert_eq!(
                    a.t.to_bits(),
                    b.t.to_bits(),
                    "ray {k}: {ray:?}: {a:?} vs {b:?}"
                );
                if a.primitive == b.primitive {
                    assert_eq!(a, b, "ray {k}");
                } else {
                    // An exact tie: the octree's primitive alone gives the same t.
                    let alone = brute.primitives()[a.primitive as usize].intersect(&ray);
                    assert_eq!(alone.map(|h| h.t.to_bits()), Some(b.t.to_bits()), "ray {k}");
                    ties += 1;
                }
            }
            _ => panic!("ray {k}: {ray:?}: octree {a:?}, brute force {b:?}"),
        }
        assert_eq!(
            octree.occluded(&ray),
            brute.occluded(&ray),
            "ray {k}: {ray:?}"
        );
    }
    (hits, ties)
}

#[test]
fn random_scenes_agree_with_brute_force() {
    for (n, rays) in [(0, 500), (1, 2000), (10, 4000), (100, 4000), (2000, 4000)] {
        let prims = random_scene(&mut Rng::new(n as u64), n);
        let (hits, _) = agree(prims, OctreeParams::default(), rays, 10.0, 7 + n as u64);
        assert!(n < 100 || hits > rays / 10, "n = {n}: only {hits} hits");
    }
}

#[test]
fn degenerate_scenes_agree_with_brute_force() {
    for n in [1, 10, 100, 2000] {
        let prims = degenerate_scene(&mut Rng::new(100 + n as u64), n);
        agree(prims, OctreeParams::default(), 3000, 10.0, 11);
    }
    // Only degenerate primitives: nothing is stored, nothing is hit.
    let flat: Vec<Primitive> = vec![
        Triangle::new(Vec3::ZERO, Vec3::X, 2.0 * Vec3::X).into(),
        Sphere::new(Vec3::ZERO, 0.0).into(),
        Quad::new(Vec3::ZERO, Vec3::X, Vec3::X).into(),
    ];
    let octree = Octree::new(flat.clone());
    assert_eq!((octree.len(), octree.references()), (3, 0));
    agree(flat, OctreeParams::default(), 500, 2.0, 12);
}

#[test]
fn transformed_scenes_agree_with_brute_force() {
    let base = random_scene(&mut Rng::new(5), 500);
    for (s, t) in [
        (1e-3, Vec3::ZERO),
        (1e4, Vec3::ZERO),
        (1.0, Vec3::splat(1e5)),
        (1e-3, Vec3::new(1e5, -1e5, 3e4)),
    ] {
        let prims = transform_all(&base, s, t);
        let octree = Octree::new(prims.clone());
        let brute = PrimitiveList::new(prims);
        let mut rng = Rng::new(13);
        for _ in 0..3000 {
            let r = random_ray(&mut rng, 10.0, true);
            let ray = Ray {
                origin: s * r.origin + t,
                direction: s * r.direction,
                ..r
            };
            let (a, b) = (octree.intersect(&ray), brute.intersect(&ray));
            assert_eq!(
                a.map(|h| h.t.to_bits()),
                b.map(|h| h.t.to_bits()),
                "s {s} t {t}: {ray:?}"
            );
            assert_eq!(octree.occluded(&ray), brute.occluded(&ray));
        }
    }
}

#[test]
fn extreme_coordinates_agree_with_brute_force() {
    let mut rng = Rng::new(21);
    for scale in [1e-15f32, 1e-10, 1e10, 1e15] {
        let prims = transform_all(&random_scene(&mut rng, 200), scale, Vec3::ZERO);
        let octree = Octree::new(prims.clone());
        let brute = PrimitiveList::new(prims);
        for _ in 0..1000 {
            let r = random_ray(&mut rng, 10.0, false);
            let ray = Ray::new(scale * r.origin, r.direction);
            assert_eq!(
                octree.intersect(&ray).map(|h| (h.t.to_bits(), h.primitive)),
                brute.intersect(&ray).map(|h| (h.t.to_bits(), h.primitive)),
                "scale {scale}: {ray:?} {:?}",
                brute.intersect(&ray).map(|h| (
                    h,
                    brute.primitives()[h.primitive as usize],
                    common::reference_hit(
                        &brute.primitives()[h.primitive as usize],
                        ray.origin.as_dvec3(),
                        ray.direction.as_dvec3()
                    )
                ))
            );
            assert_eq!(octree.occluded(&ray), brute.occluded(&ray));
        }
    }
    // Coordinates near f32::MAX: the cross products overflow, so these are degenerate.
    let big = f32::MAX / 2.0;
    let prims: Vec<Primitive> = vec![
        Triangle::new(
            Vec3::splat(-big),
            Vec3::new(big, -big, 0.0),
            Vec3::splat(big),
        )
        .into(),
        Sphere::new(Vec3::splat(big), 1e38).into(),
        Disk::new(Vec3::ZERO, Vec3::Z, 1e38).into(),
    ];
    let octree = Octree::new(prims.clone());
    let brute = PrimitiveList::new(prims);
    for ray in [
        Ray::new(Vec3::new(1.0, 2.0, -5.0), Vec3::Z),
        Ray::new(Vec3::splat(-1e38), Vec3::ONE),
    ] {
        assert_eq!(octree.intersect(&ray), brute.intersect(&ray));
        assert_eq!(octree.occluded(&ray), brute.occluded(&ray));
    }
}

#[test]
fn parameters_and_accessors() {
    let prims = random_scene(&mut Rng::new(3), 300);
    let deep = Octree::with_params(
        prims.clone(),
        OctreeParams {
            max_depth: 40,
            max_primitives_per_leaf: 1,
        },
    );
    assert!(deep.depth() <= 20);
    let flat = Octree::with_params(
        prims.clone(),
        OctreeParams {
            max_depth: 0,
            max_primitives_per_leaf: 8,
        },
    );
    assert_eq!(
        (flat.node_count(), flat.depth(), flat.references()),
        (1, 0, 300)
    );
    let octree = Octree::new(prims.clone());
    assert_eq!(octree.len(), 300);
    assert!(!octree.is_empty() && Octree::new(Vec::new()).is_empty());
    assert!(octree.depth() <= 10 && octree.references() >= 300);
    assert_eq!(octree.aabb(), PrimitiveList::new(prims.clone()).aabb());
    for params in [
        OctreeParams {
            max_depth: 3,
            max_primitives_per_leaf: 2,
        },
        OctreeParams {
            max_depth: 20,
            max_primitives_per_leaf: 1,
        },
    ] {
        agree(prims.clone(), params, 1000, 10.0, 4);
    }
}

/// Coplanar overlapping quads: every cell the plane crosses gets all of them, so the build
/// stops instead of subdividing to the depth limit.
#[test]
fn coplanar_primitives_stop_subdivision() {
    let prims: Vec<Primitive> = (0..20)
        .map(|i| {
            Quad::new(
                Vec3::new(-5.0 - i as f32 * 0.01, -5.0, 0.0),
                10.0 * Vec3::X,
                10.0 * Vec3::Y,
            )
            .into()
        })
        .collect();
    let octree = Octree::new(prims.clone());
    assert!(octree.node_count() <= 9, "{} nodes", octree.node_count());
    agree(prims, OctreeParams::default(), 1000, 6.0, 8);
    // Two triangles crossing along a line, one reference per leaf asked for: the cells on the
    // line keep both, and are not split down to the depth limit.
    let crossing: Vec<Primitive> = vec![
        Triangle::new(
            Vec3::new(-5.0, -5.0, 0.1),
            Vec3::new(5.0, -5.0, 0.1),
            Vec3::new(0.3, 5.0, 0.1),
        )
        .into(),
        Triangle::new(
            Vec3::new(0.2, -5.0, -5.0),
            Vec3::new(0.2, 5.0, -5.0),
            Vec3::new(0.2, 0.3, 5.0),
        )
        .into(),
    ];
    let params = OctreeParams {
        max_depth: 20,
        max_primitives_per_leaf: 1,
    };
    let octree = Octree::with_params(crossing.clone(), params);
    assert!(octree.node_count() < 200, "{} nodes", octree.node_count());
    agree(crossing, params, 2000, 6.0, 9);
}

#[test]
fn counters() {
    let prims = random_scene(&mut Rng::new(2000), 2000);
    let octree = Octree::new(prims.clone());
    let brute = PrimitiveList::new(prims);
    let (mut so, mut sb) = (TraversalStats::default(), TraversalStats::default());
    let mut rng = Rng::new(99);
    let (rays, shadows) = (2000, 1500);
    for _ in 0..rays {
        let ray = random_ray(&mut rng, 10.0, false);
        assert_eq!(
            octree.intersect_counted(&ray, &mut so),
            brute.intersect_counted(&ray, &mut sb)
        );
    }
    for _ in 0..shadows {
        let ray = random_ray(&mut rng, 10.0, true);
        let mut one = TraversalStats::default();
        let blocked = octree.occluded_counted(&ray, &mut one);
        assert_eq!(blocked, brute.occluded_counted(&ray, &mut sb));
        assert!(one.early_exits <= u64::from(blocked));
        assert!(one.primitive_tests >= u64::from(blocked));
        so += one;
    }
    assert_eq!((so.rays, so.shadow_rays), (rays, shadows));
    assert_eq!((sb.rays, sb.shadow_rays), (rays, shadows));
    assert!(so.node_visits > 0 && so.early_exits > 0);
    let ratio = sb.primitive_tests as f64 / so.primitive_tests as f64;
    println!(
        "nodes {}, depth {}, references {}",
        octree.node_count(),
        octree.depth(),
        octree.references()
    );
    println!("octree {so:?}\nbrute  {sb:?}\nbrute/octree primitive tests: {ratio:.1}");
    // Measured: 227 (23 269 against 5 292 230 tests).
    assert!(ratio > 100.0, "ratio {ratio}");
}

#[test]
fn one_primitive_and_none() {
    let empty = Octree::new(Vec::new());
    let ray = Ray::new(Vec3::ZERO, Vec3::Z);
    let mut stats = TraversalStats::default();
    assert_eq!(empty.intersect_counted(&ray, &mut stats), None);
    assert!(!empty.occluded_counted(&ray, &mut stats));
    assert_eq!(
        (stats.rays, stats.shadow_rays, stats.primitive_tests),
        (1, 1, 0)
    );
    assert_eq!(empty.aabb(), strahl_geometry::Aabb::EMPTY);
    let one = Octree::new(vec![Sphere::new(Vec3::new(0.0, 0.0, 5.0), 1.0).into()]);
    let hit = one.intersect(&ray).unwrap();
    assert_eq!((hit.primitive, hit.t), (0, 4.0));
    assert!(one.occluded(&ray) && !one.occluded(&ray.with_range(0.0, 3.9)));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// Random small scenes and rays from proptest's own generator.
    #[test]
    fn proptest_small_scenes(seed in any::<u64>(), n in 0usize..60, leaf in 1u32..6, depth in 0u32..12) {
        let prims = degenerate_scene(&mut Rng::new(seed), n);
        agree(prims, OctreeParams { max_depth: depth, max_primitives_per_leaf: leaf }, 200, 10.0, seed ^ 1);
    }
}
