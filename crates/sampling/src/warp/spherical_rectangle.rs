//! Sampling the solid angle that a rectangle subtends from a point, uniformly, with an
//! area-preserving map (Ureña, Fajardo and King 2013).
//!
//! In the rectangle's frame (x̂ and ŷ along its edges, ẑ = x̂ × ŷ turned to point away from the
//! rectangle's side, seen from p = 0) the rectangle is [x₀, x₁] × [y₀, y₁] at height z₀ < 0.
//! Its four corners seen from p span a spherical quadrilateral with inner angles γ₀ … γ₃ (the
//! angles between the planes through p and consecutive edges), and the solid angle is
//!
//! Ω = γ₀ + γ₁ + γ₂ + γ₃ − 2π
//!
//! (computed as the sum of two triangles' solid angles, which does not cancel when Ω is
//! small; the map itself needs only γ₂ and γ₃).
//!
//! The map: u₀ chooses x_u so that the sub-rectangle [x₀, x_u] × [y₀, y₁] subtends u₀ Ω (a
//! closed form in the edge-plane normals' z components b₀ and b₁ and k = 2π − γ₂ − γ₃, with
//! a_u = u₀ Ω + k); then u₁ chooses y_v on the segment x = x_u uniformly in the sine of the
//! elevation, h = y/√(x_u² + z₀² + y²) linear between h₀ and h₁. The Jacobian is constant, Ω,
//! so
//!
//! p(ω) = 1/Ω on the spherical rectangle,
//!
//! and strata of the square stay strata of the solid angle, which two spherical triangles
//! would not keep. The inverse ([`SphericalRectangle::invert`]) is u₀ = Ω(x₀ … x_u)/Ω (the
//! sub-rectangle's own solid angle) and u₁ = (h − h₀)/(h₁ − h₀).
//!
//! In f32, x_u = −z₀ c_u/√(1 − c_u²) and y_v = h d/√(1 − h²) cancel when the point is close
//! to the rectangle's plane (c_u, h → ±1); they are evaluated in forms without cancellation
//! (see [`SphericalRectangle::sample`]). The map still loses precision for small rectangles:
//! a_u spans only [k, k + Ω], and the absolute rounding of k (≈ 10⁻⁷) becomes a position
//! error ∝ 1/Ω: against the same map in f64, 3·10⁻³ of the rectangle's angular size at
//! Ω = 10⁻⁴, 1.5·10⁻⁴ at 10⁻³, 4·10⁻⁵ at 10⁻², below 10⁻⁶ from 0.1 to 5 sr and 3·10⁻⁵ at
//! 6.27 sr (this crate's `tests/spherical_accuracy.rs`). Renderers use it between
//! [`SphericalRectangle::MIN_SOLID_ANGLE`] and [`SphericalRectangle::MAX_SOLID_ANGLE`].
//!
//! Sources: C. Ureña, M. Fajardo and A. King, "An Area-Preserving Parametrization for
//! Spherical Rectangles", Computer Graphics Forum 32(4) (EGSR 2013); pbrt-v4
//! `SampleSphericalRectangle` (§A.5.6).

use std::f32::consts::TAU;

use glam::{Vec2, Vec3};

use super::spherical_triangle::{angle_between, triangle_solid_angle};

/// A rectangle as seen from a point, ready for uniform sampling of its solid angle.
///
/// ```
/// use glam::{Vec2, Vec3};
/// use strahl_sampling::warp::SphericalRectangle;
///
/// // A 2 × 1 rectangle at distance 1 above the origin.
/// let r = SphericalRectangle::new(Vec3::ZERO, Vec3::new(-1.0, 0.0, 1.0), 2.0 * Vec3::X, Vec3::Y)
///     .unwrap();
/// let y = r.sample(Vec2::new(0.25, 0.5));
/// assert!((y.z - 1.0).abs() < 1e-6 && y.x > -1.0 && y.x < 0.0);
/// assert!((r.invert(y) - Vec2::new(0.25, 0.5)).abs().max_element() < 1e-4);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphericalRectangle {
    origin: Vec3,
    x: Vec3,
    y: Vec3,
    z: Vec3,
    x0: f32,
    x1: f32,
    y0: f32,
    y1: f32,
    z0: f32,
    b0: f32,
    b1: f32,
    /// 1 − b₀².
    b0_perp2: f32,
    k: f32,
    solid_angle: f32,
}

