//! Texture images: PNG and JPEG files (or bytes) decoded into a [`Texture`]
//! ([`load_texture`], [`decode_texture`]), as the scene loaders read them.
//!
//! The format is found from the content (PNG's and JPEG's signatures), not from the file
//! name, so a `.png` that holds a JPEG loads, and garbage named `.png` is an error. Every
//! channel count is accepted and widened to RGBA (grey `g` → `(g, g, g)`, a missing alpha → 1).
//!
//! | stored | texel value |
//! | --- | --- |
//! | 8-bit colour channel, `srgb` | `srgb_to_linear(c / 255)` ([`Texture::from_srgb8`], IEC 61966-2-1) |
//! | 8-bit colour channel, not `srgb` | `c / 255` ([`Texture::from_linear8`]) |
//! | 16-bit colour channel (PNG) | `srgb_to_linear(c / 65535)`, or `c / 65535`: the 16 bits are kept (decoded in `f32`, not rounded to 8 bits) |
//! | alpha, 8 or 16 bits | `a / 255` or `a / 65535`, always linear |
//!
//! Row 0 of the image is the top row, as [`Texture`] has it. The colour-space chunks of a PNG
//! (`gAMA`, `cHRM`, `iCCP`, `sRGB`) and a JPEG's EXIF orientation are not read: the caller says
//! whether the values are sRGB-encoded colour (glTF `baseColorTexture` and `emissiveTexture`,
//! MTL colour maps, the TOML format's textures) or linear data (glTF `metallicRoughnessTexture`).
//!
//! **Limits.** The size is read from the header and checked before any pixel is decoded: an
//! image of more than [`MAX_TEXELS`] texels (2²⁶, e.g. 8192 × 8192) is a
//! [`LoadError::Limits`] error, whatever its header claims (a 100 000 × 100 000 PNG of a few
//! bytes is refused without allocating), and the decoder's own allocations are bounded by the
//! 16-bit RGBA image of that many texels. A JPEG too short to hold one bit for each 8×8 block
//! of the size its header declares is truncated: a [`LoadError::Syntax`] error, also before
//! any pixel is decoded (the decoder would fill the missing blocks with grey). Files are read
//! with the size limit of every other file ([`crate::MAX_FILE_BYTES`]).
//!
//! ```
//! # let dir = std::env::temp_dir().join(format!("strahl-doc-texture-{}", std::process::id()));
//! # std::fs::create_dir_all(&dir).unwrap();
//! # let path = dir.join("red.png");
//! # image::RgbaImage::from_pixel(2, 1, image::Rgba([255, 0, 0, 255])).save(&path).unwrap();
//! use glam::Vec4;
//!
//! let t = strahl_io::texture::load_texture(&path, true)?; // a 2 × 1 red PNG
//! assert_eq!(t.resolution(), [2, 1]);
//! assert_eq!(t.texel(0, 0, 0), Vec4::new(1.0, 0.0, 0.0, 1.0));
//! # std::fs::remove_dir_all(&dir).ok();
//! # Ok::<(), strahl_io::LoadError>(())
//! ```

use std::io::Cursor;
use std::path::Path;

use ::image::{ColorType, DynamicImage, ImageDecoder, ImageFormat, ImageReader, Limits};
use glam::Vec4;
use strahl_scene::{MAX_TEXELS, Texture, srgb_to_linear};

use crate::error::{LoadError, read_file};

/// Loads the PNG or JPEG file `path` as a texture (see the [module docs](self)): colour
/// channels decoded from sRGB when `srgb`, else taken as linear; alpha linear.
///
/// # Errors
/// [`LoadError::Io`] naming `path` if it cannot be read; [`LoadError::Limits`] if it is larger
/// than [`crate::MAX_FILE_BYTES`] or its header declares more than [`MAX_TEXELS`] texels;
/// [`LoadError::Unsupported`] for another image format than PNG or JPEG;
/// [`LoadError::Syntax`] if it is not a decodable PNG or JPEG. Every error names `path`.
pub fn load_texture(path: impl AsRef<Path>, srgb: bool) -> Result<Texture, LoadError> {
    let path = path.as_ref();
    let bytes = read_file(path)?;
    decode(&bytes, path, None, srgb)
}

