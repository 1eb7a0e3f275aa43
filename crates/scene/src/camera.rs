//! The camera: a pinhole or a thin lens, with a shutter interval.
//!
//! Right-handed: with the view direction `w = normalize(look_at − position)`, image right is
//! `r = normalize(w × up)` and image up `u = r × w`. Pixel (0, 0) is the top-left pixel; the
//! film position `(x, y) = (i + s, j + t)`, `s, t ∈ [0, 1)`, of column i, row j maps to
//!
//! ```text
//! sx = (2x / W − 1) · tan(fov / 2) · W / H,   sy = (1 − 2y / H) · tan(fov / 2)
//! d  = normalize(w + sx · r + sy · u)
//! ```
//!
//! (the Cornell box data's convention). A pinhole ray starts at `position` along `d`. A thin
//! lens of radius `a` focused at distance `f` along `w` (Cook, Porter and Carpenter 1984; Kolb
//! et al. 1995) traces from the lens point `q = position + a (ξₓ r + ξ_y u)`, ξ uniform on the
//! unit disk, toward `p = position + d · f / (d · w)` on the plane of focus. A pixel's value is
//! the box-filtered mean radiance over its square (and the lens and the shutter).

use glam::{Vec2, Vec3};
use strahl_geometry::{Aabb, Ray};
use strahl_sampling::warp::square_to_disk_concentric;

use crate::error::finite3;
use crate::{MAX_PIXELS, SceneError};

/// The largest image side accepted (the pixel count is limited by [`MAX_PIXELS`]).
pub const MAX_RESOLUTION: u32 = 1 << 16;

/// A pinhole or thin-lens camera.
///
/// ```
/// use strahl_scene::Camera;
/// use glam::{Vec2, Vec3};
///
/// let cam = Camera::new(Vec3::new(0.0, 0.0, -5.0), Vec3::ZERO, Vec3::Y, 40.0, 64, 64);
/// let centre = cam.ray(Vec2::new(32.0, 32.0), Vec2::ZERO, 0.0);
/// assert!((centre.direction - Vec3::Z).length() < 1e-6);
/// // Image right is world −x for a camera looking along +z with +y up.
/// assert!(cam.ray(Vec2::new(63.0, 32.0), Vec2::ZERO, 0.0).direction.x < 0.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// The eye point (the lens centre).
    pub position: Vec3,
    /// A point on the optical axis.
    pub look_at: Vec3,
    /// The up direction (need not be orthogonal to the view direction).
    pub up: Vec3,
    /// The full vertical field of view in degrees, in (0, 180).
    pub vertical_fov_degrees: f32,
    /// Image width and height in pixels.
    pub resolution: [u32; 2],
    /// Thin-lens aperture radius; 0 is a pinhole.
    pub aperture_radius: f32,
    /// Distance of the plane in focus along the view direction (used when the aperture is > 0).
    pub focus_distance: f32,
    /// The interval `[open, close]` over which a ray's time is spread.
    pub shutter: [f32; 2],
    /// How far the camera (eye and look-at point together) moves over the shutter interval,
    /// linearly: a ray at shutter fraction t starts from `position + t · motion`.
    pub motion: Vec3,
}

impl Camera {
    /// A pinhole camera of `width` × `height` pixels with the shutter at [0, 0].
    #[must_use]
    pub fn new(
        position: Vec3,
        look_at: Vec3,
        up: Vec3,
        vertical_fov_degrees: f32,
        width: u32,
        height: u32,
    ) -> Self {
        Self {
            position,
            look_at,
            up,
            vertical_fov_degrees,
            resolution: [width, height],
            aperture_radius: 0.0,
            focus_distance: 0.0,
            shutter: [0.0, 0.0],
            motion: Vec3::ZERO,
        }
    }

    /// A pinhole camera that frames `bounds` for scenes that come without one (OBJ, glTF):
    /// from the front (glTF's convention: the asset faces +z, so the eye is on +z looking
    /// toward −z), +y up, a 40° vertical field of view, at the distance where the bounding
    /// sphere fills the smaller of the two fields of view.
    ///
    /// # Panics
    /// If `bounds` is empty.
    #[must_use]
    pub fn framing(bounds: Aabb, width: u32, height: u32) -> Self {
        assert!(!bounds.is_empty(), "Camera::framing needs a non-empty box");
        let fov = 40.0_f32;
        let center = bounds.center();
        let radius = (0.5 * bounds.extent().length()).max(f32::MIN_POSITIVE);
        let aspect = width as f32 / height.max(1) as f32;
        let half = (fov.to_radians() * 0.5).tan();
        let half_min = half.min(half * aspect).atan();
        let distance = radius / half_min.sin();
        Self::new(
            center + Vec3::Z * distance,
            center,
            Vec3::Y,
            fov,
            width,
            height,
        )
    }

