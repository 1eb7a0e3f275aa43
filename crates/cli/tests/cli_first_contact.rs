//! What a new user meets first: warnings for scenes that render black, messages for flags
//! in the wrong place, and the defaults the library shares.

mod common;

use common::{dir, json, ok, one_line_error, stderr, strahl};

/// A sphere on a floor and no light of any kind.
const DARK: &str = r#"
[camera]
position = [0, 1, -4]
look_at = [0, 0.5, 0]
up = [0, 1, 0]
vertical_fov_degrees = 40
resolution = [16, 16]

[material.grey]
diffuse = [0.5, 0.5, 0.5]

[[object]]
name = "ball"
sphere = { center = [0, 0.5, 0], radius = 0.5 }
material = "grey"
"#;

/// The same with one point light.
fn with_point_light() -> String {
    format!(
        "{DARK}\n[[light]]\ntype = \"point\"\nposition = [0, 3, -1]\nintensity = [10, 10, 10]\n"
    )
}

#[test]
fn every_pipeline_warns_about_a_scene_without_light() {
    let d = dir("dark");
    std::fs::write(d.join("dark.toml"), DARK).unwrap();
    for p in [
        "whitted",
        "distributed",
        "gouraud",
        "phong",
        "radiosity",
        "radiosity-trace",
        "path",
    ] {
        let mut args = vec!["render", "dark.toml", "--pipeline", p, "--out", "out/d.png"];
        if p.starts_with("radiosity") {
            args.extend(["--patches", "50"]);
        }
        let o = ok(&d, &args);
        let err = stderr(&o);
        assert!(
            err.contains(&format!("warning: --pipeline {p}: the scene has no light")),
            "{p}: {err}"
        );
    }
}

/// Point lights light every pipeline but radiosity (whose warning `cli_radiosity.rs` tests).
#[test]
fn point_lights_need_no_warning() {
    let d = dir("points-only");
    std::fs::write(d.join("lit.toml"), with_point_light()).unwrap();
    for p in ["whitted", "gouraud", "phong", "distributed", "path"] {
        let o = ok(&d, &["render", "lit.toml", "--pipeline", p]);
        assert!(!stderr(&o).contains("warning"), "{p}: {}", stderr(&o));
    }
    // The built-in box: lit by its area light in every pipeline.
    let o = ok(
        &d,
        &[
            "render",
            "--pipeline",
            "gouraud",
            "--width",
            "8",
            "--height",
            "8",
        ],
    );
    assert!(!stderr(&o).contains("warning"), "{}", stderr(&o));
}

#[test]
fn the_stats_say_unlit() {
    let d = dir("dark-stats");
    std::fs::write(d.join("dark.toml"), DARK).unwrap();
    for p in ["whitted", "gouraud", "radiosity", "path"] {
        let mut args = vec!["render", "dark.toml", "--pipeline", p, "--stats", "s.json"];
        if p == "radiosity" {
            args.extend(["--patches", "50"]);
        }
        ok(&d, &args);
        let j = json(&d.join("s.json"));
        assert_eq!(j["unlit"].as_str(), Some("no_light"), "{p}: {j}");
    }
    ok(
        &d,
        &[
            "render", "--width", "8", "--height", "8", "--stats", "t.json",
        ],
    );
    assert!(json(&d.join("t.json"))["unlit"].is_null());
}

#[test]
fn flags_in_the_wrong_place_name_the_pipelines_that_take_them() {
    let d = dir("wrong-place");
    for (args, want) in [
        (
            &["render", "--pipeline", "gouraud", "--max-depth", "2"][..],
            "--max-depth needs --pipeline whitted, distributed, radiosity-trace, path or photon, not --pipeline gouraud",
        ),
        (
            &["render", "--light-samples", "2"],
            "--light-samples needs --pipeline distributed, radiosity-trace, path or photon, not --pipeline whitted",
        ),
        (
            &["render", "--pipeline", "distributed", "--patches", "9"],
            "--patches needs --pipeline radiosity or radiosity-trace, not --pipeline distributed",
        ),
        (
            &[
                "render",
                "--pipeline",
                "phong",
                "--adaptive",
                "--solver",
                "jacobi",
            ],
            "--adaptive needs --pipeline whitted or distributed; --solver needs --pipeline \
             radiosity or radiosity-trace, not --pipeline phong",
        ),
    ] {
        let err = one_line_error(&strahl(&d, args));
        assert!(err.contains(want), "{args:?}: {err}");
    }
}

#[test]
fn a_mistyped_flag_gets_the_flag_meant() {
    let d = dir("synonyms");
    for (flag, meant) in [
        ("--samples", "did you mean --spp?"),
        ("--output", "did you mean --out?"),
    ] {
        let o = strahl(&d, &["render", flag, "4"]);
        assert_eq!(o.status.code(), Some(2));
        let err = stderr(&o);
        assert!(err.contains(meant), "{err}");
        assert!(!err.contains("-- --"), "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
    }
}

#[test]
fn a_directory_as_the_scene_is_named_as_one() {
    let d = dir("scene-dir");
    std::fs::create_dir_all(d.join("scenes.toml")).unwrap();
    let err = one_line_error(&strahl(&d, &["render", "scenes.toml"]));
    assert!(
        err.contains("scenes.toml: a directory, not a scene file"),
        "{err}"
    );
}

#[test]
fn defaults_are_the_librarys() {
    let d = dir("defaults");
    let lib = strahl::trace::Distributed::default();
    ok(
        &d,
        &[
            "render",
            "--pipeline",
            "distributed",
            "--width",
            "4",
            "--height",
            "4",
            "--stats",
            "s.json",
        ],
    );
    let j = json(&d.join("s.json"));
    assert_eq!(
        j["spp"].as_u64(),
        Some(u64::from(lib.base.samples_per_pixel))
    );
    assert_eq!(
        j["light_samples"].as_u64(),
        Some(u64::from(lib.light_samples))
    );
    let path = strahl::trace::PathTracer::default();
    let args = [
        "render",
        "--pipeline",
        "path",
        "--width",
        "4",
        "--height",
        "4",
    ];
    ok(&d, &[&args[..], &["--stats", "p.json"]].concat());
    let p = json(&d.join("p.json"));
    assert_eq!(
        (p["spp"].as_u64(), p["light_samples"].as_u64()),
        (
            Some(u64::from(path.base.base.samples_per_pixel)),
            Some(u64::from(path.base.light_samples))
        )
    );
    assert_eq!(p["pattern"], path.base.base.pattern.name());
    assert!(p["max_depth"].is_null() && path.base.base.max_depth == u32::MAX);
    assert_eq!(
        (
            p["roulette"]["depth"].as_u64(),
            p["roulette"]["cap"].as_f64().map(|c| c as f32)
        ),
        (
            Some(u64::from(path.roulette.depth)),
            Some(path.roulette.cap)
        )
    );
    ok(
        &d,
        &[
            "render",
            "--pipeline",
            "radiosity",
            "--width",
            "4",
            "--height",
            "4",
            "--stats",
            "r.json",
        ],
    );
    let scene = strahl::scene::presets::cornell_box();
    let mesh = strahl::radiosity::Radiosity::default()
        .mesh(&scene)
        .expect("meshes");
    assert_eq!(
        json(&d.join("r.json"))["patches"].as_u64(),
        Some(mesh.len() as u64)
    );
}
