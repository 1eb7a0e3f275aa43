//! Textures seen head-on by the tracer, the rasterizer against the tracer on a textured scene.

use strahl::glam::{DVec2, Vec2, Vec3, Vec4};
use strahl::raster::{Pipeline, Shading};
use strahl::scene::{Camera, Filter, Light, Material, Mesh, ObjectDesc, Scene, Texture};
use strahl::trace::Whitted;

const W: u32 = 8;

/// An 8 × 8 texture of distinct values: texel (x, y) = (x/8, y/8, (x + 8y)/64).
fn texels() -> Vec<Vec4> {
    (0..W * W)
        .map(|k| {
            let (x, y) = ((k % W) as f32, (k / W) as f32);
            Vec4::new(x / 8.0, y / 8.0, k as f32 / 64.0, 1.0)
        })
        .collect()
}

/// The unit quad in the plane z = 0, facing −z (the camera at z = −2, which sees +x on the
/// image's left), uv (0, 0) at the image's top-left corner (x = 1, y = 1).
fn quad_scene(texture: Texture, emissive: bool) -> Scene {
    let mesh = Mesh::new(
        vec![
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::ZERO,
            Vec3::new(1.0, 0.0, 0.0),
        ],
        vec![[0, 2, 1], [0, 3, 2]],
    )
    .with_uvs(vec![Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y]);
    let mut b = Scene::builder().camera(Camera::new(
        Vec3::new(0.5, 0.5, -2.0),
        Vec3::new(0.5, 0.5, 0.0),
        Vec3::Y,
        30.0,
        64,
        64,
    ));
    let t = b.add_texture("checker", texture);
    let m = if emissive {
        Material::emissive(Vec3::ONE).with_emission_map(t)
    } else {
        Material::diffuse(Vec3::splat(0.8)).with_diffuse_map(t)
    };
    b.material("m", m)
        .object(ObjectDesc::mesh("quad", mesh, "m"))
        .light(Light::point(Vec3::new(0.2, 0.9, -1.0), Vec3::splat(2.0)))
        .build()
        .unwrap()
}

/// The quad's texture coordinates (f64) where the ray through pixel `(x, y)`'s centre meets it.
fn uv_of_pixel(camera: &Camera, x: u32, y: u32) -> Option<DVec2> {
    let ray = camera.ray(
        Vec2::new(x as f32 + 0.5, y as f32 + 0.5),
        Vec2::splat(0.5),
        0.0,
    );
    let (o, d) = (ray.origin.as_dvec3(), ray.direction.as_dvec3());
    let t = -o.z / d.z;
    let p = o + t * d;
    let uv = DVec2::new(1.0 - p.x, 1.0 - p.y);
    (uv.cmpgt(DVec2::splat(1e-3)).all() && uv.cmplt(DVec2::splat(1.0 - 1e-3)).all()).then_some(uv)
}

fn render(scene: &Scene) -> strahl::scene::Image {
    Whitted {
        max_depth: 0,
        ..Whitted::default()
    }
    .render(scene, &strahl::geometry_of(scene))
    .image()
}

#[test]
fn nearest_lookups_reproduce_the_texels() {
    let scene = quad_scene(
        Texture::new(W, W, texels())
            .unwrap()
            .with_filter(Filter::Nearest),
        true,
    );
    let image = render(&scene);
    let texels = texels();
    let mut checked = 0;
    for y in 0..64 {
        for x in 0..64 {
            let Some(uv) = uv_of_pixel(scene.camera(), x, y) else {
                continue;
            };
            let s = uv * f64::from(W);
            // Away from texel edges, where f32 rounding of the hit could pick the neighbour.
            if (s - s.round()).abs().min_element() < 1e-3 {
                continue;
            }
            let t = texels[(s.y as u32 * W + s.x as u32) as usize];
            assert_eq!(image.get(x, y), t.truncate(), "pixel ({x}, {y}), uv {uv}");
            checked += 1;
        }
    }
    assert!(checked > 1000, "{checked}");
}

