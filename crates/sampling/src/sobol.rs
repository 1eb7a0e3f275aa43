//! Owen-scrambled Sobol' points, padded per dimension: a low-discrepancy sampler whose every
//! value is a pure function of (pixel, sample index, dimension, seed).
//!
//! **Sobol'.** Sample a of Sobol' dimension j is the binary fraction x = Σ_k a_k c_{j,k}, the
//! XOR of the columns c_{j,k} of generator matrix C_j selected by the bits a_k of a (Sobol' 1967).
//! Dimension 0 is the van der Corput sequence (C₀ = identity: x is a's bits reversed);
//! dimension 1 has the primitive polynomial x + 1, whose direction numbers obey
//! v_k = v_{k−1} ⊕ (v_{k−1} ≫ 1) from v₀ = ½ (the Pascal matrix mod 2). Together they form a
//! (0, 2)-sequence in base 2: every aligned block of 2ᵐ points is a (0, m, 2)-net, one point in
//! each of the 2ᵐ boxes [i/2ᵃ, (i+1)/2ᵃ) × [j/2ᵇ, (j+1)/2ᵇ) with a + b = m.
//!
//! **Owen scrambling.** Each coordinate's bits are flipped, bit k by a random function of
//! the bits above it (nested uniform scrambling; Owen 1995). That keeps every net a net and
//! makes each point uniform on [0, 1)². It is evaluated as Burley's hash (B. Burley,
//! "Practical Hash-based Owen Scrambling", JCGT 9(4), 2020; pbrt-v4's `FastOwenScrambler`):
//! on the bit-reversed value, multiplication by an even constant and by an odd one, addition
//! and XOR only carry from lower to higher bits, so after reversing back bit k depends only
//! on the original bits above it — the nested structure exactly.
//!
//! **Padding.** The renderer's dimensions (film position, lens, time, light choice, light
//! point, BRDF, …) are not the Sobol' dimensions 0, 1, 2, …, which lose quality in pairs far
//! out; each requested dimension d takes the first two Sobol' dimensions again (pbrt-v4's
//! `PaddedSobolSampler`), with its own scramble and its own random permutation π_d of the
//! pixel's n sample indices (Kensler's hash-based [`permutation_element`]), so that the
//! points of different dimensions are uncorrelated while each dimension's n points stay a
//! scrambled (0, m, 2)-net when n = 2ᵐ (a stratified prefix of the sequence otherwise):
//!
//! u_d(p, i) = scramble_h(Sobol'(π_d(i))),  h = hash(p, d, seed).
//!
//! π_d is itself a nested uniform shuffle when n is a power of two (an Owen scramble of the
//! index, Burley 2020 §4), Kensler's permutation otherwise.
//!
//! An index at or beyond n (adaptive supersampling's extra samples) is used without the
//! permutation. Only the top 24 bits of a coordinate are kept (an `f32` in [0, 1), a
//! multiple of 2⁻²⁴); the net property holds to m = 24.
//!
//! Ahmed and Wonka's z-ordered variant (pbrt-v4's `ZSobolSampler`, "Screen-Space Blue-Noise
//! Diffusion of Monte Carlo Sampling Error via Hierarchical Ordering of Pixels", 2020), which
//! also spreads the error between pixels as blue noise, has the same per-pixel point sets and
//! so the same mean squared error; it is not implemented.

use glam::{UVec2, Vec2};

use crate::hash::mix64;

/// Tag distinguishing the Sobol' scrambles from the other streams of a pixel.
const SOBOL_TAG: u64 = 0x534f_424f_4c32_5344; // "SOBOL2SD"

/// 2⁶⁴/φ.
const GOLDEN: u64 = 0x9e37_79b9_7f4a_7c15;

/// 2⁻²⁴.
const UNIT: f32 = 1.0 / (1u32 << 24) as f32;

