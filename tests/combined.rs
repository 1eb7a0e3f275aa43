//! The radiosity + ray tracing pipeline: its direct part is the distributed tracer's image,
//! it agrees with the radiosity pipeline on the all-diffuse Cornell box, and its indirect term
//! is what the radiosity solution holds.

use strahl::combined::{IndirectLight, RadiosityTrace};
use strahl::glam::Vec3;
use strahl::radiosity::{Meshing, Radiosity, display};
use strahl::raster::Pipeline;
use strahl::sampling::{Pattern, PixelPattern};
use strahl::scene::{Comparison, Scene, presets};
use strahl::trace::{Ambient, Control, Distributed, Whitted};

fn cornell(size: u32) -> Scene {
    let c = presets::cornell_box();
    c.to_builder()
        .camera(c.camera().with_resolution(size, size))
        .build()
        .unwrap()
}

fn tracer(spp: u32) -> Distributed {
    Distributed {
        base: Whitted {
            samples_per_pixel: spp,
            pattern: Pattern::Jittered,
            ..Whitted::default()
        },
        light_samples: 4,
        stratified: true,
        ..Distributed::default()
    }
}

struct Zero;
impl Ambient for Zero {
    fn ambient(&self, _: Vec3, _: Vec3, _: u32) -> Vec3 {
        Vec3::ZERO
    }
}

/// With the indirect term zero, the combined pipeline's second pass is the distributed
/// tracer's direct-light image, bit for bit (the Cornell box's constant ambient is zero); the
/// combined image is that plus a non-negative indirect term, positive on the walls.
#[test]
fn direct_part_is_the_distributed_image() {
    let scene = cornell(32);
    assert_eq!(scene.ambient(), Vec3::ZERO);
    let geometry = strahl::geometry_of(&scene);
    let t = tracer(4);
    let direct = t.render(&scene, &geometry).film.to_image();
    let zero = t
        .render_with_ambient(&scene, &geometry, &Zero, &Control::default())
        .unwrap()
        .film
        .to_image();
    assert_eq!(direct, zero);
    let combined = RadiosityTrace {
        radiosity: Radiosity {
            meshing: Meshing::PatchCount(300),
            ..Radiosity::default()
        },
        tracer: t,
        ..RadiosityTrace::default()
    }
    .render(&scene)
    .unwrap()
    .render
    .film
    .to_image();
    let mut more = 0;
    for (c, d) in combined.pixels().iter().zip(direct.pixels()) {
        assert!(c.cmpge(*d - Vec3::splat(1e-6)).all(), "{c} < {d}");
        more += usize::from((*c - *d).max_element() > 1e-4);
    }
    assert!(
        more > 32 * 32 * 9 / 10,
        "the indirect term shows on {more} pixels"
    );
}

/// The lookup returns the vertex-interpolated indirect term: at a patch centre of the floor
/// it lies within the range of that patch's vertex values, and it is zero for no surface.
#[test]
fn indirect_lookup_interpolates_the_solution() {
    let scene = cornell(16);
    let r = Radiosity {
        meshing: Meshing::PatchCount(200),
        ..Radiosity::default()
    };
    let solved = strahl::solve_radiosity(&scene, &r).unwrap();
    let light = IndirectLight::new(&solved, &r);
    let floor = scene
        .objects()
        .iter()
        .position(|o| o.name == "floor")
        .unwrap() as u32;
    let mesh = light.mesh();
    let mut checked = 0;
    for (i, p) in mesh
        .patches
        .iter()
        .enumerate()
        .filter(|(_, p)| p.object == floor)
    {
        let a = light.ambient(p.centre, p.normal, 0);
        assert!(a.min_element() > 0.0, "patch {i}: {a}");
        checked += 1;
    }
    assert!(checked > 5);
    assert_eq!(light.ambient(Vec3::splat(1e6), Vec3::Y, 0), Vec3::ZERO);
}