#[test]
fn bilinear_lookups_match_the_closed_form() {
    let scene = quad_scene(
        Texture::new(W, W, texels())
            .unwrap()
            .with_filter(Filter::Bilinear),
        true,
    );
    let image = render(&scene);
    let texels = texels();
    // Repeat wrap: texel indices modulo 8.
    let at = |x: i64, y: i64| {
        texels[(y.rem_euclid(8) * 8 + x.rem_euclid(8)) as usize]
            .truncate()
            .as_dvec3()
    };
    let mut worst = 0.0f64;
    for y in 0..64 {
        for x in 0..64 {
            let Some(uv) = uv_of_pixel(scene.camera(), x, y) else {
                continue;
            };
            // Texel centres at (i + ½)/8: s = 8u − ½.
            let s = uv * 8.0 - 0.5;
            let (i, j) = (s.x.floor() as i64, s.y.floor() as i64);
            let (a, b) = (s.x - s.x.floor(), s.y - s.y.floor());
            let expected = at(i, j) * (1.0 - a) * (1.0 - b)
                + at(i + 1, j) * a * (1.0 - b)
                + at(i, j + 1) * (1.0 - a) * b
                + at(i + 1, j + 1) * a * b;
            worst = worst.max((image.get(x, y).as_dvec3() - expected).abs().max_element());
        }
    }
    // The hit's uv carries f32 rounding of ~1e-6 relative; the texture changes by at most
    // 7/8 per texel (the wrap from x = 7 to 0), 7 per unit of s, so 8 · 7 · 1e-6 < 1e-4.
    eprintln!("bilinear: worst difference from the closed form {worst:.2e}");
    assert!(worst < 1e-4, "{worst}");
}

/// Phong raster against Whitted (max depth 0, no occlusion possible) on a diffuse quad with a
/// mip-mapped texture: the same texel footprint (the ray cone of a pixel) and the same
/// interpolation, so per pixel they agree as on untextured geometry (1 %, the bound of
/// `raster_vs_trace.rs`, whose reasoning applies: the raster's shading point lies up to
/// 1/256 pixel off the ray's hit, and the texture changes by at most 1/8 per texel, 8 texels
/// over ~40 pixels, so by < 10⁻⁴ over that offset).
#[test]
fn phong_raster_and_whitted_agree_on_a_textured_quad() {
    let scene = quad_scene(
        Texture::new(W, W, texels())
            .unwrap()
            .with_filter(Filter::Trilinear),
        false,
    );
    let traced = render(&scene);
    let raster = Pipeline {
        shading: Shading::Phong,
        ..Pipeline::default()
    }
    .render(&scene)
    .unwrap();
    let (mut compared, mut worst) = (0, 0.0f32);
    for y in 0..64 {
        for x in 0..64 {
            if uv_of_pixel(scene.camera(), x, y).is_none() {
                continue;
            }
            let (a, b) = (traced.get(x, y), raster.image.get(x, y));
            let rel = (a - b).abs().max_element() / a.max_element().max(1e-3);
            worst = worst.max(rel);
            compared += 1;
        }
    }
    eprintln!(
        "textured quad: raster against Whitted at {compared} pixels, worst relative difference {worst:.2e}"
    );
    assert!(
        compared > 1000 && worst < 0.01,
        "{compared} pixels, worst {worst}"
    );
}

