//! The path bench's furnace, breakdown and settings sections (see `main.rs`).

use std::fmt::Write as _;
use std::path::Path;
use std::process::Command;
use std::time::Instant;

use strahl::scene::{Image, Scene};
use strahl::trace::{PathTracer, RenderStats, Roulette};

use crate::stages::{COLUMNS, Work, stages};
use crate::{at, cornell, env_list, machine, median, mse, reference, settings};

fn furnace_scene() -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/furnace/scene.toml");
    strahl::io::load_scene(&path).expect("the furnace scene loads")
}

/// Worst and RMS per-pixel relative error and the mean's, against `truth`.
fn errors(image: &Image, truth: f64) -> (f64, f64, f64) {
    let rel: Vec<f64> = image
        .pixels()
        .iter()
        .flat_map(|p| p.to_array())
        .map(|v| f64::from(v) / truth - 1.0)
        .collect();
    let n = rel.len() as f64;
    let worst = rel.iter().fold(0.0f64, |m, r| m.max(r.abs()));
    let rms = (rel.iter().map(|r| r * r).sum::<f64>() / n).sqrt();
    (worst, rms, rel.iter().sum::<f64>() / n)
}

/// The furnace's errors for `p` at 64 spp, seeds 0–3: per seed (worst, RMS, mean, seconds).
fn furnace_runs(scene: &Scene, p: PathTracer) -> Vec<(f64, f64, f64, f64)> {
    let geometry = strahl::geometry_of(scene);
    (0..4)
        .map(|seed| {
            let s = Instant::now();
            let image = at(p, 64, seed).render(scene, &geometry).film.to_image();
            let t = s.elapsed().as_secs_f64();
            let (w, r, m) = errors(&image, 2.0);
            (w, r, m, t)
        })
        .collect()
}

pub(crate) fn furnace() {
    let scene = furnace_scene();
    let mut md = format!(
        "## The furnace\n\n{}. Closed cube, ρ = 0.5, L_e = 1 on every wall, exact 2; 64 × 64 at \
         64 spp, four seeds; per-pixel relative error\n\n\
         | renderer | seed | worst pixel | RMS | mean | seconds |\n\
         | --- | ---: | ---: | ---: | ---: | ---: |\n",
        machine::describe()
    );
    for (name, p) in settings() {
        for (seed, (w, r, m, t)) in furnace_runs(&scene, p).into_iter().enumerate() {
            writeln!(
                md,
                "| strahl {name} | {seed} | {:.2} % | {:.3} % | {:+.4} % | {t:.3} |",
                100.0 * w,
                100.0 * r,
                100.0 * m
            )
            .expect("a String");
        }
    }
    let script = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tools/peers/mitsuba_furnace.py"
    );
    match Command::new("python3")
        .args([script, "--depth", "-1", "--spp", "64"])
        .output()
    {
        Ok(o) if o.status.success() => {
            let out = String::from_utf8_lossy(&o.stdout);
            for line in out.lines().filter(|l| l.starts_with("seed")) {
                // "seed 0: worst pixel 14.46 %, RMS 2.540 %, mean -0.0557 %, 0.104 s"
                let f: Vec<&str> = line.split([',', ':']).map(str::trim).collect();
                let num = |s: &str| s.split_whitespace().find_map(|w| w.parse::<f64>().ok());
                let (seed, w, r, m, t) = (
                    num(f[0]).unwrap_or(f64::NAN),
                    num(f[1]).unwrap_or(f64::NAN),
                    num(f[2]).unwrap_or(f64::NAN),
                    num(f[3]).unwrap_or(f64::NAN),
                    num(f[4]).unwrap_or(f64::NAN),
                );
                writeln!(
                    md,
                    "| Mitsuba 3 (path, every bounce, independent) | {seed} | {w:.2} % | {r:.3} % | {m:+.4} % | {t:.3} |"
                )
                .expect("a String");
            }
        }
        _ => md.push_str("\n(Mitsuba 3 did not run: see tools/peers/README.md.)\n"),
    }
    println!("{md}");
}

/// The 2-D draws of a path render: light, BRDF, glossy and lens samples, the continuations'
/// lobe choices and directions.
fn pairs(s: &RenderStats) -> u64 {
    let d = s.drawn;
    d.light + d.brdf + d.gloss + d.lens + d.continuation + s.rays.indirect
}

