//! Shared helpers for the tests: a seeded generator, random scenes and rays.
#![allow(dead_code)]

use glam::{DVec3, Vec3};
use strahl_geometry::{Disk, Primitive, Quad, Ray, Sphere, Triangle};

/// SplitMix64: small, seeded, good enough for test inputs.
pub(crate) struct Rng(u64);

impl Rng {
    pub(crate) fn new(seed: u64) -> Self {
        Self(seed)
    }
    pub(crate) fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub(crate) fn f32(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 / (1u64 << 24) as f32
    }
    pub(crate) fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.f32()
    }
    /// Log-uniform in [lo, hi].
    pub(crate) fn log(&mut self, lo: f32, hi: f32) -> f32 {
        (lo.ln() + (hi.ln() - lo.ln()) * self.f32()).exp()
    }
    pub(crate) fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
    pub(crate) fn in_box(&mut self, half: f32) -> Vec3 {
        Vec3::new(
            self.range(-half, half),
            self.range(-half, half),
            self.range(-half, half),
        )
    }
    pub(crate) fn unit(&mut self) -> Vec3 {
        loop {
            let v = self.in_box(1.0);
            let l = v.length_squared();
            if l > 1e-4 && l <= 1.0 {
                return v / l.sqrt();
            }
        }
    }
}

/// A random primitive centred in `[-half, half]³` with a size log-uniform in `[lo, hi]`.
pub(crate) fn random_primitive(rng: &mut Rng, half: f32, lo: f32, hi: f32) -> Primitive {
    let c = rng.in_box(half);
    let s = rng.log(lo, hi);
    match rng.below(4) {
        0 => Triangle::new(c + s * rng.unit(), c + s * rng.unit(), c + s * rng.unit()).into(),
        1 => Sphere::new(c, 0.5 * s).into(),
        2 => Quad::new(c, s * rng.unit(), s * rng.unit()).into(),
        _ => Disk::new(c, rng.unit(), 0.5 * s).into(),
    }
}

/// A random scene of `n` primitives in `[-10, 10]³`, sizes from 10⁻³ to 10.
pub(crate) fn random_scene(rng: &mut Rng, n: usize) -> Vec<Primitive> {
    (0..n)
        .map(|_| random_primitive(rng, 10.0, 1e-3, 10.0))
        .collect()
}

/// `random_scene` with degenerate and extreme primitives mixed in: zero-area triangles, zero
/// spheres, tiny primitives (10⁻⁶) and huge ones (10⁴).
pub(crate) fn degenerate_scene(rng: &mut Rng, n: usize) -> Vec<Primitive> {
    let mut prims = random_scene(rng, n);
    for k in 0..n.div_ceil(10) {
        let c = rng.in_box(10.0);
        let d = rng.unit();
        let extra: Primitive = match k % 6 {
            0 => Triangle::new(c, c, c + d).into(),
            1 => Triangle::new(c, c + d, c + 2.0 * d).into(),
            2 => Sphere::new(c, 0.0).into(),
            3 => Triangle::new(c, c + 1e-6 * rng.unit(), c + 1e-6 * rng.unit()).into(),
            4 => Quad::new(c, 1e4 * rng.unit(), 1e4 * rng.unit()).into(),
            _ => Sphere::new(c + 1e4 * d, 1e4).into(),
        };
        let at = rng.below(prims.len() + 1);
        prims.insert(at, extra);
    }
    prims
}

/// The primitive mapped by `x ↦ s x + t`.
pub(crate) fn transform(p: &Primitive, s: f32, t: Vec3) -> Primitive {
    let m = |v: Vec3| s * v + t;
    match p {
        Primitive::Triangle(tr) => Triangle::new(m(tr.v0), m(tr.v1), m(tr.v2)).into(),
        Primitive::Sphere(sp) => Sphere::new(m(sp.center), s * sp.radius).into(),
        Primitive::Quad(q) => Quad::new(m(q.origin), s * q.edge0, s * q.edge1).into(),
        Primitive::Disk(d) => Disk::new(m(d.center), d.normal, s * d.radius).into(),
    }
}

pub(crate) fn transform_all(prims: &[Primitive], s: f32, t: Vec3) -> Vec<Primitive> {
    prims.iter().map(|p| transform(p, s, t)).collect()
}