/// The generator matrix of Sobol' dimension 1, column k as a 32-bit fraction.
const C1: [u32; 32] = {
    let mut c = [0u32; 32];
    c[0] = 1 << 31;
    let mut k = 1;
    while k < 32 {
        c[k] = c[k - 1] ^ (c[k - 1] >> 1);
        k += 1;
    }
    c
};

/// Dimension 1 bit-reversed, a byte of the index at a time: `C1_REVERSED[b][v]` is the XOR
/// of the reversed columns 8b + k for the set bits k of v.
static C1_REVERSED: [[u32; 256]; 4] = {
    let mut t = [[0u32; 256]; 4];
    let mut b = 0;
    while b < 4 {
        let mut v = 0;
        while v < 256 {
            let mut x = 0u32;
            let mut k = 0;
            while k < 8 {
                if (v >> k) & 1 == 1 {
                    x ^= C1[8 * b + k].reverse_bits();
                }
                k += 1;
            }
            t[b][v] = x;
            v += 1;
        }
        b += 1;
    }
    t
};

/// Sample `a` of Sobol' dimension 1 with its bits reversed.
#[inline]
fn sobol_1_reversed(a: u32) -> u32 {
    let t = &C1_REVERSED;
    t[0][(a & 0xff) as usize]
        ^ t[1][(a >> 8 & 0xff) as usize]
        ^ t[2][(a >> 16 & 0xff) as usize]
        ^ t[3][(a >> 24) as usize]
}

/// Sample `a` of Sobol' dimensions 0 and 1, unscrambled, as 32-bit fractions.
///
/// ```
/// use strahl_sampling::sobol::sobol_2d;
/// // The first points: (0, 0), (½, ½), (¼, ¾), (¾, ¼).
/// let half = 1u32 << 31;
/// assert_eq!(sobol_2d(1), (half, half));
/// assert_eq!(sobol_2d(2), (half >> 1, half | half >> 1));
/// assert_eq!(sobol_2d(3), (half | half >> 1, half >> 1));
/// ```
#[must_use]
#[inline]
pub fn sobol_2d(a: u32) -> (u32, u32) {
    (a.reverse_bits(), sobol_1_reversed(a).reverse_bits())
}

/// Burley's hash on a bit-reversed value: every step carries only from lower to higher bits.
#[inline]
fn laine_karras(mut x: u32, seed: u32) -> u32 {
    x ^= x.wrapping_mul(0x3d20_adea);
    x = x.wrapping_add(seed);
    x = x.wrapping_mul((seed >> 16) | 1);
    x ^= x.wrapping_mul(0x0552_6c56);
    x ^= x.wrapping_mul(0x53a2_2864);
    x
}

/// Nested uniform (Owen) scrambling of the 32-bit fraction `v` selected by `seed`: bit k of
/// the result is bit k of `v` flipped by a hash of `seed` and the bits of `v` above k
/// (Burley 2020). A bijection; values that share their top j bits map to values that share
/// their top j bits.
#[must_use]
#[inline]
pub fn owen_scramble(v: u32, seed: u32) -> u32 {
    laine_karras(v.reverse_bits(), seed).reverse_bits()
}

/// Element `i` of a pseudo-random permutation of 0..n selected by `seed`: Kensler's
/// hash-based permutation ("Correlated Multi-Jittered Sampling", Pixar 2013, §3), by cycle
/// walking over the next power of two.
///
/// # Panics
/// If `i >= n` (in debug builds; in release builds the result is then unspecified).
#[must_use]
pub fn permutation_element(mut i: u32, n: u32, seed: u32) -> u32 {
    debug_assert!(i < n, "permutation_element: {i} is not below {n}");
    let p = seed;
    let mut w = n.wrapping_sub(1);
    w |= w >> 1;
    w |= w >> 2;
    w |= w >> 4;
    w |= w >> 8;
    w |= w >> 16;
    loop {
        i ^= p;
        i = i.wrapping_mul(0xe170_893d);
        i ^= p >> 16;
        i ^= (i & w) >> 4;
        i ^= p >> 8;
        i = i.wrapping_mul(0x0929_eb3f);
        i ^= p >> 23;
        i ^= (i & w) >> 1;
        i = i.wrapping_mul(1 | (p >> 27));
        i = i.wrapping_mul(0x6935_fa69);
        i ^= (i & w) >> 11;
        i = i.wrapping_mul(0x74dc_b303);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0x9e50_1cc3);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0xc860_a3df);
        i &= w;
        i ^= i >> 5;
        if i < n {
            return (i.wrapping_add(p)) % n;
        }
    }
}

