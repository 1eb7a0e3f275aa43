//! Unit tests of the film (they check its private accumulators bit for bit).

use super::*;

/// SplitMix64 (Steele, Lea and Flood 2014), a uniform in [0, 1) from its top 24 bits.
fn uniform(state: &mut u64) -> f32 {
    *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    ((z ^ (z >> 31)) >> 40) as f32 / (1u64 << 24) as f32
}

#[test]
fn mean_and_variance_match_the_closed_form() {
    // Samples 1, 2, …, n in red, their negatives in green, the constant 7 in blue:
    // mean (n + 1)/2, unbiased variance n(n + 1)/12, and variance 0 for the constant.
    let mut film = Film::new(3, 2);
    let n = 100u32;
    for k in 1..=n {
        film.add_sample(2, 1, Vec3::new(k as f32, -(k as f32), 7.0));
    }
    let nf = n as f32;
    assert_eq!(film.samples(2, 1), n);
    assert_eq!(
        film.mean(2, 1),
        Vec3::new((nf + 1.0) / 2.0, -(nf + 1.0) / 2.0, 7.0)
    );
    // The sums are exact integers (in units of 2⁻³²), exact in f64 too; the one rounding is
    // the final division, so the variance is the closed form rounded to f32.
    let n64 = f64::from(n);
    let var = (n64 * (n64 + 1.0) / 12.0) as f32;
    let var_of_mean = (n64 * (n64 + 1.0) / 12.0 / n64) as f32;
    assert_eq!(film.variance(2, 1), Vec3::new(var, var, 0.0));
    assert_eq!(
        film.variance_of_mean(2, 1),
        Vec3::new(var_of_mean, var_of_mean, 0.0)
    );
    // Untouched pixels and single samples.
    assert_eq!(film.mean(0, 0), Vec3::ZERO);
    assert_eq!(film.variance(0, 0), Vec3::ZERO);
    film.add_sample(0, 0, Vec3::splat(5.0));
    assert_eq!(
        (film.mean(0, 0), film.variance(0, 0)),
        (Vec3::splat(5.0), Vec3::ZERO)
    );
    let image = film.to_image();
    assert_eq!(image.get(2, 1), film.mean(2, 1));
    assert_eq!(image.get(0, 0), Vec3::splat(5.0));
    assert_eq!(film.to_variance_image().get(2, 1), film.variance(2, 1));
    assert_eq!(
        film.to_variance_of_mean_image().get(2, 1),
        film.variance_of_mean(2, 1)
    );
}

#[test]
fn fixed_point_sums_keep_the_variance_accurate() {
    // 10 000 samples 1 + 10⁻³ u, u uniform in [−1, 1): the sample variance is computed
    // independently by the two-pass formula in f64. The film rounds each sample to x + e,
    // |e| ≤ 2⁻³³, and its square to (x + e)² + t, |t| ≤ 2⁻³³. So its numerator Σx² − (Σx)²/n is
    // that of the rounded samples plus Σt; the rounding moves the samples' own numerator by
    // Σ 2(xᵢ − x̄) eᵢ, and as independent uniform errors the two are about
    // √n · 2 σ · 2⁻³³/√3 ≈ 7.8 · 10⁻¹¹ and √n · 2⁻³³/√3 ≈ 6.7 · 10⁻⁹ (σ ≈ 5.8 · 10⁻⁴), against
    // the numerator's value (n − 1) s² ≈ 3.3 · 10⁻³: 2 · 10⁻⁶ relative; converting the sums to
    // f64 adds 2⁻⁵³ (μ/σ)² ≈ 3 · 10⁻¹⁰. They agree to 10⁻⁴ (50 σ); the same formula with f32
    // sums errs by more than 100 %.
    let mut state = 7;
    let samples: Vec<f32> = (0..10_000)
        .map(|_| 1.0 + 1e-3 * (2.0 * uniform(&mut state) - 1.0))
        .collect();
    let mut film = Film::new(1, 1);
    for &s in &samples {
        film.add_sample(0, 0, Vec3::splat(s));
    }
    let n = samples.len() as f64;
    let mean = samples.iter().map(|&s| f64::from(s)).sum::<f64>() / n;
    let two_pass = samples
        .iter()
        .map(|&s| (f64::from(s) - mean).powi(2))
        .sum::<f64>()
        / (n - 1.0);
    let film_var = f64::from(film.variance(0, 0).x);
    assert!(
        (film_var - two_pass).abs() <= 1e-4 * two_pass,
        "{film_var} vs {two_pass}"
    );

    let (s, s2) = samples
        .iter()
        .fold((0f32, 0f32), |(s, s2), &x| (s + x, s2 + x * x));
    let f32_var = f64::from((s2 - s * s / n as f32) / (n as f32 - 1.0));
    assert!(
        (f32_var - two_pass).abs() > two_pass,
        "{f32_var} vs {two_pass}"
    );
}

