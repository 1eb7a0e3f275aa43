//! The radiosity pipelines and the comparison from the command line.

mod common;

use common::*;

/// `--pipeline radiosity` writes the image, the statistics with the residual history, and
/// the PLY mesh; every solver and form-factor method runs.
#[test]
fn radiosity_pipeline_writes_image_stats_and_ply() {
    let d = dir("radiosity");
    let base = [
        "render",
        "--pipeline",
        "radiosity",
        "--width",
        "16",
        "--height",
        "16",
        "--patches",
        "60",
    ];
    let args = [
        &base[..],
        &[
            "--out",
            "r.png",
            "--stats",
            "r.json",
            "--radiosity-out",
            "mesh/r.ply",
        ],
    ]
    .concat();
    let o = ok(&d, &args);
    assert!(
        stderr(&o).starts_with("wrote r.png (16×16, radiosity)"),
        "{}",
        stderr(&o)
    );
    let j = json(&d.join("r.json"));
    assert_eq!(j["pipeline"], "radiosity");
    assert_eq!(j["form_factors"], "raycast");
    assert_eq!(j["solver"], "GaussSeidel");
    assert!(j["patches"].as_u64().unwrap() >= 60);
    assert!(j["converged"].as_bool().unwrap());
    let history = j["history"].as_array().unwrap();
    assert_eq!(history.len() as u64, j["iterations"].as_u64().unwrap() + 1);
    assert!(history.last().unwrap()["residual"].as_f64().unwrap() <= 1e-4);
    let ply = std::fs::read_to_string(d.join("mesh/r.ply")).unwrap();
    assert!(ply.starts_with("ply\nformat ascii 1.0\n"), "{}", &ply[..40]);
    for extra in [
        &["--solver", "jacobi"][..],
        &["--solver", "progressive", "--no-reciprocity"],
        &["--form-factors", "hemicube", "--hemicube-resolution", "16"],
        &["--form-factors", "analytic", "--ff-points", "2"],
    ] {
        let o = ok(&d, &[&base[..], &["--out", "x.png"], extra].concat());
        assert!(stderr(&o).contains("patches"), "{}", stderr(&o));
    }
}

#[test]
fn radiosity_flags_elsewhere_are_one_line_errors() {
    let d = dir("radiosity-bad");
    for (args, needle) in [
        (
            &["render", "--pipeline", "phong", "--ff-rays", "4"][..],
            "--ff-rays needs --pipeline radiosity or radiosity-trace, not --pipeline phong",
        ),
        (&["render", "--solver", "jacobi"], "--pipeline radiosity"),
        (
            &[
                "render",
                "--pipeline",
                "radiosity",
                "--form-factors",
                "hemicube",
                "--ff-rays",
                "4",
            ],
            "--form-factors raycast",
        ),
        (
            &["render", "--pipeline", "radiosity", "--max-depth", "2"],
            "--max-depth needs --pipeline whitted, distributed, radiosity-trace, path or photon, not --pipeline radiosity",
        ),
        (
            &["render", "--pipeline", "radiosity", "--light-samples", "2"],
            "--light-samples needs --pipeline distributed, radiosity-trace, path or photon, not --pipeline radiosity",
        ),
        (
            &["render", "--pipeline", "whitted", "--light-samples", "2"],
            "--light-samples needs --pipeline distributed, radiosity-trace, path or photon, not --pipeline whitted",
        ),
        (
            &["render", "--pipeline", "radiosity-trace", "--adaptive"],
            "--adaptive needs --pipeline whitted or distributed, not --pipeline radiosity-trace",
        ),
    ] {
        let err = one_line_error(&strahl(&d, args));
        assert!(err.contains(needle), "{err}");
    }
}

/// `--pipeline radiosity-trace` writes the image and statistics of both passes.
#[test]
fn radiosity_trace_pipeline() {
    let d = dir("radiosity-trace");
    let args = [
        "render",
        "--pipeline",
        "radiosity-trace",
        "--width",
        "16",
        "--height",
        "16",
        "--patches",
        "60",
        "--spp",
        "2",
        "--light-samples",
        "1",
        "--out",
        "c.png",
        "--stats",
        "c.json",
    ];
    let o = ok(&d, &args);
    assert!(
        stderr(&o).starts_with("wrote c.png (16×16, radiosity-trace)"),
        "{}",
        stderr(&o)
    );
    let j = json(&d.join("c.json"));
    assert_eq!(j["pipeline"], "radiosity-trace");
    assert_eq!(j["light_samples"].as_u64(), Some(1));
    assert!(j["patches"].as_u64().unwrap() >= 60);
    assert_eq!(j["trace"]["pixel_samples"].as_u64(), Some(16 * 16 * 2));
    let err = one_line_error(&strahl(
        &d,
        &["render", "--pipeline", "radiosity-trace", "--adaptive"],
    ));
    assert!(err.contains("--adaptive"), "{err}");
}

