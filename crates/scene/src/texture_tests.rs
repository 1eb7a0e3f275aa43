//! Unit tests of textures: wrap modes, filters, the mip pyramid, aliasing, triangle averages.

use super::*;
use strahl_sampling::Pcg32;

/// A `w × h` texture of independent uniform texels in [0, 1) (alpha included).
fn random(w: u32, h: u32, seed: u64) -> (Texture, Vec<Vec4>) {
    let mut rng = Pcg32::new(seed, 1);
    let texels: Vec<Vec4> = (0..w * h)
        .map(|_| Vec4::from_array(std::array::from_fn(|_| rng.next_f32())))
        .collect();
    (Texture::new(w, h, texels.clone()).unwrap(), texels)
}

/// The wrap modes by their definitions: repeat tiles, clamp extends the edge, mirror flips
/// every odd copy `k = ⌊x/n⌋`.
fn wrapped(wrap: Wrap, x: i64, n: i64) -> i64 {
    match wrap {
        Wrap::Repeat => ((x % n) + n) % n,
        Wrap::Clamp => x.max(0).min(n - 1),
        Wrap::Mirror => {
            let k = x.div_euclid(n);
            let r = x - k * n;
            if k % 2 == 0 { r } else { n - 1 - r }
        }
    }
}

const WRAPS: [Wrap; 3] = [Wrap::Repeat, Wrap::Clamp, Wrap::Mirror];

#[test]
fn wrap_modes_match_hand_values() {
    // n = 3: repeat … 1 2 | 0 1 2 | 0 1 …, clamp 0 0 | 0 1 2 | 2 2, mirror 1 0 | 0 1 2 | 2 1 0 | 0.
    let xs = [-2, -1, 0, 1, 2, 3, 4, 5, 6];
    let expect = [
        (Wrap::Repeat, [1, 2, 0, 1, 2, 0, 1, 2, 0]),
        (Wrap::Clamp, [0, 0, 0, 1, 2, 2, 2, 2, 2]),
        (Wrap::Mirror, [1, 0, 0, 1, 2, 2, 1, 0, 0]),
    ];
    let t = Texture::new(3, 1, (0..3).map(|k| Vec4::splat(k as f32)).collect()).unwrap();
    for (mode, values) in expect {
        let t = t.clone().with_wrap(mode);
        for (&x, &v) in xs.iter().zip(&values) {
            assert_eq!(wrapped(mode, x, 3), v, "{mode:?} {x}");
            assert_eq!(t.texel(0, x, 0), Vec4::splat(v as f32), "{mode:?} {x}");
        }
    }
}

#[test]
fn nearest_reproduces_texels_with_every_wrap() {
    // Texel (x, y) holds (x, y, x + 5y, 1), so the value names the texel.
    let (w, h) = (5i64, 3i64);
    let texels = (0..h)
        .flat_map(|y| (0..w).map(move |x| Vec4::new(x as f32, y as f32, (x + w * y) as f32, 1.0)))
        .collect();
    let base = Texture::new(5, 3, texels)
        .unwrap()
        .with_filter(Filter::Nearest);
    let mut rng = Pcg32::new(11, 2);
    for mode in WRAPS {
        let t = base.clone().with_wrap(mode);
        for y in -7..10 {
            for x in -11..16 {
                let (xw, yw) = (wrapped(mode, x, w), wrapped(mode, y, h));
                let want = Vec4::new(xw as f32, yw as f32, (xw + w * yw) as f32, 1.0);
                assert_eq!(t.texel(0, x, y), want);
                // The centre, and a point anywhere inside: offsets in [0.01, 0.99) keep it a
                // texel's width × 0.01 from the edges, far beyond the f32 rounding of
                // (x + f)/w (relative 2⁻²⁴ of at most 16).
                let centre = Vec2::new((x as f32 + 0.5) / w as f32, (y as f32 + 0.5) / h as f32);
                assert_eq!(t.lookup(centre), want, "{mode:?} ({x}, {y})");
                let f = Vec2::new(rng.next_f32(), rng.next_f32()) * 0.98 + 0.01;
                let inside = Vec2::new((x as f32 + f.x) / w as f32, (y as f32 + f.y) / h as f32);
                assert_eq!(t.lookup(inside), want, "{mode:?} ({x}, {y}) at {f}");
                assert_eq!(t.lookup_footprint(inside, 0.3), want);
            }
        }
    }
}

