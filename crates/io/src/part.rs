//! Partial films: one part of a render split across processes or machines
//! ([`strahl_scene::Part`]), written by [`write_part`] and read back by [`read_part`], with
//! every pixel's sums exactly as the film keeps them (fixed-point integers, see
//! [`strahl_scene::film`]). OpenEXR has no 128-bit integer channels, so parts have a small
//! binary format of their own; the merged image is an ordinary EXR or PNG.
//!
//! # The format (version 1)
//!
//! All integers little-endian; a *varint* is LEB128 (7 bits a byte, low first), a signed one
//! zigzag-encoded first (0, −1, 1, −2, … ↦ 0, 1, 2, 3, …).
//!
//! | bytes | field |
//! | --- | --- |
//! | 8 | magic `STRAHLPF` |
//! | 4 | version, 1 |
//! | 8 | fingerprint of the scene and settings (the caller's; [`Fingerprint`]) |
//! | 4 + 4 | width, height |
//! | 4 + 4 | part index k, part count N |
//! | 1 | split: 0 samples, 1 tiles |
//! | 4 | tile size |
//! | 4 + L | L, then the render's statistics as L bytes of UTF-8 (JSON, or empty) |
//! | … | per pixel, row-major from the top-left: the count n (varint); if n > 0, the special bits (varint), Σx per channel (3 signed varints) and Σx² (3 varints) |
//! | 8 | FNV-1a 64 of every byte before it |
//!
//! A pixel no sample reached costs one byte, so a part split by tiles stores little besides
//! its own tiles. Reading checks the magic, the version, the sizes (a file must hold at
//! least a byte a pixel, checked before anything is allocated), every varint's range, the
//! exact length and the checksum: a truncated or corrupt file is an error, never a film.

use std::fmt::{self, Debug, Write as _};
use std::path::{Path, PathBuf};

use strahl_scene::{Film, Part, PixelSums, Split};
use thiserror::Error;

const MAGIC: &[u8; 8] = b"STRAHLPF";
const VERSION: u32 = 1;

/// A part's film and what identifies the render it belongs to.
#[derive(Clone, Debug, PartialEq)]
pub struct PartialFilm {
    /// The film of this part's samples.
    pub film: Film,
    /// Which part of how many, and how split.
    pub part: Part,
    /// The tile size of the render (which tiles a part of a split by tiles holds).
    pub tile_size: u32,
    /// Identifies the scene and settings: the parts of one render share it.
    pub fingerprint: Fingerprint,
    /// The part's render statistics (JSON), or empty.
    pub stats: String,
}

/// A 64-bit FNV-1a hash identifying a render's scene and settings (not its part), so that
/// parts of different renders are not merged. [`Fingerprint::of`] hashes anything's `Debug`
/// text without building it in memory.
///
/// ```
/// use strahl_io::part::Fingerprint;
///
/// assert_eq!(Fingerprint::of(&("scene", 16)), Fingerprint::of(&("scene", 16)));
/// assert_ne!(Fingerprint::of(&("scene", 16)), Fingerprint::of(&("scene", 17)));
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Fingerprint(pub u64);

impl Fingerprint {
    /// The FNV-1a hash of `value`'s `{:?}` text.
    #[must_use]
    pub fn of(value: &impl Debug) -> Self {
        let mut h = Fnv::default();
        // Writing to the hasher cannot fail.
        let _ = write!(h, "{value:?}");
        Self(h.0)
    }
}

impl fmt::Display for Fingerprint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:016x}", self.0)
    }
}

/// FNV-1a 64 (Fowler, Noll and Vo), as a `fmt::Write` sink.
struct Fnv(u64);

impl Default for Fnv {
    fn default() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv {
    fn bytes(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0 ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
}

impl fmt::Write for Fnv {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        self.bytes(s.as_bytes());
        Ok(())
    }
}

/// What went wrong reading or writing a partial film.
#[derive(Debug, Error)]
pub enum PartFileError {
    /// The file system refused.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The file ends before its data does.
    #[error("{}: truncated partial film: {what}", path.display())]
    Truncated {
        /// The file.
        path: PathBuf,
        /// Where it ends.
        what: String,
    },
    /// The file is not a partial film, or its bytes are damaged.
    #[error("{}: not a valid partial film: {what}", path.display())]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        what: String,
    },
}

