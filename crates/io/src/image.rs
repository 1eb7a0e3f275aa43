//! Images on disk: OpenEXR (linear `f32` RGB, written and read bit for bit) and PNG (8-bit sRGB
//! for viewing).
//!
//! - [`write_exr`] writes channels R, G, B as 32-bit floats, ZIP-compressed (lossless), scan
//!   lines top to bottom; [`read_exr`] reads one layer of R, G, B (and ignores A if present) in
//!   `f32` or `f16` (widened exactly). Every `f32` bit pattern survives the round trip,
//!   including −0, subnormals, ±∞ and NaNs with their payloads: the exr crate moves the bytes
//!   unchanged and ZIP is lossless. No chromaticities are written, which OpenEXR reads as
//!   Rec. 709 (= linear sRGB) primaries, the project's linear RGB.
//! - [`write_png`] and [`to_srgb8`] turn linear radiance into 8-bit RGB: multiply by
//!   2^exposure, apply the transfer function, clamp to [0, 1] (NaN → 0), and round to the
//!   nearest of 0 … 255. The sRGB transfer function (the OETF of IEC 61966-2-1) is
//!
//!   V = 12.92 L for L ≤ 0.003 130 8, V = 1.055 L^(1/2.4) − 0.055 otherwise.
//!
//! Both directions read and write whole files in memory and go through the file system once,
//! so an [`ImageError::Io`] is always the file system's complaint and a decoder's complaint is
//! always [`ImageError::Decoding`] or [`ImageError::Unsupported`]. Every error names the file.

use std::io::Cursor;
use std::path::{Path, PathBuf};

use exr::prelude::{self as x, WritableImage as _};
use strahl_scene::Image;
use thiserror::Error;

mod blocks;
use blocks::read_blocks;

/// What went wrong reading or writing an image file, arranged by who is at fault.
#[derive(Debug, Error)]
pub enum ImageError {
    /// The file system refused: a missing file, no permission, a full disk.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The file is not a well-formed image of its format (garbage, truncated, inconsistent).
    #[error("{}: not a valid image: {message}", path.display())]
    Decoding {
        /// The file.
        path: PathBuf,
        /// The decoder's explanation.
        message: String,
    },
    /// The file is well formed but holds something strahl does not read, such as other
    /// channels than R, G, B (and A), several layers or deep data.
    #[error("{}: unsupported: {what}", path.display())]
    Unsupported {
        /// The file.
        path: PathBuf,
        /// What is not supported.
        what: String,
    },
    /// The image's size is empty or above [`strahl_scene::MAX_PIXELS`].
    #[error("{}: {width}×{height} pixels is not between 1 and 2²⁸ pixels", path.display())]
    Limits {
        /// The file.
        path: PathBuf,
        /// The width the file declares.
        width: u64,
        /// The height the file declares.
        height: u64,
    },
    /// The encoder failed to produce the file's bytes (before anything was written).
    #[error("{}: cannot encode: {message}", path.display())]
    Encoding {
        /// The file.
        path: PathBuf,
        /// The encoder's explanation.
        message: String,
    },
}