#[test]
fn bilinear_matches_the_closed_form() {
    let (w, h) = (8i64, 8i64);
    let (base, texels) = random(8, 8, 3);
    let mut rng = Pcg32::new(5, 3);
    for mode in WRAPS {
        let t = base.clone().with_wrap(mode);
        let at = |x: i64, y: i64| {
            texels[(wrapped(mode, y, h) * w + wrapped(mode, x, w)) as usize].as_dvec4()
        };
        for _ in 0..2000 {
            // s = u·8 − ½ = k + j/1024 − ½: exact in f32 and f64, so the fractions α, β are
            // exact and the only rounding is in the interpolation itself.
            let mut coord =
                || (rng.next_u32() % 40) as f64 - 16.0 + (rng.next_u32() % 1024) as f64 / 1024.0;
            let (s, r) = (coord(), coord());
            let uv = Vec2::new(((s + 0.5) / 8.0) as f32, ((r + 0.5) / 8.0) as f32);
            let (x0, y0) = (s.floor() as i64, r.floor() as i64);
            let (a, b) = (s - s.floor(), r - r.floor());
            let want = at(x0, y0) * (1.0 - a) * (1.0 - b)
                + at(x0 + 1, y0) * a * (1.0 - b)
                + at(x0, y0 + 1) * (1.0 - a) * b
                + at(x0 + 1, y0 + 1) * a * b;
            // Texels lie in [0, 1), so every product and sum of the f32 interpolation lies in
            // [0, 1) and rounds by at most 2⁻²⁵: 3 roundings per lerp (2 products, 1 sum), the
            // second-level lerp carrying the first's error with convex weights, at most
            // 6 · 2⁻²⁵ = 3 · 2⁻²⁴ in all; the tolerance is 2⁻²².
            let err = (t.lookup(uv).as_dvec4() - want).abs().max_element();
            assert!(err <= 2f64.powi(-22), "{mode:?} at {uv}: error {err}");
        }
        // At texel centres α = β = 0 and the lookup is the texel itself.
        for y in -9..17 {
            for x in -9..17 {
                let uv = Vec2::new((x as f32 + 0.5) / 8.0, (y as f32 + 0.5) / 8.0);
                assert_eq!(t.lookup(uv), t.texel(0, x, y));
                assert_eq!(t.lookup(uv).as_dvec4(), at(x, y));
            }
        }
    }
}

#[test]
fn srgb_decoding() {
    let formula = |c: f64| {
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    };
    assert_eq!(srgb_to_linear(0.0), 0.0);
    assert_eq!(srgb_to_linear(1.0), 1.0);
    // The knee: the linear segment ends at 0.04045/12.92 ≈ 0.0031308, where the power curve is
    // continuous with it to within 10⁻⁷ (IEC 61966-2-1's rounded constants).
    let knee = srgb_to_linear(0.04045);
    assert_eq!(knee, 0.04045 / 12.92);
    let above = srgb_to_linear(f32::from_bits(0.04045f32.to_bits() + 1));
    assert!((above - knee).abs() < 1e-7, "{knee} {above}");
    for k in 0..=1000 {
        let c = k as f32 / 1000.0;
        let want = formula(f64::from(c));
        let got = f64::from(srgb_to_linear(c));
        assert!(
            (got - want).abs() <= 4e-7 * want.max(1e-3),
            "{c}: {got} vs {want}"
        );
    }
    // 8-bit: 255 is 1 in every channel, 0 is 0, alpha is linear.
    let t = Texture::from_srgb8(2, 1, &[255, 255, 255, 255, 0, 0, 128, 51]).unwrap();
    assert_eq!(t.texel(0, 0, 0), Vec4::ONE);
    let p = t.texel(0, 1, 0);
    assert_eq!((p.x, p.y, p.w), (0.0, 0.0, 51.0 / 255.0));
    assert!((f64::from(p.z) - formula(128.0 / 255.0)).abs() < 1e-6);
    let d = Texture::from_linear8(1, 1, &[0, 51, 128, 255]).unwrap();
    assert_eq!(d.texel(0, 0, 0), Vec4::new(0.0, 0.2, 128.0 / 255.0, 1.0));
}