/// An equirectangular environment image (the conventions of
/// [`strahl_scene::environment`]) from an EXR file (linear radiance) or a PNG or JPEG file
/// (sRGB-decoded), times `scale`.
///
/// # Errors
/// [`LoadError::Io`] naming the file if it cannot be read, [`LoadError::Syntax`] if it is not
/// a valid image, [`LoadError::Unsupported`] for an EXR layout strahl does not read,
/// [`LoadError::Limits`] beyond [`strahl_scene::MAX_TEXELS`] texels, [`LoadError::Scene`] for
/// a negative or non-finite texel or scale.
pub fn load_environment(
    path: impl AsRef<Path>,
    scale: glam::Vec3,
) -> Result<strahl_scene::Environment, LoadError> {
    let path = path.as_ref();
    let exr = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("exr"));
    let texture = if exr {
        let image = crate::image::read_exr(path).map_err(|e| exr_error(path, e))?;
        let texels = image.pixels().iter().map(|p| p.extend(1.0)).collect();
        Texture::new(image.width(), image.height(), texels).map_err(|source| LoadError::Scene {
            path: path.to_path_buf(),
            source,
        })?
    } else {
        load_texture(path, true)?
    };
    let env = strahl_scene::Environment::map(texture, scale);
    env.validate().map_err(|source| LoadError::Scene {
        path: path.to_path_buf(),
        source,
    })?;
    Ok(env)
}

/// An EXR reading error as a load error of the same file.
fn exr_error(path: &Path, e: crate::image::ImageError) -> LoadError {
    use crate::image::ImageError as E;
    let path = path.to_path_buf();
    match e {
        E::Io { source, .. } => LoadError::Io { path, source },
        E::Limits { width, height, .. } => LoadError::Limits {
            path,
            what: "pixels".into(),
            value: width.saturating_mul(height),
            limit: strahl_scene::MAX_PIXELS,
        },
        E::Unsupported { what, .. } => LoadError::Unsupported { path, what },
        other => LoadError::Syntax {
            path,
            message: other.to_string(),
        },
    }
}

/// Decodes PNG or JPEG `bytes` as a texture, like [`load_texture`]; `what` names the image in
/// errors (its file, or e.g. `scene.glb: image 3`) and is the error's [`LoadError::path`].
///
/// ```
/// let err = strahl_io::texture::decode_texture(b"not an image", "scene.glb: image 3", true)
///     .unwrap_err();
/// assert!(err.to_string().starts_with("scene.glb: image 3: "));
/// ```
///
/// # Errors
/// As [`load_texture`], without the [`LoadError::Io`] errors.
pub fn decode_texture(bytes: &[u8], what: &str, srgb: bool) -> Result<Texture, LoadError> {
    decode(bytes, Path::new(what), None, srgb)
}

/// Decodes `bytes`; errors name `path`, and `label` (e.g. `image 3`) in their message when
/// the image is not a file of its own.
pub(crate) fn decode(
    bytes: &[u8],
    path: &Path,
    label: Option<&str>,
    srgb: bool,
) -> Result<Texture, LoadError> {
    let prefix = label.map_or(String::new(), |l| format!("{l}: "));
    let syntax = |message: String| LoadError::Syntax {
        path: path.to_path_buf(),
        message: format!("{prefix}{message}"),
    };
    let reader = ImageReader::new(Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| syntax(format!("cannot read the image: {e}")))?;
    let format = reader.format();
    match format {
        Some(ImageFormat::Png | ImageFormat::Jpeg) => {}
        Some(other) => {
            return Err(LoadError::Unsupported {
                path: path.to_path_buf(),
                what: format!("{prefix}{other:?} image (only PNG and JPEG)"),
            });
        }
        None => {
            return Err(syntax(
                "not a PNG or JPEG image (neither signature at its start)".into(),
            ));
        }
    }
    let mut reader = reader;
    reader.limits(limits());
    let decoder = reader
        .into_decoder()
        .map_err(|e| syntax(format!("not a valid image: {e}")))?;
    let (width, height) = decoder.dimensions();
    let texels = u64::from(width) * u64::from(height);
    if texels > MAX_TEXELS as u64 {
        return Err(LoadError::Limits {
            path: path.to_path_buf(),
            what: format!("{prefix}texels of the {width}×{height} image"),
            value: texels,
            limit: MAX_TEXELS as u64,
        });
    }
    if format == Some(ImageFormat::Jpeg) {
        let need = jpeg_min_bytes(width, height);
        if (bytes.len() as u64) < need {
            return Err(syntax(format!(
                "truncated JPEG: a {width}×{height} image needs at least {need} bytes \
                 (one bit for each of its 8×8 blocks), the data has {}",
                bytes.len()
            )));
        }
    }
    // PNG's 16-bit images (and anything wider) keep their precision.
    let wide = !matches!(
        decoder.color_type(),
        ColorType::L8 | ColorType::La8 | ColorType::Rgb8 | ColorType::Rgba8
    );
    let image = DynamicImage::from_decoder(decoder)
        .map_err(|e| syntax(format!("not a valid image: {e}")))?;
    let scene = |source| LoadError::Scene {
        path: path.to_path_buf(),
        source,
    };
    if wide {
        let rgba = image.to_rgba16();
        let colour = |c: u16| {
            let v = f32::from(c) / 65535.0;
            if srgb { srgb_to_linear(v) } else { v }
        };
        let texels = rgba
            .pixels()
            .map(|p| {
                let [r, g, b, a] = p.0;
                Vec4::new(colour(r), colour(g), colour(b), f32::from(a) / 65535.0)
            })
            .collect();
        Texture::new(width, height, texels).map_err(scene)
    } else {
        let rgba = image.to_rgba8();
        let build = if srgb {
            Texture::from_srgb8
        } else {
            Texture::from_linear8
        };
        build(width, height, rgba.as_raw()).map_err(scene)
    }
}

