//! The BVH benchmark: build times, closest-hit and shadow-ray throughput for coherent and
//! incoherent rays on 1 and 2 threads, the same rays through raw obvhs (so the wrapper's overhead
//! is a ratio) and through Embree 3 (with `--features embree`), brute force against a BVH
//! across primitive counts (the crossover behind `BRUTE_FORCE_MAX_PRIMITIVES`), and the Light
//! Buffer against the BVH for shadow rays.
//!
//! ```text
//! cargo bench --bench bvh [--features embree] -- [--quick] [build] [trace] [crossover] [lightbuffer] [render]
//! ```
//!
//! Every case runs its competitors interleaved, round after round, and reports medians, so
//! ratios come from one run on the same (noisy) machine. A Markdown table goes to stdout and a
//! CSV to `target/bench/bvh.csv`.

mod obvhs_raw;
mod render;
mod scenes;

#[cfg(feature = "embree")]
mod embree_peer;

use std::fmt::Write as _;
use std::time::Instant;

use rayon::prelude::*;
use strahl::bvh::{Bvh, Isa, Layout, LightBuffer, Quality};
use strahl::geometry::{Intersect, PrimitiveList, Ray, TraversalStats};
use strahl::glam::Vec3;

pub(crate) struct Report {
    csv: String,
}

impl Report {
    pub(crate) fn row(
        &mut self,
        section: &str,
        case: &str,
        what: &str,
        value: f64,
        unit: &str,
        note: &str,
    ) {
        println!("| {section} | {case} | {what} | {value:.3} {unit} | {note} |");
        writeln!(self.csv, "{section},{case},{what},{value},{unit},{note}").unwrap();
    }
}

pub(crate) fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

type Query<'a> = Box<dyn Fn(&Ray) -> bool + Sync + 'a>;

