//! The path tracer: run time against error side by side with Mitsuba 3's path tracer on the
//! Cornell box with every bounce, the furnace against both, where the time per sample goes,
//! the roulette's and the light samples' settings, and hierarchical radiosity + ray tracing
//! at equal time.
//!
//! `cargo bench --bench path [-- SECTION…]`, sections (all by default):
//!
//! - `mitsuba`: the shared Cornell box, 256 × 256, full global illumination, against the
//!   converged 65 536-spp Mitsuba reference `target/peers/mitsuba_gi_deep.exr`
//!   (`tools/peers/README.md`; its own noise, from its halves `_ab` and `_cd`, is subtracted
//!   in MSE; the light's pixels left out): for 64, 256 and 1024 spp (`PATH_BENCH_SPP`), each
//!   strahl setting and Mitsuba (`path`, `max_depth 64`, Russian roulette from depth 5,
//!   `multijitter`, 2 threads, warmed up) rendered in turn, `PATH_BENCH_ROUNDS` rounds
//!   (default 3) with seeds 0, 1, …: median seconds, RMSE from the mean MSE over the rounds,
//!   MSE × s, R = (MSE·t) strahl / (MSE·t) Mitsuba, and each channel's mean against the
//!   reference's. CSV: `target/bench/path_mitsuba.csv`.
//! - `furnace`: the furnace (exact 2), 64 × 64 at 64 spp: worst and RMS per-pixel error, the
//!   mean's, and the seconds, strahl against `tools/peers/mitsuba_furnace.py --depth -1`.
//! - `breakdown`: nanoseconds per pixel sample by stage (`benches/shared/stages.rs`), 1 and 2
//!   threads, with the rays and the path lengths.
//! - `settings`: MSE × s on the box at 64 spp and the furnace's errors for the roulette's and
//!   the light samples' settings (how the defaults were chosen).
//! - `radiosity`: hierarchical radiosity + ray tracing (its defaults, 64 spp) against the
//!   path tracer at about the same time and at 4× and 16× that, MAE / mean against the
//!   reference, and the two pipelines' images against each other.
//!
//! `PATH_BENCH_SETTINGS="K = 1"` keeps the settings whose names contain one of the
//! comma-separated words.

#[path = "../shared/machine.rs"]
mod machine;
#[path = "../shared/measure.rs"]
mod measure;
#[path = "../shared/mitsuba.rs"]
mod mitsuba;
mod radiosity;
mod sections;
#[path = "../shared/stages.rs"]
mod stages;

use std::fmt::Write as _;
use std::time::Instant;

use strahl::scene::{Image, Scene};

pub(crate) use measure::{env_list, median, mse, write_csv};
use strahl::trace::{PathTracer, Roulette};

/// The Cornell box at `size` × `size`.
pub(crate) fn cornell(size: u32) -> Scene {
    strahl::scene::presets::cornell_box()
        .with_resolution(size, size)
        .expect("a valid camera")
}

/// `p` at `spp` samples per pixel with `seed`.
pub(crate) fn at(mut p: PathTracer, spp: u32, seed: u64) -> PathTracer {
    p.base.base.samples_per_pixel = spp;
    p.base.base.seed = seed;
    p
}

/// The settings compared: (name, settings; spp and seed are set per run). The first is the
/// default.
pub(crate) fn settings() -> Vec<(&'static str, PathTracer)> {
    let d = PathTracer::default();
    let mut k2 = d;
    k2.base.light_samples = 2;
    let mitsuba = PathTracer {
        roulette: Roulette::MITSUBA,
        ..d
    };
    let mut v = vec![
        ("default (K = 1)", d),
        ("K = 2", k2),
        ("K = 1, Mitsuba's roulette", mitsuba),
    ];
    if let Ok(keep) = std::env::var("PATH_BENCH_SETTINGS") {
        v.retain(|(name, _)| keep.split(',').any(|k| name.contains(k.trim())));
    }
    v
}

/// The per-channel means of `image` over the pixels not `masked`.
pub(crate) fn means(image: &Image, masked: &[bool]) -> [f64; 3] {
    let mut sum = [0.0f64; 3];
    let mut n = 0.0;
    for (p, m) in image.pixels().iter().zip(masked) {
        if !m {
            for (s, c) in sum.iter_mut().zip(p.to_array()) {
                *s += f64::from(c);
            }
            n += 1.0;
        }
    }
    sum.map(|s| s / n)
}