/// 1 − h and 1 + h for h = y/√(d² + y²), each without cancellation: for y ≥ 0,
/// 1 − h = d²/(r(r + y)) with r = √(d² + y²), and symmetrically for y < 0.
#[inline]
fn one_minus_plus_h(y: f32, d2: f32) -> (f32, f32) {
    let r = (d2 + y * y).sqrt();
    let small = d2 / (r * (r + y.abs()));
    let large = 1.0 + y.abs() / r;
    if y >= 0.0 {
        (small, large)
    } else {
        (large, small)
    }
}

/// The map's constants for the rectangle [x₀, x₁] × [y₀, y₁] at height z₀ ≠ 0 seen from the
/// origin: the z components b₀, b₁ of the normals of the planes through its edges y = y₀ and
/// y = y₁, 1 − b₀², and k = 2π − γ₂ − γ₃ (the inner angles at the corners on the edge
/// x = x₀).
fn constants(x0: f32, x1: f32, y0: f32, y1: f32, z0: f32) -> Option<(f32, f32, f32, f32)> {
    let v00 = Vec3::new(x0, y0, z0);
    let v10 = Vec3::new(x1, y0, z0);
    let v11 = Vec3::new(x1, y1, z0);
    let v01 = Vec3::new(x0, y1, z0);
    let n0 = v00.cross(v10).try_normalize()?;
    let n2 = v11.cross(v01).try_normalize()?;
    let n3 = v01.cross(v00).try_normalize()?;
    let g2 = angle_between(-n2, n3);
    let g3 = angle_between(-n3, n0);
    Some((n0.z, n2.z, n0.x * n0.x + n0.y * n0.y, TAU - g2 - g3))
}

/// The solid angle of the rectangle [x₀, x₁] × [y₀, y₁] at height z₀ seen from the origin, as
/// two triangles' (no cancellation when it is small).
fn solid_angle(x0: f32, x1: f32, y0: f32, y1: f32, z0: f32) -> f32 {
    let (a, b, c, d) = (
        Vec3::new(x0, y0, z0),
        Vec3::new(x1, y0, z0),
        Vec3::new(x1, y1, z0),
        Vec3::new(x0, y1, z0),
    );
    triangle_solid_angle(Vec3::ZERO, a, b, c) + triangle_solid_angle(Vec3::ZERO, a, c, d)
}

impl SphericalRectangle {
    /// The smallest solid angle (sr) for which renderers should use the map: above it the f32
    /// map is within 10⁻⁴ of the rectangle's angular size of the f64 map.
    pub const MIN_SOLID_ANGLE: f32 = 2e-3;

    /// The largest solid angle (sr) for which renderers should use the map (within 10⁻⁴ of
    /// the f64 map up to 6.24 sr).
    pub const MAX_SOLID_ANGLE: f32 = 6.2;

    /// The rectangle `corner + s·edge0 + t·edge1` (s, t ∈ [0, 1]; the edges must be
    /// orthogonal) as seen from `p`, or `None` if `p` is in its plane or the rectangle is
    /// degenerate.
    ///
    /// # Panics
    /// In debug builds, if the edges are not orthogonal (to 10⁻⁴ of their lengths' product).
    #[must_use]
    pub fn new(p: Vec3, corner: Vec3, edge0: Vec3, edge1: Vec3) -> Option<Self> {
        let (l0, l1) = (edge0.length(), edge1.length());
        debug_assert!(
            edge0.dot(edge1).abs() <= 1e-4 * l0 * l1,
            "edges not orthogonal"
        );
        let x = edge0.try_normalize()?;
        let y = edge1.try_normalize()?;
        let mut z = x.cross(y);
        let d = corner - p;
        let mut z0 = d.dot(z);
        if z0 > 0.0 {
            z = -z;
            z0 = -z0;
        }
        if z0.is_nan() || z0 == 0.0 {
            return None;
        }
        let (x0, y0) = (d.dot(x), d.dot(y));
        let (x1, y1) = (x0 + l0, y0 + l1);
        let (b0, b1, b0_perp2, k) = constants(x0, x1, y0, y1, z0)?;
        let solid_angle = solid_angle(x0, x1, y0, y1, z0);
        if solid_angle.is_nan() || solid_angle <= 0.0 {
            return None;
        }
        Some(Self {
            origin: p,
            x,
            y,
            z,
            x0,
            x1,
            y0,
            y1,
            z0,
            b0,
            b1,
            b0_perp2,
            k,
            solid_angle,
        })
    }

