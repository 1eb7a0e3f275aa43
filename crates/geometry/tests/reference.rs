//! Each intersector against an independent f64 computation on random rays, including rays
//! that start 10⁵ units away and rays that graze the shape.
//!
//! The reference evaluates the same f32 inputs in f64 with the textbook formulas. The f32 test
//! forms differences such as `v − o` of magnitude `m = |o − shape| + size`, each rounded by up
//! to `ε m` (ε = 2⁻²⁴, f32's unit roundoff), and chains about ten more operations on them. So
//! away from the shape's boundary, outside a band of `K ε m` (K = 16, a little more than the
//! operation count), the two must agree on hit or miss, and the hit distances within the same
//! bound (divided by the cosine of the incidence angle where a plane is involved).

mod common;

use common::Rng;
use glam::Vec3;
use strahl_geometry::{Aabb, Disk, Frame, Quad, Ray, Sphere, Triangle, gamma};

const EPS: f64 = f32::EPSILON as f64 * 0.5;
const K: f64 = 16.0;

/// A ray toward `target` from 0.5 to 10⁵ units away (log-uniform), with a random interval end
/// two times in three.
fn ray_through(rng: &mut Rng, target: Vec3) -> Ray {
    let origin = target + rng.unit() * rng.log_range(0.5, 1e5);
    let ray = Ray::new(origin, (target - origin).normalize());
    if rng.below(3) == 0 {
        ray
    } else {
        ray.with_range(0.0, rng.log_range(1.0, 2e5))
    }
}

/// Somewhere in the cube of half-size 10⁵ a third of the time, else near the origin.
fn place(rng: &mut Rng, i: u32) -> Vec3 {
    if i.is_multiple_of(3) {
        rng.cube(1e5)
    } else {
        rng.cube(1.0)
    }
}

/// Compares one f32 result with the f64 reference: `margin` is the reference's signed distance
/// inside the shape's boundary, `t` its hit distance, `band` the uncertainty of both.
struct Tally {
    checked: u32,
    hits: u32,
}

impl Tally {
    fn compare(&mut self, what: &str, ray: &Ray, got: Option<f32>, t: f64, margin: f64, band: f64) {
        let inside_t = t > ray.t_min as f64 + band && t < ray.t_max as f64 - band;
        let outside_t = t < ray.t_min as f64 - band || t > ray.t_max as f64 + band;
        if margin > band && inside_t {
            let got = got.unwrap_or_else(|| panic!("{what} missed {ray:?}, reference t {t}"));
            assert!(
                (got as f64 - t).abs() <= band,
                "{what}: t {got} vs {t} ± {band}"
            );
            self.checked += 1;
            self.hits += 1;
        } else if margin < -band || outside_t {
            assert!(
                got.is_none(),
                "{what}: false hit {ray:?} (got {got:?}), reference t {t}, margin {margin}, band {band}"
            );
            self.checked += 1;
        }
    }
}

#[test]
fn triangle_matches_f64_reference() {
    let mut rng = Rng::new(11);
    let mut tally = Tally {
        checked: 0,
        hits: 0,
    };
    for i in 0..300_000 {
        let c = place(&mut rng, i);
        let tri = Triangle::new(rng.cube(1.0) + c, rng.cube(1.0) + c, rng.cube(1.0) + c);
        if tri.area() < 1e-2 {
            continue;
        }
        // Barycentrics in [-0.15, 1]² folded: about a third of the targets lie outside.
        let (u, v) = (rng.range(-0.15, 1.0), rng.range(-0.15, 1.0));
        let (u, v) = if u + v > 1.15 {
            (1.0 - u, 1.0 - v)
        } else {
            (u, v)
        };
        let ray = ray_through(&mut rng, tri.point(Vec3::new(1.0 - u - v, u, v)));
        // Möller–Trumbore in f64.
        let (o, d) = (ray.origin.as_dvec3(), ray.direction.as_dvec3());
        let v0 = tri.v0.as_dvec3();
        let (e1, e2) = (tri.v1.as_dvec3() - v0, tri.v2.as_dvec3() - v0);
        let p = d.cross(e2);
        let det = e1.dot(p);
        let cos = (det / e1.cross(e2).length()).abs();
        if cos < 1e-3 {
            continue;
        }
        let (s, q) = (o - v0, (o - v0).cross(e1));
        let (bu, bv, t) = (s.dot(p) / det, d.dot(q) / det, e2.dot(q) / det);
        let m = (ray.origin - tri.centroid()).length() as f64 + 2.0;
        let band = K * EPS * m / cos;
        // Barycentric margin, as a distance: times the triangle's size √area.
        let margin = (1.0 - bu - bv).min(bu).min(bv) * (tri.area() as f64).sqrt();
        tally.compare(
            "triangle",
            &ray,
            tri.intersect(&ray).map(|h| h.t),
            t,
            margin,
            band,
        );
    }
    assert!(
        tally.checked > 250_000 && tally.hits > 100_000,
        "{} checked, {} hits",
        tally.checked,
        tally.hits
    );
}

