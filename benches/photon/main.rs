//! Photon mapping: run time against error on the caustic scene, side by side with the path
//! tracer, radiosity + ray tracing and Mitsuba 3's path tracer; SPPM's convergence rate;
//! where a pass's time goes; how the defaults were chosen.
//!
//! `cargo bench --bench photon [-- SECTION…]`, sections (all by default):
//!
//! - `caustic`: `tests/scenes/cornell-box/scene-caustic.toml` (the box without its blocks, a
//!   glass sphere on the floor), 128 × 128, against the converged Mitsuba reference
//!   `target/peers/caustic_ref.exr` (8 × 16 384 spp, `tools/peers/README.md`; its own noise,
//!   from its halves `_ab` and `_cd`, is subtracted in MSE). Errors over the whole image
//!   (the light's pixels left out) and over the caustic region: the floor within one sphere
//!   radius of the sphere's contact point, seen directly (182 pixels). For 16, 64, 256 and
//!   1024 spp (`PHOTON_BENCH_SPP`; for photon mapping, passes), `photon`, `path` and
//!   `radiosity-trace` (each its defaults, with Fresnel glass) and Mitsuba (`path`,
//!   `max_depth` −1, 2 threads, warmed up) in turn, `PHOTON_BENCH_ROUNDS` rounds (3):
//!   median seconds, mean MSE, MSE × s and R = (MSE·t) / Mitsuba's at the same spp and at
//!   256 spp, the whole image's MAE / mean, the caustic region's mean against the
//!   reference's. CSV:
//!   `target/bench/photon_caustic.csv` (`tools/bench/plot_photon.py` plots it).
//! - `rate`: photon mapping's MSE against passes, 4 to 1024, three seeds: the slope of
//!   log MSE against log N (SPPM: −2/3 for α = 2/3). CSV: `target/bench/photon_rate.csv`.
//! - `breakdown`: seconds per pass by stage (camera paths, photons, grid and gathering),
//!   1 and 2 threads.
//! - `settings`: photons per pass, initial radius and α at 64 and 256 passes (how the
//!   defaults were chosen).

#[path = "../shared/machine.rs"]
mod machine;
#[path = "../shared/measure.rs"]
mod measure;
#[path = "../shared/mitsuba.rs"]
mod mitsuba;
mod sections;

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use strahl::combined::RadiosityTrace;
use strahl::geometry::Intersect;
use strahl::glam::{Vec2, Vec3};
use strahl::scene::{Comparison, Image, Scene};
use strahl::trace::{PathTracer, Sppm};

pub(crate) use measure::{env_list, median, mse, write_csv};

/// The caustic scene.
pub(crate) fn caustic_scene() -> Scene {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/cornell-box/scene-caustic.toml");
    strahl::io::load_scene(&path).expect("the caustic scene loads")
}

/// The converged reference, its error measures and masks.
pub(crate) struct Reference {
    pub(crate) image: Image,
    /// The light's pixels (left out of the whole image's errors).
    pub(crate) light: Vec<bool>,
    /// Everything but the caustic region (left out of its errors).
    pub(crate) outside: Vec<bool>,
    /// The reference's own MSE over the whole image and the region.
    pub(crate) noise: (f64, f64),
}

/// The caustic region: pixels whose eye ray (through the pixel centre) meets the floor
/// first, within one radius of the sphere's contact point (278, 0, 240).
fn region(scene: &Scene, geometry: &dyn Intersect) -> Vec<bool> {
    let (_, owner, _) = scene.primitives();
    let floor = scene
        .objects()
        .iter()
        .position(|o| o.name == "floor")
        .expect("a floor");
    let cam = scene.camera();
    let (w, h) = (cam.width(), cam.height());
    (0..w * h)
        .map(|j| {
            let film = Vec2::new((j % w) as f32 + 0.5, (j / w) as f32 + 0.5);
            let ray = cam.ray(film, Vec2::splat(0.5), 0.0);
            geometry.intersect(&ray).is_some_and(|hit| {
                let p = ray.at(hit.t);
                owner[hit.primitive as usize] as usize == floor
                    && Vec3::new(p.x - 278.0, 0.0, p.z - 240.0).length() < 100.0
            })
        })
        .collect()
}