    /// The solid angle Ω (sr).
    #[must_use]
    #[inline]
    pub fn solid_angle(&self) -> f32 {
        self.solid_angle
    }

    /// The density of [`SphericalRectangle::sample`]: p(ω) = 1/Ω for every direction that
    /// hits the rectangle.
    #[must_use]
    #[inline]
    pub fn pdf(&self) -> f32 {
        1.0 / self.solid_angle
    }

    /// Maps u ∈ [0, 1)² to a point on the rectangle whose direction from p is uniform in
    /// solid angle (density [`SphericalRectangle::pdf`]). The square's corners map to the
    /// rectangle's: (0, 0) to `corner`, (1, 0) to `corner + edge0`, (0, 1) to
    /// `corner + edge1`.
    #[must_use]
    pub fn sample(&self, u: Vec2) -> Vec3 {
        let au = u.x * self.solid_angle + self.k;
        let fu = (au.cos() * self.b0 - self.b1) / au.sin();
        // x_u = −z₀ c_u/√(1 − c_u²) with c_u = sign(f_u)/√(f_u² + b₀²), written as
        // −z₀ sign(f_u)/√(f_u² − (1 − b₀²)), 1 − b₀² from the normal's other components
        // (no cancellation when c_u → ±1, the point close to the rectangle's plane).
        let xu = self.z0.abs().copysign(fu) / (fu * fu - self.b0_perp2).max(0.0).sqrt();
        let xu = if xu.is_nan() {
            self.x0
        } else {
            xu.clamp(self.x0, self.x1)
        };
        let d2 = xu * xu + self.z0 * self.z0;
        // h = y/√(d² + y²) uniform between h₀ and h₁; y = h d/√((1 − h)(1 + h)) with both
        // factors interpolated from their values at y₀ and y₁, computed without
        // cancellation (h near ±1 when the point is close to the rectangle's plane).
        let (m0, p0) = one_minus_plus_h(self.y0, d2);
        let (m1, p1) = one_minus_plus_h(self.y1, d2);
        let (m, p) = (m0 + u.y * (m1 - m0), p0 + u.y * (p1 - p0));
        let hv = 0.5 * (p - m);
        let yv = (hv * d2.sqrt() / (m * p).sqrt()).clamp(self.y0, self.y1);
        let yv = if yv.is_nan() { self.y1 } else { yv };
        self.origin + xu * self.x + yv * self.y + self.z0 * self.z
    }

    /// The inverse of [`SphericalRectangle::sample`]: the u ∈ [0, 1]² that maps to the point
    /// `q` on the rectangle (clamped to the square for points just outside).
    #[must_use]
    pub fn invert(&self, q: Vec3) -> Vec2 {
        let d = q - self.origin;
        let (xu, yv) = (
            d.dot(self.x).clamp(self.x0, self.x1),
            d.dot(self.y).clamp(self.y0, self.y1),
        );
        let u0 = if xu <= self.x0 {
            0.0
        } else {
            solid_angle(self.x0, xu, self.y0, self.y1, self.z0) / self.solid_angle
        };
        let d2 = xu * xu + self.z0 * self.z0;
        let (m0, p0) = one_minus_plus_h(self.y0, d2);
        let (m1, p1) = one_minus_plus_h(self.y1, d2);
        let (m, p) = one_minus_plus_h(yv, d2);
        // (h − h₀)/(h₁ − h₀) from the better-conditioned of 1 − h and 1 + h.
        let u1 = if yv >= 0.0 {
            (m0 - m) / (m0 - m1)
        } else {
            (p - p0) / (p1 - p0)
        };
        let u1 = if u1.is_finite() { u1 } else { 0.0 };
        Vec2::new(u0, u1).clamp(Vec2::ZERO, Vec2::ONE)
    }
}
