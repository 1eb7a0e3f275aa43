//! The viewing transform: world → view → clip → NDC → pixel coordinates.
//!
//! With the camera frame `(r, u, w)` of [`Camera::frame`] (`w` the view direction, image right
//! `r = normalize(w × up)`, image up `u = r × w`) and eye `e`, view space is right-handed with
//! the camera looking along −z:
//!
//! ```text
//! p_view = (r · (p − e),  u · (p − e),  −w · (p − e))
//! ```
//!
//! The perspective projection (OpenGL convention, NDC z ∈ [−1, 1]) with `t = tan(fov / 2)`,
//! aspect `a = W / H`, near `n` and far `f`:
//!
//! ```text
//! x_c = x / (a t),   y_c = y / t,   z_c = −(f + n)/(f − n) · z − 2 f n/(f − n),   w_c = −z
//! ```
//!
//! The clip volume is `−w_c ≤ x_c, y_c, z_c ≤ w_c`. After the perspective divide the viewport
//! maps NDC to pixels, (0, 0) the top-left corner, y down, pixel (i, j) centred at
//! `(i + ½, j + ½)`, and depth to [0, 1]:
//!
//! ```text
//! X = (x_ndc + 1)/2 · W,   Y = (1 − y_ndc)/2 · H,   Z = (z_ndc + 1)/2
//! ```
//!
//! This inverts [`Camera::ray`]: `sx = (2X/W − 1) t a` and `sy = (1 − 2Y/H) t`, so the ray
//! through film position (X, Y) passes through every point projected to (X, Y).
//! Camera motion and the thin lens are ignored: the pipeline images the pinhole at shutter open.

use glam::{Mat4, Vec3, Vec4};
use strahl_geometry::Aabb;
use strahl_scene::Camera;

/// The viewing transform of a camera: view and projection matrices and the viewport.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// World → view space (right-handed, looking along −z).
    pub view: Mat4,
    /// View → clip space.
    pub projection: Mat4,
    /// `projection · view`: world → clip space.
    pub view_projection: Mat4,
    /// The eye (camera position) in world space.
    pub eye: Vec3,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Distance of the near plane, > 0.
    pub near: f32,
    /// Distance of the far plane, > near.
    pub far: f32,
}

impl View {
    /// The view of `camera` with the near and far plane distances `near` and `far`.
    ///
    /// # Panics
    /// Unless `0 < near < far`.
    #[must_use]
    pub fn new(camera: &Camera, near: f32, far: f32) -> Self {
        assert!(near > 0.0 && far > near, "View::new needs 0 < near < far");
        let (r, u, w) = camera.frame();
        let e = camera.position;
        let view = Mat4::from_cols(
            Vec4::new(r.x, u.x, -w.x, 0.0),
            Vec4::new(r.y, u.y, -w.y, 0.0),
            Vec4::new(r.z, u.z, -w.z, 0.0),
            Vec4::new(-r.dot(e), -u.dot(e), w.dot(e), 1.0),
        );
        let aspect = camera.width() as f32 / camera.height() as f32;
        let t = (camera.vertical_fov_degrees.to_radians() * 0.5).tan();
        let (n, f) = (near, far);
        let projection = Mat4::from_cols(
            Vec4::new(1.0 / (aspect * t), 0.0, 0.0, 0.0),
            Vec4::new(0.0, 1.0 / t, 0.0, 0.0),
            Vec4::new(0.0, 0.0, -(f + n) / (f - n), -1.0),
            Vec4::new(0.0, 0.0, -2.0 * f * n / (f - n), 0.0),
        );
        Self {
            view,
            projection,
            view_projection: projection * view,
            eye: e,
            width: camera.width(),
            height: camera.height(),
            near,
            far,
        }
    }

    /// The view of `camera` with near and far planes chosen to enclose `bounds`: with `d` the
    /// distance from the eye to the farthest point of the bounding sphere and `ℓ` the box's
    /// diagonal, `far = 2 d` and `near = 10⁻³ ℓ` (at most `far / 2`).
    #[must_use]
    pub fn for_bounds(camera: &Camera, bounds: Aabb) -> Self {
        let (extent, distance) = if bounds.is_empty() {
            (1.0, 1.0)
        } else {
            let ext = bounds.extent().length();
            (
                ext,
                (bounds.center() - camera.position).length() + 0.5 * ext,
            )
        };
        let far = (2.0 * distance).max(f32::MIN_POSITIVE * 4.0).max(1e-6);
        let near = (1e-3 * extent).clamp(f32::MIN_POSITIVE, 0.5 * far);
        Self::new(camera, near, far)
    }