#[test]
fn tiles_partition_the_film_row_major() {
    let film = Film::new(37, 21);
    let tiles: Vec<TileRect> = film.tiles(16).collect();
    assert_eq!(film.tiles(16).len(), 3 * 2);
    assert_eq!(
        tiles[0],
        TileRect {
            x0: 0,
            y0: 0,
            width: 16,
            height: 16
        }
    );
    assert_eq!(
        tiles[2],
        TileRect {
            x0: 32,
            y0: 0,
            width: 5,
            height: 16
        }
    );
    assert_eq!(
        tiles[5],
        TileRect {
            x0: 32,
            y0: 16,
            width: 5,
            height: 5
        }
    );
    let mut covered = vec![0u32; 37 * 21];
    for r in &tiles {
        for y in r.y0..r.y0 + r.height {
            for x in r.x0..r.x0 + r.width {
                covered[(y * 37 + x) as usize] += 1;
            }
        }
    }
    assert!(covered.iter().all(|&c| c == 1));
    assert_eq!(
        Film::new(1, 1).tiles(64).collect::<Vec<_>>(),
        [TileRect {
            x0: 0,
            y0: 0,
            width: 1,
            height: 1
        }]
    );
}

#[test]
fn merged_tiles_are_bit_identical_to_direct_accumulation() {
    // A pseudo-random number of samples per pixel with values spanning many magnitudes,
    // so that any reassociation of the sums would show in the low bits.
    let (w, h) = (45, 29);
    let sample = |x: u32, y: u32, k: u32| {
        let mut s = u64::from(x) << 40 | u64::from(y) << 20 | u64::from(k);
        let u = uniform(&mut s);
        Vec3::new(u * 1e3, u.powi(7), -u / 3.0)
    };
    let spp = |x: u32, y: u32| 1 + (x * 7 + y * 13) % 9;
    let mut direct = Film::new(w, h);
    for y in 0..h {
        for x in 0..w {
            for k in 0..spp(x, y) {
                direct.add_sample(x, y, sample(x, y, k));
            }
        }
    }
    let mut tiles: Vec<FilmTile> = direct
        .tiles(8)
        .map(|rect| {
            let mut tile = FilmTile::new(rect);
            for y in rect.y0..rect.y0 + rect.height {
                for x in rect.x0..rect.x0 + rect.width {
                    for k in 0..spp(x, y) {
                        tile.add_sample(x, y, sample(x, y, k));
                    }
                }
            }
            tile
        })
        .collect();
    tiles.reverse();
    tiles.swap(1, 4);
    let mut merged = Film::new(w, h);
    for tile in &tiles {
        merged.merge(tile);
    }
    assert_eq!(merged.pixel_sums(), direct.pixel_sums());
}

