//! Direct light from area lights: how each estimator trades time for error, side by side in
//! one run.
//!
//! ```text
//! cargo bench --bench direct_light -- [cornell] [furnace] [glossy] [lights]
//! ```
//!
//! - **cornell**: the shared Cornell box (256², direct light, the light's pixels excluded)
//!   with the estimator before solid angles (every emitter, by area, light samples only) and
//!   after (solid angle, and solid angle warped by the cosine), at 16, 64 and 256 spp: seconds
//!   and RMSE against Mitsuba 3's converged direct-light reference when `tools/peers/` has
//!   made it (`target/peers/mitsuba_direct_ref.exr`), else against our own 2 × 2048-spp
//!   render;
//!   and the per-channel means of a 1024-spp render against that reference;
//! - **furnace**: `tests/scenes/furnace` (exact 1.5), before and after, worst and RMS relative
//!   pixel error and the mean's, at 16, 64 and 256 spp;
//! - **glossy**: a Phong floor (n = 10 … 1000) under a large light: RMSE at equal time of light
//!   samples only, BRDF samples only and multiple importance sampling, against a 16× longer
//!   MIS render (its own noise, estimated from its two independent halves, subtracted);
//! - **lights**: a floor under 128 lights: every emitter per sample against one chosen by power
//!   or through the light tree, time, shadow rays per sample and RMSE at equal spp, against a
//!   16× longer tree render (likewise).
//!
//! Times are medians of interleaved runs on all rayon threads. A Markdown table goes to stdout
//! and CSV to `target/bench/direct_light_*.csv`; each table's header names the CPU.

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use strahl::scene::{Comparison, Image, Scene};
use strahl::trace::{
    DirectLight, Distributed, EmitterSampling, LightSelection, Render, Strategy, Whitted,
};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The CPU's model name and the widest SIMD it offers, for the tables' headers.
fn cpu() -> String {
    let model = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    #[cfg(target_arch = "x86_64")]
    let simd = if std::arch::is_x86_feature_detected!("avx512f") {
        "AVX-512"
    } else if std::arch::is_x86_feature_detected!("avx2") {
        "AVX2"
    } else {
        "SSE2"
    };
    #[cfg(not(target_arch = "x86_64"))]
    let simd = "scalar";
    format!(
        "{model}, {simd}, {} rayon threads",
        rayon::current_num_threads()
    )
}

fn tracer(spp: u32, light_samples: u32, direct: DirectLight, seed: u64) -> Distributed {
    Distributed {
        base: Whitted {
            samples_per_pixel: spp,
            seed,
            ..Distributed::default().base
        },
        light_samples,
        direct,
        ..Distributed::default()
    }
}

/// Renders each tracer `runs` times, interleaved: the last render of each and the median
/// seconds.
fn interleaved(
    scene: &Scene,
    geometry: &strahl::bvh::Accelerator,
    tracers: &[Distributed],
    runs: usize,
) -> Vec<(Render, f64)> {
    let mut times = vec![Vec::new(); tracers.len()];
    let mut last: Vec<Option<Render>> = vec![None; tracers.len()];
    for _ in 0..runs {
        for (i, t) in tracers.iter().enumerate() {
            let s = Instant::now();
            let r = t.render(scene, geometry);
            times[i].push(s.elapsed().as_secs_f64());
            last[i] = Some(r);
        }
    }
    last.into_iter()
        .zip(times)
        .map(|(r, t)| (r.expect("runs > 0"), median(t)))
        .collect()
}

/// A reference: the mean of two independent renders of `spp` samples, and its own MSE, a
/// quarter of the MSE between the halves (over the pixels not in `exclude`).
fn reference(
    scene: &Scene,
    geometry: &strahl::bvh::Accelerator,
    spp: u32,
    exclude: &[bool],
) -> (Image, f64) {
    let half = |seed| {
        let r = tracer(spp, 1, DirectLight::default(), seed).render(scene, geometry);
        r.film.to_image()
    };
    let (a, b) = (half(0x5eed_0001), half(0x5eed_0002));
    let noise = Comparison::new(&a, &b)
        .and_then(|c| c.excluding(exclude))
        .expect("same size")
        .mse()
        / 4.0;
    let pixels = a
        .pixels()
        .iter()
        .zip(b.pixels())
        .map(|(x, y)| 0.5 * (*x + *y))
        .collect();
    (Image::from_pixels(a.width(), a.height(), pixels), noise)
}

fn write_csv(name: &str, csv: &str) {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/target/bench");
    std::fs::create_dir_all(dir).expect("create target/bench");
    std::fs::write(format!("{dir}/direct_light_{name}.csv"), csv).expect("write the CSV");
}

