//! A real asset in every pipeline: the committed glTF model (`examples/assets/`, vertex
//! normals, texture coordinates, base-colour textures, a normal map, an alpha cut-out, vertex
//! colours, no light) loads with its default environment and renders in each pipeline; those that use the environment show the
//! textures (the checker's two colours), radiosity (emitters only) says it is unlit, and the
//! path tracer adds the light the floor and the sphere pass between them.

use strahl::combined::RadiosityTrace;
use strahl::glam::Vec3;
use strahl::radiosity::{Meshing, Radiosity};
use strahl::raster::{Pipeline, Shading};
use strahl::scene::{Image, LightUse, Scene, Unlit};
use strahl::trace::{Distributed, PathTracer, Whitted};

fn model() -> Scene {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/assets/textured_sphere.gltf"
    );
    let (scene, report) =
        strahl::io::load_gltf_with_report(file).expect("the committed model loads");
    assert!(
        !report.notes.is_empty(),
        "the default environment is reported"
    );
    let scene = scene.with_resolution(48, 48).unwrap();
    assert!(scene.environment().is_some());
    // Two colour checkers, the leaf's RGBA disc, the floor's normal map.
    assert_eq!(scene.textures().len(), 4);
    let f = scene.features();
    assert!(f.textures && f.shading_normals && f.cutouts);
    assert!(
        scene
            .materials()
            .iter()
            .any(|(_, m)| m.maps.normal.is_some())
    );
    assert!(
        scene
            .objects()
            .iter()
            .any(|o| matches!(&o.shape, strahl::scene::Shape::Mesh(m) if m.has_colors()))
    );
    scene
}

/// Every pixel finite; the mean and the spread (the checker shows as contrast between
/// neighbouring pixels).
fn check(name: &str, image: &Image) -> (f64, f64) {
    let p = image.pixels();
    assert!(
        p.iter().all(|v| v.is_finite()),
        "{name}: a non-finite pixel"
    );
    let lum = |v: &Vec3| f64::from(v.x + v.y + v.z) / 3.0;
    let mean = p.iter().map(lum).sum::<f64>() / p.len() as f64;
    let contrast = p
        .windows(2)
        .map(|w| (lum(&w[0]) - lum(&w[1])).abs())
        .sum::<f64>()
        / p.len() as f64;
    (mean, contrast)
}

#[test]
fn the_textured_model_renders_in_every_pipeline() {
    let scene = model();
    let geometry = strahl::geometry_of(&scene);
    let raster = |shading| {
        Pipeline {
            shading,
            ..Pipeline::default()
        }
        .render(&scene)
        .unwrap()
        .image
    };
    let rt = RadiosityTrace {
        radiosity: Radiosity {
            meshing: Meshing::PatchCount(300),
            ..Radiosity::default()
        },
        tracer: Distributed::default(),
        ..RadiosityTrace::default()
    }
    .render(&scene)
    .unwrap();
    let lit = [
        (
            "whitted",
            Whitted::default().render(&scene, &geometry).image(),
        ),
        (
            "distributed",
            Distributed::default().render(&scene, &geometry).image(),
        ),
        ("gouraud", raster(Shading::Gouraud)),
        ("phong", raster(Shading::Phong)),
        ("radiosity-trace", rt.render.image()),
        (
            "path",
            PathTracer::default().render(&scene, &geometry).image(),
        ),
    ];
    let mut means = Vec::new();
    for (name, image) in &lit {
        let (mean, contrast) = check(name, image);
        eprintln!("{name}: mean {mean:.4}, neighbour contrast {contrast:.4}");
        assert!(mean > 0.1, "{name}: mean {mean}");
        assert!(contrast > 0.01, "{name}: no texture visible ({contrast})");
        means.push(mean);
    }
    // The path tracer: the distributed tracer's direct light plus the interreflection, which
    // is non-negative: measured 5.1 % of the mean here (0.4725 against 0.4495), where the
    // path tracer's mean varies by 0.035 % between seeds (16 spp over 48² pixels, four seeds).
    let (distributed, path) = (means[1], means[5]);
    assert!(
        path > 1.01 * distributed,
        "path {path}, distributed {distributed}"
    );
    // Radiosity takes emitters only: the environment does not light it, and it says so.
    assert_eq!(scene.unlit(LightUse::Emitters), Some(Unlit::NoLight));
    let solved = strahl::solve_radiosity(
        &scene,
        &Radiosity {
            meshing: Meshing::PatchCount(300),
            ..Radiosity::default()
        },
    )
    .unwrap();
    assert_eq!(solved.unlit, Some(Unlit::NoLight));
}

/// The same model with external image files and as a GLB (images in buffer views): the same
/// meshes, materials and texels as the embedded file, and so the same image.
#[test]
fn external_images_and_glb_load_the_same_model() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/scenes/textured");
    let embedded = model();
    for file in ["textured_sphere_external.gltf", "textured_sphere.glb"] {
        let (scene, _) = strahl::io::load_gltf_with_report(format!("{dir}/{file}")).expect(file);
        let scene = scene.with_resolution(48, 48).unwrap();
        assert_eq!(scene.objects(), embedded.objects(), "{file}");
        let materials = |s: &Scene| s.materials().iter().map(|(_, m)| *m).collect::<Vec<_>>();
        assert_eq!(materials(&scene), materials(&embedded), "{file}");
        let textures = |s: &Scene| {
            s.textures()
                .iter()
                .map(|(_, t)| t.clone())
                .collect::<Vec<_>>()
        };
        assert!(
            textures(&scene) == textures(&embedded),
            "{file}: the texels differ"
        );
        let render = |s: &Scene| {
            Distributed::default()
                .render(s, &strahl::geometry_of(s))
                .image()
        };
        assert!(
            render(&scene) == render(&embedded),
            "{file}: the image differs"
        );
    }
}
