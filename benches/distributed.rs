//! The distributed tracer: what it costs when a scene needs none of its dimensions, and its
//! run time against error on the shared Cornell box.
//!
//! `cargo bench --bench distributed`. Three parts:
//!
//! 1. **Overhead**: the Cornell box with its area light replaced by a point light (no area
//!    light, gloss, aperture or motion) at 128 × 128, 4 jittered spp; `Whitted` and
//!    `Distributed` rendered alternately, 11 times each, median wall times and their ratio
//!    (the images are checked bit-identical);
//! 2. **Time against error**: the built-in Cornell box (all diffuse, one area light) at
//!    256 × 256, RMSE against our own 1024-spp, 4-light-sample render (two independent
//!    halves, whose difference estimates its own noise), for 1–256 spp and 1 or 4 light
//!    samples; median of 3 runs (1 for 256 spp). Writes CSV (`spp, light_samples, seconds,
//!    rmse, rmse_corrected`, the last with the reference's own noise variance subtracted) to `target/bench/distributed.csv` and prints a Markdown table;
//! 3. **Mitsuba 3**, if `target/peers/mitsuba_direct_ref.exr` and
//!    `mitsuba_direct_256spp.exr` exist (`tools/peers/`): the per-channel means of our
//!    reference against Mitsuba's converged one (the light's pixels, reference red ≥ 10, left
//!    out), and the RMSE of our 256-spp render and of Mitsuba's against Mitsuba's reference,
//!    with our time; Mitsuba's time is in `tools/peers/README.md`.

use std::fmt::Write as _;
use std::time::Instant;

use strahl::glam::Vec3;
use strahl::sampling::Pattern;
use strahl::scene::{Comparison, Image, Light, Scene};
use strahl::trace::{Distributed, Render, SampleCounts, Whitted};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn with_size(scene: &Scene, size: u32) -> Scene {
    let camera = scene.camera().with_resolution(size, size);
    scene.clone().with_camera(camera).expect("a valid camera")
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
        stratified: true,
        ..Distributed::default()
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
        "Overhead without distributed features (Cornell box, point light, 128×128, 4 spp, \
         bit-identical images): Whitted {:.2} ms, Distributed {:.2} ms, ratio {:.3} \
         (medians of 11 interleaved runs)\n",
        mw * 1e3,
        md * 1e3,
        md / mw
    );
}

struct Row {
    spp: u32,
    light_samples: u32,
    seconds: f64,
    rmse: f64,
    rmse_corrected: f64,
}

fn time_render(
    scene: &Scene,
    geometry: &strahl::bvh::Accelerator,
    d: Distributed,
) -> (Render, f64) {
    let runs = if d.base.samples_per_pixel >= 256 {
        1
    } else {
        3
    };
    let mut times = Vec::new();
    let mut last = None;
    for _ in 0..runs {
        let s = Instant::now();
        let r = d.render(scene, geometry);
        times.push(s.elapsed().as_secs_f64());
        last = Some(r);
    }
    (last.expect("runs > 0"), median(times))
}

/// The light's pixels in `reference` (red ≥ 10).
fn light_mask(reference: &Image) -> Vec<bool> {
    reference.pixels().iter().map(|p| p.x >= 10.0).collect()
}