fn io_error(path: &Path, source: std::io::Error) -> ImageError {
    ImageError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Maps an error of the exr crate working on bytes in memory to a decoding problem.
fn exr_read_error(path: &Path, error: exr::error::Error) -> ImageError {
    let path = path.to_path_buf();
    match error {
        exr::error::Error::NotSupported(what) => ImageError::Unsupported {
            path,
            what: what.into_owned(),
        },
        exr::error::Error::Invalid(message) => ImageError::Decoding {
            path,
            message: message.into_owned(),
        },
        // In memory, an I/O error can only be running out of bytes.
        other => ImageError::Decoding {
            path,
            message: other.to_string(),
        },
    }
}

/// Writes `image` as an OpenEXR file of 32-bit float channels R, G, B, ZIP-compressed; see the
/// module docs.
///
/// # Errors
///
/// [`ImageError::Io`] if the file cannot be written, [`ImageError::Encoding`] if the encoder
/// fails.
pub fn write_exr(path: impl AsRef<Path>, image: &Image) -> Result<(), ImageError> {
    let path = path.as_ref();
    let channel = |name: &str, c: usize| {
        let samples = image.pixels().iter().map(|p| p[c]).collect();
        x::AnyChannel::new(name, x::FlatSamples::F32(samples))
    };
    let channels = x::AnyChannels::sort(
        [channel("R", 0), channel("G", 1), channel("B", 2)]
            .into_iter()
            .collect(),
    );
    let encoding = x::Encoding {
        compression: x::Compression::ZIP16,
        blocks: x::Blocks::ScanLines,
        line_order: x::LineOrder::Increasing,
    };
    let size = (image.width() as usize, image.height() as usize);
    let layer = x::Layer::new(size, x::LayerAttributes::default(), encoding, channels);
    let mut bytes = Vec::new();
    x::Image::from_layer(layer)
        .write()
        .to_buffered(Cursor::new(&mut bytes))
        .map_err(|e| ImageError::Encoding {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
    std::fs::write(path, bytes).map_err(|e| io_error(path, e))
}

/// The largest ratio of an EXR file's pixel bytes (as its channels' sample types give them) to
/// the file's size that [`read_exr`] accepts. No compression the `exr` crate reads comes near
/// it: deflate (ZIP, ZIPS, PXR24, and the DC data of DWA) reaches at most 1032 : 1 on what it
/// stores (PXR24 stores an f32 sample in 3 bytes, so 1376 : 1 on the pixels), PIZ's Huffman
/// codes with run lengths about 410 : 1, RLE 64 : 1, B44A 32 : 3, none 1 : 1. A 16 384 ×
/// 16 384 RGB image (the largest, [`strahl_scene::MAX_PIXELS`]) needs a file of at least
/// 768 KiB in f32 and 384 KiB in f16.
const MAX_EXR_RATIO: u64 = 4096;

/// Reads an OpenEXR file of one layer with channels R, G, B and optionally A (ignored), each
/// `f32` or `f16`, at full resolution; pixel (0, 0) is the top-left pixel of the data window.
///
/// # Errors
///
/// [`ImageError::Io`] if the file cannot be read, [`ImageError::Decoding`] if it is not a
/// valid OpenEXR file (among others: a header that declares more pixel bytes than 4096 times
/// the file's size, more than any compression holds, refused before the image is allocated;
/// a pixel block at another resolution level than its place in the offset table, outside the
/// image, overlapping another or missing), [`ImageError::Unsupported`] for other layouts (other channels, `u32`
/// samples, subsampling, several layers, deep data), [`ImageError::Limits`] for a size above
/// [`strahl_scene::MAX_PIXELS`].
pub fn read_exr(path: impl AsRef<Path>) -> Result<Image, ImageError> {
    let path = path.as_ref();
    let bytes = std::fs::read(path).map_err(|e| io_error(path, e))?;
    let unsupported = |what: String| ImageError::Unsupported {
        path: path.to_path_buf(),
        what,
    };

    // Check the layout and the size before decoding any pixels.
    let meta = exr::meta::MetaData::read_from_buffered(Cursor::new(&bytes), false)
        .map_err(|e| exr_read_error(path, e))?;
    let [header] = meta.headers.as_slice() else {
        return Err(unsupported(format!(
            "{} layers, expected one",
            meta.headers.len()
        )));
    };
    if header.deep {
        return Err(unsupported("deep data".into()));
    }
    let names: Vec<String> = header
        .channels
        .list
        .iter()
        .map(|c| c.name.to_string())
        .collect();
    // The channel list is sorted by name.
    if names != ["B", "G", "R"] && names != ["A", "B", "G", "R"] {
        return Err(unsupported(format!(
            "channels {names:?}, expected R, G, B and optionally A"
        )));
    }
    for c in &header.channels.list {
        if c.sample_type == x::SampleType::U32 {
            return Err(unsupported(format!("channel {} holds u32 samples", c.name)));
        }
        if c.sampling != x::Vec2(1, 1) {
            return Err(unsupported(format!("channel {} is subsampled", c.name)));
        }
    }
    let (w, h) = (header.layer_size.width(), header.layer_size.height());
    let limits = || ImageError::Limits {
        path: path.to_path_buf(),
        width: w as u64,
        height: h as u64,
    };
    let (width, height) = (
        u32::try_from(w).map_err(|_| limits())?,
        u32::try_from(h).map_err(|_| limits())?,
    );
    let pixels = u64::from(width) * u64::from(height);
    if pixels == 0 || pixels > strahl_scene::MAX_PIXELS {
        return Err(limits());
    }
    // A header may declare a size its file cannot hold: refuse it before allocating the
    // image (a 190-byte file declared 2.8 GB of pixels).
    let pixel_bytes = pixels.saturating_mul(header.channels.bytes_per_pixel as u64);
    let most = (bytes.len() as u64).saturating_mul(MAX_EXR_RATIO);
    if pixel_bytes > most {
        return Err(ImageError::Decoding {
            path: path.to_path_buf(),
            message: format!(
                "the header declares {w}×{h} pixels of {} bytes, {pixel_bytes} bytes in all: \
                 more than the file's {} bytes can hold (at most {MAX_EXR_RATIO} : 1 compressed)",
                header.channels.bytes_per_pixel,
                bytes.len()
            ),
        });
    }
    let mut image = Image::try_new(width, height).map_err(|_| limits())?;
    let reader =
        exr::block::read(Cursor::new(&bytes), false).map_err(|e| exr_read_error(path, e))?;
    read_blocks(path, reader, &mut image)?;
    Ok(image)
}

/// The transfer function from linear values to the encoded values of an 8-bit file.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Transfer {
    /// The sRGB OETF of IEC 61966-2-1 (see the [module docs](self)): what viewers expect of a PNG.
    #[default]
    Srgb,
    /// No transfer function: the byte is the linear value times 255.
    Linear,
}

/// How [`write_png`] and [`to_srgb8`] turn linear radiance into bytes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PngOptions {
    /// Exposure in stops: values are multiplied by 2^exposure before the transfer function.
    pub exposure: f32,
    /// The transfer function applied after the exposure, before clamping to [0, 1].
    pub transfer: Transfer,
}

/// One channel: exposure, transfer function, clamp to [0, 1] (NaN → 0), round to 0 … 255.
fn encode(value: f32, scale: f32, transfer: Transfer) -> u8 {
    let v = value * scale;
    let v = match transfer {
        Transfer::Srgb if v <= 0.003_130_8 => 12.92 * v,
        Transfer::Srgb => 1.055 * v.powf(1.0 / 2.4) - 0.055,
        Transfer::Linear => v,
    };
    // `clamp` keeps NaN, so map it to 0 first.
    let v = if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) };
    (v * 255.0).round() as u8
}

