//! The cost of textures: the Cornell box with a bilinear texture on every wall (and block)
//! against the plain box, interleaved, and the plain box's time is the "as fast as before"
//! figure to compare across builds.

use std::time::Instant;

use strahl::glam::Vec2;
use strahl::scene::{Filter, Mesh, Scene, Shape, Texture};
use strahl::trace::Distributed;

use crate::{median, with_size};

const TEX: u32 = 256;

/// Texture coordinates for a planar mesh from its first face's edges: `u` along `v₁ − v₀`,
/// `v` along the rest of `v₂ − v₀`, one period per `period` scene units, or (`None`) one
/// period across the mesh's extent.
fn planar_uvs(m: &Mesh, period: Option<f32>) -> Vec<Vec2> {
    let t = m.triangle(0);
    let e0 = (t.v1 - t.v0).normalize();
    let e1 = (t.v2 - t.v0).reject_from(e0).normalize();
    let local: Vec<Vec2> = m
        .positions
        .iter()
        .map(|p| Vec2::new((*p - t.v0).dot(e0), (*p - t.v0).dot(e1)))
        .collect();
    let (lo, hi) = local
        .iter()
        .fold((Vec2::MAX, Vec2::MIN), |(a, b), q| (a.min(*q), b.max(*q)));
    local
        .iter()
        .map(|q| match period {
            Some(p) => *q / p,
            None => (*q - lo) / (hi - lo).max(Vec2::splat(1e-6)),
        })
        .collect()
}

/// A `TEX × TEX` sRGB 8-bit texture (as image files give) of smooth values, 0.5 to 1 in the
/// first channel.
fn texture(seed: u32) -> Texture {
    let bytes: Vec<u8> = (0..TEX * TEX)
        .flat_map(|k| {
            let (x, y) = ((k % TEX) as f32, (k / TEX) as f32);
            let s = seed as f32;
            let v = 0.75 + 0.25 * ((x * 0.07 + s).sin() * (y * 0.05 - s).cos());
            [v, 0.5 + 0.5 * v * v, 1.5 - v, 1.0].map(|c| (c * 255.0).round() as u8)
        })
        .collect();
    Texture::from_srgb8(TEX, TEX, &bytes)
        .expect("a valid texture")
        .with_filter(Filter::Bilinear)
}

/// The box with uvs on every mesh (see [`planar_uvs`]) and a texture multiplying every diffuse
/// material.
fn textured(scene: &Scene, period: Option<f32>) -> Scene {
    let mut b = scene.to_builder();
    let ids: Vec<_> = (0..scene.materials().len() as u32)
        .map(|i| b.add_texture(format!("t{i}"), texture(i)))
        .collect();
    let mut b = b.retain_objects(|_| false);
    for (i, (name, m)) in scene.materials().iter().enumerate() {
        let m = if m.diffuse.max_element() > 0.0 {
            m.with_diffuse_map(ids[i])
        } else {
            *m
        };
        b = b.material(format!("{name} textured"), m);
    }
    for o in scene.objects() {
        let Shape::Mesh(m) = &o.shape else { continue };
        let mesh = m.clone().with_uvs(planar_uvs(m, period));
        let material = format!("{} textured", scene.materials()[o.material].0);
        b = b.object(strahl::scene::ObjectDesc::mesh(
            o.name.clone(),
            mesh,
            material,
        ));
    }
    b.build().expect("a valid scene")
}

pub(crate) fn run() {
    let plain = with_size(&strahl::scene::presets::cornell_box(), 256);
    // Each wall textured once (about a texel per pixel), and 5.5 times (minified 5×: bilinear
    // lookups then jump 5 texels from pixel to pixel, the harder case for the caches).
    let scenes = [
        ("plain", plain.clone()),
        (
            "a bilinear 256² sRGB8 texture across every wall and block",
            textured(&plain, None),
        ),
        (
            "the same, repeated every 100 units (5.5 times across a wall)",
            textured(&plain, Some(100.0)),
        ),
    ];
    let geometry: Vec<_> = scenes.iter().map(|(_, s)| strahl::geometry_of(s)).collect();
    let d = crate::at(Distributed::default(), 16, 0);
    for ((_, s), g) in scenes.iter().zip(&geometry) {
        std::hint::black_box(d.render(s, g));
    }
    let mut times = vec![Vec::new(); scenes.len()];
    for _ in 0..11 {
        for (((_, s), g), t) in scenes.iter().zip(&geometry).zip(&mut times) {
            let start = Instant::now();
            std::hint::black_box(d.render(s, g));
            t.push(start.elapsed().as_secs_f64());
        }
    }
    let t: Vec<f64> = times.into_iter().map(median).collect();
    let mut table = String::new();
    for ((name, _), secs) in scenes.iter().zip(&t) {
        table += &format!("| {name} | {secs:.3} | {:.3} |\n", secs / t[0]);
    }
    println!(
        "## Textures\n\nCornell box, 256×256, the default distributed settings at 16 spp, \
         {} rayon threads, medians of 11 interleaved runs:\n\n\
         | scene | seconds | ratio |\n| --- | ---: | ---: |\n{table}",
        rayon::current_num_threads(),
    );
}