/// The top 24 bits of a 32-bit fraction as an `f32` in [0, 1).
#[inline]
fn to_unit(v: u32) -> f32 {
    (v >> 8) as f32 * UNIT
}

/// One pixel's padded Sobol' sampler: n points per dimension, each dimension with its own
/// index permutation and scrambles (see the [module docs](self)). Cheap to make (two
/// hashes); every value is a pure function of (pixel, seed, n, index, dimension).
///
/// ```
/// use glam::UVec2;
/// use strahl_sampling::sobol::SobolPixel;
///
/// // 4 points of one pixel: one in each quarter of the square, one in each column of
/// // quarters.
/// let s = SobolPixel::new(UVec2::new(3, 5), 4, 7);
/// let p: Vec<_> = (0..4).map(|i| s.sample_2d(i, 0)).collect();
/// for q in 0..4 {
///     let (x, y) = ((q & 1) as f32 * 0.5, (q >> 1) as f32 * 0.5);
///     let inside = |v: &glam::Vec2| v.x >= x && v.x < x + 0.5 && v.y >= y && v.y < y + 0.5;
///     assert_eq!(p.iter().filter(|v| inside(v)).count(), 1);
///     assert_eq!(p.iter().filter(|v| (v.x * 4.0) as usize == q).count(), 1);
/// }
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SobolPixel {
    key: u64,
    n: u32,
}

impl SobolPixel {
    /// The sampler of `pixel` with `n` points per dimension and `seed`.
    #[must_use]
    #[inline]
    pub fn new(pixel: UVec2, n: u32, seed: u64) -> Self {
        let bits = u64::from(pixel.x) | u64::from(pixel.y) << 32;
        let key =
            mix64(mix64(bits.wrapping_add(seed.wrapping_mul(GOLDEN ^ SOBOL_TAG))) ^ SOBOL_TAG);
        Self { key, n }
    }

    /// The points per dimension.
    #[must_use]
    #[inline]
    pub fn points(&self) -> u32 {
        self.n
    }

    /// The same pixel's sampler with `n` points per dimension (as [`SobolPixel::new`] with
    /// `n`, without hashing the pixel again).
    #[must_use]
    #[inline]
    pub fn with_points(self, n: u32) -> Self {
        Self { n, ..self }
    }

    /// The permuted index of `index` in `dimension` and the dimension's two scramble seeds.
    #[inline]
    fn index(&self, index: u32, dimension: u32) -> (u32, u32, u32) {
        let d = u64::from(dimension);
        let h = mix64(self.key.wrapping_add((2 * d + 1).wrapping_mul(GOLDEN)));
        let g = mix64(self.key.wrapping_add((2 * d + 2).wrapping_mul(GOLDEN)));
        let (shuffle, sx, sy) = (h as u32, (h >> 32) as u32, g as u32);
        let n = self.n;
        let a = if index >= n {
            index
        } else if n.is_power_of_two() {
            // A nested uniform shuffle (Burley 2020, §4): an Owen scramble of the index, whose
            // low bits then depend on the high ones.
            owen_scramble(index, shuffle) & (n - 1)
        } else {
            permutation_element(index, n, shuffle)
        };
        (a, sx, sy)
    }

