//! `strahl render --part K/N` and `strahl merge`, end to end: for Whitted, distributed,
//! radiosity + ray tracing, path tracing and photon mapping, N = 1, 2, 3, 7 and 16 parts, split by samples and by tiles, run
//! as separate processes (in parallel) and merged in a shuffled order, give an EXR equal byte
//! for byte to the single-process render; and every bad set of parts is refused in one line
//! naming the file.

mod common;

use std::path::Path;

use common::*;

/// The render flags of each pipeline: small, quick, with several tiles and samples.
fn settings(pipeline: &str) -> Vec<&'static str> {
    let mut v = vec!["--width", "40", "--height", "24", "--spp", "6"];
    match pipeline {
        "whitted" => v.extend(["--pipeline", "whitted", "--pattern", "jitter"]),
        "distributed" => v.extend(["--pipeline", "distributed"]),
        "path" => v.extend(["--pipeline", "path", "--fresnel"]),
        "photon" => v.extend(["--pipeline", "photon", "--fresnel", "--photons", "500"]),
        // A dim environment: the photon pass runs too (it needs the light radiosity
        // cannot see).
        _ => v.extend([
            "--pipeline",
            "radiosity-trace",
            "--patches",
            "150",
            "--environment",
            "0.2,0.2,0.2",
            "--caustic-photons",
            "20000",
        ]),
    }
    v
}

/// Renders parts 0..n of `pipeline` split by `split` as parallel processes into `d`.
fn render_parts(d: &Path, pipeline: &str, split: &str, n: u32) -> Vec<String> {
    let names: Vec<String> = (0..n)
        .map(|k| format!("{pipeline}-{split}-{n}-{k}.part"))
        .collect();
    let children: Vec<_> = names
        .iter()
        .enumerate()
        .map(|(k, name)| {
            let part = format!("{k}/{n}");
            let mut args = vec![
                "render",
                "--threads",
                "1",
                "--part",
                &part,
                "--split",
                split,
            ];
            args.extend(settings(pipeline));
            args.extend(["--out", name]);
            std::process::Command::new(env!("CARGO_BIN_EXE_strahl"))
                .current_dir(d)
                .args(&args)
                .stderr(std::process::Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    for c in children {
        let o = c.wait_with_output().unwrap();
        assert!(o.status.success(), "{}", stderr(&o));
    }
    names
}

#[test]
fn merged_parts_equal_the_single_process_render_byte_for_byte() {
    let d = dir("parts-exact");
    for pipeline in [
        "whitted",
        "distributed",
        "radiosity-trace",
        "path",
        "photon",
    ] {
        let whole = format!("{pipeline}.exr");
        ok(
            &d,
            &[&["render"], &settings(pipeline)[..], &["--out", &whole]].concat(),
        );
        let expected = std::fs::read(d.join(&whole)).unwrap();
        for split in ["samples", "tiles"] {
            for n in [1u32, 2, 3, 7, 16] {
                let mut names = render_parts(&d, pipeline, split, n);
                // Any order: reversed, then the first two swapped.
                names.reverse();
                if names.len() > 2 {
                    names.swap(0, 1);
                }
                let out = format!("merged-{pipeline}-{split}-{n}.exr");
                let args: Vec<&str> = ["merge"]
                    .into_iter()
                    .chain(names.iter().map(String::as_str))
                    .chain(["--out", &out])
                    .collect();
                ok(&d, &args);
                let merged = std::fs::read(d.join(&out)).unwrap();
                assert!(
                    merged == expected,
                    "{pipeline}, {n} parts by {split}: the merged EXR differs"
                );
                for name in &names {
                    std::fs::remove_file(d.join(name)).unwrap();
                }
            }
        }
    }
}

#[test]
fn bad_sets_of_parts_are_refused_naming_the_file() {
    let d = dir("parts-bad");
    let names = render_parts(&d, "whitted", "samples", 3);
    let merge = |parts: &[&str], extra: &[&str]| {
        let args: Vec<&str> = ["merge"]
            .iter()
            .chain(parts)
            .chain(&["--out", "m.exr"])
            .chain(extra)
            .copied()
            .collect();
        strahl(&d, &args)
    };
    let [p0, p1, p2] = [&names[0], &names[1], &names[2]].map(String::as_str);
    // A missing part, then the same with --allow-missing (which says what each pixel got).
    let e = one_line_error(&merge(&[p0, p2], &[]));
    assert!(e.contains("1 of 3 parts missing: 1"), "{e}");
    let o = merge(&[p0, p2], &["--allow-missing", "--stats", "m.json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("each pixel got 4 to 4 samples"),
        "{}",
        stderr(&o)
    );
    let j = json(&d.join("m.json"));
    assert_eq!(j["missing"], serde_json::json!([1]));
    assert_eq!(j["samples_per_pixel"]["min"].as_u64(), Some(4));
    // A part given twice (as another file).
    std::fs::copy(d.join(p1), d.join("copy.part")).unwrap();
    let e = one_line_error(&merge(&[p0, p1, "copy.part", p2], &[]));
    assert!(e.contains("part 1 of 3 again"), "{e}");
    // A part of another render: another seed.
    let other = [
        "render",
        "--width",
        "40",
        "--height",
        "24",
        "--spp",
        "6",
        "--pattern",
    ];
    let other = [
        &other[..],
        &["jitter", "--seed", "9", "--part", "1/3", "--out", "o.part"],
    ];
    ok(&d, &other.concat());
    let e = one_line_error(&merge(&[p0, "o.part", p2], &[]));
    assert!(
        e.contains("o.part: not a part of the same render") && e.contains("fingerprint"),
        "{e}"
    );
    // Another size (the fingerprint differs too; the first difference is named).
    let sized = [
        "render", "--width", "8", "--height", "8", "--part", "1/3", "--out", "s.part",
    ];
    ok(&d, &sized);
    let e = one_line_error(&merge(&[p0, "s.part", p2], &[]));
    assert!(e.contains("s.part: not a part of the same render"), "{e}");
    // Another split or count of the same render.
    let mut args = vec!["render", "--part", "1/4", "--out", "n.part"];
    args.extend(settings("whitted"));
    ok(&d, &args);
    let e = one_line_error(&merge(&[p0, "n.part"], &[]));
    assert!(e.contains("part count 4, there 3"), "{e}");
    // A truncated and a corrupt file.
    let bytes = std::fs::read(d.join(p1)).unwrap();
    std::fs::write(d.join("cut.part"), &bytes[..bytes.len() / 2]).unwrap();
    let e = one_line_error(&merge(&[p0, "cut.part", p2], &[]));
    assert!(e.contains("cut.part: truncated partial film"), "{e}");
    let mut bad = bytes.clone();
    let i = bad.len() - 20;
    bad[i] ^= 0x10;
    std::fs::write(d.join("bad.part"), &bad).unwrap();
    let e = one_line_error(&merge(&[p0, "bad.part", p2], &[]));
    assert!(e.contains("bad.part: not a valid partial film"), "{e}");
    let e = one_line_error(&merge(&[p0, "missing.part"], &[]));
    assert!(e.contains("missing.part"), "{e}");
    // Flags that cannot go with --part.
    let e = one_line_error(&strahl(&d, &["render", "--split", "tiles"]));
    assert!(e.contains("--split needs --part K/N"), "{e}");
    let o = strahl(&d, &["render", "--pipeline", "gouraud", "--part", "0/2"]);
    assert!(stderr(&o).contains("--part"), "{}", stderr(&o));
    assert!(!o.status.success());
}
