//! The distributed tracer: run time against error side by side with Mitsuba 3, where the
//! time per sample goes, what it costs when a scene needs none of its dimensions, and its
//! samplers on the glossy and depth-of-field scenes.
//!
//! `cargo bench --bench distributed [-- SECTION…]`, sections (all by default):
//!
//! - `mitsuba`: the shared Cornell box, direct light, 256 × 256, against Mitsuba 3's converged
//!   reference `target/peers/mitsuba_direct_ref.exr` (`tools/peers/README.md`; the light's
//!   pixels left out): for 16, 64, 256 and 1024 spp (`DIST_BENCH_SPP=16,64` to choose), each
//!   strahl setting and Mitsuba (`path`, `max_depth 2`, `multijitter`, 2 threads, warmed up)
//!   rendered in turn, `DIST_BENCH_ROUNDS` rounds (default 3) with seeds 0, 1, …: median
//!   seconds, RMSE from the mean MSE over the rounds, MSE × s, and R = (MSE·t) strahl /
//!   (MSE·t) Mitsuba. CSV: `target/bench/distributed_mitsuba.csv`.
//!   `DIST_BENCH_SETTINGS="K = 2,K = 4"` keeps the settings whose names contain one of the
//!   comma-separated words (in every section).
//! - `breakdown`: nanoseconds per pixel sample by stage, 1 and 2 threads (see
//!   [`breakdown`]).
//! - `scenes`: the glossy floor and the depth-of-field box, each strahl setting against a
//!   reference of its own (two independent halves): MSE × s per setting.
//! - `overhead`: the Cornell box with a point light (no distributed dimension), `Whitted`
//!   against `Distributed` (bit-identical images), medians of 11 interleaved runs.
//! - `textures`: the box with a bilinear texture on every wall against the plain box
//!   (see [`textures`]).

mod breakdown;
#[path = "../shared/measure.rs"]
mod measure;
#[path = "../shared/mitsuba.rs"]
mod mitsuba;
mod scenes;
mod textures;

use std::fmt::Write as _;
use std::time::Instant;

use strahl::glam::Vec3;
use strahl::sampling::Pattern;
use strahl::scene::{Light, Scene};

pub(crate) use measure::{env_list, median, mse, write_csv};
use strahl::trace::{Distributed, SampleCounts, Whitted};

pub(crate) fn with_size(scene: &Scene, size: u32) -> Scene {
    let camera = scene.camera().with_resolution(size, size);
    scene.clone().with_camera(camera).expect("a valid camera")
}

/// The settings compared: (name, settings; the spp and seed are set per run). The first is
/// the default before the Sobol' sampler (jittered pixels, stratified independent samples,
/// one light sample).
pub(crate) fn settings() -> Vec<(&'static str, Distributed)> {
    let with = |pattern, light_samples| {
        let d = Distributed::default();
        Distributed {
            base: Whitted { pattern, ..d.base },
            light_samples,
            ..d
        }
    };
    let mut v = vec![
        ("jitter, K = 1 (old default)", with(Pattern::Jittered, 1)),
        ("jitter, K = 2", with(Pattern::Jittered, 2)),
        ("sobol, K = 1", with(Pattern::Sobol, 1)),
        ("sobol, K = 2", with(Pattern::Sobol, 2)),
        ("sobol, K = 4", with(Pattern::Sobol, 4)),
    ];
    let d = Distributed::default();
    if !v.iter().any(|(_, s)| *s == d) {
        v.push(("default", d));
    }
    if let Ok(keep) = std::env::var("DIST_BENCH_SETTINGS") {
        v.retain(|(name, _)| keep.split(',').any(|k| name.contains(k.trim())));
    }
    v
}

/// `d` at `spp` samples per pixel with `seed`.
pub(crate) fn at(d: Distributed, spp: u32, seed: u64) -> Distributed {
    Distributed {
        base: Whitted {
            samples_per_pixel: spp,
            seed,
            ..d.base
        },
        ..d
    }
}

fn overhead() {
    let scene = strahl::scene::presets::cornell_box()
        .to_builder()
        .retain_objects(|o| o.name != "light")
        .light(Light::point(
            Vec3::new(278.0, 540.0, 280.0),
            Vec3::new(3.0e5, 2.5e5, 2.0e5),
        ))
        .build()
        .expect("a valid scene");
    let scene = with_size(&scene, 128);
    let geometry = strahl::geometry_of(&scene);
    let w = Whitted {
        samples_per_pixel: 4,
        pattern: Pattern::Jittered,
        ..Whitted::default()
    };
    let d = Distributed {
        base: w,
        light_samples: 1,
        stratified: true,
        ..Distributed::default()
    };
    // Warm up, and check that the two agree.
    let (a, b) = (w.render(&scene, &geometry), d.render(&scene, &geometry));
    assert!(a.film == b.film, "Distributed differs from Whitted");
    assert_eq!(b.stats.drawn, SampleCounts::default());
    let (mut tw, mut td) = (Vec::new(), Vec::new());
    for _ in 0..11 {
        let s = Instant::now();
        std::hint::black_box(w.render(&scene, &geometry));
        tw.push(s.elapsed().as_secs_f64());
        let s = Instant::now();
        std::hint::black_box(d.render(&scene, &geometry));
        td.push(s.elapsed().as_secs_f64());
    }
    let (mw, md) = (median(tw), median(td));
    println!(
        "## Overhead without distributed features\n\nCornell box, point light, 128×128, 4 spp, \
         bit-identical images: Whitted {:.2} ms, Distributed {:.2} ms, ratio {:.3} \
         (medians of 11 interleaved runs)\n",
        mw * 1e3,
        md * 1e3,
        md / mw
    );
}

