//! Textures: RGBA images over texture space, with wrap modes, nearest, bilinear and
//! mip-mapped (trilinear) filtering, and exact averages over triangles.
//!
//! A [`Texture`] holds `w × h` linear RGBA texels `t(x, y)`, row 0 the top row. Texture
//! coordinates run u left → right and v top → bottom over one period `[0, 1]²`; texel `(x, y)`
//! covers `[x/w, (x+1)/w) × [y/h, (y+1)/h)` and its centre is `((x+½)/w, (y+½)/h)`.
//!
//! **Wrap modes** ([`Wrap`]) extend the texels to every integer `(x, y)`, per axis of size n:
//! repeat `x mod n`; clamp `min(max(x, 0), n−1)`; mirror `m = x mod 2n`, then `m` if `m < n`,
//! else `2n−1−m` (OpenGL's `MIRRORED_REPEAT`).
//!
//! **Filters** ([`Filter`]), with `s = u·w`, `t = v·h`:
//!
//! ```text
//! nearest:   T(u, v) = t(⌊s⌋, ⌊t⌋)
//! bilinear:  x₀ = ⌊s − ½⌋, α = s − ½ − x₀ (and y₀, β from t),
//!            T(u, v) = (1−α)(1−β) t(x₀, y₀) + α(1−β) t(x₀+1, y₀) + (1−α)β t(x₀, y₀+1) + αβ t(x₀+1, y₀+1)
//! trilinear: λ = clamp(log₂(width · max(w, h)), 0, L−1), ℓ = ⌊λ⌋,
//!            T(u, v) = (1 − (λ−ℓ)) B_ℓ(u, v) + (λ−ℓ) B_ℓ₊₁(u, v)
//! ```
//!
//! with `B_ℓ` the bilinear lookup on mip level ℓ and `width` the footprint of a pixel in uv units
//! ([`Texture::lookup_footprint`]). The **mip pyramid** (Williams 1983) is built eagerly: level
//! ℓ+1 has `⌊n/2⌋` texels (at least 1) per axis of `n` at level ℓ, so there are
//! `L = ⌊log₂ max(w, h)⌋ + 1` levels, each texel the exact box-filtered mean of the level above
//! over the area it covers. Per axis, texel `i` of `m` covers `[i·n/m, (i+1)·n/m)` of the `n`
//! texels above, so source texel `j` has the weight `|[j, j+1) ∩ [i·n/m, (i+1)·n/m)| · m/n`:
//! ½, ½ for even n (the 2 × 2 box), and fractional weights for odd n (n = 5: ⅖, ⅖, ⅕ and
//! ⅕, ⅖, ⅖). Every source texel's weights sum to `m/n`, so each level keeps the mean of
//! level 0 exactly, for odd sizes too, up to f32 rounding.
//!
//! **Triangle averages** ([`Texture::triangle_average`]) are the exact mean of the nearest
//! (piecewise-constant) reconstruction over a triangle `T` in uv:
//! `(1/|T|) Σ_cells t(x, y) · |T ∩ cell(x, y)|`, the triangle clipped to each cell it overlaps
//! (Sutherland and Hodgman 1974), in f64.
//!
//! **sRGB** ([`srgb_to_linear`], IEC 61966-2-1:1999): `c ≤ 0.04045 → c/12.92`, else
//! `((c + 0.055)/1.055)^2.4`. Colour textures stored as 8-bit sRGB are decoded with it
//! ([`Texture::from_srgb8`]); data textures (normal maps, metallic-roughness) are linear
//! ([`Texture::from_linear8`]).
//!
//! # Storage
//!
//! Lookups are bound by memory traffic (on the Cornell box with a 256² texture on every wall,
//! f32 texels added 20 % to the distributed tracer's time, and a texture with a quarter of
//! the bytes 6 %), so texels are kept as small as their source allows. A texture from 8-bit
//! pixels ([`Texture::from_srgb8`], [`Texture::from_linear8`]) keeps the bytes (4 per texel)
//! and decodes them on lookup, by a table for sRGB: its values are exactly the decoded bytes.
//! Its mip levels, means of values in [0, 1], are stored as 16-bit linear numbers (8 bytes per
//! texel, rounded to the nearest multiple of 1/65535, an error below 7.7·10⁻⁶). A texture of
//! f32 texels ([`Texture::new`]) keeps f32 at every level (16 bytes per texel).
//!
//! Sources: L. Williams, "Pyramidal Parametrics", SIGGRAPH '83 (Computer Graphics 17(3), 1–11);
//! IEC 61966-2-1:1999, "Default RGB colour space – sRGB"; I. E. Sutherland and G. W. Hodgman,
//! "Reentrant Polygon Clipping", CACM 17(1), 1974.
//!
//! ```
//! use glam::{Vec2, Vec4};
//! use strahl_scene::{Filter, Texture, Wrap};
//!
//! // A 2 × 1 texture: black left, white right.
//! let t = Texture::new(2, 1, vec![Vec4::ZERO, Vec4::ONE])?.with_wrap(Wrap::Clamp);
//! assert_eq!(t.lookup(Vec2::new(0.25, 0.5)), Vec4::ZERO); // the left texel's centre
//! assert_eq!(t.lookup(Vec2::new(0.5, 0.5)), Vec4::splat(0.5)); // halfway between the centres
//! let near = t.clone().with_filter(Filter::Nearest);
//! assert_eq!(near.lookup(Vec2::new(0.6, 0.5)), Vec4::ONE);
//! assert_eq!(t.levels(), 2); // 2 × 1 and 1 × 1
//! assert_eq!(t.texel(1, 0, 0), Vec4::splat(0.5));
//! # Ok::<(), strahl_scene::SceneError>(())
//! ```

