//! What the radiosity benches share: the parts asked for, the Gouraud display, the error
//! against a reference, medians and CSV output.

use strahl::radiosity::Solved;
use strahl::radiosity::display::render;
use strahl::raster::Pipeline;
use strahl::sampling::{Pattern, PixelPattern};
use strahl::scene::{Comparison, Image, Scene};

/// Whether the command line asks for part `s` (every part when it names none).
pub(crate) fn wanted() -> impl Fn(&str) -> bool {
    let only: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    move |s| only.is_empty() || only.iter().any(|o| o == s)
}

pub(crate) fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The solution shown by the rasterizer's Gouraud shading, 16 grid samples per pixel.
pub(crate) fn display(s: &Solved, scene: &Scene) -> Image {
    let pipeline = Pipeline {
        samples: Some(PixelPattern::new(Pattern::Grid, 16, 0)),
        ..Pipeline::gouraud()
    };
    render(s, scene, &pipeline).expect("renders").image
}

/// MAE / mean against `reference`, the pixels of `mask` excluded.
pub(crate) fn error(image: &Image, reference: &Image, mask: &[bool]) -> f64 {
    Comparison::new(image, reference)
        .and_then(|c| c.excluding(mask))
        .expect("same size")
        .mae_relative_to_mean()
}

/// Writes `text` to `target/bench/name`.
pub(crate) fn write(name: &str, text: &str) {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/target/bench");
    std::fs::create_dir_all(dir).expect("target/bench");
    std::fs::write(format!("{dir}/{name}"), text).expect("write csv");
    eprintln!("wrote {dir}/{name}");
}
