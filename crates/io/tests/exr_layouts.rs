//! `read_exr` decodes the pixel blocks itself (`crates/io/src/image/blocks.rs`): every layout
//! it accepts must give the pixels the `exr` crate's own whole-image reader gives, bit for bit
//! (an independent decoding of the same file), also for the lossy compressions.

use std::path::PathBuf;

use exr::prelude::{self as x, ReadChannels as _, ReadLayers as _, WritableImage as _};

/// A path in the system's temporary directory, unique to this process and name.
fn temp(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("strahl-exr-layouts-{}-{name}", std::process::id()))
}

/// The R, G, B values of `path` as the `exr` crate's whole-image reader decodes them.
fn reference(path: &PathBuf) -> Vec<[f32; 3]> {
    let image = x::read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .first_valid_layer()
        .all_attributes()
        .from_file(path)
        .unwrap();
    let list = &image.layer_data.channel_data.list;
    let channel = |name: &str| -> Vec<f32> {
        let c = list.iter().find(|c| c.name.to_string() == name).unwrap();
        c.sample_data.values_as_f32().collect()
    };
    let (r, g, b) = (channel("R"), channel("G"), channel("B"));
    (0..r.len()).map(|i| [r[i], g[i], b[i]]).collect()
}

#[test]
fn every_layout_decodes_as_the_exr_crate_does() {
    // Odd sizes, so that the last tiles and scan-line blocks are partial.
    let (w, h) = (37usize, 23usize);
    let value = |i: usize, c: usize| ((i * 7 + c * 3) % 41) as f32 * 0.37 - 3.0 + c as f32 * 1e-3;
    let compressions = [
        x::Compression::Uncompressed,
        x::Compression::RLE,
        x::Compression::ZIP1,
        x::Compression::ZIP16,
        x::Compression::PIZ,
        x::Compression::PXR24,
        x::Compression::B44,
        x::Compression::B44A,
    ];
    let mut checked = 0;
    for compression in compressions {
        for half in [false, true] {
            for tiles in [None, Some(x::Vec2(8, 8)), Some(x::Vec2(16, 4))] {
                for line_order in [x::LineOrder::Increasing, x::LineOrder::Decreasing] {
                    let samples = |c: usize| {
                        let v = (0..w * h).map(|i| value(i, c));
                        if half {
                            x::FlatSamples::F16(v.map(x::f16::from_f32).collect())
                        } else {
                            x::FlatSamples::F32(v.collect())
                        }
                    };
                    let channels = x::AnyChannels::sort(
                        ["R", "G", "B", "A"]
                            .iter()
                            .enumerate()
                            .map(|(c, n)| x::AnyChannel::new(*n, samples(c)))
                            .collect(),
                    );
                    let blocks = tiles.map_or(x::Blocks::ScanLines, x::Blocks::Tiles);
                    let encoding = x::Encoding {
                        compression,
                        blocks,
                        line_order,
                    };
                    let attributes = x::LayerAttributes {
                        layer_position: x::Vec2(-5, 3),
                        ..x::LayerAttributes::default()
                    };
                    let layer = x::Layer::new((w, h), attributes, encoding, channels);
                    let path = temp(&format!("{checked}.exr"));
                    x::Image::from_layer(layer).write().to_file(&path).unwrap();
                    let expected = reference(&path);
                    let image = strahl_io::image::read_exr(&path).unwrap();
                    std::fs::remove_file(&path).unwrap();
                    let what =
                        format!("{compression:?} half {half} tiles {tiles:?} {line_order:?}");
                    assert_eq!(
                        (image.width(), image.height()),
                        (w as u32, h as u32),
                        "{what}"
                    );
                    for (i, (p, e)) in image.pixels().iter().zip(&expected).enumerate() {
                        let bits = |v: [f32; 3]| v.map(f32::to_bits);
                        assert_eq!(bits(p.to_array()), bits(*e), "{what}: pixel {i}");
                    }
                    checked += 1;
                }
            }
        }
    }
    assert_eq!(checked, 96);
}
