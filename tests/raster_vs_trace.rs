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

/// Phong-shaded raster against Whitted with max depth 0 on a scene without occlusion (two
/// tilted quads side by side under a point light, no shadows possible): per pixel, where both
/// see the same primitive, the radiances agree within 1 %. The raster interpolates the world
/// position from vertices snapped to 1/256 pixel, so its shading point lies up to ~1/256 pixel
/// off the ray's hit; the local model's relative change over that is ≲ 10⁻³ here (the raster
/// crate's closed-form test measured 1.1·10⁻³), and 1 % leaves room for the tilt.
#[test]
fn phong_raster_matches_whitted_direct_light() {
    use strahl::glam::Vec3;
    use strahl::scene::{Camera, Light, Material, Mesh, ObjectDesc, Scene};
    let quad = |x0: f32| {
        Mesh::new(
            vec![
                Vec3::new(x0, 0.0, 0.0),
                Vec3::new(x0 + 1.0, 0.2, 0.0),
                Vec3::new(x0 + 1.0, 0.2, 2.0),
                Vec3::new(x0, 0.0, 2.0),
            ],
            vec![[0, 2, 1], [0, 3, 2]],
        )
    };
    let scene = Scene::builder()
        .camera(Camera::new(
            Vec3::new(0.1, 2.0, -2.0),
            Vec3::new(0.0, 0.0, 1.0),
            Vec3::Y,
            50.0,
            96,
            64,
        ))
        .material(
            "a",
            Material::diffuse(Vec3::new(0.7, 0.5, 0.3)).with_specular(Vec3::splat(0.2), 20.0),
        )
        .object(ObjectDesc::mesh("left", quad(-1.05), "a"))
        .object(ObjectDesc::mesh("right", quad(0.05), "a"))
        .light(Light::point(Vec3::new(0.3, 1.5, 0.5), Vec3::splat(4.0)))
        .build()
        .unwrap();
    let geometry = strahl::geometry_of(&scene);
    let raster = Pipeline {
        shading: Shading::Phong,
        ..Pipeline::default()
    }
    .render(&scene)
    .unwrap();
    let whitted = strahl::trace::Whitted {
        max_depth: 0,
        ..Default::default()
    };
    let camera = *scene.camera();
    let (mut compared, mut worst) = (0u32, 0.0f32);
    for y in 0..camera.height() {
        for x in 0..camera.width() {
            let film = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
            let ray = camera.ray(film, Vec2::splat(0.5), 0.0);
            let traced = geometry.intersect(&ray).map(|h| h.primitive);
            let item = raster.items.get(x, y);
            if traced.is_none() || traced != Some(item) {
                continue;
            }
            let want = whitted.radiance(&scene, &geometry, film);
            let got = raster.image.get(x, y);
            let rel = ((got - want).abs() / want.max(Vec3::splat(1e-6))).max_element();
            worst = worst.max(rel);
            compared += 1;
        }
    }
    eprintln!(
        "Phong raster vs Whitted (max depth 0): {compared} pixels, worst relative difference {worst:.2e}"
    );
    assert!(compared > 500, "{compared}");
    assert!(worst < 1e-2, "worst relative difference {worst}");
}

