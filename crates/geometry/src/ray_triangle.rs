//! Watertight ray–triangle intersection.
//!
//! Woop, Benthin and Wald, "Watertight Ray/Triangle Intersection", JCGT 2(1), 2013. The ray is
//! turned into the +z axis of a sheared frame: with `k_z` the dominant axis of the direction
//! `d` and `k_x, k_y` the other two (swapped when `d[k_z] < 0`, to keep the winding),
//!
//! ```text
//! S_x = d[k_x] / d[k_z],  S_y = d[k_y] / d[k_z],  S_z = 1 / d[k_z]
//! A = v0 − o,  A′_x = A[k_x] − S_x A[k_z],  A′_y = A[k_y] − S_y A[k_z]   (likewise B, C)
//! U = C′_x B′_y − C′_y B′_x,  V = A′_x C′_y − A′_y C′_x,  W = B′_x A′_y − B′_y A′_x
//! ```
//!
//! The ray passes through the triangle iff `U, V, W` do not have opposite signs; zero counts
//! as inside. `U, V, W` are 2D edge functions of the projected vertices, and a shared edge of
//! two triangles is evaluated from the same two transformed vertices in the opposite order, so
//! its edge function is exactly negated (IEEE subtraction is antisymmetric): a ray through a
//! shared edge or vertex of a closed mesh cannot miss both triangles. When an edge function
//! rounds to exactly zero it is recomputed in f64, as the paper does, so that the inside test
//! of rays that pass through a vertex or an edge is decided by the more precise sign.
//!
//! With `det = U + V + W` and `T = U S_z A[k_z] + V S_z B[k_z] + W S_z C[k_z]`, the hit is at
//! `t = T / det` with barycentrics `(U, V, W) / det`.
//!
//! The permutation and shear are one matrix `M` per ray, with rows `e_{k_x} − S_x e_{k_z}`,
//! `e_{k_y} − S_y e_{k_z}` and `S_z e_{k_z}`: `(A′_x, A′_y, A_z S_z) = M (v0 − o)`. Each row has
//! two non-zero entries, one of them exactly 1, so the product rounds exactly like the
//! paper's `A[k_x] − S_x A[k_z]` (the other terms are exact zeros) and stays one SIMD
//! matrix–vector product instead of data-dependent indexing.

use glam::{Mat3A, Vec2, Vec3, Vec3A};

use crate::{Hit, Ray, Triangle};

/// A ray prepared for watertight triangle tests: its dominant axis and shear, computed once.
///
/// ```
/// use strahl_geometry::{Ray, Triangle, WatertightRay};
/// use glam::Vec3;
///
/// let ray = WatertightRay::new(&Ray::new(Vec3::new(0.0, 0.0, -1.0), Vec3::Z));
/// // A ray exactly through the shared edge of two triangles hits one of them.
/// let a = Triangle::new(Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, 1.0, 0.0), Vec3::new(-1.0, 1.0, 0.0));
/// let b = Triangle::new(Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0), Vec3::new(1.0, 1.0, 0.0));
/// assert!(ray.intersect(&a).is_some() || ray.intersect(&b).is_some());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WatertightRay {
    origin: Vec3A,
    /// The transposed shear `M`: column j of `shear` is row j of `M`.
    shear: Mat3A,
    t_min: f32,
    t_max: f32,
    /// `[k_x, k_y, k_z]`.
    axes: [u8; 3],
    /// `(S_x, S_y, S_z)`.
    coefficients: Vec3,
}

