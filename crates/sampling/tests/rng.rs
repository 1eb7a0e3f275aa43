//! PCG32 against the reference implementation, jump-ahead, and the determinism contract of
//! the pixel sampler.

use std::collections::HashSet;

use glam::UVec2;
use strahl_sampling::{Pcg32, PixelSampler, sample_1d};

/// First outputs of the reference pcg-c-basic for `pcg32_srandom_r(&rng, 42, 54)`, the
/// library's demo. Reproduced independently with a 15-line Python transcription of
/// `pcg32_srandom_r` / `pcg32_random_r` (state = 0; inc = 2·54 + 1; step; state += 42; step;
/// output = rotr32(((old ≫ 18) ⊕ old) ≫ 27, old ≫ 59)), which printed exactly these values.
const REFERENCE_42_54: [u32; 6] = [
    0xa15c_02b7,
    0x7b47_f409,
    0xba1d_3330,
    0x83d2_f293,
    0xbfa4_784b,
    0xcbed_606e,
];

#[test]
fn matches_reference_implementation() {
    let mut rng = Pcg32::new(42, 54);
    for expected in REFERENCE_42_54 {
        assert_eq!(rng.next_u32(), expected);
    }
    // Same Python script: pcg32_srandom_r(0x0123456789abcdef, 7).
    let mut rng = Pcg32::new(0x0123_4567_89ab_cdef, 7);
    for expected in [0x2fb5_6224, 0x9dc4_7cce, 0x09ff_4a6b, 0x3918_d282] {
        assert_eq!(rng.next_u32(), expected);
    }
    // Same script, state and increment of PCG32_INITIALIZER.
    let mut rng = Pcg32::default();
    for expected in [0x152c_a78d, 0x027c_6003, 0xcb07_bbf3] {
        assert_eq!(rng.next_u32(), expected);
    }
}

#[test]
fn next_f32_is_high_24_bits() {
    let (mut a, mut b) = (Pcg32::new(42, 54), Pcg32::new(42, 54));
    for _ in 0..10_000 {
        let x = a.next_f32();
        let bits = b.next_u32() >> 8;
        assert_eq!(x, bits as f32 / 16_777_216.0);
        assert!((0.0..1.0).contains(&x));
    }
}

#[test]
fn advance_equals_stepping() {
    for delta in [0u64, 1, 2, 3, 7, 64, 1000, 65_537] {
        let mut jumped = Pcg32::new(42, 54);
        let mut stepped = jumped.clone();
        jumped.advance(delta);
        for _ in 0..delta {
            stepped.next_u32();
        }
        assert_eq!(jumped, stepped, "delta = {delta}");
        assert_eq!(jumped.next_u32(), stepped.next_u32());
    }
}

#[test]
fn advance_composes_and_has_period_two_to_the_64() {
    let start = Pcg32::new(9, 11);
    let (a, b) = (0x0000_0123_4567_89abu64, 0x0000_00fe_dcba_9876u64);
    let mut one = start.clone();
    one.advance(a);
    one.advance(b);
    let mut two = start.clone();
    two.advance(a + b);
    assert_eq!(one, two);
    // The LCG has full period 2⁶⁴: advancing by 2⁶⁴ − 1 and stepping once returns to start.
    let mut wrapped = start.clone();
    wrapped.advance(u64::MAX);
    wrapped.next_u32();
    assert_eq!(wrapped, start);
}

#[test]
fn sampler_matches_sample_1d() {
    let seed = 1234;
    for pixel in [UVec2::new(0, 0), UVec2::new(5, 3), UVec2::new(1919, 1079)] {
        for index in [0u32, 1, 17, 4095] {
            let mut s = PixelSampler::new(pixel, index, seed);
            for dim in 0..24 {
                assert_eq!(s.dimension(), dim);
                let v = if dim % 3 == 0 {
                    let p = s.next_2d();
                    assert_eq!(p.y, sample_1d(pixel, index, dim + 1, seed));
                    p.x
                } else {
                    s.next_1d()
                };
                assert_eq!(
                    v,
                    sample_1d(pixel, index, dim, seed),
                    "{pixel} {index} {dim}"
                );
                if dim % 3 == 0 {
                    s.start_dimension(dim + 1); // skip back over the y of next_2d
                }
            }
        }
    }
}

