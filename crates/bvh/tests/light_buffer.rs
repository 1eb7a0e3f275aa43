//! The Light Buffer against brute force: the same occlusion answer for shadow rays toward
//! point lights, and counters that show empty cells answering at once.

mod common;

use common::{Rng, degenerate_scene, random_ray, random_scene};
use glam::Vec3;
use strahl_bvh::{LightBuffer, Octree};
use strahl_geometry::{Intersect, Primitive, PrimitiveList, Ray, Sphere, TraversalStats};

/// Random surface points of the scene (with their normals), found by tracing random rays.
fn surface_points(prims: &[Primitive], rng: &mut Rng, n: usize) -> Vec<(Vec3, Vec3)> {
    let octree = Octree::new(prims.to_vec());
    let mut out = Vec::new();
    for _ in 0..50 * n {
        if out.len() == n {
            break;
        }
        let ray = random_ray(rng, 10.0, false);
        if let Some(hit) = octree.intersect(&ray) {
            let p = &prims[hit.primitive as usize];
            let x = p.surface_point(&ray, &hit);
            out.push((x, p.normal(x)));
        }
    }
    out
}

/// Lights inside the scene, outside it, and 10⁻³ and 10⁻⁵ off a surface.
fn lights(points: &[(Vec3, Vec3)], rng: &mut Rng) -> Vec<Vec3> {
    let mut l = vec![rng.in_box(8.0), 30.0 * rng.unit()];
    if let (Some(&(p, n)), Some(&(q, m))) = (points.first(), points.get(1)) {
        l.push(p + 1e-3 * n);
        l.push(q + 1e-5 * m);
    }
    l
}

#[derive(Default)]
struct Tally {
    rays: u64,
    blocked: u64,
    empty: u64,
    lb: TraversalStats,
    brute: TraversalStats,
}

fn check(prims: Vec<Primitive>, res: u32, points: usize, seed: u64, tally: &mut Tally) {
    let mut rng = Rng::new(seed);
    let pts = surface_points(&prims, &mut rng, points);
    let ls = lights(&pts, &mut rng);
    let lb = LightBuffer::new(prims.clone(), &ls, res);
    println!(
        "{} primitives, res {res}: {} cells, {} references",
        prims.len(),
        lb.cell_count(),
        lb.references()
    );
    assert_eq!(lb.cell_count(), ls.len() * 6 * (res * res) as usize);
    let brute = PrimitiveList::new(prims);
    for (li, &light) in ls.iter().enumerate() {
        // Surface points, and free points in space (no surface: normal arbitrary).
        let free = (0..points / 4).map(|_| (rng.in_box(12.0), rng.unit()));
        for (p, n) in pts.iter().copied().chain(free) {
            let ray = Ray::spawn_to(p, n, light);
            let mut one = TraversalStats::default();
            let got = lb.occluded_counted(li, &ray, &mut one);
            let want = brute.occluded_counted(&ray, &mut tally.brute);
            assert_eq!(got, want, "light {li} at {light}, res {res}: {ray:?}");
            assert_eq!(got, lb.occluded(li, &ray));
            assert_eq!(one.shadow_rays, 1);
            if lb.candidates(li, ray.origin - light).is_empty() {
                assert_eq!(
                    (one.node_visits, one.primitive_tests, one.early_exits),
                    (1, 0, 1)
                );
                tally.empty += 1;
            }
            tally.rays += 1;
            tally.blocked += u64::from(got);
            tally.lb += one;
        }
    }
}

#[test]
fn shadow_rays_agree_with_brute_force() {
    let mut tally = Tally::default();
    for (k, n) in [0usize, 1, 10, 100, 2000].into_iter().enumerate() {
        for res in [1, 8, 64] {
            let prims = if k % 2 == 0 {
                random_scene(&mut Rng::new(n as u64 + 1), n)
            } else {
                degenerate_scene(&mut Rng::new(n as u64 + 1), n)
            };
            check(prims, res, 3000, 31 * n as u64 + u64::from(res), &mut tally);
        }
    }
    println!(
        "{} shadow rays, {} blocked, {} from empty cells\nlight buffer {:?}\nbrute force  {:?}",
        tally.rays, tally.blocked, tally.empty, tally.lb, tally.brute
    );
    assert!(tally.rays >= 100_000, "{} rays", tally.rays);
    assert!(tally.blocked > tally.rays / 10 && tally.blocked < tally.rays * 9 / 10);
    assert!(tally.empty > 1000 && tally.lb.early_exits >= tally.empty);
    assert_eq!(tally.lb.shadow_rays, tally.rays);
}

