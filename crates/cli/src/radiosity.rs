//! `strahl render --pipeline radiosity`: meshing, form factors, a solver, and the display by
//! the rasterizer (the lecture's radiosity + Gouraud + z-buffer).

use std::fmt::Write as _;
use std::time::Instant;

use strahl::combined::{Caustics, RadiosityTrace};
use strahl::radiosity::display::{self, write_ply};
use strahl::radiosity::{
    FormFactorMethod, Hierarchical, Meshing, Radiosity, Settings, Solved, Solver,
};
use strahl::raster::Pipeline as Raster;
use strahl::sampling::PixelPattern;
use strahl::scene::{Part, Scene};
use strahl::trace::{Distributed, Whitted};

use crate::args::{FormFactorArg, RenderArgs, SolverArg};
use crate::render::{Format, json_str, refocused, resized, write_image};
use crate::tracer::{pattern, whitted};
use crate::{Failure, create_parent, load_scene, write_text};

/// The configuration the flags describe.
fn config(a: &RenderArgs) -> Result<Radiosity, Failure> {
    let method = a.form_factors.unwrap_or(FormFactorArg::Raycast);
    for (flag, given, wanted) in [
        (
            "--hemicube-resolution",
            a.hemicube_resolution.is_some(),
            FormFactorArg::Hemicube,
        ),
        ("--ff-rays", a.ff_rays.is_some(), FormFactorArg::Raycast),
        (
            "--raycast-emitters",
            a.raycast_emitters,
            FormFactorArg::Raycast,
        ),
        (
            "--ff-points",
            a.ff_points.is_some(),
            FormFactorArg::Analytic,
        ),
    ] {
        if given && method != wanted {
            return Err(Failure(format!(
                "{flag} needs --form-factors {}",
                match wanted {
                    FormFactorArg::Analytic => "analytic",
                    FormFactorArg::Hemicube => "hemicube",
                    FormFactorArg::Raycast => "raycast",
                }
            )));
        }
    }
    let uniform_only = [
        ("--patch-area", a.patch_area.is_some()),
        ("--patches", a.patches.is_some()),
        ("--form-factors", a.form_factors.is_some()),
        ("--hemicube-resolution", a.hemicube_resolution.is_some()),
        ("--ff-rays", a.ff_rays.is_some()),
        ("--raycast-emitters", a.raycast_emitters),
        ("--ff-points", a.ff_points.is_some()),
        ("--solver", a.solver.is_some()),
        ("--no-reciprocity", a.no_reciprocity),
    ];
    let hierarchical_only = [
        ("--hr-tolerance", a.hr_tolerance.is_some()),
        ("--hr-source-tolerance", a.hr_source_tolerance.is_some()),
        ("--hr-min-area", a.hr_min_area.is_some()),
        ("--no-contact-lines", a.no_contact_lines),
    ];
    if let Some((flag, _)) = uniform_only.iter().find(|f| a.hierarchical && f.1) {
        return Err(Failure(format!(
            "{flag} sets the uniform mesh, not --hierarchical radiosity"
        )));
    }
    if let Some((flag, _)) = hierarchical_only.iter().find(|f| !a.hierarchical && f.1) {
        return Err(Failure(format!("{flag} needs --hierarchical")));
    }
    let h = Hierarchical::default();
    let hierarchical = a.hierarchical.then(|| Hierarchical {
        tolerance: a.hr_tolerance.unwrap_or(h.tolerance),
        source_tolerance: a.hr_source_tolerance.unwrap_or(h.source_tolerance),
        min_area: a.hr_min_area.unwrap_or(h.min_area),
        contact_lines: !a.no_contact_lines,
        ..h
    });
    // Every flag not given keeps the library's default (`Radiosity::default()`).
    let d = Radiosity::default();
    let default_rays = match d.form_factors {
        FormFactorMethod::RayCast { rays, .. } => rays,
        _ => 1024,
    };
    let form_factors = match method {
        FormFactorArg::Analytic => FormFactorMethod::Analytic {
            points: a
                .ff_points
                .unwrap_or(strahl::radiosity::analytic::DEFAULT_POINTS),
        },
        FormFactorArg::Hemicube => FormFactorMethod::Hemicube {
            resolution: a.hemicube_resolution.unwrap_or(64),
        },
        FormFactorArg::Raycast => FormFactorMethod::RayCast {
            rays: a.ff_rays.unwrap_or(default_rays),
            exact_emitters: !a.raycast_emitters,
        },
    };
    let solver = match a.solver {
        None => d.settings.solver,
        Some(SolverArg::Jacobi) => Solver::Jacobi,
        Some(SolverArg::GaussSeidel) => Solver::GaussSeidel,
        Some(SolverArg::Progressive) => Solver::Progressive,
    };
    let meshing = match (a.patch_area, a.patches) {
        (Some(area), _) => Meshing::for_patch_area(area),
        (None, Some(n)) => Meshing::PatchCount(n),
        (None, None) => d.meshing,
    };
    Ok(Radiosity {
        meshing,
        form_factors,
        reciprocity: !a.no_reciprocity,
        settings: Settings {
            solver,
            tolerance: a.tolerance.unwrap_or(d.settings.tolerance),
            max_iterations: a
                .max_iterations
                .unwrap_or(if solver == Solver::Progressive {
                    100_000
                } else {
                    d.settings.max_iterations
                }),
        },
        seed: a.seed,
        hierarchical,
    })
}

