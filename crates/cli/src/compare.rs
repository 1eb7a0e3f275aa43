//! `strahl compare`: every pipeline of the lecture on one scene, each at several quality
//! settings, timed and measured against one reference.
//!
//! Error: the mean absolute error over pixels and channels divided by the reference's mean
//! (`MAE / mean`), the pixels the area lights touch excluded (their edges dominate otherwise).
//! Time: the wall time of one run, everything included (meshing, form factors, BVH, render).
//! The rasterizer's pipelines light with every light as a point, as Whitted does: an area light
//! as a point at its centroid with the light's radiant intensity `L_e Σ A max(0, n · ω)`
//! ([`strahl::scene::Scene::point_sources`]), and no shadows.

use std::fmt::Write as _;
use std::time::Instant;

use strahl::combined::RadiosityTrace;
use strahl::radiosity::{Hierarchical, Meshing, Radiosity, display};
use strahl::raster::{Pipeline as Raster, Shading};
use strahl::sampling::{Pattern, PixelPattern};
use strahl::scene::{Comparison, Image, Scene};
use strahl::trace::{Distributed, PathTracer, Sppm, Whitted};

use crate::args::CompareArgs;
use crate::{Failure, create_parent, load_scene, write_text};

/// One pipeline at one setting.
#[derive(Clone, Copy, Debug)]
enum Run {
    Gouraud(u32),
    Phong(u32),
    Whitted(u32),
    Distributed(u32),
    Radiosity(u32),
    RadiosityTrace(u32, u32),
    /// Hierarchical radiosity (its defaults) + ray tracing at this many spp.
    Hierarchical(u32),
    Path(u32),
    /// Photon mapping (its defaults) at this many passes.
    Photon(u32),
}

impl Run {
    fn pipeline(self) -> &'static str {
        match self {
            Self::Gouraud(_) => "gouraud",
            Self::Phong(_) => "phong",
            Self::Whitted(_) => "whitted",
            Self::Distributed(_) => "distributed",
            Self::Radiosity(_) => "radiosity",
            Self::RadiosityTrace(..) => "radiosity-trace",
            Self::Hierarchical(_) => "hierarchical-trace",
            Self::Path(_) => "path",
            Self::Photon(_) => "photon",
        }
    }

    fn setting(self) -> String {
        match self {
            Self::Gouraud(s)
            | Self::Phong(s)
            | Self::Whitted(s)
            | Self::Distributed(s)
            | Self::Path(s) => format!("{s} spp"),
            Self::Hierarchical(s) => format!("hierarchical radiosity, {s} spp"),
            Self::Photon(n) => format!("{n} passes"),
            Self::Radiosity(p) => format!("{p} patches"),
            Self::RadiosityTrace(p, s) => format!("{p} patches, {s} spp"),
        }
    }
}

fn tracer(spp: u32) -> Distributed {
    Distributed {
        base: Whitted {
            samples_per_pixel: spp,
            pattern: if spp == 1 {
                Pattern::Grid
            } else {
                Pattern::Jittered
            },
            ..Whitted::default()
        },
        light_samples: 2,
        ..Distributed::default()
    }
}

/// Radiosity + ray tracing with these settings.
fn combined(radiosity: Radiosity, tracer: Distributed, scene: &Scene) -> Result<Image, Failure> {
    Ok(RadiosityTrace {
        radiosity,
        tracer,
        ..RadiosityTrace::default()
    }
    .render(scene)?
    .render
    .film
    .to_image())
}