/// The bytes of `part` in the format of the [module docs](self).
#[must_use]
pub fn encode_part(part: &PartialFilm) -> Vec<u8> {
    let (film, p) = (&part.film, part.part);
    let mut out = Vec::with_capacity(64 + part.stats.len() + film.pixel_sums().len() * 8);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&VERSION.to_le_bytes());
    out.extend_from_slice(&part.fingerprint.0.to_le_bytes());
    for v in [film.width(), film.height(), p.index(), p.count()] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out.push(u8::from(p.split() == Split::Tiles));
    out.extend_from_slice(&part.tile_size.to_le_bytes());
    out.extend_from_slice(&(part.stats.len() as u32).to_le_bytes());
    out.extend_from_slice(part.stats.as_bytes());
    for s in film.pixel_sums() {
        varint(&mut out, u128::from(s.count));
        if s.count > 0 {
            varint(&mut out, u128::from(s.special));
            for v in s.sum {
                // Zigzag: the sign in the lowest bit.
                varint(&mut out, ((v << 1) ^ (v >> 127)) as u128);
            }
            for v in s.sum_sq {
                varint(&mut out, v);
            }
        }
    }
    let mut h = Fnv::default();
    h.bytes(&out);
    out.extend_from_slice(&h.0.to_le_bytes());
    out
}

fn varint(out: &mut Vec<u8>, mut v: u128) {
    while v >= 0x80 {
        out.push((v as u8) | 0x80);
        v >>= 7;
    }
    out.push(v as u8);
}

/// Writes `part` to `path` (any extension; `.part` in the docs), through a temporary file
/// beside it that is renamed into place, so that a reader never sees half a file.
///
/// # Errors
///
/// [`PartFileError::Io`] if the file cannot be written.
pub fn write_part(path: impl AsRef<Path>, part: &PartialFilm) -> Result<(), PartFileError> {
    let path = path.as_ref();
    let io = |source| PartFileError::Io {
        path: path.to_path_buf(),
        source,
    };
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(format!(".tmp{}", std::process::id()));
    std::fs::write(&tmp, encode_part(part)).map_err(io)?;
    std::fs::rename(&tmp, path).map_err(io)
}

/// Reads the partial film at `path`.
///
/// # Errors
///
/// [`PartFileError::Io`] if it cannot be read, [`PartFileError::Truncated`] if it ends early,
/// [`PartFileError::Corrupt`] for anything else that is wrong (see the [module docs](self)).
pub fn read_part(path: impl AsRef<Path>) -> Result<PartialFilm, PartFileError> {
    let path = path.as_ref();
    let bytes = std::fs::read(path).map_err(|source| PartFileError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    decode_part(&bytes, path)
}

/// Reads a partial film from `bytes`, naming `path` in errors.
///
/// # Errors
///
/// As [`read_part`].
pub fn decode_part(bytes: &[u8], path: &Path) -> Result<PartialFilm, PartFileError> {
    let fault = Fault {
        path,
        len: bytes.len(),
    };
    let (h, stats_len) = parse_header(bytes, path)?;
    let (
        PartHeader {
            part,
            width,
            height,
            tile_size,
            fingerprint,
        },
        mut r,
    ) = (
        h,
        Reader {
            bytes,
            at: HEADER_BYTES,
        },
    );
    let stats = r
        .take(stats_len)
        .ok_or_else(|| fault.truncated("inside the statistics"))?;
    let stats = String::from_utf8(stats.to_vec())
        .map_err(|_| fault.corrupt("the statistics are not UTF-8".into()))?;
    let pixels = width as usize * height as usize;
    // At least a byte a pixel and the checksum: checked before the film is allocated.
    if bytes.len() - r.at < pixels + 8 {
        return Err(fault.truncated(&format!(
            "before the {pixels} pixels of a {width}×{height} film"
        )));
    }
    let body = bytes.len() - 8;
    let mut sums = Vec::with_capacity(pixels);
    for i in 0..pixels {
        let at = || format!("pixel {} of row {}", i % width as usize, i / width as usize);
        let mut next = |max_bits: u32| -> Result<u128, PartFileError> {
            match r.varint(body) {
                Varint::Value(v) if max_bits == 128 || v >> max_bits == 0 => Ok(v),
                Varint::Value(_) | Varint::TooLong => {
                    Err(fault.corrupt(format!("{}: a value out of range", at())))
                }
                Varint::End => Err(fault.truncated(&format!("inside {}", at()))),
            }
        };
        let mut s = PixelSums {
            count: next(32)? as u32,
            ..PixelSums::default()
        };
        if s.count > 0 {
            s.special = next(9)? as u16;
            for v in &mut s.sum {
                let z = next(128)?;
                *v = ((z >> 1) as i128) ^ -((z & 1) as i128);
            }
            for v in &mut s.sum_sq {
                *v = next(128)?;
            }
        }
        sums.push(s);
    }
    if r.at != body {
        return Err(fault.corrupt(format!("{} bytes after the last pixel", body - r.at)));
    }
    let mut h = Fnv::default();
    h.bytes(&bytes[..body]);
    let stored = u64::from_le_bytes(bytes[body..].try_into().unwrap_or_default());
    if h.0 != stored {
        return Err(fault.corrupt(format!(
            "checksum {stored:016x}, the bytes hash to {:016x}",
            h.0
        )));
    }
    let film =
        Film::from_pixel_sums(width, height, sums).map_err(|e| fault.corrupt(e.to_string()))?;
    Ok(PartialFilm {
        film,
        part,
        tile_size,
        fingerprint,
        stats,
    })
}

/// The bytes before the statistics.
const HEADER_BYTES: usize = 45;

/// A partial film's header: which part of which render, without the pixels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PartHeader {
    /// Which part of how many, and how split.
    pub part: Part,
    /// The film's width.
    pub width: u32,
    /// The film's height.
    pub height: u32,
    /// The render's tile size.
    pub tile_size: u32,
    /// The render's fingerprint.
    pub fingerprint: Fingerprint,
}