#[test]
fn values_do_not_depend_on_call_order() {
    // Reference table in sequential order, then the same values looked up in a shuffled order
    // and by two threads walking the pixels in opposite directions.
    let seed = 99;
    let coords: Vec<(UVec2, u32, u32)> = (0..8)
        .flat_map(|y| (0..8).map(move |x| UVec2::new(x, y)))
        .flat_map(|p| (0..4).flat_map(move |i| (0..6).map(move |d| (p, i, d))))
        .collect();
    let table: Vec<f32> = coords
        .iter()
        .map(|&(p, i, d)| {
            let mut s = PixelSampler::new(p, i, seed);
            s.start_dimension(d);
            s.next_1d()
        })
        .collect();

    let mut order: Vec<usize> = (0..coords.len()).collect();
    let mut rng = Pcg32::new(5, 5);
    for k in (1..order.len()).rev() {
        order.swap(k, rng.next_u32() as usize % (k + 1));
    }
    for k in order {
        let (p, i, d) = coords[k];
        assert_eq!(sample_1d(p, i, d, seed), table[k]);
    }

    let results: Vec<Vec<f32>> = std::thread::scope(|scope| {
        let forward = scope.spawn(|| {
            coords
                .iter()
                .map(|&(p, i, d)| sample_1d(p, i, d, seed))
                .collect::<Vec<_>>()
        });
        let backward = scope.spawn(|| {
            let mut v: Vec<f32> = coords
                .iter()
                .rev()
                .map(|&(p, i, d)| sample_1d(p, i, d, seed))
                .collect();
            v.reverse();
            v
        });
        vec![forward.join().unwrap(), backward.join().unwrap()]
    });
    assert_eq!(results[0], table);
    assert_eq!(results[1], table);
}

#[test]
fn different_coordinates_give_different_values() {
    // 256 values varying pixel, index, dimension and seed are pairwise distinct. For 256
    // independent 24-bit values a chance collision has probability ≈ 256²/2²⁵ ≈ 0.002, so a
    // collision here would point at correlated streams.
    let mut values = HashSet::new();
    for x in 0..4u32 {
        for y in 0..4u32 {
            for index in 0..4u32 {
                for dim in 0..2u32 {
                    for seed in 0..2u64 {
                        let v = sample_1d(UVec2::new(x, y), index, dim, seed);
                        assert!(values.insert(v.to_bits()), "repeated value {v}");
                    }
                }
            }
        }
    }
    assert_eq!(values.len(), 256);
}

#[test]
fn sample_1d_is_uniform_across_pixels() {
    // Mean and second moment over 128 × 128 pixels at one (index, dimension): uniform U(0, 1)
    // has mean ½ (sd 1/√12) and E[x²] = ⅓ (sd √(1/5 − 1/9)); tolerance 4 standard errors.
    let n = 128 * 128;
    let (mut m1, mut m2) = (0.0f64, 0.0f64);
    for y in 0..128 {
        for x in 0..128 {
            let v = f64::from(sample_1d(UVec2::new(x, y), 3, 5, 0));
            m1 += v;
            m2 += v * v;
        }
    }
    let (m1, m2) = (m1 / n as f64, m2 / n as f64);
    let se1 = (1.0 / 12.0 / n as f64).sqrt();
    let se2 = ((1.0 / 5.0 - 1.0 / 9.0) / n as f64).sqrt();
    assert!((m1 - 0.5).abs() < 4.0 * se1, "mean {m1}");
    assert!((m2 - 1.0 / 3.0).abs() < 4.0 * se2, "second moment {m2}");
}
