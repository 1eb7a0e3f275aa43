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

/// A 411-byte JPEG whose frame header declares 8192 × 8192 grey pixels: the decoder filled
/// the missing blocks and the loader built a 1 GiB mip-mapped texture (over 10 s and 2 GiB in
/// the fuzzing build). The `texture_png_jpeg` target found the input with 255 × 55 561 pixels
/// (7.5 s, 530 MB); this is it with the largest size [`MAX_TEXELS`] allows. A JPEG needs a
/// bit per 8×8 block: this one is refused as truncated before any pixel is decoded
/// (`crates/io/src/texture.rs`).
///
/// [`MAX_TEXELS`]: strahl_scene::MAX_TEXELS
#[test]
fn tiny_jpeg_declaring_a_huge_image_is_truncated() {
    let bytes = std::fs::read(data("jpeg_8192x8192_truncated.jpg")).unwrap();
    assert_eq!(bytes.len(), 411);
    let e = strahl_io::texture::decode_texture(&bytes, "tiny.jpg", true).unwrap_err();
    assert!(matches!(e, LoadError::Syntax { .. }), "{e}");
    assert!(
        e.to_string().contains(
            "truncated JPEG: a 8192×8192 image needs at least 131072 bytes (one bit for each of \
             its 8×8 blocks), the data has 411"
        ),
        "{e}"
    );
}