    /// The same camera with a thin lens of `aperture_radius`, focused at `focus_distance`.
    #[must_use]
    pub fn with_thin_lens(self, aperture_radius: f32, focus_distance: f32) -> Self {
        Self {
            aperture_radius,
            focus_distance,
            ..self
        }
    }

    /// The same camera with the shutter open over `[open, close]`.
    #[must_use]
    pub fn with_shutter(self, open: f32, close: f32) -> Self {
        Self {
            shutter: [open, close],
            ..self
        }
    }

    /// The same camera moving by `motion` over the shutter interval.
    #[must_use]
    pub fn with_motion(self, motion: Vec3) -> Self {
        Self { motion, ..self }
    }

    /// The same camera at another resolution.
    #[must_use]
    pub fn with_resolution(self, width: u32, height: u32) -> Self {
        Self {
            resolution: [width, height],
            ..self
        }
    }

    /// Image width in pixels.
    #[must_use]
    pub fn width(&self) -> u32 {
        self.resolution[0]
    }

    /// Image height in pixels.
    #[must_use]
    pub fn height(&self) -> u32 {
        self.resolution[1]
    }

    /// Whether the camera has a lens to sample (aperture > 0).
    #[must_use]
    pub fn is_thin_lens(&self) -> bool {
        self.aperture_radius > 0.0
    }

    /// The orthonormal frame `(right, up, view)` of the image.
    #[must_use]
    pub fn frame(&self) -> (Vec3, Vec3, Vec3) {
        let w = (self.look_at - self.position).normalize_or(Vec3::Z);
        let r = w.cross(self.up).normalize_or(Vec3::X);
        (r, r.cross(w), w)
    }

    /// The primary ray through film position `film` (pixel coordinates, (0, 0) the top-left
    /// corner of the image, x right, y down), lens sample `lens` ∈ [0, 1)² (ignored for a
    /// pinhole) and shutter sample `time` ∈ [0, 1) (the ray's time is that fraction of the
    /// shutter interval, see [`Ray::time`]). The direction has unit length.
    #[must_use]
    pub fn ray(&self, film: Vec2, lens: Vec2, time: f32) -> Ray {
        self.rays().ray(film, lens, time)
    }

    /// The camera's constants (frame, film scale, lens) computed once, for generating many
    /// rays: [`CameraRays::ray`] returns exactly what [`Camera::ray`] does.
    #[must_use]
    pub fn rays(&self) -> CameraRays {
        let (r, u, w) = self.frame();
        let (width, height) = (self.width() as f32, self.height() as f32);
        let tan = (self.vertical_fov_degrees.to_radians() * 0.5).tan();
        CameraRays {
            r,
            u,
            w,
            width,
            height,
            tan,
            aspect: width / height,
            position: self.position,
            motion: self.motion,
            aperture_radius: self.aperture_radius,
            focus_distance: self.focus_distance,
        }
    }

