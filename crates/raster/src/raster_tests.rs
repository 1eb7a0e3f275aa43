//! Tests of the rasterizer: exact coverage of tilings, perspective-correct interpolation, the
//! z-buffer and the item buffer.

use super::*;
use glam::{Vec3, Vec4};
use strahl_geometry::Triangle;
use strahl_scene::Camera;

use crate::clip::{ClipOutcome, clip_triangle};

fn sv(x: f32, y: f32) -> ScreenVertex {
    ScreenVertex {
        position: Vec2::new(x, y),
        inv_w: 1.0,
        ..ScreenVertex::default()
    }
}

/// A deterministic value in [0, 1) from two integers (an integer hash).
fn hash(i: u32, j: u32) -> f32 {
    let mut h = i.wrapping_mul(0x9E37_79B9) ^ j.wrapping_mul(0x85EB_CA6B);
    h ^= h >> 15;
    h = h.wrapping_mul(0x2C1B_3C6D);
    h ^= h >> 12;
    (h >> 8) as f32 / (1 << 24) as f32
}

fn coverage(tris: &[[ScreenVertex; 3]], w: u32, h: u32) -> Vec<u32> {
    let mut count = vec![0_u32; (w * h) as usize];
    for t in tris {
        rasterize(t, w, h, |f| count[(f.y * w + f.x) as usize] += 1);
    }
    count
}

/// A jittered grid covering [−½, W + ½] × [−½, H + ½], cells split along alternating
/// diagonals, vertex order (and so winding) varied per triangle, plus vertices and edges placed
/// exactly on pixel centres: every pixel centre is covered exactly once.
#[test]
fn tiling_covers_every_pixel_once() {
    let (w, h) = (53_u32, 37_u32);
    let (nx, ny) = (9_u32, 7_u32);
    let grid = |i: u32, j: u32| {
        let x = -0.5 + (w as f32 + 1.0) * i as f32 / nx as f32;
        let y = -0.5 + (h as f32 + 1.0) * j as f32 / ny as f32;
        let interior = i > 0 && i < nx && j > 0 && j < ny;
        if !interior {
            return Vec2::new(x, y);
        }
        if (i + j).is_multiple_of(4) {
            // Exactly on a pixel centre.
            return Vec2::new(x.floor() + 0.5, y.floor() + 0.5);
        }
        Vec2::new(
            x + 2.3 * (hash(i, j) - 0.5),
            y + 2.3 * (hash(j + 99, i) - 0.5),
        )
    };
    let mut tris = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let (a, b, c, d) = (
                grid(i, j),
                grid(i + 1, j),
                grid(i + 1, j + 1),
                grid(i, j + 1),
            );
            let pair = if (i + j) % 2 == 0 {
                [[a, b, c], [a, c, d]]
            } else {
                [[a, b, d], [b, c, d]]
            };
            for (k, t) in pair.into_iter().enumerate() {
                let t = if (i + 2 * j + k as u32).is_multiple_of(3) {
                    [t[0], t[2], t[1]]
                } else {
                    t
                };
                tris.push(t.map(|p| sv(p.x, p.y)));
            }
        }
    }
    let count = coverage(&tris, w, h);
    for (i, &c) in count.iter().enumerate() {
        assert_eq!(
            c,
            1,
            "pixel ({}, {}) covered {c} times",
            i as u32 % w,
            i as u32 / w
        );
    }
}

/// A fan of 12 triangles around a vertex on a pixel centre, with spokes through pixel centres
/// horizontally, vertically and diagonally, inside a square covering the screen.
#[test]
fn fan_around_pixel_centre_covers_once() {
    let (w, h) = (21_u32, 21_u32);
    let c = Vec2::new(10.5, 10.5);
    let ring: Vec<Vec2> = (0..12)
        .map(|k| {
            let a = k as f32 * std::f32::consts::TAU / 12.0;
            // Project the direction onto the square [−1, 22]².
            let d = Vec2::new(a.cos(), a.sin());
            c + d * (11.5 / d.x.abs().max(d.y.abs()))
        })
        .collect();
    // The ring polygon is inscribed in the square: fill the 4 corners with extra triangles.
    let mut tris: Vec<[ScreenVertex; 3]> = (0..12)
        .map(|k| [c, ring[k], ring[(k + 1) % 12]].map(|p| sv(p.x, p.y)))
        .collect();
    let corners = [(1, 2, 3), (4, 5, 6), (7, 8, 9), (10, 11, 0)];
    for (a, b, cc) in corners {
        let corner = Vec2::new(
            if ring[b].x > c.x { 22.0 } else { -1.0 },
            if ring[b].y > c.y { 22.0 } else { -1.0 },
        );
        let _ = cc;
        tris.push([ring[a], corner, ring[b]].map(|p| sv(p.x, p.y)));
        tris.push([ring[b], corner, ring[(b + 1) % 12]].map(|p| sv(p.x, p.y)));
    }
    let count = coverage(&tris, w, h);
    assert!(count.iter().all(|&n| n == 1), "{count:?}");
}