const BEFORE: DirectLight = DirectLight {
    strategy: Strategy::Light,
    selection: LightSelection::All,
    sampling: EmitterSampling::Area,
};

fn variants() -> [(&'static str, DirectLight); 3] {
    [
        ("before: every light, by area", BEFORE),
        (
            "solid angle",
            DirectLight {
                sampling: EmitterSampling::SolidAngle,
                ..DirectLight::default()
            },
        ),
        (
            "solid angle, cosine-warped (default)",
            DirectLight::default(),
        ),
    ]
}

fn cornell() {
    let scene = strahl::scene::presets::cornell_box()
        .with_resolution(256, 256)
        .expect("a valid camera");
    let geometry = strahl::geometry_of(&scene);
    let covered = strahl::area_light_pixels(&scene);
    let peer = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/target/peers/mitsuba_direct_ref.exr"
    );
    let (reference, what, ref_noise) = match strahl::io::image::read_exr(peer) {
        Ok(img) => (
            img,
            "Mitsuba 3's converged direct light (2 × 8280 spp)".to_string(),
            0.0,
        ),
        Err(_) => {
            let (img, noise) = reference(&scene, &geometry, 2048, &covered);
            let what = "our own 2 × 2048-spp render (tools/peers/ has made no Mitsuba reference)";
            (img, what.to_string(), noise)
        }
    };
    let mut csv = String::from("variant,spp,seconds,rmse,mse_times_seconds\n");
    println!(
        "\n## Cornell box, direct light, 256², light's pixels excluded ({})\n\nReference: {what}.\n",
        cpu()
    );
    println!("| estimator | spp | seconds | RMSE | MSE × s |\n| --- | ---: | ---: | ---: | ---: |");
    for spp in [16u32, 64, 256] {
        let tracers: Vec<Distributed> = variants()
            .iter()
            .map(|(_, d)| tracer(spp, 1, *d, 1))
            .collect();
        let runs = if spp >= 256 { 3 } else { 5 };
        for ((name, _), (r, secs)) in variants()
            .iter()
            .zip(interleaved(&scene, &geometry, &tracers, runs))
        {
            let image = r.film.to_image();
            let mse = Comparison::new(&image, &reference)
                .and_then(|c| c.excluding(&covered))
                .expect("same size")
                .mse()
                - ref_noise;
            println!(
                "| {name} | {spp} | {secs:.3} | {:.4e} | {:.3e} |",
                mse.sqrt(),
                mse * secs
            );
            writeln!(csv, "{name},{spp},{secs},{},{}", mse.sqrt(), mse * secs).unwrap();
        }
    }
    let r = tracer(1024, 1, DirectLight::default(), 2).render(&scene, &geometry);
    let image = r.film.to_image();
    let c = Comparison::new(&image, &reference)
        .and_then(|c| c.excluding(&covered))
        .expect("same size");
    let (a, b) = (c.test_mean(), c.reference_mean());
    let rel = (a - b) / b;
    println!(
        "\nPer-channel means, 1024 spp (default) against the reference: {:.6?} vs {:.6?}, relative {:+.3} %, {:+.3} %, {:+.3} %",
        a.to_array(),
        b.to_array(),
        100.0 * rel.x,
        100.0 * rel.y,
        100.0 * rel.z
    );
    write_csv("cornell", &csv);
}

fn furnace() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/furnace/scene.toml");
    let scene = strahl::io::load_scene(&path).expect("the furnace scene");
    let geometry = strahl::geometry_of(&scene);
    println!("\n## Furnace (exact 1.5), distributed, 64² ({})\n", cpu());
    println!(
        "| estimator | spp | seconds | worst pixel | RMS | mean |\n| --- | ---: | ---: | ---: | ---: | ---: |"
    );
    let mut csv = String::from("variant,spp,seconds,worst,rms,mean\n");
    for spp in [16u32, 64, 256] {
        let tracers: Vec<Distributed> = variants()
            .iter()
            .map(|(_, d)| tracer(spp, 1, *d, 1))
            .collect();
        for ((name, _), (r, secs)) in variants()
            .iter()
            .zip(interleaved(&scene, &geometry, &tracers, 3))
        {
            let rel: Vec<f64> = r
                .film
                .to_image()
                .pixels()
                .iter()
                .map(|p| f64::from(p.x) / 1.5 - 1.0)
                .collect();
            let n = rel.len() as f64;
            let worst = rel.iter().fold(0.0f64, |m, r| m.max(r.abs()));
            let rms = (rel.iter().map(|r| r * r).sum::<f64>() / n).sqrt();
            let mean = rel.iter().sum::<f64>() / n;
            println!(
                "| {name} | {spp} | {secs:.3} | {:.2} % | {:.3} % | {:+.4} % |",
                100.0 * worst,
                100.0 * rms,
                100.0 * mean
            );
            writeln!(csv, "{name},{spp},{secs},{worst},{rms},{mean}").unwrap();
        }
    }
    write_csv("furnace", &csv);
}

