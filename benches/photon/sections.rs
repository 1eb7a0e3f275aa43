//! The photon bench's rate, breakdown and settings sections (see `main.rs`).

use std::fmt::Write as _;
use std::time::Instant;

use strahl::trace::{Pass, Sppm};

use crate::{caustic_scene, env_list, machine, median, mse, photon, reference, write_csv};

/// The least-squares slope of log y against log x.
fn slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (lx, ly): (Vec<f64>, Vec<f64>) = points.iter().map(|(x, y)| (x.ln(), y.ln())).unzip();
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let cov: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
    let var: f64 = lx.iter().map(|x| (x - mx).powi(2)).sum();
    cov / var
}

pub(crate) fn rate() {
    let scene = caustic_scene();
    let geometry = strahl::geometry_of(&scene);
    let Some(reference) = reference(&scene, &geometry) else {
        return;
    };
    let passes = env_list("PHOTON_BENCH_PASSES", &[4, 16, 64, 256, 1024]);
    let seeds = 3u64;
    let mut md = format!(
        "## Consistency: error against passes\n\n{}. The caustic scene, photon mapping's \
         defaults ({} photons per pass, α = 2/3); MSE against the reference (its own \
         subtracted), mean of {seeds} seeds\n\n\
         | passes | seconds | MSE whole | MSE caustic |\n| ---: | ---: | ---: | ---: |\n",
        machine::describe(),
        Sppm::default().photons_for(&scene)
    );
    let mut csv = String::from("passes,seconds,mse_whole,mse_caustic\n");
    let (mut whole, mut caustic) = (Vec::new(), Vec::new());
    for &n in &passes {
        let (mut w, mut c, mut t) = (0.0, 0.0, Vec::new());
        for seed in 0..seeds {
            let s = Instant::now();
            let image = photon(n, seed).render(&scene, &geometry).render.image();
            t.push(s.elapsed().as_secs_f64());
            w += mse(&image, &reference.image, &reference.light) / seeds as f64;
            c += mse(&image, &reference.image, &reference.outside) / seeds as f64;
        }
        let (w, c) = (
            (w - reference.noise.0).max(1e-30),
            (c - reference.noise.1).max(1e-30),
        );
        let t = median(t);
        whole.push((f64::from(n), w));
        caustic.push((f64::from(n), c));
        writeln!(md, "| {n} | {t:.3} | {w:.3e} | {c:.3e} |").expect("a String");
        writeln!(csv, "{n},{t:.6},{w:.6e},{c:.6e}").expect("a String");
    }
    // The asymptotic rate: the fit over the larger half of the pass counts.
    let tail = passes.len() / 2;
    writeln!(
        md,
        "\nslope of log MSE against log N from {} passes on: whole {:.3}, caustic {:.3} \
         (SPPM's rate: −0.667); over all: whole {:.3}, caustic {:.3}",
        passes[tail],
        slope(&whole[tail..]),
        slope(&caustic[tail..]),
        slope(&whole),
        slope(&caustic)
    )
    .expect("a String");
    println!("{md}");
    write_csv("photon_rate.csv", &csv);
}

pub(crate) fn breakdown() {
    let scene = caustic_scene();
    let geometry = strahl::geometry_of(&scene);
    let passes = env_list("PHOTON_BENCH_BREAKDOWN_PASSES", &[256])[0];
    let mut md = format!(
        "## Where a pass's time goes\n\n{}. The caustic scene 128×128, photon mapping's \
         defaults, {passes} passes; milliseconds of wall time per pass by stage, medians of 3 \
         renders\n\n\
         | threads | camera paths | photons | grid + gathering | pass | photons stored / pass | µs / photon |\n\
         | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n",
        machine::describe()
    );
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a pool");
        let runs: Vec<Vec<Pass>> = (0..3)
            .map(|_| pool.install(|| photon(passes, 0).render(&scene, &geometry).passes))
            .collect();
        let per = |f: fn(&Pass) -> f64| {
            median(
                runs.iter()
                    .map(|r| 1e3 * r.iter().map(f).sum::<f64>() / r.len() as f64)
                    .collect(),
            )
        };
        let (cam, ph, gather, all) = (
            per(|p| p.camera_seconds),
            per(|p| p.photon_seconds),
            per(|p| p.gather_seconds),
            per(|p| p.seconds),
        );
        let stored = per(|p| p.stored as f64 / 1e3);
        let m = f64::from(Sppm::default().photons_for(&scene));
        writeln!(
            md,
            "| {threads} | {cam:.2} | {ph:.2} | {gather:.2} | {all:.2} | {:.0} | {:.3} |",
            stored * 1e3 / 1e3,
            ph * 1e3 / m * threads as f64
        )
        .expect("a String");
    }
    println!("{md}");
}

pub(crate) fn settings() {
    let scene = caustic_scene();
    let geometry = strahl::geometry_of(&scene);
    let Some(reference) = reference(&scene, &geometry) else {
        return;
    };
    let pixels = 128 * 128;
    let auto = Sppm::default().initial_radius(&scene);
    let mut md = format!(
        "## Settings\n\n{}. The caustic scene 128×128 (16 384 pixels); MSE × s over the \
         whole image and the caustic region, mean of 2 seeds; the automatic radius is \
         {auto:.2}\n\n\
         | passes | photons / pass | radius | α | seconds | MSE × s whole | MSE × s caustic |\n\
         | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n",
        machine::describe()
    );
    // One setting varied at a time from the defaults (a photon per pixel, the automatic
    // radius, α = 2/3).
    let mut configs: Vec<(u32, f32, f32)> = [pixels / 4, pixels / 2, 2 * pixels]
        .into_iter()
        .map(|m| (m, auto, 2.0 / 3.0))
        .collect();
    configs.extend([0.5, 0.75, 1.5, 2.0].map(|k| (pixels, k * auto, 2.0 / 3.0)));
    configs.extend([0.5, 0.8].map(|a| (pixels, auto, a)));
    configs.insert(0, (pixels, auto, 2.0 / 3.0));
    for passes in env_list("PHOTON_BENCH_SETTINGS_PASSES", &[64, 256]) {
        for &(photons, radius, alpha) in &configs {
            let (mut w, mut c, mut t) = (0.0, 0.0, 0.0);
            for seed in 0..2 {
                let mut s = photon(passes, seed);
                s.photons = Some(photons);
                s.radius = Some(radius);
                s.alpha = alpha;
                let start = Instant::now();
                let image = s.render(&scene, &geometry).render.image();
                t += start.elapsed().as_secs_f64() / 2.0;
                w += mse(&image, &reference.image, &reference.light) / 2.0;
                c += mse(&image, &reference.image, &reference.outside) / 2.0;
            }
            let (w, c) = (w - reference.noise.0, c - reference.noise.1);
            writeln!(
                md,
                "| {passes} | {photons} | {radius:.2} | {alpha:.3} | {t:.3} | {:.3e} | {:.3e} |",
                w * t,
                c * t
            )
            .expect("a String");
        }
    }
    println!("{md}");
}
