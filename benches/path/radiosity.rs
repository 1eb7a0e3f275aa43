//! The path tracer against hierarchical radiosity + ray tracing on the Cornell box: the same
//! light transport (the box is all diffuse), one unbiased and noisy, one biased by its mesh
//! and nearly noise-free. Hierarchical radiosity (its defaults) + the distributed tracer
//! (64 Sobol' spp, two light samples, as `cargo bench --bench hierarchy`) is timed first;
//! the path tracer then renders at the power of two of spp whose time comes nearest, and at
//! 4× and 16× that. Errors are MAE / mean against the 65 536-spp reference, the light's
//! pixels left out; each row also has its channels' means against the reference's, and the
//! last table the two pipelines against each other.

use std::fmt::Write as _;
use std::time::Instant;

use strahl::combined::RadiosityTrace;
use strahl::radiosity::{Hierarchical, Radiosity};
use strahl::scene::{Comparison, Image};
use strahl::trace::{Distributed, PathTracer, Whitted};

use crate::{at, cornell, machine, means, median, reference};

fn mae(a: &Image, b: &Image, masked: &[bool]) -> f64 {
    Comparison::new(a, b)
        .and_then(|c| c.excluding(masked))
        .expect("same size")
        .mae_relative_to_mean()
}

pub(crate) fn run() {
    let scene = cornell(256);
    let Some((reference, _, masked)) = reference(&scene) else {
        return;
    };
    let truth = means(&reference, &masked);
    let geometry = strahl::geometry_of(&scene);
    let combined = RadiosityTrace {
        radiosity: Radiosity {
            hierarchical: Some(Hierarchical::default()),
            ..Radiosity::default()
        },
        tracer: Distributed {
            base: Whitted {
                samples_per_pixel: 64,
                ..Distributed::default().base
            },
            ..Distributed::default()
        },
        ..RadiosityTrace::default()
    };
    let (mut times, mut hr) = (Vec::new(), None);
    for _ in 0..3 {
        let s = Instant::now();
        let out = combined.render(&scene).expect("renders");
        times.push(s.elapsed().as_secs_f64());
        hr = Some(out.render.film.to_image());
    }
    let (t_hr, hr) = (median(times), hr.expect("three renders"));
    // The path tracer's seconds per spp, from 16 spp.
    let p = PathTracer::default();
    let s = Instant::now();
    let _ = at(p, 16, 0).render(&scene, &geometry);
    let per_spp = s.elapsed().as_secs_f64() / 16.0;
    let equal = (t_hr / per_spp).log2().round().clamp(0.0, 12.0) as u32;
    let mut md = format!(
        "## Against hierarchical radiosity + ray tracing\n\n{}. Cornell box 256², MAE / mean \
         against the 65 536-spp reference (the light's pixels left out), median of 3 runs' \
         seconds (everything: meshing, links, solve, gather, BVH, tracing)\n\n\
         | pipeline | setting | seconds | MAE / mean | mean R, G, B against the reference |\n\
         | --- | --- | ---: | ---: | --- |\n",
        machine::describe()
    );
    let row = |md: &mut String, name: &str, setting: &str, t: f64, image: &Image| {
        let m = means(image, &masked);
        let rel = [0, 1, 2].map(|c| 100.0 * (m[c] / truth[c] - 1.0));
        writeln!(
            md,
            "| {name} | {setting} | {t:.3} | {:.3} % | {:+.3} %, {:+.3} %, {:+.3} % |",
            100.0 * mae(image, &reference, &masked),
            rel[0],
            rel[1],
            rel[2]
        )
        .expect("a String");
    };
    row(
        &mut md,
        "hierarchical radiosity + ray tracing",
        "defaults, 64 spp",
        t_hr,
        &hr,
    );
    let mut last = None;
    for k in [equal, equal + 2, equal + 4] {
        let spp = 1u32 << k;
        let mut times = Vec::new();
        let mut image = None;
        for seed in 0..3 {
            let s = Instant::now();
            let r = at(p, spp, seed).render(&scene, &geometry);
            times.push(s.elapsed().as_secs_f64());
            image = Some(r.film.to_image());
        }
        let image = image.expect("three renders");
        row(
            &mut md,
            "path",
            &format!("{spp} spp"),
            median(times),
            &image,
        );
        last = Some((spp, image));
    }
    if let Some((spp, path)) = last {
        let (a, b) = (means(&hr, &masked), means(&path, &masked));
        writeln!(
            md,
            "\nThe two against each other (the path tracer at {spp} spp): MAE / mean {:.3} %; \
             channel means differ by {:+.3} %, {:+.3} %, {:+.3} % (radiosity's over the path \
             tracer's)\n",
            100.0 * mae(&hr, &path, &masked),
            100.0 * (a[0] / b[0] - 1.0),
            100.0 * (a[1] / b[1] - 1.0),
            100.0 * (a[2] / b[2] - 1.0)
        )
        .expect("a String");
    }
    println!("{md}");
}
