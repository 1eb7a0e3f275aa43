//! Where a pixel sample's time goes: nanoseconds per sample by stage, on the Cornell box
//! (256 × 256, `DIST_BENCH_BREAKDOWN_SPP` spp, default 64), for each setting, 1 and 2
//! threads; the stages are `benches/shared/stages.rs`'s (camera, sampler, closest and shadow
//! rays, film, and the rest: the tracer's own shading, direct-light sampling and recursion).

use std::fmt::Write as _;

use strahl::trace::RenderStats;

#[path = "../shared/stages.rs"]
mod stages;

use crate::{at, settings, with_size};
use stages::{COLUMNS, Work, stages};

/// The 2-D draws of a distributed render: light, BRDF, glossy and lens samples.
fn pairs(s: &RenderStats) -> u64 {
    let d = s.drawn;
    d.light + d.brdf + d.gloss + d.lens
}

pub(crate) fn run() {
    let scene = with_size(&strahl::scene::presets::cornell_box(), 256);
    let geometry = strahl::geometry_of(&scene);
    let spp = crate::env_list("DIST_BENCH_BREAKDOWN_SPP", &[64])[0];
    let mut md = format!(
        "## Per-sample cost by stage\n\nCornell box 256×256, {spp} spp; ns of CPU per pixel \
         sample (seconds × threads / samples), medians of 5\n\n\
         | setting | threads | {COLUMNS} |\n\
         | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n"
    );
    for (name, d) in settings() {
        let d = at(d, spp, 0);
        let render = |g: &dyn strahl::geometry::Intersect| d.render(&scene, g);
        let work = Work {
            scene: &scene,
            geometry: &geometry,
            render: &render,
            pattern: d.base.pattern,
            spp,
            seed: d.base.seed,
            points: spp * d.light_samples,
            tile_size: d.base.tile_size,
            pairs,
        };
        for threads in [1, 2] {
            let v = stages(&work, threads);
            write!(md, "| {name} | {threads} |").expect("a String");
            for x in &v[..7] {
                write!(md, " {x:.0} |").expect("a String");
            }
            writeln!(md, " {:.3} | {:.3} |", v[7], v[8]).expect("a String");
        }
    }
    println!("{md}");
}
