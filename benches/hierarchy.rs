//! Hierarchical radiosity on the Cornell box: time and error against Mitsuba 3 and against the
//! uniform mesh, scaling, and the floor's radiosity across the blocks' contact lines.
//!
//! `cargo bench --bench hierarchy [-- PART…]`, parts `mitsuba`, `scaling`, `leaks` (all by
//! default). Each prints a Markdown table and writes CSV to `target/bench/`. The Mitsuba parts
//! need `target/peers/mitsuba_gi_ref.exr` (`tools/peers/README.md`).
//!
//! `HR_TOL`, `HR_SRC`, `HR_MIN_AREA`, `HR_POINTS`, `HR_RAYS`, `HR_PASSES`, `HR_INHERIT` (0 or
//! 1), `HR_CONTACT` (0 or 1) override the hierarchical defaults, `HR_SPP` the tracer's samples
//! (16), `HR_ROUNDS` the rounds (3); `HR_ONLY=1` skips the uniform meshes and `HR_DUMP=1`
//! writes the Gouraud images as `target/bench/hr_K.exr` (for exploring; the tables quote the
//! defaults).

use std::fmt::Write as _;
use std::time::Instant;

use strahl::radiosity::{Hierarchical, Meshing, Radiosity, Solved};
use strahl::sampling::Pattern;
use strahl::scene::{Image, Scene, presets};
use strahl::trace::{Distributed, Whitted};

#[path = "hierarchy/scenes.rs"]
mod scenes;
#[path = "shared/radiosity.rs"]
mod shared;

use shared::{display, error, median, write};

fn sized(scene: &Scene, size: u32) -> Scene {
    scene
        .to_builder()
        .camera(scene.camera().with_resolution(size, size))
        .build()
        .expect("valid")
}

fn env<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// The defaults, or the environment's overrides.
fn hierarchical() -> Hierarchical {
    let d = Hierarchical::default();
    Hierarchical {
        tolerance: env("HR_TOL", d.tolerance),
        source_tolerance: env("HR_SRC", d.source_tolerance),
        inherit_visibility: env("HR_INHERIT", u8::from(d.inherit_visibility)) == 1,
        min_area: env("HR_MIN_AREA", d.min_area),
        points: env("HR_POINTS", d.points),
        visibility_rays: env("HR_RAYS", d.visibility_rays),
        passes: env("HR_PASSES", d.passes),
        contact_lines: env("HR_CONTACT", 1) == 1,
        base: env("HR_BASE", d.base),
        ..d
    }
}

fn hr(h: Hierarchical) -> Radiosity {
    Radiosity {
        hierarchical: Some(h),
        ..Radiosity::default()
    }
}

fn uniform(patches: u32) -> Radiosity {
    Radiosity {
        meshing: Meshing::PatchCount(patches),
        ..Radiosity::default()
    }
}

/// Solves `runs` times (interleaving is the caller's); the last solution and every time.
fn solve(scene: &Scene, r: &Radiosity) -> (Solved, f64) {
    let t = Instant::now();
    let s = strahl::solve_radiosity(scene, r).expect("solves");
    (s, t.elapsed().as_secs_f64())
}

fn reference() -> Option<Image> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/target/peers/mitsuba_gi_ref.exr"
    );
    let r = strahl::io::image::read_exr(path).ok();
    if r.is_none() {
        println!("\nMitsuba 3: {path} not found; skipped (tools/peers/README.md).");
    }
    r
}

fn tracer() -> Distributed {
    Distributed {
        base: Whitted {
            samples_per_pixel: env("HR_SPP", 16),
            pattern: Pattern::Jittered,
            ..Whitted::default()
        },
        light_samples: 2,
        stratified: true,
        ..Distributed::default()
    }
}

fn describe(s: &Solved) -> (usize, usize, u32) {
    let nnz = s.form_factors.as_ref().map_or(0, |f| f.nnz());
    s.hierarchy
        .as_ref()
        .map_or((s.mesh.len(), nnz, 1), |h| (h.leaves, h.links, h.levels))
}

fn mitsuba() {
    let Some(reference) = reference() else { return };
    let scene = sized(&presets::cornell_box(), 256);
    let mask = strahl::area_light_pixels(&scene);
    let rounds: usize = env("HR_ROUNDS", 3);
    let h = hierarchical();
    let mut configs: Vec<(String, Radiosity)> = vec![("hierarchical".into(), hr(h))];
    for n in [2000_u32, 4000, 8000]
        .into_iter()
        .filter(|_| env("HR_ONLY", 0) == 0)
    {
        configs.push((format!("uniform {n}"), uniform(n)));
    }
    let mut md = String::from(
        "\n## Against Mitsuba 3 (path, full GI, 2 × 4096 spp), 256², light's pixels excluded\n\n\
         Radiosity displayed by Gouraud (16 grid samples per pixel); radiosity + ray tracing: \
         the distributed tracer at 16 jittered spp × 2 light samples. Times: medians of \
         interleaved rounds, both threads.\n\n\
         Links: the uniform mesh's non-zero form factors.\n\n\
         | meshing | elements | links | levels | radiosity s | radiosity MAE / mean | combined s | combined MAE / mean |\n|---|---|---|---|---|---|---|---|\n",
    );
    let mut csv = String::from(
        "meshing,elements,links,levels,radiosity_s,radiosity_mae,combined_s,combined_mae\n",
    );
    let mut times = vec![(Vec::new(), Vec::new()); configs.len()];
    let mut errors = vec![(0.0, 0.0); configs.len()];
    let mut sizes = vec![(0, 0, 0); configs.len()];
    for _ in 0..rounds {
        for (k, (_, r)) in configs.iter().enumerate() {
            let (s, t) = solve(&scene, r);
            times[k].0.push(t);
            let image = display(&s, &scene);
            errors[k].0 = error(&image, &reference, &mask);
            if env("HR_DUMP", 0) == 1 {
                let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/target/bench");
                strahl::io::image::write_exr(format!("{dir}/hr_{k}.exr"), &image).expect("exr");
            }
            sizes[k] = describe(&s);
            let combined = strahl::combined::RadiosityTrace {
                radiosity: *r,
                tracer: tracer(),
            };
            let t = Instant::now();
            let out = combined.render(&scene).expect("renders");
            times[k].1.push(t.elapsed().as_secs_f64());
            errors[k].1 = error(&out.render.film.to_image(), &reference, &mask);
        }
    }
    for (k, (name, _)) in configs.iter().enumerate() {
        let (e, l, v) = sizes[k];
        let (rt, ct) = (median(times[k].0.clone()), median(times[k].1.clone()));
        let (re, ce) = errors[k];
        writeln!(
            md,
            "| {name} | {e} | {l} | {v} | {rt:.3} | {:.2} % | {ct:.3} | {:.2} % |",
            100.0 * re,
            100.0 * ce
        )
        .expect("string");
        writeln!(csv, "{name},{e},{l},{v},{rt:.4},{re:.6},{ct:.4},{ce:.6}").expect("string");
        eprintln!("{name}: {e} elements, {rt:.2} s, {re:.4}; combined {ct:.2} s, {ce:.4}");
    }
    write("hierarchy_mitsuba.csv", &csv);
    println!("{md}");
}

fn main() {
    let only: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let want = |s: &str| only.is_empty() || only.iter().any(|o| o == s);
    if want("mitsuba") {
        mitsuba();
    }
    if want("scaling") {
        scenes::scaling();
    }
    if want("leaks") {
        scenes::leaks();
    }
}