/// The 8-bit RGB bytes of `image` as [`write_png`] writes them: row-major, top row first, three
/// bytes per pixel.
#[must_use]
pub fn to_srgb8(image: &Image, options: &PngOptions) -> Vec<u8> {
    let scale = options.exposure.exp2();
    image
        .pixels()
        .iter()
        .flat_map(|p| p.to_array().map(|c| encode(c, scale, options.transfer)))
        .collect()
}

/// Writes `image` as an 8-bit RGB PNG file, encoded by [`to_srgb8`].
///
/// # Errors
///
/// [`ImageError::Io`] if the file cannot be written, [`ImageError::Encoding`] if the encoder
/// fails.
pub fn write_png(
    path: impl AsRef<Path>,
    image: &Image,
    options: &PngOptions,
) -> Result<(), ImageError> {
    use ::image::ImageEncoder;
    let path = path.as_ref();
    let mut bytes = Vec::new();
    ::image::codecs::png::PngEncoder::new(&mut bytes)
        .write_image(
            &to_srgb8(image, options),
            image.width(),
            image.height(),
            ::image::ExtendedColorType::Rgb8,
        )
        .map_err(|e| ImageError::Encoding {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
    std::fs::write(path, bytes).map_err(|e| io_error(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    /// A path in the system's temporary directory, unique to this process and test.
    fn temp(name: &str) -> PathBuf {
        std::env::temp_dir().join(format!("strahl-io-{}-{name}", std::process::id()))
    }

    fn bits(image: &Image) -> Vec<u32> {
        image
            .pixels()
            .iter()
            .flat_map(|p| p.to_array().map(f32::to_bits))
            .collect()
    }

    /// A 7 × 5 image whose every channel differs and whose values include −0, the smallest
    /// subnormal, the largest subnormal, the smallest normal, huge and tiny values, ±∞ and
    /// NaNs with payloads (quiet and signalling).
    fn special_image() -> Image {
        let special = [
            0.0,
            -0.0,
            f32::from_bits(1),
            f32::from_bits(0x007f_ffff),
            f32::MIN_POSITIVE,
            f32::MAX,
            -f32::MAX,
            1e-30,
            -3.5e-42,
            std::f32::consts::PI,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::from_bits(0x7fc0_1234),
            f32::from_bits(0xff80_0001),
        ];
        let pixels = (0..35u32)
            .map(|i| {
                let c = |k: u32| {
                    let j = (3 * i + k) as usize;
                    special.get(j).copied().unwrap_or(j as f32 * 0.37 - 20.0)
                };
                Vec3::new(c(0), c(1), c(2))
            })
            .collect();
        Image::from_pixels(7, 5, pixels)
    }

    #[test]
    fn exr_round_trip_is_bit_equal() {
        let path = temp("round-trip.exr");
        let image = special_image();
        write_exr(&path, &image).unwrap();
        let back = read_exr(&path).unwrap();
        assert_eq!((back.width(), back.height()), (7, 5));
        assert_eq!(bits(&back), bits(&image));

        // An independent reader, the exr crate's RGBA one, sees pixel (x, y) where we put it:
        // (0, 0) top-left, rows going down.
        let rgba = x::read_first_rgba_layer_from_file(
            &path,
            |size, _| vec![[0f32; 4]; size.width() * size.height()],
            |px: &mut Vec<[f32; 4]>, pos, (r, g, b, a): (f32, f32, f32, f32)| {
                px[pos.y() * 7 + pos.x()] = [r, g, b, a];
            },
        )
        .unwrap();
        let pixels = &rgba.layer_data.channel_data.pixels;
        assert_eq!(pixels[5 * 7 - 1][..3], image.get(6, 4).to_array());
        assert_eq!(pixels[7][0].to_bits(), image.get(0, 1).x.to_bits());
        std::fs::remove_file(&path).unwrap();
    }

    #[test]
    fn exr_reading_accepts_rgba_and_f16_and_rejects_other_layouts() {
        // RGBA in f16, written by the exr crate: the alpha is ignored, the f16 values are
        // widened exactly (0.5, 1.5, −2 and 65504 = f16::MAX are all representable).
        let path = temp("rgba16.exr");
        let value = |px: usize, c: usize| [0.5f32, 1.5, -2.0, 65504.0][(px + c) % 4];
        x::write_rgba_file(&path, 3, 2, |px, py| {
            let i = py * 3 + px;
            let h = |c| x::f16::from_f32(value(i, c));
            (h(0), h(1), h(2), x::f16::from_f32(0.25))
        })
        .unwrap();
        let image = read_exr(&path).unwrap();
        for i in 0..6 {
            let expected = Vec3::new(value(i, 0), value(i, 1), value(i, 2));
            assert_eq!(image.pixels()[i], expected);
        }

        // A luminance-only file and one with a depth channel are refused, naming the file.
        for (name, channels) in [("y.exr", vec!["Y"]), ("rgbz.exr", vec!["R", "G", "B", "Z"])] {
            let path = temp(name);
            let list = channels
                .iter()
                .map(|&c| x::AnyChannel::new(c, x::FlatSamples::F32(vec![1.0; 4])))
                .collect();
            x::Image::from_channels((2, 2), x::AnyChannels::sort(list))
                .write()
                .to_file(&path)
                .unwrap();
            let err = read_exr(&path).unwrap_err();
            assert!(matches!(err, ImageError::Unsupported { .. }), "{err}");
            let message = err.to_string();
            assert!(message.contains(&path.display().to_string()) && message.contains("channels"));
            std::fs::remove_file(&path).unwrap();
        }
        std::fs::remove_file(&path).unwrap();
    }

    #[test]
    fn exr_reading_bad_files_gives_typed_errors() {
        let missing = temp("missing.exr");
        let err = read_exr(&missing).unwrap_err();
        assert!(
            matches!(&err, ImageError::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound)
        );
        assert!(err.to_string().contains("missing.exr"));

        let garbage = temp("garbage.exr");
        std::fs::write(&garbage, b"this is not an OpenEXR file at all").unwrap();
        let err = read_exr(&garbage).unwrap_err();
        assert!(matches!(err, ImageError::Decoding { .. }), "{err}");
        assert!(err.to_string().contains("garbage.exr"));

        // A valid file cut in half: the header survives, the pixel data does not.
        let truncated = temp("truncated.exr");
        write_exr(&truncated, &special_image()).unwrap();
        let bytes = std::fs::read(&truncated).unwrap();
        for keep in [bytes.len() / 2, bytes.len() - 1, 40] {
            std::fs::write(&truncated, &bytes[..keep]).unwrap();
            let err = read_exr(&truncated).unwrap_err();
            assert!(matches!(err, ImageError::Decoding { .. }), "{keep}: {err}");
        }

        // A header declaring 100 000 × 100 000 pixels: refused before any pixel is decoded.
        let huge = temp("huge.exr");
        let mut patched = bytes.clone();
        let key = b"dataWindow\0box2i\0";
        let at = patched.windows(key.len()).position(|w| w == key).unwrap() + key.len() + 4;
        patched[at + 8..at + 12].copy_from_slice(&99_999i32.to_le_bytes());
        patched[at + 12..at + 16].copy_from_slice(&99_999i32.to_le_bytes());
        std::fs::write(&huge, &patched).unwrap();
        let err = read_exr(&huge).unwrap_err();
        assert!(
            matches!(
                err,
                ImageError::Limits {
                    width: 100_000,
                    height: 100_000,
                    ..
                }
            ),
            "{err}"
        );
        for p in [garbage, truncated, huge] {
            std::fs::remove_file(p).unwrap();
        }
    }

    /// The sRGB OETF in f64, straight from IEC 61966-2-1, and its inverse (the EOTF).
    fn oetf(l: f64) -> f64 {
        if l <= 0.003_130_8 {
            12.92 * l
        } else {
            1.055 * l.powf(1.0 / 2.4) - 0.055
        }
    }
    fn eotf(v: f64) -> f64 {
        if v <= 0.040_45 {
            v / 12.92
        } else {
            ((v + 0.055) / 1.055).powf(2.4)
        }
    }

    fn srgb8(values: &[f32], options: &PngOptions) -> Vec<u8> {
        let pixels = values.iter().map(|&v| Vec3::splat(v)).collect();
        let bytes = to_srgb8(&Image::from_pixels(values.len() as u32, 1, pixels), options);
        bytes.chunks(3).map(|c| c[0]).collect()
    }

    #[test]
    fn srgb_bytes_match_the_standard() {
        let srgb = PngOptions::default();
        // From the formula: 0.5 → 255 · 0.735 357 = 187.52 → 188; the linear-segment
        // threshold 0.003 130 8 → 255 · 0.040 45 = 10.31 → 10; 0.214 → 127.48 → 127.
        for (linear, byte) in [(0.5f32, 188u8), (0.003_130_8, 10), (0.214, 127), (1.0, 255)] {
            assert_eq!((255.0 * oetf(f64::from(linear))).round() as u8, byte);
            assert_eq!(srgb8(&[linear], &srgb), [byte]);
        }
        // Published decoded values of the sRGB curve: byte 128 ↔ 0.215 861, 127 ↔ 0.212 231,
        // 1 ↔ 0.000 303 527; each encodes back to its byte.
        assert_eq!(
            srgb8(&[0.215_861, 0.212_231, 0.000_303_527], &srgb),
            [128, 127, 1]
        );
        // Every byte b round-trips through the inverse: encode(EOTF(b/255)) = b.
        let decoded: Vec<f32> = (0..=255)
            .map(|b| eotf(f64::from(b) / 255.0) as f32)
            .collect();
        assert_eq!(srgb8(&decoded, &srgb), (0..=255).collect::<Vec<u8>>());
        // Linear transfer: the value times 255, rounded.
        let linear = PngOptions {
            transfer: Transfer::Linear,
            ..srgb
        };
        assert_eq!(srgb8(&[0.5, 0.2, 1.0 / 255.0], &linear), [128, 51, 1]);
    }

    #[test]
    fn exposure_scales_and_out_of_range_values_clamp() {
        let values = [0.01f32, 0.1, 0.2, 0.4];
        let doubled: Vec<f32> = values.iter().map(|v| 2.0 * v).collect();
        let plus_one = PngOptions {
            exposure: 1.0,
            ..PngOptions::default()
        };
        assert_eq!(
            srgb8(&values, &plus_one),
            srgb8(&doubled, &PngOptions::default())
        );
        let minus_two = PngOptions {
            exposure: -2.0,
            ..PngOptions::default()
        };
        assert_eq!(
            srgb8(&[0.8], &minus_two),
            srgb8(&[0.2], &PngOptions::default())
        );
        let clamped = [
            1.0001,
            7.0,
            f32::MAX,
            f32::INFINITY,
            -0.5,
            -0.0,
            f32::NEG_INFINITY,
            f32::NAN,
        ];
        for options in [
            PngOptions::default(),
            PngOptions {
                transfer: Transfer::Linear,
                ..PngOptions::default()
            },
        ] {
            assert_eq!(srgb8(&clamped, &options), [255, 255, 255, 255, 0, 0, 0, 0]);
        }
    }

    #[test]
    fn png_files_decode_to_the_bytes() {
        let path = temp("image.png");
        let image = special_image().map(|p| p.clamp(Vec3::ZERO, Vec3::ONE));
        let options = PngOptions::default();
        write_png(&path, &image, &options).unwrap();
        let decoded = ::image::open(&path).unwrap().into_rgb8();
        assert_eq!((decoded.width(), decoded.height()), (7, 5));
        assert_eq!(decoded.into_raw(), to_srgb8(&image, &options));
        std::fs::remove_file(&path).unwrap();

        let err = write_png(temp("no/such/dir.png"), &image, &options).unwrap_err();
        assert!(matches!(err, ImageError::Io { .. }) && err.to_string().contains("dir.png"));
    }
}