#[test]
fn parts_of_the_samples_added_in_any_grouping_equal_one_film() {
    // Each pixel's samples split into N index ranges, one film per range, the films added in
    // a shuffled order and grouping: the same bits as one film of all samples in order. Values
    // span magnitudes, signs and the special cases (NaN, ±∞, beyond the limit).
    let (w, h, spp) = (7, 5, 23u32);
    let sample = |x: u32, y: u32, k: u32| {
        let mut s = u64::from(x) << 40 | u64::from(y) << 20 | u64::from(k);
        let u = uniform(&mut s);
        let special = match (x + y + k) % 11 {
            0 => f32::NAN,
            1 => f32::INFINITY,
            2 => -2.0 * SAMPLE_LIMIT,
            _ => u.powi(9) * 1e-3,
        };
        Vec3::new(u * 1e6, -u / 3.0, if x == 3 { special } else { u.powi(9) })
    };
    let mut direct = Film::new(w, h);
    for y in 0..h {
        for x in 0..w {
            for k in 0..spp {
                direct.add_sample(x, y, sample(x, y, k));
            }
        }
    }
    assert!(direct.mean(3, 0).z.is_nan() || direct.mean(3, 0).z.is_infinite());
    for n in [1u32, 2, 3, 7, 16] {
        let parts: Vec<Film> = (0..n)
            .map(|p| {
                let mut film = Film::new(w, h);
                for y in 0..h {
                    for x in 0..w {
                        for k in p * spp / n..(p + 1) * spp / n {
                            film.add_sample(x, y, sample(x, y, k));
                        }
                    }
                }
                film
            })
            .collect();
        // Reversed, then pairwise: ((p_{n−1} + p_{n−2}) + (p_{n−3} + …)).
        let mut pairs: Vec<Film> = parts.into_iter().rev().collect();
        while pairs.len() > 1 {
            let mut next = Vec::new();
            for pair in pairs.chunks(2) {
                let mut a = pair[0].clone();
                if let Some(b) = pair.get(1) {
                    a.add(b);
                }
                next.push(a);
            }
            pairs = next;
        }
        assert_eq!(pairs[0].pixel_sums(), direct.pixel_sums(), "N = {n}");
        let bits = |f: &Film| {
            f.to_image()
                .pixels()
                .iter()
                .map(|p| p.to_array().map(f32::to_bits))
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(&pairs[0]), bits(&direct), "N = {n}");
    }
}

#[test]
fn adding_films_adds_their_samples() {
    let mut a = Film::new(2, 2);
    let mut b = Film::new(2, 2);
    a.add_sample(1, 0, Vec3::splat(1.0));
    b.add_sample(1, 0, Vec3::splat(3.0));
    b.add_sample(0, 1, Vec3::splat(2.0));
    a.add(&b);
    assert_eq!((a.samples(1, 0), a.mean(1, 0)), (2, Vec3::splat(2.0)));
    assert_eq!(a.variance(1, 0), Vec3::splat(2.0));
    assert_eq!((a.samples(0, 1), a.mean(0, 1)), (1, Vec3::splat(2.0)));
}

#[test]
#[should_panic(expected = "a 2×2 film added to a 2×3 one")]
fn adding_films_of_different_sizes_panics() {
    Film::new(2, 3).add(&Film::new(2, 2));
}

#[test]
#[should_panic(expected = "outside the tile")]
fn a_tile_rejects_pixels_outside_it() {
    FilmTile::new(TileRect {
        x0: 4,
        y0: 4,
        width: 2,
        height: 2,
    })
    .add_sample(3, 4, Vec3::ONE);
}

#[test]
#[should_panic(expected = "not inside the 10×10 film")]
fn merging_a_tile_outside_the_film_panics() {
    Film::new(10, 10).merge(&FilmTile::new(TileRect {
        x0: 8,
        y0: 0,
        width: 4,
        height: 2,
    }));
}

#[test]
#[should_panic(expected = "outside the 3×2 film")]
fn a_sample_outside_the_film_panics() {
    Film::new(3, 2).add_sample(0, 2, Vec3::ONE);
}
