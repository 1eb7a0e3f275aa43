//! End to end: the Whitted and distributed tracers' time on the Cornell box, alone and with a
//! 1M-triangle sphere in it, with strahl's wide layout (the default) and obvhs's compressed
//! layout (the default before it), side by side.

use std::time::Instant;

use strahl::bvh::{Bvh, Layout, Quality};
use strahl::geometry::Intersect;
use strahl::glam::{Affine3A, Vec3};
use strahl::scene::{Mesh, ObjectDesc, Scene};
use strahl::trace::{Distributed, Whitted};

use crate::{Report, median, scenes};

/// The Cornell box, and the box with a sphere of `2 n²` triangles on its floor.
fn scenes(quick: bool) -> Vec<(String, Scene)> {
    let size = if quick { 128 } else { 512 };
    let cornell = strahl::scene::presets::cornell_box()
        .with_resolution(size, size)
        .expect("a valid resolution");
    let n = if quick { 224 } else { 708 };
    let sphere = Mesh::from_triangles(&scenes::sphere(n)).transformed(
        &Affine3A::from_scale_rotation_translation(
            Vec3::splat(120.0),
            Default::default(),
            Vec3::new(278.0, 120.0, 280.0),
        ),
    );
    let tris = sphere.len();
    let with_sphere = cornell
        .to_builder()
        .object(ObjectDesc::mesh("sphere", sphere, "white"))
        .build()
        .expect("a valid scene");
    vec![
        (format!("cornell-box {size}²"), cornell),
        (
            format!("cornell-box + sphere ({tris} tris) {size}²"),
            with_sphere,
        ),
    ]
}

pub(crate) fn render_section(report: &mut Report, quick: bool) {
    let spp = if quick { 1 } else { 16 };
    for (name, scene) in scenes(quick) {
        let (prims, _, _) = scene.primitives();
        let name = format!("{name}, {} primitives", prims.len());
        let layouts = [
            ("strahl Bvh Fast (wide)", Layout::Wide),
            ("strahl Bvh Fast compressed (old)", Layout::Compressed),
        ];
        let trees: Vec<Bvh> = layouts
            .iter()
            .map(|&(_, l)| Bvh::with_layout(&prims, Quality::Fast, l))
            .collect();
        let whitted = Whitted::default();
        let distributed = Distributed {
            base: Whitted {
                samples_per_pixel: spp,
                ..Whitted::default()
            },
            ..Distributed::default()
        };
        for (tracer, render) in [
            (
                "Whitted".to_string(),
                Box::new(|g: &dyn Intersect| drop(whitted.render(&scene, g)))
                    as Box<dyn Fn(&dyn Intersect)>,
            ),
            (
                format!("distributed {spp} spp"),
                Box::new(|g: &dyn Intersect| drop(distributed.render(&scene, g))),
            ),
        ] {
            let mut times = vec![Vec::new(); trees.len()];
            for _ in 0..3 {
                for (k, tree) in trees.iter().enumerate() {
                    let start = Instant::now();
                    render(tree);
                    times[k].push(start.elapsed().as_secs_f64());
                }
            }
            let t: Vec<f64> = times.into_iter().map(median).collect();
            for ((label, _), s) in layouts.iter().zip(&t) {
                report.row(
                    "render",
                    &name,
                    &format!("{tracer}, {label}"),
                    *s,
                    "s",
                    &format!("{:.2}× the compressed layout's time, median of 3", s / t[1]),
                );
            }
        }
    }
}
