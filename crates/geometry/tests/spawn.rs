//! Secondary rays spawned from a `SurfacePoint` never hit the surface they leave, at any scale
//! and distance from the origin; and frames are orthonormal.

mod common;

use common::Rng;
use glam::Vec3;
use strahl_geometry::{
    Disk, Frame, Intersect, Primitive, PrimitiveList, Quad, Ray, Sphere, Triangle,
};

/// A random direction on the side of `n` (or the other side).
fn hemisphere(rng: &mut Rng, n: Vec3, same_side: bool) -> Vec3 {
    let d = rng.unit();
    let d = if (d.dot(n) > 0.0) == same_side { d } else { -d };
    // Keep away from exactly tangent directions, which a plane cannot resolve.
    if d.dot(n).abs() < 1e-3 {
        if same_side { n } else { -n }
    } else {
        d
    }
}

fn random_primitive(rng: &mut Rng, scale: f32, centre: Vec3) -> Primitive {
    let v = |rng: &mut Rng| rng.cube(scale) + centre;
    match rng.below(4) {
        0 => Triangle::new(v(rng), v(rng), v(rng)).into(),
        1 => Sphere::new(v(rng), scale * rng.range(0.2, 1.0)).into(),
        2 => Quad::new(v(rng), rng.cube(scale), rng.cube(scale)).into(),
        _ => Disk::new(v(rng), rng.unit(), scale * rng.range(0.2, 1.0)).into(),
    }
}

#[test]
fn spawned_rays_do_not_hit_their_own_surface() {
    let mut rng = Rng::new(21);
    let (mut tested, mut self_hits) = (0, 0);
    for i in 0..200_000 {
        let scale = rng.log_range(1e-3, 1e3);
        let centre = if i % 2 == 0 {
            rng.cube(1e5)
        } else {
            rng.cube(scale)
        };
        // Below about 10⁻⁴ of its distance from the origin (~1000 ulps) a shape is not
        // resolved by f32 coordinates at all.
        if scale < 1e-4 * centre.abs().max_element() {
            continue;
        }
        let prim = random_primitive(&mut rng, scale, centre);
        if prim.is_degenerate() || prim.area() < 1e-2 * scale * scale {
            continue;
        }
        let eye = Ray::new(
            prim.aabb().center() + rng.unit() * scale * rng.log_range(2.0, 1e3),
            Vec3::ZERO,
        );
        let target = prim.aabb().center() + rng.cube(0.5 * scale);
        let eye = Ray {
            direction: target - eye.origin,
            ..eye
        };
        let Some(hit) = prim.intersect(&eye) else {
            continue;
        };
        let at = prim.surface(&eye, &hit);
        let (p, n) = (at.point, at.normal);
        let list = PrimitiveList::new(vec![prim]);
        tested += 1;
        // Leaving on either side: a planar shape must not be hit at all; a sphere, entered,
        // only at its far side, not within a few offsets of the starting point.
        for same_side in [true, false] {
            let d = hemisphere(&mut rng, n, same_side);
            let ray = at.spawn(d);
            if let Some(h) = list.intersect(&ray) {
                let far_side = match prim {
                    Primitive::Sphere(s) if !same_side => {
                        // The exact exit distance from the spawned origin, in f64.
                        let f = (ray.origin - s.center).as_dvec3();
                        let d = ray.direction.as_dvec3();
                        let b = f.dot(d);
                        let c = f.dot(f) - (s.radius as f64).powi(2);
                        let exit = -b + (b * b - c).sqrt();
                        (h.t as f64 - exit).abs() < 1e-3 * s.radius as f64
                    }
                    _ => false,
                };
                if !far_side {
                    self_hits += 1;
                }
            }
        }
        // A shadow ray toward a point light on the normal's side is not blocked by the surface
        // (for a sphere: a light outside, where the outward normal points).
        let light = p + hemisphere(&mut rng, n, true) * scale * rng.log_range(0.1, 10.0);
        if list.occluded(&at.spawn_to(light)) {
            self_hits += 1;
        }
    }
    assert!(tested > 50_000, "{tested}");
    assert_eq!(
        self_hits, 0,
        "{self_hits} of {tested} surface points re-hit their surface"
    );
}