use glam::{DVec2, DVec4, Vec2, Vec4};

use crate::SceneError;

/// The largest number of texels a texture may hold at level 0: 2²⁶.
pub const MAX_TEXELS: usize = 1 << 26;

/// How texel coordinates outside the texture map back onto it (see the [module docs](self)).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Wrap {
    /// Tile the texture: `x mod n`.
    #[default]
    Repeat,
    /// Extend the edge texels: `min(max(x, 0), n−1)`.
    Clamp,
    /// Tile with every other copy mirrored (period 2n).
    Mirror,
}

/// How [`Texture::lookup`] and [`Texture::lookup_footprint`] reconstruct values between texels.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Filter {
    /// The texel containing the point.
    Nearest,
    /// Bilinear interpolation of the four nearest texel centres on level 0.
    #[default]
    Bilinear,
    /// Mip-mapped: bilinear on the two levels nearest the footprint, blended (Williams 1983).
    /// Without a footprint it is [`Filter::Bilinear`] on level 0.
    Trilinear,
}

/// One level of the mip pyramid.
#[derive(Clone, Debug, PartialEq)]
struct Level {
    size: [u32; 2],
    texels: Texels,
}

/// Texel storage: lookups are bound by memory traffic, so texels are kept as small as their
/// source allows (see the [module docs](self#storage)).
#[derive(Clone, Debug, PartialEq)]
enum Texels {
    /// Linear f32 RGBA.
    Float(Vec<Vec4>),
    /// 8-bit RGBA as decoded from an image: colour channels sRGB-encoded (`srgb`) or linear,
    /// alpha linear.
    Bytes { data: Vec<[u8; 4]>, srgb: bool },
    /// 16-bit linear RGBA in [0, 1] (the mip levels of an 8-bit texture).
    Unorm16(Vec<[u16; 4]>),
}

/// The sRGB decoding of every byte value.
static SRGB: std::sync::LazyLock<[f32; 256]> =
    std::sync::LazyLock::new(|| std::array::from_fn(|i| srgb_to_linear(i as f32 / 255.0)));

