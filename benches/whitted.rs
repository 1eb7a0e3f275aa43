//! Run time against error for the Whitted tracer: the built-in Cornell box at 128 × 128,
//! RMSE and relative MSE against a 256-spp jittered reference, for each pixel pattern at
//! 1–32 spp and for adaptive supersampling at several thresholds.
//!
//! `cargo bench --bench whitted`. Each configuration is rendered 3 times and the median wall
//! time reported (all threads of the default rayon pool). Writes CSV (`pattern, spp,
//! primary_rays, seconds, rmse, relative_mse`; for adaptive rows `spp` is the mean number of
//! primary rays per pixel) to `target/bench/whitted.csv` and prints a Markdown table.
//!
//! The reference has noise of its own: its estimated RMSE about the true image (from its
//! per-pixel variance of the mean) is printed; errors near it are not resolved.

use std::fmt::Write as _;
use std::time::Instant;

use strahl::sampling::Pattern;
use strahl::scene::{Comparison, Image, Scene};
use strahl::trace::{Adaptive, Whitted};

const SIZE: u32 = 128;
const RUNS: usize = 3;

struct Row {
    pattern: String,
    spp: String,
    primary_rays: u64,
    seconds: f64,
    rmse: f64,
    relative_mse: f64,
}

fn measure(
    scene: &Scene,
    geometry: &strahl::bvh::Accelerator,
    w: Whitted,
    reference: &Image,
) -> (u64, f64, f64, f64) {
    let mut times = Vec::with_capacity(RUNS);
    let mut last = None;
    for _ in 0..RUNS {
        let start = Instant::now();
        let r = w.render(scene, geometry);
        times.push(start.elapsed().as_secs_f64());
        last = Some(r);
    }
    times.sort_by(f64::total_cmp);
    let r = last.expect("RUNS > 0");
    let image = r.film.to_image();
    let c = Comparison::new(&image, reference).expect("same size");
    (
        r.stats.rays.primary,
        times[RUNS / 2],
        c.rmse(),
        c.relative_mse(),
    )
}

fn main() {
    let scene = strahl::scene::presets::cornell_box();
    let scene = scene
        .clone()
        .with_camera(scene.camera().with_resolution(SIZE, SIZE))
        .expect("a valid camera");
    let geometry = strahl::geometry_of(&scene);
    let pixels = u64::from(SIZE * SIZE);

    let start = Instant::now();
    let reference = Whitted {
        samples_per_pixel: 256,
        pattern: Pattern::Jittered,
        seed: 0x5eed_0000_0256,
        ..Whitted::default()
    }
    .render(&scene, &geometry);
    let reference_seconds = start.elapsed().as_secs_f64();
    let film = &reference.film;
    let mut noise = 0.0f64;
    for y in 0..SIZE {
        for x in 0..SIZE {
            noise += f64::from(film.variance_of_mean(x, y).element_sum());
        }
    }
    let reference_noise = (noise / (3 * pixels) as f64).sqrt();
    let reference = film.to_image();

    let mut rows = Vec::new();
    for pattern in Pattern::ALL {
        for spp in [1u32, 2, 4, 8, 16, 32] {
            let w = Whitted {
                samples_per_pixel: spp,
                pattern,
                seed: 1,
                ..Whitted::default()
            };
            let (primary_rays, seconds, rmse, relative_mse) =
                measure(&scene, &geometry, w, &reference);
            rows.push(Row {
                pattern: pattern.name().to_string(),
                spp: spp.to_string(),
                primary_rays,
                seconds,
                rmse,
                relative_mse,
            });
        }
    }
    for threshold in [0.4f32, 0.2, 0.1, 0.05, 0.025] {
        let w = Whitted {
            adaptive: Some(Adaptive {
                threshold,
                max_level: 3,
            }),
            ..Whitted::default()
        };
        let (primary_rays, seconds, rmse, relative_mse) = measure(&scene, &geometry, w, &reference);
        rows.push(Row {
            pattern: format!("adaptive-t{threshold}-l3"),
            spp: format!("{:.2}", primary_rays as f64 / pixels as f64),
            primary_rays,
            seconds,
            rmse,
            relative_mse,
        });
    }

    let mut csv = String::from("pattern,spp,primary_rays,seconds,rmse,relative_mse\n");
    let mut md = format!(
        "Whitted, Cornell box {SIZE}×{SIZE}, reference 256 spp jittered ({reference_seconds:.2} s, \
         its own estimated RMSE {reference_noise:.2e}); median of {RUNS} runs, \
         {} rayon threads\n\n| pattern | spp | primary rays | seconds | RMSE | relative MSE |\n\
         | --- | ---: | ---: | ---: | ---: | ---: |\n",
        rayon::current_num_threads()
    );
    for r in &rows {
        writeln!(
            csv,
            "{},{},{},{:.6},{:.6e},{:.6e}",
            r.pattern, r.spp, r.primary_rays, r.seconds, r.rmse, r.relative_mse
        )
        .expect("writing to a String");
        writeln!(
            md,
            "| {} | {} | {} | {:.4} | {:.4e} | {:.4e} |",
            r.pattern, r.spp, r.primary_rays, r.seconds, r.rmse, r.relative_mse
        )
        .expect("writing to a String");
    }
    print!("{md}");
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/target/bench");
    std::fs::create_dir_all(dir).expect("create target/bench");
    std::fs::write(format!("{dir}/whitted.csv"), csv).expect("write whitted.csv");
    eprintln!("wrote {dir}/whitted.csv");
}
