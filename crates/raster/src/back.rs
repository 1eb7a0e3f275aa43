//! The back end: rasterization with the z-buffer, shading and display, by horizontal tiles.
//!
//! The screen is cut into bands of rows. Each [`ScreenTriangle`](crate::front::ScreenTriangle) is binned into the bands its
//! screen bounding box overlaps, and each band rasterizes its triangles in front-end order
//! into its own z-buffer, item buffer and colours. A pixel belongs to one band, so it sees the
//! same fragments in the same order whatever the number of threads or the band height: the
//! image is identical (bit for bit) serial or parallel.
//!
//! *Supersampling* (anti-aliasing): with a [`PixelPattern`] of `n` samples, each pixel is
//! rasterized at its `n` sample positions ([`rasterize_samples`]), each sample with its own
//! z-buffer pass, and the display value is the box-filtered mean `(1/n) Σₖ L(xₖ)`. The depth
//! and item buffers are those of the first sample (with no pattern, the pixel centre).

use glam::{UVec2, Vec2, Vec3};
use strahl_sampling::PixelPattern;
use strahl_scene::Image;

use crate::front::{Batch, Geometry};
use crate::par;
use crate::pipeline::{Render, Stats};
use crate::raster::{
    DepthBuffer, Fragment, ItemBuffer, PixelRect, rasterize_rect, rasterize_samples,
};
use crate::shader::{ShadeInput, Shader};

/// One band's buffers.
struct Band {
    colour: Vec<Vec3>,
    depth: Vec<f32>,
    ids: Vec<u32>,
    stats: Stats,
}

/// The rows `[y0, y1)` each triangle may sample, conservatively (any sample in `[y, y + 1)`).
fn rows(t: &[crate::raster::ScreenVertex; 3], height: u32) -> Option<(u32, u32)> {
    let (lo, hi) = t
        .iter()
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v.position.y), hi.max(v.position.y))
        });
    if !(lo.is_finite() && hi.is_finite()) || hi < 0.0 || lo >= height as f32 {
        return None;
    }
    let y0 = lo.floor().max(0.0) as u32;
    let y1 = (hi.floor() as u32).min(height - 1) + 1;
    Some((y0, y1))
}

/// Rasterizes and shades `geometry` into a `width` × `height` image over `background`, in
/// bands of `band_rows` rows, at the pixel centres or at the samples of `samples`.
///
/// # Panics
/// If `band_rows` is zero.
///
/// # Complexity
/// O(triangles + samples per pixel · (covered area + pixels)).
#[must_use]
#[allow(clippy::too_many_arguments)]
pub fn back_end(
    geometry: &Geometry,
    batches: &[Batch],
    shader: &dyn Shader,
    width: u32,
    height: u32,
    background: Vec3,
    samples: Option<&PixelPattern>,
    band_rows: u32,
) -> Render {
    assert!(band_rows > 0, "back_end: band_rows must be positive");
    let bands = height.div_ceil(band_rows) as usize;
    let mut bins: Vec<Vec<u32>> = vec![Vec::new(); bands];
    for (i, t) in geometry.triangles.iter().enumerate() {
        if let Some((y0, y1)) = rows(&t.vertices, height) {
            for bin in &mut bins[(y0 / band_rows) as usize..=((y1 - 1) / band_rows) as usize] {
                bin.push(i as u32);
            }
        }
    }
    let parts = par::map(bands, |b| {
        let y0 = b as u32 * band_rows;
        let rect = PixelRect {
            x0: 0,
            y0,
            x1: width,
            y1: (y0 + band_rows).min(height),
        };
        // Two instances of the band loop: with the alpha test, and without it (as small as
        // before cut-outs existed).
        if shader.discards() {
            band::<true>(
                geometry, batches, shader, rect, background, samples, &bins[b],
            )
        } else {
            band::<false>(
                geometry, batches, shader, rect, background, samples, &bins[b],
            )
        }
    });
    let mut image = Image::new(width, height);
    let n = width as usize * height as usize;
    let (mut depth, mut ids) = (Vec::with_capacity(n), Vec::with_capacity(n));
    let mut stats = geometry.stats;
    let mut at = 0;
    for part in parts {
        image.pixels_mut()[at..at + part.colour.len()].copy_from_slice(&part.colour);
        at += part.colour.len();
        depth.extend(part.depth);
        ids.extend(part.ids);
        stats.fragments += part.stats.fragments;
        stats.fragments_shaded += part.stats.fragments_shaded;
        stats.depth_failures += part.stats.depth_failures;
    }
    Render {
        image,
        depth: DepthBuffer::from_vec(width, height, depth),
        items: ItemBuffer::from_vec(width, height, ids),
        stats,
    }
}

