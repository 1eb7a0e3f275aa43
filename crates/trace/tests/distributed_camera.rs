//! The distributed tracer's camera dimensions against the thin-lens and shutter geometry:
//! depth of field (the circle of confusion) and motion blur (the smear of a moving edge).
//!
//! Both scenes are emissive planes parallel to the image plane in front of a black
//! background, so a pixel's value is L_e times the fraction of its samples (film position,
//! lens point or instant) whose ray hits the emitter: a Bernoulli mean whose expectation is
//! derived here exactly from the camera's projection.

mod common;

use common::{geometry, quad};
use glam::{DVec2, Vec3};
use strahl_bvh::Accelerator;
use strahl_sampling::Pattern;
use strahl_scene::{Camera, Film, Material, ObjectDesc, Scene};
use strahl_trace::{Distributed, Whitted};

fn distributed(spp: u32, seed: u64) -> Distributed {
    Distributed {
        base: Whitted {
            samples_per_pixel: spp,
            pattern: Pattern::Jittered,
            seed,
            ..Whitted::default()
        },
        light_samples: 1,
        stratified: false,
        ..Distributed::default()
    }
}

// ---------------------------------------------------------------------------------------------
// Depth of field.

const SIZE: u32 = 64;
const FOV: f32 = 30.0;
const FOCUS: f64 = 4.0;
const APERTURE: f64 = 0.4;

/// Pixels per world unit on the plane of focus: H / (2 z_f tan(fov/2)).
fn focal_ppu() -> f64 {
    f64::from(SIZE) / (2.0 * FOCUS * (f64::from(FOV).to_radians() * 0.5).tan())
}

/// A camera at the origin looking along +z, and an emissive square of half-width `half` at
/// depth `z`, centred on the axis and facing the camera.
fn square_scene(camera: Camera, z: f32, half: f32) -> Scene {
    Scene::builder()
        .camera(camera)
        .material("lamp", Material::emissive(Vec3::ONE))
        .object(ObjectDesc::mesh(
            "lamp",
            // Normal (e0 × e1) = y × x = −z, toward the camera.
            quad(
                Vec3::new(-half, -half, z),
                Vec3::new(0.0, 2.0 * half, 0.0),
                Vec3::new(2.0 * half, 0.0, 0.0),
            ),
            "lamp",
        ))
        .build()
        .unwrap()
}

fn pinhole() -> Camera {
    Camera::new(Vec3::ZERO, Vec3::Z, Vec3::Y, FOV, SIZE, SIZE)
}

/// (1/2s) ∫_{c−s}^{c+s} h(x) dx for the staircase h(x) = (⌊x⌋ + ½ − centre)²: the mean squared
/// pixel-centre offset over an interval of film.
fn staircase_mean(c: f64, s: f64, centre: f64) -> f64 {
    let (lo, hi) = (c - s, c + s);
    let mut sum = 0.0;
    let mut i = lo.floor();
    while i < hi {
        let overlap = (i + 1.0).min(hi) - i.max(lo);
        sum += overlap * (i + 0.5 - centre).powi(2);
        i += 1.0;
    }
    sum / (2.0 * s)
}

/// The expected radial second moment Σ r² I / Σ I of the image (r from the image centre to the
/// pixel centres) of a uniform square of half-width `s` pixels blurred by a uniform disk of
/// radius `radius` pixels, both centred on the image: the disk integrated numerically (area-
/// uniform polar midpoint rule, 256 × 256), the square and the pixels exactly.
fn expected_moment(s: f64, radius: f64) -> f64 {
    let centre = f64::from(SIZE) / 2.0;
    if radius == 0.0 {
        return 2.0 * staircase_mean(centre, s, centre);
    }
    const N: u32 = 256;
    let mut sum = 0.0;
    for i in 0..N {
        let r = radius * ((f64::from(i) + 0.5) / f64::from(N)).sqrt();
        for j in 0..N {
            let phi = std::f64::consts::TAU * (f64::from(j) + 0.5) / f64::from(N);
            let q = DVec2::new(r * phi.cos(), r * phi.sin());
            sum +=
                staircase_mean(centre + q.x, s, centre) + staircase_mean(centre + q.y, s, centre);
        }
    }
    sum / f64::from(N * N)
}