    /// The world point `p` in view space.
    #[must_use]
    pub fn to_view(&self, p: Vec3) -> Vec3 {
        self.view.transform_point3(p)
    }

    /// The world point `p` in homogeneous clip space.
    #[must_use]
    pub fn to_clip(&self, p: Vec3) -> Vec4 {
        self.view_projection * p.extend(1.0)
    }

    /// The viewport mapping of an NDC point: `(X, Y)` in pixels and depth `Z` ∈ [0, 1].
    #[must_use]
    pub fn viewport(&self, ndc: Vec3) -> Vec3 {
        Vec3::new(
            (ndc.x + 1.0) * 0.5 * self.width as f32,
            (1.0 - ndc.y) * 0.5 * self.height as f32,
            (ndc.z + 1.0) * 0.5,
        )
    }

    /// The clip-space point `c` (with `c.w > 0`) in pixel coordinates and depth.
    #[must_use]
    pub fn clip_to_screen(&self, c: Vec4) -> Vec3 {
        self.viewport(c.truncate() / c.w)
    }

    /// The world point `p` in pixel coordinates and depth (meaningful in front of the eye).
    #[must_use]
    pub fn project(&self, p: Vec3) -> Vec3 {
        self.clip_to_screen(self.to_clip(p))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec2;

    fn camera() -> Camera {
        Camera::new(
            Vec3::new(1.0, 2.0, -5.0),
            Vec3::new(0.3, 0.1, 0.0),
            Vec3::new(0.1, 1.0, 0.0),
            50.0,
            64,
            40,
        )
    }

    /// The ray of [`Camera::ray`] through every pixel centre passes through the points it
    /// projects there: the point at distance `s` along the ray projects back to the centre.
    #[test]
    fn pixel_centre_ray_hits_projected_point() {
        let cam = camera();
        let view = View::new(&cam, 0.01, 100.0);
        for j in 0..cam.height() {
            for i in 0..cam.width() {
                let film = Vec2::new(i as f32 + 0.5, j as f32 + 0.5);
                let ray = cam.ray(film, Vec2::ZERO, 0.0);
                for s in [0.5_f32, 3.0, 20.0] {
                    let q = view.project(ray.origin + s * ray.direction);
                    assert!((q.truncate() - film).length() < 2e-3, "{film} → {q}");
                    assert!((0.0..=1.0).contains(&q.z));
                }
            }
        }
    }

    /// The view matrix maps the eye to the origin and the view direction to −z, image right
    /// to +x and image up to +y.
    #[test]
    fn view_space_axes() {
        let cam = camera();
        let view = View::new(&cam, 0.01, 100.0);
        let (r, u, w) = cam.frame();
        assert!(view.to_view(cam.position).length() < 1e-5);
        let e = cam.position;
        assert!((view.to_view(e + w) - Vec3::NEG_Z).length() < 1e-5);
        assert!((view.to_view(e + r) - Vec3::X).length() < 1e-5);
        assert!((view.to_view(e + u) - Vec3::Y).length() < 1e-5);
    }

    /// Points on the near and far planes map to depth 0 and 1; NDC corners to pixel corners.
    #[test]
    fn depth_range_and_viewport() {
        let cam = camera();
        let view = View::new(&cam, 0.5, 40.0);
        let (_, _, w) = cam.frame();
        assert!(view.project(cam.position + 0.5 * w).z.abs() < 1e-4);
        assert!((view.project(cam.position + 40.0 * w).z - 1.0).abs() < 1e-4);
        assert_eq!(view.viewport(Vec3::new(-1.0, 1.0, -1.0)), Vec3::ZERO);
        assert_eq!(
            view.viewport(Vec3::new(1.0, -1.0, 1.0)),
            Vec3::new(64.0, 40.0, 1.0)
        );
    }

    /// The planes chosen from the bounds enclose the box: every corner lies between them.
    #[test]
    fn bounds_planes_enclose_box() {
        let cam = camera();
        let b = Aabb::new(Vec3::new(-1.0, -1.0, -1.0), Vec3::new(2.0, 1.0, 3.0));
        let view = View::for_bounds(&cam, b);
        for k in 0..8 {
            let c = Vec3::new(
                if k & 1 == 0 { b.min.x } else { b.max.x },
                if k & 2 == 0 { b.min.y } else { b.max.y },
                if k & 4 == 0 { b.min.z } else { b.max.z },
            );
            let depth = -view.to_view(c).z;
            assert!(depth > view.near && depth < view.far);
        }
    }
}
