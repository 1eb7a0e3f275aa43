//! The distributed tracer's soft shadows against Lambert's closed form for the irradiance of a
//! polygonal source: a diffuse floor under a square emitter, partly hidden by a square
//! occluder.
//!
//! Everything is axis-aligned and parallel: seen from a floor point p, the occluder hides the
//! part of the light inside its central projection from p onto the light's plane, again an
//! axis-aligned rectangle P. The visible light L \ P is a union of at most four rectangles, so
//! the exact irradiance in umbra, penumbra and full light is a sum of Lambert's polygon formula
//! (f64). The camera looks straight down from below the occluder, so each pixel sees a known
//! square of floor; the expected pixel value is the box-filtered mean of ρ/π · E over that
//! square, integrated numerically (a 12 × 12 midpoint rule; E is smooth except for kinks at
//! the penumbra boundaries, so its error is far below the Monte Carlo noise).

mod common;

use common::{camera_ray, geometry, hit_plane, quad, rect_irradiance};
use glam::{DVec3, Vec2, Vec3};
use strahl_sampling::Pattern;
use strahl_scene::{Camera, Film, Material, ObjectDesc, Scene};
use strahl_trace::{Distributed, Whitted};

const LIGHT_H: f64 = 2.0;
const LIGHT_HALF: f64 = 0.5;
const OCC_H: f64 = 0.6;
const OCC_HALF: f64 = 0.5;
const LE: [f32; 3] = [4.0, 3.0, 2.0];
const RHO: [f32; 3] = [0.6, 0.45, 0.3];

fn scene(occluder: bool) -> Scene {
    let (lh, lw) = (LIGHT_H as f32, LIGHT_HALF as f32);
    let (oh, ow) = (OCC_H as f32, OCC_HALF as f32);
    let mut b = Scene::builder()
        // Below the occluder, looking straight down: the floor is parallel to the image plane,
        // so film and floor are related linearly. Image right is world −x, image up +z.
        .camera(Camera::new(
            Vec3::new(0.0, 0.5, 0.0),
            Vec3::ZERO,
            Vec3::Z,
            100.0,
            64,
            32,
        ))
        .material("floor", Material::diffuse(Vec3::from(RHO)))
        .material("lamp", Material::emissive(Vec3::from(LE)))
        .material("black", Material::default())
        .object(ObjectDesc::mesh(
            "floor",
            quad(
                Vec3::new(-10.0, 0.0, -10.0),
                Vec3::new(0.0, 0.0, 20.0),
                Vec3::new(20.0, 0.0, 0.0),
            ),
            "floor",
        ))
        // Facing down (−y), toward the floor.
        .object(ObjectDesc::mesh(
            "lamp",
            quad(
                Vec3::new(-lw, lh, -lw),
                Vec3::new(2.0 * lw, 0.0, 0.0),
                Vec3::new(0.0, 0.0, 2.0 * lw),
            ),
            "lamp",
        ));
    if occluder {
        b = b.object(ObjectDesc::mesh(
            "occluder",
            quad(
                Vec3::new(-ow, oh, -ow),
                Vec3::new(2.0 * ow, 0.0, 0.0),
                Vec3::new(0.0, 0.0, 2.0 * ow),
            ),
            "black",
        ));
    }
    b.build().unwrap()
}

/// The irradiance at floor point `p` from the visible part of the light (f64, exact).
fn irradiance(p: DVec3, occluder: bool) -> f64 {
    let l = [-LIGHT_HALF, LIGHT_HALF, -LIGHT_HALF, LIGHT_HALF];
    let s = LIGHT_H / OCC_H;
    // The occluder projected from p onto the light's plane, clipped to the light.
    let proj = |c: f64, q: f64| q + (c - q) * s;
    let i = [
        proj(-OCC_HALF, p.x).max(l[0]),
        proj(OCC_HALF, p.x).min(l[1]),
        proj(-OCC_HALF, p.z).max(l[2]),
        proj(OCC_HALF, p.z).min(l[3]),
    ];
    let e = |r: [f64; 4]| rect_irradiance(1.0, p, DVec3::Y, r, LIGHT_H);
    if !occluder || i[0] >= i[1] || i[2] >= i[3] {
        return e(l);
    }
    // L \ I: left and right strips over the full depth, then below and above I.
    e([l[0], i[0], l[2], l[3]])
        + e([i[1], l[1], l[2], l[3]])
        + e([i[0], i[1], l[2], i[2]])
        + e([i[0], i[1], i[3], l[3]])
}

