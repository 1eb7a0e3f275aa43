//! `strahl render --pipeline path` end to end: the library's render, its statistics and the
//! flags it does not take.

mod common;

use common::*;

use strahl::trace::{Distributed, PathTracer, Roulette, Whitted};

/// `--pipeline path`: the library's render with the same settings, byte for byte, whatever
/// the thread count; its statistics (paths by length, the roulette, indirect rays, the
/// settings); and the flags it does not take are one-line errors.
#[test]
fn path_exr_is_the_library_render_and_counts_its_paths() {
    let d = dir("path");
    let flags = [
        "--pipeline",
        "path",
        "--spp",
        "3",
        "--seed",
        "4",
        "--rr-depth",
        "1",
        "--rr-threshold",
        "0.5",
        "--fresnel",
        "--stats",
        "s.json",
    ];
    let one = exr_bytes(&d, "one.exr", &[&flags[..], &["--threads", "1"]].concat());
    let two = exr_bytes(&d, "two.exr", &[&flags[..], &["--threads", "2"]].concat());
    assert_eq!(one, two);
    let image = strahl::io::image::read_exr(d.join("two.exr")).unwrap();
    let scene = strahl::scene::presets::cornell_box()
        .with_resolution(16, 16)
        .unwrap();
    let p = PathTracer::default();
    let tracer = PathTracer {
        base: Distributed {
            base: Whitted {
                samples_per_pixel: 3,
                seed: 4,
                fresnel: true,
                ..p.base.base
            },
            ..p.base
        },
        roulette: Roulette {
            depth: 1,
            threshold: 0.5,
            ..Roulette::default()
        },
    };
    let render = tracer.render(&scene, &strahl::geometry_of(&scene));
    assert_eq!(image, render.film.to_image());
    let j = json(&d.join("s.json"));
    assert_eq!(j["pipeline"], "path");
    assert!(j["max_depth"].is_null(), "{j}");
    assert_eq!(j["light_samples"].as_u64(), Some(1));
    assert_eq!(j["roulette"]["depth"].as_u64(), Some(1));
    assert_eq!(j["roulette"]["threshold"].as_f64(), Some(0.5));
    let s = render.stats;
    assert_eq!(j["rays"]["indirect"].as_u64(), Some(s.rays.indirect));
    assert_eq!(j["stops"]["roulette"].as_u64(), Some(s.stops.roulette));
    assert_eq!(j["samples"]["roulette"].as_u64(), Some(s.drawn.roulette));
    assert_eq!(j["paths"]["count"].as_u64(), Some(16 * 16 * 3));
    let lengths: Vec<u64> = j["paths"]["lengths"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect();
    assert_eq!(lengths, s.path_lengths.to_vec());
    assert!(s.rays.indirect > 0 && s.stops.roulette > 0);
    // A cap counts its stops; flags the path tracer does not take are errors.
    ok(
        &d,
        &[
            "render",
            "--pipeline",
            "path",
            "--width",
            "8",
            "--height",
            "8",
            "--max-depth",
            "1",
            "--stats",
            "c.json",
        ],
    );
    let c = json(&d.join("c.json"));
    assert_eq!(c["max_depth"].as_u64(), Some(1));
    assert!(c["stops"]["max_depth"].as_u64().unwrap() > 0);
    for bad in [&["--min-weight", "0.1"][..], &["--adaptive"]] {
        let err = one_line_error(&strahl(
            &d,
            &[&["render", "--pipeline", "path"][..], bad].concat(),
        ));
        assert!(
            err.contains(bad[0]) && err.contains("not --pipeline path"),
            "{err}"
        );
    }
    let err = one_line_error(&strahl(&d, &["render", "--rr-depth", "2"]));
    assert!(err.contains("--rr-depth needs --pipeline path"), "{err}");
}