/// A random ray for a scene in `[-half, half]³`: origin inside or outside, direction random or
/// toward a random point of the scene, interval `(0, ∞)` or a random `t_max`.
pub(crate) fn random_ray(rng: &mut Rng, half: f32, finite_t: bool) -> Ray {
    let origin = if rng.below(2) == 0 {
        rng.in_box(1.2 * half)
    } else {
        4.0 * half * rng.unit()
    };
    let dir = if rng.below(2) == 0 {
        rng.unit()
    } else {
        (rng.in_box(half) - origin).normalize_or(Vec3::X)
    };
    let dir = dir * rng.log(0.1, 10.0);
    let ray = Ray::new(origin, dir);
    if finite_t && rng.below(2) == 0 {
        ray.with_range(0.0, rng.range(0.0, 8.0 * half / dir.length()))
    } else {
        ray
    }
}

/// The f64 hit of the line `o + t d` (`t > 0`) with `p`: `(t, margin)`, where `margin` is the
/// distance in world units from the hit point to the primitive's boundary (for a sphere, how
/// far the line passes inside its silhouette), and planar shapes hit at a grazing angle
/// (|cos| < 10⁻³) get margin 0. `None` if the f64 line misses by more than nothing.
pub(crate) fn reference_hit(p: &Primitive, o: DVec3, d: DVec3) -> Option<(f64, f64)> {
    let planar = |q: DVec3, e0: DVec3, e1: DVec3| -> Option<(f64, DVec3, f64)> {
        let n = e0.cross(e1);
        let den = d.dot(n);
        if den == 0.0 {
            return None;
        }
        let t = (q - o).dot(n) / den;
        let cos = den.abs() / (d.length() * n.length());
        Some((t, o + t * d, cos))
    };
    let edge_dist = |x: DVec3, a: DVec3, b: DVec3, inside: DVec3| -> f64 {
        // Signed distance from x to the line ab, positive on the side of `inside`.
        let e = (b - a).normalize();
        let perp = (x - a) - e * (x - a).dot(e);
        let toward = (inside - a) - e * (inside - a).dot(e);
        perp.length() * perp.dot(toward).signum()
    };
    match p {
        Primitive::Triangle(t) => {
            let (a, b, c) = (t.v0.as_dvec3(), t.v1.as_dvec3(), t.v2.as_dvec3());
            let (tt, x, cos) = planar(a, b - a, c - a)?;
            let m = edge_dist(x, a, b, c)
                .min(edge_dist(x, b, c, a))
                .min(edge_dist(x, c, a, b));
            Some((tt, if cos < 1e-3 { 0.0 } else { m }))
        }
        Primitive::Quad(q) => {
            let o0 = q.origin.as_dvec3();
            let (e0, e1) = (q.edge0.as_dvec3(), q.edge1.as_dvec3());
            let (tt, x, cos) = planar(o0, e0, e1)?;
            let (a, b, c, dd) = (o0, o0 + e0, o0 + e0 + e1, o0 + e1);
            let m = edge_dist(x, a, b, c)
                .min(edge_dist(x, b, c, a))
                .min(edge_dist(x, c, dd, a))
                .min(edge_dist(x, dd, a, b));
            Some((tt, if cos < 1e-3 { 0.0 } else { m }))
        }
        Primitive::Disk(dk) => {
            let c = dk.center.as_dvec3();
            let n = dk.normal.as_dvec3();
            let den = d.dot(n);
            if den == 0.0 {
                return None;
            }
            let tt = (c - o).dot(n) / den;
            let cos = den.abs() / d.length();
            let m = f64::from(dk.radius) - (o + tt * d - c).length();
            Some((tt, if cos < 1e-3 { 0.0 } else { m }))
        }
        Primitive::Sphere(s) => {
            let c = s.center.as_dvec3();
            let r = f64::from(s.radius);
            let dn = d.normalize();
            let oc = o - c;
            let along = -oc.dot(dn);
            let perp = (oc + along * dn).length();
            let m = r - perp;
            let h = (r * r - perp * perp).max(0.0).sqrt();
            let t_near = (along - h) / d.length();
            let t_far = (along + h) / d.length();
            let tt = if t_near > 0.0 { t_near } else { t_far };
            Some((tt, m))
        }
    }
}