fn versus_mitsuba() {
    const SIZE: u32 = 256;
    let peers = concat!(env!("CARGO_MANIFEST_DIR"), "/target/peers");
    let ref_path = format!("{peers}/mitsuba_direct_ref.exr");
    let Ok(reference) = strahl::io::image::read_exr(&ref_path) else {
        println!(
            "Mitsuba 3: {ref_path} not found (tools/peers/README.md makes it); comparison \
             skipped."
        );
        return;
    };
    // The reference's own noise: a quarter of the MSE between its two independent halves,
    // subtracted from every MSE below (it is in each of them, independent of the render).
    let noise = match (
        strahl::io::image::read_exr(format!("{peers}/mitsuba_direct_ref_a.exr")),
        strahl::io::image::read_exr(format!("{peers}/mitsuba_direct_ref_b.exr")),
    ) {
        (Ok(a), Ok(b)) => Some((a, b)),
        _ => None,
    };
    let Some(mut mitsuba) = mitsuba::Mitsuba::start(2) else {
        return;
    };
    let scene = with_size(&strahl::scene::presets::cornell_box(), SIZE);
    let geometry = strahl::geometry_of(&scene);
    let masked = strahl::area_light_pixels(&scene);
    let kept = masked.iter().filter(|m| !**m).count();
    let noise_mse = noise.map_or(0.0, |(a, b)| mse(&a, &b, &masked) / 4.0);
    let rounds = env_list("DIST_BENCH_ROUNDS", &[3])[0].max(1);
    let settings = settings();
    let mut md = format!(
        "## Against Mitsuba 3\n\nCornell box, direct light, {SIZE}×{SIZE}, RMSE over {kept} \
         pixels (the light's left out) against Mitsuba's converged reference (its own RMSE \
         {:.2e}, from its two halves, is subtracted in MSE); {} rayon threads; {}; {rounds} \
         interleaved rounds, median seconds, MSE averaged over the rounds; R = MSE·t / \
         Mitsuba's\n\n\
         | spp | renderer | seconds | RMSE | MSE × s | R |\n| ---: | --- | ---: | ---: | ---: | ---: |\n",
        noise_mse.sqrt(),
        rayon::current_num_threads(),
        mitsuba.banner,
    );
    let mut csv = String::from("spp,renderer,seconds,rmse,mse_seconds,r\n");
    for spp in env_list("DIST_BENCH_SPP", &[16, 64, 256, 1024]) {
        let n = settings.len() + 1;
        let (mut secs, mut mses) = (vec![Vec::new(); n], vec![0.0; n]);
        for round in 0..rounds {
            let seed = u64::from(round);
            for (i, (_, d)) in settings.iter().enumerate() {
                let s = Instant::now();
                let r = at(*d, spp, seed).render(&scene, &geometry);
                secs[i].push(s.elapsed().as_secs_f64());
                mses[i] += mse(&r.film.to_image(), &reference, &masked) / f64::from(rounds);
            }
            let (image, wall) = mitsuba.render(spp, seed);
            secs[n - 1].push(wall);
            mses[n - 1] += mse(&image, &reference, &masked) / f64::from(rounds);
        }
        let t: Vec<f64> = secs.into_iter().map(median).collect();
        let names = settings.iter().map(|(s, _)| *s).chain(["Mitsuba 3"]);
        for m in &mut mses {
            *m = (*m - noise_mse).max(0.0);
        }
        let theirs = mses[n - 1] * t[n - 1];
        for (i, name) in names.enumerate() {
            let (rmse, mt) = (mses[i].sqrt(), mses[i] * t[i]);
            let r = mt / theirs;
            writeln!(
                md,
                "| {spp} | {name} | {:.3} | {rmse:.4e} | {mt:.3e} | {r:.2} |",
                t[i]
            )
            .expect("a String");
            writeln!(csv, "{spp},{name},{:.6},{rmse:.6e},{mt:.6e},{r:.4}", t[i]).expect("a String");
        }
        eprintln!("mitsuba section: {spp} spp done");
    }
    println!("{md}");
    write_csv("distributed_mitsuba.csv", &csv);
}

fn main() {
    let on = measure::sections();
    if on("mitsuba") {
        versus_mitsuba();
    }
    if on("breakdown") {
        breakdown::run();
    }
    if on("scenes") {
        scenes::run();
    }
    if on("overhead") {
        overhead();
    }
    if on("textures") {
        textures::run();
    }
}