/// Alpha cut-outs: a quad whose texture is transparent (alpha 0) on its left half and opaque
/// on its right, cut at 0.5. Camera rays see through the transparent half to an emitter
/// behind it (Whitted and the Phong raster, which discards the fragments), and shadow rays
/// pass through it: a floor under the quad is lit only below the transparent half.
#[test]
fn alpha_cutouts_let_rays_and_shadow_rays_through() {
    let half = |alpha_left: f32| {
        Texture::new(2, 1, vec![Vec4::new(1.0, 1.0, 1.0, alpha_left), Vec4::ONE])
            .unwrap()
            .with_filter(Filter::Nearest)
    };
    // The quad in z = 0 facing −z, u = 0 at x = 1 (the image's left), as `quad_scene`.
    let quad = |y: f32| {
        Mesh::new(
            vec![
                Vec3::new(1.0, y + 1.0, 0.0),
                Vec3::new(0.0, y + 1.0, 0.0),
                Vec3::new(0.0, y, 0.0),
                Vec3::new(1.0, y, 0.0),
            ],
            vec![[0, 2, 1], [0, 3, 2]],
        )
        .with_uvs(vec![Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y])
    };
    let mut b = Scene::builder().camera(Camera::new(
        Vec3::new(0.5, 0.5, -2.0),
        Vec3::new(0.5, 0.5, 0.0),
        Vec3::Y,
        30.0,
        64,
        64,
    ));
    let t = b.add_texture("half", half(0.0));
    let back = Mesh::new(
        vec![
            Vec3::new(3.0, 3.0, 1.0),
            Vec3::new(-2.0, 3.0, 1.0),
            Vec3::new(-2.0, -2.0, 1.0),
            Vec3::new(3.0, -2.0, 1.0),
        ],
        vec![[0, 2, 1], [0, 3, 2]],
    );
    let scene = b
        .material("cut", Material::default().with_cutout(1.0, Some(t), 0.5))
        .material("lamp", Material::emissive(Vec3::ONE))
        .object(ObjectDesc::mesh("quad", quad(0.0), "cut"))
        .object(ObjectDesc::mesh("back", back, "lamp"))
        .build()
        .unwrap();
    assert!(scene.features().cutouts);
    let traced = render(&scene);
    let raster = Pipeline {
        shading: Shading::Phong,
        ..Pipeline::default()
    }
    .render(&scene)
    .unwrap()
    .image;
    let mut seen = [0; 2];
    for y in 0..64 {
        for x in 0..64 {
            let Some(uv) = uv_of_pixel(scene.camera(), x, y) else {
                continue;
            };
            if (uv.x - 0.5).abs() < 0.02 {
                continue;
            }
            let expected = if uv.x < 0.5 { Vec3::ONE } else { Vec3::ZERO };
            assert_eq!(
                traced.get(x, y),
                expected,
                "Whitted, pixel ({x}, {y}), uv {uv}"
            );
            assert_eq!(
                raster.get(x, y),
                expected,
                "raster, pixel ({x}, {y}), uv {uv}"
            );
            seen[usize::from(uv.x < 0.5)] += 1;
        }
    }
    assert!(seen[0] > 500 && seen[1] > 500, "{seen:?}");

    // Shadows: the quad, now horizontal at y = 1 over a floor at y = 0, a light above it.
    let flat = |y: f32| {
        Mesh::new(
            vec![
                Vec3::new(1.0, y, 2.0),
                Vec3::new(-1.0, y, 2.0),
                Vec3::new(-1.0, y, 0.0),
                Vec3::new(1.0, y, 0.0),
            ],
            vec![[0, 1, 2], [0, 2, 3]],
        )
        .with_uvs(vec![Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y])
    };
    let mut b = Scene::builder().camera(Camera::new(
        Vec3::new(0.0, 0.5, -3.0),
        Vec3::new(0.0, 0.0, 1.0),
        Vec3::Y,
        20.0,
        64,
        64,
    ));
    let t = b.add_texture("half", half(0.0));
    let scene = b
        .material(
            "cut",
            Material::diffuse(Vec3::splat(0.5)).with_cutout(1.0, Some(t), 0.5),
        )
        .material("floor", Material::diffuse(Vec3::splat(0.5)))
        .object(ObjectDesc::mesh("roof", flat(1.0), "cut"))
        .object(ObjectDesc::mesh("floor", flat(0.0), "floor"))
        .light(Light::point(Vec3::new(0.0, 3.0, 1.0), Vec3::splat(10.0)))
        .build()
        .unwrap();
    let image = render(&scene);
    let (mut lit, mut dark) = (0, 0);
    for y in 0..64 {
        for x in 0..64 {
            let ray = scene.camera().ray(
                Vec2::new(x as f32 + 0.5, y as f32 + 0.5),
                Vec2::splat(0.5),
                0.0,
            );
            let t = -ray.origin.y / ray.direction.y;
            let p = ray.origin + t * ray.direction;
            if !(t > 0.0 && p.x.abs() < 1.0 && p.z > 0.0 && p.z < 2.0) {
                continue;
            }
            // The light at (0, 3, 1) casts the roof's u = ½ edge (x = 0) onto x = 0.
            let v = image.get(x, y).x;
            if p.x > 0.05 {
                assert!(
                    v > 0.05,
                    "pixel ({x}, {y}) at x = {}: {v}, should be lit through the cut half",
                    p.x
                );
                lit += 1;
            } else if p.x < -0.05 {
                assert_eq!(
                    v, 0.0,
                    "pixel ({x}, {y}) at x = {}: should be in the opaque half's shadow",
                    p.x
                );
                dark += 1;
            }
        }
    }
    assert!(lit > 100 && dark > 100, "{lit} lit, {dark} dark");
}

