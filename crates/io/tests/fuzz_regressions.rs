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

/// A 190-byte EXR whose data window declares 33 554 441 × 7 pixels of R, G, B in f16 (within
/// [`MAX_PIXELS`]): the reader allocated the 2.8 GB image (12 bytes a pixel) before decoding a
/// pixel (`exr` target). A header declaring more pixel bytes than 4096 times the file's size (more than
/// any compression holds) is refused before anything is allocated (`crates/io/src/image.rs`).
///
/// [`MAX_PIXELS`]: strahl_scene::MAX_PIXELS
#[test]
fn exr_header_declaring_more_than_the_file_holds() {
    let path = data("exr_declares_2_8_gb.exr");
    let e = strahl_io::image::read_exr(&path).unwrap_err();
    assert!(
        matches!(e, strahl_io::image::ImageError::Decoding { .. }),
        "{e}"
    );
    let message = e.to_string();
    assert!(message.contains(&path.display().to_string()), "{message}");
    assert!(
        message.contains(
            "the header declares 33554441×7 pixels of 6 bytes, 1409286522 bytes in all: more \
             than the file's 190 bytes can hold"
        ),
        "{message}"
    );
}

/// A tiled 9 × 7 EXR of one resolution level, one of whose chunks says it holds a tile of
/// level (10, 0): the exr crate's whole-image reader selected the chunk by its place in the
/// offset table (level 0) and then asserted on the level in the chunk's own header (a debug
/// assertion, so a panic in debug and test builds; `exr` target). The reader now decodes the
/// blocks itself and refuses a block at another level, outside the image, overlapping another, or
/// missing (`crates/io/src/image.rs`).
#[test]
fn exr_chunk_at_a_level_the_image_does_not_have() {
    let path = data("exr_tile_at_level_10.exr");
    let e = strahl_io::image::read_exr(&path).unwrap_err();
    assert!(
        matches!(e, strahl_io::image::ImageError::Decoding { .. }),
        "{e}"
    );
    assert!(
        e.to_string().contains(
            "a block of resolution level Vec2(10, 0) where the offset table has level (0, 0)"
        ),
        "{e}"
    );
}
