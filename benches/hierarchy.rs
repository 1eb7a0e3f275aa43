//! Hierarchical radiosity on the Cornell box: time and error against Mitsuba 3 and against the
//! uniform mesh, scaling, and the floor's radiosity across the blocks' contact lines.
//!
//! `cargo bench --bench hierarchy [-- PART…]`, parts `mitsuba`, `scaling`, `leaks` (all by
//! default). Each prints a Markdown table and writes CSV to `target/bench/`. The Mitsuba parts
//! need `target/peers/mitsuba_gi_ref.exr` (`tools/peers/README.md`).
//!
//! `HR_TOL`, `HR_SRC`, `HR_MIN_AREA`, `HR_POINTS`, `HR_RAYS`, `HR_GATHER_RAYS`, `HR_PASSES`,
//! `HR_INHERIT` (0 or 1), `HR_CONTACT` (0 or 1) override the hierarchical defaults, `HR_SPP` the tracer's samples
//! (64), `HR_PATTERN=jitter` its pattern (else Sobol', the CLI's default), `HR_ROUNDS` the
//! rounds (3); `HR_ONLY=1` skips the uniform meshes and `HR_DUMP=1` writes the images as
//! `target/bench/hr_K.exr` and `hr_K_combined.exr` and the tracer alone as `hr_direct.exr` (for
//! exploring; the tables quote the defaults). With `target/peers/mitsuba_gi_deep.exr` (65 536
//! spp) the errors are given against it too.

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
        gather_rays: env("HR_GATHER_RAYS", d.gather_rays),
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

/// `target/peers/{file}`, if made (`tools/peers/README.md`).
fn peer(file: &str) -> Option<Image> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/target/peers");
    strahl::io::image::read_exr(format!("{dir}/{file}")).ok()
}

fn reference() -> Option<Image> {
    let r = peer("mitsuba_gi_ref.exr");
    if r.is_none() {
        println!(
            "\nMitsuba 3: target/peers/mitsuba_gi_ref.exr not found; skipped (tools/peers/README.md)."
        );
    }
    r
}

/// The 65 536-spp reference, if made: the 8192-spp one's own noise is about 0.43 % MAE /
/// mean, close to the goals.
fn deep_reference() -> Option<Image> {
    peer("mitsuba_gi_deep.exr")
}

/// With `HR_DUMP=1`, writes `image` as `target/bench/{name}.exr`.
fn dump(name: &str, image: &Image) {
    if env("HR_DUMP", 0) == 1 {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/target/bench");
        strahl::io::image::write_exr(format!("{dir}/{name}.exr"), image).expect("exr");
    }
}

/// The tracer's samples per pixel in the combined pipeline.
const SPP: u32 = 64;