    /// Checks that the camera can form an image: finite vectors, `look_at` away from
    /// `position`, `up` not along the view, a field of view in (0°, 180°), a resolution of
    /// 1 to [`MAX_RESOLUTION`] per side and at most [`MAX_PIXELS`], an aperture ≥ 0 with a
    /// positive focus distance, and a shutter with `open ≤ close`.
    ///
    /// # Errors
    /// The first problem found, naming the field.
    pub fn validate(&self) -> Result<(), SceneError> {
        finite3(|| "camera: position".into(), self.position)?;
        finite3(|| "camera: look_at".into(), self.look_at)?;
        finite3(|| "camera: up".into(), self.up)?;
        finite3(|| "camera: motion".into(), self.motion)?;
        let view = self.look_at - self.position;
        if view.length_squared() == 0.0 {
            return Err(SceneError::Camera("look_at equals position".into()));
        }
        if view.normalize().cross(self.up).length_squared() < 1e-12 {
            return Err(SceneError::Camera(
                "up is parallel to the view direction (or zero)".into(),
            ));
        }
        let fov = self.vertical_fov_degrees;
        if !fov.is_finite() {
            return Err(SceneError::NonFinite {
                what: "camera: vertical_fov_degrees".into(),
                value: fov,
            });
        }
        if !(fov > 0.0 && fov < 180.0) {
            return Err(SceneError::OutOfRange {
                what: "camera: vertical_fov_degrees".into(),
                value: fov,
                range: "(0, 180)",
            });
        }
        for (side, v) in ["width", "height"].iter().zip(self.resolution) {
            if v == 0 {
                return Err(SceneError::Camera(format!("resolution {side} is 0")));
            }
            if v > MAX_RESOLUTION {
                return Err(SceneError::TooLarge {
                    what: format!("camera: resolution {side}"),
                    value: u64::from(v),
                    limit: u64::from(MAX_RESOLUTION),
                });
            }
        }
        let pixels = u64::from(self.width()) * u64::from(self.height());
        if pixels > MAX_PIXELS {
            return Err(SceneError::TooLarge {
                what: "camera: resolution".into(),
                value: pixels,
                limit: MAX_PIXELS,
            });
        }
        for (name, v) in [
            ("aperture_radius", self.aperture_radius),
            ("shutter open", self.shutter[0]),
            ("shutter close", self.shutter[1]),
        ] {
            if !v.is_finite() {
                return Err(SceneError::NonFinite {
                    what: format!("camera: {name}"),
                    value: v,
                });
            }
        }
        if self.aperture_radius < 0.0 {
            return Err(SceneError::OutOfRange {
                what: "camera: aperture_radius".into(),
                value: self.aperture_radius,
                range: "[0, ∞)",
            });
        }
        if self.is_thin_lens() && !(self.focus_distance > 0.0 && self.focus_distance.is_finite()) {
            return Err(SceneError::OutOfRange {
                what: "camera: focus_distance".into(),
                value: self.focus_distance,
                range: "(0, ∞) when aperture_radius > 0",
            });
        }
        if self.shutter[0] > self.shutter[1] {
            return Err(SceneError::Camera(format!(
                "shutter opens at {} after it closes at {}",
                self.shutter[0], self.shutter[1]
            )));
        }
        Ok(())
    }
}
/// A [`Camera`]'s constants, computed once by [`Camera::rays`]: the frame, the film-to-screen
/// size, tan(fov / 2) and the aspect ratio, and the lens. A render makes one and
/// generates every camera ray from it.
///
/// ```
/// use strahl_scene::Camera;
/// use glam::{Vec2, Vec3};
///
/// let cam = Camera::new(Vec3::new(0.0, 0.0, -5.0), Vec3::ZERO, Vec3::Y, 40.0, 64, 48)
///     .with_thin_lens(0.2, 5.0);
/// let rays = cam.rays();
/// let (film, lens) = (Vec2::new(10.25, 40.5), Vec2::new(0.3, 0.9));
/// assert_eq!(rays.ray(film, lens, 0.5), cam.ray(film, lens, 0.5));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraRays {
    r: Vec3,
    u: Vec3,
    w: Vec3,
    /// W and H in pixels.
    width: f32,
    height: f32,
    /// tan(fov / 2).
    tan: f32,
    /// W / H.
    aspect: f32,
    position: Vec3,
    motion: Vec3,
    aperture_radius: f32,
    focus_distance: f32,
}

impl CameraRays {
    /// The primary ray through film position `film`, lens sample `lens` and shutter sample
    /// `time`, as [`Camera::ray`].
    #[must_use]
    #[inline]
    pub fn ray(&self, film: Vec2, lens: Vec2, time: f32) -> Ray {
        let sx = (2.0 * film.x / self.width - 1.0) * self.tan * self.aspect;
        let sy = (1.0 - 2.0 * film.y / self.height) * self.tan;
        let d = (self.w + sx * self.r + sy * self.u).normalize();
        let eye = self.position + time * self.motion;
        if self.aperture_radius <= 0.0 {
            return Ray::new(eye, d).with_time(time);
        }
        let focus = eye + d * (self.focus_distance / d.dot(self.w));
        let disk = square_to_disk_concentric(lens) * self.aperture_radius;
        let origin = eye + disk.x * self.r + disk.y * self.u;
        Ray::new(origin, (focus - origin).normalize()).with_time(time)
    }
}
