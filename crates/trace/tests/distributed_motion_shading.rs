//! Motion blur of shaded surfaces and of shadows: the instant of a pixel sample must hold for
//! the whole ray tree, the hit point on the moving surface and every secondary ray.
//!
//! - A floor sliding within its own plane covers the same plane at every instant: its image
//!   under a point light is the image of the still floor.
//! - A moving occluder under a point light: at floor point p the shadow covers p for the
//!   fraction of the shutter during which the segment p → light crosses the occluder, a linear
//!   ramp, so the expected pixel is the Lambert radiance times the unshadowed fraction,
//!   box-filtered over the pixel (exact in closed form along x, 64-point midpoint rule along
//!   the footprint otherwise).

mod common;

use common::{camera_ray, hit_plane, lambert, quad};
use glam::{DVec3, Vec2, Vec3};
use strahl_bvh::Accelerator;
use strahl_sampling::Pattern;
use strahl_scene::{Camera, Light, Material, ObjectDesc, Scene};
use strahl_trace::{Distributed, Whitted};

const RHO: f32 = 0.5;
const I: f32 = 4.0;

fn distributed(spp: u32) -> Distributed {
    Distributed {
        base: Whitted {
            samples_per_pixel: spp,
            pattern: Pattern::Jittered,
            seed: 3,
            ..Whitted::default()
        },
        light_samples: 1,
        stratified: false,
        ..Distributed::default()
    }
}

fn moving_geometry(scene: &Scene) -> Accelerator {
    let (p, _, m) = scene.primitives();
    Accelerator::with_motion(p, &m)
}

fn camera() -> Camera {
    // Looking straight down from (0, 0.5, 0): image right is world −x.
    Camera::new(Vec3::new(0.0, 0.5, 0.0), Vec3::ZERO, Vec3::Z, 90.0, 48, 16).with_shutter(0.0, 1.0)
}

fn floor(motion: Vec3) -> ObjectDesc {
    ObjectDesc::mesh(
        "floor",
        quad(
            Vec3::new(-10.0, 0.0, -10.0),
            Vec3::new(0.0, 0.0, 20.0),
            Vec3::new(20.0, 0.0, 0.0),
        ),
        "floor",
    )
    .moving(motion)
}

const LIGHT: Vec3 = Vec3::new(0.3, 2.0, 0.2);

#[test]
fn floor_sliding_in_its_plane_shades_like_a_still_floor() {
    let build = |motion: Vec3| {
        Scene::builder()
            .camera(camera())
            .material("floor", Material::diffuse(Vec3::splat(RHO)))
            .object(floor(motion))
            .light(Light::point(LIGHT, Vec3::splat(I)))
            .build()
            .unwrap()
    };
    let (still, sliding) = (build(Vec3::ZERO), build(Vec3::new(1.5, 0.0, 0.0)));
    let d = distributed(16);
    let a = d.render(&still, &moving_geometry(&still));
    let b = d.render(&sliding, &moving_geometry(&sliding));
    assert!(b.stats.drawn.time > 0);
    let mut worst = 0.0f32;
    for y in 0..16 {
        for x in 0..48 {
            let (p, q) = (a.film.mean(x, y).x, b.film.mean(x, y).x);
            worst = worst.max((p - q).abs() / p);
        }
    }
    eprintln!("sliding floor: largest relative difference from the still floor {worst:e}");
    // The same film positions in both; only the f32 rounding of the hit points differs.
    assert!(worst < 1e-4, "largest relative difference {worst}");
}

#[test]
fn moving_occluder_casts_a_blurred_shadow() {
    // A half-plane occluder x ≥ X0 + t d at height H_O under a point light at height H_L
    // above x = l: floor point x is in shadow at instant t iff the segment to the light
    // crosses height H_O at x + (l − x) H_O / H_L ≥ X0 + t d, i.e. the shadow edge is at
    // x_s(t) = l + (X0 + t d − l) H_L / (H_L − H_O).
    const H_O: f64 = 1.0;
    const X0: f64 = -0.3;
    const MOVE: f64 = 0.3;
    let light = DVec3::new(0.0, 2.0, 0.0);
    let scene = Scene::builder()
        .camera(camera())
        .material("floor", Material::diffuse(Vec3::splat(RHO)))
        .material("black", Material::default())
        .object(floor(Vec3::ZERO))
        .object(
            ObjectDesc::mesh(
                "occluder",
                quad(
                    Vec3::new(X0 as f32, H_O as f32, -10.0),
                    Vec3::new(0.0, 0.0, 20.0),
                    Vec3::new(20.0, 0.0, 0.0),
                ),
                "black",
            )
            .moving(Vec3::new(MOVE as f32, 0.0, 0.0)),
        )
        .light(Light::point(light.as_vec3(), Vec3::splat(I)))
        .build()
        .unwrap();
    let cam = *scene.camera();
    let spp = 256;
    let r = distributed(spp).render(&scene, &moving_geometry(&scene));
    let scale = (light.y) / (light.y - H_O);
    // The unshadowed fraction of the shutter at floor x: the shadow covers x ≥ x_s(t).
    let lit = |x: f64| {
        let t = ((x - light.x) / scale + light.x - X0) / MOVE;
        1.0 - t.clamp(0.0, 1.0)
    };
    let mut worst = 0.0f64;
    let mut ramp = 0;
    for py in 0..cam.height() {
        for px in 0..cam.width() {
            const Q: u32 = 16;
            let mut e = 0.0;
            for j in 0..Q {
                for i in 0..Q {
                    let film = Vec2::new(
                        px as f32 + (i as f32 + 0.5) / Q as f32,
                        py as f32 + (j as f32 + 0.5) / Q as f32,
                    );
                    let (o, d) = camera_ray(&cam, film);
                    let p = hit_plane(o, d, DVec3::Y, 0.0).unwrap();
                    let l = lambert(
                        DVec3::splat(f64::from(RHO)),
                        DVec3::splat(f64::from(I)),
                        light,
                        p,
                        DVec3::Y,
                    );
                    e += l.x * lit(p.x);
                }
            }
            let expected = e / f64::from(Q * Q);
            let got = f64::from(r.film.mean(px, py).x);
            // Per sample the value is the Lambert radiance or 0: a Bernoulli mean of at most
            // (max radiance)² / 4N variance.
            let max = lambert(
                DVec3::splat(f64::from(RHO)),
                DVec3::splat(f64::from(I)),
                light,
                DVec3::new(light.x, 0.0, light.z),
                DVec3::Y,
            )
            .x;
            let se = max / (2.0 * f64::from(spp).sqrt());
            worst = worst.max((got - expected).abs() / se);
            if expected > 0.0 && got < expected * 0.99 {
                ramp += 1;
            }
        }
    }
    eprintln!("moving occluder: worst |error| / se {worst:.2}, {ramp} pixels in the penumbra");
    assert!(worst < 5.0, "worst |error| / se {worst}");
}