/// Clipping against the tracer. Scene 1: a floor triangle under the eye that reaches behind the
/// camera (it crosses the near plane and the camera plane), in one object with a triangle far
/// off to the side (rejected by clipping), and an object wholly behind the camera (rejected by
/// its box). Scene 2: a wall triangle beside the eye with one vertex behind the camera. One
/// visible triangle per scene, so the tracer's shadow rays never hit anything. The item buffer
/// names the primitive the tracer's primary ray hits in ≥ 99.9 % of pixels (the rest on the
/// silhouette), and the Phong raster matches Whitted at max depth 0 within 1 % where both see
/// the triangle (the bound of the test above).
#[test]
fn triangles_through_the_near_plane_render_like_the_tracer() {
    use strahl::glam::Vec3;
    use strahl::scene::{Camera, Light, Material, Mesh, ObjectDesc, Scene};
    let camera = Camera::new(
        Vec3::ZERO,
        Vec3::new(0.0, -0.2, -1.0),
        Vec3::Y,
        60.0,
        96,
        72,
    );
    let floor = Mesh::new(
        vec![
            Vec3::new(-3.0, -0.5, 2.0),
            Vec3::new(3.0, -0.5, 2.0),
            Vec3::new(0.0, -0.5, -8.0),
            Vec3::new(-40.0, -0.5, -1.0),
            Vec3::new(-41.0, -0.5, -1.0),
            Vec3::new(-40.0, -0.5, -2.0),
        ],
        vec![[0, 1, 2], [3, 4, 5]],
    );
    let behind = Mesh::new(
        vec![
            Vec3::new(0.0, 0.0, 2.0),
            Vec3::new(1.0, 0.0, 2.0),
            Vec3::new(0.0, 1.0, 2.0),
        ],
        vec![[0, 1, 2]],
    );
    let wall = Mesh::new(
        vec![
            Vec3::new(0.6, -0.4, 1.5),
            Vec3::new(0.6, 0.8, -6.0),
            Vec3::new(0.6, -0.4, -6.0),
        ],
        vec![[0, 1, 2]],
    );
    let build = |objects: Vec<ObjectDesc>| {
        let mut b = Scene::builder()
            .camera(camera)
            .material(
                "a",
                Material::diffuse(Vec3::new(0.6, 0.5, 0.4)).with_specular(Vec3::splat(0.2), 10.0),
            )
            .light(Light::point(Vec3::new(0.1, 0.4, -1.0), Vec3::splat(2.0)));
        for o in objects {
            b = b.object(o);
        }
        b.build().unwrap()
    };
    let scenes = [
        build(vec![
            ObjectDesc::mesh("floor", floor, "a"),
            ObjectDesc::mesh("behind", behind, "a"),
        ]),
        build(vec![ObjectDesc::mesh("wall", wall, "a")]),
    ];
    let whitted = strahl::trace::Whitted {
        max_depth: 0,
        ..Default::default()
    };
    for (k, scene) in scenes.iter().enumerate() {
        let geometry = strahl::geometry_of(scene);
        let raster = Pipeline::phong().render(scene).unwrap();
        let (mut agree, mut seen, mut worst) = (0u32, 0u32, 0.0f32);
        for y in 0..72 {
            for x in 0..96 {
                let film = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                let ray = camera.ray(film, Vec2::splat(0.5), 0.0);
                let traced = geometry.intersect(&ray).map(|h| h.primitive);
                let item = raster.items.get(x, y);
                let rastered = (item != ItemBuffer::NONE).then_some(item);
                agree += u32::from(traced == rastered);
                if traced.is_some() && traced == rastered {
                    seen += 1;
                    let want = whitted.radiance(scene, &geometry, film);
                    let got = raster.image.get(x, y);
                    let rel = ((got - want).abs() / want.max(Vec3::splat(1e-6))).max_element();
                    worst = worst.max(rel);
                }
            }
        }
        let s = raster.stats;
        eprintln!(
            "scene {k}: {agree} of 6912 pixels agree, {seen} on the triangle, worst relative \
             difference {worst:.2e}; stats {s:?}"
        );
        assert!(
            f64::from(agree) >= 0.999 * 6912.0,
            "scene {k}: {agree} agree"
        );
        assert!(
            seen > 500,
            "scene {k}: the triangle covers only {seen} pixels"
        );
        assert!(worst < 1e-2, "scene {k}: worst relative difference {worst}");
        assert!(s.triangles_clipped >= 1 && s.triangles_created >= 1);
        if k == 0 {
            assert_eq!((s.objects_rejected, s.triangles_rejected), (1, 1));
        }
    }
}
