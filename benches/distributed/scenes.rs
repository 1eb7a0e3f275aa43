//! The settings on the scenes Mitsuba cannot render alike (its `roughconductor` is not a Phong
//! lobe): a glossy floor under a lamp, and the Cornell box with a glossy sphere seen through a
//! thin lens. Each against its own reference, the mean of two independent halves rendered
//! with the first setting at `REFERENCE_SPP` spp (their difference estimates the reference's
//! own noise, which is subtracted); MSE × s per setting and spp, medians of 3 runs.

use std::fmt::Write as _;
use std::time::Instant;

use strahl::glam::Vec3;
use strahl::scene::{Image, Material, ObjectDesc, Scene, presets};

use crate::{at, median, mse, settings};

const REFERENCE_SPP: u32 = 2048;

/// The Cornell box without its blocks, a glossy mirror sphere in focus, a diffuse one out of
/// focus (the `distributed` example's scene without its motion), 128 × 128.
fn depth_of_field() -> Scene {
    let cornell = presets::cornell_box();
    let glossy = Vec3::new(380.0, 100.0, 350.0);
    let cam = cornell.camera();
    let focus = (glossy - cam.position).dot(cam.frame().2) - 100.0;
    let camera = cam.with_resolution(128, 128).with_thin_lens(20.0, focus);
    cornell
        .to_builder()
        .camera(camera)
        .retain_objects(|o| !o.name.ends_with("_block"))
        .material(
            "glossy",
            Material::default()
                .with_mirror(Vec3::splat(0.8))
                .with_gloss(200.0),
        )
        .material("blue", Material::diffuse(Vec3::new(0.2, 0.3, 0.8)))
        .object(ObjectDesc::sphere("glossy", glossy, 100.0, "glossy"))
        .object(ObjectDesc::sphere(
            "blue",
            Vec3::new(170.0, 80.0, 150.0),
            80.0,
            "blue",
        ))
        .build()
        .expect("a valid scene")
}

fn glossy_floor() -> Scene {
    let s = presets::glossy_floor(100.0);
    let camera = s.camera().with_resolution(192, 128);
    s.with_camera(camera).expect("a valid camera")
}

pub(crate) fn run() {
    let mut md = String::from(
        "## Glossy and depth of field\n\nMSE × s against each scene's own reference \
         (2 × 2048 spp of the first setting, its noise subtracted), medians of 3 runs\n\n\
         | scene | spp | setting | seconds | RMSE | MSE × s | vs first |\n\
         | --- | ---: | --- | ---: | ---: | ---: | ---: |\n",
    );
    let settings = settings();
    for (name, scene) in [
        ("glossy floor", glossy_floor()),
        ("depth of field", depth_of_field()),
    ] {
        let geometry = strahl::geometry_of(&scene);
        let masked = strahl::area_light_pixels(&scene);
        let first = settings[0].1;
        let half = |seed| {
            at(first, REFERENCE_SPP, seed)
                .render(&scene, &geometry)
                .film
                .to_image()
        };
        let (a, b) = (half(0x5eed_0000), half(0x5eed_0001));
        let noise = mse(&a, &b, &masked) / 4.0;
        let reference = Image::from_pixels(
            a.width(),
            a.height(),
            a.pixels()
                .iter()
                .zip(b.pixels())
                .map(|(x, y)| 0.5 * (*x + *y))
                .collect(),
        );
        for spp in [16u32, 64, 256] {
            let mut base = None;
            for (sname, d) in &settings {
                let mut times = Vec::new();
                let mut m = 0.0;
                for seed in 0..3 {
                    let s = Instant::now();
                    let r = at(*d, spp, seed).render(&scene, &geometry);
                    times.push(s.elapsed().as_secs_f64());
                    m += (mse(&r.film.to_image(), &reference, &masked) - noise) / 3.0;
                }
                let t = median(times);
                let mt = m.max(0.0) * t;
                let rel = mt / *base.get_or_insert(mt);
                writeln!(
                    md,
                    "| {name} | {spp} | {sname} | {t:.3} | {:.4e} | {mt:.3e} | {rel:.2} |",
                    m.max(0.0).sqrt()
                )
                .expect("a String");
            }
        }
        eprintln!("scenes section: {name} done");
    }
    println!("{md}");
}
