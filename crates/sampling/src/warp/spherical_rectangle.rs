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
//! small).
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
//! In f32 the map loses precision for small rectangles: a_u spans only [k, k + Ω], and the
//! absolute rounding of k (≈ 10⁻⁷) becomes a position error ∝ 1/Ω: against the same map in
//! f64, 3·10⁻³ of the rectangle's angular size at Ω = 10⁻⁴, 1.5·10⁻⁴ at 10⁻³, 4·10⁻⁵ at 10⁻²,
//! below 10⁻⁶ from 0.1 to 5 sr and 2·10⁻⁴ at 6.27 sr (this crate's `tests/spherical.rs`).
//! Renderers use it between [`SphericalRectangle::MIN_SOLID_ANGLE`] and
//! [`SphericalRectangle::MAX_SOLID_ANGLE`].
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
    k: f32,
    solid_angle: f32,
}

/// The solid angle of the rectangle [x₀, x₁] × [y₀, y₁] at height z₀ ≠ 0 seen from the origin,
/// with the z components b₀, b₁ of the normals of its edges y = y₀ and y = y₁, and
/// k = 2π − γ₂ − γ₃.
fn quad_angles(x0: f32, x1: f32, y0: f32, y1: f32, z0: f32) -> Option<(f32, f32, f32, f32)> {
    let v00 = Vec3::new(x0, y0, z0);
    let v10 = Vec3::new(x1, y0, z0);
    let v11 = Vec3::new(x1, y1, z0);
    let v01 = Vec3::new(x0, y1, z0);
    let n0 = v00.cross(v10).try_normalize()?;
    let n1 = v10.cross(v11).try_normalize()?;
    let n2 = v11.cross(v01).try_normalize()?;
    let n3 = v01.cross(v00).try_normalize()?;
    let g0 = angle_between(-n0, n1);
    let g1 = angle_between(-n1, n2);
    let g2 = angle_between(-n2, n3);
    let g3 = angle_between(-n3, n0);
    let k = TAU - g2 - g3;
    Some((g0 + g1 - k, n0.z, n2.z, k))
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
        let (_, b0, b1, k) = quad_angles(x0, x1, y0, y1, z0)?;
        // The angle sum cancels for small rectangles; two Van Oosterom–Strackee triangles
        // do not.
        let far = corner + edge0 + edge1;
        let solid_angle = triangle_solid_angle(p, corner, corner + edge0, far)
            + triangle_solid_angle(p, corner, far, corner + edge1);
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
        let cu = (1.0 / (fu * fu + self.b0 * self.b0).sqrt()).copysign(fu);
        let cu = cu.clamp(-1.0 + f32::EPSILON, 1.0 - f32::EPSILON);
        let xu = -(cu * self.z0) / ((1.0 - cu) * (1.0 + cu)).sqrt();
        let xu = if xu.is_nan() {
            self.x0
        } else {
            xu.clamp(self.x0, self.x1)
        };
        let d2 = xu * xu + self.z0 * self.z0;
        let h0 = self.y0 / (d2 + self.y0 * self.y0).sqrt();
        let h1 = self.y1 / (d2 + self.y1 * self.y1).sqrt();
        let hv = h0 + u.y * (h1 - h0);
        let hv2 = hv * hv;
        let yv = if hv2 < 1.0 - 1e-6 {
            (hv * d2.sqrt() / (1.0 - hv2).sqrt()).clamp(self.y0, self.y1)
        } else {
            self.y1
        };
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
            quad_angles(self.x0, xu, self.y0, self.y1, self.z0)
                .map_or(0.0, |(s, ..)| s / self.solid_angle)
        };
        let d2 = xu * xu + self.z0 * self.z0;
        let h0 = self.y0 / (d2 + self.y0 * self.y0).sqrt();
        let h1 = self.y1 / (d2 + self.y1 * self.y1).sqrt();
        let h = yv / (d2 + yv * yv).sqrt();
        let u1 = if h1 > h0 { (h - h0) / (h1 - h0) } else { 0.0 };
        Vec2::new(u0, u1).clamp(Vec2::ZERO, Vec2::ONE)
    }
}
