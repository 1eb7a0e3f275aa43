//! Poisson-disk point sets on the unit torus by true dart throwing.
//!
//! A Poisson-disk set is a uniform random point set conditioned on no two points being closer
//! than a radius r. Dart throwing draws uniform candidates and accepts one iff it is at least r
//! from every point accepted so far (Cook 1986, "Stochastic Sampling in Computer Graphics";
//! Dippé and Wold 1985). Distances are *toroidal*, measured on [0, 1)² with opposite edges
//! identified,
//!
//! d(a, b) = √(Δx² + Δy²), Δ = min(|a − b|, 1 − |a − b|) per axis,
//!
//! so the set tiles the plane periodically without clumps across tile edges, and any
//! Cranley–Patterson rotation x ↦ fract(x + o) of it is again a Poisson-disk set of the same
//! radius (the per-pixel shift of [`PixelPattern`](crate::PixelPattern)).
//!
//! # The radius rule
//!
//! n disks of diameter r fit on the unit torus at most at the density of hexagonal packing,
//! n·(√3/2)·r² ≤ 1, which gives the largest possible radius
//!
//! r_max = √(2 / (√3·n)).
//!
//! Random sequential addition jams well below that (at a covered fraction ≈ 0.547, i.e. near
//! r ≈ 0.78·r_max), so [`PoissonDisk::new`] starts at r = 0.75·r_max and draws candidates;
//! after 1000 consecutive rejected candidates it sets r ← 0.95·r and continues, keeping every
//! point accepted so far (they were at least the old radius apart, hence at least the new one).
//! This repeats until n points are accepted; the final r is [`PoissonDisk::min_distance`], the
//! radius every pair is guaranteed to respect. The result depends only on (n, seed).
//!
//! Candidate coordinates are multiples of 2⁻²⁴ (see [`Pcg32::next_f32`](crate::Pcg32::next_f32)),
//! which makes a toroidal shift by another multiple of 2⁻²⁴ exact in `f32`, so shifted sets
//! keep the minimum distance bit for bit.
//!
//! A uniform grid of cells no smaller than r makes each test O(1) (only the 3 × 3 neighbouring
//! cells can hold a point within r), so construction costs O(candidates).

use glam::Vec2;

use crate::hash::mix64;
use crate::rng::Pcg32;

/// Consecutive rejected candidates after which the radius shrinks.
const MAX_CONSECUTIVE_FAILURES: u32 = 1000;
/// The factor applied to the radius after too many consecutive failures.
const SHRINK: f32 = 0.95;
/// The starting radius as a fraction of the hexagonal-packing radius.
const START_FRACTION: f32 = 0.75;
/// Tag distinguishing the dart-throwing stream from other streams of the same seed.
const POISSON_TAG: u64 = 0x504f_4953_534f_4e31; // "POISSON1"

/// A set of exactly n points in [0, 1)² whose pairwise toroidal distances are all at least
/// [`min_distance`](Self::min_distance).
///
/// ```
/// use strahl_sampling::PoissonDisk;
///
/// let set = PoissonDisk::new(16, 1);
/// assert_eq!(set.points().len(), 16);
/// let p = set.points();
/// for i in 0..p.len() {
///     for j in 0..i {
///         assert!(PoissonDisk::toroidal_distance(p[i], p[j]) >= set.min_distance());
///     }
/// }
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct PoissonDisk {
    points: Vec<Vec2>,
    min_distance: f32,
}

/// Uniform grid over the unit torus with cells of side ≥ the current radius.
struct Grid {
    res: usize,
    cells: Vec<Vec<u32>>,
}

impl Grid {
    fn cell(&self, p: Vec2) -> (usize, usize) {
        let c = |x: f32| ((x * self.res as f32) as usize).min(self.res - 1);
        (c(p.x), c(p.y))
    }
}