fn main() {
    overhead();

    const SIZE: u32 = 256;
    let scene = with_size(&strahl::scene::presets::cornell_box(), SIZE);
    let geometry = strahl::geometry_of(&scene);
    let start = Instant::now();
    // Two independent halves of 512 spp × 4 light samples: their mean is the reference, and a
    // quarter of the MSE between them its own noise (the films' variance of the mean treats
    // jittered, stratified samples as independent and overstates it).
    let half = |seed| {
        distributed(512, 4, seed)
            .render(&scene, &geometry)
            .film
            .to_image()
    };
    let (a, b) = (half(0x5eed_0000_0512), half(0x5eed_0001_0512));
    let reference_seconds = start.elapsed().as_secs_f64();
    let covered = strahl::area_light_pixels(&scene);
    let kept = covered.iter().filter(|c| !**c).count();
    let noise_mse = Comparison::new(&a, &b)
        .and_then(|c| c.excluding(&covered))
        .expect("same size")
        .mse()
        / 4.0;
    let reference = Image::from_pixels(
        SIZE,
        SIZE,
        a.pixels()
            .iter()
            .zip(b.pixels())
            .map(|(x, y)| 0.5 * (*x + *y))
            .collect(),
    );

    let mut rows = Vec::new();
    let mut ours_256 = None;
    for light_samples in [1u32, 4] {
        for spp in [1u32, 4, 16, 64, 256] {
            let (r, seconds) = time_render(&scene, &geometry, distributed(spp, light_samples, 1));
            let image = r.film.to_image();
            let mse = Comparison::new(&image, &reference)
                .and_then(|c| c.excluding(&covered))
                .expect("same size")
                .mse();
            rows.push(Row {
                spp,
                light_samples,
                seconds,
                rmse: mse.sqrt(),
                rmse_corrected: (mse - noise_mse).max(0.0).sqrt(),
            });
            if spp == 256 && light_samples == 1 {
                ours_256 = Some((image, seconds));
            }
        }
    }

    let mut csv = String::from("spp,light_samples,seconds,rmse,rmse_corrected\n");
    let mut md = format!(
        "Distributed, Cornell box {SIZE}×{SIZE}, {kept} pixels (the light's excluded), \
         reference 2 × 512 spp × 4 light samples ({reference_seconds:.1} s, its own estimated \
         RMSE {:.2e}); {} rayon threads\n\n\
         | spp | light samples | seconds | RMSE | RMSE − ref. noise | MSE × s |\n\
         | ---: | ---: | ---: | ---: | ---: | ---: |\n",
        noise_mse.sqrt(),
        rayon::current_num_threads()
    );
    for r in &rows {
        writeln!(
            csv,
            "{},{},{:.6},{:.6e},{:.6e}",
            r.spp, r.light_samples, r.seconds, r.rmse, r.rmse_corrected
        )
        .expect("writing to a String");
        writeln!(
            md,
            "| {} | {} | {:.3} | {:.4e} | {:.4e} | {:.3e} |",
            r.spp,
            r.light_samples,
            r.seconds,
            r.rmse,
            r.rmse_corrected,
            r.rmse_corrected.powi(2) * r.seconds
        )
        .expect("writing to a String");
    }
    print!("{md}");
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/target/bench");
    std::fs::create_dir_all(dir).expect("create target/bench");
    std::fs::write(format!("{dir}/distributed.csv"), csv).expect("write distributed.csv");
    eprintln!("wrote {dir}/distributed.csv");

    let peers = concat!(env!("CARGO_MANIFEST_DIR"), "/target/peers");
    let (ref_path, m256_path) = (
        format!("{peers}/mitsuba_direct_ref.exr"),
        format!("{peers}/mitsuba_direct_256spp.exr"),
    );
    let (Ok(mref), Ok(m256)) = (
        strahl::io::image::read_exr(&ref_path),
        strahl::io::image::read_exr(&m256_path),
    ) else {
        println!("\nMitsuba 3: {ref_path} or {m256_path} not found; comparison skipped.");
        return;
    };
    let (ours_256, ours_seconds) = ours_256.expect("rendered above");
    let red = light_mask(&mref);
    for (name, mask) in [("red ≥ 10", &red), ("light > 0", &covered)] {
        let ours = Comparison::new(&reference, &mref)
            .and_then(|c| c.excluding(mask))
            .expect("Mitsuba's reference is 256×256");
        let (a, b) = (ours.test_mean(), ours.reference_mean());
        let rel = (a - b) / b;
        let ours_256 = Comparison::new(&ours_256, &mref)
            .and_then(|c| c.excluding(mask))
            .expect("same size");
        let theirs = Comparison::new(&m256, &mref)
            .and_then(|c| c.excluding(mask))
            .expect("same size");
        println!(
            "\nMitsuba 3 (direct), mask {name}, {} pixels:\n\
             - means, our 1024-spp reference {:.5?} vs Mitsuba's reference {:.5?}: relative \
             {:+.3} %, {:+.3} %, {:+.3} %\n\
             - 256 spp against Mitsuba's reference: strahl (1 light sample) RMSE {:.4e} in \
             {ours_seconds:.2} s (MSE × s = {:.3e}); Mitsuba RMSE {:.4e} (time: \
             tools/peers/README.md)",
            ours.pixel_count(),
            a.to_array(),
            b.to_array(),
            100.0 * rel.x,
            100.0 * rel.y,
            100.0 * rel.z,
            ours_256.rmse(),
            ours_256.mse() * ours_seconds,
            theirs.rmse(),
        );
    }
}
