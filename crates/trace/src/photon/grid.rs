//! A hash grid over one pass's photons (Teschner et al., "Optimized Spatial Hashing for
//! Collision Detection of Deformable Objects", VMV 2003), cells as wide as the largest
//! radius; documented on the public [`photon`](crate::photon) module.

use glam::{IVec3, Vec3};

use super::walk::Photon;

/// The photons by cell: bucket b holds `photons[start[b]..start[b + 1]]` (with their indices
/// in the pass, `index`), in the order they were shot (a stable counting sort), side by side
/// in memory for the gathering.
pub(crate) struct Grid {
    cell: f32,
    mask: usize,
    start: Vec<u32>,
    photons: Vec<Photon>,
    index: Vec<u32>,
}

/// The bucket of cell `c` (the primes of Teschner et al.).
fn bucket(c: IVec3, mask: usize) -> usize {
    let h = (c.x as u32).wrapping_mul(73_856_093)
        ^ (c.y as u32).wrapping_mul(19_349_663)
        ^ (c.z as u32).wrapping_mul(83_492_791);
    h as usize & mask
}

impl Grid {
    /// An empty grid, to be [`Grid::build`] each pass (its memory is kept).
    pub(crate) fn new() -> Self {
        Self {
            cell: 1.0,
            mask: 0,
            start: Vec::new(),
            photons: Vec::new(),
            index: Vec::new(),
        }
    }

    /// The grid of `photons` with cells of side `cell` (> 0).
    pub(crate) fn build(&mut self, photons: &[Photon], cell: f32) {
        debug_assert!(cell > 0.0);
        let buckets = (2 * photons.len()).next_power_of_two().max(1);
        let mask = buckets - 1;
        let keys: Vec<u32> = photons
            .iter()
            .map(|p| bucket(Self::cell_of(p.point, cell), mask) as u32)
            .collect();
        self.start.clear();
        self.start.resize(buckets + 1, 0);
        for &k in &keys {
            self.start[k as usize + 1] += 1;
        }
        for b in 0..buckets {
            self.start[b + 1] += self.start[b];
        }
        let mut fill = self.start[..buckets].to_vec();
        self.photons.clear();
        self.photons.resize(
            photons.len(),
            Photon {
                point: Vec3::ZERO,
                from: Vec3::ZERO,
                flux: Vec3::ZERO,
                primitive: 0,
                bounces: 0,
                light: super::walk::LightKind::Area,
            },
        );
        self.index.clear();
        self.index.resize(photons.len(), 0);
        for (i, (p, &k)) in photons.iter().zip(&keys).enumerate() {
            let at = fill[k as usize] as usize;
            self.photons[at] = *p;
            self.index[at] = i as u32;
            fill[k as usize] += 1;
        }
        self.cell = cell;
        self.mask = mask;
    }

    /// The photons, bucket by bucket.
    pub(crate) fn photons(&self) -> &[Photon] {
        &self.photons
    }

    fn cell_of(p: Vec3, cell: f32) -> IVec3 {
        (p / cell).floor().as_ivec3()
    }

    /// Calls `f` with every photon (and its index in the pass) in the cells the ball of
    /// radius `r` around `p` touches, each bucket once, in an order that depends on the cell
    /// side (sums that must not, sort by the index).
    pub(crate) fn visit(&self, p: Vec3, r: f32, mut f: impl FnMut(u32, &Photon)) {
        let lo = Self::cell_of(p - r, self.cell);
        let hi = Self::cell_of(p + r, self.cell);
        let span = (hi - lo + 1).max(IVec3::ONE).as_uvec3();
        let mut bucket_of = (lo.z..=hi.z).flat_map(|z| {
            (lo.y..=hi.y).flat_map(move |y| (lo.x..=hi.x).map(move |x| IVec3::new(x, y, z)))
        });
        let mut run = |b: usize| {
            let (s, e) = (self.start[b] as usize, self.start[b + 1] as usize);
            for (i, photon) in self.index[s..e].iter().zip(&self.photons[s..e]) {
                f(*i, photon);
            }
        };
        if span.x * span.y * span.z <= 27 {
            // The common case (r up to the cell side): at most 27 cells, deduplicated on
            // the stack.
            let mut seen = [usize::MAX; 27];
            let mut n = 0;
            for c in bucket_of.by_ref() {
                let b = bucket(c, self.mask);
                if !seen[..n].contains(&b) {
                    seen[n] = b;
                    n += 1;
                    run(b);
                }
            }
        } else {
            // A pixel whose radius is still far above the cell side: its buckets sorted.
            let mut seen: Vec<usize> = bucket_of.map(|c| bucket(c, self.mask)).collect();
            seen.sort_unstable();
            seen.dedup();
            for b in seen {
                run(b);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every photon within r of a point is visited, checked against brute force.
    #[test]
    fn finds_what_brute_force_finds() {
        let mut rng = strahl_sampling::Pcg32::new(7, 11);
        let photons: Vec<Photon> = (0..5000)
            .map(|_| Photon {
                point: Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 10.0 - 5.0,
                from: Vec3::Y,
                flux: Vec3::ONE,
                primitive: 0,
                bounces: 0,
                light: crate::photon::LightKind::Area,
            })
            .collect();
        let mut grid = Grid::new();
        for k in 0..400 {
            // Radii below, at and far above the cell side.
            let (cell, r) = if k % 2 == 0 { (0.7, 0.7) } else { (0.3, 1.9) };
            grid.build(&photons, cell);
            let p = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 10.0 - 5.0;
            let key = |q: &Photon| {
                (
                    q.point.x.to_bits(),
                    q.point.y.to_bits(),
                    q.point.z.to_bits(),
                )
            };
            let mut found = Vec::new();
            grid.visit(p, r, |_, q| {
                if q.point.distance_squared(p) < r * r {
                    found.push(key(q));
                }
            });
            found.sort_unstable();
            let mut brute: Vec<_> = photons
                .iter()
                .filter(|q| q.point.distance_squared(p) < r * r)
                .map(key)
                .collect();
            brute.sort_unstable();
            assert_eq!(found, brute);
        }
    }
}
