//! The pipeline's composition: identical output for any thread count and tile height,
//! supersampling against exact coverage, a user's shader and an inserted stage.

use glam::{Vec2, Vec3};
use strahl_raster::front::traverse;
use strahl_raster::{
    ATTRS, Batch, Pipeline, Render, SceneShader, ShadeInput, Shader, Shading, View,
};
use strahl_sampling::{Pattern, PixelPattern};
use strahl_scene::{Camera, Light, Material, Mesh, ObjectDesc, Scene, presets};

/// The Cornell box with a point light where its area light is, at `size`².
fn cornell(size: u32) -> Scene {
    let c = presets::cornell_box();
    c.to_builder()
        .camera(c.camera().with_resolution(size, size))
        .light(Light::point(
            Vec3::new(278.0, 540.0, 279.5),
            Vec3::splat(2.0e5),
        ))
        .build()
        .expect("valid")
}

fn in_pool(threads: usize, f: impl FnOnce() -> Render + Send) -> Render {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool")
        .install(f)
}

/// One thread or two, tiles of 1, 7 or 64 rows: the same bits in image, depth, items and stats.
#[test]
fn identical_for_any_thread_count_and_tile_height() {
    let scene = cornell(72);
    for shading in [Shading::Gouraud, Shading::Phong] {
        let pipeline = |tile_rows| Pipeline {
            shading: shading.clone(),
            samples: Some(PixelPattern::new(Pattern::Jittered, 4, 7)),
            tile_rows,
            ..Pipeline::default()
        };
        let one = in_pool(1, || pipeline(64).render(&scene).expect("renders"));
        assert!(one.stats.fragments_shaded > 0);
        for (threads, rows) in [(2, 7), (2, 1), (1, 5)] {
            let other = in_pool(threads, || pipeline(rows).render(&scene).expect("renders"));
            assert!(
                other == one,
                "{threads} threads, {rows} rows differ ({shading:?})"
            );
        }
    }
}

/// A camera looking down −z at z = 0 from z = 3, `w` × `h` pixels.
fn camera(w: u32, h: u32) -> Camera {
    Camera::new(Vec3::new(0.0, 0.0, 3.0), Vec3::ZERO, Vec3::Y, 50.0, w, h)
}

/// An emitting quad x ∈ [x0, 10] (or the parallelogram with the left edge through `(x0, 0)` and
/// `(x0 + slope, 1)`), radiance 1 on black: a pixel's value is the fraction of its samples on
/// the covered side.
fn edge_scene(x0: f32, slope: f32) -> Scene {
    let (b, t) = (-10.0_f32, 10.0_f32);
    let mesh = Mesh::new(
        vec![
            Vec3::new(x0 + slope * b, b, 0.0),
            Vec3::new(10.0, b, 0.0),
            Vec3::new(10.0, t, 0.0),
            Vec3::new(x0 + slope * t, t, 0.0),
        ],
        vec![[0, 1, 2], [0, 2, 3]],
    );
    Scene::builder()
        .camera(camera(40, 24))
        .material(
            "white",
            Material::diffuse(Vec3::ZERO).with_emission(Vec3::ONE),
        )
        .object(ObjectDesc::mesh("quad", mesh, "white"))
        .build()
        .expect("valid")
}

/// An n × n grid: each pixel's value is exactly the fraction of grid columns right of the edge
/// (a vertical edge at screen X_e, sample columns at x + (a + ½)/n, a power-of-two count so the
/// mean is exact in f32).
#[test]
fn grid_supersampling_is_exact_coverage() {
    let scene = edge_scene(0.123, 0.0);
    let view = View::for_bounds(scene.camera(), scene.bounds());
    let edge = view.project(Vec3::new(0.123, 0.0, 0.0)).x;
    for n in [2_u32, 4] {
        let render = Pipeline {
            shading: Shading::Flat,
            samples: Some(PixelPattern::new(Pattern::Grid, n * n, 0)),
            ..Pipeline::default()
        }
        .render(&scene)
        .expect("renders");
        for x in 0..40 {
            let columns = (0..n)
                .filter(|&a| x as f32 + (a as f32 + 0.5) / n as f32 > edge)
                .count();
            let margin = (0..n)
                .map(|a| (x as f32 + (a as f32 + 0.5) / n as f32 - edge).abs())
                .fold(f32::INFINITY, f32::min);
            assert!(
                margin > 4.0 / 256.0,
                "test set-up: a sample column lies on the edge"
            );
            let want = columns as f32 / n as f32;
            for y in 0..24 {
                assert_eq!(
                    render.image.get(x, y),
                    Vec3::splat(want),
                    "pixel ({x}, {y}), n = {n}"
                );
            }
        }
    }
}

/// The area of the unit pixel `(x, y) + [0, 1]²` on the side `(p − a) × d ≤ 0` of the screen
/// line through `a` with direction `d` (the quad's side), by clipping the square.
fn covered_area(x: f32, y: f32, a: Vec2, d: Vec2) -> f32 {
    let square =
        [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)].map(|(u, v)| Vec2::new(x + u, y + v));
    let side = |p: Vec2| d.perp_dot(p - a);
    let mut poly = Vec::new();
    for i in 0..4 {
        let (p, q) = (square[i], square[(i + 1) % 4]);
        let (sp, sq) = (side(p), side(q));
        if sp <= 0.0 {
            poly.push(p);
        }
        if (sp < 0.0) != (sq < 0.0) && sp != sq {
            poly.push(p + (q - p) * (sp / (sp - sq)));
        }
    }
    let n = poly.len();
    (0..n)
        .map(|i| poly[i].perp_dot(poly[(i + 1) % n]))
        .sum::<f32>()
        .abs()
        * 0.5
}