impl Texels {
    #[inline]
    fn get(&self, i: usize) -> Vec4 {
        match self {
            Self::Float(v) => v[i],
            Self::Bytes { data, srgb } => {
                let [r, g, b, a] = data[i];
                if *srgb {
                    let lut = &*SRGB;
                    Vec4::new(
                        lut[usize::from(r)],
                        lut[usize::from(g)],
                        lut[usize::from(b)],
                        f32::from(a) / 255.0,
                    )
                } else {
                    Vec4::from_array([r, g, b, a].map(f32::from)) / 255.0
                }
            }
            Self::Unorm16(v) => Vec4::from_array(v[i].map(f32::from)) / 65535.0,
        }
    }

    fn len(&self) -> usize {
        match self {
            Self::Float(v) => v.len(),
            Self::Bytes { data, .. } => data.len(),
            Self::Unorm16(v) => v.len(),
        }
    }

    fn iter(&self) -> impl Iterator<Item = Vec4> + '_ {
        (0..self.len()).map(|i| self.get(i))
    }
}

/// A linear RGBA texture with its mip pyramid, wrap mode and filter (see the [module
/// docs](self)).
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    /// The mip pyramid; level 0 is the image.
    levels: Vec<Level>,
    wrap: Wrap,
    filter: Filter,
}

impl Texture {
    /// A `width × height` texture of linear RGBA `texels`, row by row, row 0 the top row of the
    /// image, with [`Wrap::Repeat`] and [`Filter::Bilinear`]. Builds the mip pyramid.
    ///
    /// # Errors
    ///
    /// [`SceneError::OutOfRange`] if `width` or `height` is zero or `texels.len()` is not
    /// `width · height`; [`SceneError::TooLarge`] if `width · height` exceeds [`MAX_TEXELS`] (the
    /// sizes are checked before the length); [`SceneError::NonFinite`] or
    /// [`SceneError::OutOfRange`] naming `texel (x, y)` if a component is NaN, infinite or
    /// negative.
    pub fn new(width: u32, height: u32, texels: Vec<Vec4>) -> Result<Self, SceneError> {
        let n = texel_count(width, height)?;
        check_len(texels.len(), n, width, height, 1)?;
        for (k, t) in texels.iter().enumerate() {
            let what = || format!("texel ({}, {})", k % width as usize, k / width as usize);
            if let Some(value) = t.to_array().into_iter().find(|c| !c.is_finite()) {
                return Err(SceneError::NonFinite {
                    what: what(),
                    value,
                });
            }
            if let Some(value) = t.to_array().into_iter().find(|&c| c < 0.0) {
                return Err(SceneError::OutOfRange {
                    what: what(),
                    value,
                    range: "[0, ∞)",
                });
            }
        }
        Ok(Self::pyramid(Level {
            size: [width, height],
            texels: Texels::Float(texels),
        }))
    }

    /// The texture of level 0 `base`, with its mip levels.
    fn pyramid(base: Level) -> Self {
        // Each level from the one above in f32 (not from its 16-bit rounding, so the
        // rounding errors do not add up level by level).
        let float = matches!(base.texels, Texels::Float(_));
        let mut above: Vec<Vec4> = base.texels.iter().collect();
        let mut size = base.size;
        let mut levels = vec![base];
        while let Some((next, texels)) = halve(size, &above) {
            // Float stays float; the means of 8-bit texels (in [0, 1]) are 16-bit, rounded to
            // the nearest multiple of 1/65535.
            let stored = if float {
                Texels::Float(texels.clone())
            } else {
                Texels::Unorm16(
                    texels
                        .iter()
                        .map(|t| {
                            let q = (t.clamp(Vec4::ZERO, Vec4::ONE) * 65535.0).round();
                            q.to_array().map(|c| c as u16)
                        })
                        .collect(),
                )
            };
            levels.push(Level {
                size: next,
                texels: stored,
            });
            (size, above) = (next, texels);
        }
        Self {
            levels,
            wrap: Wrap::default(),
            filter: Filter::default(),
        }
    }

    /// A 1 × 1 texture of `value` (any components, unchecked: a constant factor).
    #[must_use]
    pub fn constant(value: Vec4) -> Self {
        Self {
            levels: vec![Level {
                size: [1, 1],
                texels: Texels::Float(vec![value]),
            }],
            wrap: Wrap::default(),
            filter: Filter::default(),
        }
    }