/// The mean of a level's texels, in f64.
fn level_mean(t: &Texture, level: usize) -> DVec4 {
    let l = &t.levels[level];
    l.texels.iter().map(|v| v.as_dvec4()).sum::<DVec4>() / l.texels.len() as f64
}

#[test]
fn mip_pyramid_sizes_and_means() {
    let (t, _) = random(64, 32, 7);
    let sizes: Vec<[u32; 2]> = t.levels.iter().map(|l| l.size).collect();
    assert_eq!(
        sizes,
        [[64, 32], [32, 16], [16, 8], [8, 4], [4, 2], [2, 1], [1, 1]]
    );
    assert_eq!(t.levels(), 7);
    let mean = level_mean(&t, 0);
    assert!((t.average().as_dvec4() - mean).abs().max_element() < 1e-7);
    // Power-of-two sizes: weights ¼ (or ½ along a 1-wide axis) are exact, each texel sums 4
    // values in [0, 1) with 3 roundings of at most 2⁻²⁴ each, so a level's mean moves by at most
    // 3 · 2⁻²⁴ ≈ 1.8 · 10⁻⁷ from its parent's: at most 6 · 1.8 · 10⁻⁷ over 6 levels.
    for l in 1..t.levels() {
        let err = (level_mean(&t, l) - mean).abs().max_element();
        assert!(err < 1.1e-6, "level {l}: {err}");
    }
    // Odd sizes: 5 × 3 → 2 × 1 → 1 × 1, 3 levels; the box filter keeps the mean too (its
    // weights are rounded to f32, relative 2⁻²⁴ each).
    let (odd, _) = random(5, 3, 9);
    let sizes: Vec<[u32; 2]> = odd.levels.iter().map(|l| l.size).collect();
    assert_eq!(sizes, [[5, 3], [2, 1], [1, 1]]);
    for l in 1..3 {
        let err = (level_mean(&odd, l) - level_mean(&odd, 0))
            .abs()
            .max_element();
        assert!(err < 1e-6, "odd level {l}: {err}");
    }
    // Hand values for 5 → 2: texel 0 covers [0, 2.5), weights ⅖ ⅖ ⅕; texel 1 covers [2.5, 5).
    let t = Texture::new(5, 1, [1.0, 2.0, 4.0, 8.0, 16.0].map(Vec4::splat).to_vec()).unwrap();
    let close = |got: Vec4, want: f32| (got - Vec4::splat(want)).abs().max_element() < 1e-5;
    assert!(close(t.texel(1, 0, 0), 0.4 + 0.8 + 0.8)); // 2
    assert!(close(t.texel(1, 1, 0), 0.8 + 3.2 + 6.4)); // 10.4
    assert!(close(t.texel(2, 0, 0), 6.2)); // the mean 31/5
    // 3 → 1: the mean of all three.
    let t = Texture::new(1, 3, [1.0, 2.0, 6.0].map(Vec4::splat).to_vec()).unwrap();
    assert_eq!(t.levels(), 2);
    assert!(close(t.texel(1, 0, 0), 3.0));
}

#[test]
fn trilinear_picks_and_blends_levels() {
    let (t, _) = random(4, 4, 13);
    let t = t.with_filter(Filter::Trilinear);
    let uv = Vec2::new(0.3, 0.55);
    // λ = log₂(width · 4): width ¼ is level 0, ½ level 1, ≥ 1 the 1 × 1 level 2; none, 0 or NaN
    // is level 0.
    assert_eq!(t.lookup(uv), t.bilinear(0, uv));
    assert_eq!(t.lookup_footprint(uv, 0.0), t.bilinear(0, uv));
    assert_eq!(t.lookup_footprint(uv, f32::NAN), t.bilinear(0, uv));
    assert_eq!(t.lookup_footprint(uv, 0.25), t.bilinear(0, uv));
    assert_eq!(t.lookup_footprint(uv, 0.5), t.bilinear(1, uv));
    assert_eq!(t.lookup_footprint(uv, 1e9), t.texel(2, 0, 0));
    // λ = 1.5 (up to the rounding of √2): the midpoint of levels 1 and 2.
    let mid = (t.bilinear(1, uv) + t.bilinear(2, uv)) * 0.5;
    let got = t.lookup_footprint(uv, std::f32::consts::SQRT_2 / 2.0);
    assert!((got - mid).abs().max_element() < 1e-6, "{got} vs {mid}");
    // Bilinear and nearest ignore the footprint.
    let b = t.clone().with_filter(Filter::Bilinear);
    assert_eq!(b.lookup_footprint(uv, 0.5), b.lookup(uv));
}

