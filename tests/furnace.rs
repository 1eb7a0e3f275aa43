//! The furnace (`tests/scenes/furnace/`): a closed unit cube whose six walls all reflect
//! ρ = 0.5 and emit L_e = 1. Every point receives the same radiance from every direction, so
//! the exact pixel values are known: L_e + ρ L_e = 1.5 with one bounce (the distributed
//! tracer: emission plus direct light) and L_e/(1 − ρ) = 2 with all bounces (radiosity for the
//! indirect part, the tracer for the rest). Here every shading point lies next to emitters
//! (each wall meets four emitting walls), where area sampling's 1/r² made fireflies: on
//! `main` before the direct-light module, 64 spp gave pixels up to 10.4 (distributed) and 13.7
//! (radiosity + ray tracing).
//!
//! The goals of the issue, at 64 spp and 64 × 64: every pixel within 3 % of the truth, the RMS
//! of the per-pixel relative error at most 0.7 %, the image mean within 0.1 % — and, for the
//! distributed tracer, as a test of unbiasedness, within 4 standard errors of the truth (the
//! pixels' estimates are independent, so the mean's standard error is the RMS over √pixels).
//! Radiosity + ray tracing also carries the radiosity solution's own error (Gauss–Seidel to a
//! relative residual of 10⁻⁴, ray-cast form factors), a few 10⁻⁵ of the mean, which is not
//! noise: there only the goals are tested. The path tracer meets the same goals with every
//! bounce (exact 2), and shows what Russian roulette is for: capped at D bounces it converges
//! to the truncated series Σₖ₌₀^{D+1} ρᵏ L_e = (1 − ρ^{D+2}) L_e/(1 − ρ) (the last vertex's
//! direct light is its last term), visibly below 2; with the roulette, to 2.

use std::path::Path;

use strahl::combined::RadiosityTrace;
use strahl::radiosity::{Meshing, Radiosity};
use strahl::scene::{Film, Scene};
use strahl::trace::{Distributed, PathTracer, Roulette, Whitted};

fn furnace() -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/furnace/scene.toml");
    strahl::io::load_scene(&path).expect("the furnace scene loads")
}

/// The distributed tracer as `strahl render --pipeline distributed --spp 64` makes it, with
/// `light_samples`.
fn tracer(light_samples: u32) -> Distributed {
    let d = Distributed::default();
    Distributed {
        base: Whitted {
            samples_per_pixel: 64,
            ..d.base
        },
        light_samples,
        ..d
    }
}

/// Worst and RMS per-pixel relative error, the mean's relative error and its standard error.
fn errors(film: &Film, truth: f64) -> (f64, f64, f64, f64) {
    let image = film.to_image();
    let rel: Vec<f64> = image
        .pixels()
        .iter()
        .flat_map(|p| p.to_array())
        .map(|v| f64::from(v) / truth - 1.0)
        .collect();
    let n = rel.len() as f64;
    let worst = rel.iter().fold(0.0f64, |m, r| m.max(r.abs()));
    let rms = (rel.iter().map(|r| r * r).sum::<f64>() / n).sqrt();
    let mean = rel.iter().sum::<f64>() / n;
    // Three channels per pixel are one estimate (the furnace is grey): per pixel.
    (worst, rms, mean, rms / (n / 3.0).sqrt())
}

fn check(what: &str, film: &Film, truth: f64, unbiased: bool) {
    let (worst, rms, mean, se) = errors(film, truth);
    eprintln!(
        "{what}: worst pixel {:.2} %, RMS {:.3} %, mean {:+.4} % (standard error {:.4} %)",
        100.0 * worst,
        100.0 * rms,
        100.0 * mean,
        100.0 * se
    );
    assert!(worst <= 0.03, "{what}: worst pixel {worst}");
    assert!(rms <= 0.007, "{what}: RMS {rms}");
    assert!(mean.abs() <= 0.001, "{what}: mean {mean}");
    if unbiased {
        assert!(
            mean.abs() <= 4.0 * se,
            "{what}: mean {mean}, standard error {se}"
        );
    }
}

