//! Rays: an origin, a direction, an open parameter interval and a time.

use glam::Vec3;

/// A ray `r(t) = origin + t · direction` restricted to the open interval `t_min < t < t_max`,
/// at an instant `time ∈ [0, 1]` of the shutter interval (for motion blur).
///
/// The direction need not be normalised: `t` is measured in units of its length, so a shadow ray
/// from `p` to `q` can use `direction = q − p` and `t_max` just below 1.
///
/// ```
/// use strahl_geometry::Ray;
/// use glam::Vec3;
///
/// let ray = Ray::new(Vec3::ZERO, Vec3::X).with_range(0.0, 10.0).with_time(0.5);
/// assert_eq!(ray.at(2.0), Vec3::new(2.0, 0.0, 0.0));
/// assert!(ray.contains(9.9) && !ray.contains(10.0));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Where the ray starts.
    pub origin: Vec3,
    /// The direction; not necessarily of unit length.
    pub direction: Vec3,
    /// Hits at `t ≤ t_min` are ignored.
    pub t_min: f32,
    /// Hits at `t ≥ t_max` are ignored; closest-hit queries shrink it as they go.
    pub t_max: f32,
    /// The instant within the shutter interval at which the ray samples the scene, as a
    /// fraction: 0 at shutter open, 1 at shutter close. A primitive that moves by `motion` over
    /// the shutter interval is at `position + time · motion`.
    pub time: f32,
}

impl Ray {
    /// A ray over `0 < t < ∞` at time 0.
    #[inline]
    #[must_use]
    pub const fn new(origin: Vec3, direction: Vec3) -> Self {
        Self {
            origin,
            direction,
            t_min: 0.0,
            t_max: f32::INFINITY,
            time: 0.0,
        }
    }

    /// The same ray restricted to `t_min < t < t_max`.
    #[inline]
    #[must_use]
    pub const fn with_range(self, t_min: f32, t_max: f32) -> Self {
        Self {
            t_min,
            t_max,
            ..self
        }
    }

    /// The same ray at another instant of the shutter interval.
    #[inline]
    #[must_use]
    pub const fn with_time(self, time: f32) -> Self {
        Self { time, ..self }
    }

    /// The point `origin + t · direction`.
    ///
    /// For a point on a surface that a secondary ray starts from, prefer the shape's own
    /// reconstruction (see [`crate::Primitive::surface_point`]): it is more accurate far from
    /// the ray's origin.
    #[inline]
    #[must_use]
    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + t * self.direction
    }

    /// Whether `t` lies in the ray's open interval `(t_min, t_max)`.
    #[inline]
    #[must_use]
    pub fn contains(&self, t: f32) -> bool {
        t > self.t_min && t < self.t_max
    }

    /// Whether origin, direction and the interval bounds are free of NaN, the origin and
    /// direction are finite and the direction is not zero.
    #[must_use]
    pub fn is_valid(&self) -> bool {
        self.origin.is_finite()
            && self.direction.is_finite()
            && self.direction != Vec3::ZERO
            && !self.t_min.is_nan()
            && !self.t_max.is_nan()
            && self.time.is_finite()
    }
}