impl PoissonDisk {
    /// Throws darts until `n` points are accepted, following the radius rule of the
    /// [module documentation](self). Deterministic for a given (`n`, `seed`).
    ///
    /// # Panics
    ///
    /// If `n == 0`.
    #[must_use]
    pub fn new(n: u32, seed: u64) -> Self {
        assert!(n > 0, "PoissonDisk::new: n must be positive");
        let mut rng = Pcg32::new(mix64(seed ^ POISSON_TAG), seed);
        let mut r = START_FRACTION * Self::max_radius(n);
        let mut points: Vec<Vec2> = Vec::with_capacity(n as usize);

        // Cells of side 1/res ≥ r stay valid as r shrinks. Below 3 cells per axis the 3 × 3
        // neighbourhood would wrap onto itself: test every point instead.
        let res = ((1.0 / r) as usize).clamp(1, 1024);
        let mut grid = (res >= 3).then(|| Grid {
            res,
            cells: vec![Vec::new(); res * res],
        });

        let mut failures = 0;
        while points.len() < n as usize {
            let c = Vec2::new(rng.next_f32(), rng.next_f32());
            let ok = match &grid {
                Some(g) => {
                    let (cx, cy) = g.cell(c);
                    let mut ok = true;
                    'cells: for dy in [g.res - 1, 0, 1] {
                        for dx in [g.res - 1, 0, 1] {
                            let cell = ((cy + dy) % g.res) * g.res + (cx + dx) % g.res;
                            for &i in &g.cells[cell] {
                                if Self::toroidal_distance(c, points[i as usize]) < r {
                                    ok = false;
                                    break 'cells;
                                }
                            }
                        }
                    }
                    ok
                }
                None => points.iter().all(|&p| Self::toroidal_distance(c, p) >= r),
            };
            if ok {
                if let Some(g) = &mut grid {
                    let (cx, cy) = g.cell(c);
                    g.cells[cy * g.res + cx].push(points.len() as u32);
                }
                points.push(c);
                failures = 0;
            } else {
                failures += 1;
                if failures == MAX_CONSECUTIVE_FAILURES {
                    r *= SHRINK;
                    failures = 0;
                }
            }
        }
        Self {
            points,
            min_distance: r,
        }
    }

    /// The hexagonal-packing radius r_max = √(2 / (√3·n)): no n points on the unit torus can
    /// all be farther apart than this.
    ///
    /// # Panics
    ///
    /// If `n == 0`.
    #[must_use]
    pub fn max_radius(n: u32) -> f32 {
        assert!(n > 0, "PoissonDisk::max_radius: n must be positive");
        (2.0 / (3.0f32.sqrt() * n as f32)).sqrt()
    }

    /// The points, each in [0, 1)² and a multiple of 2⁻²⁴ in each coordinate.
    #[must_use]
    #[inline]
    pub fn points(&self) -> &[Vec2] {
        &self.points
    }

    /// The radius r guaranteed by construction: every pair of points is at least r apart in
    /// toroidal distance. For n = 1 there is no pair and r is the starting radius.
    #[must_use]
    #[inline]
    pub fn min_distance(&self) -> f32 {
        self.min_distance
    }

    /// The distance between `a` and `b` on the unit torus (both in [0, 1)²):
    /// √(Δx² + Δy²) with Δ = min(|a − b|, 1 − |a − b|) per axis.
    #[must_use]
    #[inline]
    pub fn toroidal_distance(a: Vec2, b: Vec2) -> f32 {
        let d = (a - b).abs();
        let d = d.min(Vec2::ONE - d);
        d.length()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_point() {
        let set = PoissonDisk::new(1, 0);
        assert_eq!(set.points().len(), 1);
        assert_eq!(
            set.min_distance(),
            START_FRACTION * PoissonDisk::max_radius(1)
        );
    }

    #[test]
    fn toroidal_distance_wraps() {
        let a = Vec2::new(0.05, 0.5);
        let b = Vec2::new(0.95, 0.5);
        assert!((PoissonDisk::toroidal_distance(a, b) - 0.1).abs() < 1e-6);
    }
}
