//! Pixel sample patterns and Poisson-disk sets against their defining properties.

use glam::{UVec2, Vec2};
use strahl_sampling::{Pattern, PixelPattern, PoissonDisk, strata};

const COUNTS: [u32; 8] = [1, 2, 3, 4, 8, 16, 17, 64];
const PIXELS: [UVec2; 4] = [
    UVec2::new(0, 0),
    UVec2::new(1, 0),
    UVec2::new(17, 42),
    UVec2::new(1919, 1079),
];

fn fill(pattern: &PixelPattern, pixel: UVec2) -> Vec<Vec2> {
    let mut out = vec![Vec2::ZERO; pattern.samples_per_pixel() as usize];
    pattern.fill(pixel, &mut out);
    out
}

fn in_unit_square(p: Vec2) -> bool {
    (0.0..1.0).contains(&p.x) && (0.0..1.0).contains(&p.y)
}

/// The stratum of `p` in an nx × ny grid, exactly: the f64 products of an f32 and a small
/// integer are exact.
fn stratum(p: Vec2, s: UVec2) -> (u32, u32) {
    (
        (f64::from(p.x) * f64::from(s.x)).floor() as u32,
        (f64::from(p.y) * f64::from(s.y)).floor() as u32,
    )
}

#[test]
fn strata_is_the_squarest_factorisation() {
    for n in 1..=400u32 {
        let s = strata(n);
        assert_eq!(s.x * s.y, n);
        assert!(s.x >= s.y);
        // Ground truth by exhaustive search: the largest divisor not above √n.
        let best = (1..=n).filter(|d| n % d == 0 && d * d <= n).max().unwrap();
        assert_eq!(s.y, best, "n = {n}");
    }
    assert_eq!(strata(13), UVec2::new(13, 1));
}

#[test]
fn jittered_has_one_sample_per_stratum() {
    for n in COUNTS {
        for seed in [0, 7] {
            let pattern = PixelPattern::new(Pattern::Jittered, n, seed);
            let s = strata(n);
            assert_eq!(pattern.strata(), s);
            for pixel in PIXELS {
                let points = fill(&pattern, pixel);
                let mut hits = vec![0u32; n as usize];
                for (k, &p) in points.iter().enumerate() {
                    assert!(in_unit_square(p), "{p}");
                    let (i, j) = stratum(p, s);
                    assert_eq!((i, j), (k as u32 % s.x, k as u32 / s.x), "n = {n}: {p}");
                    hits[(j * s.x + i) as usize] += 1;
                }
                assert!(hits.iter().all(|&h| h == 1), "n = {n}, {pixel}: {hits:?}");
            }
        }
    }
}

#[test]
fn grid_is_the_cell_centres() {
    for n in COUNTS {
        let pattern = PixelPattern::new(Pattern::Grid, n, 3);
        let s = strata(n);
        let first = fill(&pattern, PIXELS[0]);
        for (k, p) in first.iter().enumerate() {
            let (i, j) = (k as u32 % s.x, k as u32 / s.x);
            let cx = (f64::from(i) + 0.5) / f64::from(s.x);
            let cy = (f64::from(j) + 0.5) / f64::from(s.y);
            // f32 rounding of the centre: half an ulp below 1, < 6·10⁻⁸.
            assert!((f64::from(p.x) - cx).abs() < 1e-7 && (f64::from(p.y) - cy).abs() < 1e-7);
        }
        for pixel in PIXELS {
            assert_eq!(fill(&pattern, pixel), first, "grid differs in {pixel}");
        }
    }
}

#[test]
fn every_pattern_lies_in_the_unit_square_and_is_deterministic() {
    for pattern in Pattern::ALL {
        for n in COUNTS {
            let a = PixelPattern::new(pattern, n, 11);
            let b = PixelPattern::new(pattern, n, 11);
            assert_eq!(a.pattern(), pattern);
            assert_eq!(a.samples_per_pixel(), n);
            for pixel in PIXELS {
                let first = fill(&a, pixel);
                assert_eq!(first.len(), n as usize);
                assert!(first.iter().all(|&p| in_unit_square(p)), "{pattern:?} {n}");
                // Fill other pixels in between, and use a second instance: same result.
                let _ = fill(&a, pixel + UVec2::ONE);
                assert_eq!(fill(&a, pixel), first);
                assert_eq!(fill(&b, pixel), first);
            }
        }
    }
}

#[test]
fn random_patterns_differ_between_pixels() {
    for pattern in [
        Pattern::Random,
        Pattern::Jittered,
        Pattern::PoissonDisk,
        Pattern::Sobol,
    ] {
        for n in COUNTS {
            let p = PixelPattern::new(pattern, n, 5);
            for w in PIXELS.windows(2) {
                assert_ne!(fill(&p, w[0]), fill(&p, w[1]), "{pattern:?} n = {n}");
            }
            // Another seed gives another pattern.
            let q = PixelPattern::new(pattern, n, 6);
            assert_ne!(
                fill(&p, PIXELS[2]),
                fill(&q, PIXELS[2]),
                "{pattern:?} n = {n}"
            );
        }
    }
}

