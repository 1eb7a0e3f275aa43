//! Run time against error for radiosity on the Cornell box.
//!
//! `cargo bench --bench radiosity`. Three parts, each printed as a Markdown table and written
//! as CSV to `target/bench/`:
//!
//! 1. **Form-factor method × patch count** (`radiosity_methods.csv`): each method at its CLI
//!    default (analytic 4 × 4 points, hemicube 64², ray casting 1024 rays), Gauss–Seidel to
//!    10⁻⁶, rendered at 128² (4 × 4 grid samples per pixel); error = MAE / mean against a fine
//!    converged solution (≈ 8000 patches, 4096 rays), the light's pixels excluded. Times are
//!    medians of 3 (form factors + solve, both threads).
//! 2. **Solvers** (`radiosity_residuals.csv`): residual (progressive: unshot fraction) per
//!    iteration, with time and form-factor entries read, on ≈ 1000 patches; and the error of
//!    the displayed image after a given amount of work (entries read), where progressive
//!    refinement with its ambient term leads early.
//! 3. **Against Mitsuba 3** (if `target/peers/mitsuba_gi_ref.exr` exists, `tools/peers/`): a
//!    converged path-traced render of full global illumination, 256², same camera and box
//!    filter. MAE / mean (the light's pixels excluded) and time per patch count, for radiosity
//!    (displayed by the rasterizer) and for radiosity + ray tracing.

use std::fmt::Write as _;
use std::time::Instant;

use strahl::radiosity::solve::{System, solve};
use strahl::radiosity::{
    FormFactorMethod, Meshing, Radiosity, Settings, Solved, Solver, enforce_reciprocity,
};
use strahl::sampling::Pattern;
use strahl::scene::{Scene, presets};
use strahl::trace::{Distributed, Whitted};

#[path = "shared/radiosity.rs"]
mod shared;

use shared::{display, error, median, write};

fn sized(size: u32) -> Scene {
    let c = presets::cornell_box();
    c.to_builder()
        .camera(c.camera().with_resolution(size, size))
        .build()
        .expect("valid")
}

fn config(patches: u32, method: FormFactorMethod) -> Radiosity {
    Radiosity {
        meshing: Meshing::PatchCount(patches),
        form_factors: method,
        settings: Settings {
            solver: Solver::GaussSeidel,
            tolerance: 1e-6,
            max_iterations: 1000,
        },
        ..Radiosity::default()
    }
}

/// Solves `runs` times; the last solution and the median seconds.
fn timed(scene: &Scene, r: &Radiosity, runs: usize) -> (Solved, f64) {
    let mut times = Vec::new();
    let mut last = None;
    for _ in 0..runs {
        let t = Instant::now();
        let s = strahl::solve_radiosity(scene, r).expect("solves");
        times.push(t.elapsed().as_secs_f64());
        last = Some(s);
    }
    (last.expect("runs > 0"), median(times))
}

fn methods() {
    let scene = sized(128);
    let mask = strahl::area_light_pixels(&scene);
    let fine_cfg = config(
        8000,
        FormFactorMethod::RayCast {
            rays: 4096,
            exact_emitters: true,
        },
    );
    let (fine, fine_s) = timed(&scene, &fine_cfg, 1);
    let reference = display(&fine, &scene);
    eprintln!(
        "fine solution: {} patches in {fine_s:.1} s",
        fine.mesh.len()
    );
    let mut md = format!(
        "\n## Form-factor method × patch count (error against {} patches, 4096 rays)\n\n\
         | method | patches | form factors s | solve s | total s | MAE / mean |\n|---|---|---|---|---|---|\n",
        fine.mesh.len()
    );
    let mut csv = String::from("method,patches,form_factor_s,solve_s,total_s,mae_over_mean\n");
    let cases: [(FormFactorMethod, &[u32]); 3] = [
        (FormFactorMethod::Analytic { points: 4 }, &[100, 300, 1000]),
        (
            FormFactorMethod::Hemicube { resolution: 64 },
            &[100, 300, 1000, 2000],
        ),
        (
            FormFactorMethod::RayCast {
                rays: 1024,
                exact_emitters: true,
            },
            &[100, 300, 1000, 2000, 4000],
        ),
    ];
    for (method, counts) in cases {
        for &n in counts {
            let (s, total) = timed(&scene, &config(n, method), 3);
            let e = error(&display(&s, &scene), &reference, &mask);
            let name = method.name();
            let (p, f, v) = (s.mesh.len(), s.form_factor_seconds, s.solve_seconds);
            writeln!(
                md,
                "| {name} | {p} | {f:.3} | {v:.4} | {total:.3} | {e:.4} |"
            )
            .expect("string");
            writeln!(csv, "{name},{p},{f:.5},{v:.6},{total:.5},{e:.6}").expect("string");
            eprintln!("{name} {p}: {total:.2} s, error {e:.4}");
        }
    }
    write("radiosity_methods.csv", &csv);
    println!("{md}");
}