/// On the 2000-primitive scene at resolution 64 the Light Buffer needs far fewer tests.
#[test]
fn fewer_tests_than_brute_force() {
    let mut tally = Tally::default();
    check(
        random_scene(&mut Rng::new(77), 2000),
        64,
        3000,
        5,
        &mut tally,
    );
    let ratio = tally.brute.primitive_tests as f64 / tally.lb.primitive_tests as f64;
    println!("brute/light buffer primitive tests: {ratio:.1}");
    assert!(ratio > 20.0, "ratio {ratio}");
}

/// Rays that do not point at the light break the precondition; they are answered by brute
/// force, so the answer is still right.
#[test]
fn other_rays_fall_back_to_brute_force() {
    let prims = random_scene(&mut Rng::new(8), 300);
    let light = Vec3::new(1.0, 2.0, 3.0);
    let lb = LightBuffer::new(prims.clone(), &[light], 8);
    let brute = PrimitiveList::new(prims);
    let mut rng = Rng::new(9);
    let mut stats = TraversalStats::default();
    for _ in 0..3000 {
        let ray = random_ray(&mut rng, 10.0, true);
        assert_eq!(
            lb.occluded_counted(0, &ray, &mut stats),
            brute.occluded(&ray)
        );
    }
    assert_eq!(stats.node_visits, 0);
    // A ray past the light, and one starting at the light.
    let past = Ray::new(Vec3::ZERO, light).with_range(0.0, 3.0);
    assert_eq!(lb.occluded(0, &past), brute.occluded(&past));
    let at = Ray::new(light, Vec3::X);
    assert_eq!(lb.occluded(0, &at), brute.occluded(&at));
}

#[test]
fn lights_inside_and_on_primitives() {
    // A light inside a sphere: every cell lists it, every shadow ray is blocked.
    let prims: Vec<Primitive> = vec![Sphere::new(Vec3::ZERO, 2.0).into()];
    let lb = LightBuffer::new(prims, &[Vec3::new(0.5, 0.0, 0.0)], 4);
    assert_eq!(lb.references(), lb.cell_count());
    let mut rng = Rng::new(1);
    for _ in 0..100 {
        let p = 5.0 * rng.unit();
        assert!(lb.occluded(0, &Ray::spawn_to(p, rng.unit(), Vec3::new(0.5, 0.0, 0.0))));
    }
    // A light on a surface point: listed everywhere, and agreeing with brute force.
    let prims = random_scene(&mut Rng::new(4), 50);
    let mut rng = Rng::new(6);
    let (q, _) = surface_points(&prims, &mut rng, 1)[0];
    let lb = LightBuffer::new(prims.clone(), &[q], 8);
    let brute = PrimitiveList::new(prims);
    for (p, n) in surface_points(brute.primitives(), &mut rng, 500) {
        let ray = Ray::spawn_to(p, n, q);
        assert_eq!(lb.occluded(0, &ray), brute.occluded(&ray));
    }
}

#[test]
fn accessors_and_empty_scene() {
    let lb = LightBuffer::new(Vec::new(), &[Vec3::ZERO, Vec3::ONE], 3);
    assert_eq!(
        (lb.resolution(), lb.cell_count(), lb.references()),
        (3, 2 * 54, 0)
    );
    assert_eq!(lb.lights(), &[Vec3::ZERO, Vec3::ONE]);
    let mut stats = TraversalStats::default();
    let ray = Ray::spawn_to(Vec3::new(5.0, 0.0, 0.0), Vec3::X, Vec3::ONE);
    assert!(!lb.occluded_counted(1, &ray, &mut stats));
    assert_eq!(
        (stats.shadow_rays, stats.node_visits, stats.early_exits),
        (1, 1, 1)
    );
    let none = LightBuffer::new(Vec::new(), &[], 1);
    assert_eq!(none.cell_count(), 0);
}

#[test]
#[should_panic(expected = "resolution must be positive")]
fn zero_resolution_panics() {
    let _ = LightBuffer::new(Vec::new(), &[Vec3::ZERO], 0);
}
