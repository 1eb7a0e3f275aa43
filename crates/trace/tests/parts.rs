//! Renders split into parts: for Whitted (fixed and adaptive supersampling), the
//! distributed tracer and the path tracer, the films of N parts (N = 1, 2, 3, 7, 16; split by samples and by
//! tiles) added in reverse order equal the film of the whole render bit for bit, and each
//! part renders only its share.

mod common;

use common::geometry;
use strahl_sampling::Pattern;
use strahl_scene::{Film, Part, Scene, Split};
use strahl_trace::{Adaptive, Distributed, PathTracer, Whitted};

fn cornell(size: u32) -> Scene {
    let scene = strahl_scene::presets::cornell_box();
    let camera = scene.camera().with_resolution(size, size);
    scene.with_camera(camera).unwrap()
}

/// Adds the parts' films, last part first.
fn merged(parts: Vec<Film>) -> Film {
    let mut parts = parts.into_iter().rev();
    let mut film = parts.next().unwrap();
    for p in parts {
        film.add(&p);
    }
    film
}

#[test]
fn parts_add_up_to_the_whole_render_bit_for_bit() {
    let scene = cornell(24);
    let geo = geometry(&scene);
    let whitted = |pattern, adaptive| Whitted {
        samples_per_pixel: 6,
        pattern,
        adaptive,
        seed: 5,
        tile_size: 8,
        ..Whitted::default()
    };
    let distributed = Distributed {
        base: Whitted {
            samples_per_pixel: 8,
            tile_size: 8,
            seed: 2,
            ..Distributed::default().base
        },
        ..Distributed::default()
    };
    let path = PathTracer {
        base: distributed,
        ..PathTracer::default()
    };
    type Renderer<'a> = Box<dyn Fn(Part) -> Film + 'a>;
    let renderers: Vec<(&str, Renderer<'_>)> = vec![
        (
            "whitted jittered",
            Box::new(|part| {
                let w = Whitted {
                    part,
                    ..whitted(Pattern::Jittered, None)
                };
                w.render(&scene, &geo).film
            }),
        ),
        (
            "whitted adaptive",
            Box::new(|part| {
                let w = Whitted {
                    part,
                    ..whitted(Pattern::Grid, Some(Adaptive::default()))
                };
                w.render(&scene, &geo).film
            }),
        ),
        (
            "distributed",
            Box::new(|part| {
                let mut d = distributed;
                d.base.part = part;
                d.render(&scene, &geo).film
            }),
        ),
        (
            "path",
            Box::new(|part| {
                let mut p = path;
                p.base.base.part = part;
                p.render(&scene, &geo).film
            }),
        ),
    ];
    for (name, render) in &renderers {
        let whole = render(Part::WHOLE);
        assert!(whole.to_image().mean().max_element() > 0.0, "{name}");
        for split in [Split::Samples, Split::Tiles] {
            for n in [1u32, 2, 3, 7, 16] {
                let parts: Vec<Film> = (0..n)
                    .map(|k| render(Part::new(k, n, split).unwrap()))
                    .collect();
                // Every part does some of the work (16 parts of 6 or 8 samples: some none).
                let counts: Vec<u64> = parts
                    .iter()
                    .map(|f| f.pixel_sums().iter().map(|p| u64::from(p.count)).sum())
                    .collect();
                let total: u64 = whole.pixel_sums().iter().map(|p| u64::from(p.count)).sum();
                assert_eq!(counts.iter().sum::<u64>(), total, "{name} {split:?} {n}");
                if n > 1 && split == Split::Tiles {
                    assert!(counts.iter().all(|&c| c < total), "{name} {split:?} {n}");
                }
                let film = merged(parts);
                assert!(
                    film.pixel_sums() == whole.pixel_sums(),
                    "{name}: {n} parts split by {split:?} differ from the whole render"
                );
            }
        }
    }
}