#[test]
fn sphere_matches_f64_reference_far_and_grazing() {
    let mut rng = Rng::new(12);
    let mut tally = Tally {
        checked: 0,
        hits: 0,
    };
    for i in 0..300_000 {
        let sphere = Sphere::new(place(&mut rng, i), rng.log_range(0.1, 10.0));
        let r = sphere.radius;
        let target = if i % 2 == 1 {
            // Grazing: aim at a point (1 ± 10⁻³) r from the centre; seen from far away the line
            // passes the centre at about that distance.
            sphere.center + rng.unit() * r * rng.range(0.999, 1.001)
        } else {
            sphere.center + rng.cube(1.2 * r)
        };
        let ray = ray_through(&mut rng, target);
        // The textbook quadratic in f64 (29 more bits than f32 covers its cancellation here).
        let (o, d) = (ray.origin.as_dvec3(), ray.direction.as_dvec3());
        let f = o - sphere.center.as_dvec3();
        let (a, b, c) = (d.dot(d), f.dot(d), f.dot(f) - (r as f64).powi(2));
        let dist = (f - (b / a) * d).length();
        let disc = b * b - a * c;
        let m = f.length() + r as f64;
        let band = K * EPS * m;
        // Near the silhouette t moves like √(r · Δdist): the root's error there.
        let t_band = band + 4.0 * (r as f64 * band).sqrt();
        let got = sphere.intersect(&ray).map(|h| h.t);
        let margin = r as f64 - dist;
        if disc < 0.0 {
            tally.compare("sphere", &ray, got, f64::NAN, margin, band);
            continue;
        }
        let (t0, t1) = ((-b - disc.sqrt()) / a, (-b + disc.sqrt()) / a);
        // The near root if it is in the interval, else the far one.
        let t = if t0 > ray.t_min as f64 + t_band {
            t0
        } else {
            t1
        };
        if (t0 - ray.t_min as f64).abs() <= t_band || margin.abs() <= band {
            continue;
        }
        tally.compare("sphere", &ray, got, t, margin, t_band);
    }
    assert!(
        tally.checked > 200_000 && tally.hits > 100_000,
        "{} checked, {} hits",
        tally.checked,
        tally.hits
    );
}

/// The textbook quadratic in f32 fails where the stable form does not: for rays 10⁵ away the
/// discriminant b² − ac is lost to cancellation.
#[test]
fn textbook_sphere_quadratic_fails_far_away() {
    let sphere = Sphere::new(Vec3::new(0.0, 0.0, 1e5), 1.0);
    let ray = Ray::new(Vec3::new(0.5, 0.0, 0.0), Vec3::Z);
    let f = ray.origin - sphere.center;
    let (b, c) = (f.dot(ray.direction), f.dot(f) - 1.0);
    let t_textbook = -b - (b * b - c).max(0.0).sqrt();
    let expect = 1e5 - 0.75_f64.sqrt();
    let hit = sphere.intersect(&ray).unwrap();
    assert!(
        (hit.t as f64 - expect).abs() < 0.01,
        "stable: {} vs {expect}",
        hit.t
    );
    assert!(
        (t_textbook as f64 - expect).abs() > 0.1,
        "textbook f32 happened to be accurate"
    );
}

