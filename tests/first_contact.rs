//! The traps of the first hour, each pinned by a test that failed before its fix: the
//! rasterizer lights scenes with area lights, every pipeline reports a scene it will render
//! black, and the light mask of error measurements is the set of pixels an emitter covers.

use strahl::combined::RadiosityTrace;
use strahl::glam::Vec3;
use strahl::radiosity::{Meshing, Radiosity};
use strahl::raster::{Pipeline, Shading};
use strahl::scene::{Light, LightUse, Scene, Unlit, presets};
use strahl::trace::{Distributed, Whitted};

fn mean(pixels: &[Vec3], mask: &[bool]) -> f64 {
    let kept: Vec<&Vec3> = pixels
        .iter()
        .zip(mask)
        .filter(|(_, m)| !**m)
        .map(|(p, _)| p)
        .collect();
    kept.iter()
        .map(|p| f64::from(p.x + p.y + p.z) / 3.0)
        .sum::<f64>()
        / kept.len() as f64
}

/// The raster and Whitted light by the same points (the emitter at its centroid with its
/// radiant intensity); the raster has no shadows (brighter where the blocks shadow the floor),
/// Whitted at depth 0 traces shadow rays. Light pixels excluded. Phong evaluates the model per
/// pixel: its mean is within 20 % of Whitted's. Gouraud evaluates it at the vertices, and the
/// box's walls are two triangles each, whose corners are far from the light and see it at
/// grazing angles: the lecture's artefact, a mean far below; on the box cut into ~2000
/// patches (the radiosity mesh) Gouraud is within 20 % too.
#[test]
fn the_raster_lights_the_cornell_box_like_whitted() {
    let scene = presets::cornell_box().with_resolution(64, 64).unwrap();
    let mask = strahl::area_light_pixels(&scene);
    let whitted = Whitted {
        max_depth: 0,
        ..Whitted::default()
    }
    .render(&scene, &strahl::geometry_of(&scene))
    .image();
    let reference = mean(whitted.pixels(), &mask);
    let render = |scene: &Scene, shading: Shading| {
        let r = Pipeline {
            shading,
            ..Pipeline::default()
        }
        .render(scene)
        .unwrap();
        assert_eq!(r.stats.unlit, None);
        r.image
    };
    let phong = render(&scene, Shading::Phong);
    let m = mean(phong.pixels(), &mask);
    let coarse = mean(render(&scene, Shading::Gouraud).pixels(), &mask);
    eprintln!("means: Whitted {reference:.5}, Phong {m:.5}, Gouraud {coarse:.5}");
    assert!(
        (m / reference - 1.0).abs() < 0.2,
        "Phong: mean {m} against Whitted's {reference}"
    );
    let meshed = Radiosity::default()
        .mesh(&scene)
        .unwrap()
        .to_scene(&scene)
        .unwrap();
    let m = mean(render(&meshed, Shading::Gouraud).pixels(), &mask);
    eprintln!(
        "means: Gouraud on {} triangles {m:.5}",
        meshed.primitive_count()
    );
    assert!(
        (m / reference - 1.0).abs() < 0.2,
        "Gouraud, finely meshed: mean {m} against Whitted's {reference}"
    );
    // Every pixel Whitted lights, each shading lights: nothing is black for want of a light.
    for shading in [Shading::Gouraud, Shading::Phong, Shading::Flat] {
        let image = render(&scene, shading.clone());
        let dark = image
            .pixels()
            .iter()
            .zip(whitted.pixels())
            .filter(|(r, w)| w.max_element() > 0.0 && r.max_element() == 0.0)
            .count();
        assert_eq!(
            dark, 0,
            "{shading:?}: {dark} pixels black that Whitted lights"
        );
    }
}

fn dark() -> Scene {
    presets::cornell_box()
        .to_builder()
        .retain_objects(|o| o.name != "light")
        .build()
        .unwrap()
        .with_resolution(8, 8)
        .unwrap()
}

fn radiosity() -> Radiosity {
    Radiosity {
        meshing: Meshing::PatchCount(60),
        ..Radiosity::default()
    }
}