/// The fewest bytes a JPEG of `width × height` pixels can have: its entropy-coded data gives
/// every 8×8 block of the first component at least one bit (a Huffman code has at least one
/// bit: a baseline block codes its DC difference and an end-of-block, a progressive file's
/// first DC scan codes each block's DC), so a file shorter than `⌈⌈w/8⌉·⌈h/8⌉ / 8⌉` bytes is
/// truncated. The decoder would fill the missing blocks with grey and spend time and memory
/// on the size the header claims (a 400-byte file declaring 8192 × 8192 pixels decoded to a
/// 1 GiB texture); such a file is refused before any pixel is decoded.
fn jpeg_min_bytes(width: u32, height: u32) -> u64 {
    let blocks = u64::from(width).div_ceil(8) * u64::from(height).div_ceil(8);
    blocks.div_ceil(8)
}

/// The decoder's limits: each side at most [`MAX_TEXELS`] (the texel count is checked on the
/// header's size), and allocations at most a 16-bit RGBA image of [`MAX_TEXELS`] texels plus
/// 64 MiB of working memory.
fn limits() -> Limits {
    let mut limits = Limits::default();
    limits.max_image_width = Some(MAX_TEXELS as u32);
    limits.max_image_height = Some(MAX_TEXELS as u32);
    limits.max_alloc = Some(MAX_TEXELS as u64 * 8 + (64 << 20));
    limits
}

#[cfg(test)]
mod tests {
    use super::*;

    fn png(image: &DynamicImage) -> Vec<u8> {
        let mut bytes = Vec::new();
        image
            .write_to(&mut Cursor::new(&mut bytes), ImageFormat::Png)
            .unwrap();
        bytes
    }

    #[test]
    fn grey_and_sixteen_bit_pngs_widen_to_rgba() {
        let grey =
            DynamicImage::ImageLuma8(::image::GrayImage::from_raw(2, 1, vec![0, 255]).unwrap());
        let t = decode(&png(&grey), Path::new("g.png"), None, false).unwrap();
        assert_eq!(t.texel(0, 0, 0), Vec4::new(0.0, 0.0, 0.0, 1.0));
        assert_eq!(t.texel(0, 1, 0), Vec4::ONE);
        let wide = ::image::ImageBuffer::<::image::Rgba<u16>, _>::from_raw(
            1,
            1,
            vec![65535u16, 32768, 1, 0],
        )
        .unwrap();
        let t = decode(
            &png(&DynamicImage::ImageRgba16(wide)),
            Path::new("w.png"),
            None,
            false,
        )
        .unwrap();
        let expected = Vec4::new(1.0, 32768.0 / 65535.0, 1.0 / 65535.0, 0.0);
        assert_eq!(t.texel(0, 0, 0), expected);
    }

    #[test]
    fn other_formats_are_unsupported() {
        // A BMP signature: recognised by the sniffer, not decoded by strahl.
        let e = decode(b"BM\0\0\0\0\0\0", Path::new("x.png"), Some("image 0"), true).unwrap_err();
        assert!(matches!(e, LoadError::Unsupported { .. }), "{e}");
        assert!(e.to_string().contains("image 0: Bmp"), "{e}");
    }
}
