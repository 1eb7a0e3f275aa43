//! Throughput of the rasterization pipeline: a ~1M-triangle mesh in the Cornell box at
//! 1920 × 1080, for each shading preset, on 1 and 2 threads.
//!
//! `cargo bench --bench raster`. Each configuration runs 5 times; the medians of the front end
//! (traversal, accept/reject, lighting, viewing transform, clipping), the back end
//! (rasterization, z-buffer, shading, display) and the whole are reported as input triangles
//! per second, pixels per second and fragments per second. Writes CSV to
//! `target/bench/raster.csv` and prints a Markdown table.

use std::f32::consts::PI;
use std::fmt::Write as _;
use std::time::Instant;

use strahl::glam::Vec3;
use strahl::raster::back::back_end;
use strahl::raster::front::{front_end, traverse};
use strahl::raster::{Pipeline, SceneShader, Shading, View};
use strahl::sampling::{Pattern, PixelPattern};
use strahl::scene::{Light, Mesh, ObjectDesc, Scene, presets};

const RUNS: usize = 5;
const RINGS: u32 = 500;

/// A bumpy sphere of `2 · RINGS · 2 RINGS − 4 RINGS` triangles (998 000 for 500 rings).
fn blob() -> Mesh {
    let (rings, segments) = (RINGS, 2 * RINGS);
    let mut positions = Vec::new();
    for j in 0..=rings {
        let theta = PI * j as f32 / rings as f32;
        for i in 0..=segments {
            let phi = 2.0 * PI * i as f32 / segments as f32;
            let r = 150.0 * (1.0 + 0.08 * (8.0 * theta).sin() * (8.0 * phi).sin());
            let n = Vec3::new(
                theta.sin() * phi.cos(),
                theta.cos(),
                -theta.sin() * phi.sin(),
            );
            positions.push(Vec3::new(278.0, 220.0, 279.5) + r * n);
        }
    }
    let at = |i: u32, j: u32| j * (segments + 1) + i;
    let mut indices = Vec::new();
    for j in 0..rings {
        for i in 0..segments {
            let (a, b, c, d) = (at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j));
            if j > 0 {
                indices.push([a, b, d]);
            }
            if j + 1 < rings {
                indices.push([b, c, d]);
            }
        }
    }
    Mesh::new(positions, indices)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let c = presets::cornell_box();
    let scene: Scene = c
        .to_builder()
        .camera(c.camera().with_resolution(1920, 1080))
        .material("blob", strahl::scene::Material::diffuse(Vec3::splat(0.6)))
        .object(ObjectDesc::mesh("blob", blob(), "blob"))
        .light(Light::point(
            Vec3::new(278.0, 540.0, 279.5),
            Vec3::splat(2.0e5),
        ))
        .build()
        .expect("valid scene");
    let view = View::for_bounds(scene.camera(), scene.bounds());
    let pixels = 1920.0 * 1080.0;
    let triangles: usize = scene.objects().iter().map(|o| o.primitive_count()).sum();
    let baked: Vec<Vec<Vec3>> = traverse(&scene, 24)
        .iter()
        .map(|b| b.mesh.normals.iter().map(|n| n.abs()).collect())
        .collect();
    let presets = [
        (
            "flat",
            Pipeline {
                shading: Shading::Flat,
                ..Pipeline::default()
            },
        ),
        ("gouraud", Pipeline::gouraud()),
        ("phong", Pipeline::phong()),
        ("baked", Pipeline::baked(baked)),
        (
            "phong 4× jittered",
            Pipeline {
                samples: Some(PixelPattern::new(Pattern::Jittered, 4, 1)),
                ..Pipeline::phong()
            },
        ),
    ];
    let mut md = String::from(
        "| preset | threads | front ms | back ms | total ms | Mtriangles/s | Mpixels/s | Mfragments/s |\n|---|---|---|---|---|---|---|---|\n",
    );
    let mut csv = String::from(
        "preset,threads,front_s,back_s,total_s,triangles_per_s,pixels_per_s,fragments_per_s\n",
    );
    eprintln!("{triangles} triangles at 1920×1080");
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool");
        for (name, p) in &presets {
            let (mut front, mut back, mut total) = (Vec::new(), Vec::new(), Vec::new());
            let mut fragments = 0;
            pool.install(|| {
                for _ in 0..RUNS {
                    let lights = scene.point_sources();
                    let shader = SceneShader {
                        scene: &scene,
                        lights: &lights,
                        shading: &p.shading,
                        eye: view.eye,
                    };
                    let t0 = Instant::now();
                    let batches = traverse(&scene, p.sphere_rings);
                    let geometry = front_end(&view, &batches, &shader, p.cull_back_faces);
                    let t1 = Instant::now();
                    let render = back_end(
                        &geometry,
                        &batches,
                        &shader,
                        1920,
                        1080,
                        scene.background(),
                        p.samples.as_ref(),
                        p.tile_rows,
                    );
                    let t2 = Instant::now();
                    fragments = render.stats.fragments;
                    front.push((t1 - t0).as_secs_f64());
                    back.push((t2 - t1).as_secs_f64());
                    total.push((t2 - t0).as_secs_f64());
                }
            });
            let (f, b, t) = (median(front), median(back), median(total));
            let (tps, pps, fps) = (triangles as f64 / t, pixels / t, fragments as f64 / b);
            writeln!(
                md,
                "| {name} | {threads} | {:.0} | {:.0} | {:.0} | {:.2} | {:.1} | {:.1} |",
                1e3 * f,
                1e3 * b,
                1e3 * t,
                tps / 1e6,
                pps / 1e6,
                fps / 1e6
            )
            .expect("string");
            writeln!(
                csv,
                "{name},{threads},{f:.5},{b:.5},{t:.5},{tps:.0},{pps:.0},{fps:.0}"
            )
            .expect("string");
            eprintln!("{name} {threads} thread(s): {:.0} ms", 1e3 * t);
        }
    }
    std::fs::create_dir_all("target/bench").expect("target/bench");
    std::fs::write("target/bench/raster.csv", csv).expect("write csv");
    println!("{md}");
}