fn glossy() {
    println!(
        "\n## Glossy floor under a large light, 96 × 64 ({})\n",
        cpu()
    );
    println!(
        "RMSE at equal time T (the MIS run's): RMSE·√(t/T), against a 16× longer MIS render with its noise subtracted.\n"
    );
    println!(
        "| n | light only | BRDF only | MIS | MIS / better | within 10 % |\n| ---: | ---: | ---: | ---: | ---: | --- |"
    );
    let mut csv = String::from("exponent,strategy,spp,seconds,rmse,rmse_equal_time\n");
    let strategies = [Strategy::Light, Strategy::Brdf, Strategy::Mis];
    for n in [10.0f32, 30.0, 100.0, 300.0, 1000.0] {
        let scene = strahl::scene::presets::glossy_floor(n);
        let geometry = strahl::geometry_of(&scene);
        let pixels = (scene.camera().width() * scene.camera().height()) as usize;
        let (reference, ref_noise) = reference(&scene, &geometry, 2048, &vec![false; pixels]);
        let tracers: Vec<Distributed> = strategies
            .iter()
            .map(|s| {
                tracer(
                    256,
                    1,
                    DirectLight {
                        strategy: *s,
                        ..DirectLight::default()
                    },
                    1,
                )
            })
            .collect();
        // Seven interleaved runs: the MIS and light-only runs differ by a few per cent in time
        // where they draw the same samples (small n), under the machine's noise of ±15 %.
        let runs = interleaved(&scene, &geometry, &tracers, 7);
        let t_mis = runs[2].1;
        let mut eq = Vec::new();
        for (s, (r, secs)) in strategies.iter().zip(&runs) {
            let mse =
                strahl::scene::mse(&r.film.to_image(), &reference).expect("same size") - ref_noise;
            let at_t = (mse.max(0.0) * secs / t_mis).sqrt();
            writeln!(csv, "{n},{s:?},256,{secs},{},{at_t}", mse.max(0.0).sqrt()).unwrap();
            eq.push(at_t);
        }
        let better = eq[0].min(eq[1]);
        println!(
            "| {n} | {:.4e} | {:.4e} | {:.4e} | {:.3} | {} |",
            eq[0],
            eq[1],
            eq[2],
            eq[2] / better,
            if eq[2] <= 1.1 * better {
                "met"
            } else {
                "not met"
            }
        );
    }
    write_csv("glossy", &csv);
}

fn lights() {
    let scene = strahl::scene::presets::many_lights(128);
    let geometry = strahl::geometry_of(&scene);
    println!(
        "\n## 128 lights over a floor, 128 × 96, 64 spp ({})\n",
        cpu()
    );
    let pixels = (scene.camera().width() * scene.camera().height()) as usize;
    let (reference, ref_noise) = reference(&scene, &geometry, 512, &vec![false; pixels]);
    let names = [
        ("every light", LightSelection::All),
        ("by power", LightSelection::Power),
        ("light tree", LightSelection::Tree),
    ];
    let tracers: Vec<Distributed> = names
        .iter()
        .map(|(_, s)| {
            tracer(
                64,
                1,
                DirectLight {
                    selection: *s,
                    ..DirectLight::default()
                },
                1,
            )
        })
        .collect();
    println!("Reference: the light tree at 2 × 512 spp (its noise subtracted).\n");
    println!(
        "| selection | seconds | shadow rays / sample | RMSE | MSE × s |\n| --- | ---: | ---: | ---: | ---: |"
    );
    let mut csv = String::from("selection,seconds,shadow_rays_per_sample,rmse,mse_times_seconds\n");
    for ((name, _), (r, secs)) in names
        .iter()
        .zip(interleaved(&scene, &geometry, &tracers, 3))
    {
        let mse =
            strahl::scene::mse(&r.film.to_image(), &reference).expect("same size") - ref_noise;
        let per = r.stats.rays.shadow as f64 / r.stats.samples as f64;
        println!(
            "| {name} | {secs:.3} | {per:.2} | {:.4e} | {:.3e} |",
            mse.max(0.0).sqrt(),
            mse * secs
        );
        writeln!(
            csv,
            "{name},{secs},{per},{},{}",
            mse.max(0.0).sqrt(),
            mse * secs
        )
        .unwrap();
    }
    write_csv("lights", &csv);
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let all = args.is_empty();
    let on = |s: &str| all || args.iter().any(|a| a == s);
    if on("cornell") {
        cornell();
    }
    if on("furnace") {
        furnace();
    }
    if on("glossy") {
        glossy();
    }
    if on("lights") {
        lights();
    }
}