pub(crate) fn breakdown() {
    let scene = cornell(256);
    let geometry = strahl::geometry_of(&scene);
    let spp = env_list("PATH_BENCH_BREAKDOWN_SPP", &[64])[0];
    let mut md = format!(
        "## Per-sample cost by stage\n\n{}. Cornell box 256×256, every bounce, {spp} spp; ns \
         of CPU per pixel sample (seconds × threads / samples), medians of 5\n\n\
         | setting | threads | {COLUMNS} | bounces / path |\n\
         | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n",
        machine::describe()
    );
    for (name, p) in settings() {
        let p = at(p, spp, 0);
        let render = |g: &dyn strahl::geometry::Intersect| p.render(&scene, g);
        let bounces = render(&geometry).stats.mean_path_length();
        let work = Work {
            scene: &scene,
            geometry: &geometry,
            render: &render,
            pattern: p.base.base.pattern,
            spp,
            seed: p.base.base.seed,
            points: spp * p.base.light_samples,
            tile_size: p.base.base.tile_size,
            pairs,
        };
        for threads in [1, 2] {
            let v = stages(&work, threads);
            write!(md, "| {name} | {threads} |").expect("a String");
            for x in &v[..7] {
                write!(md, " {x:.0} |").expect("a String");
            }
            writeln!(md, " {:.3} | {:.3} | {bounces:.3} |", v[7], v[8]).expect("a String");
        }
    }
    println!("{md}");
}

/// The roulette and the light samples: MSE × s on the box at 64 spp (medians of 3 seeds'
/// seconds, MSE averaged) against the deep reference, and the furnace's worst and RMS error
/// (the mean over four seeds).
pub(crate) fn tuning() {
    let scene = cornell(256);
    let Some((reference, noise, masked)) = reference(&scene) else {
        return;
    };
    let geometry = strahl::geometry_of(&scene);
    let furnace = furnace_scene();
    let d = PathTracer::default();
    let with = |k: u32, depth: u32, threshold: f32| {
        let mut p = d;
        p.base.light_samples = k;
        p.roulette = Roulette {
            depth,
            threshold,
            ..Roulette::default()
        };
        p
    };
    let r = Roulette::default();
    let mut cases = vec![(format!("K = 1, depth {}, t = {}", r.depth, r.threshold), d)];
    for (k, depth, t) in [
        (2, 5, 0.1),
        (1, 5, 1.0),
        (1, 2, 0.1),
        (1, 3, 0.1),
        (1, 2, 0.3),
        (1, 1, 0.5),
    ] {
        cases.push((
            format!("K = {k}, depth {depth}, t = {t}"),
            with(k, depth, t),
        ));
    }
    cases.push((
        "Mitsuba's rule (depth 5, t = 1, cap 0.95)".into(),
        PathTracer {
            roulette: Roulette::MITSUBA,
            ..d
        },
    ));
    let mut md = format!(
        "## Settings\n\n{}. The box at 64 spp (256², against the 65 536-spp reference, its \
         own noise subtracted; 3 seeds interleaved) and the furnace at 64 spp (64², four \
         seeds)\n\n\
         | setting | box s | box RMSE | box MSE × s | bounces / path | furnace worst | furnace RMS |\n\
         | --- | ---: | ---: | ---: | ---: | ---: | ---: |\n",
        machine::describe()
    );
    let mut rows = vec![(Vec::new(), 0.0, 0.0); cases.len()];
    for seed in 0..3 {
        for (i, (_, p)) in cases.iter().enumerate() {
            let s = Instant::now();
            let r = at(*p, 64, seed).render(&scene, &geometry);
            rows[i].0.push(s.elapsed().as_secs_f64());
            rows[i].1 += mse(&r.film.to_image(), &reference, &masked) / 3.0;
            rows[i].2 = r.stats.mean_path_length();
        }
    }
    for ((name, p), (t, m, len)) in cases.iter().zip(rows) {
        let t = median(t);
        let m = (m - noise).max(0.0);
        let f = furnace_runs(&furnace, *p);
        let worst = f.iter().map(|x| x.0).sum::<f64>() / 4.0;
        let rms = f.iter().map(|x| x.1).sum::<f64>() / 4.0;
        writeln!(
            md,
            "| {name} | {t:.3} | {:.4e} | {:.3e} | {len:.3} | {:.2} % | {:.3} % |",
            m.sqrt(),
            m * t,
            100.0 * worst,
            100.0 * rms
        )
        .expect("a String");
    }
    println!("{md}");
}
