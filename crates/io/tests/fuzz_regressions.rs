//! Regression tests for the inputs with which the fuzz targets of `fuzz/` (see its README)
//! made a loader panic, hang or allocate without bound. Each minimized input is kept in
//! `tests/data/fuzz/` and loaded the way its target loads it; the loader must return the
//! error named here (and never panic).

use std::path::{Path, PathBuf};

use strahl_io::LoadError;

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/fuzz");

fn data(name: &str) -> PathBuf {
    Path::new(DIR).join(name)
}

/// A GLB whose header gives a length of 13 bytes and whose first chunk header (at byte 12)
/// crosses it: the length left for the chunk was computed as `length − (12 + 8)` and
/// overflowed (`glb` target, `crates/io/src/gltf/file.rs`).
#[test]
fn glb_chunk_header_past_the_container_length() {
    let path = data("glb_chunk_header_past_length.glb");
    let e = strahl_io::load_gltf(&path).unwrap_err();
    assert!(matches!(e, LoadError::Syntax { .. }), "{e}");
    assert_eq!(e.path(), path);
    assert!(
        e.to_string()
            .contains("truncated GLB: the chunk header at byte 12 crosses the end"),
        "{e}"
    );
}