/// `strahl compare --quick` writes the table (Markdown and CSV) and the SVG plot, one row per
/// pipeline.
#[test]
fn compare_writes_table_and_plot() {
    let d = dir("compare");
    ok(&d, &["compare", "--quick", "--size", "24", "--out", "cmp"]);
    let csv = std::fs::read_to_string(d.join("cmp/compare.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 8, "{csv}");
    for p in [
        "gouraud",
        "phong",
        "whitted",
        "distributed",
        "radiosity",
        "radiosity-trace",
        "path",
        "photon",
    ] {
        assert!(
            csv.lines().any(|l| l.starts_with(&format!("{p},"))),
            "{p}: {csv}"
        );
    }
    let md = std::fs::read_to_string(d.join("cmp/compare.md")).unwrap();
    assert!(md.contains("| pipeline | setting | time s | MAE / mean | RMSE |"));
    let svg = std::fs::read_to_string(d.join("cmp/compare.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.matches("<polyline").count() == 8);
}

/// Radiosity knows only emitting surfaces: a scene lit by a point light renders black by
/// radiosity, with a warning on stderr saying why (not silently).
#[test]
fn radiosity_notes_ignored_point_lights() {
    let d = dir("radiosity-point");
    std::fs::write(
        d.join("ball.toml"),
        r#"[camera]
position = [0, 0, 5]
look_at = [0, 0, 0]
up = [0, 1, 0]
vertical_fov_degrees = 40
resolution = [8, 8]

[material.grey]
diffuse = [0.5, 0.5, 0.5]

[[object]]
name = "ball"
sphere = { center = [0, 0, 0], radius = 1 }
material = "grey"

[[light]]
type = "point"
position = [2, 2, 2]
intensity = [10, 10, 10]
"#,
    )
    .unwrap();
    let o = ok(
        &d,
        &[
            "render",
            "ball.toml",
            "--pipeline",
            "radiosity",
            "--patches",
            "50",
            "--out",
            "b.png",
        ],
    );
    let err = stderr(&o);
    assert!(
        err.contains(
            "warning: --pipeline radiosity: radiosity uses emitting surfaces only, and the \
             scene's lights are 1 point light: the image will be black"
        ),
        "{err}"
    );
}

/// `--hierarchical`: both radiosity pipelines run it, `--stats` reports the hierarchy, and the
/// uniform mesh's flags (and the hierarchical ones without it) are one-line errors.
#[test]
fn hierarchical_radiosity() {
    let d = dir("radiosity-hierarchical");
    let size = ["--width", "16", "--height", "16"];
    for pipeline in ["radiosity", "radiosity-trace"] {
        let args = [
            &["render", "--pipeline", pipeline, "--hierarchical"][..],
            &size,
            &[
                "--hr-min-area",
                "0.001",
                "--out",
                "h.png",
                "--stats",
                "h.json",
            ],
        ]
        .concat();
        let o = ok(&d, &args);
        assert!(stderr(&o).contains("wrote h.png"), "{}", stderr(&o));
        let s = json(&d.join("h.json"));
        let h = &s["hierarchy"];
        assert_eq!(h["contact_lines"], true);
        assert!(h["roots"].as_u64().unwrap() >= 29, "{h}");
        assert!(h["leaves"].as_u64().unwrap() > h["roots"].as_u64().unwrap());
        assert!(h["links"].as_u64().unwrap() > 0);
        assert!(h["levels"].as_u64().unwrap() > 1);
        let passes = h["passes"].as_array().expect("passes");
        assert_eq!(
            passes.len() as u64,
            h["refinement_passes"].as_u64().unwrap()
        );
        assert!(h["gather_seconds"].as_f64().unwrap() > 0.0, "{h}");
        assert!(h["display_seconds"].as_f64().unwrap() >= 0.0, "{h}");
        assert!(!s["history"].as_array().expect("history").is_empty());
        if pipeline == "radiosity" {
            assert_eq!(s["converged"], true);
        }
    }
    for (args, needle) in [
        (
            &[
                "render",
                "--pipeline",
                "radiosity",
                "--hierarchical",
                "--patches",
                "9",
            ][..],
            "--patches sets the uniform mesh, not --hierarchical radiosity",
        ),
        (
            &["render", "--pipeline", "radiosity", "--hr-tolerance", "0.1"],
            "--hr-tolerance needs --hierarchical",
        ),
        (
            &["render", "--pipeline", "phong", "--hierarchical"],
            "--hierarchical needs --pipeline radiosity or radiosity-trace, not --pipeline phong",
        ),
    ] {
        let err = one_line_error(&strahl(&d, args));
        assert!(err.contains(needle), "{err}");
    }
}