/// [`Shader::discard`] of fragment `f` of face `face` of `batch` (out of line: the fragment
/// loop of shaders without cut-outs stays as small as before).
#[inline(never)]
fn discarded(shader: &dyn Shader, batch: &Batch, face: u32, f: &Fragment) -> bool {
    shader.discard(&ShadeInput {
        batch,
        face,
        x: f.x,
        y: f.y,
        depth: f.depth,
        attrs: &f.attrs,
        face_constant: Vec3::ZERO,
    })
}

fn band<const CUTOUTS: bool>(
    geometry: &Geometry,
    batches: &[Batch],
    shader: &dyn Shader,
    rect: PixelRect,
    background: Vec3,
    samples: Option<&PixelPattern>,
    bin: &[u32],
) -> Band {
    let w = (rect.x1 - rect.x0) as usize;
    let n = w * (rect.y1 - rect.y0) as usize;
    let k = samples.map_or(1, |p| p.samples_per_pixel() as usize);
    let mut offsets = Vec::new();
    if let Some(pattern) = samples {
        offsets.resize(n * k, Vec2::ZERO);
        for (i, out) in offsets.chunks_exact_mut(k).enumerate() {
            let pixel = UVec2::new(rect.x0 + (i % w) as u32, rect.y0 + (i / w) as u32);
            pattern.fill(pixel, out);
        }
    }
    let index = |x: u32, y: u32| (y - rect.y0) as usize * w + (x - rect.x0) as usize;
    let mut out = Band {
        colour: if k > 1 {
            vec![Vec3::ZERO; n]
        } else {
            Vec::new()
        },
        depth: Vec::new(),
        ids: vec![ItemBuffer::NONE; n],
        stats: Stats::default(),
    };
    let (mut depth, mut colour) = (vec![f32::INFINITY; n], vec![background; n]);
    for s in 0..k {
        if s > 0 {
            depth.fill(f32::INFINITY);
            colour.fill(background);
        }
        for &ti in bin {
            let t = &geometry.triangles[ti as usize];
            let batch = &batches[t.batch as usize];
            let id = batch.primitive(t.face as usize);
            let stats = &mut out.stats;
            let emit = |f: Fragment| {
                let i = index(f.x, f.y);
                // The alpha test, before the depth test: a cut-out point is not there.
                if CUTOUTS && discarded(shader, batch, t.face, &f) {
                    return;
                }
                // The depth test `z < stored` (false for NaN).
                if f.depth < depth[i] {
                    depth[i] = f.depth;
                } else {
                    stats.depth_failures += 1;
                    return;
                }
                stats.fragments_shaded += 1;
                if s == 0 {
                    out.ids[i] = id;
                }
                colour[i] = shader.fragment(&ShadeInput {
                    batch,
                    face: t.face,
                    x: f.x,
                    y: f.y,
                    depth: f.depth,
                    attrs: &f.attrs,
                    face_constant: t.face_constant,
                });
            };
            let count = if samples.is_some() {
                let offset = |x: u32, y: u32| offsets[index(x, y) * k + s];
                rasterize_samples(&t.vertices, rect, offset, emit)
            } else {
                rasterize_rect(&t.vertices, rect, emit)
            };
            out.stats.fragments += count;
        }
        if k == 1 {
            // One sample: the pass is the display, nothing to resolve.
            out.depth = depth;
            out.colour = colour;
            return out;
        }
        if s == 0 {
            out.depth.clone_from(&depth);
        }
        for (sum, c) in out.colour.iter_mut().zip(&colour) {
            *sum += *c;
        }
    }
    let inv = 1.0 / k as f32;
    out.colour.iter_mut().for_each(|c| *c *= inv);
    out
}
