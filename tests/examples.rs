//! Every example runs at a small size and writes its PNG, so none of them rots. The example
//! binaries are the ones `cargo test` has just built next to this test's own binary.

use std::path::PathBuf;
use std::process::Command;

/// `target/<profile>/examples/<name>`, beside `target/<profile>/deps/<this test>`.
fn example(name: &str) -> PathBuf {
    let exe = std::env::current_exe().expect("the test binary's path");
    let profile = exe
        .parent()
        .and_then(|d| d.parent())
        .expect("target/<profile>");
    let path = profile
        .join("examples")
        .join(format!("{name}{}", std::env::consts::EXE_SUFFIX));
    assert!(
        path.exists(),
        "{} was not built: `cargo test --workspace` (or `cargo build --examples`) builds it",
        path.display()
    );
    path
}

#[test]
fn every_example_writes_its_png() {
    let dir = std::env::temp_dir().join(format!("strahl-examples-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    for (name, extra) in [
        ("preview", &[][..]),
        ("gouraud_zbuffer", &[]),
        ("phong_zbuffer", &[]),
        ("radiosity_gouraud", &["150"]),
        ("whitted", &[]),
        ("distributed", &[]),
        ("radiosity_raytrace", &["150"]),
        ("path_tracing", &["8"]),
        ("photon_mapping", &["4"]),
        ("caustics", &["4"]),
        ("textured_model", &[]),
    ] {
        let png = dir.join(format!("{name}.png"));
        let out = Command::new(example(name))
            .arg("24")
            .arg(&png)
            .args(extra)
            .output()
            .expect("runs");
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let bytes = std::fs::read(&png).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{name}");
        // The height (the caustics example is five panels wide).
        assert_eq!(
            u32::from_be_bytes(bytes[20..24].try_into().unwrap()),
            24,
            "{name}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}
