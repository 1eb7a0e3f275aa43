//! What the distributed and path benches measure with: medians, the MSE with the light's
//! pixels left out, lists of numbers from the environment, and their CSV files.

use strahl::scene::{Comparison, Image};

pub(crate) fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The MSE of `image` against `reference` with the `masked` pixels left out.
pub(crate) fn mse(image: &Image, reference: &Image, masked: &[bool]) -> f64 {
    Comparison::new(image, reference)
        .and_then(|c| c.excluding(masked))
        .expect("same size")
        .mse()
}

/// Writes `csv` to `target/bench/NAME`.
pub(crate) fn write_csv(name: &str, csv: &str) {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/target/bench");
    std::fs::create_dir_all(dir).expect("create target/bench");
    std::fs::write(format!("{dir}/{name}"), csv).expect("write the CSV");
}

/// The comma-separated numbers of the environment variable `name`, or `default`.
pub(crate) fn env_list(name: &str, default: &[u32]) -> Vec<u32> {
    std::env::var(name).map_or_else(
        |_| default.to_vec(),
        |s| s.split(',').filter_map(|x| x.trim().parse().ok()).collect(),
    )
}

/// The sections named on the command line (`cargo bench --bench NAME -- SECTION…`), as a
/// test: every section when none is named.
pub(crate) fn sections() -> impl Fn(&str) -> bool {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    move |s: &str| args.is_empty() || args.iter().any(|a| a == s)
}
