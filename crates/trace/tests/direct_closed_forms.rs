//! Direct light next to an emitter against Howell's closed forms (J. R. Howell, *A Catalog of
//! Radiation Heat Transfer Configuration Factors*, 3rd ed., C-11 and C-14): a diffuse unit
//! square (ρ = 0.5) lit by a unit square emitter (L_e = 10), either sharing an edge at a right
//! angle (C-14, F = 0.200044) or parallel and directly opposed at distance 1 (C-11,
//! F = 0.199825).
//!
//! The receiver radiance at x is ρ/π · E(x) = ρ L_e F(dx → emitter), and the camera looks
//! straight at the receiver from between the squares with the receiver exactly filling the
//! image: the image plane is parallel to the receiver, so equal pixels cover equal areas and
//! the image mean is the area average, ρ L_e F(receiver → emitter). At the shared edge of
//! C-14 every point is next to the emitter (the point form factor tends to ½ there), the case
//! where sampling the emitter by area has unbounded variance (1.4 % off at 256 spp on `main`
//! before the direct-light module).

mod common;

use common::{geometry, quad};
use glam::Vec3;
use strahl_scene::{Camera, Material, ObjectDesc, Scene};
use strahl_trace::{DirectLight, Distributed, EmitterSampling, LightSelection, Strategy, Whitted};

const RHO: f32 = 0.5;
const LE: f32 = 10.0;

/// Howell C-11: parallel, directly opposed rectangles a × b at distance c, X = a/c, Y = b/c.
fn parallel(x: f64, y: f64) -> f64 {
    let (x2, y2) = (x * x, y * y);
    2.0 / (std::f64::consts::PI * x * y)
        * (((1.0 + x2) * (1.0 + y2) / (1.0 + x2 + y2)).sqrt().ln()
            + x * (1.0 + y2).sqrt() * (x / (1.0 + y2).sqrt()).atan()
            + y * (1.0 + x2).sqrt() * (y / (1.0 + x2).sqrt()).atan()
            - x * x.atan()
            - y * y.atan())
}

/// Howell C-14: rectangles at a right angle sharing an edge of length l, the receiver w wide
/// (away from the edge) and the emitter h high; W = w/l, H = h/l.
fn perpendicular(w: f64, h: f64) -> f64 {
    let (w2, h2) = (w * w, h * h);
    let s = w2 + h2;
    let log = ((1.0 + w2) * (1.0 + h2) / (1.0 + s)).ln()
        + w2 * (w2 * (1.0 + s) / ((1.0 + w2) * s)).ln()
        + h2 * (h2 * (1.0 + s) / ((1.0 + h2) * s)).ln();
    (w * (1.0 / w).atan() + h * (1.0 / h).atan() - s.sqrt() * (1.0 / s.sqrt()).atan() + 0.25 * log)
        / (std::f64::consts::PI * w)
}

/// The receiver [0, 1]² in the plane z = 0 (normal +z) and the emitter: in the plane y = 1
/// facing −y (C-14), or z = 1 facing −z (C-11). The camera at (½, ½, ½) looks down −z with
/// a 90° field of view: the receiver fills the image exactly.
fn scene(perpendicular: bool, size: u32) -> Scene {
    let emitter = if perpendicular {
        quad(Vec3::new(0.0, 1.0, 0.0), Vec3::X, Vec3::Z)
    } else {
        quad(Vec3::new(0.0, 0.0, 1.0), Vec3::Y, Vec3::X)
    };
    Scene::builder()
        .camera(Camera::new(
            Vec3::splat(0.5),
            Vec3::new(0.5, 0.5, 0.0),
            Vec3::Y,
            90.0,
            size,
            size,
        ))
        .material("receiver", Material::diffuse(Vec3::splat(RHO)))
        .material("lamp", Material::emissive(Vec3::splat(LE)))
        .object(ObjectDesc::mesh(
            "receiver",
            quad(Vec3::ZERO, Vec3::X, Vec3::Y),
            "receiver",
        ))
        .object(ObjectDesc::mesh("lamp", emitter, "lamp"))
        .build()
        .unwrap()
}

/// The image mean's relative error against ρ L_e F and its standard error (pixels are
/// independent estimates).
fn mean_error(scene: &Scene, tracer: &Distributed, f: f64) -> (f64, f64) {
    let film = tracer.render(scene, &geometry(scene)).film;
    let (w, h) = (film.width(), film.height());
    let truth = f64::from(RHO * LE) * f;
    let (mut sum, mut var) = (0.0, 0.0);
    for y in 0..h {
        for x in 0..w {
            sum += f64::from(film.mean(x, y).x);
            var += f64::from(film.variance_of_mean(x, y).x);
        }
    }
    let n = f64::from(w * h);
    (sum / n / truth - 1.0, var.sqrt() / n / truth)
}

fn tracer(direct: DirectLight) -> Distributed {
    Distributed {
        base: Whitted {
            samples_per_pixel: 256,
            ..Distributed::default().base
        },
        direct,
        ..Distributed::default()
    }
}

#[test]
fn howell_closed_forms() {
    assert!((perpendicular(1.0, 1.0) - 0.200044).abs() < 1e-6);
    assert!((parallel(1.0, 1.0) - 0.199825).abs() < 1e-6);
    for (name, perp, f) in [
        (
            "C-14 (perpendicular, common edge)",
            true,
            perpendicular(1.0, 1.0),
        ),
        ("C-11 (parallel, opposed)", false, parallel(1.0, 1.0)),
    ] {
        let scene = scene(perp, 32);
        // For scale, area sampling of the emitter (the estimator before solid angles).
        let area = DirectLight {
            strategy: Strategy::Light,
            selection: LightSelection::All,
            sampling: EmitterSampling::Area,
        };
        let (ea, sa) = mean_error(&scene, &tracer(area), f);
        let (e, se) = mean_error(&scene, &tracer(DirectLight::default()), f);
        eprintln!(
            "{name}: F = {f:.6}; mean off by {:+.3} % (standard error {:.3} %); by area {:+.3} % ({:.3} %)",
            100.0 * e,
            100.0 * se,
            100.0 * ea,
            100.0 * sa
        );
        // The goal, and unbiasedness: within 4 standard errors.
        assert!(e.abs() <= 0.003, "{name}: {e}");
        assert!(e.abs() <= 4.0 * se, "{name}: {e} (standard error {se})");
    }
}
