//! `strahl render --pipeline photon` end to end: the library's render, its statistics, its
//! bad input; and the photon pass of `--pipeline radiosity-trace`.

mod common;

use common::*;

use strahl::trace::Sppm;

fn caustic_scene() -> String {
    concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/scenes/cornell-box/scene-caustic.toml"
    )
    .to_string()
}

/// `--pipeline photon`: the library's render with the same settings, byte for byte, on 1 and
/// 2 threads, and its statistics (photons, passes, radii).
#[test]
fn photon_exr_is_the_library_render_and_counts_its_photons() {
    let d = dir("photon");
    let scene = caustic_scene();
    let flags = [
        "render",
        &scene,
        "--width",
        "24",
        "--height",
        "24",
        "--pipeline",
        "photon",
        "--spp",
        "3",
        "--photons",
        "4000",
        "--alpha",
        "0.5",
        "--radius",
        "20",
        "--seed",
        "2",
        "--fresnel",
        "--stats",
        "s.json",
    ];
    ok(
        &d,
        &[&flags[..], &["--threads", "1", "--out", "one.exr"]].concat(),
    );
    ok(
        &d,
        &[&flags[..], &["--threads", "2", "--out", "two.exr"]].concat(),
    );
    let one = std::fs::read(d.join("one.exr")).unwrap();
    assert_eq!(one, std::fs::read(d.join("two.exr")).unwrap());
    let loaded = strahl::io::load_scene(&scene).unwrap();
    let loaded = loaded.with_resolution(24, 24).unwrap();
    let mut s = Sppm {
        photons: Some(4000),
        alpha: 0.5,
        radius: Some(20.0),
        ..Sppm::default()
    }
    .with_passes(3);
    s.base.base.base.seed = 2;
    s.base.base.base.fresnel = true;
    let out = s.render(&loaded, &strahl::geometry_of(&loaded));
    let image = strahl::io::image::read_exr(d.join("two.exr")).unwrap();
    assert_eq!(image, out.render.image());
    let j = json(&d.join("s.json"));
    assert_eq!(j["pipeline"], "photon");
    assert_eq!(j["photon"]["photons_per_pass"].as_u64(), Some(4000));
    assert_eq!(j["photon"]["initial_radius"].as_f64(), Some(20.0));
    let passes = j["photon"]["passes"].as_array().unwrap();
    assert_eq!(passes.len(), 3);
    let st = out.render.stats;
    assert_eq!(j["photons"]["emitted"].as_u64(), Some(st.photons.emitted));
    assert_eq!(j["photons"]["stored"].as_u64(), Some(st.photons.stored));
    assert!(st.photons.stored > 0 && st.photons.gathered > 0 && st.photons.rays > 0);
    let r0 = passes[0]["mean_radius"].as_f64().unwrap();
    let r2 = passes[2]["mean_radius"].as_f64().unwrap();
    assert!(r2 < r0 && r0 <= 20.0, "{r0} {r2}");
}

/// Bad photon settings are one-line errors naming the flag; a scene without light says so;
/// photon flags elsewhere name the pipeline that takes them.
#[test]
fn bad_photon_settings_are_one_line_errors() {
    let d = dir("photon-bad");
    for (flag, value) in [
        ("--photons", "0"),
        ("--radius", "0"),
        ("--radius", "-1"),
        ("--radius", "nan"),
        ("--radius", "inf"),
        ("--alpha", "1"),
        ("--alpha", "0"),
    ] {
        let given = format!("{flag}={value}");
        let o = strahl(
            &d,
            &["render", "--pipeline", "photon", &given, "--out", "x.png"],
        );
        assert!(!o.status.success(), "{flag} {value}");
        let err = stderr(&o);
        assert!(
            err.contains(flag) && !err.contains("panicked"),
            "{flag} {value}: {err}"
        );
    }
    let err = one_line_error(&strahl(
        &d,
        &[
            "render",
            "--pipeline",
            "path",
            "--photons",
            "9",
            "--out",
            "x.png",
        ],
    ));
    assert!(err.contains("--photons needs --pipeline photon"), "{err}");
    let err = one_line_error(&strahl(
        &d,
        &[
            "render",
            "--pipeline",
            "photon",
            "--no-caustics",
            "--out",
            "x.png",
        ],
    ));
    assert!(
        err.contains("--no-caustics needs --pipeline radiosity-trace"),
        "{err}"
    );
    // The box without its light.
    let dark = d.join("dark.toml");
    let src = std::fs::read_to_string(caustic_scene()).unwrap();
    let cut = src.find("name = \"light\"").unwrap();
    let body = src[..cut].rsplit_once("[[object]]").unwrap().0.replace(
        "mesh = \"",
        &format!(
            "mesh = \"{}/../../tests/scenes/cornell-box/",
            env!("CARGO_MANIFEST_DIR")
        ),
    );
    std::fs::write(&dark, body).unwrap();
    let o = ok(
        &d,
        &[
            "render",
            dark.to_str().unwrap(),
            "--pipeline",
            "photon",
            "--spp",
            "1",
            "--width",
            "8",
            "--height",
            "8",
            "--out",
            "dark.png",
        ],
    );
    assert!(stderr(&o).contains("warning"), "{}", stderr(&o));
}

/// `--pipeline radiosity-trace` on the caustic scene shoots photons (and says how many),
/// `--no-caustics` does not, and the caustic under the sphere is brighter with them.
#[test]
fn radiosity_trace_adds_the_caustic() {
    let d = dir("rt-caustic");
    let scene = caustic_scene();
    let base = [
        "render",
        &scene,
        "--pipeline",
        "radiosity-trace",
        "--fresnel",
        "--patches",
        "400",
        "--caustic-photons",
        "200000",
        "--spp",
        "4",
    ];
    let with = ok(
        &d,
        &[&base[..], &["--out", "with.exr", "--stats", "w.json"]].concat(),
    );
    assert!(
        stderr(&with).contains("photons stored"),
        "{}",
        stderr(&with)
    );
    let without = ok(
        &d,
        &[&base[..], &["--no-caustics", "--out", "without.exr"]].concat(),
    );
    assert!(!stderr(&without).contains("photons stored"));
    assert!(json(&d.join("w.json"))["caustic_photons"].as_u64().unwrap() > 0);
    let a = strahl::io::image::read_exr(d.join("with.exr")).unwrap();
    let b = strahl::io::image::read_exr(d.join("without.exr")).unwrap();
    // The caustic's brightest pixels (rows 110-112, columns 56-72 of 128²).
    let spot = |im: &strahl::scene::Image| {
        (110..113)
            .flat_map(|y| (56..72).map(move |x| (x, y)))
            .map(|(x, y)| im.get(x, y).x)
            .sum::<f32>()
    };
    assert!(spot(&a) > 3.0 * spot(&b), "{} {}", spot(&a), spot(&b));
}