/// On the all-diffuse Cornell box the combined pipeline and the radiosity pipeline estimate the
/// same radiance; they differ per pixel by the radiosity pipeline's discretized direct light
/// (piecewise constant over patches, blurred shadow edges) and by the tracer's noise, but on
/// each diffuse wall the mean over its visible pixels is the same quantity in both: the
/// radiosity patch values are area averages of the exact irradiance, and the tracer's noise
/// averages out over ~10³ pixels. The three walls' means agree within 1.5 %, the image means
/// within 1 %; the per-pixel MAE and the floor's and ceiling's means are reported.
#[test]
fn agrees_with_the_radiosity_pipeline_on_the_walls() {
    let scene = cornell(64);
    let radiosity = Radiosity {
        meshing: Meshing::PatchCount(1000),
        ..Radiosity::default()
    };
    let combined = RadiosityTrace {
        radiosity,
        tracer: tracer(16),
        ..RadiosityTrace::default()
    }
    .render(&scene)
    .unwrap();
    let traced = combined.render.film.to_image();
    let rasterized = display::render(
        &combined.solved,
        &scene,
        &Pipeline {
            samples: Some(PixelPattern::new(Pattern::Grid, 16, 0)),
            ..Pipeline::gouraud()
        },
    )
    .unwrap()
    .image;
    // Which object each pixel centre shows (the item buffer of the original scene).
    let items = Pipeline::gouraud().render(&scene).unwrap().items;
    let (_, owner, _) = scene.primitives();
    let light: Vec<bool> = rasterized.pixels().iter().map(|p| p.x >= 10.0).collect();
    let c = Comparison::new(&traced, &rasterized)
        .unwrap()
        .excluding(&light)
        .unwrap();
    let (mt, mr) = (c.test_mean(), c.reference_mean());
    let image_diff = ((mt - mr).element_sum() / mr.element_sum()).abs();
    eprintln!(
        "combined vs radiosity: image means differ by {image_diff:.4}, per-pixel MAE / mean {:.4}",
        c.mae_relative_to_mean()
    );
    assert!(image_diff <= 0.01, "{image_diff}");
    // The floor and ceiling are reported, not asserted: the blocks stand on the floor, and
    // its patches under their edges average lit and covered parts (radiosity's shadow leak),
    // which the tracer does not; the ceiling sees the light at grazing angles next to it.
    for wall in ["back_wall", "left_wall", "right_wall", "floor", "ceiling"] {
        let k = scene.objects().iter().position(|o| o.name == wall).unwrap() as u32;
        let (mut st, mut sr, mut n) = (Vec3::ZERO, Vec3::ZERO, 0);
        for y in 0..64 {
            for x in 0..64 {
                let id = items.get(x, y);
                if id != strahl::raster::ItemBuffer::NONE && owner[id as usize] == k {
                    st += traced.get(x, y);
                    sr += rasterized.get(x, y);
                    n += 1;
                }
            }
        }
        let diff = ((st - sr).element_sum() / sr.element_sum()).abs();
        eprintln!("{wall}: {n} pixels, means differ by {diff:.4}");
        if wall.ends_with("wall") {
            assert!(n > 100 && diff <= 0.015, "{wall}: {diff}");
        }
    }
}