/// The floor point seen through film position `film`.
fn floor_point(camera: &Camera, film: Vec2) -> DVec3 {
    let (o, d) = camera_ray(camera, film);
    hit_plane(o, d, DVec3::Y, 0.0).expect("every pixel sees the floor")
}

/// Per pixel: the exact box-filtered mean of E/π (multiply by ρ L_e per channel), and the
/// floor footprint's corners.
fn reference(camera: &Camera, occluder: bool) -> Vec<(f64, [DVec3; 4])> {
    const Q: u32 = 12;
    let mut out = Vec::new();
    for y in 0..camera.height() {
        for x in 0..camera.width() {
            let mut sum = 0.0;
            for j in 0..Q {
                for i in 0..Q {
                    let f = Vec2::new(
                        x as f32 + (i as f32 + 0.5) / Q as f32,
                        y as f32 + (j as f32 + 0.5) / Q as f32,
                    );
                    sum += irradiance(floor_point(camera, f), occluder);
                }
            }
            let corners = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)]
                .map(|(a, b)| floor_point(camera, Vec2::new(x as f32 + a, y as f32 + b)));
            out.push((sum / f64::from(Q * Q) / std::f64::consts::PI, corners));
        }
    }
    out
}

/// Per-channel errors of `film` against the reference, with the variances of the means.
struct Errors {
    /// Squared errors, one per pixel and channel.
    sq: Vec<f64>,
    /// Signed errors.
    signed: Vec<f64>,
    /// The film's variance of the mean, per pixel and channel.
    var: Vec<f64>,
}

impl Errors {
    fn of(film: &Film, reference: &[(f64, [DVec3; 4])]) -> Self {
        let scale = Vec3::from(RHO).as_dvec3() * Vec3::from(LE).as_dvec3();
        let (mut sq, mut signed, mut var) = (Vec::new(), Vec::new(), Vec::new());
        for y in 0..film.height() {
            for x in 0..film.width() {
                let expected = reference[(y * film.width() + x) as usize].0 * scale;
                let e = film.mean(x, y).as_dvec3() - expected;
                let v = film.variance_of_mean(x, y).as_dvec3();
                for c in 0..3 {
                    sq.push(e[c] * e[c]);
                    signed.push(e[c]);
                    var.push(v[c]);
                }
            }
        }
        Self { sq, signed, var }
    }

    fn mse(&self) -> f64 {
        self.sq.iter().sum::<f64>() / self.sq.len() as f64
    }

    /// The standard error of [`Errors::mse`] (from the spread of the squared errors).
    fn mse_se(&self) -> f64 {
        let m = self.mse();
        let n = self.sq.len() as f64;
        (self.sq.iter().map(|s| (s - m) * (s - m)).sum::<f64>() / (n - 1.0) / n).sqrt()
    }
}

fn distributed(spp: u32, light_samples: u32, seed: u64) -> Distributed {
    Distributed {
        base: Whitted {
            samples_per_pixel: spp,
            pattern: Pattern::Jittered,
            seed,
            ..Whitted::default()
        },
        light_samples,
        stratified: false,
        ..Distributed::default()
    }
}