#[test]
fn shadow_rays_between_two_surfaces_see_no_blocker() {
    let mut rng = Rng::new(22);
    let mut tested = 0;
    for i in 0..100_000 {
        let scale = rng.log_range(1e-3, 1e3);
        let centre = if i % 2 == 0 {
            rng.cube(1e5)
        } else {
            Vec3::ZERO
        };
        // Two parallel quads facing each other at distance `gap`, at least 2¹⁰ ulps of their
        // coordinates (the offset moves a point by up to 256 ulps per axis) and 2⁻¹⁴.
        let ulp = |x: f32| f32::from_bits(x.abs().to_bits() + 1) - x.abs();
        // Near the origin the offset is the absolute 2⁻¹⁶ per axis instead.
        let gap = (scale * rng.log_range(1e-2, 10.0))
            .max(1024.0 * ulp(centre.abs().max_element() + scale))
            .max(4.0 / 65536.0);
        let (e0, e1) = (Vec3::X * scale, Vec3::Z * scale);
        let a = Quad::new(centre, e0, e1);
        let b = Quad::new(centre + Vec3::Y * gap, e0, e1);
        let list = PrimitiveList::new(vec![a.into(), b.into()]);
        let pa = a.point(glam::Vec2::new(rng.f32(), rng.f32()));
        let pb = b.point(glam::Vec2::new(rng.f32(), rng.f32()));
        let (na, nb) = (a.normal().unwrap(), b.normal().unwrap());
        assert!(
            !list.occluded(&Ray::spawn_between(pa, na, pb, nb)),
            "{pa} {pb} {gap}"
        );
        assert!(
            !list.occluded(&Ray::spawn_between(pb, nb, pa, na)),
            "{pb} {pa} {gap}"
        );
        tested += 1;
    }
    assert_eq!(tested, 100_000);
}

#[test]
fn frames_are_orthonormal_and_right_handed() {
    let mut rng = Rng::new(23);
    let mut zs: Vec<Vec3> = (0..100_000).map(|_| rng.unit()).collect();
    zs.extend([
        Vec3::Z,
        -Vec3::Z,
        Vec3::X,
        -Vec3::Y,
        Vec3::new(0.0, 1e-7, -1.0).normalize(),
    ]);
    for z in zs {
        let f = Frame::from_z(z);
        for (a, b) in [(f.x, f.y), (f.y, f.z), (f.z, f.x)] {
            assert!(a.dot(b).abs() < 1e-5, "{f:?}");
        }
        for v in [f.x, f.y, f.z] {
            assert!((v.length() - 1.0).abs() < 1e-5, "{f:?}");
        }
        assert!((f.x.cross(f.y) - f.z).length() < 1e-5, "{f:?}");
    }
}

/// Walls on the coordinate planes of a box of size `l` (the Cornell box's right wall and floor
/// lie on x = 0 and y = 0): points near the planes and the corners, whose own coordinates are
/// tiny while the walls' are large. Rays leave on both sides without hitting the wall.
#[test]
fn points_near_coordinate_planes_of_large_walls() {
    let mut rng = Rng::new(24);
    let mut self_hits = 0;
    let mut tested = 0;
    for l in [1e-3_f32, 1.0, 556.0, 1e4] {
        let walls: [Primitive; 3] = [
            Triangle::new(Vec3::ZERO, Vec3::new(0.0, l, 0.0), Vec3::new(0.0, 0.0, l)).into(),
            Triangle::new(Vec3::ZERO, Vec3::new(0.0, 0.0, l), Vec3::new(l, 0.0, 0.0)).into(),
            Quad::new(Vec3::ZERO, Vec3::new(l, 0.0, 0.0), Vec3::new(0.0, l, 0.0)).into(),
        ];
        for wall in walls {
            let list = PrimitiveList::new(vec![wall]);
            let n = wall.normal(Vec3::ZERO);
            for _ in 0..20_000 {
                // Points near a corner or an edge of the wall (log-uniform coordinates).
                let target = wall.aabb().min
                    + (wall.aabb().max - wall.aabb().min)
                        * Vec3::new(
                            rng.log_range(1e-6, 0.5),
                            rng.log_range(1e-6, 0.5),
                            rng.log_range(1e-6, 0.5),
                        );
                let target = target - n * n.dot(target);
                let eye = Ray::new(target + (n + 0.3 * rng.unit()) * l, Vec3::ZERO);
                let eye = Ray {
                    direction: target - eye.origin,
                    ..eye
                };
                let Some(hit) = list.intersect(&eye) else {
                    continue;
                };
                let at = wall.surface(&eye, &hit);
                tested += 1;
                for same_side in [true, false] {
                    if list.occluded(&at.spawn(hemisphere(&mut rng, n, same_side))) {
                        self_hits += 1;
                    }
                }
                let light =
                    at.point + hemisphere(&mut rng, n, true) * l * rng.log_range(1e-2, 10.0);
                if list.occluded(&at.spawn_to(light)) {
                    self_hits += 1;
                }
            }
        }
    }
    assert!(tested > 100_000, "{tested}");
    assert_eq!(self_hits, 0, "{self_hits} self-hits of {tested} points");
}