/// A normal map bends the shading normal in the tangent frame (t along +u, b "up" in the
/// image, n the vertex normal), with tangents strahl makes from the uvs: on the head-on quad
/// (u toward −x, v toward −y, n = −z) a constant map vector m gives the world normal
/// `normalize(−mₓ, m_y, −m_z)`, and the radiance is the Lambertian closed form with it.
#[test]
fn normal_maps_bend_the_shading_normal_in_the_tangent_frame() {
    let m = Vec3::new(0.3, -0.2, 0.9).normalize();
    let texel = (m * 0.5 + Vec3::splat(0.5)).extend(1.0);
    let light = Vec3::new(0.2, 0.9, -1.0);
    let build = |map: bool| {
        let mesh = Mesh::new(
            vec![
                Vec3::new(1.0, 1.0, 0.0),
                Vec3::new(0.0, 1.0, 0.0),
                Vec3::ZERO,
                Vec3::new(1.0, 0.0, 0.0),
            ],
            vec![[0, 2, 1], [0, 3, 2]],
        )
        .with_uvs(vec![Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y])
        .with_normals(vec![Vec3::NEG_Z; 4]);
        let mut b = Scene::builder().camera(Camera::new(
            Vec3::new(0.5, 0.5, -2.0),
            Vec3::new(0.5, 0.5, 0.0),
            Vec3::Y,
            30.0,
            64,
            64,
        ));
        let t = b.add_texture(
            "bumps",
            Texture::new(1, 1, vec![texel])
                .unwrap()
                .with_filter(Filter::Nearest),
        );
        let mut material = Material::diffuse(Vec3::splat(0.5));
        if map {
            material = material.with_normal_map(t, 1.0);
        }
        b.material("m", material)
            .object(ObjectDesc::mesh("quad", mesh, "m"))
            .light(Light::point(light, Vec3::splat(2.0)))
            .build()
            .unwrap()
    };
    let scene = build(true);
    let image = render(&scene);
    // m is stored as f32 texels 0.5 + 0.5 m, decoded as 2 T − 1: m again up to rounding.
    let world = Vec3::new(-m.x, m.y, -m.z).normalize().as_dvec3();
    let mut worst = 0.0f64;
    for y in 0..64 {
        for x in 0..64 {
            let Some(uv) = uv_of_pixel(scene.camera(), x, y) else {
                continue;
            };
            let p = strahl::glam::DVec3::new(1.0 - uv.x, 1.0 - uv.y, 0.0);
            let to = light.as_dvec3() - p;
            let r2 = to.length_squared();
            let cos = world.dot(to / r2.sqrt()).max(0.0);
            let expected = 0.5 / std::f64::consts::PI * 2.0 * cos / r2;
            let got = f64::from(image.get(x, y).x);
            worst = worst.max((got - expected).abs() / expected);
        }
    }
    eprintln!("normal map: worst relative difference from the closed form {worst:.2e}");
    // f32 shading (a few ulps in the normal, the point and the light direction).
    assert!(worst < 1e-4, "{worst}");
    // A flat map (0.5, 0.5, 1) is the vertex normal: the same image as without a map.
    let flat = Texture::new(1, 1, vec![Vec4::new(0.5, 0.5, 1.0, 1.0)]).unwrap();
    let mut b = build(false).to_builder();
    let id = b.add_texture("flat", flat);
    let with_flat = b
        .material(
            "flat",
            Material::diffuse(Vec3::splat(0.5)).with_normal_map(id, 1.0),
        )
        .retain_objects(|_| false)
        .object(ObjectDesc::mesh(
            "quad",
            match &build(false).objects()[0].shape {
                strahl::scene::Shape::Mesh(m) => m.clone(),
                _ => unreachable!(),
            },
            "flat",
        ))
        .build()
        .unwrap();
    let (a, b) = (render(&with_flat), render(&build(false)));
    let diff = a
        .pixels()
        .iter()
        .zip(b.pixels())
        .map(|(p, q)| (*p - *q).abs().max_element() / q.max_element().max(1e-6))
        .fold(0.0f32, f32::max);
    assert!(diff < 1e-5, "a flat normal map changed the image by {diff}");
}
