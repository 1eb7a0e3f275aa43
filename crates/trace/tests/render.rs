//! The image loop: bit-identical images for any thread count and tile size, cancellation and
//! progress.

mod common;

use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

use common::geometry;
use glam::Vec3;
use strahl_sampling::Pattern;
use strahl_scene::{Film, Scene};
use strahl_trace::{Adaptive, Control, Distributed, Progress, Whitted};

fn cornell(size: u32) -> Scene {
    let scene = strahl_scene::presets::cornell_box();
    let camera = scene.camera().with_resolution(size, size);
    scene.with_camera(camera).unwrap()
}

fn means(film: &Film) -> Vec<[u32; 3]> {
    let mut out = Vec::new();
    for y in 0..film.height() {
        for x in 0..film.width() {
            out.push(film.mean(x, y).to_array().map(f32::to_bits));
        }
    }
    out
}

#[test]
fn same_image_for_any_thread_count_and_tile_size() {
    let scene = cornell(40);
    let geo = geometry(&scene);
    for (pattern, adaptive) in [
        (Pattern::Jittered, None),
        (Pattern::PoissonDisk, None),
        (Pattern::Grid, Some(Adaptive::default())),
    ] {
        let base = Whitted {
            samples_per_pixel: 4,
            pattern,
            adaptive,
            seed: 3,
            ..Whitted::default()
        };
        let pool = |n| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .unwrap()
        };
        let reference = pool(1).install(|| base.render(&scene, &geo));
        let expected = means(&reference.film);
        assert!(reference.film.to_image().mean().max_element() > 0.0);
        for threads in [1, 2] {
            for tile_size in [1, 7, 16, 64] {
                let w = Whitted { tile_size, ..base };
                let r = pool(threads).install(|| w.render(&scene, &geo));
                assert!(
                    means(&r.film) == expected,
                    "{pattern:?} {adaptive:?}: {threads} threads, tiles of {tile_size}"
                );
                // The sums agree too (variance), and so do the ray counts.
                assert_eq!(r.film, reference.film);
                assert_eq!(r.stats.rays, reference.stats.rays);
                assert_eq!(r.stats.stops, reference.stats.stops);
            }
        }
    }
}

/// The distributed tracer too, with every dimension sampled (a thin lens, an open shutter, the
/// area light, two light samples): the Sobol' sampler (the default) and the stratified
/// independent one give bit-identical films on 1 and 2 threads and any tile size.
#[test]
fn distributed_same_image_for_any_thread_count_and_tile_size() {
    let scene = {
        let s = cornell(24);
        let camera = s
            .camera()
            .with_thin_lens(20.0, 900.0)
            .with_shutter(0.0, 1.0);
        s.with_camera(camera).unwrap()
    };
    let geo = geometry(&scene);
    let pool = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
    };
    for pattern in [Pattern::Sobol, Pattern::Jittered] {
        let d = Distributed::default();
        let base = Distributed {
            base: Whitted {
                samples_per_pixel: 8,
                pattern,
                seed: 5,
                ..d.base
            },
            ..d
        };
        let reference = pool(1).install(|| base.render(&scene, &geo));
        assert!(reference.stats.drawn.lens > 0 && reference.stats.drawn.light > 0);
        for threads in [1, 2] {
            for tile_size in [1, 5, 16] {
                let t = Distributed {
                    base: Whitted {
                        tile_size,
                        ..base.base
                    },
                    ..base
                };
                let r = pool(threads).install(|| t.render(&scene, &geo));
                assert!(
                    r.film == reference.film,
                    "{pattern:?}: {threads} threads, tiles of {tile_size}"
                );
                assert_eq!(r.stats.rays, reference.stats.rays);
                assert_eq!(r.stats.drawn, reference.stats.drawn);
            }
        }
    }
}

#[test]
fn cancel_before_the_render_returns_cancelled() {
    let scene = cornell(32);
    let geo = geometry(&scene);
    let cancel = AtomicBool::new(true);
    let control = Control {
        progress: None,
        cancel: Some(&cancel),
    };
    let err = Whitted::default()
        .render_with(&scene, &geo, &control)
        .expect_err("cancelled before it started");
    assert_eq!(err.partial.stats.rays.primary, 0);
    assert_eq!(err.partial.film.to_image().mean(), Vec3::ZERO);
}

#[test]
fn cancel_during_the_render_keeps_the_finished_tiles() {
    let scene = cornell(32);
    let geo = geometry(&scene);
    let cancel = AtomicBool::new(false);
    let stop = |_: Progress| cancel.store(true, Ordering::Relaxed);
    let control = Control {
        progress: Some(&stop),
        cancel: Some(&cancel),
    };
    let w = Whitted {
        tile_size: 8,
        ..Whitted::default()
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let err = pool
        .install(|| w.render_with(&scene, &geo, &control))
        .expect_err("cancelled after the first tile");
    // The first tile finished and set the flag in its progress report; the other of the two
    // threads may have had one tile in flight, which finishes; the other 14 or 15 of the 16
    // tiles (of 64 pixels each) are skipped.
    let done = err.partial.stats.rays.primary;
    assert!(done == 64 || done == 128, "{done} pixels");
}

#[test]
fn progress_reaches_tiles_total() {
    let scene = strahl_scene::presets::cornell_box();
    let scene = scene
        .clone()
        .with_camera(scene.camera().with_resolution(40, 24))
        .unwrap();
    let geo = geometry(&scene);
    let seen = Mutex::new(Vec::new());
    let report = |p: Progress| seen.lock().unwrap().push(p);
    let control = Control {
        progress: Some(&report),
        cancel: None,
    };
    let w = Whitted {
        tile_size: 16,
        ..Whitted::default()
    };
    let render = w
        .render_with(&scene, &geo, &control)
        .expect("not cancelled");
    assert_eq!(render.stats.rays.primary, 40 * 24);
    // ⌈40/16⌉ × ⌈24/16⌉ = 3 × 2 tiles, each reported once, counting 1 to 6.
    let mut seen = seen.into_inner().unwrap();
    assert!(seen.iter().all(|p| p.tiles_total == 6));
    seen.sort_by_key(|p| p.tiles_done);
    let done: Vec<usize> = seen.iter().map(|p| p.tiles_done).collect();
    assert_eq!(done, [1, 2, 3, 4, 5, 6]);
}
