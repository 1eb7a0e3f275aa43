//! Merging the parts of a render split across processes or machines: the partial films
//! ([`io::part`](crate::io::part)) of parts 0 … N−1 of one render, checked to belong
//! together and added in the order of their index, whatever order they are given in. Films
//! add exactly ([`scene::film`](crate::scene::film)), so the merged film equals the film of
//! one process rendering everything, bit for bit.
//!
//! ```
//! use strahl::io::part::{Fingerprint, PartialFilm};
//! use strahl::merge::merge_parts;
//! use strahl::scene::{Film, Part, Split};
//! use strahl::glam::Vec3;
//!
//! let part = |k: u32| {
//!     let mut film = Film::new(2, 1);
//!     film.add_sample(0, 0, Vec3::splat(k as f32));
//!     let part = Part::new(k, 2, Split::Samples).unwrap();
//!     let (tile_size, fingerprint, stats) = (16, Fingerprint(7), String::new());
//!     (format!("{k}.part").into(), PartialFilm { film, part, tile_size, fingerprint, stats })
//! };
//! let merged = merge_parts(vec![part(1), part(0)], false).unwrap();
//! assert_eq!(merged.film.mean(0, 0), Vec3::splat(0.5));
//! assert!(merged.missing.is_empty());
//! ```

use std::path::PathBuf;

use strahl_io::part::{Fingerprint, PartialFilm};
use strahl_scene::{Film, Split};
use thiserror::Error;

/// The merged film and what went into it.
#[derive(Clone, Debug)]
pub struct Merged {
    /// The sum of the parts' films.
    pub film: Film,
    /// The number of parts N of the render.
    pub count: u32,
    /// The indices of the parts merged, ascending.
    pub merged: Vec<u32>,
    /// The indices of the parts missing (empty unless `allow_missing`).
    pub missing: Vec<u32>,
    /// The render's fingerprint.
    pub fingerprint: Fingerprint,
    /// How the render was split.
    pub split: Split,
    /// Each merged part's file and statistics, in index order.
    pub parts: Vec<(PathBuf, String)>,
}

/// Why parts cannot be merged; each names the file at fault (or the parts missing).
#[derive(Debug, Error)]
pub enum MergeError {
    /// No parts were given.
    #[error("no parts to merge")]
    Empty,
    /// A part of another render, or of the same render split another way.
    #[error(
        "{}: not a part of the same render as {}: {what} {found}, there {expected}",
        path.display(),
        first.display()
    )]
    Mismatch {
        /// The part at fault.
        path: PathBuf,
        /// The part it was compared with (the lowest index).
        first: PathBuf,
        /// What differs: the fingerprint, the size, the part count, the split, the tile size.
        what: &'static str,
        /// Its value in `path`.
        found: String,
        /// Its value in `first`.
        expected: String,
    },
    /// Two files hold the same part.
    #[error("{}: part {index} of {count} again (also in {})", path.display(), other.display())]
    Duplicate {
        /// The second file holding it.
        path: PathBuf,
        /// The first.
        other: PathBuf,
        /// The part's index.
        index: u32,
        /// The part count.
        count: u32,
    },
    /// Parts are missing and `allow_missing` was not given.
    #[error("{} of {count} parts missing: {}", missing.len(), list(missing))]
    Missing {
        /// Their indices.
        missing: Vec<u32>,
        /// The part count.
        count: u32,
    },
}

/// At most 10 indices, then how many more.
fn list(missing: &[u32]) -> String {
    let mut s: Vec<String> = missing.iter().take(10).map(u32::to_string).collect();
    if missing.len() > 10 {
        s.push(format!("and {} more", missing.len() - 10));
    }
    s.join(", ")
}

/// Merges the parts `parts` (each with the file it came from, for the errors): all must share
/// the fingerprint, size, part count, split and tile size, and no index may come twice.
/// Without `allow_missing`, all N parts must be there.
///
/// # Errors
///
/// A [`MergeError`] naming the file at fault.
pub fn merge_parts(
    mut parts: Vec<(PathBuf, PartialFilm)>,
    allow_missing: bool,
) -> Result<Merged, MergeError> {
    parts.sort_by_key(|(_, p)| p.part.index());
    let Some((first, head)) = parts.first() else {
        return Err(MergeError::Empty);
    };
    let (first, head) = (first.clone(), head.clone());
    let count = head.part.count();
    let key = |p: &PartialFilm| {
        [
            ("fingerprint", p.fingerprint.to_string()),
            ("size", format!("{}×{}", p.film.width(), p.film.height())),
            ("part count", p.part.count().to_string()),
            ("split", p.part.split().name().to_string()),
            ("tile size", p.tile_size.to_string()),
        ]
    };
    let expected = key(&head);
    for (path, p) in &parts {
        for ((what, found), (_, want)) in key(p).into_iter().zip(&expected) {
            if found != *want {
                return Err(MergeError::Mismatch {
                    path: path.clone(),
                    first: first.clone(),
                    what,
                    found,
                    expected: want.clone(),
                });
            }
        }
    }
    for pair in parts.windows(2) {
        if pair[0].1.part.index() == pair[1].1.part.index() {
            return Err(MergeError::Duplicate {
                path: pair[1].0.clone(),
                other: pair[0].0.clone(),
                index: pair[1].1.part.index(),
                count,
            });
        }
    }
    let merged: Vec<u32> = parts.iter().map(|(_, p)| p.part.index()).collect();
    let missing: Vec<u32> = (0..count)
        .filter(|k| merged.binary_search(k).is_err())
        .collect();
    if !missing.is_empty() && !allow_missing {
        return Err(MergeError::Missing { missing, count });
    }
    let mut parts = parts.into_iter();
    let (path, p) = parts.next().unwrap_or((first, head));
    let mut film = p.film;
    let mut files = vec![(path, p.stats)];
    for (path, p) in parts {
        film.add(&p.film);
        files.push((path, p.stats));
    }
    Ok(Merged {
        film,
        count,
        merged,
        missing,
        fingerprint: p.fingerprint,
        split: p.part.split(),
        parts: files,
    })
}