fn render(run: Run, scene: &Scene) -> Result<Image, Failure> {
    let samples = |spp: u32| (spp > 1).then(|| PixelPattern::new(Pattern::Jittered, spp, 0));
    Ok(match run {
        Run::Gouraud(spp) | Run::Phong(spp) => {
            let shading = if matches!(run, Run::Phong(_)) {
                Shading::Phong
            } else {
                Shading::Gouraud
            };
            Raster {
                shading,
                samples: samples(spp),
                ..Raster::default()
            }
            .render(scene)?
            .image
        }
        Run::Whitted(spp) => {
            let w = Whitted {
                samples_per_pixel: spp,
                pattern: if spp == 1 {
                    Pattern::Grid
                } else {
                    Pattern::Jittered
                },
                ..Whitted::default()
            };
            w.render(scene, &strahl::geometry_of(scene)).film.to_image()
        }
        Run::Distributed(spp) => tracer(spp)
            .render(scene, &strahl::geometry_of(scene))
            .film
            .to_image(),
        Run::Radiosity(patches) => {
            let r = Radiosity {
                meshing: Meshing::PatchCount(patches),
                ..Radiosity::default()
            };
            let solved = strahl::solve_radiosity(scene, &r)?;
            let pipeline = Raster {
                samples: samples(16),
                ..Raster::gouraud()
            };
            display::render(&solved, scene, &pipeline)?.image
        }
        Run::RadiosityTrace(patches, spp) => combined(
            Radiosity {
                meshing: Meshing::PatchCount(patches),
                ..Radiosity::default()
            },
            tracer(spp),
            scene,
        )?,
        // The distributed tracer's defaults: the Sobol' sampler.
        Run::Hierarchical(spp) => combined(
            Radiosity {
                hierarchical: Some(Hierarchical::default()),
                ..Radiosity::default()
            },
            Distributed {
                base: Whitted {
                    samples_per_pixel: spp,
                    ..Distributed::default().base
                },
                ..Distributed::default()
            },
            scene,
        )?,
        Run::Path(spp) => {
            let mut p = PathTracer::default();
            p.base.base.samples_per_pixel = spp;
            p.render(scene, &strahl::geometry_of(scene)).film.to_image()
        }
        Run::Photon(passes) => Sppm::default()
            .with_passes(passes)
            .render(scene, &strahl::geometry_of(scene))
            .render
            .image(),
    })
}

/// The error-versus-time plot, log–log, one polyline per pipeline.
fn svg(rows: &[(Run, f64, f64)]) -> String {
    let (w, h, m) = (720.0, 440.0, 60.0);
    let lt = |t: f64| t.max(1e-3).log10();
    let le = |e: f64| e.max(1e-4).log10();
    let (t0, t1) = (
        rows.iter()
            .map(|r| lt(r.1))
            .fold(f64::INFINITY, f64::min)
            .floor(),
        rows.iter()
            .map(|r| lt(r.1))
            .fold(f64::NEG_INFINITY, f64::max)
            .ceil(),
    );
    let (e0, e1) = (
        rows.iter()
            .map(|r| le(r.2))
            .fold(f64::INFINITY, f64::min)
            .floor(),
        rows.iter()
            .map(|r| le(r.2))
            .fold(f64::NEG_INFINITY, f64::max)
            .ceil(),
    );
    let x = |t: f64| m + (lt(t) - t0) / (t1 - t0).max(1.0) * (w - 2.0 * m - 140.0);
    let y = |e: f64| h - m - (le(e) - e0) / (e1 - e0).max(1.0) * (h - 2.0 * m);
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    );
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"20\" text-anchor=\"middle\">error (MAE / mean) against time, log–log</text>",
        w / 2.0
    );
    for d in (t0 as i32)..=(t1 as i32) {
        let px = x(10f64.powi(d));
        let _ = writeln!(
            s,
            "<line x1=\"{px}\" y1=\"{m}\" x2=\"{px}\" y2=\"{}\" stroke=\"#ddd\"/><text x=\"{px}\" y=\"{}\" text-anchor=\"middle\">1e{d} s</text>",
            h - m,
            h - m + 16.0
        );
    }
    for d in (e0 as i32)..=(e1 as i32) {
        let py = y(10f64.powi(d));
        let _ = writeln!(
            s,
            "<line x1=\"{m}\" y1=\"{py}\" x2=\"{}\" y2=\"{py}\" stroke=\"#ddd\"/><text x=\"{}\" y=\"{}\" text-anchor=\"end\">1e{d}</text>",
            w - m - 140.0,
            m - 6.0,
            py + 4.0
        );
    }
    let colours = [
        "#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e", "#e6ab02", "#a6761d", "#222222",
        "#1f78b4",
    ];
    let mut names: Vec<&str> = rows.iter().map(|r| r.0.pipeline()).collect();
    names.dedup();
    for (k, name) in names.iter().enumerate() {
        let c = colours[k % colours.len()];
        let pts: Vec<String> = rows
            .iter()
            .filter(|r| r.0.pipeline() == *name)
            .map(|r| format!("{:.1},{:.1}", x(r.1), y(r.2)))
            .collect();
        let _ = writeln!(
            s,
            "<polyline points=\"{}\" fill=\"none\" stroke=\"{c}\" stroke-width=\"2\"/>",
            pts.join(" ")
        );
        for p in &pts {
            let (px, py) = p.split_once(',').unwrap_or(("0", "0"));
            let _ = writeln!(
                s,
                "<circle cx=\"{px}\" cy=\"{py}\" r=\"3.5\" fill=\"{c}\"/>"
            );
        }
        let ly = m + 18.0 * k as f64;
        let _ = writeln!(
            s,
            "<rect x=\"{}\" y=\"{}\" width=\"12\" height=\"12\" fill=\"{c}\"/><text x=\"{}\" y=\"{}\">{name}</text>",
            w - m - 120.0,
            ly - 10.0,
            w - m - 102.0,
            ly
        );
    }
    s.push_str("</svg>\n");
    s
}

