//! `strahl render`: load, render, write the image, the statistics and the ray tree.

use std::io::IsTerminal as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use strahl::glam::Vec3;
use strahl::io::image::{PngOptions, write_exr, write_png};
use strahl::raster::{Pipeline as Raster, Shading, Stats};
use strahl::sampling::PixelPattern;
use strahl::scene::{Environment, Image, Part, Scene};
use strahl::trace::{Control, Progress, RayTree, Render};

use crate::args::{Pipeline, RenderArgs};
use crate::tracer::{Tracer, direct_json, pattern};
use crate::{Failure, create_parent, load_scene, write_text};

/// The image formats `--out` may name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Format {
    Png,
    Exr,
}

impl Format {
    pub(crate) fn of(path: &Path) -> Result<Self, Failure> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("png") => Ok(Self::Png),
            Some("exr") => Ok(Self::Exr),
            _ => Err(Failure(format!(
                "{}: unsupported image format (expected .png or .exr)",
                path.display()
            ))),
        }
    }
}

/// The scene with `--aperture-radius`, `--focus-distance` and `--shutter` applied to its
/// camera; each flag not given keeps the scene camera's value.
pub(crate) fn refocused(scene: Scene, a: &RenderArgs) -> Result<Scene, Failure> {
    if a.aperture_radius.is_none() && a.focus_distance.is_none() && a.shutter.is_none() {
        return Ok(scene);
    }
    let cam = *scene.camera();
    let aperture = a.aperture_radius.unwrap_or(cam.aperture_radius);
    let focus = a.focus_distance.unwrap_or(cam.focus_distance);
    if aperture > 0.0 && focus <= 0.0 {
        return Err(Failure(format!(
            "--aperture-radius {aperture}: needs --focus-distance D > 0 (the scene camera has none)"
        )));
    }
    let mut cam = cam.with_thin_lens(aperture, focus);
    if let Some(sh) = a.shutter {
        cam = cam.with_shutter(sh.open, sh.close);
    }
    scene
        .with_camera(cam)
        .map_err(|e| Failure(format!("the camera flags: {e}")))
}

/// The scene with `--width` and `--height` applied.
pub(crate) fn resized(scene: Scene, a: &RenderArgs) -> Result<Scene, Failure> {
    let scene = match &a.environment {
        Some(spec) => scene
            .to_builder()
            .environment(environment(spec)?)
            .build()
            .map_err(|e| Failure(format!("--environment {spec}: {e}")))?,
        None => scene,
    };
    let cam = *scene.camera();
    if a.width.is_none() && a.height.is_none() {
        return Ok(scene);
    }
    let (w, h) = (
        a.width.unwrap_or(cam.width()),
        a.height.unwrap_or(cam.height()),
    );
    scene
        .with_camera(cam.with_resolution(w, h))
        .map_err(|e| Failure(format!("--width {w} --height {h}: {e}")))
}

/// `--environment`: an image file (EXR, PNG, JPEG), or three comma-separated radiances.
fn environment(spec: &str) -> Result<Environment, Failure> {
    let numbers: Option<Vec<f32>> = spec.split(',').map(|v| v.trim().parse().ok()).collect();
    if let Some([r, g, b]) = numbers.as_deref() {
        return Ok(Environment::uniform(Vec3::new(*r, *g, *b)));
    }
    Ok(strahl::io::load_environment(spec, Vec3::ONE)?)
}

/// The OBJ file next to the ray tree's JSON file.
fn obj_path(json: &Path) -> Result<PathBuf, Failure> {
    let obj = json.with_extension("obj");
    if obj == json {
        return Err(Failure(format!(
            "--ray-tree-out {}: the JSON file must not end in .obj (its OBJ lines go there)",
            json.display()
        )));
    }
    Ok(obj)
}

/// A progress bar over the tiles, drawn only when stderr is a terminal.
fn progress_bar() -> Option<ProgressBar> {
    if !std::io::stderr().is_terminal() {
        return None;
    }
    let style = ProgressStyle::with_template(
        "{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} tiles, {eta} left",
    )
    .unwrap_or_else(|_| ProgressStyle::default_bar());
    Some(ProgressBar::new(0).with_style(style))
}

/// What the render produced.
struct Output {
    render: Render,
    /// Photon mapping's passes.
    passes: Vec<strahl::trace::Pass>,
    tree: Option<RayTree>,
    threads: usize,
}

