//! Sampling the solid angle that a triangle subtends from a point, uniformly.
//!
//! Seen from p, the triangle v₀v₁v₂ covers the spherical triangle with the unit vertices
//! A, B, C (Aᵢ = (vᵢ − p)/‖vᵢ − p‖) and the solid angle (Van Oosterom and Strackee 1983)
//!
//! tan(Ω/2) = |A · (B × C)| / (1 + A·B + B·C + C·A),
//!
//! where the triple product is computed from the triangle's own edges,
//! (v₀ − p) · ((v₁ − v₀) × (v₂ − v₀)) / (‖v₀ − p‖ ‖v₁ − p‖ ‖v₂ − p‖), which stays accurate for a
//! triangle far away (the unit vectors' differences would not). Uniform sampling has the
//! solid-angle density
//!
//! p(ω) = 1/Ω on the spherical triangle,
//!
//! which removes the 1/r² of area sampling: a receiver next to a light gets bounded weights.
//!
//! Arvo's map ("Stratified Sampling of Spherical Triangles", SIGGRAPH 1995): u₀ chooses the
//! sub-triangle ABC′ of area Â = u₀ Ω, with C′ on the arc AC (Girard's theorem, with α the
//! angle at A and cos c = A·B, gives cos |AC′| = q in closed form); u₁ chooses the point on
//! the arc from B to C′ with 1 − cos θ = u₁ (1 − C′·B), θ measured from B. The map is a
//! bijection with constant Jacobian Ω, so strata of the square stay strata of the solid angle.
//! The inverse ([`SphericalTriangle::invert`]) finds C′ as the intersection of the great
//! circles AC and Bω, then u₀ = area(ABC′)/Ω (from two sides and the angle α between them,
//! tan(Â/2) = t t′ sin α / (1 + t t′ cos α) with t, t′ the tangents of the half sides) and
//! u₁ = (1 − ω·B)/(1 − C′·B) (as in Arvo's `SphTri.C` and pbrt-v4's
//! `InvertSphericalTriangleSample`): a renderer that warps u before
//! the map (see [`bilinear`](super::bilinear)) needs it to evaluate the density of a given
//! direction.
//!
//! In f32, Arvo's closed form for cos |AC′| subtracts nearly equal numbers when Â is small
//! (a 10⁻³ error of the sub-triangle near the edge AB at Ω = 5·10⁻³): it is evaluated here in
//! a form without cancellation (see `c_prime`), and all 1 − cos terms as ‖x − y‖²/2, which
//! keeps the f32 map within 10⁻⁶ of the triangle's angular size against the same map in f64
//! from Ω = 5·10⁻⁷ to 4.5 sr (this crate's `tests/spherical_accuracy.rs`), once the vertices
//! are rotated so that AC is the longest side (otherwise a point 10⁻³ above an edge loses
//! 3·10⁻³ of the projected solid angle). Near 2π (the point next to the triangle's interior)
//! C′ becomes ill-conditioned: the error is 3·10⁻⁵ at Ω = 6.1 and 3·10⁻³ at 6.265. Renderers
//! use the map between [`SphericalTriangle::MIN_SOLID_ANGLE`] and
//! [`SphericalTriangle::MAX_SOLID_ANGLE`], and outside sample by area (small: the 1/r² over
//! the light is then nearly constant) or by the receiver's cosine lobe (large: the light
//! fills nearly the whole hemisphere).
//!
//! Sources: J. Arvo, "Stratified Sampling of Spherical Triangles", SIGGRAPH 1995; A. van
//! Oosterom and J. Strackee, "The Solid Angle of a Plane Triangle", IEEE Trans. Biomed. Eng.
//! 30(2), 1983; pbrt-v4 `SampleSphericalTriangle` (§A.5.6).

use std::f32::consts::PI;

use glam::{Vec2, Vec3};

/// The angle between the unit vectors `a` and `b`, accurate at 0 and π (2 asin(|a − b|/2)
/// rather than acos(a · b), which loses half the digits there).
///
/// ```
/// use glam::Vec3;
/// let tiny = Vec3::new(1.0, 1e-5, 0.0).normalize();
/// assert!((strahl_sampling::warp::angle_between(Vec3::X, tiny) - 1e-5).abs() < 1e-10);
/// ```
#[must_use]
#[inline]
pub fn angle_between(a: Vec3, b: Vec3) -> f32 {
    if a.dot(b) < 0.0 {
        PI - 2.0 * ((a + b).length() * 0.5).min(1.0).asin()
    } else {
        2.0 * ((b - a).length() * 0.5).min(1.0).asin()
    }
}

/// 1 − x · y for unit vectors, as ‖x − y‖²/2 (no cancellation when they are close).
#[inline]
pub(crate) fn one_minus_dot(x: Vec3, y: Vec3) -> f32 {
    0.5 * (x - y).length_squared()
}