/// The spot's measured flux Σ I and radial second moment about the image centre, with their
/// standard errors from the film's variance of the mean (pixels are independent; the moment's
/// by the delta method, Var(A/B) ≈ Σ (r² − M)² Var(Iᵢ) / B²).
struct Spot {
    flux: f64,
    flux_se: f64,
    moment: f64,
    moment_se: f64,
}

fn spot(film: &Film) -> Spot {
    let centre = f64::from(SIZE) / 2.0;
    let (mut b, mut a, mut vb) = (0.0, 0.0, 0.0);
    let mut cells = Vec::new();
    for y in 0..film.height() {
        for x in 0..film.width() {
            let r2 = (f64::from(x) + 0.5 - centre).powi(2) + (f64::from(y) + 0.5 - centre).powi(2);
            let i = f64::from(film.mean(x, y).x);
            let v = f64::from(film.variance_of_mean(x, y).x);
            b += i;
            a += r2 * i;
            vb += v;
            cells.push((r2, v));
        }
    }
    let m = a / b;
    let vm = cells
        .iter()
        .map(|(r2, v)| (r2 - m).powi(2) * v)
        .sum::<f64>()
        / (b * b);
    Spot {
        flux: b,
        flux_se: vb.sqrt(),
        moment: m,
        moment_se: vm.sqrt(),
    }
}

#[test]
fn defocused_point_blurs_into_the_thin_lens_circle_of_confusion() {
    let ppu = focal_ppu();
    for z_o in [2.0f64, 8.0] {
        // A square of 2 pixels half-width in the pinhole image: its image on the plane of
        // focus has half-width w z_f / z_o.
        let s = 2.0;
        let w = s * z_o / (FOCUS * ppu);
        let camera = pinhole().with_thin_lens(APERTURE as f32, FOCUS as f32);
        let scene = square_scene(camera, z_o as f32, w as f32);
        let r = distributed(512, 21).render(&scene, &geometry(&scene));
        assert_eq!(r.stats.drawn.lens, u64::from(SIZE * SIZE) * 512);
        assert_eq!(
            (r.stats.drawn.time, r.stats.drawn.light, r.stats.drawn.gloss),
            (0, 0, 0)
        );
        // The circle of confusion on the plane of focus has diameter 2a |z_o − z_f| / z_o.
        let coc = 2.0 * APERTURE * (z_o - FOCUS).abs() / z_o * ppu;
        let expected = expected_moment(s, coc / 2.0);
        let got = spot(&r.film);
        // The flux is conserved: for every lens point the square's image on the film has the
        // same area (2s)² pixels.
        let flux = (2.0 * s).powi(2);
        eprintln!(
            "depth of field z_o = {z_o}: CoC {coc:.2} px; moment {:.3} ± {:.3} (expected {expected:.3}, \
             a disk alone R²/2 = {:.3}); flux {:.3} ± {:.3} (expected {flux})",
            got.moment,
            got.moment_se,
            coc * coc / 8.0,
            got.flux,
            got.flux_se
        );
        assert!(
            (got.moment - expected).abs() < 4.0 * got.moment_se,
            "z_o = {z_o}: moment {} vs {expected} (se {})",
            got.moment,
            got.moment_se
        );
        assert!(
            (got.flux - flux).abs() < 4.0 * got.flux_se,
            "z_o = {z_o}: flux {} vs {flux} (se {})",
            got.flux,
            got.flux_se
        );
        // The measured diameter, from the moment with the square's and the pixels' share
        // removed: M − M(R = 0) ≈ R²/2.
        let measured = 2.0 * (2.0 * (got.moment - expected_moment(s, 0.0))).sqrt();
        eprintln!("  measured CoC diameter ≈ {measured:.2} px (thin lens {coc:.2})");
    }
}