pub(crate) fn reference(scene: &Scene, geometry: &dyn Intersect) -> Option<Reference> {
    let peers = concat!(env!("CARGO_MANIFEST_DIR"), "/target/peers");
    let path = format!("{peers}/caustic_ref.exr");
    let Ok(image) = strahl::io::image::read_exr(&path) else {
        println!("Mitsuba 3: {path} not found (tools/peers/README.md makes it); skipped.");
        return None;
    };
    let light = strahl::area_light_pixels(scene);
    let outside: Vec<bool> = region(scene, geometry).iter().map(|r| !r).collect();
    let noise = match (
        strahl::io::image::read_exr(format!("{peers}/caustic_ref_ab.exr")),
        strahl::io::image::read_exr(format!("{peers}/caustic_ref_cd.exr")),
    ) {
        (Ok(a), Ok(b)) => (mse(&a, &b, &light) / 4.0, mse(&a, &b, &outside) / 4.0),
        _ => (0.0, 0.0),
    };
    Some(Reference {
        image,
        light,
        outside,
        noise,
    })
}

/// The mean over the pixels not `masked` (all channels).
pub(crate) fn mean(image: &Image, masked: &[bool]) -> f64 {
    let (mut s, mut n) = (0.0f64, 0.0f64);
    for (p, m) in image.pixels().iter().zip(masked) {
        if !m {
            s += f64::from(p.x + p.y + p.z) / 3.0;
            n += 1.0;
        }
    }
    s / n
}

/// Photon mapping with its defaults (Fresnel glass) at `passes` passes and `seed`.
pub(crate) fn photon(passes: u32, seed: u64) -> Sppm {
    let mut s = Sppm::default().with_passes(passes);
    s.base.base.base.fresnel = true;
    s.base.base.base.seed = seed;
    s
}

/// The renderers compared on the caustic scene.
#[derive(Clone, Copy, Debug)]
enum Renderer {
    Photon,
    Path,
    RadiosityTrace,
    Mitsuba,
}

impl Renderer {
    const ALL: [Self; 4] = [
        Self::Photon,
        Self::Path,
        Self::RadiosityTrace,
        Self::Mitsuba,
    ];

    fn name(self) -> &'static str {
        match self {
            Self::Photon => "photon",
            Self::Path => "path",
            Self::RadiosityTrace => "radiosity-trace",
            Self::Mitsuba => "Mitsuba 3",
        }
    }
}

/// One render of `r` at `spp`: the image and its seconds (Mitsuba's from its own timer).
fn render(
    r: Renderer,
    scene: &Scene,
    geometry: &dyn Intersect,
    spp: u32,
    seed: u64,
    mitsuba: &mut mitsuba::Mitsuba,
) -> (Image, f64) {
    let s = Instant::now();
    let image = match r {
        Renderer::Photon => photon(spp, seed).render(scene, geometry).render.image(),
        Renderer::Path => {
            let mut p = PathTracer::default();
            p.base.base.samples_per_pixel = spp;
            p.base.base.fresnel = true;
            p.base.base.seed = seed;
            p.render(scene, geometry).image()
        }
        Renderer::RadiosityTrace => {
            let mut c = RadiosityTrace::default();
            c.tracer.base.samples_per_pixel = spp;
            c.tracer.base.fresnel = true;
            c.tracer.base.seed = seed;
            c.render(scene).expect("radiosity solves").render.image()
        }
        Renderer::Mitsuba => return mitsuba.render(spp, seed),
    };
    (image, s.elapsed().as_secs_f64())
}