/// The solid angle (sr) that the triangle `v0 v1 v2` subtends from `p` (either winding), by
/// Van Oosterom and Strackee's formula; 0 if `p` is in its plane.
#[must_use]
#[inline]
pub fn triangle_solid_angle(p: Vec3, v0: Vec3, v1: Vec3, v2: Vec3) -> f32 {
    let (d0, d1, d2) = (v0 - p, v1 - p, v2 - p);
    let (l0, l1, l2) = (d0.length(), d1.length(), d2.length());
    let triple = d0.dot((v1 - v0).cross(v2 - v0)).abs();
    let den = l0 * l1 * l2 + d0.dot(d1) * l2 + d1.dot(d2) * l0 + d2.dot(d0) * l1;
    let omega = 2.0 * triple.atan2(den);
    if omega.is_finite() { omega } else { 0.0 }
}

/// A triangle as seen from a point, ready for uniform sampling of its solid angle.
///
/// ```
/// use glam::{Vec2, Vec3};
/// use strahl_sampling::warp::SphericalTriangle;
///
/// let (v0, v1, v2) = (Vec3::new(0.0, 0.0, 1.0), Vec3::new(1.0, 0.0, 1.0), Vec3::new(0.0, 1.0, 1.0));
/// let tri = SphericalTriangle::new(Vec3::ZERO, v0, v1, v2).unwrap();
/// let w = tri.sample(Vec2::new(0.3, 0.6));
/// // The direction points into the triangle, and the inverse finds u again.
/// let hit = w * (1.0 / w.z);
/// assert!(hit.x > 0.0 && hit.y > 0.0 && hit.x + hit.y < 1.0);
/// assert!((tri.invert(w) - Vec2::new(0.3, 0.6)).abs().max_element() < 1e-4);
/// assert!((tri.pdf() * tri.solid_angle() - 1.0).abs() < 1e-6);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphericalTriangle {
    a: Vec3,
    b: Vec3,
    c: Vec3,
    /// The unit vector in the plane of A and C, orthogonal to A: C′ = q A + √(1 − q²) c_perp.
    c_perp: Vec3,
    sin_alpha: f32,
    cos_alpha: f32,
    alpha: f32,
    /// 1 − cos c = 1 − A · B.
    one_minus_cos_ab: f32,
    solid_angle: f32,
}

impl SphericalTriangle {
    /// The smallest solid angle (sr) for which renderers should use the map: above it the f32
    /// map is within 10⁻⁴ of the triangle's angular size of the f64 map (measured: 10⁻⁶ down
    /// to 5·10⁻⁷ sr).
    pub const MIN_SOLID_ANGLE: f32 = 1e-6;

    /// The largest solid angle (sr) for which renderers should use the map: up to it the f32
    /// map is within 10⁻⁴ of the f64 map (measured: 3·10⁻⁵ at 6.1 sr, 4·10⁻⁴ at 6.23 sr).
    pub const MAX_SOLID_ANGLE: f32 = 6.1;

    /// The triangle `v0 v1 v2` as seen from `p`, or `None` if `p` is a vertex or in the
    /// triangle's plane, or the triangle is degenerate (no solid angle to sample).
    #[must_use]
    pub fn new(p: Vec3, v0: Vec3, v1: Vec3, v2: Vec3) -> Option<Self> {
        let a = (v0 - p).try_normalize()?;
        let b = (v1 - p).try_normalize()?;
        let c = (v2 - p).try_normalize()?;
        let solid_angle = triangle_solid_angle(p, v0, v1, v2);
        // The map is well conditioned when its longest side is AC (the arc C′ moves along):
        // rotate the vertices so (measured: a 3·10⁻³ error of the projected solid angle at
        // a point 10⁻³ above an edge otherwise).
        let (ab, bc, ca) = (
            (a - b).length_squared(),
            (b - c).length_squared(),
            (c - a).length_squared(),
        );
        let (a, b, c) = if ab >= bc && ab >= ca {
            (b, c, a)
        } else if bc >= ca {
            (c, a, b)
        } else {
            (a, b, c)
        };
        if solid_angle.is_nan() || solid_angle <= 0.0 {
            return None;
        }
        let n_ab = a.cross(b).try_normalize()?;
        let n_ac = a.cross(c).try_normalize()?;
        let alpha = angle_between(n_ab, n_ac);
        let c_perp = (c - c.dot(a) * a).try_normalize()?;
        Some(Self {
            a,
            b,
            c,
            c_perp,
            sin_alpha: alpha.sin(),
            cos_alpha: alpha.cos(),
            alpha,
            one_minus_cos_ab: one_minus_dot(a, b),
            solid_angle,
        })
    }

    /// The solid angle Ω (sr).
    #[must_use]
    #[inline]
    pub fn solid_angle(&self) -> f32 {
        self.solid_angle
    }