/// Jittered 64 samples on a slanted edge against the exact covered area of each pixel. A line
/// crosses at most 2·8 − 1 of the 8 × 8 strata, and only a crossed stratum's sample can be on
/// the wrong side, so |value − area| ≤ 15/64 (plus the 1/256-pixel snapping of samples and
/// vertices). Each crossed stratum's sample is a Bernoulli trial of variance ≤ ¼, so the RMS
/// error of a pixel is ≤ √(15/4)/64 ≈ 0.030, which bounds the mean error over the edge pixels.
#[test]
fn jittered_supersampling_approaches_covered_area() {
    let scene = edge_scene(0.05, 0.37);
    let view = View::for_bounds(scene.camera(), scene.bounds());
    let a = view.project(Vec3::new(0.05, 0.0, 0.0)).truncate();
    let b = view.project(Vec3::new(0.05 + 0.37, 1.0, 0.0)).truncate();
    let render = Pipeline {
        shading: Shading::Flat,
        samples: Some(PixelPattern::new(Pattern::Jittered, 64, 3)),
        ..Pipeline::default()
    }
    .render(&scene)
    .expect("renders");
    let (mut sum, mut count) = (0.0, 0);
    for y in 0..24 {
        for x in 0..40 {
            // The covered side is the one holding the quad's right edge, x → +∞.
            let d = if (b - a).perp_dot(Vec2::new(1e4, a.y) - a) <= 0.0 {
                b - a
            } else {
                a - b
            };
            let area = covered_area(x as f32, y as f32, a, d);
            let value = render.image.get(x, y).x;
            assert!(
                (value - area).abs() <= 15.0 / 64.0 + 0.02,
                "({x}, {y}): {value} vs {area}"
            );
            if area > 0.0 && area < 1.0 {
                sum += (value - area).abs();
                count += 1;
            }
        }
    }
    let mean = sum / count as f32;
    eprintln!("jittered 64 spp: mean |value − area| = {mean:.5} over {count} edge pixels");
    assert!(count >= 24 && mean <= (15.0_f32 / 4.0).sqrt() / 64.0);
}

/// A user's shader: the depth as a grey level. It replaces lighting and shading; its image is
/// the z-buffer where something is visible.
struct DepthShader;

impl Shader for DepthShader {
    fn fragment(&self, f: &ShadeInput<'_>) -> Vec3 {
        Vec3::splat(f.depth)
    }
}

/// An inserted stage: the built-in shading, then an exposure of ×2.
struct Exposure<'a>(SceneShader<'a>);

impl Shader for Exposure<'_> {
    fn vertex(&self, batch: &Batch, vertex: usize) -> [f32; ATTRS] {
        self.0.vertex(batch, vertex)
    }
    fn face(&self, batch: &Batch, face: usize) -> Vec3 {
        self.0.face(batch, face)
    }
    fn fragment(&self, f: &ShadeInput<'_>) -> Vec3 {
        2.0 * self.0.fragment(f)
    }
}

#[test]
fn user_shader_and_inserted_stage() {
    let scene = cornell(48);
    let pipeline = Pipeline::phong();
    let depth = pipeline.render_with(&scene, &DepthShader);
    let built_in = pipeline.render(&scene).expect("renders");
    let view = View::for_bounds(scene.camera(), scene.bounds());
    let shading = Shading::Phong;
    let exposed = pipeline.render_with(
        &scene,
        &Exposure(SceneShader {
            scene: &scene,
            lights: &scene.point_sources(),
            shading: &shading,
            eye: view.eye,
        }),
    );
    let mut covered = 0;
    for y in 0..48 {
        for x in 0..48 {
            let z = depth.depth.get(x, y);
            if z.is_finite() {
                covered += 1;
                assert_eq!(depth.image.get(x, y), Vec3::splat(z));
                assert_eq!(exposed.image.get(x, y), 2.0 * built_in.image.get(x, y));
            } else {
                assert_eq!(exposed.image.get(x, y), scene.background());
            }
        }
    }
    assert_eq!(depth.items, built_in.items);
    assert!(covered > 48 * 48 / 2);
}

/// A stage inserted between traversal and the front end (dropping one object's batch) gives
/// exactly the image of the scene without that object, drawn with the same view.
#[test]
fn editing_batches_equals_editing_the_scene() {
    let scene = cornell(48);
    let pipeline = Pipeline::phong();
    let view = View::for_bounds(scene.camera(), scene.bounds());
    let shading = Shading::Phong;
    // The lights stay the full scene's: the dropped object is not one of them.
    let lights = scene.point_sources();
    let shader = |scene| SceneShader {
        scene,
        lights: &lights,
        shading: &shading,
        eye: view.eye,
    };
    let name = scene.objects()[scene.objects().len() - 1].name.clone();
    let mut batches = traverse(&scene, pipeline.sphere_rings);
    batches.pop();
    let edited = pipeline.draw(&view, &batches, &shader(&scene), scene.background());
    let smaller = scene
        .to_builder()
        .retain_objects(|o| o.name != name)
        .build()
        .expect("valid");
    let direct = pipeline.draw(
        &view,
        &traverse(&smaller, pipeline.sphere_rings),
        &shader(&smaller),
        smaller.background(),
    );
    assert_eq!(edited.image, direct.image);
    assert_eq!(edited.depth, direct.depth);
    let full = pipeline.draw(
        &view,
        &traverse(&scene, 24),
        &shader(&scene),
        scene.background(),
    );
    assert_ne!(full.image, edited.image, "the dropped object was visible");
}