    /// Point `index` of `dimension` in [0, 1)²: the Owen-scrambled Sobol' point (dimensions 0
    /// and 1) of the permuted index. The n points of one dimension form a scrambled
    /// (0, m, 2)-net when n = 2ᵐ.
    #[must_use]
    #[inline]
    pub fn sample_2d(&self, index: u32, dimension: u32) -> Vec2 {
        let (a, sx, sy) = self.index(index, dimension);
        // Scrambled in the reversed domain, where dimension 0 is the index itself.
        let x = laine_karras(a, sx).reverse_bits();
        let y = laine_karras(sobol_1_reversed(a), sy).reverse_bits();
        Vec2::new(to_unit(x), to_unit(y))
    }

    /// The 1-D analogue of [`SobolPixel::sample_2d`]: the scrambled van der Corput point of
    /// the permuted index (the n values of one dimension fall one in each interval
    /// [k/n, (k+1)/n) when n is a power of two).
    #[must_use]
    #[inline]
    pub fn sample_1d(&self, index: u32, dimension: u32) -> f32 {
        let (a, sx, _) = self.index(index, dimension);
        to_unit(laine_karras(a, sx).reverse_bits())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Whether the points (as 32-bit fractions) form a (0, m, 2)-net: every box of 2ᵃ × 2ᵇ
    /// with a + b = m holds exactly one.
    fn is_net(points: &[(u32, u32)], m: u32) -> bool {
        (0..=m).all(|a| {
            let b = m - a;
            let mut seen = vec![false; 1 << m];
            points.iter().all(|&(x, y)| {
                let cell = ((x.checked_shr(32 - a).unwrap_or(0)) << b
                    | y.checked_shr(32 - b).unwrap_or(0)) as usize;
                !std::mem::replace(&mut seen[cell], true)
            })
        })
    }

    #[test]
    fn unscrambled_blocks_are_nets() {
        for m in 0..=12u32 {
            for block in [0u32, 1, 5] {
                let pts: Vec<_> = (block << m..(block + 1) << m).map(sobol_2d).collect();
                // The table-driven dimension 1 against the plain XOR of columns.
                for a in block << m..(block + 1) << m {
                    let y = (0..32)
                        .filter(|k| a >> k & 1 == 1)
                        .fold(0, |y, k| y ^ C1[k]);
                    assert_eq!(sobol_2d(a).1, y);
                }
                assert!(is_net(&pts, m), "m {m} block {block}");
            }
        }
    }

    #[test]
    fn scrambling_keeps_the_net() {
        for m in [1u32, 4, 7, 10] {
            for seed in [0u32, 1, 0xdead_beef, 0x1234_5678] {
                let pts: Vec<_> = (0..1u32 << m)
                    .map(sobol_2d)
                    .map(|(x, y)| (owen_scramble(x, seed), owen_scramble(y, !seed)))
                    .collect();
                assert!(is_net(&pts, m), "m {m} seed {seed:#x}");
            }
        }
    }

    #[test]
    fn scrambling_is_nested() {
        let mut rng = crate::Pcg32::new(3, 4);
        for _ in 0..10_000 {
            let (v, seed, j) = (rng.next_u32(), rng.next_u32(), rng.next_u32() % 32);
            // Another value with the same top j bits.
            let keep = u32::MAX.checked_shl(32 - j).unwrap_or(0);
            let w = (v & keep) | (rng.next_u32() & !keep);
            let (a, b) = (owen_scramble(v, seed), owen_scramble(w, seed));
            assert_eq!(a & keep, b & keep);
            if j < 32 && (v ^ w) >> (31 - j) & 1 == 1 {
                // The first differing bit stays different.
                assert_eq!((a ^ b) >> (31 - j) & 1, 1);
            }
        }
    }

    /// The n points of each (pixel, dimension), for n = 2ᵐ, are a (0, m, 2)-net after the
    /// shuffle and the scrambles (read back from the f32 values: exact, m ≤ 24), and the 1-D
    /// values one per interval of length 1/n.
    #[test]
    fn pixel_points_are_nets() {
        for m in [0u32, 1, 2, 5, 8, 10] {
            let n = 1u32 << m;
            for (pixel, seed) in [(UVec2::new(0, 0), 0u64), (UVec2::new(17, 3), 99)] {
                let s = SobolPixel::new(pixel, n, seed);
                for d in [0u32, 1, 7, 1000] {
                    let frac = |v: f32| (v * (1u64 << 32) as f32) as u64 as u32;
                    let pts: Vec<_> = (0..n)
                        .map(|i| s.sample_2d(i, d))
                        .map(|p| (frac(p.x), frac(p.y)))
                        .collect();
                    assert!(is_net(&pts, m), "m {m} pixel {pixel} dimension {d}");
                    let mut seen = vec![false; n as usize];
                    for i in 0..n {
                        let k = (s.sample_1d(i, d) * n as f32) as usize;
                        assert!(!std::mem::replace(&mut seen[k], true));
                    }
                }
            }
        }
    }

    /// A value depends on (pixel, seed, n, index, dimension) alone: computing in another
    /// order, or from another instance, gives the same bits; other coordinates differ.
    #[test]
    fn with_points_is_new() {
        let a = SobolPixel::new(UVec2::new(9, 2), 8, 4);
        assert_eq!(a.with_points(32), SobolPixel::new(UVec2::new(9, 2), 32, 4));
    }

    #[test]
    fn values_are_pure() {
        let a = SobolPixel::new(UVec2::new(5, 6), 16, 3);
        let forward: Vec<_> = (0..16).map(|i| a.sample_2d(i, 4)).collect();
        let b = SobolPixel::new(UVec2::new(5, 6), 16, 3);
        for i in (0..16).rev() {
            assert_eq!(b.sample_2d(i, 4), forward[i as usize]);
        }
        assert_ne!(
            SobolPixel::new(UVec2::new(6, 5), 16, 3).sample_2d(0, 4),
            forward[0]
        );
        assert_ne!(
            SobolPixel::new(UVec2::new(5, 6), 16, 4).sample_2d(0, 4),
            forward[0]
        );
        assert_ne!(a.sample_2d(0, 5), forward[0]);
    }

    /// Different dimensions of the same samples are uncorrelated: over 64 pixels × 256
    /// points, the correlation of x between dimensions 0 and 1 (and of the 1-D values) is
    /// within 4.5 standard errors of 0 (1/√N for independent uniform pairs).
    #[test]
    fn dimensions_are_uncorrelated() {
        let (mut c2, mut c1, mut count) = (0.0f64, 0.0f64, 0.0f64);
        for p in 0..64u32 {
            let s = SobolPixel::new(UVec2::new(p % 8, p / 8), 256, 1);
            for i in 0..256 {
                let (a, b) = (s.sample_2d(i, 0), s.sample_2d(i, 1));
                c2 += f64::from(a.x - 0.5) * f64::from(b.x - 0.5) * 12.0;
                c1 +=
                    f64::from(s.sample_1d(i, 2) - 0.5) * f64::from(s.sample_1d(i, 3) - 0.5) * 12.0;
                count += 1.0;
            }
        }
        for c in [c2, c1] {
            assert!((c / count).abs() < 4.5 / count.sqrt(), "{}", c / count);
        }
    }

    #[test]
    fn permutation_is_a_permutation() {
        for n in [1u32, 2, 3, 7, 16, 100, 256, 1000] {
            for salt in [0u32, 1, 0xdead_beef, 12345] {
                let mut seen = vec![false; n as usize];
                for i in 0..n {
                    let j = permutation_element(i, n, salt) as usize;
                    assert!(!seen[j], "n {n} salt {salt}: {j} twice");
                    seen[j] = true;
                }
            }
        }
    }
}