    /// A texture from 8-bit RGBA, row by row from the top: the colour channels decoded by
    /// [`srgb_to_linear`], alpha linear (`a/255`).
    ///
    /// # Errors
    ///
    /// As [`Texture::new`], with `rgba.len()` to be `4 · width · height`.
    pub fn from_srgb8(width: u32, height: u32, rgba: &[u8]) -> Result<Self, SceneError> {
        Self::from_bytes(width, height, rgba, true)
    }

    /// A texture from 8-bit RGBA, row by row from the top, every channel linear (`c/255`): for
    /// data such as normal maps and metallic-roughness.
    ///
    /// # Errors
    ///
    /// As [`Texture::new`], with `rgba.len()` to be `4 · width · height`.
    pub fn from_linear8(width: u32, height: u32, rgba: &[u8]) -> Result<Self, SceneError> {
        Self::from_bytes(width, height, rgba, false)
    }

    /// RGBA8 bytes kept as bytes, decoded on lookup (sRGB colour channels if `srgb`).
    fn from_bytes(width: u32, height: u32, rgba: &[u8], srgb: bool) -> Result<Self, SceneError> {
        let n = texel_count(width, height)?;
        check_len(rgba.len(), n, width, height, 4)?;
        let data = rgba
            .chunks_exact(4)
            .map(|p| [p[0], p[1], p[2], p[3]])
            .collect();
        Ok(Self::pyramid(Level {
            size: [width, height],
            texels: Texels::Bytes { data, srgb },
        }))
    }

    /// The texture with the wrap mode `wrap`.
    #[must_use]
    pub fn with_wrap(self, wrap: Wrap) -> Self {
        Self { wrap, ..self }
    }

    /// The texture with the filter `filter`.
    #[must_use]
    pub fn with_filter(self, filter: Filter) -> Self {
        Self { filter, ..self }
    }

    /// `[width, height]` of level 0.
    #[must_use]
    pub fn resolution(&self) -> [u32; 2] {
        self.levels[0].size
    }

    /// The number of mip levels, `⌊log₂ max(w, h)⌋ + 1`.
    #[must_use]
    pub fn levels(&self) -> usize {
        self.levels.len()
    }

    /// The wrap mode.
    #[must_use]
    pub fn wrap(&self) -> Wrap {
        self.wrap
    }

    /// The filter.
    #[must_use]
    pub fn filter(&self) -> Filter {
        self.filter
    }

    /// Texel `(x, y)` of `level` with the wrap mode applied to any integer `x`, `y`.
    ///
    /// # Panics
    ///
    /// If `level >= self.levels()`.
    #[must_use]
    pub fn texel(&self, level: usize, x: i64, y: i64) -> Vec4 {
        let l = &self.levels[level];
        let [w, h] = l.size;
        let (x, y) = (wrap(self.wrap, x, w), wrap(self.wrap, y, h));
        l.texels.get(y * w as usize + x)
    }

    /// The filtered value at `uv` (u left → right, v top → bottom, texel centres at
    /// `((x+½)/w, (y+½)/h)`): [`Filter::Nearest`], the texel containing `uv`;
    /// [`Filter::Bilinear`] and [`Filter::Trilinear`], bilinear on level 0. Coordinates are
    /// converted to texels in f64, so the nearest texel is exact. Non-finite coordinates do not
    /// panic; the value is then unspecified (NaN for the bilinear filters).
    #[must_use]
    pub fn lookup(&self, uv: Vec2) -> Vec4 {
        match self.filter {
            Filter::Nearest => self.nearest(uv),
            Filter::Bilinear | Filter::Trilinear => self.bilinear(0, uv),
        }
    }