fn solvers() {
    let scene = sized(128);
    let mask = strahl::area_light_pixels(&scene);
    let base = config(
        1000,
        FormFactorMethod::RayCast {
            rays: 1024,
            exact_emitters: true,
        },
    );
    let mesh = base.mesh(&scene).expect("meshes");
    let geometry = strahl::bvh::Accelerator::new(mesh.primitives());
    let ff = strahl::radiosity::FormFactors::new(&mesh, &geometry, base.form_factors, 0);
    let areas: Vec<f32> = mesh.patches.iter().map(|p| p.area).collect();
    let matrix = enforce_reciprocity(&ff.matrix(), &areas);
    let system = System {
        form_factors: &matrix,
        areas: &areas,
        reflectance: &mesh.reflectance,
        emission: &mesh.emission,
    };
    let run = |solver, max_iterations, tolerance| {
        solve(
            &system,
            &Settings {
                solver,
                tolerance,
                max_iterations,
            },
        )
        .expect("solves")
    };
    let mut csv = String::from("solver,iteration,entries,seconds,residual,unshot\n");
    let mut progressive = None;
    for (name, solver, max) in [
        ("jacobi", Solver::Jacobi, 200),
        ("gauss-seidel", Solver::GaussSeidel, 200),
        ("progressive", Solver::Progressive, 200_000),
    ] {
        let s = run(solver, max, 1e-7);
        for it in &s.history {
            writeln!(
                csv,
                "{name},{},{},{:.6},{:.6e},{:.6e}",
                it.iteration, it.entries, it.seconds, it.residual, it.unshot
            )
            .expect("string");
        }
        eprintln!("{name}: {} iterations to 1e-7", s.history.len() - 1);
        if solver == Solver::Progressive {
            progressive = Some(s);
        }
    }
    let progressive = progressive.expect("solved above");
    write("radiosity_residuals.csv", &csv);
    // The displayed image after a budget of form-factor entries read, against the converged
    // solution: progressive refinement (with the ambient term) against whole sweeps.
    let converged = run(Solver::GaussSeidel, 1000, 1e-8);
    let as_solved = |solution| Solved {
        mesh: mesh.clone(),
        solution,
        form_factors: None,
        rows_computed: 0,
        form_factor_seconds: 0.0,
        solve_seconds: 0.0,
        hierarchy: None,
        vertices: None,
        unlit: None,
    };
    let reference = display(&as_solved(converged), &scene);
    let nnz = matrix.nnz() as u64;
    let mut md = format!(
        "\n## Displayed error after a budget of form-factor entries ({} patches, nnz {nnz})\n\n\
         | budget (sweeps' worth) | jacobi | gauss-seidel | progressive (+ ambient) | progressive shots |\n|---|---|---|---|---|\n",
        mesh.len()
    );
    for sweeps in [1_u32, 2, 3, 5, 8] {
        let budget = u64::from(sweeps) * nnz;
        let j = error(
            &display(&as_solved(run(Solver::Jacobi, sweeps, 0.0)), &scene),
            &reference,
            &mask,
        );
        let g = error(
            &display(&as_solved(run(Solver::GaussSeidel, sweeps, 0.0)), &scene),
            &reference,
            &mask,
        );
        // The number of shots whose rows add up to the budget.
        let shots = progressive
            .history
            .iter()
            .take_while(|it| it.entries <= budget)
            .count()
            .saturating_sub(1) as u32;
        let p = error(
            &display(
                &as_solved(run(Solver::Progressive, shots.max(1), 0.0)),
                &scene,
            ),
            &reference,
            &mask,
        );
        writeln!(md, "| {sweeps} | {j:.4} | {g:.4} | {p:.4} | {shots} |").expect("string");
    }
    println!("{md}");
}