/// Builds the geometry and renders (and records the ray tree), on the current thread pool.
fn trace(scene: &Scene, tracer: &Tracer, a: &RenderArgs) -> Result<Output, Failure> {
    let bar = progress_bar();
    let furthest = AtomicUsize::new(0);
    let report = |p: Progress| {
        if let Some(bar) = &bar {
            // Tiles finish out of order: show the furthest count reported.
            let done = furthest
                .fetch_max(p.tiles_done, Ordering::Relaxed)
                .max(p.tiles_done);
            bar.set_length(p.tiles_total as u64);
            bar.set_position(done as u64);
        }
    };
    let geometry = strahl::geometry_of(scene);
    let control = Control {
        progress: Some(&report),
        cancel: None,
    };
    let (render, passes) = tracer
        .render_with(scene, &geometry, &control)
        .map_err(|_| Failure("the render was cancelled".into()))?;
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    // Whitted's ray tree, through the lens centre of a thin-lens camera.
    let tree = a
        .ray_tree
        .map(|p| tracer.base().ray_tree(scene, &geometry, p.x, p.y).0);
    Ok(Output {
        render,
        passes,
        tree,
        threads: rayon::current_num_threads(),
    })
}

/// A JSON string.
pub(crate) fn json_str(s: &str) -> String {
    let mut o = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => o.push_str("\\\""),
            '\\' => o.push_str("\\\\"),
            c if u32::from(c) < 0x20 => o.push_str(&format!("\\u{:04x}", u32::from(c))),
            c => o.push(c),
        }
    }
    o.push('"');
    o
}

/// `RenderStats::to_json` with the settings in front, all at the top level.
fn stats_json(out: &Output, scene: &Scene, name: &str, tracer: &Tracer, a: &RenderArgs) -> String {
    let direct = tracer.direct().map_or("null".into(), |d| direct_json(&d));
    let roulette = tracer.roulette().map_or("null".into(), |r| {
        format!(
            "{{\"depth\": {}, \"threshold\": {}, \"cap\": {}}}",
            r.depth, r.threshold, r.cap
        )
    });
    let photon = tracer.photon().map_or("null".into(), |p| {
        let passes: Vec<String> = out
            .passes
            .iter()
            .map(|q| {
                format!(
                    "{{\"emitted\": {}, \"stored\": {}, \"mean_radius\": {}, \"max_radius\": {}, \"seconds\": {}, \"camera_seconds\": {}, \"photon_seconds\": {}, \"gather_seconds\": {}}}",
                    q.emitted,
                    q.stored,
                    q.mean_radius,
                    q.max_radius,
                    q.seconds,
                    q.camera_seconds,
                    q.photon_seconds,
                    q.gather_seconds
                )
            })
            .collect();
        format!(
            "{{\"photons_per_pass\": {}, \"alpha\": {}, \"initial_radius\": {}, \"passes\": [{}]}}",
            p.photons_for(scene),
            p.alpha,
            p.initial_radius(scene),
            passes.join(", ")
        )
    });
    let (tracer, light_samples) = (tracer.base(), tracer.light_samples());
    // No cap (the path tracer's default): null.
    let max_depth = match tracer.max_depth {
        u32::MAX => "null".to_string(),
        d => d.to_string(),
    };
    let cam = scene.camera();
    let adaptive = tracer.adaptive.map_or("null".into(), |ad| {
        format!(
            "{{\"threshold\": {}, \"max_level\": {}}}",
            ad.threshold, ad.max_level
        )
    });
    let head = format!(
        "{{\"pipeline\": \"{}\", \"scene\": {}, \"width\": {}, \"height\": {}, \"spp\": {}, \
         \"pattern\": \"{}\", \"adaptive\": {adaptive}, \"max_depth\": {max_depth}, \"min_weight\": {}, \
         \"fresnel\": {}, \"seed\": {}, \"threads\": {}, \"light_samples\": {}, \
         \"direct\": {direct}, \"roulette\": {roulette}, \"photon\": {photon}, \"aperture_radius\": {}, \"focus_distance\": {}, \"shutter\": [{}, {}], ",
        a.pipeline.name(),
        json_str(name),
        scene.camera().width(),
        scene.camera().height(),
        tracer.samples_per_pixel,
        tracer.pattern.name(),
        tracer.min_weight,
        tracer.fresnel,
        tracer.seed,
        out.threads,
        light_samples.map_or("null".into(), |k| k.to_string()),
        cam.aperture_radius,
        cam.focus_distance,
        cam.shutter[0],
        cam.shutter[1],
    );
    let body = out.render.stats.to_json();
    match body.trim().strip_prefix('{') {
        Some(rest) => format!("{head}{rest}\n"),
        // Not an object: keep it whole under a key of its own.
        None => format!("{head}\"render\": {body}}}\n"),
    }
}

