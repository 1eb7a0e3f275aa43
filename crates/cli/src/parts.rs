//! `strahl render --part K/N`: the partial film instead of the image; and `strahl merge`.

use std::fmt::Debug;
use std::path::Path;
use std::time::Instant;

use strahl::io::image::{PngOptions, write_exr, write_png};
use strahl::io::part::{Fingerprint, PartialFilm, read_part, read_part_header, write_part};
use strahl::merge::Merger;
use strahl::scene::{Film, Part, Scene, Split};

use crate::args::{MergeArgs, RenderArgs, SplitArg};
use crate::render::{Format, json_str};
use crate::{Failure, create_parent, write_text};

/// The part `--part` and `--split` ask for ([`Part::WHOLE`] without `--part`).
pub(crate) fn part_of(a: &RenderArgs) -> Result<Part, Failure> {
    let Some((k, n)) = a.part else {
        if a.split.is_some() {
            return Err(Failure("--split needs --part K/N".into()));
        }
        return Ok(Part::WHOLE);
    };
    if a.ray_tree.is_some() {
        return Err(Failure(
            "--ray-tree: not with --part (render the ray tree without it)".into(),
        ));
    }
    let split = match a.split.unwrap_or(SplitArg::Samples) {
        SplitArg::Samples => Split::Samples,
        SplitArg::Tiles => Split::Tiles,
    };
    Ok(Part::new(k, n, split)?)
}

/// The fingerprint of a render: strahl's version, the pipeline, the scene as loaded (with the
/// flags that change it applied) and the renderer's settings for the whole render, so that
/// every part of one render shares it and a part of any other render differs.
pub(crate) fn fingerprint(pipeline: &str, scene: &Scene, settings: &impl Debug) -> Fingerprint {
    Fingerprint::of(&(env!("CARGO_PKG_VERSION"), pipeline, scene, settings))
}

/// Writes the partial film of `part` to `--out` and says so.
pub(crate) fn write(
    a: &RenderArgs,
    film: Film,
    part: Part,
    tile_size: u32,
    fingerprint: Fingerprint,
    stats: String,
) -> Result<(), Failure> {
    create_parent(&a.out)?;
    let (w, h) = (film.width(), film.height());
    let samples: u64 = film.pixel_sums().iter().map(|p| u64::from(p.count)).sum();
    write_part(
        &a.out,
        &PartialFilm {
            film,
            part,
            tile_size,
            fingerprint,
            stats,
        },
    )?;
    eprintln!(
        "wrote part {}/{} ({}) of the {w}×{h} render {fingerprint} to {}: {samples} samples",
        part.index(),
        part.count(),
        part.split().name(),
        a.out.display(),
    );
    Ok(())
}

/// The peak resident memory of this process in bytes (Linux's `VmHWM`), if known.
fn peak_memory() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

/// `strahl merge`.
pub(crate) fn merge(a: &MergeArgs) -> Result<(), Failure> {
    let start = Instant::now();
    let format = Format::of(&a.out)?;
    // The headers first, to add the parts in the order of their index; then one part at a
    // time, so that only the sum and one part are in memory.
    let mut order = Vec::with_capacity(a.parts.len());
    for path in &a.parts {
        order.push((read_part_header(path)?.part.index(), path));
    }
    order.sort_by_key(|&(k, _)| k);
    let mut merger = Merger::new();
    let mut read_seconds = 0.0;
    for (_, path) in order {
        let t = Instant::now();
        let part = read_part(path)?;
        read_seconds += t.elapsed().as_secs_f64();
        merger.add(path.clone(), part)?;
    }
    let merged = merger.finish(a.allow_missing)?;
    let image = merged.film.to_image();
    create_parent(&a.out)?;
    match format {
        Format::Png => write_png(
            &a.out,
            &image,
            &PngOptions {
                exposure: a.exposure,
                ..PngOptions::default()
            },
        )?,
        Format::Exr => write_exr(&a.out, &image)?,
    }
    let counts: Vec<u32> = merged.film.pixel_sums().iter().map(|p| p.count).collect();
    let (min, max) = (
        counts.iter().min().copied().unwrap_or(0),
        counts.iter().max().copied().unwrap_or(0),
    );
    let mean = counts.iter().map(|&c| f64::from(c)).sum::<f64>() / counts.len().max(1) as f64;
    let seconds = start.elapsed().as_secs_f64();
    if let Some(path) = &a.stats {
        write_text(
            path,
            &stats_json(&merged, (min, max, mean), read_seconds, seconds),
        )?;
    }
    if !merged.missing.is_empty() {
        eprintln!(
            "warning: merged {} of {} parts ({} missing): each pixel got {min} to {max} samples \
             ({mean:.1} on average)",
            merged.merged.len(),
            merged.count,
            merged.missing.len()
        );
    }
    eprintln!(
        "wrote {} ({}×{}): {} parts of the render {} ({}), {min}–{max} samples per pixel, \
         {seconds:.2} s",
        a.out.display(),
        image.width(),
        image.height(),
        merged.merged.len(),
        merged.fingerprint,
        merged.split.name(),
    );
    Ok(())
}

/// `--stats` of `strahl merge`.
fn stats_json(
    m: &strahl::merge::Merged,
    (min, max, mean): (u32, u32, f64),
    read_seconds: f64,
    seconds: f64,
) -> String {
    let list = |v: &[u32]| {
        let items: Vec<String> = v.iter().map(u32::to_string).collect();
        format!("[{}]", items.join(", "))
    };
    let parts: Vec<String> = m
        .parts
        .iter()
        .map(|(path, stats)| {
            let stats = if stats.trim().is_empty() {
                "null"
            } else {
                stats.trim()
            };
            format!(
                "{{\"file\": {}, \"stats\": {stats}}}",
                json_str(&path_text(path))
            )
        })
        .collect();
    format!(
        "{{\"parts\": {}, \"merged\": {}, \"missing\": {}, \"fingerprint\": \"{}\", \
         \"split\": \"{}\", \"width\": {}, \"height\": {}, \"samples_per_pixel\": {{\"min\": {min}, \
         \"max\": {max}, \"mean\": {mean}}}, \"read_seconds\": {read_seconds}, \
         \"merge_seconds\": {seconds}, \"peak_memory_bytes\": {}, \"part_stats\": [{}]}}\n",
        m.count,
        list(&m.merged),
        list(&m.missing),
        m.fingerprint,
        m.split.name(),
        m.film.width(),
        m.film.height(),
        peak_memory().map_or("null".into(), |b| b.to_string()),
        parts.join(", ")
    )
}

fn path_text(path: &Path) -> String {
    path.display().to_string()
}