fn mitsuba() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/target/peers/mitsuba_gi_ref.exr"
    );
    let Ok(reference) = strahl::io::image::read_exr(path) else {
        println!("\nMitsuba 3: {path} not found; comparison skipped (tools/peers/README.md).");
        return;
    };
    let scene = sized(256);
    let mask = strahl::area_light_pixels(&scene);
    let mut md = String::from(
        "\n## Against Mitsuba 3 (path, full GI, 2 × 4096 spp), 256², light's pixels excluded\n\n\
         radiosity: ray-cast form factors (1024 rays, exact emitters), Gauss–Seidel to 10⁻⁴, \
         displayed with 16 grid samples per pixel; radiosity + ray tracing: the same first pass, \
         then the distributed tracer at 64 jittered spp × 2 light samples.\n\n\
         | patches | form factors s | solve s | radiosity total s | radiosity MAE / mean | combined total s | combined MAE / mean |\n|---|---|---|---|---|---|---|\n",
    );
    let mut csv = String::from(
        "patches,form_factor_s,solve_s,total_s,mae_over_mean,combined_total_s,combined_mae_over_mean\n",
    );
    for n in [500_u32, 1000, 2000, 4000, 8000] {
        let r = Radiosity {
            settings: Settings {
                solver: Solver::GaussSeidel,
                tolerance: 1e-4,
                max_iterations: 200,
            },
            ..config(
                n,
                FormFactorMethod::RayCast {
                    rays: 1024,
                    exact_emitters: true,
                },
            )
        };
        let (s, total) = timed(&scene, &r, 3);
        let e = error(&display(&s, &scene), &reference, &mask);
        let (p, f, v) = (s.mesh.len(), s.form_factor_seconds, s.solve_seconds);
        let combined = strahl::combined::RadiosityTrace {
            radiosity: r,
            tracer: Distributed {
                base: Whitted {
                    samples_per_pixel: 64,
                    pattern: Pattern::Jittered,
                    ..Whitted::default()
                },
                light_samples: 2,
                stratified: true,
                ..Distributed::default()
            },
            ..strahl::combined::RadiosityTrace::default()
        };
        let (mut times, mut image) = (Vec::new(), None);
        for _ in 0..3 {
            let t = Instant::now();
            let out = combined.render(&scene).expect("renders");
            times.push(t.elapsed().as_secs_f64());
            image = Some(out.render.film.to_image());
        }
        let ct = median(times);
        let ce = error(&image.expect("rendered"), &reference, &mask);
        writeln!(
            md,
            "| {p} | {f:.3} | {v:.4} | {total:.3} | {e:.4} | {ct:.3} | {ce:.4} |"
        )
        .expect("string");
        writeln!(csv, "{p},{f:.5},{v:.6},{total:.5},{e:.6},{ct:.5},{ce:.6}").expect("string");
        eprintln!(
            "mitsuba {p}: radiosity {total:.2} s, error {e:.4}; combined {ct:.2} s, error {ce:.4}"
        );
    }
    write("radiosity_mitsuba.csv", &csv);
    println!("{md}");
}

fn main() {
    let want = shared::wanted();
    if want("mitsuba") {
        mitsuba();
    }
    if want("solvers") {
        solvers();
    }
    if want("methods") {
        methods();
    }
}