#[test]
fn mip_removes_aliasing_at_minification_64() {
    // A 256 × 256 checker of 1-texel squares, t(x, y) = (x + y) mod 2. A screen row of N
    // pixels, each covering 64 × 64 texels: pixel i covers u ∈ [(64i + φᵤ)/256, (64i + 64 +
    // φᵤ)/256), v ∈ [φᵥ/256, (64 + φᵥ)/256), with a random sub-texel phase φ per pixel so that
    // the centre does not fall on a texel corner (where bilinear happens to give 0.5).
    let n = 256;
    let texels = (0..256 * 256)
        .map(|k| Vec4::splat(((k % 256 + k / 256) % 2) as f32))
        .collect();
    let t = Texture::new(256, 256, texels).unwrap();
    let (near, bi, tri) = (
        t.clone().with_filter(Filter::Nearest),
        t.clone(),
        t.with_filter(Filter::Trilinear),
    );
    // λ = log₂(64/256 · 256) = 6. Every level ≥ 1 is exactly 0.5: each 2 × 2 block of the
    // checker holds two 0s and two 1s, ¼ · 2 = 0.5 in f32.
    for l in 1..tri.levels() {
        assert!(tri.levels[l].texels.iter().all(|v| v == Vec4::splat(0.5)));
    }
    let width = 64.0 / 256.0;
    let mut rng = Pcg32::new(64, 5);
    let mut sq = [0.0f64; 3];
    for i in 0..n {
        let phase = Vec2::new(rng.next_f32(), rng.next_f32());
        let origin = Vec2::new(64.0 * i as f32, 0.0) + phase; // texel units
        // (a) The reference: 64 × 64 jittered nearest lookups, one per texel-sized stratum.
        let mut sum = 0.0f64;
        for sy in 0..64 {
            for sx in 0..64 {
                let p = origin + Vec2::new(sx as f32 + rng.next_f32(), sy as f32 + rng.next_f32());
                sum += f64::from(near.lookup(p / 256.0).x);
            }
        }
        let reference = sum / 4096.0;
        // The true mean over any 64 × 64 square is exactly 0.5 (64 is a whole number of
        // periods along each row). Per stratum the sample lands in one of two texels of
        // opposite value, at most one ±½ Bernoulli per sample: the reference's standard
        // deviation is at most ½ / √4096 = 1/128.
        assert!(
            (reference - 0.5).abs() < 6.0 / 128.0,
            "pixel {i}: {reference}"
        );
        let centre = (origin + Vec2::splat(32.0)) / 256.0;
        let values = [
            near.lookup(centre).x,
            bi.lookup(centre).x,
            tri.lookup_footprint(centre, width).x,
        ];
        // Level 6 is uniformly 0.5: bilinear of equal values, exact up to the rounding of
        // 1 − α (at most 2⁻²⁴ relative).
        assert!((values[2] - 0.5).abs() <= 2f32.powi(-23), "{}", values[2]);
        for (s, v) in sq.iter_mut().zip(values) {
            *s += (f64::from(v) - reference).powi(2);
        }
    }
    let rms = sq.map(|s| (s / n as f64).sqrt());
    eprintln!("minification 64, 256×256 checker, {n} pixels, RMS error vs 4096-sample reference:");
    for (name, e) in ["nearest", "bilinear", "trilinear"].iter().zip(rms) {
        eprintln!("  {name:<10} {e:.4}");
    }
    // Nearest returns 0 or 1 against a reference within 6/128 of 0.5.
    assert!(rms[0] > 0.45, "{rms:?}");
    // Bilinear at fractions (α, β) of the checker is ½ ± (1 − 2α)(1 − 2β)/2; for uniform
    // random phases E[(1 − 2α)²] = ⅓, so its RMS error is ½ · ⅓ = 1/6 ≈ 0.167 (over 256 pixels
    // the mean square has a relative standard deviation of about 10%).
    assert!(rms[1] > 0.1 && rms[1] < 0.25, "{rms:?}");
    // Trilinear is 0.5 exactly, so its RMS error is the reference's, at most 1/128 ≈ 0.0078
    // in expectation: allow twice that.
    assert!(rms[2] < 2.0 / 128.0, "{rms:?}");
}