impl WatertightRay {
    /// Prepares `ray` for triangle tests over its interval `(t_min, t_max)`.
    #[inline]
    #[must_use]
    pub fn new(ray: &Ray) -> Self {
        let d = ray.direction;
        let kz = d.abs().max_position();
        let mut kx = (kz + 1) % 3;
        let mut ky = (kx + 1) % 3;
        if d[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        // One vector division: per lane exactly `d[kx] / d[kz]`, `d[ky] / d[kz]`, `1 / d[kz]`.
        let s = Vec3A::new(d[kx], d[ky], 1.0) / Vec3A::splat(d[kz]);
        let (sx, sy, sz) = (s.x, s.y, s.z);
        let e = |k: usize| Vec3A::AXES[k];
        // Rows of M as the columns of its transpose; M · a = (rowₓ · a, row_y · a, row_z · a).
        let rows = Mat3A::from_cols(e(kx) - sx * e(kz), e(ky) - sy * e(kz), sz * e(kz));
        Self {
            origin: ray.origin.into(),
            shear: rows.transpose(),
            t_min: ray.t_min,
            t_max: ray.t_max,
            axes: [kx as u8, ky as u8, kz as u8],
            coefficients: Vec3::new(sx, sy, sz),
        }
    }

    /// The permutation `[k_x, k_y, k_z]`: `k_z` is the dominant axis of the direction.
    #[inline]
    #[must_use]
    pub fn axes(&self) -> [usize; 3] {
        self.axes.map(usize::from)
    }

    /// The shear coefficients `(S_x, S_y, S_z)`, for callers that evaluate the same test on
    /// several triangles at once (SIMD): with them, `A′_x = A[k_x] − S_x A[k_z]`,
    /// `A′_y = A[k_y] − S_y A[k_z]` and `A′_z = S_z A[k_z]` round exactly as this type's test
    /// does (up to the sign of a zero).
    #[inline]
    #[must_use]
    pub fn coefficients(&self) -> Vec3 {
        self.coefficients
    }

    /// The same prepared ray with another interval end, e.g. the closest hit found so far.
    #[inline]
    #[must_use]
    pub const fn with_t_max(self, t_max: f32) -> Self {
        Self { t_max, ..self }
    }

    /// The upper end of the ray's interval.
    #[inline]
    #[must_use]
    pub const fn t_max(&self) -> f32 {
        self.t_max
    }

    /// The hit with `triangle` in `(t_min, t_max)`, or `None`. Degenerate triangles are missed.
    #[inline]
    #[must_use]
    pub fn intersect(&self, triangle: &Triangle) -> Option<Hit> {
        self.intersect_vertices(triangle.v0, triangle.v1, triangle.v2)
    }

    /// [`WatertightRay::intersect`] on three vertices, for callers that store meshes indexed.
    #[inline]
    #[must_use]
    pub fn intersect_vertices(&self, v0: Vec3, v1: Vec3, v2: Vec3) -> Option<Hit> {
        let a = self.shear * (Vec3A::from(v0) - self.origin);
        let b = self.shear * (Vec3A::from(v1) - self.origin);
        let c = self.shear * (Vec3A::from(v2) - self.origin);
        let (ax, ay, bx, by, cx, cy) = (a.x, a.y, b.x, b.y, c.x, c.y);

        let mut u = cx * by - cy * bx;
        let mut v = ax * cy - ay * cx;
        let mut w = bx * ay - by * ax;
        if u == 0.0 || v == 0.0 || w == 0.0 {
            let (ax, ay, bx, by, cx, cy) = (
                ax as f64, ay as f64, bx as f64, by as f64, cx as f64, cy as f64,
            );
            u = (cx * by - cy * bx) as f32;
            v = (ax * cy - ay * cx) as f32;
            w = (bx * ay - by * ax) as f32;
        }
        if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
            return None;
        }
        let det = u + v + w;
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        let t_scaled = u * a.z + v * b.z + w * c.z;
        // t = t_scaled / det must lie in (t_min, t_max); compare without dividing.
        let sign = det.signum();
        let t_signed = t_scaled * sign;
        let det_abs = det.abs();
        if !(t_signed > self.t_min * det_abs && t_signed < self.t_max * det_abs) {
            return None;
        }
        let inv_det = 1.0 / det;
        let t = t_scaled * inv_det;
        // The scaled comparison can admit a t that rounds onto an end of the interval.
        if !(t > self.t_min && t < self.t_max) {
            return None;
        }
        Some(Hit {
            t,
            primitive: 0,
            uv: Vec2::new(v * inv_det, w * inv_det),
        })
    }
}