#[test]
fn plane_of_focus_stays_sharp() {
    let ppu = focal_ppu();
    // Edges mid-pixel, so that the edge pixels are fractional (and noisy).
    let s = 4.3;
    let w = s / ppu;
    let lens = square_scene(
        pinhole().with_thin_lens(APERTURE as f32, FOCUS as f32),
        FOCUS as f32,
        w as f32,
    );
    let hole = square_scene(pinhole(), FOCUS as f32, w as f32);
    let d = distributed(64, 5);
    let a = d.render(&lens, &geometry(&lens));
    let b = d.render(&hole, &geometry(&hole));
    assert_eq!(b.stats.drawn.lens, 0);
    let (sa, sb) = (spot(&a.film), spot(&b.film));
    let expected = expected_moment(s, 0.0);
    eprintln!(
        "in focus: moment with lens {:.4} ± {:.4}, pinhole {:.4} ± {:.4}, exact {expected:.4}",
        sa.moment, sa.moment_se, sb.moment, sb.moment_se
    );
    for (name, sp) in [("lens", &sa), ("pinhole", &sb)] {
        assert!(
            (sp.moment - expected).abs() < 4.0 * sp.moment_se.max(1e-6 * expected),
            "{name}: moment {} vs {expected}",
            sp.moment
        );
    }
    // Same width: every row and column the lens lights, the pinhole lights too, and the
    // difference per pixel is at most rounding at the edges (a sample or two of 64 flipping).
    let lit = |f: &Film, x: u32, y: u32| f.mean(x, y).x > 0.0;
    let mut worst = 0.0f32;
    for y in 0..SIZE {
        for x in 0..SIZE {
            assert_eq!(lit(&a.film, x, y), lit(&b.film, x, y), "pixel ({x}, {y})");
            worst = worst.max((a.film.mean(x, y).x - b.film.mean(x, y).x).abs());
        }
    }
    eprintln!("in focus: largest pixel difference lens vs pinhole {worst}");
    assert!(worst <= 2.0 / 64.0 + 1e-6, "largest difference {worst}");
}

// ---------------------------------------------------------------------------------------------
// Motion blur.

const BLUR_W: u32 = 64;
const BLUR_H: u32 = 16;
const BLUR_FOV: f32 = 20.0;
const DEPTH: f64 = 5.0;
/// The edge's position at shutter open and its displacement over the shutter.
const X0: f64 = -1.0;
const MOVE: f64 = 2.0;

fn blur_scene(motion: f32) -> Scene {
    let z = DEPTH as f32;
    Scene::builder()
        .camera(
            Camera::new(Vec3::ZERO, Vec3::Z, Vec3::Y, BLUR_FOV, BLUR_W, BLUR_H)
                .with_shutter(0.0, 1.0),
        )
        .material("lamp", Material::emissive(Vec3::ONE))
        // A plane x ≥ X0 (20 units wide, far past the view), facing −z.
        .object(
            ObjectDesc::mesh(
                "lamp",
                quad(
                    Vec3::new(X0 as f32, -10.0, z),
                    Vec3::new(0.0, 20.0, 0.0),
                    Vec3::new(20.0, 0.0, 0.0),
                ),
                "lamp",
            )
            .moving(Vec3::new(motion, 0.0, 0.0)),
        )
        .build()
        .unwrap()
}

fn moving_geometry(scene: &Scene) -> Accelerator {
    let (p, _, m) = scene.primitives();
    Accelerator::with_motion(p, &m)
}

/// ∫₀ᵘ clamp(v, 0, 1) dv.
fn ramp_integral(u: f64) -> f64 {
    if u <= 0.0 {
        0.0
    } else if u < 1.0 {
        0.5 * u * u
    } else {
        u - 0.5
    }
}

