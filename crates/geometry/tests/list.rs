//! The brute-force list against the shapes' own tests, and degenerate input.

mod common;

use common::Rng;
use glam::Vec3;
use strahl_geometry::{Disk, Intersect, Primitive, PrimitiveList, Quad, Ray, Sphere, Triangle};

fn random_scene(rng: &mut Rng, n: usize) -> Vec<Primitive> {
    (0..n)
        .map(|_| {
            let c = rng.cube(5.0);
            match rng.below(4) {
                0 => Triangle::new(c + rng.cube(1.0), c + rng.cube(1.0), c + rng.cube(1.0)).into(),
                1 => Sphere::new(c, rng.range(0.1, 1.0)).into(),
                2 => Quad::new(c, rng.cube(1.0), rng.cube(1.0)).into(),
                _ => Disk::new(c, rng.unit(), rng.range(0.1, 1.0)).into(),
            }
        })
        .collect()
}

/// The list's closest hit is the minimum over its primitives' own hits (the first of equal
/// ones), and `occluded` agrees with `intersect`.
#[test]
fn list_closest_hit_is_minimum_of_shape_hits() {
    let mut rng = Rng::new(31);
    for _ in 0..50 {
        let prims = random_scene(&mut rng, 40);
        let list = PrimitiveList::new(prims.clone());
        for _ in 0..500 {
            let ray = Ray::new(rng.cube(8.0), rng.unit()).with_range(0.0, rng.range(1.0, 20.0));
            let want = prims
                .iter()
                .enumerate()
                .filter_map(|(i, p)| p.intersect(&ray).map(|h| (h.t, i)))
                .fold(None, |best: Option<(f32, usize)>, h| match best {
                    Some(b) if b.0 <= h.0 => Some(b),
                    _ => Some(h),
                });
            let got = list.intersect(&ray).map(|h| (h.t, h.primitive as usize));
            assert_eq!(got, want);
            assert_eq!(list.occluded(&ray), want.is_some());
        }
    }
}

#[test]
fn degenerate_input_neither_panics_nor_hits() {
    let p = Vec3::new(1.0, 2.0, 3.0);
    let degenerate: Vec<Primitive> = vec![
        Triangle::new(p, p, p).into(),
        Triangle::new(Vec3::ZERO, Vec3::X, 2.0 * Vec3::X).into(),
        Triangle::new(Vec3::ZERO, Vec3::X, Vec3::splat(f32::NAN)).into(),
        Sphere::new(p, 0.0).into(),
        Sphere::new(p, f32::NAN).into(),
        Quad::new(p, Vec3::X, 2.0 * Vec3::X).into(),
    ];
    for prim in &degenerate {
        assert!(prim.is_degenerate(), "{prim:?}");
    }
    let list = PrimitiveList::new(degenerate);
    let mut rng = Rng::new(32);
    for _ in 0..10_000 {
        let ray = Ray::new(rng.cube(4.0), rng.cube(1.0));
        assert_eq!(list.intersect(&ray), None, "{ray:?}");
    }
    // Rays with a zero or NaN direction, or an empty interval, hit nothing and do not panic.
    let sphere = PrimitiveList::new(vec![Sphere::new(Vec3::ZERO, 1.0).into()]);
    for ray in [
        Ray::new(Vec3::new(0.0, 0.0, -3.0), Vec3::ZERO),
        Ray::new(Vec3::new(0.0, 0.0, -3.0), Vec3::splat(f32::NAN)),
        Ray::new(Vec3::new(0.0, 0.0, -3.0), Vec3::Z).with_range(5.0, 1.0),
    ] {
        assert!(!ray.is_valid() || ray.t_min > ray.t_max);
        assert_eq!(sphere.intersect(&ray), None, "{ray:?}");
    }
    assert_eq!(
        PrimitiveList::default().intersect(&Ray::new(Vec3::ZERO, Vec3::X)),
        None
    );
}