fn caustic() {
    let scene = caustic_scene();
    let geometry = strahl::geometry_of(&scene);
    let Some(reference) = reference(&scene, &geometry) else {
        return;
    };
    let Some(mut mitsuba) = mitsuba::Mitsuba::start_scene(-1, "caustic", 128) else {
        return;
    };
    let rounds = env_list("PHOTON_BENCH_ROUNDS", &[3])[0].max(1);
    let ref_region = mean(&reference.image, &reference.outside);
    let mut md = format!(
        "## The caustic scene\n\n{}. The box without blocks, a glass sphere on the floor, \
         128×128, against the 131 072-spp Mitsuba reference (its own MSE {:.2e} whole, \
         {:.2e} caustic, subtracted); whole image without the light's pixels, caustic region \
         182 pixels; {} rayon threads; {}, max_depth −1; {rounds} interleaved rounds, median \
         seconds, MSE averaged over the rounds; R = MSE·t / Mitsuba's at the same spp, R₂₅₆ \
         / Mitsuba's at 256 spp; region mean / reference's\n\n\
         | spp | renderer | seconds | MSE whole | MAE / mean whole | R whole | R₂₅₆ whole | MSE caustic | R caustic | R₂₅₆ caustic | region mean |\n\
         | ---: | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n",
        machine::describe(),
        reference.noise.0,
        reference.noise.1,
        rayon::current_num_threads(),
        mitsuba.banner,
    );
    let mut csv = String::from(
        "spp,renderer,seconds,mse_whole,mae_whole,mse_caustic,r_whole,r_caustic,r256_whole,r256_caustic,region_mean\n",
    );
    let mut rows = Vec::new();
    for spp in env_list("PHOTON_BENCH_SPP", &[16, 64, 256, 1024]) {
        let n = Renderer::ALL.len();
        let mut secs = vec![Vec::new(); n];
        let (mut whole, mut caustic, mut region) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut mae = vec![0.0; n];
        for round in 0..rounds {
            for (i, r) in Renderer::ALL.into_iter().enumerate() {
                let (image, t) = render(r, &scene, &geometry, spp, u64::from(round), &mut mitsuba);
                secs[i].push(t);
                let k = f64::from(rounds);
                whole[i] += mse(&image, &reference.image, &reference.light) / k;
                mae[i] += Comparison::new(&image, &reference.image)
                    .and_then(|c| c.excluding(&reference.light))
                    .expect("same size")
                    .mae_relative_to_mean()
                    / k;
                caustic[i] += mse(&image, &reference.image, &reference.outside) / k;
                region[i] += mean(&image, &reference.outside) / ref_region / k;
            }
        }
        let t: Vec<f64> = secs.into_iter().map(median).collect();
        for i in 0..n {
            whole[i] = (whole[i] - reference.noise.0).max(0.0);
            caustic[i] = (caustic[i] - reference.noise.1).max(0.0);
        }
        rows.push((spp, t, whole, caustic, region, mae));
        eprintln!("caustic section: {spp} spp done");
    }
    // Mitsuba at 256 spp, the goals' yardstick (the 256 row, or the nearest).
    let yard = rows
        .iter()
        .min_by_key(|r| r.0.abs_diff(256))
        .map(|r| (r.1[3] * r.2[3], r.1[3] * r.3[3]))
        .expect("a row");
    for (spp, t, whole, caustic, region, mae) in &rows {
        let mine = (t[3] * whole[3], t[3] * caustic[3]);
        for (i, r) in Renderer::ALL.into_iter().enumerate() {
            let (w, c) = (whole[i] * t[i], caustic[i] * t[i]);
            let (rw, rc, yw, yc) = (w / mine.0, c / mine.1, w / yard.0, c / yard.1);
            writeln!(
                md,
                "| {spp} | {} | {:.3} | {:.3e} | {:.2} % | {rw:.2} | {yw:.2} | {:.3e} | {rc:.2} | {yc:.2} | {:.4} |",
                r.name(),
                t[i],
                whole[i],
                100.0 * mae[i],
                caustic[i],
                region[i]
            )
            .expect("a String");
            writeln!(
                csv,
                "{spp},{},{:.6},{:.6e},{:.6e},{:.6e},{rw:.4},{rc:.4},{yw:.4},{yc:.4},{:.6}",
                r.name(),
                t[i],
                whole[i],
                mae[i],
                caustic[i],
                region[i]
            )
            .expect("a String");
        }
    }
    println!("{md}");
    write_csv("photon_caustic.csv", &csv);
}

fn main() {
    let on = measure::sections();
    if on("caustic") {
        caustic();
    }
    if on("rate") {
        sections::rate();
    }
    if on("breakdown") {
        sections::breakdown();
    }
    if on("settings") {
        sections::settings();
    }
}
