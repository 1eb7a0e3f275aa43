//! The rasterizer against the ray tracer on the built-in Cornell box: the item buffer names the
//! same primitive as the tracer's primary ray through each pixel centre (the rest on edges,
//! where the two sample the same pixel centre but disagree only by rounding at a shared edge).

use strahl::geometry::Intersect;
use strahl::glam::Vec2;
use strahl::raster::raster::ItemBuffer;
use strahl::raster::{Pipeline, Shading};
use strahl::scene::presets;

#[test]
fn item_buffer_names_the_primary_hit_of_the_tracer() {
    let scene = presets::cornell_box();
    let camera = *scene.camera();
    let geometry = strahl::geometry_of(&scene);
    let render = Pipeline {
        shading: Shading::Flat,
        ..Pipeline::default()
    }
    .render(&scene)
    .unwrap();
    let (mut agree, mut total, mut both_miss) = (0u32, 0u32, 0u32);
    for y in 0..camera.height() {
        for x in 0..camera.width() {
            let ray = camera.ray(
                Vec2::new(x as f32 + 0.5, y as f32 + 0.5),
                Vec2::splat(0.5),
                0.0,
            );
            let traced = geometry.intersect(&ray).map(|h| h.primitive);
            let item = render.items.get(x, y);
            let raster = (item != ItemBuffer::NONE).then_some(item);
            total += 1;
            if traced == raster {
                agree += 1;
                if traced.is_none() {
                    both_miss += 1;
                }
            }
        }
    }
    let fraction = f64::from(agree) / f64::from(total);
    eprintln!(
        "item buffer = tracer at {agree} of {total} pixels ({:.4} %), {both_miss} see nothing",
        100.0 * fraction
    );
    // The bound: at least 99.9 % of the pixels.
    assert!(fraction >= 0.999, "only {agree} of {total} pixels agree");
}
