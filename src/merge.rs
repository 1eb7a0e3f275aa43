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
    /// Each merged part's file and statistics, in the order they were added (index order
    /// through [`merge_parts`] and `strahl merge`).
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

/// Merges parts one at a time, so that only the sum and one part are in memory: each part
/// [`Merger::add`]ed is checked against the first and added; [`Merger::finish`] checks that
/// none is missing. Integer sums make the result independent of the order of the parts, but
/// [`merge_parts`] (and `strahl merge`) add them in the order of their index anyway.
#[derive(Debug, Default)]
pub struct Merger {
    /// The first part's file and what every other part must match.
    first: Option<(PathBuf, Header)>,
    film: Option<Film>,
    /// Each index merged, with its file.
    seen: Vec<(u32, PathBuf)>,
    stats: Vec<(PathBuf, String)>,
}

/// What the parts of one render share.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Header {
    fingerprint: Fingerprint,
    size: (u32, u32),
    count: u32,
    split: Split,
    tile_size: u32,
}

impl Header {
    fn of(p: &PartialFilm) -> Self {
        Self {
            fingerprint: p.fingerprint,
            size: (p.film.width(), p.film.height()),
            count: p.part.count(),
            split: p.part.split(),
            tile_size: p.tile_size,
        }
    }

    /// The fields by name, as the errors show them.
    fn fields(&self) -> [(&'static str, String); 5] {
        [
            ("fingerprint", self.fingerprint.to_string()),
            ("size", format!("{}×{}", self.size.0, self.size.1)),
            ("part count", self.count.to_string()),
            ("split", self.split.name().to_string()),
            ("tile size", self.tile_size.to_string()),
        ]
    }
}

impl Merger {
    /// No parts yet.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Checks part `p` (from file `path`) against the first part added and adds its film.
    ///
    /// # Errors
    ///
    /// [`MergeError::Mismatch`] for a part of another render (or split otherwise),
    /// [`MergeError::Duplicate`] for an index added before.
    pub fn add(&mut self, path: PathBuf, p: PartialFilm) -> Result<(), MergeError> {
        let header = Header::of(&p);
        if let Some((first, head)) = &self.first {
            for ((what, found), (_, expected)) in header.fields().into_iter().zip(head.fields()) {
                if found != expected {
                    return Err(MergeError::Mismatch {
                        path,
                        first: first.clone(),
                        what,
                        found,
                        expected,
                    });
                }
            }
        }
        let index = p.part.index();
        if let Some((_, other)) = self.seen.iter().find(|(k, _)| *k == index) {
            return Err(MergeError::Duplicate {
                path,
                other: other.clone(),
                index,
                count: header.count,
            });
        }
        self.seen.push((index, path.clone()));
        self.stats.push((path.clone(), p.stats));
        match &mut self.film {
            Some(film) => film.add(&p.film),
            None => self.film = Some(p.film),
        }
        self.first.get_or_insert((path, header));
        Ok(())
    }

    /// The merged film.
    ///
    /// # Errors
    ///
    /// [`MergeError::Empty`] if no part was added, [`MergeError::Missing`] if parts are
    /// missing and `allow_missing` is false.
    pub fn finish(self, allow_missing: bool) -> Result<Merged, MergeError> {
        let (Some((_, head)), Some(film)) = (self.first, self.film) else {
            return Err(MergeError::Empty);
        };
        let count = head.count;
        let mut merged: Vec<u32> = self.seen.iter().map(|(k, _)| *k).collect();
        merged.sort_unstable();
        let missing: Vec<u32> = (0..count)
            .filter(|k| merged.binary_search(k).is_err())
            .collect();
        if !missing.is_empty() && !allow_missing {
            return Err(MergeError::Missing { missing, count });
        }
        Ok(Merged {
            film,
            count,
            merged,
            missing,
            fingerprint: head.fingerprint,
            split: head.split,
            parts: self.stats,
        })
    }
}

/// Merges the parts `parts` (each with the file it came from, for the errors), in the order
/// of their index: all must share the fingerprint, size, part count, split and tile size, and
/// no index may come twice. Without `allow_missing`, all N parts must be there.
///
/// # Errors
///
/// A [`MergeError`] naming the file at fault.
pub fn merge_parts(
    mut parts: Vec<(PathBuf, PartialFilm)>,
    allow_missing: bool,
) -> Result<Merged, MergeError> {
    parts.sort_by_key(|(_, p)| p.part.index());
    let mut merger = Merger::new();
    for (path, p) in parts {
        merger.add(path, p)?;
    }
    merger.finish(allow_missing)
}