/// Writes `image` to `--out` in `format`, creating its folder.
pub(crate) fn write_image(a: &RenderArgs, format: Format, image: &Image) -> Result<(), Failure> {
    create_parent(&a.out)?;
    match format {
        Format::Png => write_png(
            &a.out,
            image,
            &PngOptions {
                exposure: a.exposure,
                ..PngOptions::default()
            },
        )?,
        Format::Exr => write_exr(&a.out, image)?,
    }
    Ok(())
}

/// The rasterizer's statistics as JSON: the settings, the time, the counts per stage.
fn raster_stats_json(a: &RenderArgs, scene: &Scene, name: &str, s: &Stats, wall: f64) -> String {
    let counts = [
        ("objects_rejected", s.objects_rejected),
        ("objects_accepted", s.objects_accepted),
        ("triangles", s.triangles),
        ("triangles_culled", s.triangles_culled),
        ("triangles_clipped", s.triangles_clipped),
        ("triangles_rejected", s.triangles_rejected),
        ("triangles_created", s.triangles_created),
        ("fragments", s.fragments),
        ("fragments_shaded", s.fragments_shaded),
        ("depth_failures", s.depth_failures),
    ]
    .map(|(k, v)| format!("\"{k}\": {v}"))
    .join(", ");
    format!(
        "{{\"pipeline\": \"{}\", \"scene\": {}, \"width\": {}, \"height\": {}, \
         \"spp\": {}, \"pattern\": \"{}\", \"wall_seconds\": {wall}, {counts}, \"unlit\": {}}}\n",
        a.pipeline.name(),
        json_str(name),
        scene.camera().width(),
        scene.camera().height(),
        a.spp(),
        pattern(a).name(),
        crate::unlit_json(s.unlit),
    )
}

/// `strahl render --pipeline gouraud|phong`: the rasterizer.
fn raster(a: &RenderArgs, start: Instant) -> Result<(), Failure> {
    let format = Format::of(&a.out)?;
    let (scene, name) = load_scene(a.scene.as_deref())?;
    let scene = resized(scene, a)?;
    let (width, height) = (scene.camera().width(), scene.camera().height());
    let shading = if a.pipeline == Pipeline::Phong {
        Shading::Phong
    } else {
        Shading::Gouraud
    };
    let samples = (a.spp() > 1 || a.pattern.is_some())
        .then(|| PixelPattern::new(pattern(a), a.spp(), a.seed));
    let pipeline = Raster {
        shading,
        samples,
        ..Raster::default()
    };
    let t = Instant::now();
    let render = pipeline.render(&scene)?;
    let wall = t.elapsed().as_secs_f64();
    crate::warn_unlit(a.pipeline.name(), render.stats.unlit);
    write_image(a, format, &render.image)?;
    if let Some(path) = &a.stats {
        write_text(
            path,
            &raster_stats_json(a, &scene, &name, &render.stats, wall),
        )?;
    }
    eprintln!(
        "wrote {} ({width}×{height}, {}): render {wall:.2} s, {} triangles, {} fragments \
         shaded, total {:.2} s",
        a.out.display(),
        a.pipeline.name(),
        render.stats.triangles,
        render.stats.fragments_shaded,
        start.elapsed().as_secs_f64(),
    );
    Ok(())
}