/// Mrays/s of each query over `rays`, medians of `rounds` interleaved passes.
fn throughput(
    rays: &[Ray],
    queries: &[(&str, Query<'_>)],
    threads: usize,
    rounds: usize,
) -> Vec<f64> {
    // `BVH_BENCH_ONLY=label` runs only the queries whose label contains it (and the first,
    // for the agreement check): for `perf record` of one traversal.
    let only = std::env::var("BVH_BENCH_ONLY").ok();
    let skip =
        |k: usize, name: &str| k > 0 && only.as_ref().is_some_and(|o| !name.contains(o.as_str()));
    let pool = pool(threads);
    let mut times = vec![Vec::new(); queries.len()];
    let mut counts = vec![0usize; queries.len()];
    for _ in 0..rounds {
        for (k, (name, q)) in queries.iter().enumerate() {
            if skip(k, name) {
                times[k].push(f64::INFINITY);
                counts[k] = counts[0];
                continue;
            }
            let start = Instant::now();
            let hits: usize = pool.install(|| {
                rays.par_chunks(1024)
                    .map(|c| c.iter().filter(|r| q(r)).count())
                    .sum()
            });
            times[k].push(start.elapsed().as_secs_f64());
            counts[k] = hits;
        }
    }
    // The competitors must agree about what they hit (up to the few edge rays that a
    // non-watertight test loses): a guard against measuring a broken configuration.
    for (k, (name, _)) in queries.iter().enumerate() {
        let (a, b) = (counts[0] as f64, counts[k] as f64);
        assert!(
            (a - b).abs() <= 1e-3 * a.max(1.0) + 2.0,
            "{name} hit {b} rays, {} hit {a}",
            queries[0].0
        );
    }
    times
        .into_iter()
        .map(|t| rays.len() as f64 / median(t) / 1e6)
        .collect()
}

fn build_section(report: &mut Report, quick: bool) {
    let meshes = if quick {
        vec![("sphere-100k", 224)]
    } else {
        vec![("sphere-100k", 224), ("sphere-1m", 708)]
    };
    let mesh = std::env::var("BVH_BENCH_MESH").ok();
    for (name, n) in meshes {
        if mesh.as_ref().is_some_and(|m| !name.contains(m.as_str())) {
            continue;
        }
        let tris = scenes::sphere(n);
        let prims = scenes::primitives(&tris);
        let case = format!("{name} ({} tris)", tris.len());
        for threads in [1, 2] {
            let pool = pool(threads);
            let mut rows: Vec<(String, Vec<f64>)> = Vec::new();
            let mut time = |label: String, f: &(dyn Fn() + Sync)| {
                let start = Instant::now();
                pool.install(f);
                let t = start.elapsed().as_secs_f64() * 1e3;
                match rows.iter_mut().find(|(l, _)| *l == label) {
                    Some((_, v)) => v.push(t),
                    None => rows.push((label, vec![t])),
                }
            };
            for _ in 0..3 {
                for q in [
                    Quality::Fastest,
                    Quality::VeryFast,
                    Quality::Fast,
                    Quality::Medium,
                ] {
                    time(format!("strahl Bvh {q:?}"), &|| {
                        drop(Bvh::with_quality(&prims, q))
                    });
                }
                time(
                    "strahl Bvh Fast binary (obvhs's build alone)".into(),
                    &|| drop(Bvh::with_layout(&prims, Quality::Fast, Layout::Binary)),
                );
                time("strahl Bvh Fast compressed (old)".into(), &|| {
                    drop(Bvh::with_layout(&prims, Quality::Fast, Layout::Compressed))
                });
                time("obvhs Bvh2 fast (raw)".into(), &|| {
                    drop(obvhs_raw::build_bvh2(
                        &tris,
                        obvhs::BvhBuildParams::fast_build(),
                    ))
                });
                time("obvhs CwBvh very_fast".into(), &|| {
                    drop(obvhs_raw::build_cwbvh(
                        &tris,
                        obvhs::BvhBuildParams::very_fast_build(),
                    ))
                });
                time("obvhs CwBvh medium".into(), &|| {
                    drop(obvhs_raw::build_cwbvh(
                        &tris,
                        obvhs::BvhBuildParams::medium_build(),
                    ))
                });
                #[cfg(feature = "embree")]
                time("Embree 3 medium".into(), &|| {
                    // The peer leaks its device and scene (they borrow each other); a few
                    // builds' worth of memory for the run.
                    let _peer = embree_peer::Peer::new(&tris);
                });
            }
            for (label, t) in rows {
                report.row(
                    "build",
                    &case,
                    &format!("{label}, {threads} thread(s)"),
                    median(t),
                    "ms",
                    "median of 3",
                );
            }
        }
    }
}

/// The label of the default tree in the trace tables.
const FAST: &str = "strahl Bvh Fast";

fn trace_section(report: &mut Report, quick: bool) {
    let res = if quick { 256 } else { 512 };
    let mut meshes = vec![(
        "cornell-box",
        scenes::cornell_box(),
        Vec3::new(278.0, 273.0, -800.0),
        Vec3::new(278.0, 273.0, 0.0),
        Vec3::new(278.0, 540.0, 280.0),
    )];
    let sphere_case = |n| {
        (
            Vec3::new(0.3, 0.4, -3.0),
            Vec3::ZERO,
            Vec3::new(2.0, 3.0, -2.0),
            scenes::sphere(n),
        )
    };
    for (name, n) in if quick {
        vec![("sphere-100k", 224)]
    } else {
        vec![("sphere-100k", 224), ("sphere-1m", 708)]
    } {
        let (eye, target, light, tris) = sphere_case(n);
        meshes.push((name, tris, eye, target, light));
    }
    // `BVH_BENCH_MESH=name` traces only the meshes whose name contains it.
    let mesh = std::env::var("BVH_BENCH_MESH").ok();
    for (name, tris, eye, target, light) in meshes {
        if mesh.as_ref().is_some_and(|m| !name.contains(m.as_str())) {
            continue;
        }
        let prims = scenes::primitives(&tris);
        let list = PrimitiveList::new(prims.clone());
        let fast = Bvh::with_quality(&prims, Quality::Fast);
        let scalar = fast.clone().with_isa(Isa::Scalar);
        let medium = Bvh::with_quality(&prims, Quality::Medium);
        let compressed = Bvh::with_layout(&prims, Quality::Fast, Layout::Compressed);
        let binary = Bvh::with_layout(&prims, Quality::Fast, Layout::Binary);
        let raw = obvhs_raw::Raw::new(&tris, obvhs::BvhBuildParams::medium_build());
        #[cfg(feature = "embree")]
        let peer = embree_peer::Peer::new(&tris);
        let primary = scenes::camera_rays(eye, target, res);
        let incoherent = scenes::incoherent_rays(&list, &fast, &primary, 9);
        let shadow = scenes::shadow_rays(&list, &fast, &primary, light);
        let case = format!("{name} ({} tris)", tris.len());
        for (kind, rays, coherent) in [
            ("primary", &primary, true),
            ("incoherent", &incoherent, false),
            ("shadow", &shadow, true),
        ] {
            // `BVH_BENCH_KIND=primary|incoherent|shadow` traces only that kind of ray.
            if std::env::var("BVH_BENCH_KIND").is_ok_and(|k| k != kind) {
                continue;
            }
            let occl = kind == "shadow";
            let mut queries: Vec<(&str, Query<'_>)> = Vec::new();
            // The default tree (wide layout, the CPU's best kernels) first, then the same tree
            // with the scalar kernels, the other layouts, and the raw obvhs traversal.
            let strahl: [(&str, &Bvh); 5] = [
                (FAST, &fast),
                ("strahl Bvh Fast, scalar kernels", &scalar),
                ("strahl Bvh Medium", &medium),
                ("strahl Bvh Fast compressed (old)", &compressed),
                ("strahl Bvh Fast binary", &binary),
            ];
            for (label, bvh) in strahl {
                if occl {
                    queries.push((label, Box::new(move |r| bvh.occluded(r))));
                } else {
                    queries.push((label, Box::new(move |r| bvh.intersect(r).is_some())));
                }
            }
            if occl {
                queries.push(("obvhs CwBvh (raw)", Box::new(|r| raw.cw_occluded(r))));
            } else {
                queries.push(("obvhs CwBvh (raw)", Box::new(|r| raw.cw_closest(r))));
            }
            #[cfg(feature = "embree")]
            {
                let p = &peer;
                if occl {
                    queries.push(("Embree 3", Box::new(move |r| p.occluded(r, coherent))));
                } else {
                    queries.push(("Embree 3", Box::new(move |r| p.closest(r, coherent))));
                }
            }
            let _ = coherent;
            // The per-stage breakdown: node visits and primitive tests per ray.
            for (label, bvh) in [
                (FAST, &fast),
                ("strahl Bvh Fast compressed (old)", &compressed),
            ] {
                let mut stats = TraversalStats::default();
                for r in rays.iter() {
                    if occl {
                        bvh.occluded_counted(r, &mut stats);
                    } else {
                        bvh.intersect_counted(r, &mut stats);
                    }
                }
                let n = rays.len() as f64;
                report.row(
                    "trace",
                    &case,
                    &format!("{kind}, {label}, node visits per ray"),
                    stats.node_visits as f64 / n,
                    "",
                    &format!(
                        "{:.2} primitive tests per ray, {} nodes",
                        stats.primitive_tests as f64 / n,
                        bvh.node_count()
                    ),
                );
            }
            for threads in [1, 2] {
                let rates = throughput(rays, &queries, threads, if quick { 3 } else { 5 });
                let base = rates[queries
                    .iter()
                    .position(|(n, _)| *n == "obvhs CwBvh (raw)")
                    .unwrap()];
                let embree = queries
                    .iter()
                    .position(|(n, _)| *n == "Embree 3")
                    .map(|k| rates[k]);
                for ((label, _), rate) in queries.iter().zip(&rates) {
                    let mut note = format!("{:.2}× raw CwBvh", rate / base);
                    if let Some(e) = embree {
                        note += &format!(", {:.2}× Embree", rate / e);
                    }
                    report.row(
                        "trace",
                        &case,
                        &format!("{kind}, {label}, {threads} thread(s)"),
                        *rate,
                        "Mrays/s",
                        &note,
                    );
                }
            }
        }
    }
}

fn crossover_section(report: &mut Report, quick: bool) {
    let res = if quick { 128 } else { 256 };
    for n in [1usize, 2, 4, 8, 12, 16, 24, 32, 48, 64, 128, 256] {
        // Soups in [-1, 1]³ of triangles sized so the scene stays about equally covered.
        let size = 2.0 / (n as f32).sqrt();
        let mut rates = Vec::new();
        for seed in 0..4 {
            let prims = scenes::primitives(&scenes::soup(n, size, seed));
            let list = PrimitiveList::new(prims.clone());
            let bvh = Bvh::new(&prims);
            let rays = scenes::camera_rays(Vec3::new(0.2, 0.1, -4.0), Vec3::ZERO, res);
            let queries: Vec<(&str, Query<'_>)> = vec![
                ("brute force", Box::new(|r| list.intersect(r).is_some())),
                ("strahl Bvh", Box::new(|r| bvh.intersect(r).is_some())),
            ];
            rates.push(throughput(&rays, &queries, 1, 5));
        }
        let brute = median(rates.iter().map(|r| r[0]).collect());
        let bvh = median(rates.iter().map(|r| r[1]).collect());
        report.row(
            "crossover",
            &format!("soup of {n}"),
            "brute force",
            brute,
            "Mrays/s",
            "1 thread, median of 4 scenes × 5 rounds",
        );
        report.row(
            "crossover",
            &format!("soup of {n}"),
            "strahl Bvh",
            bvh,
            "Mrays/s",
            &format!("{:.2}× brute force", bvh / brute),
        );
    }
}

fn light_buffer_section(report: &mut Report, quick: bool) {
    let res = if quick { 256 } else { 512 };
    let mut cases = vec![(
        "cornell-box".to_string(),
        scenes::cornell_box(),
        Vec3::new(278.0, 273.0, -800.0),
        Vec3::new(278.0, 273.0, 0.0),
        Vec3::new(278.0, 540.0, 280.0),
    )];
    let n = if quick { 224 } else { 708 };
    let tris = scenes::sphere(n);
    cases.push((
        format!("sphere ({} tris)", tris.len()),
        tris,
        Vec3::new(0.3, 0.4, -3.0),
        Vec3::ZERO,
        Vec3::new(2.0, 3.0, -2.0),
    ));
    for (name, tris, eye, target, light) in cases {
        let prims = scenes::primitives(&tris);
        let list = PrimitiveList::new(prims.clone());
        let bvh = Bvh::new(&prims);
        let primary = scenes::camera_rays(eye, target, res);
        let shadow = scenes::shadow_rays(&list, &bvh, &primary, light);
        for resolution in [8, 32, 128] {
            let start = Instant::now();
            let lb = LightBuffer::new(prims.clone(), &[light], resolution);
            let build = start.elapsed().as_secs_f64() * 1e3;
            let mut queries: Vec<(&str, Query<'_>)> = vec![
                ("strahl Bvh", Box::new(|r| bvh.occluded(r))),
                ("Light Buffer", Box::new(|r| lb.occluded(0, r))),
            ];
            if tris.len() < 100 {
                queries.push(("brute force", Box::new(|r| list.occluded(r))));
            }
            let rates = throughput(&shadow, &queries, 1, if quick { 3 } else { 5 });
            let case = format!("{name}, {resolution}² cells per face");
            report.row(
                "light buffer",
                &case,
                "Light Buffer build",
                build,
                "ms",
                &format!("{} references", lb.references()),
            );
            for ((label, _), rate) in queries.iter().zip(&rates) {
                report.row(
                    "light buffer",
                    &case,
                    &format!("shadow rays, {label}, 1 thread"),
                    *rate,
                    "Mrays/s",
                    &format!("{:.2}× the BVH", rate / rates[0]),
                );
            }
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    let quick = args.iter().any(|a| a == "--quick");
    let wanted: Vec<&str> = args
        .iter()
        .map(String::as_str)
        .filter(|a| !a.starts_with("--"))
        .collect();
    let run = |s: &str| wanted.is_empty() || wanted.contains(&s);
    println!("| section | case | what | value | note |\n| --- | --- | --- | --- | --- |");
    let mut report = Report {
        csv: "section,case,what,value,unit,note\n".into(),
    };
    if run("build") {
        build_section(&mut report, quick);
    }
    if run("trace") {
        trace_section(&mut report, quick);
    }
    if run("crossover") {
        crossover_section(&mut report, quick);
    }
    if run("lightbuffer") {
        light_buffer_section(&mut report, quick);
    }
    if run("render") {
        render::render_section(&mut report, quick);
    }
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/target/bench");
    std::fs::create_dir_all(dir).unwrap();
    std::fs::write(format!("{dir}/bvh.csv"), report.csv).unwrap();
    eprintln!("wrote {dir}/bvh.csv");
}