#[test]
fn soft_shadow_converges_to_the_closed_form_like_one_over_root_spp() {
    let scene = scene(true);
    let geo = geometry(&scene);
    let cam = *scene.camera();
    let reference = reference(&cam, true);
    let pixels = u64::from(cam.width() * cam.height());

    let mut rmse = Vec::new();
    let mut last = None;
    for (i, spp) in [4u32, 16, 64, 256].into_iter().enumerate() {
        // Independent seeds: the ratio of two RMSEs then has independent numerator and
        // denominator.
        let r = distributed(spp, 1, 100 + i as u64).render(&scene, &geo);
        // One shadow sample per pixel sample (every eye ray hits the floor), nothing else.
        assert_eq!(r.stats.drawn.light, pixels * u64::from(spp));
        assert_eq!(
            (r.stats.drawn.lens, r.stats.drawn.time, r.stats.drawn.gloss),
            (0, 0, 0)
        );
        let e = Errors::of(&r.film, &reference);
        eprintln!(
            "soft shadow: {spp:>3} spp  RMSE {:.4e} (± {:.1} %)",
            e.mse().sqrt(),
            50.0 * e.mse_se() / e.mse()
        );
        rmse.push((spp, e.mse(), e.mse_se()));
        last = Some((r, e));
    }
    // RMSE ∝ 1/√spp: each 4× in spp halves it. The tolerance is 4 standard errors of the
    // measured ratio √(MSE_a / MSE_b) (delta method, independent renders), and at most the
    // issue's band 1.6–2.5.
    for w in rmse.windows(2) {
        let ((sa, ma, ea), (sb, mb, eb)) = (w[0], w[1]);
        let ratio = (ma / mb).sqrt();
        let se = 0.5 * ratio * ((ea / ma).powi(2) + (eb / mb).powi(2)).sqrt();
        eprintln!("soft shadow: RMSE({sa}) / RMSE({sb}) = {ratio:.3} ± {se:.3}");
        assert!(
            (ratio - 2.0).abs() < 4.0 * se && (1.6..=2.5).contains(&ratio),
            "RMSE({sa}) / RMSE({sb}) = {ratio} (standard error {se})"
        );
    }

    // Unbiased: at 256 spp the mean signed error is within 4 standard errors of 0, and the
    // measured MSE (variance + bias²) does not exceed the film's own variance of the mean by
    // more than 4 standard errors. The film's sample variance treats the jittered film
    // positions as independent, so it overestimates the variance somewhat (5 % measured):
    // below, only a gross mismatch (under 0.8) fails.
    let (r256, e) = last.unwrap();
    let n = e.signed.len() as f64;
    let bias = e.signed.iter().sum::<f64>() / n;
    let bias_se = e.var.iter().sum::<f64>().sqrt() / n;
    let predicted = e.var.iter().sum::<f64>() / n;
    eprintln!(
        "soft shadow 256 spp: mean error {bias:.2e} (se {bias_se:.2e}), MSE {:.4e} vs predicted {predicted:.4e}",
        e.mse()
    );
    assert!(bias.abs() < 4.0 * bias_se, "bias {bias} (se {bias_se})");
    let ratio = e.mse() / predicted;
    assert!(
        ratio < 1.0 + 4.0 * e.mse_se() / e.mse() && ratio > 0.8,
        "MSE / predicted = {ratio}"
    );

    // Inside the umbra exactly 0; far outside the penumbra exactly the unoccluded render
    // (every shadow ray the same and unblocked), itself the unoccluded closed form (checked
    // above with the rest of the image: the reference there has no occlusion).
    let open = scene_render_without_occluder(256, 100 + 3);
    let (t, s) = (OCC_H / LIGHT_H, LIGHT_HALF);
    let umbra = (OCC_HALF - s * t) / (1.0 - t); // |x|, |z| below this: nothing visible
    let full = (OCC_HALF + s * t) / (1.0 - t); // |x| or |z| above this: nothing hidden
    let (mut dark, mut lit) = (0, 0);
    for y in 0..cam.height() {
        for x in 0..cam.width() {
            let (_, corners) = reference[(y * cam.width() + x) as usize];
            let max = |f: fn(DVec3) -> f64| corners.iter().map(|&c| f(c)).fold(0.0, f64::max);
            let min_x = corners
                .iter()
                .map(|c| c.x.abs())
                .fold(f64::INFINITY, f64::min);
            let same_side = corners
                .iter()
                .all(|c| c.x.signum() == corners[0].x.signum());
            if max(|c| c.x.abs()) < umbra && max(|c| c.z.abs()) < umbra {
                assert_eq!(r256.film.mean(x, y), Vec3::ZERO, "umbra pixel ({x}, {y})");
                dark += 1;
            } else if same_side && min_x > full {
                assert_eq!(
                    r256.film.mean(x, y),
                    open.film.mean(x, y),
                    "fully lit pixel ({x}, {y})"
                );
                lit += 1;
            }
        }
    }
    eprintln!("soft shadow: {dark} umbra pixels exactly 0, {lit} fully lit pixels unchanged");
    assert!(dark > 200 && lit > 100, "{dark} umbra, {lit} lit pixels");
}

fn scene_render_without_occluder(spp: u32, seed: u64) -> strahl_trace::Render {
    let scene = scene(false);
    distributed(spp, 1, seed).render(&scene, &geometry(&scene))
}