fn tracer() -> Distributed {
    Distributed {
        base: Whitted {
            samples_per_pixel: env("HR_SPP", SPP),
            pattern: if env("HR_PATTERN", String::from("sobol")) == "jitter" {
                Pattern::Jittered
            } else {
                Pattern::Sobol
            },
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

/// Where a solve's time went.
fn breakdown(s: &Solved) -> String {
    match &s.hierarchy {
        Some(h) => {
            let refine: f64 = h.passes.iter().map(|p| p.refine_seconds).sum();
            let solve: f64 = h.passes.iter().map(|p| p.solve_seconds).sum();
            format!(
                "refine {refine:.3}, solve {solve:.3}, display mesh {:.3}, final gather {:.3}",
                h.display_seconds, h.gather_seconds
            )
        }
        None => format!(
            "form factors {:.3}, solve {:.3}",
            s.form_factor_seconds, s.solve_seconds
        ),
    }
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
    let mut references = vec![("8192 spp", reference)];
    references.extend(deep_reference().map(|d| ("65 536 spp", d)));
    let mut md = format!(
        "\n## Against Mitsuba 3 (path, full GI), 256², light's pixels excluded\n\n\
         Radiosity displayed by Gouraud (16 grid samples per pixel); radiosity + ray tracing: \
         the distributed tracer at {} spp × 2 light samples ({:?}). MAE / mean against each \
         reference (its spp). Times: medians of interleaved rounds, both threads.\n\n\
         Links: the uniform mesh's non-zero form factors.\n\n\
         | meshing | elements | links | levels | radiosity s |",
        tracer().base.samples_per_pixel,
        tracer().base.pattern,
    );
    for (name, _) in &references {
        write!(md, " radiosity MAE ({name}) |").expect("string");
    }
    md.push_str(" combined s |");
    for (name, _) in &references {
        write!(md, " combined MAE ({name}) |").expect("string");
    }
    md.push_str("\n|---|---|---|---|---|");
    md.push_str(&"---|".repeat(2 * references.len() + 1));
    md.push('\n');
    let mut csv = String::from("meshing,elements,links,levels,radiosity_s,combined_s");
    for (name, _) in &references {
        let n = name.replace([' ', '\u{a0}'], "");
        write!(csv, ",radiosity_mae_{n},combined_mae_{n}").expect("string");
    }
    csv.push('\n');
    let mut times = vec![(Vec::new(), Vec::new()); configs.len()];
    let mut errors = vec![vec![(0.0, 0.0); references.len()]; configs.len()];
    let mut sizes = vec![(0, 0, 0); configs.len()];
    let mut stages = vec![String::new(); configs.len()];
    if env("HR_DUMP", 0) == 1 {
        // The tracer alone (its samples are the combined renders'): their difference is the
        // indirect light without the tracer's noise.
        let geometry = strahl::geometry_of(&scene);
        dump(
            "hr_direct",
            &tracer().render(&scene, &geometry).film.to_image(),
        );
    }
    for _ in 0..rounds {
        for (k, (_, r)) in configs.iter().enumerate() {
            let (s, t) = solve(&scene, r);
            times[k].0.push(t);
            let image = display(&s, &scene);
            for (e, (_, r)) in errors[k].iter_mut().zip(&references) {
                e.0 = error(&image, r, &mask);
            }
            dump(&format!("hr_{k}"), &image);
            sizes[k] = describe(&s);
            stages[k] = breakdown(&s);
            let combined = strahl::combined::RadiosityTrace {
                radiosity: *r,
                tracer: tracer(),
                ..strahl::combined::RadiosityTrace::default()
            };
            let t = Instant::now();
            let out = combined.render(&scene).expect("renders");
            times[k].1.push(t.elapsed().as_secs_f64());
            let image = out.render.film.to_image();
            for (e, (_, r)) in errors[k].iter_mut().zip(&references) {
                e.1 = error(&image, r, &mask);
            }
            dump(&format!("hr_{k}_combined"), &image);
        }
    }
    for (k, (name, _)) in configs.iter().enumerate() {
        let (e, l, v) = sizes[k];
        let (rt, ct) = (median(times[k].0.clone()), median(times[k].1.clone()));
        let percent = |f: &dyn Fn(&(f64, f64)) -> f64| -> String {
            errors[k]
                .iter()
                .map(|e| format!(" {:.2} % |", 100.0 * f(e)))
                .collect()
        };
        writeln!(
            md,
            "| {name} | {e} | {l} | {v} | {rt:.3} |{} {ct:.3} |{}",
            percent(&|e| e.0),
            percent(&|e| e.1)
        )
        .expect("string");
        write!(csv, "{name},{e},{l},{v},{rt:.4},{ct:.4}").expect("string");
        for (re, ce) in &errors[k] {
            write!(csv, ",{re:.6},{ce:.6}").expect("string");
        }
        csv.push('\n');
        eprintln!(
            "{name}: {e} elements, {rt:.2} s, combined {ct:.2} s, {:?}",
            errors[k]
        );
    }
    md.push_str("\nStages (seconds, the last round):\n\n");
    for (k, (name, _)) in configs.iter().enumerate() {
        writeln!(md, "- {name}: {}", stages[k]).expect("string");
    }
    write("hierarchy_mitsuba.csv", &csv);
    println!("{md}");
}

fn main() {
    let want = shared::wanted();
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