#[test]
fn triangle_average_of_whole_and_half_texels() {
    // 4 × 4, t(x, y) = x + 4y. The triangle (1, 1), (1, 3), (3, 3) in texel units: cell (1, 2)
    // whole, cells (1, 1) and (2, 2) halved by the diagonal, area 2:
    // (t(1, 2) + t(1, 1)/2 + t(2, 2)/2)/2 = (9 + 2.5 + 5)/2 = 8.25. All cut points are lattice
    // points and every area is dyadic, so f64 gives it exactly.
    let texels = (0..16)
        .map(|k| Vec4::new(k as f32, 1.0, 0.0, 1.0))
        .collect();
    let t = Texture::new(4, 4, texels).unwrap();
    let uv = |x: f32, y: f32| Vec2::new(x, y) / 4.0;
    let want = Vec4::new(8.25, 1.0, 0.0, 1.0);
    assert_eq!(
        t.triangle_average(uv(1.0, 1.0), uv(1.0, 3.0), uv(3.0, 3.0)),
        want
    );
    assert_eq!(
        t.triangle_average(uv(3.0, 3.0), uv(1.0, 3.0), uv(1.0, 1.0)),
        want
    );
    // Inside one texel: that texel. Degenerate: the nearest texel at the centroid (2, 1.5).
    let one = t.triangle_average(uv(2.1, 3.1), uv(2.9, 3.2), uv(2.5, 3.9));
    assert_eq!(one, t.texel(0, 2, 3));
    let flat = t.triangle_average(uv(1.0, 1.0), uv(2.0, 1.5), uv(3.0, 2.0));
    assert_eq!(flat, t.texel(0, 2, 1));
}

#[test]
fn triangle_average_over_periods_with_repeat() {
    // 2 × 2 repeating, t(0,0) = 1, t(1,0) = 2, t(0,1) = 4, t(1,1) = 8; the uv triangle (0, 0),
    // (2, 0), (0, 2) is (0, 0), (4, 0), (0, 4) in texels, area 8: cells i + j ≤ 2 whole —
    // class (0,0) three times ((0,0), (2,0), (0,2)), (1,0), (0,1), (1,1) once — and cells
    // i + j = 3 halved, (3,0) (1,2) of class (1,0) and (2,1) (0,3) of class (0,1):
    // (3·1 + 2 + 4 + 8 + 2 + 4)/8 = 23/8.
    let t = Texture::new(2, 2, [1.0, 2.0, 4.0, 8.0].map(Vec4::splat).to_vec()).unwrap();
    let want = Vec4::splat(23.0 / 8.0);
    let (a, b, c) = (Vec2::ZERO, Vec2::new(2.0, 0.0), Vec2::new(0.0, 2.0));
    assert_eq!(t.triangle_average(a, b, c), want);
    // Whole periods away, the same.
    let d = Vec2::new(-3.0, 5.0);
    assert_eq!(t.triangle_average(a + d, b + d, c + d), want);
    // The unit square in two halves is one period: the texture's average, 15/4.
    let half1 = t.triangle_average(Vec2::ZERO, Vec2::X, Vec2::ONE);
    let half2 = t.triangle_average(Vec2::ZERO, Vec2::ONE, Vec2::Y);
    assert_eq!((half1 + half2) / 2.0, t.average());
    assert_eq!(t.average(), Vec4::splat(15.0 / 4.0));
}