#[test]
fn quad_and_disk_match_f64_reference() {
    let mut rng = Rng::new(13);
    let mut tally = Tally {
        checked: 0,
        hits: 0,
    };
    for i in 0..200_000 {
        let c = place(&mut rng, i);
        if i % 2 == 0 {
            let quad = Quad::new(rng.cube(1.0) + c, rng.cube(1.0), rng.cube(1.0));
            if quad.area() < 0.05 {
                continue;
            }
            let uv = glam::Vec2::new(rng.range(-0.15, 1.15), rng.range(-0.15, 1.15));
            let ray = ray_through(&mut rng, quad.point(uv));
            let (o, d) = (ray.origin.as_dvec3(), ray.direction.as_dvec3());
            let (e0, e1) = (quad.edge0.as_dvec3(), quad.edge1.as_dvec3());
            let n = e0.cross(e1);
            let cos = n.normalize().dot(d).abs();
            if cos < 1e-3 {
                continue;
            }
            let t = (quad.origin.as_dvec3() - o).dot(n) / d.dot(n);
            let rel = o + t * d - quad.origin.as_dvec3();
            let (u, v) = (
                rel.cross(e1).dot(n) / n.dot(n),
                e0.cross(rel).dot(n) / n.dot(n),
            );
            let m = (ray.origin - quad.origin).length() as f64 + 2.0;
            // Cramer's rule divides by det = |e₀||e₁| sin α · cos: thin quads amplify by 1/sin α.
            let sin = n.length() / (e0.length() * e1.length());
            let band = K * EPS * m / (cos * sin);
            let size = (quad.area() as f64).sqrt();
            let margin = u.min(v).min(1.0 - u).min(1.0 - v) * size;
            tally.compare(
                "quad",
                &ray,
                quad.intersect(&ray).map(|h| h.t),
                t,
                margin,
                band,
            );
        } else {
            let disk = Disk::new(rng.cube(1.0) + c, rng.unit(), rng.range(0.3, 1.0));
            let f = Frame::from_z(disk.normal);
            let target = disk.center
                + disk.radius * 1.2 * (rng.range(-1.0, 1.0) * f.x + rng.range(-1.0, 1.0) * f.y);
            let ray = ray_through(&mut rng, target);
            let (o, d) = (ray.origin.as_dvec3(), ray.direction.as_dvec3());
            let n = disk.normal.as_dvec3();
            let cos = n.dot(d).abs();
            if cos < 1e-3 {
                continue;
            }
            let t = (disk.center.as_dvec3() - o).dot(n) / d.dot(n);
            let rho = (o + t * d - disk.center.as_dvec3()).length();
            let m = (ray.origin - disk.center).length() as f64 + 1.0;
            let band = K * EPS * m / cos;
            let margin = disk.radius as f64 - rho;
            tally.compare(
                "disk",
                &ray,
                disk.intersect(&ray).map(|h| h.t),
                t,
                margin,
                band,
            );
        }
    }
    assert!(
        tally.checked > 150_000 && tally.hits > 50_000,
        "{} checked, {} hits",
        tally.checked,
        tally.hits
    );
}

/// The slab test is conservative: whenever a triangle inside a box is hit, the box is hit, and
/// its interval contains the hit's t up to the triangle test's own rounding of t. A BVH on
/// these boxes therefore never loses a hit (it may only order near-ties within that rounding).
#[test]
fn aabb_test_is_conservative() {
    let mut rng = Rng::new(14);
    let mut hits = 0;
    for i in 0..300_000 {
        let c = place(&mut rng, i);
        // Flat triangles give boxes of zero thickness, the hard case.
        let mut v = [rng.cube(1.0) + c, rng.cube(1.0) + c, rng.cube(1.0) + c];
        if i % 2 == 0 {
            let axis = rng.below(3);
            let plane = v[0][axis];
            for p in &mut v {
                p[axis] = plane;
            }
        }
        let tri = Triangle::new(v[0], v[1], v[2]);
        let target = tri.centroid() + rng.cube(0.3);
        let ray = ray_through(&mut rng, target);
        if let Some(hit) = tri.intersect(&ray) {
            let (t0, t1) = tri
                .aabb()
                .intersect(&ray)
                .unwrap_or_else(|| panic!("box missed: {ray:?} {tri:?}"));
            // The triangle test's own error in t (the bound of `triangle_matches_f64_reference`).
            let cos = tri.normal().unwrap().dot(ray.direction).abs();
            let m = (ray.origin - tri.centroid()).length() + 2.0;
            let slack = K as f32 * f32::EPSILON * 0.5 * m / cos.max(1e-6);
            assert!(
                t0 - slack <= hit.t && hit.t <= t1 + slack,
                "{t0} {} {t1}",
                hit.t
            );
            hits += 1;
        }
    }
    assert!(hits > 50_000, "{hits}");
    let b = Aabb::new(Vec3::ZERO, Vec3::ONE);
    // A ray in the plane of a face, parallel to it: on the closed box; above it: off.
    for origin in [
        Vec3::new(-1.0, 0.5, 0.0),
        Vec3::new(-1.0, 0.0, 1.0),
        Vec3::new(-1.0, 1.0, 1.0),
    ] {
        assert_eq!(
            b.intersect(&Ray::new(origin, Vec3::X)),
            Some((1.0, 2.0 * (1.0 + 2.0 * gamma(3))))
        );
    }
    assert!(
        b.intersect(&Ray::new(Vec3::new(-1.0, 0.5, 1.5), Vec3::X))
            .is_none()
    );
    // A degenerate (flat) box is hit by a ray crossing it.
    let flat = Aabb::new(Vec3::new(0.0, 0.0, 1.0), Vec3::new(1.0, 1.0, 1.0));
    assert!(
        flat.intersect(&Ray::new(Vec3::new(0.5, 0.5, 0.0), Vec3::Z))
            .is_some()
    );
}