/// The statistics as JSON: settings, times, patch count, iterations and residual history,
/// then `extra` (more `"key": value` pairs, each after a comma, or nothing).
fn stats_json(
    a: &RenderArgs,
    name: &str,
    r: &Radiosity,
    s: &Solved,
    render_seconds: f64,
    wall: f64,
    extra: &str,
) -> String {
    let mut history = String::new();
    for (k, it) in s.solution.history.iter().enumerate() {
        let sep = if k == 0 { "" } else { ", " };
        let _ = write!(
            history,
            "{sep}{{\"iteration\": {}, \"residual\": {}, \"unshot\": {}, \"entries\": {}, \"seconds\": {}}}",
            it.iteration, it.residual, it.unshot, it.entries, it.seconds
        );
    }
    let method = r.form_factors;
    let setting = match method {
        FormFactorMethod::Analytic { points } => format!("\"ff_points\": {points}"),
        FormFactorMethod::Hemicube { resolution } => {
            format!("\"hemicube_resolution\": {resolution}")
        }
        FormFactorMethod::RayCast {
            rays,
            exact_emitters,
        } => format!("\"ff_rays\": {rays}, \"exact_emitters\": {exact_emitters}"),
    };
    format!(
        "{{\"pipeline\": \"{}\", \"scene\": {}, \"spp\": {}, \"patches\": {}, \
         \"form_factors\": \"{}\", {setting}, \"reciprocity\": {}, \"solver\": \"{:?}\", \
         \"tolerance\": {}, \"max_iterations\": {}, \"rows_computed\": {}, \
         \"form_factor_seconds\": {}, \"solve_seconds\": {}, \"render_seconds\": {render_seconds}, \
         \"wall_seconds\": {wall}, \"iterations\": {}, \"converged\": {}, \"residual\": {}, \
         \"history\": [{history}], \"unlit\": {}{}{extra}}}\n",
        a.pipeline.name(),
        json_str(name),
        a.spp(),
        s.mesh.len(),
        method.name(),
        r.reciprocity,
        r.settings.solver,
        r.settings.tolerance,
        r.settings.max_iterations,
        s.rows_computed,
        s.form_factor_seconds,
        s.solve_seconds,
        s.solution.history.len().saturating_sub(1),
        s.solution.converged,
        s.solution.history.last().map_or(0.0, |i| i.residual),
        crate::unlit_json(s.unlit),
        hierarchy_json(r, s),
    )
}