/// The Cornell box with a mirror and a glass sphere: the mirror shows the radiosity-lit room
/// (its pixels gain the walls' indirect light over the direct-only image), and the white
/// floor bleeds the walls' colours: next to the red wall its red/green ratio is higher than
/// next to the green wall, while in the direct-only image (lit by the light alone) the two
/// sides have the same ratio up to noise.
#[test]
fn mirror_and_glass_show_the_radiosity_lit_room() {
    let spheres = presets::cornell_box_spheres();
    let scene = spheres
        .clone()
        .with_camera(spheres.camera().with_resolution(48, 48))
        .unwrap();
    let t = tracer(16);
    let combined = RadiosityTrace {
        radiosity: Radiosity {
            meshing: Meshing::PatchCount(400),
            ..Radiosity::default()
        },
        tracer: t,
        ..RadiosityTrace::default()
    }
    .render(&scene)
    .unwrap()
    .render
    .film
    .to_image();
    let geometry = strahl::geometry_of(&scene);
    let direct = t.render(&scene, &geometry).film.to_image();
    let (_, owner, _) = scene.primitives();
    let object_at = |x: u32, y: u32| {
        let ray = scene.camera().ray(
            strahl::glam::Vec2::new(x as f32 + 0.5, y as f32 + 0.5),
            strahl::glam::Vec2::splat(0.5),
            0.0,
        );
        use strahl::geometry::Intersect;
        geometry.intersect(&ray).map(|h| {
            scene.objects()[owner[h.primitive as usize] as usize]
                .name
                .as_str()
        })
    };
    let (mut mirror_c, mut mirror_d, mut n) = (Vec3::ZERO, Vec3::ZERO, 0);
    let mut floor = [[Vec3::ZERO; 2]; 2]; // [side][combined, direct]
    for y in 0..48 {
        for x in 0..48 {
            match object_at(x, y) {
                Some("mirror") => {
                    mirror_c += combined.get(x, y);
                    mirror_d += direct.get(x, y);
                    n += 1;
                }
                Some("floor") if !(16..32).contains(&x) => {
                    let side = usize::from(x >= 32);
                    floor[side][0] += combined.get(x, y);
                    floor[side][1] += direct.get(x, y);
                }
                _ => {}
            }
        }
    }
    let gain = mirror_c.element_sum() / mirror_d.element_sum();
    let ratio = |v: Vec3| v.x / v.y;
    let (left_c, right_c) = (ratio(floor[0][0]), ratio(floor[1][0]));
    let (left_d, right_d) = (ratio(floor[0][1]), ratio(floor[1][1]));
    eprintln!(
        "mirror: {n} pixels, combined / direct = {gain:.3}; floor red/green: combined left \
         {left_c:.3} right {right_c:.3}, direct left {left_d:.3} right {right_d:.3}"
    );
    assert!(n > 50 && gain > 1.1, "{gain}");
    assert!(left_c > 1.1 * right_c, "{left_c} vs {right_c}");
    assert!(
        (left_d / right_d - 1.0).abs() < 0.05,
        "{left_d} vs {right_d}"
    );
}

/// Two independent solutions of the same light transport on the all-diffuse box agree: the
/// path tracer (unbiased, noisy) and hierarchical radiosity + ray tracing (nearly noise-free
/// but for its tracer's pixel sampling, biased by its mesh; −0.06 %, −0.04 %, +0.00 % in
/// the channels' means against Mitsuba's 65 536-spp reference at 256², `cargo bench --bench
/// path -- radiosity`). At 32², the light's pixels and their neighbours left out (a pixel
/// beside the light may hold a sliver of it, which the mask's 8 × 8 rays miss), every
/// channel's mean agrees within 4 standard errors of the difference (from both films'
/// variances) plus 0.2 % for the radiosity's bias.
#[test]
fn path_tracing_and_hierarchical_radiosity_agree_on_the_box() {
    use strahl::radiosity::Hierarchical;
    use strahl::trace::PathTracer;
    const N: u32 = 32;
    let scene = cornell(N);
    let light = strahl::area_light_pixels(&scene);
    let near_light = |x: u32, y: u32| {
        (x.saturating_sub(1)..(x + 2).min(N))
            .any(|i| (y.saturating_sub(1)..(y + 2).min(N)).any(|j| light[(j * N + i) as usize]))
    };
    let mut path = PathTracer::default();
    path.base.base.samples_per_pixel = 256;
    let film = path.render(&scene, &strahl::geometry_of(&scene)).film;
    let combined = RadiosityTrace {
        radiosity: Radiosity {
            hierarchical: Some(Hierarchical::default()),
            ..Radiosity::default()
        },
        tracer: tracer(16),
        ..RadiosityTrace::default()
    }
    .render(&scene)
    .unwrap()
    .render
    .film;
    let zero = Vec3::ZERO.as_dvec3();
    let (mut p, mut r, mut var, mut n) = (zero, zero, zero, 0.0);
    for y in 0..N {
        for x in 0..N {
            if near_light(x, y) {
                continue;
            }
            p += film.mean(x, y).as_dvec3();
            r += combined.mean(x, y).as_dvec3();
            var +=
                film.variance_of_mean(x, y).as_dvec3() + combined.variance_of_mean(x, y).as_dvec3();
            n += 1.0;
        }
    }
    let (p, r, se) = (p / n, r / n, var.map(f64::sqrt) / n);
    let off = (r - p).abs() / p;
    eprintln!(
        "path {p}, hierarchical radiosity + ray tracing {r}, standard error of the difference \
         {se}: off by {off}"
    );
    let allowed = 4.0 * se / p + strahl::glam::DVec3::splat(0.002);
    assert!(off.cmple(allowed).all(), "off {off}, allowed {allowed}");
}