#[test]
fn every_pipeline_reports_a_scene_without_light() {
    let scene = dark();
    assert_eq!(scene.unlit(LightUse::All), Some(Unlit::NoLight));
    let geometry = strahl::geometry_of(&scene);
    let none = Some(Unlit::NoLight);
    assert_eq!(
        Pipeline::gouraud().render(&scene).unwrap().stats.unlit,
        none
    );
    assert_eq!(Pipeline::phong().render(&scene).unwrap().stats.unlit, none);
    assert_eq!(
        Whitted::default().render(&scene, &geometry).stats.unlit,
        none
    );
    assert_eq!(
        Distributed::default().render(&scene, &geometry).stats.unlit,
        none
    );
    let solved = strahl::solve_radiosity(&scene, &radiosity()).unwrap();
    assert_eq!(solved.unlit, none);
    let combined = RadiosityTrace {
        radiosity: radiosity(),
        tracer: Distributed::default(),
        ..RadiosityTrace::default()
    }
    .render(&scene)
    .unwrap();
    assert_eq!(combined.render.stats.unlit, none);
    assert_eq!(combined.solved.unlit, none);
    // The image is black indeed (the background is black).
    let image = Whitted::default().render(&scene, &geometry).image();
    assert!(image.pixels().iter().all(|p| *p == Vec3::ZERO));
}

#[test]
fn point_lights_leave_only_radiosity_dark() {
    let scene = dark()
        .to_builder()
        .light(Light::point(
            Vec3::new(278.0, 500.0, 279.5),
            Vec3::splat(1e5),
        ))
        .build()
        .unwrap();
    let geometry = strahl::geometry_of(&scene);
    assert_eq!(
        Pipeline::gouraud().render(&scene).unwrap().stats.unlit,
        None
    );
    assert_eq!(
        Whitted::default().render(&scene, &geometry).stats.unlit,
        None
    );
    assert_eq!(
        Distributed::default().render(&scene, &geometry).stats.unlit,
        None
    );
    let solved = strahl::solve_radiosity(&scene, &radiosity()).unwrap();
    assert_eq!(solved.unlit, Some(Unlit::PointLightsOnly { count: 1 }));
    // An ambient term alone lights the tracers and the raster, not radiosity.
    let ambient = dark()
        .to_builder()
        .ambient(Vec3::splat(0.1))
        .build()
        .unwrap();
    assert_eq!(ambient.unlit(LightUse::All), None);
    assert_eq!(ambient.unlit(LightUse::Emitters), Some(Unlit::NoLight));
}

/// The mask by eye rays against the emitters equals the one the facade made before, by a
/// Whitted render of the lights alone (64 grid samples per pixel, black background).
#[test]
fn the_light_mask_is_the_pixels_the_emitters_cover() {
    for (w, h) in [(32, 32), (48, 40)] {
        let scene = presets::cornell_box().with_resolution(w, h).unwrap();
        let alone = scene
            .to_builder()
            .retain_objects(|o| o.name == "light")
            .build()
            .unwrap();
        let whitted = Whitted {
            samples_per_pixel: 64,
            pattern: strahl::sampling::Pattern::Grid,
            ..Whitted::default()
        };
        let image = whitted.render(&alone, &strahl::geometry_of(&alone)).image();
        let old: Vec<bool> = image
            .pixels()
            .iter()
            .map(|p| p.max_element() > 0.0)
            .collect();
        let new = strahl::area_light_pixels(&scene);
        assert_eq!(old, new, "{w}×{h}");
        assert!(new.iter().any(|&m| m));
    }
    // A background does not make every pixel a light pixel.
    let grey = presets::cornell_box()
        .to_builder()
        .background(Vec3::splat(0.5))
        .build()
        .unwrap()
        .with_resolution(16, 16)
        .unwrap();
    assert!(
        strahl::area_light_pixels(&grey)
            .iter()
            .filter(|&&m| m)
            .count()
            < 16 * 16 / 4
    );
}