    /// [`Texture::lookup`] with a footprint: `width` is the filter width in uv units (e.g. the
    /// larger of the lengths of ∂uv/∂x and ∂uv/∂y). [`Filter::Trilinear`] takes the level
    /// `λ = log₂(width · max(w, h))` clamped to `[0, L−1]` and blends bilinear lookups on `⌊λ⌋`
    /// and `⌊λ⌋ + 1` by `λ − ⌊λ⌋` (Williams 1983); a NaN or non-positive `width` is level 0.
    /// [`Filter::Nearest`] and [`Filter::Bilinear`] ignore the footprint.
    #[must_use]
    pub fn lookup_footprint(&self, uv: Vec2, width: f32) -> Vec4 {
        if self.filter != Filter::Trilinear {
            return self.lookup(uv);
        }
        let [w, h] = self.resolution();
        let lambda = (width * w.max(h) as f32).log2();
        let top = (self.levels.len() - 1) as f32;
        if lambda.is_nan() || lambda <= 0.0 {
            return self.bilinear(0, uv);
        }
        let lambda = lambda.min(top);
        let l = lambda.floor();
        let f = lambda - l;
        let l = l as usize;
        let a = self.bilinear(l, uv);
        if f == 0.0 {
            return a;
        }
        a * (1.0 - f) + self.bilinear(l + 1, uv) * f
    }

    /// The component-wise largest level-0 texel.
    #[must_use]
    pub fn max_texel(&self) -> Vec4 {
        self.levels[0].texels.iter().fold(Vec4::ZERO, Vec4::max)
    }

    /// The mean of the level-0 texels, the average over one period (summed in f64; O(texels)).
    #[must_use]
    pub fn average(&self) -> Vec4 {
        let l = &self.levels[0];
        let sum: DVec4 = l.texels.iter().map(|t| t.as_dvec4()).sum();
        (sum / l.texels.len() as f64).as_vec4()
    }

    /// The level-0 texel containing `uv`.
    fn nearest(&self, uv: Vec2) -> Vec4 {
        let [w, h] = self.resolution();
        self.nearest_texel(uv.as_dvec2() * DVec2::new(f64::from(w), f64::from(h)))
    }

    /// The level-0 texel containing the point `p` in texel units.
    fn nearest_texel(&self, p: DVec2) -> Vec4 {
        // Saturating casts: NaN → 0, ±∞ → the extreme integers.
        self.texel(0, p.x.floor() as i64, p.y.floor() as i64)
    }

    /// Bilinear interpolation on `level`.
    fn bilinear(&self, level: usize, uv: Vec2) -> Vec4 {
        let l = &self.levels[level];
        let [w, h] = l.size;
        let s = uv.as_dvec2() * DVec2::new(f64::from(w), f64::from(h)) - 0.5;
        let s0 = s.floor();
        let f = (s - s0).as_vec2();
        // The two columns and the two rows, each wrapped once.
        let (x0, x1) = pair(self.wrap, s0.x as i64, w);
        let (y0, y1) = pair(self.wrap, s0.y as i64, h);
        let (r0, r1) = (y0 * w as usize, y1 * w as usize);
        #[inline(always)]
        fn blend(get: impl Fn(usize) -> Vec4, r: [usize; 2], x: [usize; 2], f: Vec2) -> Vec4 {
            let top = get(r[0] + x[0]) * (1.0 - f.x) + get(r[0] + x[1]) * f.x;
            let bottom = get(r[1] + x[0]) * (1.0 - f.x) + get(r[1] + x[1]) * f.x;
            top * (1.0 - f.y) + bottom * f.y
        }
        let (r, x) = ([r0, r1], [x0, x1]);
        // One match on the storage per lookup, not per texel.
        match &l.texels {
            Texels::Float(v) => blend(|i| v[i], r, x, f),
            Texels::Bytes { data, srgb: true } => {
                let lut = &*SRGB;
                blend(
                    |i| {
                        let [r, g, b, a] = data[i];
                        Vec4::new(
                            lut[usize::from(r)],
                            lut[usize::from(g)],
                            lut[usize::from(b)],
                            f32::from(a) / 255.0,
                        )
                    },
                    r,
                    x,
                    f,
                )
            }
            texels => blend(|i| texels.get(i), r, x, f),
        }
    }
}