/// The deep GI reference, its own MSE (a quarter of its halves' MSE), and the mask.
pub(crate) fn reference(scene: &Scene) -> Option<(Image, f64, Vec<bool>)> {
    let peers = concat!(env!("CARGO_MANIFEST_DIR"), "/target/peers");
    let path = format!("{peers}/mitsuba_gi_deep.exr");
    let Ok(reference) = strahl::io::image::read_exr(&path) else {
        println!("Mitsuba 3: {path} not found (tools/peers/README.md makes it); skipped.");
        return None;
    };
    let masked = strahl::area_light_pixels(scene);
    let noise = match (
        strahl::io::image::read_exr(format!("{peers}/mitsuba_gi_deep_ab.exr")),
        strahl::io::image::read_exr(format!("{peers}/mitsuba_gi_deep_cd.exr")),
    ) {
        (Ok(a), Ok(b)) => mse(&a, &b, &masked) / 4.0,
        _ => 0.0,
    };
    Some((reference, noise, masked))
}

fn versus_mitsuba() {
    let scene = cornell(256);
    let Some((reference, noise, masked)) = reference(&scene) else {
        return;
    };
    let Some(mut mitsuba) = mitsuba::Mitsuba::start(64) else {
        return;
    };
    let geometry = strahl::geometry_of(&scene);
    let kept = masked.iter().filter(|m| !**m).count();
    let truth = means(&reference, &masked);
    let rounds = env_list("PATH_BENCH_ROUNDS", &[3])[0].max(1);
    let settings = settings();
    let mut md = format!(
        "## Against Mitsuba 3\n\n{}. Cornell box, every bounce, 256×256, RMSE over {kept} \
         pixels (the light's left out) against the 65 536-spp Mitsuba reference (its own \
         RMSE {:.2e} subtracted in MSE); {} rayon threads; {}, max_depth 64; {rounds} \
         interleaved rounds, median seconds, MSE averaged over the rounds; R = MSE·t / \
         Mitsuba's; means: each channel's mean over the rounds against the reference's\n\n\
         | spp | renderer | seconds | RMSE | MSE × s | R | mean R, G, B |\n\
         | ---: | --- | ---: | ---: | ---: | ---: | --- |\n",
        machine::describe(),
        noise.sqrt(),
        rayon::current_num_threads(),
        mitsuba.banner,
    );
    let mut csv = String::from("spp,renderer,seconds,rmse,mse_seconds,r,mean_r,mean_g,mean_b\n");
    for spp in env_list("PATH_BENCH_SPP", &[64, 256, 1024]) {
        let n = settings.len() + 1;
        let (mut secs, mut mses) = (vec![Vec::new(); n], vec![0.0; n]);
        let mut sums = vec![[0.0f64; 3]; n];
        let mut add = |i: usize, image: &Image, t: f64, secs: &mut Vec<Vec<f64>>| {
            secs[i].push(t);
            mses[i] += mse(image, &reference, &masked) / f64::from(rounds);
            for (s, m) in sums[i].iter_mut().zip(means(image, &masked)) {
                *s += m / f64::from(rounds);
            }
        };
        for round in 0..rounds {
            let seed = u64::from(round);
            for (i, (_, p)) in settings.iter().enumerate() {
                let s = Instant::now();
                let r = at(*p, spp, seed).render(&scene, &geometry);
                add(i, &r.film.to_image(), s.elapsed().as_secs_f64(), &mut secs);
            }
            let (image, wall) = mitsuba.render(spp, seed);
            add(n - 1, &image, wall, &mut secs);
        }
        let t: Vec<f64> = secs.into_iter().map(median).collect();
        for m in &mut mses {
            *m = (*m - noise).max(0.0);
        }
        let theirs = mses[n - 1] * t[n - 1];
        let names = settings.iter().map(|(s, _)| *s).chain(["Mitsuba 3"]);
        for (i, name) in names.enumerate() {
            let (rmse, mt) = (mses[i].sqrt(), mses[i] * t[i]);
            let r = mt / theirs;
            let rel = [0, 1, 2].map(|c| 100.0 * (sums[i][c] / truth[c] - 1.0));
            writeln!(
                md,
                "| {spp} | {name} | {:.3} | {rmse:.4e} | {mt:.3e} | {r:.2} | {:+.3} %, {:+.3} %, {:+.3} % |",
                t[i], rel[0], rel[1], rel[2]
            )
            .expect("a String");
            writeln!(
                csv,
                "{spp},{name},{:.6},{rmse:.6e},{mt:.6e},{r:.4},{:.6},{:.6},{:.6}",
                t[i], sums[i][0], sums[i][1], sums[i][2]
            )
            .expect("a String");
        }
        eprintln!("mitsuba section: {spp} spp done");
    }
    println!("{md}");
    write_csv("path_mitsuba.csv", &csv);
}

fn main() {
    let on = measure::sections();
    if on("mitsuba") {
        versus_mitsuba();
    }
    if on("furnace") {
        sections::furnace();
    }
    if on("breakdown") {
        sections::breakdown();
    }
    if on("settings") {
        sections::tuning();
    }
    if on("radiosity") {
        radiosity::run();
    }
}