/// Reads only the header of the partial film at `path` (its first 45 bytes), e.g. to order
/// parts by index before reading them one at a time.
///
/// # Errors
///
/// As [`read_part`], for the header.
pub fn read_part_header(path: impl AsRef<Path>) -> Result<PartHeader, PartFileError> {
    use std::io::Read as _;
    let path = path.as_ref();
    let io = |source| PartFileError::Io {
        path: path.to_path_buf(),
        source,
    };
    let mut bytes = Vec::with_capacity(HEADER_BYTES);
    std::fs::File::open(path)
        .map_err(io)?
        .take(HEADER_BYTES as u64)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    parse_header(&bytes, path).map(|(h, _)| h)
}

/// The header of `bytes` and the length of the statistics after it.
fn parse_header(bytes: &[u8], path: &Path) -> Result<(PartHeader, usize), PartFileError> {
    let fault = Fault {
        path,
        len: bytes.len(),
    };
    if bytes.len() < MAGIC.len() || &bytes[..MAGIC.len()] != MAGIC {
        return Err(fault.corrupt("no STRAHLPF magic at the start".into()));
    }
    let mut r = Reader { bytes, at: 8 };
    let header = "inside the header";
    let version = r.u32().ok_or_else(|| fault.truncated(header))?;
    if version != VERSION {
        return Err(fault.corrupt(format!(
            "version {version}, this strahl reads version {VERSION}"
        )));
    }
    let fingerprint = Fingerprint(r.u64().ok_or_else(|| fault.truncated(header))?);
    let mut fields = [0u32; 4];
    for f in &mut fields {
        *f = r.u32().ok_or_else(|| fault.truncated(header))?;
    }
    let [width, height, index, count] = fields;
    let split = match r.take(1).ok_or_else(|| fault.truncated(header))?[0] {
        0 => Split::Samples,
        1 => Split::Tiles,
        s => return Err(fault.corrupt(format!("split {s} (0 samples, 1 tiles)"))),
    };
    let part = Part::new(index, count, split).map_err(|e| fault.corrupt(e.to_string()))?;
    let tile_size = r.u32().ok_or_else(|| fault.truncated(header))?;
    let stats_len = r.u32().ok_or_else(|| fault.truncated(header))? as usize;
    let pixels = u64::from(width) * u64::from(height);
    if pixels == 0 || pixels > strahl_scene::MAX_PIXELS {
        return Err(fault.corrupt(format!(
            "{width}×{height} pixels is not between 1 and 2²⁸ pixels"
        )));
    }
    debug_assert_eq!(r.at, HEADER_BYTES);
    let header = PartHeader {
        part,
        width,
        height,
        tile_size,
        fingerprint,
    };
    Ok((header, stats_len))
}

/// The errors of reading the `len` bytes of the partial film at `path`.
struct Fault<'a> {
    path: &'a Path,
    len: usize,
}

impl Fault<'_> {
    fn corrupt(&self, what: String) -> PartFileError {
        PartFileError::Corrupt {
            path: self.path.to_path_buf(),
            what,
        }
    }

    fn truncated(&self, what: &str) -> PartFileError {
        PartFileError::Truncated {
            path: self.path.to_path_buf(),
            what: format!("{} bytes end {what}", self.len),
        }
    }
}

/// A cursor over a partial film's bytes.
struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

/// What [`Reader::varint`] found.
enum Varint {
    Value(u128),
    /// More than 128 bits.
    TooLong,
    /// The bytes ended inside it.
    End,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Option<&'a [u8]> {
        let out = self.bytes.get(self.at..self.at.checked_add(n)?)?;
        self.at += n;
        Some(out)
    }

    fn u32(&mut self) -> Option<u32> {
        self.take(4)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }

    fn u64(&mut self) -> Option<u64> {
        let b = self.take(8)?;
        Some(u64::from_le_bytes(b.try_into().ok()?))
    }

    /// A varint ending before byte `end`.
    fn varint(&mut self, end: usize) -> Varint {
        let mut v = 0u128;
        for shift in (0..).step_by(7) {
            if self.at >= end {
                return Varint::End;
            }
            let b = self.bytes[self.at];
            self.at += 1;
            if shift >= 128 || (shift > 121 && u128::from(b & 0x7f) >> (128 - shift) != 0) {
                return Varint::TooLong;
            }
            v |= u128::from(b & 0x7f) << shift;
            if b & 0x80 == 0 {
                return Varint::Value(v);
            }
        }
        Varint::TooLong
    }
}
