//! The pixel blocks of an OpenEXR file, decoded one by one into an [`Image`] (for
//! [`read_exr`](super::read_exr)), every block's place checked.

use std::io::Cursor;
use std::path::Path;

use exr::prelude as x;
use strahl_scene::Image;

use super::{ImageError, exr_read_error};

/// Decodes the blocks of the largest resolution level of `reader`'s one layer (of channels R,
/// G, B and maybe A, in f16 or f32, checked) into `image` (of the layer's size), block by
/// block: the exr crate's whole-image reader asserts that each block lies at the resolution
/// level its place in the offset table gives, which a chunk's own header may contradict. A
/// block at another level or outside the image, blocks that overlap and a missing block are
/// [`ImageError::Decoding`] errors.
pub(super) fn read_blocks(
    path: &Path,
    reader: exr::block::reader::Reader<Cursor<&Vec<u8>>>,
    image: &mut Image,
) -> Result<(), ImageError> {
    use exr::block::{UncompressedBlock, chunk::TileCoordinates, reader::ChunksReader as _};
    let decoding = |message: String| ImageError::Decoding {
        path: path.to_path_buf(),
        message,
    };
    let level0 = x::Vec2(0, 0);
    let level = |t: TileCoordinates| t.level_index == level0;
    let mut chunks = reader
        .filter_chunks(false, |_, tile, _| level(tile))
        .map_err(|e| exr_read_error(path, e))?;
    let Some(header) = chunks.meta_data().headers.first() else {
        return Err(decoding("no layer".into()));
    };
    let channels = header.channels.clone();
    // The pixel component of each channel (sorted by name: A, B, G, R) and whether it holds
    // f16 samples (else f32); A is not read.
    let component: Vec<Option<(usize, bool)>> = channels
        .list
        .iter()
        .map(|c| {
            let half = c.sample_type == x::SampleType::F16;
            let rgb = ["R", "G", "B"]
                .iter()
                .position(|n| c.name.to_string() == *n);
            rgb.map(|k| (k, half))
        })
        .collect();
    let (w, h) = (image.width() as usize, image.height() as usize);
    // One bit a pixel (1/96 of the image's memory): a block overlapping another is refused,
    // so the blocks cover the image exactly when their areas sum to its size.
    let mut written = vec![0u64; (w * h).div_ceil(64)];
    let mut covered = 0usize;
    while let Some(chunk) = chunks.next() {
        let chunk = chunk.map_err(|e| exr_read_error(path, e))?;
        let block = UncompressedBlock::decompress_chunk(chunk, chunks.meta_data(), false)
            .map_err(|e| exr_read_error(path, e))?;
        let index = block.index;
        let (at, size) = (index.pixel_position, index.pixel_size);
        if index.level != level0 {
            return Err(decoding(format!(
                "a block of resolution level {:?} where the offset table has level (0, 0)",
                index.level
            )));
        }
        if at.x() + size.width() > w || at.y() + size.height() > h {
            return Err(decoding(format!(
                "the block at {at:?} of {size:?} pixels lies outside the {w}×{h} image"
            )));
        }
        for y in at.y()..at.y() + size.height() {
            for i in y * w + at.x()..y * w + at.x() + size.width() {
                let (word, bit) = (i / 64, 1u64 << (i % 64));
                if written[word] & bit != 0 {
                    return Err(decoding(format!(
                        "the block at {at:?} of {size:?} pixels overlaps another block"
                    )));
                }
                written[word] |= bit;
            }
        }
        covered += size.area();
        for line in block.lines(&channels) {
            let i = line.location;
            let Some((c, half)) = component[i.channel] else {
                continue;
            };
            let start = i.position.y() * w + i.position.x();
            let pixels = &mut image.pixels_mut()[start..start + i.sample_count];
            if half {
                for (p, b) in pixels.iter_mut().zip(line.value.chunks_exact(2)) {
                    p[c] = x::f16::from_ne_bytes([b[0], b[1]]).to_f32();
                }
            } else {
                for (p, b) in pixels.iter_mut().zip(line.value.chunks_exact(4)) {
                    p[c] = f32::from_ne_bytes([b[0], b[1], b[2], b[3]]);
                }
            }
        }
    }
    if covered != w * h {
        return Err(decoding(format!(
            "the blocks cover {covered} of the image's {} pixels",
            w * h
        )));
    }
    Ok(())
}