/// The next mip level of `size` f32 `texels` by the box filter, or `None` for 1 × 1.
fn halve(size: [u32; 2], texels: &[Vec4]) -> Option<([u32; 2], Vec<Vec4>)> {
    let [w, h] = size;
    if w == 1 && h == 1 {
        return None;
    }
    let (wx, wy) = (box_weights(w), box_weights(h));
    let mut next = Vec::with_capacity(wx.len() * wy.len());
    for ty in &wy {
        for tx in &wx {
            let mut v = Vec4::ZERO;
            for &(y, ay) in ty {
                let row = &texels[y * w as usize..];
                for &(x, ax) in tx {
                    v += row[x] * (ax * ay);
                }
            }
            next.push(v);
        }
    }
    Some(([wx.len() as u32, wy.len() as u32], next))
}

/// Per texel of the next level along an axis of `n` texels, its source texels and weights: the
/// box filter over `[i·n/m, (i+1)·n/m)` with `m = max(⌊n/2⌋, 1)`.
fn box_weights(n: u32) -> Vec<Vec<(usize, f32)>> {
    let (n, m) = (n as usize, (n as usize / 2).max(1));
    // In units of 1/m: source texel j spans [j·m, (j+1)·m), target texel i spans [i·n, (i+1)·n).
    (0..m)
        .map(|i| {
            let (lo, hi) = (i * n, (i + 1) * n);
            (lo / m..hi.div_ceil(m))
                .map(|j| {
                    let overlap = hi.min((j + 1) * m) - lo.max(j * m);
                    (j, (overlap as f64 / n as f64) as f32)
                })
                .collect()
        })
        .collect()
}

/// Texel `i` along an axis of `n` texels under `wrap`.
fn wrap(wrap: Wrap, i: i64, n: u32) -> usize {
    let n = i64::from(n);
    let k = match wrap {
        Wrap::Repeat => i.rem_euclid(n),
        Wrap::Clamp => i.clamp(0, n - 1),
        Wrap::Mirror => {
            let m = i.rem_euclid(2 * n);
            if m < n { m } else { 2 * n - 1 - m }
        }
    };
    k as usize
}

/// `(wrap(i), wrap(i + 1))`, with one division at most.
fn pair(mode: Wrap, i: i64, n: u32) -> (usize, usize) {
    match mode {
        Wrap::Repeat => {
            let a = wrap(mode, i, n);
            (a, if a + 1 == n as usize { 0 } else { a + 1 })
        }
        Wrap::Clamp | Wrap::Mirror => (wrap(mode, i, n), wrap(mode, i.saturating_add(1), n)),
    }
}

/// Checks a texture size and returns its number of texels.
fn texel_count(width: u32, height: u32) -> Result<usize, SceneError> {
    for (what, v) in [("texture width", width), ("texture height", height)] {
        if v == 0 {
            return Err(SceneError::OutOfRange {
                what: what.into(),
                value: 0.0,
                range: "[1, 2²⁶]",
            });
        }
    }
    let n = u64::from(width) * u64::from(height);
    if n > MAX_TEXELS as u64 {
        return Err(SceneError::TooLarge {
            what: format!("texels of a {width}×{height} texture"),
            value: n,
            limit: MAX_TEXELS as u64,
        });
    }
    // n ≤ 2²⁶ fits every usize of 32 bits or more.
    Ok(n as usize)
}

/// Checks that a buffer holds `per` values for each of the `n` texels of a `width × height`
/// texture.
fn check_len(len: usize, n: usize, width: u32, height: u32, per: usize) -> Result<(), SceneError> {
    if len == n * per {
        return Ok(());
    }
    let (what, range) = if per == 1 {
        ("texels", "width · height")
    } else {
        ("bytes", "4 · width · height")
    };
    Err(SceneError::OutOfRange {
        what: format!("the number of {what} of a {width}×{height} texture"),
        value: len as f32,
        range,
    })
}

/// sRGB transfer function decoding (IEC 61966-2-1): an encoded value `c ∈ [0, 1]` to linear,
/// `c ≤ 0.04045 → c/12.92`, else `((c + 0.055)/1.055)^2.4`.
#[must_use]
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

mod average;

#[cfg(test)]
#[path = "texture_tests.rs"]
mod tests;
