//! The camera's conventions, against the Cornell box README's formulas, and its validation.

use glam::{Vec2, Vec3};
use strahl_geometry::Aabb;
use strahl_scene::{Camera, MAX_RESOLUTION, SceneError};

fn cornell() -> Camera {
    Camera::new(
        Vec3::new(278.0, 273.0, -800.0),
        Vec3::new(278.0, 273.0, 0.0),
        Vec3::Y,
        39.307_648,
        256,
        256,
    )
}

/// The README's formula, evaluated independently in f64.
fn readme_direction(i: f64, j: f64, u: f64, v: f64) -> glam::DVec3 {
    let (w, h) = (256.0, 256.0);
    let tan = (39.307_648_f64.to_radians() / 2.0).tan();
    let sx = (2.0 * (i + u) / w - 1.0) * tan * (w / h);
    let sy = (1.0 - 2.0 * (j + v) / h) * tan;
    (glam::DVec3::Z + sx * glam::DVec3::NEG_X + sy * glam::DVec3::Y).normalize()
}

#[test]
fn pinhole_rays_follow_the_readme_formula() {
    let cam = cornell();
    for (i, j, u, v) in [
        (0.0, 0.0, 0.0, 0.0),
        (255.0, 255.0, 0.999, 0.999),
        (128.0, 17.0, 0.5, 0.25),
        (3.0, 200.0, 0.1, 0.9),
    ] {
        let ray = cam.ray(Vec2::new((i + u) as f32, (j + v) as f32), Vec2::ZERO, 0.0);
        let want = readme_direction(i, j, u, v);
        assert!((ray.direction.as_dvec3() - want).length() < 1e-6, "{i},{j}");
        assert_eq!(ray.origin, cam.position);
    }
    // Image right is world −x: the red wall (x ≈ 556) is on the left of the image.
    let (right, up, view) = cam.frame();
    assert_eq!((right, up, view), (Vec3::NEG_X, Vec3::Y, Vec3::Z));
    // Row 0 is the top: its rays go up.
    assert!(cam.ray(Vec2::new(128.0, 0.5), Vec2::ZERO, 0.0).direction.y > 0.0);
}

/// Thin lens: every lens sample's ray for one film point passes through the same point of the
/// plane of focus (z = −800 + 1000 = 200), the pinhole ray's point there.
#[test]
fn thin_lens_rays_converge_on_the_focal_plane() {
    let cam = cornell().with_thin_lens(20.0, 1000.0);
    for film in [
        Vec2::new(10.3, 240.7),
        Vec2::new(128.0, 128.0),
        Vec2::new(250.0, 3.0),
    ] {
        let pin = cornell().ray(film, Vec2::ZERO, 0.0);
        let focus = pin.at((200.0 - pin.origin.z) / pin.direction.z);
        let mut spread = 0.0f32;
        for k in 0..64 {
            let lens = Vec2::new((k % 8) as f32 / 8.0 + 0.06, (k / 8) as f32 / 8.0 + 0.06);
            let r = cam.ray(film, lens, 0.0);
            assert!((r.origin - cam.position).length() <= 20.0 + 1e-3);
            assert!(
                (r.origin.z - cam.position.z).abs() < 1e-3,
                "the lens is perpendicular to the view"
            );
            let p = r.at((200.0 - r.origin.z) / r.direction.z);
            spread = spread.max((p - focus).length());
        }
        // f32 rounding of positions ~1000 mm: a few ulps of 1000 (6e-5 each).
        assert!(
            spread < 2e-3,
            "rays spread by {spread} mm on the focal plane"
        );
    }
    assert_eq!(cam.ray(Vec2::ZERO, Vec2::ZERO, 0.7).time, 0.7);
}

#[test]
fn framing_camera_sees_the_whole_box() {
    for (b, res) in [
        (
            Aabb::new(Vec3::new(-1.0, -2.0, -3.0), Vec3::new(4.0, 5.0, 6.0)),
            [512, 512],
        ),
        (
            Aabb::new(Vec3::splat(1e4), Vec3::splat(1e4 + 0.5)),
            [640, 360],
        ),
        (Aabb::new(Vec3::ZERO, Vec3::new(10.0, 0.0, 0.0)), [300, 600]),
    ] {
        let cam = Camera::framing(b, res[0], res[1]);
        assert!(cam.validate().is_ok());
        let (r, u, w) = cam.frame();
        let tan_v = (cam.vertical_fov_degrees.to_radians() / 2.0).tan();
        let tan_h = tan_v * res[0] as f32 / res[1] as f32;
        for k in 0..8 {
            let c = Vec3::new(
                if k & 1 == 0 { b.min.x } else { b.max.x },
                if k & 2 == 0 { b.min.y } else { b.max.y },
                if k & 4 == 0 { b.min.z } else { b.max.z },
            );
            let d = c - cam.position;
            assert!(d.dot(w) > 0.0);
            assert!(
                (d.dot(r) / d.dot(w)).abs() <= tan_h * 1.0001
                    && (d.dot(u) / d.dot(w)).abs() <= tan_v * 1.0001
            );
        }
    }
}

#[test]
fn invalid_cameras_are_rejected_with_the_field() {
    let ok = cornell();
    assert!(ok.validate().is_ok());
    let cases: Vec<(Camera, &str)> = vec![
        (
            Camera {
                vertical_fov_degrees: 0.0,
                ..ok
            },
            "vertical_fov_degrees",
        ),
        (
            Camera {
                vertical_fov_degrees: 180.0,
                ..ok
            },
            "vertical_fov_degrees",
        ),
        (
            Camera {
                vertical_fov_degrees: f32::NAN,
                ..ok
            },
            "vertical_fov_degrees",
        ),
        (
            Camera {
                position: Vec3::new(f32::INFINITY, 0.0, 0.0),
                ..ok
            },
            "position",
        ),
        (
            Camera {
                look_at: ok.position,
                ..ok
            },
            "look_at",
        ),
        (Camera { up: Vec3::Z, ..ok }, "up"),
        (
            Camera {
                up: Vec3::ZERO,
                ..ok
            },
            "up",
        ),
        (ok.with_resolution(0, 10), "width"),
        (ok.with_resolution(10, MAX_RESOLUTION + 1), "height"),
        (
            ok.with_resolution(MAX_RESOLUTION, MAX_RESOLUTION),
            "resolution",
        ),
        (ok.with_thin_lens(5.0, 0.0), "focus_distance"),
        (ok.with_thin_lens(-1.0, 10.0), "aperture_radius"),
        (ok.with_shutter(1.0, 0.0), "shutter"),
        (ok.with_shutter(0.0, f32::NAN), "shutter"),
    ];
    for (cam, field) in cases {
        let err: SceneError = cam.validate().unwrap_err();
        assert!(err.to_string().contains(field), "{err} should name {field}");
    }
}