/// `, "hierarchy": {…}` for hierarchical radiosity (settings, sizes and passes), else nothing.
fn hierarchy_json(r: &Radiosity, s: &Solved) -> String {
    let (Some(h), Some(st)) = (&r.hierarchical, &s.hierarchy) else {
        return String::new();
    };
    let passes: Vec<String> = st
        .passes
        .iter()
        .map(|p| {
            format!(
                "{{\"elements\": {}, \"leaves\": {}, \"links\": {}, \"evaluated\": {}, \"rays\": {}, \
                 \"refine_seconds\": {}, \"solve_seconds\": {}, \"sweeps\": {}}}",
                p.elements, p.leaves, p.links, p.evaluated, p.rays, p.refine_seconds,
                p.solve_seconds, p.sweeps
            )
        })
        .collect();
    format!(
        ", \"hierarchy\": {{\"tolerance\": {}, \"source_tolerance\": {}, \"min_area\": {}, \
         \"max_level\": {}, \"points\": {}, \"visibility_rays\": {}, \"gather_rays\": {}, \
         \"contact_lines\": {}, \
         \"roots\": {}, \"elements\": {}, \"leaves\": {}, \"links\": {}, \"levels\": {}, \
         \"refinement_passes\": {}, \"passes\": [{}], \"display_seconds\": {}, \
         \"gather_seconds\": {}}}",
        h.tolerance,
        h.source_tolerance,
        h.min_area,
        h.max_level,
        h.points,
        h.visibility_rays,
        h.gather_rays,
        h.contact_lines,
        st.roots,
        st.elements,
        st.leaves,
        st.links,
        st.levels,
        st.passes.len(),
        passes.join(", "),
        st.display_seconds,
        st.gather_seconds
    )
}

/// `strahl render --pipeline radiosity`.
pub(crate) fn run(a: &RenderArgs, start: Instant) -> Result<(), Failure> {
    let format = Format::of(&a.out)?;
    let (scene, name) = load_scene(a.scene.as_deref())?;
    let scene = resized(scene, a)?;
    let radiosity = config(a)?;
    point_light_note(&scene, "radiosity");
    let solved = strahl::solve_radiosity(&scene, &radiosity)?;
    crate::warn_unlit("radiosity", solved.unlit);
    let samples = (a.spp() > 1 || a.pattern.is_some())
        .then(|| PixelPattern::new(pattern(a), a.spp(), a.seed));
    let t = Instant::now();
    let render = display::render(
        &solved,
        &scene,
        &Raster {
            samples,
            ..Raster::gouraud()
        },
    )?;
    let render_seconds = t.elapsed().as_secs_f64();
    write_image(a, format, &render.image)?;
    if let Some(path) = &a.radiosity_out {
        write_mesh(path, &solved, a.exposure)?;
    }
    let wall = start.elapsed().as_secs_f64();
    if let Some(path) = &a.stats {
        write_text(
            path,
            &stats_json(a, &name, &radiosity, &solved, render_seconds, wall, ""),
        )?;
    }
    let (w, h) = (scene.camera().width(), scene.camera().height());
    eprintln!(
        "wrote {} ({w}×{h}, radiosity): {} patches, {} {:.2} s, solve ({:?}) \
         {:.3} s, {} iterations, residual {:.1e}{}, total {wall:.2} s",
        a.out.display(),
        solved.mesh.len(),
        match &solved.hierarchy {
            Some(h) => format!(
                "hierarchical ({} leaves, {} links, {} levels, {} passes)",
                h.leaves,
                h.links,
                h.levels,
                h.passes.len()
            ),
            None => format!("form factors ({})", radiosity.form_factors.name()),
        },
        solved.form_factor_seconds,
        if radiosity.hierarchical.is_some() {
            Solver::GaussSeidel
        } else {
            radiosity.settings.solver
        },
        solved.solve_seconds,
        solved.solution.history.len().saturating_sub(1),
        solved.solution.history.last().map_or(0.0, |i| i.residual),
        if solved.solution.converged {
            ""
        } else {
            " (not converged)"
        },
    );
    Ok(())
}