#[test]
fn triangle_average_matches_quadrature() {
    // Random triangles over a random 8 × 8 repeating texture, spanning up to 13 texels and the
    // period boundaries, against 2000 × 2000 jittered points over the bounding box (texel units,
    // f64): Q = Δx Δy Σ_{s ∈ T} t(s) / |T|. Each stratum's term is unbiased, and only strata cut
    // by a texel edge or a triangle edge vary; their number N is at most 2·2000 per texel line
    // crossing the box plus |dx|/Δx + |dy|/Δy + 2 per triangle edge. Each term lies in an
    // interval of length r = Δx Δy (texels < 1), so by Hoeffding's inequality
    // P(|Q − I| ≥ r √(N ln(2/δ)/2) / |T|) ≤ δ; with δ = 10⁻⁹, √(ln(2·10⁹)/2) ≈ 3.27.
    let (t, _) = random(8, 8, 17);
    let mut rng = Pcg32::new(19, 7);
    let k = 2000;
    for _ in 0..3 {
        let mut vertex = || DVec2::new(rng.next_f32() as f64, rng.next_f32() as f64) * 13.0 - 2.5;
        let p = [vertex(), vertex(), vertex()];
        let p = p.map(|q| (q * 64.0).round() / 64.0); // exact in f32 after ÷ 8
        let area = (p[1] - p[0]).perp_dot(p[2] - p[0]).abs() / 2.0;
        if area < 4.0 {
            continue;
        }
        let exact = t.triangle_average(
            p[0].as_vec2() / 8.0,
            p[1].as_vec2() / 8.0,
            p[2].as_vec2() / 8.0,
        );
        let (lo, hi) = (p[0].min(p[1]).min(p[2]), p[0].max(p[1]).max(p[2]));
        let d = (hi - lo) / k as f64;
        let edge = |q: DVec2, a: DVec2, b: DVec2| (b - a).perp_dot(q - a);
        let orient = edge(p[2], p[0], p[1]).signum();
        let mut sum = DVec4::ZERO;
        for sy in 0..k {
            for sx in 0..k {
                let jitter = DVec2::new(rng.next_f32() as f64, rng.next_f32() as f64);
                let q = lo + (DVec2::new(sx as f64, sy as f64) + jitter) * d;
                let inside = (0..3).all(|e| orient * edge(q, p[e], p[(e + 1) % 3]) >= 0.0);
                if inside {
                    sum += t
                        .texel(0, q.x.floor() as i64, q.y.floor() as i64)
                        .as_dvec4();
                }
            }
        }
        let quad = sum * d.x * d.y / area;
        let lines = (hi.x.ceil() - lo.x.floor() + hi.y.ceil() - lo.y.floor()) * 2.0 * k as f64;
        let edges: f64 = (0..3)
            .map(|e| ((p[(e + 1) % 3] - p[e]).abs() / d).element_sum() + 2.0)
            .sum();
        let bound = d.x * d.y * ((lines + edges) * 2e9f64.ln() / 2.0).sqrt() / area;
        let err = (exact.as_dvec4() - quad).abs().max_element();
        eprintln!("triangle {p:?}: error {err:.2e}, bound {bound:.2e}");
        assert!(err <= bound + 1e-6, "{err} > {bound}");
    }
}

#[test]
fn triangle_average_falls_back_beyond_the_cell_limit() {
    // 2 × 2 repeating, the uv triangle (0, 0), (3000, 0), (0, 3000): 1.8 · 10⁷ cells > 2²², so
    // the quadrature. Exact by counting: in texels the legs are L = 6000; cells i + j ≤ L − 2
    // whole, i + j = L − 1 halved (all of classes (1,0) and (0,1), L/2 of each).
    let v = [1.0f64, 2.0, 4.0, 8.0];
    let t = Texture::new(2, 2, v.map(|x| Vec4::splat(x as f32)).to_vec()).unwrap();
    let l = 6000i64;
    let mut sum = 0.0;
    for i in 0..l - 1 {
        let m = l - 2 - i; // j = 0 ..= m whole
        let (even, odd) = ((m / 2 + 1) as f64, ((m + 1) / 2) as f64);
        let row = if i % 2 == 0 {
            [v[0], v[2]]
        } else {
            [v[1], v[3]]
        };
        sum += even * row[0] + odd * row[1];
    }
    sum += 0.5 * (l / 2) as f64 * (v[1] + v[2]);
    let want = sum / (l * l / 2) as f64;
    let got = t.triangle_average(Vec2::ZERO, Vec2::new(3000.0, 0.0), Vec2::new(0.0, 3000.0));
    // A sanity bound: the doc's guarantee is trivial here (every sub-triangle straddles texel
    // edges), but the centroid lattice is equidistributed over the period.
    eprintln!("fallback quadrature: {} vs exact {want}", got.x);
    assert!(
        (f64::from(got.x) - want).abs() < 0.01 * 7.0,
        "{got} vs {want}"
    );
}

