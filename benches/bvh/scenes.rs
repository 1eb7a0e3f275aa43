//! The benchmark's meshes and rays.

use strahl::geometry::{Intersect, Primitive, PrimitiveList, Ray, Triangle};
use strahl::glam::Vec3;
use strahl::sampling::Pcg32;

/// A latitude–longitude sphere of radius 1 with `2 n²` triangles (`n` rings of `n` segments).
pub(crate) fn sphere(n: u32) -> Vec<Triangle> {
    let p = |i: u32, j: u32| {
        let theta = std::f32::consts::PI * i as f32 / n as f32;
        let phi = 2.0 * std::f32::consts::PI * j as f32 / n as f32;
        Vec3::new(
            theta.sin() * phi.cos(),
            theta.cos(),
            theta.sin() * phi.sin(),
        )
    };
    let mut tris = Vec::with_capacity(2 * (n * n) as usize);
    for i in 0..n {
        for j in 0..n {
            let (a, b, c, d) = (p(i, j), p(i + 1, j), p(i + 1, j + 1), p(i, j + 1));
            tris.push(Triangle::new(a, b, c));
            tris.push(Triangle::new(a, c, d));
        }
    }
    tris
}

/// `n` random triangles of edge about `size` in the unit cube (a "soup").
pub(crate) fn soup(n: usize, size: f32, seed: u64) -> Vec<Triangle> {
    let mut rng = Pcg32::new(seed, 1);
    let mut v = || Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32());
    (0..n)
        .map(|_| {
            let c = v() * 2.0 - 1.0;
            Triangle::new(c, c + (v() - 0.5) * size, c + (v() - 0.5) * size)
        })
        .collect()
}

/// The Cornell box's 38 triangles (the built-in preset).
pub(crate) fn cornell_box() -> Vec<Triangle> {
    let (prims, _, _) = strahl::scene::presets::cornell_box().primitives();
    prims
        .into_iter()
        .map(|p| match p {
            Primitive::Triangle(t) => t,
            _ => unreachable!("the Cornell box is all triangles"),
        })
        .collect()
}

pub(crate) fn primitives(tris: &[Triangle]) -> Vec<Primitive> {
    tris.iter().map(|&t| t.into()).collect()
}

/// Camera rays (coherent): a pinhole at `eye` looking at `target`, `res × res` pixels, a 40°
/// field of view.
pub(crate) fn camera_rays(eye: Vec3, target: Vec3, res: u32) -> Vec<Ray> {
    let w = (target - eye).normalize();
    let u = w.cross(Vec3::Y).normalize();
    let v = u.cross(w);
    let tan = 20f32.to_radians().tan();
    let mut rays = Vec::with_capacity((res * res) as usize);
    for j in 0..res {
        for i in 0..res {
            let sx = (2.0 * (i as f32 + 0.5) / res as f32 - 1.0) * tan;
            let sy = (1.0 - 2.0 * (j as f32 + 0.5) / res as f32) * tan;
            rays.push(Ray::new(eye, (w + sx * u + sy * v).normalize()));
        }
    }
    rays
}

/// Incoherent rays: from the hit points of `primary` (offset off the surface) in uniformly
/// random directions; rays that hit nothing are replaced by rays from random points of the
/// scene's box.
pub(crate) fn incoherent_rays(
    scene: &PrimitiveList,
    bvh: &dyn Intersect,
    primary: &[Ray],
    seed: u64,
) -> Vec<Ray> {
    let mut rng = Pcg32::new(seed, 2);
    let b = scene.aabb();
    primary
        .iter()
        .map(|r| {
            let z = 1.0 - 2.0 * rng.next_f32();
            let phi = 2.0 * std::f32::consts::PI * rng.next_f32();
            let s = (1.0 - z * z).max(0.0).sqrt();
            let d = Vec3::new(s * phi.cos(), s * phi.sin(), z);
            match bvh.intersect(r) {
                Some(hit) => {
                    let prim = &scene.primitives()[hit.primitive as usize];
                    prim.surface(r, &hit).spawn(d)
                }
                None => {
                    let o = b.min
                        + (b.max - b.min)
                            * Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32());
                    Ray::new(o, d)
                }
            }
        })
        .collect()
}

/// Shadow rays from the hit points of `primary` to a point light.
pub(crate) fn shadow_rays(
    scene: &PrimitiveList,
    bvh: &dyn Intersect,
    primary: &[Ray],
    light: Vec3,
) -> Vec<Ray> {
    primary
        .iter()
        .filter_map(|r| {
            let hit = bvh.intersect(r)?;
            let prim = &scene.primitives()[hit.primitive as usize];
            Some(prim.surface(r, &hit).spawn_to(light))
        })
        .collect()
}