#[test]
fn random_patterns_are_uniform_on_average() {
    // Random, jittered and shifted Poisson-disk points are each uniform on [0, 1)². Over 2000
    // pixels × 16 samples, each coordinate's mean is ½ within 4 standard errors,
    // se = √(1/12 / 32000) ≈ 0.0016 (stratification only lowers the variance).
    for pattern in [
        Pattern::Random,
        Pattern::Jittered,
        Pattern::PoissonDisk,
        Pattern::Sobol,
    ] {
        let p = PixelPattern::new(pattern, 16, 8);
        let mut out = [Vec2::ZERO; 16];
        let mut sum = glam::DVec2::ZERO;
        for k in 0..2000u32 {
            p.fill(UVec2::new(k % 50, k / 50), &mut out);
            sum += out.iter().map(|v| v.as_dvec2()).sum::<glam::DVec2>();
        }
        let mean = sum / 32_000.0;
        let se = (1.0f64 / 12.0 / 32_000.0).sqrt();
        assert!(
            (mean - 0.5).abs().max_element() < 4.0 * se,
            "{pattern:?}: {mean}"
        );
    }
}

#[test]
fn poisson_disk_sets_keep_the_minimum_distance() {
    for n in [1u32, 2, 3, 4, 16, 17, 64, 256] {
        for seed in [0u64, 1, 2] {
            let set = PoissonDisk::new(n, seed);
            let p = set.points();
            assert_eq!(p.len(), n as usize);
            assert!(p.iter().all(|&q| in_unit_square(q)));
            // Coordinates lie on the 2⁻²⁴ lattice (what makes the per-pixel shift exact).
            assert!(p.iter().all(|q| (q * 16_777_216.0).fract() == Vec2::ZERO));
            let r = set.min_distance();
            for i in 0..p.len() {
                for j in 0..i {
                    let d = PoissonDisk::toroidal_distance(p[i], p[j]);
                    assert!(d >= r, "n = {n}: pair {i}, {j} at {d} < {r}");
                }
            }
            // The radius rule starts at 0.75·r_max and shrinks by 0.95 per 1000 consecutive
            // failures; at most four shrinks (0.75·0.95⁴ ≈ 0.61) are tolerated.
            let r_max = PoissonDisk::max_radius(n);
            assert!(r >= 0.6 * r_max, "n = {n}: r = {r} < 0.6·{r_max}");
            assert!(r <= 0.75 * r_max);
            // Deterministic.
            assert_eq!(PoissonDisk::new(n, seed), set);
        }
    }
}

#[test]
fn poisson_pattern_keeps_the_minimum_distance_in_every_pixel() {
    for n in [1u32, 4, 16, 17, 64, 256] {
        let pattern = PixelPattern::new(Pattern::PoissonDisk, n, 21);
        let set = pattern.poisson_disk().expect("Poisson-disk set");
        assert_eq!(*set, PoissonDisk::new(n, 21));
        let r = set.min_distance();
        let base = set.points();
        for pixel in PIXELS {
            let p = fill(&pattern, pixel);
            for i in 0..p.len() {
                for j in 0..i {
                    // The toroidal shift preserves toroidal distances exactly …
                    let d = PoissonDisk::toroidal_distance(p[i], p[j]);
                    assert_eq!(d, PoissonDisk::toroidal_distance(base[i], base[j]));
                    // … so the Euclidean distance within the pixel is at least r too.
                    assert!(p[i].distance(p[j]) >= r, "n = {n}, {pixel}: {i}, {j}");
                }
            }
        }
    }
}

#[test]
fn pattern_names() {
    assert_eq!(
        Pattern::ALL.map(Pattern::name),
        ["grid", "random", "jitter", "poisson", "sobol"]
    );
    for p in Pattern::ALL {
        assert_eq!(p.name().parse::<Pattern>().unwrap(), p);
        assert_eq!(p.to_string(), p.name());
    }
    let err = "stratified".parse::<Pattern>().unwrap_err();
    let err: &dyn std::error::Error = &err;
    assert!(err.to_string().contains("stratified"));
    assert_eq!(Pattern::default(), Pattern::Jittered);
}

#[test]
#[should_panic(expected = "samples_per_pixel must be positive")]
fn zero_samples_per_pixel_panics() {
    let _ = PixelPattern::new(Pattern::Jittered, 0, 0);
}

#[test]
#[should_panic(expected = "out.len() must equal samples_per_pixel")]
fn wrong_output_length_panics() {
    let p = PixelPattern::new(Pattern::Random, 4, 0);
    p.fill(UVec2::ZERO, &mut [Vec2::ZERO; 3]);
}

#[test]
#[should_panic(expected = "n must be positive")]
fn empty_poisson_set_panics() {
    let _ = PoissonDisk::new(0, 0);
}