/// `strahl render`.
pub(crate) fn run(a: &RenderArgs) -> Result<(), Failure> {
    let start = Instant::now();
    a.check_pipeline().map_err(Failure)?;
    if a.pipeline == Pipeline::Radiosity {
        return crate::radiosity::run(a, start);
    } else if a.pipeline == Pipeline::RadiosityTrace {
        return crate::radiosity::run_trace(a, start);
    }
    if !a.pipeline.is_tracer() {
        return raster(a, start);
    }
    let part = crate::parts::part_of(a)?;
    // A part goes to a partial film, whatever the extension.
    let format = if a.part.is_some() {
        Format::Exr
    } else {
        Format::of(&a.out)?
    };
    let obj = a.ray_tree.map(|_| obj_path(&a.ray_tree_out)).transpose()?;
    let (scene, name) = load_scene(a.scene.as_deref())?;
    let scene = refocused(resized(scene, a)?, a)?;
    let (width, height) = (scene.camera().width(), scene.camera().height());
    if let Some(p) = a.ray_tree {
        if p.x >= width || p.y >= height {
            return Err(Failure(format!(
                "--ray-tree {},{}: outside the {width}×{height} image",
                p.x, p.y
            )));
        }
    }
    let f = scene.features();
    let ignored: Vec<&str> = [
        ("the lens aperture", f.aperture),
        ("motion", f.motion),
        ("gloss", f.gloss),
    ]
    .into_iter()
    .filter_map(|(n, on)| on.then_some(n))
    .collect();
    if a.pipeline == Pipeline::Whitted && !ignored.is_empty() {
        eprintln!(
            "note: the {} pipeline ignores {} (a pinhole camera, ideal mirrors and glass)",
            a.pipeline.name(),
            ignored.join(", ")
        );
    }
    if matches!(
        a.pipeline,
        Pipeline::Distributed | Pipeline::Path | Pipeline::Photon
    ) && a.ray_tree.is_some()
    {
        eprintln!(
            "note: --ray-tree records the Whitted ray tree (pinhole camera, ideal mirrors and \
             glass, one shadow ray per light)"
        );
    }
    let tracer = Tracer::of(a).with_part(part);
    let out = match a.threads {
        None => trace(&scene, &tracer, a)?,
        Some(t) => rayon::ThreadPoolBuilder::new()
            .num_threads(usize::from(t))
            .build()
            .map_err(|e| Failure(format!("--threads {t}: {e}")))?
            .install(|| trace(&scene, &tracer, a))?,
    };

    crate::warn_unlit(a.pipeline.name(), out.render.stats.unlit);
    if a.part.is_some() {
        let whole = tracer.with_part(Part::WHOLE);
        let print = crate::parts::fingerprint(a.pipeline.name(), &scene, &whole);
        let stats = stats_json(&out, &scene, &name, &tracer, a);
        let tile_size = tracer.base().tile_size;
        return crate::parts::write(a, out.render.film, part, tile_size, print, stats);
    }
    let image = out.render.film.to_image();
    write_image(a, format, &image)?;
    if let Some(path) = &a.stats {
        write_text(path, &stats_json(&out, &scene, &name, &tracer, a))?;
    }
    if let (Some(tree), Some(obj)) = (&out.tree, &obj) {
        write_text(&a.ray_tree_out, &tree.to_json())?;
        let far = scene.bounds().extent().length();
        write_text(obj, &tree.to_obj(far))?;
    }

    let s = &out.render.stats;
    let sampling = match tracer.base().adaptive {
        Some(ad) => format!("adaptive to depth {}", ad.max_level),
        None => format!(
            "{} spp {}",
            tracer.base().samples_per_pixel,
            tracer.base().pattern
        ),
    };
    let sampling = match tracer.light_samples() {
        Some(k) => format!(
            "{sampling}, {k} light sample{}",
            if k == 1 { "" } else { "s" }
        ),
        None => sampling,
    };
    eprintln!(
        "wrote {} ({width}×{height}, {}, {sampling}, {} thread{}): render {:.2} s, {} rays \
         ({:.2} M/s), total {:.2} s",
        a.out.display(),
        a.pipeline.name(),
        out.threads,
        if out.threads == 1 { "" } else { "s" },
        s.wall_seconds,
        s.total_rays(),
        s.total_rays() as f64 / s.wall_seconds.max(1e-9) / 1e6,
        start.elapsed().as_secs_f64(),
    );
    if let (Some(obj), Some(p)) = (&obj, a.ray_tree) {
        eprintln!(
            "wrote the ray tree of pixel {},{} to {} and {}",
            p.x,
            p.y,
            a.ray_tree_out.display(),
            obj.display()
        );
    }
    Ok(())
}