/// `strahl compare`.
pub(crate) fn run(a: &CompareArgs) -> Result<(), Failure> {
    let (scene, name) = load_scene(a.scene.as_deref())?;
    let reference_file = a
        .reference
        .as_ref()
        .map(strahl::io::image::read_exr)
        .transpose()?;
    let size = reference_file
        .as_ref()
        .map_or(a.size.unwrap_or(128), Image::width);
    let height = reference_file.as_ref().map_or(size, Image::height);
    let scene = scene.with_resolution(size, height)?;
    let (reference, what) = match reference_file {
        Some(r) => (
            r,
            a.reference
                .as_ref()
                .map_or(String::new(), |p| p.display().to_string()),
        ),
        None => {
            let (p, s) = if a.quick { (200, 4) } else { (10_000, 256) };
            eprintln!("rendering the reference: radiosity + ray tracing, {p} patches, {s} spp");
            (
                render(Run::RadiosityTrace(p, s), &scene)?,
                format!("strahl's radiosity + ray tracing, {p} patches, {s} spp"),
            )
        }
    };
    let mask = strahl::area_light_pixels(&scene);
    let runs: Vec<Run> = if a.quick {
        vec![
            Run::Gouraud(1),
            Run::Phong(1),
            Run::Whitted(1),
            Run::Distributed(2),
            Run::Radiosity(100),
            Run::RadiosityTrace(100, 2),
            Run::Path(2),
            Run::Photon(2),
        ]
    } else {
        let mut v = Vec::new();
        for s in [1, 4, 16] {
            v.push(Run::Gouraud(s));
        }
        for s in [1, 4, 16] {
            v.push(Run::Phong(s));
        }
        for s in [1, 4, 16] {
            v.push(Run::Whitted(s));
        }
        for s in [4, 16, 64] {
            v.push(Run::Distributed(s));
        }
        for p in [500, 1000, 2000, 4000, 8000] {
            v.push(Run::Radiosity(p));
        }
        for (p, s) in [(500, 16), (1000, 16), (2000, 64), (4000, 64), (8000, 256)] {
            v.push(Run::RadiosityTrace(p, s));
        }
        for s in [16, 64, 256] {
            v.push(Run::Hierarchical(s));
        }
        for s in [4, 16, 64, 256, 1024] {
            v.push(Run::Path(s));
        }
        for n in [4, 16, 64, 256] {
            v.push(Run::Photon(n));
        }
        v
    };
    let mut rows = Vec::new();
    for run in runs {
        let t = Instant::now();
        let image = render(run, &scene)?;
        let seconds = t.elapsed().as_secs_f64();
        let c = Comparison::new(&image, &reference)?.excluding(&mask)?;
        let (e, rmse) = (c.mae_relative_to_mean(), c.rmse());
        eprintln!(
            "{} ({}): {seconds:.2} s, MAE / mean {e:.4}",
            run.pipeline(),
            run.setting()
        );
        rows.push((run, seconds, e, rmse));
    }
    let mut md = format!(
        "Scene: {name}, {size} × {height}. Reference: {what}. Error: MAE / reference mean over \
         pixels and channels, the area lights' pixels excluded; time: one run's wall time.\n\n\
         | pipeline | setting | time s | MAE / mean | RMSE |\n|---|---|---|---|---|\n"
    );
    let mut csv = String::from("pipeline,setting,seconds,mae_over_mean,rmse\n");
    for (run, t, e, r) in &rows {
        let _ = writeln!(
            md,
            "| {} | {} | {t:.3} | {e:.4} | {r:.4} |",
            run.pipeline(),
            run.setting()
        );
        let _ = writeln!(
            csv,
            "{},{},{t:.5},{e:.6},{r:.6}",
            run.pipeline(),
            run.setting()
        );
    }
    let plot: Vec<(Run, f64, f64)> = rows.iter().map(|r| (r.0, r.1, r.2)).collect();
    create_parent(&a.out.join("compare.md"))?;
    write_text(&a.out.join("compare.md"), &md)?;
    write_text(&a.out.join("compare.csv"), &csv)?;
    write_text(&a.out.join("compare.svg"), &svg(&plot))?;
    println!("{md}");
    eprintln!(
        "wrote {}/compare.md, compare.csv, compare.svg",
        a.out.display()
    );
    Ok(())
}
