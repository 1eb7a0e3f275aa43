//! The instruction sets of the wide traversal's kernels, and their detection.

use std::sync::OnceLock;

use crate::simd::Avx2;

/// The instruction set of the [`Layout::Wide`](crate::Layout::Wide) traversal's node and leaf tests.
///
/// Every variant gives bit-identical hits and occlusion answers (tested on the same rays), so
/// the choice changes only the speed. [`Isa::detect`] picks the best one the CPU has when a
/// tree is built; the environment variable `STRAHL_BVH_ISA=scalar` forces [`Isa::Scalar`]
/// (for comparisons and tests), and [`Bvh::with_isa`](crate::Bvh::with_isa) chooses per tree.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Isa {
    /// Plain Rust, lane by lane; the compiler vectorises parts of it for the target's baseline
    /// (SSE2 on x86-64, NEON on AArch64). Runs everywhere.
    Scalar,
    /// AVX2: the eight boxes of a node in one 256-bit test, the four triangles of a leaf
    /// block in one 128-bit watertight test.
    Avx2,
}

impl Isa {
    /// The best instruction set this CPU runs, or [`Isa::Scalar`] if the environment variable
    /// `STRAHL_BVH_ISA` is `scalar` (read once per process).
    #[must_use]
    pub fn detect() -> Self {
        static BEST: OnceLock<Isa> = OnceLock::new();
        *BEST.get_or_init(|| {
            let forced = std::env::var("STRAHL_BVH_ISA").is_ok_and(|v| v == "scalar");
            if !forced && Self::Avx2.is_supported() {
                Self::Avx2
            } else {
                Self::Scalar
            }
        })
    }

    /// Whether this CPU runs it.
    #[must_use]
    pub fn is_supported(self) -> bool {
        match self {
            Self::Scalar => true,
            Self::Avx2 => Avx2::detect().is_some(),
        }
    }
}
