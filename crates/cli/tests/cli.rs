//! The `strahl` binary end to end: images, statistics, ray trees, errors and determinism.

mod common;

use std::path::Path;

use common::*;

use serde_json::Value;
use strahl::sampling::Pattern;
use strahl::trace::{Distributed, Whitted};

#[test]
fn renders_the_default_scene_to_a_png() {
    let d = dir("png");
    let o = ok(&d, &["render", "--width", "16", "--height", "16"]);
    let png = std::fs::read(d.join("out/render.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    // The IHDR chunk comes first: width and height, big-endian.
    assert_eq!(&png[12..16], b"IHDR");
    assert_eq!(u32::from_be_bytes(png[16..20].try_into().unwrap()), 16);
    assert_eq!(u32::from_be_bytes(png[20..24].try_into().unwrap()), 16);
    let err = stderr(&o);
    assert!(err.starts_with("wrote out/render.png (16×16"), "{err}");
}

#[test]
fn stats_count_one_primary_ray_per_sample() {
    let d = dir("stats");
    for spp in [1u64, 4] {
        let s = spp.to_string();
        let args = ["render", "--width", "16", "--height", "16", "--spp", &s];
        ok(&d, &[&args[..], &["--stats", "s.json"]].concat());
        let j = json(&d.join("s.json"));
        assert!(j["wall_seconds"].as_f64().unwrap() >= 0.0);
        let rays = &j["rays"];
        assert_eq!(rays["primary"].as_u64(), Some(256 * spp));
        assert_eq!(j["pixel_samples"].as_u64(), Some(256 * spp));
        // The box has one light and neither mirrors nor glass: at most one shadow ray per
        // eye ray, no secondary rays, so no depth or weight stops.
        let shadow = rays["shadow"].as_u64().unwrap();
        assert!(shadow > 0 && shadow <= 256 * spp);
        assert_eq!(rays["reflection"].as_u64(), Some(0));
        assert_eq!(rays["refraction"].as_u64(), Some(0));
        let stops = &j["stops"];
        assert!(stops["no_hit"].as_u64().is_some());
        assert_eq!(stops["max_depth"].as_u64(), Some(0));
        assert_eq!(stops["min_weight"].as_u64(), Some(0));
        assert_eq!(j["pipeline"], "whitted");
        assert_eq!(
            (j["width"].as_u64(), j["height"].as_u64()),
            (Some(16), Some(16))
        );
        assert_eq!(j["spp"].as_u64(), Some(spp));
        assert_eq!(j["pattern"], if spp == 1 { "grid" } else { "jitter" });
    }
}

#[test]
fn writes_the_ray_tree_as_json_and_obj() {
    let d = dir("tree");
    ok(
        &d,
        &[
            "render",
            "--width",
            "16",
            "--height",
            "16",
            "--ray-tree",
            "8,8",
        ],
    );
    let j = json(&d.join("out/ray-tree.json"));
    let nodes = j["nodes"].as_array().unwrap();
    assert!(!nodes.is_empty());
    assert_eq!(nodes[0]["kind"], "primary");
    assert!(nodes[0]["parent"].is_null());
    // The centre of the box's image sees a surface, lit by the one light.
    assert_eq!(nodes[0]["stop"], "hit");
    assert!(nodes.iter().any(|n| n["kind"] == "shadow"));
    let obj = std::fs::read_to_string(d.join("out/ray-tree.obj")).unwrap();
    assert!(obj.contains("o primary\n"));
    assert_eq!(obj.matches("\nl ").count(), nodes.len());
}

#[test]
fn bad_scenes_are_one_line_errors_naming_the_file() {
    let d = dir("bad-scene");
    let err = one_line_error(&strahl(&d, &["render", "missing.toml"]));
    assert!(err.contains("missing.toml"), "{err}");
    std::fs::write(d.join("broken.toml"), "[camera\nposition = [0, 0").unwrap();
    let err = one_line_error(&strahl(&d, &["render", "broken.toml"]));
    assert!(err.contains("broken.toml"), "{err}");
    std::fs::write(d.join("scene.ply"), "ply\n").unwrap();
    let err = one_line_error(&strahl(&d, &["info", "scene.ply"]));
    assert!(err.contains("scene.ply"), "{err}");
    assert!(
        !d.join("out").exists(),
        "nothing is written for a bad scene"
    );
}

#[test]
fn bad_arguments_fail_without_a_panic() {
    let d = dir("bad-args");
    for args in [
        &["render", "--pattern", "zigzag"][..],
        &["render", "--spp", "0"],
        &["render", "--width", "0"],
        &["render", "--height", "-3"],
        &["render", "--min-weight", "nan"],
        &["render", "--max-depth", "100000"],
        &["render", "--threads", "0"],
        &["render", "--ray-tree", "8"],
        &["render", "--adaptive-depth", "2"],
        &["render", "--pipeline", "photon-mapping"],
        &["render", "--frobnicate"],
    ] {
        let o = strahl(&d, args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"), "{args:?}: {}", stderr(&o));
        assert_eq!(stderr(&o).lines().count(), 1, "{args:?}: {}", stderr(&o));
    }
    // Errors found after parsing: exit status 1 and one line.
    let small = ["render", "--width", "4", "--height", "4"];
    for (extra, needle) in [
        (&["--out", "image.bmp"][..], "image.bmp"),
        (&["--ray-tree", "4,0"], "--ray-tree 4,0"),
        (&["--ray-tree", "0,0", "--ray-tree-out", "t.obj"], "t.obj"),
    ] {
        let err = one_line_error(&strahl(&d, &[&small[..], extra].concat()));
        assert!(err.contains(needle), "{err}");
    }
    let err = one_line_error(&strahl(&d, &["render", "--width", "100000"]));
    assert!(err.contains("--width 100000"), "{err}");
}

#[test]
fn exr_output_is_the_library_render() {
    let d = dir("exr");
    let args = ["--spp", "4", "--seed", "7", "--max-depth", "2", "--fresnel"];
    let bytes = exr_bytes(&d, "a.exr", &args);
    assert_eq!(
        &bytes[..4],
        &[0x76, 0x2f, 0x31, 0x01],
        "the OpenEXR magic number"
    );
    let image = strahl::io::image::read_exr(d.join("a.exr")).unwrap();
    // The same render in process: EXR holds f32 exactly.
    let scene = strahl::scene::presets::cornell_box();
    let scene = scene
        .clone()
        .with_camera(scene.camera().with_resolution(16, 16))
        .unwrap();
    let tracer = Whitted {
        samples_per_pixel: 4,
        pattern: Pattern::Jittered,
        seed: 7,
        max_depth: 2,
        fresnel: true,
        ..Whitted::default()
    };
    let expected = tracer
        .render(&scene, &strahl::geometry_of(&scene))
        .film
        .to_image();
    assert_eq!(image, expected);
}

#[test]
fn images_do_not_depend_on_the_thread_count() {
    let d = dir("threads");
    for extra in [&["--spp", "2", "--pattern", "random"][..], &["--adaptive"]] {
        let one = exr_bytes(&d, "one.exr", &[extra, &["--threads", "1"]].concat());
        let two = exr_bytes(&d, "two.exr", &[extra, &["--threads", "2"]].concat());
        assert_eq!(one, two, "{extra:?}");
    }
}

/// The stats JSON of the box at 16 × 16 with the distributed tracer and `extra` arguments.
fn distributed_stats(d: &Path, extra: &[&str]) -> Value {
    let args = [
        "render",
        "--pipeline",
        "distributed",
        "--width",
        "16",
        "--height",
        "16",
        "--stats",
        "s.json",
    ];
    let o = ok(d, &[&args[..], extra].concat());
    assert!(!stderr(&o).contains("note:"), "{}", stderr(&o));
    json(&d.join("s.json"))
}

/// The stats' `shutter` [open, close].
fn shutter(j: &Value) -> [f64; 2] {
    let s = j["shutter"].as_array().unwrap();
    [s[0].as_f64().unwrap(), s[1].as_f64().unwrap()]
}

#[test]
fn distributed_stats_count_the_samples_the_scene_needs() {
    let d = dir("distributed-stats");
    // The box: one area light, no aperture, no motion, no gloss.
    let j = distributed_stats(&d, &[]);
    let drawn = &j["samples"];
    assert!(drawn["light"].as_u64().unwrap() > 0, "{j}");
    for kind in ["lens", "time", "gloss"] {
        assert_eq!(drawn[kind].as_u64(), Some(0), "{kind}: {j}");
    }
    assert_eq!(j["pipeline"], "distributed");
    // The default: two light samples, Sobol' points.
    assert_eq!(j["light_samples"].as_u64(), Some(2));
    assert_eq!(j["pattern"], "sobol", "{j}");
    assert_eq!(j["aperture_radius"].as_f64(), Some(0.0));
    assert_eq!(shutter(&j), [0.0, 0.0]);
    // K = 2 light points per shading point (one per eye ray at most: no mirrors, one light);
    // a shadow ray for each that faces the light, so never more shadow rays than points.
    let (light, shadow, eye) = (
        drawn["light"].as_u64().unwrap(),
        j["rays"]["shadow"].as_u64().unwrap(),
        j["pixel_samples"].as_u64().unwrap(),
    );
    assert!(light <= 2 * eye && light % 2 == 0 && shadow <= light, "{j}");
    // A lens: one lens point per pixel sample.
    for spp in [1u64, 3] {
        let s = spp.to_string();
        let j = distributed_stats(
            &d,
            &[
                "--aperture-radius",
                "20",
                "--focus-distance",
                "1000",
                "--spp",
                &s,
                "--light-samples",
                "4",
            ],
        );
        assert_eq!(j["samples"]["lens"].as_u64(), Some(256 * spp), "{j}");
        assert_eq!(j["pixel_samples"].as_u64(), Some(256 * spp), "{j}");
        assert_eq!(j["samples"]["time"].as_u64(), Some(0), "{j}");
        assert_eq!(j["aperture_radius"].as_f64(), Some(20.0));
        assert_eq!(j["focus_distance"].as_f64(), Some(1000.0));
        assert_eq!(j["light_samples"].as_u64(), Some(4));
    }
    // A shutter without motion draws no time samples.
    let j = distributed_stats(&d, &["--shutter", "0,1"]);
    assert_eq!(j["samples"]["time"].as_u64(), Some(0), "{j}");
    assert_eq!(shutter(&j), [0.0, 1.0]);
}

#[test]
fn bad_distributed_arguments_are_one_line_errors() {
    let d = dir("distributed-bad");
    let dist = [
        "render",
        "--pipeline",
        "distributed",
        "--width",
        "4",
        "--height",
        "4",
    ];
    // Rejected while parsing (clap's usage errors, status 2).
    for extra in [
        &["--light-samples", "0"][..],
        &["--light-samples", "-1"],
        &["--shutter", "1,0"],
        &["--shutter", "x"],
        &["--shutter", "0,nan"],
        &["--aperture-radius", "-1"],
        &["--focus-distance", "0"],
    ] {
        let o = strahl(&d, &[&dist[..], extra].concat());
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {err}");
        assert!(!err.contains("panicked"), "{extra:?}: {err}");
        assert!(err.starts_with("strahl: "), "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(extra[0]) || err.contains(extra[1]), "{err}");
    }
    // Found after parsing: status 1, one line.
    let err = one_line_error(&strahl(
        &d,
        &[&dist[..], &["--aperture-radius", "5"]].concat(),
    ));
    assert!(err.contains("--focus-distance"), "{err}");
    let err = one_line_error(&strahl(
        &d,
        &["render", "--light-samples", "2", "--shutter", "0,1"],
    ));
    assert!(
        err.contains("--light-samples, --shutter need --pipeline distributed"),
        "{err}"
    );
    assert!(!d.join("out").exists(), "nothing is written for bad flags");
}

/// The CLI's distributed render equals the library's with the same camera and settings.
#[test]
fn distributed_exr_is_the_library_render() {
    let d = dir("distributed-exr");
    let flags = [
        "--pipeline",
        "distributed",
        "--spp",
        "2",
        "--seed",
        "3",
        "--light-samples",
        "4",
        "--aperture-radius",
        "20",
        "--focus-distance",
        "1000",
        "--shutter",
        "0,1",
    ];
    exr_bytes(&d, "a.exr", &flags);
    let image = strahl::io::image::read_exr(d.join("a.exr")).unwrap();
    let scene = strahl::scene::presets::cornell_box();
    let camera = scene
        .camera()
        .with_resolution(16, 16)
        .with_thin_lens(20.0, 1000.0)
        .with_shutter(0.0, 1.0);
    let scene = scene.clone().with_camera(camera).unwrap();
    let tracer = Distributed {
        base: Whitted {
            samples_per_pixel: 2,
            pattern: Pattern::Sobol,
            seed: 3,
            ..Whitted::default()
        },
        light_samples: 4,
        stratified: true,
        ..Distributed::default()
    };
    let render = tracer.render(&scene, &strahl::geometry_of(&scene));
    assert_eq!(image, render.film.to_image());
    // And it is not the Whitted render: the lens and the light were sampled.
    assert!(render.stats.drawn.lens > 0 && render.stats.drawn.light > 0);
}

#[test]
fn distributed_images_do_not_depend_on_the_thread_count() {
    let d = dir("distributed-threads");
    let extra = [
        "--pipeline",
        "distributed",
        "--spp",
        "3",
        "--light-samples",
        "2",
        "--aperture-radius",
        "20",
        "--focus-distance",
        "900",
    ];
    let one = exr_bytes(&d, "one.exr", &[&extra[..], &["--threads", "1"]].concat());
    let two = exr_bytes(&d, "two.exr", &[&extra[..], &["--threads", "2"]].concat());
    assert_eq!(one, two);
}

#[test]
fn the_distributed_ray_tree_starts_at_the_lens_centre() {
    let d = dir("distributed-tree");
    let o = ok(
        &d,
        &[
            "render",
            "--pipeline",
            "distributed",
            "--width",
            "16",
            "--height",
            "16",
            "--aperture-radius",
            "20",
            "--focus-distance",
            "1000",
            "--ray-tree",
            "8,8",
        ],
    );
    assert!(stderr(&o).contains("note: --ray-tree records the Whitted ray tree"));
    let j = json(&d.join("out/ray-tree.json"));
    let origin: Vec<f64> = j["nodes"][0]["origin"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_f64().unwrap())
        .collect();
    // The box's camera position.
    assert_eq!(origin, [278.0, 273.0, -800.0], "{j}");
}

#[test]
fn info_describes_the_default_scene() {
    let d = dir("info");
    let o = ok(&d, &["info"]);
    let out = String::from_utf8(o.stdout).unwrap();
    assert!(out.contains("objects: 8, primitives: 38"), "{out}");
    assert!(out.contains("lights: 0 point, 1 area (light)"), "{out}");
}

#[test]
fn raster_pipelines_write_a_png_and_stats() {
    let d = dir("raster");
    for name in ["gouraud", "phong"] {
        let png = format!("{name}.png");
        let stats = format!("{name}.json");
        let args = [
            "render",
            "--pipeline",
            name,
            "--width",
            "16",
            "--height",
            "16",
            "--out",
            &png,
            "--stats",
            &stats,
        ];
        let o = ok(&d, &args);
        let bytes = std::fs::read(d.join(&png)).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        assert_eq!(u32::from_be_bytes(bytes[16..20].try_into().unwrap()), 16);
        assert_eq!(u32::from_be_bytes(bytes[20..24].try_into().unwrap()), 16);
        let err = stderr(&o);
        assert!(
            err.starts_with(&format!("wrote {png} (16×16, {name}")),
            "{err}"
        );
        let j = json(&d.join(&stats));
        assert_eq!(j["pipeline"], name);
        assert_eq!(j["width"].as_u64(), Some(16));
        assert_eq!(j["height"].as_u64(), Some(16));
        assert!(j["wall_seconds"].as_f64().unwrap() >= 0.0);
        assert!(j["triangles"].as_u64().unwrap() > 0);
        let shaded = j["fragments_shaded"].as_u64().unwrap();
        assert!(shaded > 0 && shaded <= j["fragments"].as_u64().unwrap());
        for key in [
            "objects_rejected",
            "objects_accepted",
            "triangles_culled",
            "triangles_clipped",
            "triangles_rejected",
            "triangles_created",
            "depth_failures",
        ] {
            assert!(j[key].as_u64().is_some(), "{key}: {j}");
        }
    }
}

/// `--spp` and `--pattern` supersample the raster: 4 samples per pixel shade about 4 times the
/// fragments of 1 (each sample is a fragment).
#[test]
fn raster_supersampling_from_the_command_line() {
    let d = dir("raster-spp");
    let run = |spp: &str, stats: &str| {
        let args = [
            "render",
            "--pipeline",
            "phong",
            "--width",
            "32",
            "--height",
            "32",
            "--spp",
            spp,
            "--pattern",
            "grid",
            "--out",
            "ss.png",
            "--stats",
            stats,
        ];
        ok(&d, &args);
        json(&d.join(stats))
    };
    let (one, four) = (run("1", "one.json"), run("4", "four.json"));
    assert_eq!(four["spp"].as_u64(), Some(4));
    assert_eq!(four["pattern"], "grid");
    let (f1, f4) = (
        one["fragments"].as_f64().unwrap(),
        four["fragments"].as_f64().unwrap(),
    );
    // The Cornell box fills the image: each sample lands on exactly one surface, so the counts
    // differ only by samples that miss (none here) — 4× exactly, up to triangles' rims.
    assert!((f4 / f1 - 4.0).abs() < 0.05, "{f1} → {f4}");
}

#[test]
fn tracer_flags_with_the_rasterizer_are_one_line_errors() {
    let d = dir("raster-bad");
    let phong = [
        "render",
        "--pipeline",
        "phong",
        "--width",
        "4",
        "--height",
        "4",
    ];
    for extra in [
        &["--max-depth", "5"][..],
        &["--fresnel"],
        &["--ray-tree", "0,0"],
        &["--light-samples", "2"],
    ] {
        let err = one_line_error(&strahl(&d, &[&phong[..], extra].concat()));
        assert!(err.contains(extra[0]), "{err}");
        assert!(err.contains("--pipeline phong"), "{err}");
    }
    assert!(!d.join("out").exists(), "nothing is written for bad flags");
}