/// Attributes are the world position; at each fragment the exact value is where the camera ray
/// through the pixel centre meets the triangle's plane. Perspective-correct interpolation
/// matches it; screen-affine interpolation of the same data would not (checked as a control).
#[test]
fn perspective_correct_interpolation() {
    let cam = Camera::new(
        Vec3::new(0.0, 1.0, 0.0),
        Vec3::new(0.0, 0.0, -5.0),
        Vec3::Y,
        60.0,
        48,
        32,
    );
    let view = View::new(&cam, 0.1, 100.0);
    let world = Triangle::new(
        Vec3::new(-2.0, -0.5, -1.5),
        Vec3::new(3.0, -0.5, -20.0),
        Vec3::new(0.5, 2.5, -4.0),
    );
    let normal = world.normal().expect("non-degenerate");
    let verts = [world.v0, world.v1, world.v2].map(|p| {
        let mut attrs = [0.0; ATTRS];
        attrs[..3].copy_from_slice(&p.to_array());
        Vertex::new(view.to_clip(p), attrs)
    });
    let mut out = Vec::new();
    // The far vertex leaves the view: interpolation must survive clipping too.
    assert!(matches!(
        clip_triangle(verts, &mut out),
        ClipOutcome::Clipped { .. }
    ));
    let screen = verts.map(|v| ScreenVertex::from_clip(&v, &view));
    let (mut max_err, mut max_affine_err, mut n) = (0.0_f32, 0.0_f32, 0);
    let area = signed_area(&screen);
    for piece in &out {
        let piece = piece.map(|v| ScreenVertex::from_clip(&v, &view));
        rasterize(&piece, cam.width(), cam.height(), |f| {
            let film = Vec2::new(f.x as f32 + 0.5, f.y as f32 + 0.5);
            let ray = cam.ray(film, Vec2::ZERO, 0.0);
            let t = (world.v0 - ray.origin).dot(normal) / ray.direction.dot(normal);
            let exact = ray.origin + t * ray.direction;
            let got = Vec3::from_slice(&f.attrs[..3]);
            max_err = max_err.max((got - exact).length() / (exact - ray.origin).length());
            assert!((f.depth - view.project(exact).z).abs() < 1e-5);
            // Screen-affine barycentrics of the same pixel, as the control.
            let p = |i: usize| screen[i].position;
            let l1 = (film - p(0)).perp_dot(p(2) - p(0)) / area;
            let l2 = (p(1) - p(0)).perp_dot(film - p(0)) / area;
            let affine = world.v0 * (1.0 - l1 - l2) + world.v1 * l1 + world.v2 * l2;
            max_affine_err = max_affine_err.max((affine - exact).length());
            n += 1;
        });
    }
    assert!(n > 100, "only {n} fragments");
    // Relative to the distance: vertex snapping to 1/256 pixel moves a point by ≲ 1/512 of a
    // pixel's angle (0.036 rad here), 7·10⁻⁵, amplified by the obliquity of the plane.
    // Measured: 5.1·10⁻⁴ with 8 sub-pixel bits, 6·10⁻⁶ with 14, so the error is the snap.
    assert!(
        max_err < 1e-3,
        "perspective-correct relative error {max_err}"
    );
    assert!(
        max_affine_err > 0.5,
        "control: affine error only {max_affine_err}"
    );
}

/// The nearer of two overlapping triangles wins in either drawing order, the depth test fails
/// for the farther one's fragments where they overlap, and the item buffer names the winner.
#[test]
fn depth_and_item_buffers() {
    let tri = |z: f32| {
        [(1.0, 1.0), (15.0, 2.0), (3.0, 14.0)].map(|(x, y)| ScreenVertex {
            depth: z,
            ..sv(x, y)
        })
    };
    for order in [[0.3_f32, 0.6], [0.6, 0.3]] {
        let mut depth = DepthBuffer::new(16, 16);
        let mut items = ItemBuffer::new(16, 16);
        let mut fails = 0;
        let mut fragments = 0;
        for (id, z) in order.iter().enumerate() {
            fragments = rasterize(&tri(*z), 16, 16, |f| {
                if depth.test_and_set(f.x, f.y, f.depth) {
                    items.set(f.x, f.y, id as u32);
                } else {
                    fails += 1;
                }
            });
        }
        let near = order.iter().position(|&z| z == 0.3).unwrap_or(0) as u32;
        // Drawing the near one last makes every later fragment pass; drawing it first makes
        // every fragment of the far one fail.
        assert_eq!(fails, if near == 0 { fragments } else { 0 });
        let covered = items
            .ids()
            .iter()
            .filter(|&&i| i != ItemBuffer::NONE)
            .count();
        assert_eq!(covered, fragments);
        assert!(
            items
                .ids()
                .iter()
                .all(|&i| i == near || i == ItemBuffer::NONE)
        );
        assert!((depth.get(5, 5) - 0.3).abs() < 1e-6);
        assert_eq!(depth.get(15, 15), f32::INFINITY);
    }
}

/// A clipped triangle's pieces rasterize to exactly the pixels of the unclipped triangle
/// inside the screen (clipping at the viewport's sides changes no coverage).
#[test]
fn clipping_preserves_coverage() {
    let cam = Camera::new(Vec3::ZERO, Vec3::NEG_Z, Vec3::Y, 45.0, 40, 30);
    let view = View::new(&cam, 0.1, 50.0);
    let world = [
        Vec3::new(-9.0, -1.0, -5.0),
        Vec3::new(2.0, -7.0, -6.0),
        Vec3::new(1.0, 6.0, -4.0),
    ];
    let verts = world.map(|p| Vertex::new(view.to_clip(p), [0.0; ATTRS]));
    let mut out = Vec::new();
    assert!(matches!(
        clip_triangle(verts, &mut out),
        ClipOutcome::Clipped { .. }
    ));
    let whole = [verts.map(|v| ScreenVertex::from_clip(&v, &view))];
    let pieces: Vec<_> = out
        .iter()
        .map(|t| t.map(|v| ScreenVertex::from_clip(&v, &view)))
        .collect();
    let a = coverage(&whole, 40, 30);
    let b = coverage(&pieces, 40, 30);
    let differ = a.iter().zip(&b).filter(|(x, y)| x != y).count();
    // Pixels whose centre lies within rounding of a clipped edge may differ; none else.
    assert!(differ <= 2, "{differ} pixels differ");
    assert!(b.iter().all(|&n| n <= 1));
    let _ = Vec4::ZERO;
}
