//! Orthonormal frames.

use glam::Vec3;

/// A right-handed orthonormal frame `(x, y, z)`, `x × y = z`.
///
/// Used to carry local directions (sampled around +z) into the world, e.g. around a surface
/// normal or an ideal reflection direction.
///
/// ```
/// use strahl_geometry::Frame;
/// use glam::Vec3;
///
/// let n = Vec3::new(1.0, 2.0, 3.0).normalize();
/// let frame = Frame::from_z(n);
/// let v = Vec3::new(0.3, -0.2, 0.9);
/// assert!((frame.to_local(frame.to_world(v)) - v).length() < 1e-6);
/// assert!((frame.to_world(Vec3::Z) - n).length() < 1e-6);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// First tangent.
    pub x: Vec3,
    /// Second tangent.
    pub y: Vec3,
    /// The axis the frame was built around.
    pub z: Vec3,
}

impl Frame {
    /// The frame of the world axes.
    pub const IDENTITY: Self = Self {
        x: Vec3::X,
        y: Vec3::Y,
        z: Vec3::Z,
    };

    /// A frame around the unit vector `z`, by the branchless construction of Duff, Burgess,
    /// Christensen, Hery, Kensler, Liani and Villemin, "Building an Orthonormal Basis,
    /// Revisited" (JCGT 2017). Continuous except across `z.z = 0`'s sign change.
    ///
    /// # Panics
    /// In debug builds, if `z` is not of unit length (within 1e-3).
    #[inline]
    #[must_use]
    pub fn from_z(z: Vec3) -> Self {
        debug_assert!(
            (z.length_squared() - 1.0).abs() < 1e-3,
            "Frame::from_z needs a unit vector"
        );
        let sign = 1.0_f32.copysign(z.z);
        let a = -1.0 / (sign + z.z);
        let b = z.x * z.y * a;
        let x = Vec3::new(1.0 + sign * z.x * z.x * a, sign * b, -sign * z.x);
        let y = Vec3::new(b, sign + z.y * z.y * a, -z.y);
        Self { x, y, z }
    }

    /// The coordinates of the world vector `v` in this frame.
    #[inline]
    #[must_use]
    pub fn to_local(&self, v: Vec3) -> Vec3 {
        Vec3::new(v.dot(self.x), v.dot(self.y), v.dot(self.z))
    }

    /// The world vector whose coordinates in this frame are `v`.
    #[inline]
    #[must_use]
    pub fn to_world(&self, v: Vec3) -> Vec3 {
        v.x * self.x + v.y * self.y + v.z * self.z
    }
}