#[test]
fn invalid_textures_are_rejected() {
    let px = vec![Vec4::ONE; 4];
    assert!(matches!(
        Texture::new(0, 4, px.clone()),
        Err(SceneError::OutOfRange { ref what, .. }) if what == "texture width"
    ));
    assert!(matches!(
        Texture::new(4, 0, vec![]),
        Err(SceneError::OutOfRange { ref what, .. }) if what == "texture height"
    ));
    assert!(matches!(
        Texture::new(2, 3, px.clone()),
        Err(SceneError::OutOfRange { value: 4.0, .. })
    ));
    let mut bad = px.clone();
    bad[3].y = f32::NAN;
    assert!(matches!(
        Texture::new(2, 2, bad),
        Err(SceneError::NonFinite { ref what, .. }) if what == "texel (1, 1)"
    ));
    let mut bad = px;
    bad[2].z = -0.5;
    assert!(matches!(
        Texture::new(2, 2, bad),
        Err(SceneError::OutOfRange { ref what, value: -0.5, .. }) if what == "texel (0, 1)"
    ));
    // 2²⁷ texels: the size is rejected before the (empty) texels are looked at.
    assert!(matches!(
        Texture::new(1 << 14, 1 << 13, vec![]),
        Err(SceneError::TooLarge {
            value: 134_217_728,
            limit: 67_108_864,
            ..
        })
    ));
    assert!(matches!(
        Texture::from_srgb8(1 << 14, 1 << 13, &[]),
        Err(SceneError::TooLarge { .. })
    ));
    assert!(matches!(
        Texture::from_linear8(2, 2, &[0; 15]),
        Err(SceneError::OutOfRange { value: 15.0, .. })
    ));
    assert_eq!(Texture::constant(Vec4::ONE).resolution(), [1, 1]);
    assert_eq!(Texture::constant(Vec4::ONE).levels(), 1);
}

/// 8-bit textures keep their bytes: level 0 is exactly the decoded bytes, and the 16-bit mip
/// levels are within half a step (1/131070) of the f32 texture's levels.
#[test]
fn eight_bit_storage_is_exact_at_level_0_and_within_half_a_16_bit_step_above() {
    let (w, h) = (37u32, 20u32);
    let bytes: Vec<u8> = (0..w * h * 4)
        .map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8)
        .collect();
    for srgb in [true, false] {
        let packed = if srgb {
            Texture::from_srgb8(w, h, &bytes).unwrap()
        } else {
            Texture::from_linear8(w, h, &bytes).unwrap()
        };
        let decode = |c: usize, b: u8| {
            if srgb && c < 3 {
                srgb_to_linear(f32::from(b) / 255.0)
            } else {
                f32::from(b) / 255.0
            }
        };
        let float: Vec<Vec4> = bytes
            .chunks_exact(4)
            .map(|p| Vec4::from_array(std::array::from_fn(|c| decode(c, p[c]))))
            .collect();
        let float = Texture::new(w, h, float).unwrap();
        assert_eq!(packed.levels(), float.levels());
        for l in 0..packed.levels() {
            let [lw, lh] = packed.levels[l].size;
            for y in 0..i64::from(lh) {
                for x in 0..i64::from(lw) {
                    let (a, b) = (packed.texel(l, x, y), float.texel(l, x, y));
                    if l == 0 {
                        assert_eq!(a, b, "level 0 ({x}, {y})");
                    } else {
                        // Half a step of 1/65535, plus f32 rounding of values ≤ 1.
                        let bound = 0.5 / 65535.0 + 2.0 * f32::EPSILON;
                        assert!(
                            (a - b).abs().max_element() <= bound,
                            "level {l} ({x}, {y}): {a} {b}"
                        );
                    }
                }
            }
        }
    }
}
