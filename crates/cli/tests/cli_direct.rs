//! `strahl render`'s direct-light flags end to end: `--direct`, `--light-selection` and
//! `--emitter-sampling` reach the tracer (the image is the library's with the same settings),
//! the statistics say what was drawn and how, and the flags are errors where they mean
//! nothing.

mod common;

use std::path::Path;

use common::*;
use strahl::sampling::Pattern;
use strahl::trace::{DirectLight, Distributed, EmitterSampling, LightSelection, Strategy, Whitted};

const SMALL: [&str; 7] = [
    "render",
    "--pipeline",
    "distributed",
    "--width",
    "16",
    "--height",
    "16",
];

#[test]
fn the_flags_reach_the_tracer_and_the_statistics() {
    let d = dir("direct-flags");
    let flags = [
        "--spp",
        "2",
        "--seed",
        "5",
        "--direct",
        "brdf",
        "--light-selection",
        "power",
        "--emitter-sampling",
        "solid-angle",
        "--out",
        "a.exr",
        "--stats",
        "s.json",
    ];
    ok(&d, &[&SMALL[..], &flags].concat());
    let j = json(&d.join("s.json"));
    assert_eq!(j["direct"]["strategy"], "brdf", "{j}");
    assert_eq!(j["direct"]["selection"], "power", "{j}");
    assert_eq!(j["direct"]["sampling"], "solidangle", "{j}");
    // BRDF samples only: no light samples, one BRDF sample per eye-ray hit on the walls.
    let drawn = &j["samples"];
    assert_eq!(drawn["light"].as_u64(), Some(0), "{j}");
    assert!(drawn["brdf"].as_u64().unwrap() > 0, "{j}");
    assert_eq!(drawn["dropped"].as_u64(), Some(0), "{j}");

    let scene = strahl::scene::presets::cornell_box();
    let scene = scene
        .clone()
        .with_camera(scene.camera().with_resolution(16, 16))
        .unwrap();
    let tracer = Distributed {
        base: Whitted {
            samples_per_pixel: 2,
            pattern: Pattern::Sobol,
            seed: 5,
            ..Whitted::default()
        },
        direct: DirectLight {
            strategy: Strategy::Brdf,
            selection: LightSelection::Power,
            sampling: EmitterSampling::SolidAngle,
        },
        ..Distributed::default()
    };
    let render = tracer.render(&scene, &strahl::geometry_of(&scene));
    let image = strahl::io::image::read_exr(d.join("a.exr")).unwrap();
    assert_eq!(image, render.film.to_image());
}

#[test]
fn light_methods_are_counted() {
    let d = dir("direct-methods");
    let stats = |extra: &[&str]| {
        ok(&d, &[&SMALL[..], extra, &["--stats", "s.json"]].concat());
        json(&d.join("s.json"))
    };
    let area = stats(&["--emitter-sampling", "area", "--direct", "light"]);
    let m = &area["samples"]["light_methods"];
    assert!(m["area"].as_u64().unwrap() > 0, "{area}");
    assert_eq!(m["spherical_rectangle"].as_u64(), Some(0), "{area}");
    // The default: the box's light is a rectangle, sampled by area with the bilinear warp of
    // the geometry term where it is small (A/h² ≤ 1 sr: most of the box), in solid angle
    // nearer (the walls' tops), and uniformly by area only where a point sees it at grazing
    // angles; diffuse walls under a small light draw no BRDF samples.
    let default = stats(&[]);
    let s = &default["samples"];
    let m = &s["light_methods"];
    let count = |k: &str| m[k].as_u64().unwrap();
    assert!(
        count("bilinear_area") > count("spherical_rectangle"),
        "{default}"
    );
    assert!(count("spherical_rectangle") > 0, "{default}");
    assert!(
        count("spherical_rectangle") + count("bilinear_area") > 10 * count("area"),
        "{default}"
    );
    assert_eq!(s["brdf"].as_u64(), Some(0), "{default}");
    assert_eq!(s["no_light"].as_u64(), Some(0), "{default}");
}

/// The furnace through the command line: the scene file loads, every light sample finds a
/// light (none lights its own wall), and the one-bounce image is 1.5 to 3 %.
#[test]
fn the_furnace_renders_without_fireflies() {
    let d = dir("direct-furnace");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/scenes/furnace/scene.toml");
    let scene = scene.to_str().unwrap();
    let args = [
        "render",
        scene,
        "--pipeline",
        "distributed",
        "--spp",
        "16",
        "--width",
        "16",
        "--height",
        "16",
        "--out",
        "f.exr",
        "--stats",
        "s.json",
    ];
    ok(&d, &args);
    let j = json(&d.join("s.json"));
    assert_eq!(j["samples"]["no_light"].as_u64(), Some(0), "{j}");
    let image = strahl::io::image::read_exr(d.join("f.exr")).unwrap();
    for p in image.pixels() {
        assert!((p.x / 1.5 - 1.0).abs() < 0.03, "{p}");
    }
}

#[test]
fn the_flags_are_errors_where_they_mean_nothing() {
    let d = dir("direct-bad");
    for flag in [
        ["--direct", "mis"],
        ["--light-selection", "tree"],
        ["--emitter-sampling", "area"],
    ] {
        let err = one_line_error(&strahl(
            &d,
            &["render", "--width", "4", "--height", "4", flag[0], flag[1]],
        ));
        assert!(
            err.contains(&format!("{} needs --pipeline distributed", flag[0])),
            "{err}"
        );
        let err = one_line_error(&strahl(
            &d,
            &[
                "render",
                "--pipeline",
                "gouraud",
                "--width",
                "4",
                "--height",
                "4",
                flag[0],
                flag[1],
            ],
        ));
        assert!(err.contains(flag[0]), "{err}");
    }
    for (flag, value) in [
        ("--direct", "both"),
        ("--light-selection", "bvh"),
        ("--emitter-sampling", "cone"),
    ] {
        let o = strahl(&d, &[&SMALL[..], &[flag, value]].concat());
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(
            err.starts_with("strahl: ") && err.lines().count() == 1,
            "{err}"
        );
        assert!(err.contains(value), "{err}");
    }
    assert!(!d.join("out").exists(), "nothing is written for bad flags");
}