/// `strahl render --pipeline radiosity-trace`: the radiosity pass, then the distributed tracer
/// with its indirect light.
pub(crate) fn run_trace(a: &RenderArgs, start: Instant) -> Result<(), Failure> {
    let part = crate::parts::part_of(a)?;
    // A part goes to a partial film, whatever the extension.
    let format = if a.part.is_some() {
        Format::Exr
    } else {
        Format::of(&a.out)?
    };
    let (scene, name) = load_scene(a.scene.as_deref())?;
    let scene = refocused(resized(scene, a)?, a)?;
    let radiosity = config(a)?;
    point_light_note(&scene, "radiosity-trace");
    let base = Whitted { part, ..whitted(a) };
    let combined = RadiosityTrace {
        radiosity,
        tracer: Distributed {
            base,
            light_samples: a
                .light_samples
                .unwrap_or(Distributed::default().light_samples),
            stratified: true,
            direct: crate::tracer::direct(a),
        },
        caustics: (!a.no_caustics).then(|| {
            let d = Caustics::default();
            Caustics {
                photons: a.caustic_photons.unwrap_or(d.photons),
                ..d
            }
        }),
    };
    let result = combined.render(&scene)?;
    crate::warn_unlit("radiosity-trace", result.render.stats.unlit);
    if a.part.is_some() {
        // Every part solves the radiosity pass itself (see `strahl render --help`).
        let mut whole = combined;
        whole.tracer.base.part = Part::WHOLE;
        let print = crate::parts::fingerprint("radiosity-trace", &scene, &whole);
        let extra = format!(", \"radiosity_seconds\": {}", result.radiosity_seconds);
        let trace = result.render.stats.wall_seconds;
        let json = stats_json(
            a,
            &name,
            &radiosity,
            &result.solved,
            trace,
            start.elapsed().as_secs_f64(),
            &extra,
        );
        let tile_size = combined.tracer.base.tile_size;
        return crate::parts::write(a, result.render.film, part, tile_size, print, json);
    }
    write_image(a, format, &result.render.film.to_image())?;
    let solved = &result.solved;
    if let Some(path) = &a.radiosity_out {
        write_mesh(path, solved, a.exposure)?;
    }
    let wall = start.elapsed().as_secs_f64();
    if let Some(path) = &a.stats {
        let extra = format!(
            ", \"radiosity_seconds\": {}, \"caustic_photons\": {}, \"photon_seconds\": {}, \"light_samples\": {}, \"trace\": {}",
            result.radiosity_seconds,
            result.photons.0,
            result.photons.1,
            combined.tracer.light_samples,
            result.render.stats.to_json()
        );
        let render_seconds = result.render.stats.wall_seconds;
        let json = stats_json(a, &name, &radiosity, solved, render_seconds, wall, &extra);
        write_text(path, &json)?;
    }
    let (w, h) = (scene.camera().width(), scene.camera().height());
    let photons = if result.photons.0 > 0 {
        format!(
            "{} photons stored in {:.2} s, ",
            result.photons.0, result.photons.1
        )
    } else {
        String::new()
    };
    eprintln!(
        "wrote {} ({w}×{h}, radiosity-trace): {photons}{} patches in {:.2} s, tracing {:.2} s \
         ({} spp, {} light samples, {} rays), total {wall:.2} s",
        a.out.display(),
        solved.mesh.len(),
        result.radiosity_seconds,
        result.render.stats.wall_seconds,
        combined.tracer.base.samples_per_pixel,
        combined.tracer.light_samples,
        result.render.stats.total_rays(),
    );
    Ok(())
}

/// `--radiosity-out`: the solved mesh as PLY, colours at `exposure` stops.
fn write_mesh(path: &std::path::Path, solved: &Solved, exposure: f32) -> Result<(), Failure> {
    create_parent(path)?;
    let file =
        std::fs::File::create(path).map_err(|e| Failure(format!("{}: {e}", path.display())))?;
    let mut out = std::io::BufWriter::new(file);
    let vertices = solved.vertex_radiance();
    write_ply(&solved.mesh, &vertices, 2f32.powf(exposure), &mut out)
        .and_then(|()| std::io::Write::flush(&mut out))
        .map_err(|e| Failure(format!("{}: {e}", path.display())))
}

/// Radiosity knows only emitting surfaces: say so when the scene has point lights as well
/// (with point lights only, `--pipeline radiosity` warns that the image is black).
fn point_light_note(scene: &Scene, pipeline: &str) {
    let n = scene.lights().len();
    if n == 0 || (pipeline == "radiosity" && !scene.features().area_lights) {
        return;
    }
    let what = if pipeline == "radiosity" {
        "they add nothing to the image"
    } else {
        "they light the traced pass directly but add nothing to the indirect light"
    };
    eprintln!(
        "note: --pipeline {pipeline}: the radiosity pass ignores the scene's {n} point light(s), \
         only emitting surfaces emit; {what}"
    );
}