#[test]
fn distributed_furnace_is_one_bounce_without_fireflies() {
    let scene = furnace();
    let render = tracer(1).render(&scene, &strahl::geometry_of(&scene));
    assert_eq!(render.stats.drawn.dropped, 0);
    // Every wall is two triangles of one rectangle: six emitters, sampled as spherical
    // rectangles, none through its own wall (no sample found no light).
    let m = render.stats.drawn.light_methods;
    assert_eq!((m.area, m.spherical_triangle, m.cosine), (0, 0, 0));
    assert_eq!(render.stats.drawn.no_light, 0);
    // The lights cover every point's whole hemisphere: multiple importance sampling adds a
    // cosine-lobe BRDF sample to each light sample.
    assert_eq!(render.stats.drawn.brdf, render.stats.drawn.light);
    check("distributed, 64 spp", &render.film, 1.5, true);
}

#[test]
fn radiosity_trace_furnace_is_every_bounce_without_fireflies() {
    let scene = furnace();
    let combined = RadiosityTrace {
        radiosity: Radiosity {
            meshing: Meshing::for_patch_area(0.01),
            ..Radiosity::default()
        },
        tracer: tracer(2),
        ..RadiosityTrace::default()
    }
    .render(&scene)
    .expect("the radiosity pass succeeds");
    check(
        "radiosity + ray tracing, 64 spp",
        &combined.render.film,
        2.0,
        false,
    );
}

/// The path tracer at 64 spp (its defaults otherwise), with `roulette` and a depth cap.
fn path(roulette: Roulette, max_depth: u32) -> PathTracer {
    let p = PathTracer::default();
    PathTracer {
        base: Distributed {
            base: Whitted {
                samples_per_pixel: 64,
                max_depth,
                ..p.base.base
            },
            ..p.base
        },
        roulette,
    }
}

#[test]
fn path_furnace_is_every_bounce_without_fireflies() {
    let scene = furnace();
    let render = path(Roulette::default(), u32::MAX).render(&scene, &strahl::geometry_of(&scene));
    let s = render.stats;
    assert_eq!(
        (s.drawn.dropped, s.stops.no_hit, s.stops.absorbed),
        (0, 0, 0)
    );
    // No path is capped: every one ends by the roulette.
    assert_eq!(s.stops.roulette, s.paths());
    // Every wall is an emitter: the continuation is the light samples' BRDF sample, weighted
    // by multiple importance sampling where it finds an emitter (everywhere).
    assert!(s.drawn.mis_weighted >= s.rays.indirect);
    check("path, 64 spp", &render.film, 2.0, true);
}

/// A depth cap is biased, the roulette is not. Capped at D = 1 the image converges to
/// (1 − ρ³)/(1 − ρ) = 1.75, not 2 (within 4 standard errors of 1.75, more than 50 away from
/// 2); with the roulette from the first bounce at Mitsuba's rule (q = min(max T, 0.95), much
/// more aggressive than the default) to 2 (within 4 standard errors). 16 spp.
#[test]
fn path_roulette_is_unbiased_where_a_depth_cap_is_not() {
    let scene = furnace();
    let geometry = strahl::geometry_of(&scene);
    let stats = |film: &Film, truth: f64| {
        let (_, _, mean, se) = errors(film, truth);
        (mean, se)
    };
    let mut capped = path(Roulette::default(), 1);
    capped.base.base.samples_per_pixel = 16;
    let r = capped.render(&scene, &geometry);
    assert_eq!(r.stats.stops.max_depth, r.stats.paths());
    let (mean, se) = stats(&r.film, 1.75);
    eprintln!(
        "capped at 1 bounce: mean {:+.4} % of 1.75 (standard error {:.4} %)",
        100.0 * mean,
        100.0 * se
    );
    assert!(
        mean.abs() <= 4.0 * se,
        "capped: {mean} of 1.75, standard error {se}"
    );
    let (off, se2) = stats(&r.film, 2.0);
    assert!(
        off.abs() > 50.0 * se2,
        "the cap's bias is visible: {off}, {se2}"
    );

    let mut roulette = path(
        Roulette {
            depth: 1,
            ..Roulette::MITSUBA
        },
        u32::MAX,
    );
    roulette.base.base.samples_per_pixel = 16;
    let r = roulette.render(&scene, &geometry);
    assert!(r.stats.stops.roulette == r.stats.paths() && r.stats.drawn.roulette > 0);
    let (mean, se) = stats(&r.film, 2.0);
    eprintln!(
        "roulette from the first bounce: mean {:+.4} % of 2 (standard error {:.4} %)",
        100.0 * mean,
        100.0 * se
    );
    assert!(
        mean.abs() <= 4.0 * se,
        "roulette: {mean} of 2, standard error {se}"
    );
}
