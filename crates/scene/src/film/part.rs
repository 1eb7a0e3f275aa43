//! Renders split into parts (see the film's module docs, "Parts").

use std::fmt;
use std::ops::Range;

/// How a render's work is dealt out to its parts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Split {
    /// Every part covers the whole image, part k of N taking pixel sample indices
    /// ⌊k·spp/N⌋ ≤ i < ⌊(k+1)·spp/N⌋ of every pixel, so the load balances by itself and
    /// stratified or low-discrepancy patterns stay whole. A renderer that decides per pixel
    /// how many samples to take (adaptive supersampling) deals out whole pixels instead:
    /// pixel j (row-major) to part j mod N.
    #[default]
    Samples,
    /// Part k of N renders tile t (row-major, of the renderer's tile size) where t mod N = k.
    Tiles,
}

impl Split {
    /// The name the command line and the partial-film files use: `samples` or `tiles`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Samples => "samples",
            Self::Tiles => "tiles",
        }
    }
}

/// Part `index` (0-based) of `count` of a render: which share of its samples a process
/// renders. Films of all N parts of the same render, added in any order, equal the film of
/// the whole render bit for bit ([`Film::add`](crate::Film::add)).
///
/// ```
/// use strahl_scene::{Part, Split};
///
/// let part = Part::new(1, 3, Split::Samples).unwrap();
/// assert_eq!(part.samples(16), 5..10);
/// assert!(part.has_tile(7) && part.has_pixel(7));
/// assert_eq!(Part::WHOLE.samples(16), 0..16);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Part {
    index: u32,
    count: u32,
    split: Split,
}

impl Default for Part {
    /// [`Part::WHOLE`].
    fn default() -> Self {
        Self::WHOLE
    }
}

/// A part whose index is not below its count, or a count of zero.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PartError {
    /// The index asked for.
    pub index: u32,
    /// The count asked for.
    pub count: u32,
}

impl fmt::Display for PartError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "part {}/{}: the index must be below the count, and the count at least 1",
            self.index, self.count
        )
    }
}

impl std::error::Error for PartError {}

impl Part {
    /// The whole render: part 0 of 1.
    pub const WHOLE: Self = Self {
        index: 0,
        count: 1,
        split: Split::Samples,
    };

    /// Part `index` of `count`, split by `split`.
    ///
    /// # Errors
    ///
    /// [`PartError`] unless `index < count`.
    pub fn new(index: u32, count: u32, split: Split) -> Result<Self, PartError> {
        if index < count {
            Ok(Self {
                index,
                count,
                split,
            })
        } else {
            Err(PartError { index, count })
        }
    }

    /// The part's index k, 0-based.
    #[must_use]
    pub fn index(self) -> u32 {
        self.index
    }

    /// The number of parts N.
    #[must_use]
    pub fn count(self) -> u32 {
        self.count
    }

    /// How the render is split.
    #[must_use]
    pub fn split(self) -> Split {
        self.split
    }

    /// Whether this is the whole render (one part).
    #[must_use]
    pub fn is_whole(self) -> bool {
        self.count == 1
    }

    /// The indices of each pixel's samples (of `spp`) this part renders: ⌊k·spp/N⌋ to
    /// ⌊(k+1)·spp/N⌋ when split by samples (empty for some parts if N > spp), all of them
    /// when split by tiles.
    #[must_use]
    pub fn samples(self, spp: u32) -> Range<u32> {
        match self.split {
            Split::Samples => {
                let at = |k: u32| (u64::from(k) * u64::from(spp) / u64::from(self.count)) as u32;
                at(self.index)..at(self.index + 1)
            }
            Split::Tiles => 0..spp,
        }
    }

    /// Whether this part renders tile `tile` (row-major): all tiles when split by samples,
    /// those with `tile mod N = k` when split by tiles.
    #[must_use]
    pub fn has_tile(self, tile: usize) -> bool {
        self.split == Split::Samples || tile % self.count as usize == self.index as usize
    }

    /// For renderers that take a pixel's samples together (adaptive supersampling), whether
    /// this part renders pixel `pixel` (row-major) of a tile it renders: when split by
    /// samples, those with `pixel mod N = k`; when split by tiles, all.
    #[must_use]
    pub fn has_pixel(self, pixel: usize) -> bool {
        self.split == Split::Tiles || pixel % self.count as usize == self.index as usize
    }
}