#[test]
fn unoccluded_floor_matches_lambert_polygon_formula() {
    let scene = scene(false);
    let geo = geometry(&scene);
    let reference = reference(scene.camera(), false);
    // Film positions drawn independently (not jittered): the film's variance of the mean
    // assumes independent samples, which jittered positions are not (with solid-angle
    // sampling of the light, the irradiance's variation over the pixel is a large share of
    // the samples' spread, and jittering it away makes the true variance about half the
    // estimate).
    let mut tracer = distributed(64, 4, 7);
    tracer.base.pattern = Pattern::Random;
    let r = tracer.render(&scene, &geo);
    let e = Errors::of(&r.film, &reference);
    // Per-pixel z-scores against the exact value (with the film's variance of the mean):
    // none beyond 5 (6144 tests: the chance of one |z| > 5 under the normal law is 0.4 %),
    // and their mean square near 1 (E[z²] ≈ 1 + 2/n for a variance estimated from n = 64
    // samples; the 0.15 band is ~8 standard errors of a mean of 6144 z², for the
    // estimator's heavier-than-normal tails).
    let z2: Vec<f64> = e.sq.iter().zip(&e.var).map(|(s, v)| s / v).collect();
    let worst = z2.iter().copied().fold(0.0, f64::max).sqrt();
    let mean_z2 = z2.iter().sum::<f64>() / z2.len() as f64;
    eprintln!("unoccluded: worst |z| {worst:.2}, mean z² {mean_z2:.3}");
    assert!(worst < 5.0, "worst |z| = {worst}");
    assert!((mean_z2 - 1.0).abs() < 0.15, "mean z² = {mean_z2}");
}

#[test]
fn stratified_light_samples_beat_independent_ones() {
    // K stratified shadow rays per shading point: the variance is at most that of K
    // independent rays, so RMSE(K = 4) ≤ RMSE(K = 1) / 2, up to the estimates' noise.
    let scene = scene(true);
    let geo = geometry(&scene);
    let reference = reference(scene.camera(), true);
    let one = Errors::of(
        &distributed(32, 1, 11).render(&scene, &geo).film,
        &reference,
    );
    let r4 = distributed(32, 4, 12).render(&scene, &geo);
    assert_eq!(
        r4.stats.drawn.light,
        4 * 32 * u64::from(scene.camera().width() * scene.camera().height())
    );
    let four = Errors::of(&r4.film, &reference);
    let ratio = (one.mse() / four.mse()).sqrt();
    let se = 0.5
        * ratio
        * ((one.mse_se() / one.mse()).powi(2) + (four.mse_se() / four.mse()).powi(2)).sqrt();
    eprintln!("light samples: RMSE(K=1) / RMSE(K=4) = {ratio:.3} ± {se:.3}");
    assert!(ratio > 2.0 - 4.0 * se, "gain {ratio} (se {se})");
}

/// Stratifying the light points across a pixel's samples (the default) stays unbiased and beats
/// independent light points at equal cost. Each pixel's estimate uses its own permutation and
/// jitter, so per-pixel errors are independent across pixels: the mean signed error over N
/// pixels has standard error √(mean e² / N); it must be within 4 of them of 0.
#[test]
fn stratified_across_pixel_samples_is_unbiased_and_better() {
    let scene = scene(true);
    let geo = geometry(&scene);
    let reference = reference(scene.camera(), true);
    for spp in [16u32, 64] {
        let independent = distributed(spp, 1, 7).render(&scene, &geo);
        let stratified = Distributed {
            stratified: true,
            ..distributed(spp, 1, 7)
        }
        .render(&scene, &geo);
        assert_eq!(stratified.stats.drawn.light, independent.stats.drawn.light);
        let (ei, es) = (
            Errors::of(&independent.film, &reference),
            Errors::of(&stratified.film, &reference),
        );
        let n = es.signed.len() as f64;
        let bias = es.signed.iter().sum::<f64>() / n;
        let se = (es.signed.iter().map(|e| e * e).sum::<f64>() / n / n).sqrt();
        let ratio = (ei.mse() / es.mse()).sqrt();
        eprintln!(
            "{spp} spp: RMSE independent {:.3e}, stratified {:.3e} ({ratio:.2}×); bias {bias:.2e} ± {se:.2e}",
            ei.mse().sqrt(),
            es.mse().sqrt()
        );
        assert!(bias.abs() < 4.0 * se, "bias {bias} (se {se})");
        assert!(ratio > 1.2, "stratified RMSE only {ratio}× lower");
    }
}