    /// The density of [`SphericalTriangle::sample`]: p(ω) = 1/Ω for every ω in the
    /// spherical triangle.
    #[must_use]
    #[inline]
    pub fn pdf(&self) -> f32 {
        1.0 / self.solid_angle
    }

    /// The vertex C′ on the arc AC with area(ABC′) = `area`.
    #[inline]
    fn c_prime(&self, area: f32) -> Vec3 {
        // Arvo's q = cos |AC′| = ((v t − u s) cos α − v) / ((v s + u t) sin α), with
        // s + i t = e^{i(Â − α)}, u = t − cos α, v = s + sin α cos c, rewritten without
        // cancellation for small Â: u = 2 sin(Â/2) sin(α − Â/2),
        // v = 2 sin(Â/2) cos(α − Â/2) − sin α (1 − cos c), and
        // 1 − q = (2 sin²(Â/2) v + sin Â · u) / ((v s + u t) sin α).
        let (s, t) = (area - self.alpha).sin_cos();
        let (sh, ch) = (0.5 * area).sin_cos();
        let (sd, cd) = (self.alpha - 0.5 * area).sin_cos();
        let u = 2.0 * sh * sd;
        let v = 2.0 * sh * cd - self.sin_alpha * self.one_minus_cos_ab;
        let num = 2.0 * sh * sh * v + 2.0 * sh * ch * u;
        let den = (v * s + u * t) * self.sin_alpha;
        let omq = num / den;
        let omq = if omq.is_nan() {
            0.0
        } else {
            omq.clamp(0.0, 2.0)
        };
        (1.0 - omq) * self.a + (omq * (2.0 - omq)).max(0.0).sqrt() * self.c_perp
    }

    /// Maps u ∈ [0, 1)² to a unit direction in the spherical triangle, uniform in solid angle
    /// (density [`SphericalTriangle::pdf`]). u = (0, ·) goes to the arc from B to A, (·, 0)
    /// to B, (1, 1) to C (see [`SphericalTriangle::vertices`]).
    #[must_use]
    pub fn sample(&self, u: Vec2) -> Vec3 {
        let cp = self.c_prime(u.x * self.solid_angle);
        // 1 − cos θ from B, a fraction u₁ of the way to C′.
        let one_minus_z = u.y * one_minus_dot(cp, self.b);
        let z = 1.0 - one_minus_z;
        let sin = (one_minus_z * (2.0 - one_minus_z)).max(0.0).sqrt();
        let Some(t) = (cp - cp.dot(self.b) * self.b).try_normalize() else {
            return self.b;
        };
        (z * self.b + sin * t).normalize()
    }

    /// The inverse of [`SphericalTriangle::sample`]: the u ∈ [0, 1]² that maps to the unit
    /// direction `w` (clamped to the square for directions just outside).
    #[must_use]
    pub fn invert(&self, w: Vec3) -> Vec2 {
        let Some(cp) = self.b.cross(w).cross(self.c.cross(self.a)).try_normalize() else {
            // w is B (every u₀ maps there at u₁ = 0).
            return Vec2::ZERO;
        };
        let cp = if cp.dot(self.a + self.c) < 0.0 {
            -cp
        } else {
            cp
        };
        // The area of ABC′ from its sides c = |AB|, b′ = |AC′| and the angle α between them:
        // tan(Â/2) = t_c t_b sin α / (1 + t_c t_b cos α), t = tan(side/2) = |x − y|/|x + y|.
        // When b′ nears π the half tangent is ill-conditioned; Van Oosterom–Strackee on the
        // unit vectors is accurate there (the triangle is large).
        let half_tan = |x: Vec3, y: Vec3| (x - y).length() / (x + y).length();
        let tb = half_tan(self.a, cp);
        let sub = if tb <= 1.0 {
            let tt = half_tan(self.a, self.b) * tb;
            2.0 * (tt * self.sin_alpha).atan2(1.0 + tt * self.cos_alpha)
        } else {
            let triple = self.a.dot(self.b.cross(cp)).abs();
            let den = 1.0 + self.a.dot(self.b) + self.b.dot(cp) + cp.dot(self.a);
            2.0 * triple.atan2(den)
        };
        let u0 = sub / self.solid_angle;
        let den = one_minus_dot(cp, self.b);
        let u1 = if den > 0.0 {
            one_minus_dot(w, self.b) / den
        } else {
            0.0
        };
        Vec2::new(u0, u1).clamp(Vec2::ZERO, Vec2::ONE)
    }

    /// The unit vectors A, B, C toward the triangle's vertices, in the map's order (a
    /// rotation of v₀, v₁, v₂ that makes AC the longest side): the square's corner (0, 1)
    /// maps to A, (0, 0) and (1, 0) to B, (1, 1) to C.
    #[must_use]
    #[inline]
    pub fn vertices(&self) -> [Vec3; 3] {
        [self.a, self.b, self.c]
    }
}