#[test]
fn moving_edge_smears_into_a_linear_ramp_over_its_displacement() {
    // Column x of the film sees world X = (W/2 − x) / ppu on the plane z = DEPTH (image
    // right is −x), with ppu = H / (2 z tan(fov/2)). At instant t the plane covers
    // X ≥ X0 + t d, so the covered fraction of the shutter is clamp((X − X0)/d, 0, 1): a
    // linear ramp over d · ppu pixels, exactly box-filtered over each pixel below.
    let ppu = f64::from(BLUR_H) / (2.0 * DEPTH * (f64::from(BLUR_FOV).to_radians() * 0.5).tan());
    let u = |x: f64| ((f64::from(BLUR_W) / 2.0 - x) / ppu - X0) / MOVE;
    let expected = |col: u32| {
        let (a, b) = (u(f64::from(col)), u(f64::from(col) + 1.0));
        (ramp_integral(a) - ramp_integral(b)) / (a - b)
    };
    let spp = 256u32;
    let scene = blur_scene(MOVE as f32);
    let r = distributed(spp, 9).render(&scene, &moving_geometry(&scene));
    assert_eq!(r.stats.drawn.time, u64::from(BLUR_W * BLUR_H * spp));
    assert_eq!(
        (r.stats.drawn.lens, r.stats.drawn.light, r.stats.drawn.gloss),
        (0, 0, 0)
    );

    // Per pixel: outside the ramp exactly 0 or 1 (every sample agrees); inside, a Bernoulli
    // mean of variance at most P(1 − P)/N (jittered film positions only lower it).
    let (mut worst, mut ramp_pixels) = (0.0f64, 0);
    for col in 0..BLUR_W {
        let p = expected(col);
        for row in 0..BLUR_H {
            let got = f64::from(r.film.mean(col, row).x);
            if p == 0.0 || p == 1.0 {
                assert_eq!(got, p, "pixel ({col}, {row}) outside the ramp");
            } else {
                let z = (got - p) / (p * (1.0 - p) / f64::from(spp)).sqrt();
                worst = worst.max(z.abs());
                ramp_pixels += 1;
            }
        }
    }
    eprintln!("motion blur: {ramp_pixels} ramp pixels, worst |z| {worst:.2}");
    assert!(worst < 5.0, "worst |z| {worst}");

    // The profile (rows averaged) over the columns wholly inside the ramp, where the expected
    // value is linear, fitted by weighted least squares: its width 1/|slope| and its midpoint
    // against d · ppu and the edge's mid-shutter column.
    let (mut sw, mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for col in 0..BLUR_W {
        let (a, b) = (u(f64::from(col)), u(f64::from(col) + 1.0));
        if !(a > 0.0 && a < 1.0 && b > 0.0 && b < 1.0) {
            continue;
        }
        let p = expected(col);
        let mean: f64 = (0..BLUR_H)
            .map(|row| f64::from(r.film.mean(col, row).x))
            .sum::<f64>()
            / f64::from(BLUR_H);
        let w = f64::from(spp * BLUR_H) / (p * (1.0 - p));
        let x = f64::from(col) + 0.5;
        sw += w;
        sx += w * x;
        sy += w * mean;
        sxx += w * x * x;
        sxy += w * x * mean;
    }
    let det = sw * sxx - sx * sx;
    let slope = (sw * sxy - sx * sy) / det;
    let intercept = (sxx * sy - sx * sxy) / det;
    let (slope_se, intercept_se) = ((sw / det).sqrt(), (sxx / det).sqrt());
    let width = 1.0 / slope.abs();
    let width_se = slope_se / (slope * slope);
    let mid = (0.5 - intercept) / slope;
    // Var(mid) by the delta method with Cov(intercept, slope) = −Σx / det.
    let cov = -sx / det;
    let mid_se = ((intercept_se.powi(2) + mid * mid * slope_se.powi(2) + 2.0 * mid * cov)
        / (slope * slope))
        .sqrt();
    let expected_width = MOVE * ppu;
    let expected_mid = f64::from(BLUR_W) / 2.0 - (X0 + MOVE / 2.0) * ppu;
    eprintln!(
        "motion blur: smear {width:.3} ± {width_se:.3} px (expected d·ppu = {expected_width:.3}), \
         midpoint column {mid:.3} ± {mid_se:.3} (expected {expected_mid:.3})"
    );
    assert!(
        (width - expected_width).abs() < 4.0 * width_se,
        "smear {width} vs {expected_width} (se {width_se})"
    );
    assert!(
        (mid - expected_mid).abs() < 4.0 * mid_se,
        "midpoint {mid} vs {expected_mid} (se {mid_se})"
    );
}

#[test]
fn no_time_samples_without_motion_or_with_a_closed_shutter() {
    // A still edge: a sharp step, no time drawn.
    let still = blur_scene(0.0);
    let r = distributed(16, 9).render(&still, &moving_geometry(&still));
    assert_eq!(r.stats.drawn.time, 0);
    // Motion, but an instantaneous shutter: nothing to blur over either.
    let closed = blur_scene(MOVE as f32);
    let camera = closed.camera().with_shutter(0.5, 0.5);
    let closed = closed.with_camera(camera).unwrap();
    let c = distributed(16, 9).render(&closed, &moving_geometry(&closed));
    assert_eq!(c.stats.drawn.time, 0);
}
