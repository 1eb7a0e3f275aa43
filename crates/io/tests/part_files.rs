//! Partial films: written and read back bit for bit (every value range of the sums), and
//! every kind of bad file refused with an error naming it.

use std::path::{Path, PathBuf};

use glam::Vec3;
use strahl_io::part::{
    Fingerprint, PartFileError, PartialFilm, decode_part, encode_part, read_part, write_part,
};
use strahl_scene::{Film, Part, PixelSums, SAMPLE_LIMIT, Split};

fn temp(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("strahl-part-{}-{name}", std::process::id()))
}

/// A 5 × 3 part with ordinary samples, special ones, untouched pixels and extreme sums.
fn sample_part() -> PartialFilm {
    let mut film = Film::new(5, 3);
    for k in 0..7 {
        film.add_sample(1, 0, Vec3::new(k as f32 * 0.37, -(k as f32) * 1e-7, 3e9));
    }
    film.add_sample(
        2,
        1,
        Vec3::new(f32::NAN, f32::INFINITY, -2.0 * SAMPLE_LIMIT),
    );
    let mut sums = film.pixel_sums().to_vec();
    sums[14] = PixelSums {
        sum: [i128::MIN, i128::MAX, -1],
        sum_sq: [u128::MAX, 0, 1 << 100],
        count: u32::MAX,
        special: 0x1ff,
    };
    PartialFilm {
        film: Film::from_pixel_sums(5, 3, sums).unwrap(),
        part: Part::new(2, 3, Split::Tiles).unwrap(),
        tile_size: 16,
        fingerprint: Fingerprint(0x0123_4567_89ab_cdef),
        stats: "{\"rays\": 12, \"note\": \"ü\"}".into(),
    }
}

fn error_of(bytes: &[u8]) -> PartFileError {
    decode_part(bytes, Path::new("bad.part")).unwrap_err()
}

#[test]
fn a_part_reads_back_bit_for_bit() {
    let part = sample_part();
    let path = temp("round-trip.part");
    write_part(&path, &part).unwrap();
    let back = read_part(&path).unwrap();
    std::fs::remove_file(&path).unwrap();
    assert_eq!(back, part);
    assert_eq!(back.film.pixel_sums(), part.film.pixel_sums());
    // An untouched pixel takes one byte.
    let empty = PartialFilm {
        film: Film::new(100, 10),
        ..sample_part()
    };
    let header = 8 + 4 + 8 + 16 + 1 + 4 + 4 + empty.stats.len();
    assert_eq!(encode_part(&empty).len(), header + 1000 + 8);
}

#[test]
fn truncated_files_are_refused_wherever_they_end() {
    let bytes = encode_part(&sample_part());
    for end in 0..bytes.len() {
        let e = error_of(&bytes[..end]);
        let message = e.to_string();
        assert!(message.starts_with("bad.part: "), "{message}");
        match end {
            0..=7 => assert!(
                matches!(e, PartFileError::Corrupt { .. }),
                "{end}: {message}"
            ),
            _ => assert!(
                matches!(
                    e,
                    PartFileError::Truncated { .. } | PartFileError::Corrupt { .. }
                ),
                "{end}: {message}"
            ),
        }
    }
    // Cut inside the pixels: truncated (or, where the cut lands after a complete pixel
    // record, the checksum no longer matches).
    let e = error_of(&bytes[..bytes.len() - 20]);
    assert!(
        e.to_string().contains("truncated") || e.to_string().contains("checksum"),
        "{e}"
    );
}

#[test]
fn damaged_files_are_refused() {
    let bytes = encode_part(&sample_part());
    // Every single flipped bit after the magic is caught (by a check or the checksum).
    for i in 8..bytes.len() {
        for bit in [0, 3, 7] {
            let mut b = bytes.clone();
            b[i] ^= 1 << bit;
            assert!(
                decode_part(&b, Path::new("x.part")).is_err(),
                "byte {i} bit {bit} went unnoticed"
            );
        }
    }
    let expect = |b: &[u8], text: &str| {
        let e = error_of(b);
        assert!(e.to_string().contains(text), "{e}, expected {text}");
    };
    expect(b"PNG not a part", "no STRAHLPF magic");
    let mut v2 = bytes.clone();
    v2[8] = 2;
    expect(&v2, "version 2, this strahl reads version 1");
    // A byte too many before a valid checksum (FNV-1a 64, computed here independently).
    let mut extra = bytes[..bytes.len() - 8].to_vec();
    extra.push(0);
    let fnv = extra.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)
    });
    extra.extend(fnv.to_le_bytes());
    expect(&extra, "1 bytes after the last pixel");
    // A header declaring 2²⁸ pixels in a small file: refused before allocating.
    let mut huge = bytes.clone();
    huge[20..28].copy_from_slice(&[0, 0x40, 0, 0, 0, 0x40, 0, 0]);
    expect(&huge, "before the 268435456 pixels of a 16384×16384 film");
    huge[20..28].copy_from_slice(&[0, 0, 1, 0, 0, 0, 1, 0]);
    expect(&huge, "65536×65536 pixels is not between 1 and 2²⁸ pixels");
    let mut split = bytes.clone();
    split[36] = 7;
    expect(&split, "split 7");
    let mut index = bytes.clone();
    index[28] = 3;
    expect(&index, "part 3/3");
}
