//! The scaling and contact-line parts of the hierarchy bench.

use std::fmt::Write as _;

use strahl::glam::Vec3;
use strahl::radiosity::Hierarchical;
use strahl::scene::{Image, Scene, presets};

use super::{display, hr, reference, sized, solve, uniform, write};

/// The Cornell box with a tessellated sphere and three more blocks: 29 + 18 + 480 input
/// polygons.
fn busy_box() -> Scene {
    let c = presets::cornell_box();
    let mut b = c.to_builder();
    b = b.object(strahl::scene::ObjectDesc::sphere(
        "sphere",
        Vec3::new(420.0, 90.0, 120.0),
        80.0,
        "white",
    ));
    for (k, (x, z, h)) in [
        (440.0, 380.0, 60.0),
        (60.0, 60.0, 40.0),
        (470.0, 250.0, 30.0),
    ]
    .into_iter()
    .enumerate()
    {
        b = b.object(strahl::scene::ObjectDesc::mesh(
            format!("cube{k}"),
            block(Vec3::new(x, 0.0, z), 50.0, h),
            "white",
        ));
    }
    b.build().expect("valid")
}

/// An axis-aligned block of side `s` and height `h` standing at `base`: five faces (no
/// bottom), each two triangles wound to face outward.
fn block(base: Vec3, s: f32, h: f32) -> strahl::scene::Mesh {
    let v = |x: f32, y: f32, z: f32| base + Vec3::new(x, y, z);
    let p = vec![
        v(0.0, 0.0, 0.0),
        v(s, 0.0, 0.0),
        v(s, 0.0, s),
        v(0.0, 0.0, s),
        v(0.0, h, 0.0),
        v(s, h, 0.0),
        v(s, h, s),
        v(0.0, h, s),
    ];
    let quad = |a: u32, b: u32, c: u32, d: u32| [[a, b, c], [a, c, d]];
    let faces = [
        quad(4, 7, 6, 5), // top, +y
        quad(0, 4, 5, 1), // −z
        quad(1, 5, 6, 2), // +x
        quad(2, 6, 7, 3), // +z
        quad(3, 7, 4, 0), // −x
    ];
    strahl::scene::Mesh::new(p, faces.into_iter().flatten().collect())
}

/// Links and time against elements: hierarchical radiosity at falling `min_area` against the
/// uniform mesh at rising patch counts, on the box and on the busy box.
pub(crate) fn scaling() {
    let mut md = String::from(
        "\n## Scaling: links and time against elements\n\n\
         | scene | meshing | elements (leaves) | links | links / element | seconds |\n|---|---|---|---|---|---|\n",
    );
    let mut csv = String::from("scene,meshing,elements,links,seconds\n");
    for (name, scene) in [("box", presets::cornell_box()), ("busy box", busy_box())] {
        for exp in [10_i32, 11, 12, 13, 14] {
            let h = Hierarchical {
                min_area: 2f32.powi(-exp),
                ..Hierarchical::default()
            };
            let (s, t) = solve(&scene, &hr(h));
            let st = s.hierarchy.expect("hierarchical");
            let setting = format!("hierarchical, min_area 2^-{exp}");
            row(
                &mut md,
                &mut csv,
                name,
                &setting,
                st.leaves,
                st.links as u64,
                t,
            );
        }
        for n in [500_u32, 1000, 2000, 4000] {
            let (s, t) = solve(&scene, &uniform(n));
            let nnz = s.form_factors.as_ref().map_or(0, |f| f.nnz()) as u64;
            row(
                &mut md,
                &mut csv,
                name,
                &format!("uniform {n}"),
                s.mesh.len(),
                nnz,
                t,
            );
        }
    }
    write("hierarchy_scaling.csv", &csv);
    println!("{md}");
}

fn row(
    md: &mut String,
    csv: &mut String,
    scene: &str,
    setting: &str,
    n: usize,
    links: u64,
    t: f64,
) {
    let per = links as f64 / n.max(1) as f64;
    writeln!(
        md,
        "| {scene} | {setting} | {n} | {links} | {per:.0} | {t:.2} |"
    )
    .expect("string");
    writeln!(csv, "{scene},{setting},{n},{links},{t:.4}").expect("string");
    eprintln!("{scene} {setting}: {n} elements, {links} links, {t:.2} s");
}

/// The pixel a world point of the Cornell box projects to (the scene's pinhole camera at
/// (278, 273, −800) looking along +z, 256², image right = world −x).
fn pixel(scene: &Scene, p: Vec3) -> (f32, f32) {
    let cam = scene.camera();
    let tan = (39.307_648_f32.to_radians() / 2.0).tan();
    let depth = p.z + 800.0;
    let u = (278.0 - p.x) / depth / tan;
    let v = (p.y - 273.0) / depth / tan;
    let size = cam.width() as f32;
    ((u + 1.0) / 2.0 * size, (1.0 - v) / 2.0 * size)
}

fn lookup(image: &Image, (x, y): (f32, f32)) -> f32 {
    let v = image.get(x as u32, y as u32);
    (v.x + v.y + v.z) / 3.0
}

/// The floor's radiance in front of the short block's front face, along its normal from the
/// base edge's midpoint: Mitsuba against the uniform mesh and hierarchical radiosity with and
/// without contact lines.
pub(crate) fn leaks() {
    let Some(reference) = reference() else { return };
    let scene = sized(&presets::cornell_box(), 256);
    let (a, b) = (Vec3::new(130.0, 0.0, 65.0), Vec3::new(290.0, 0.0, 114.0));
    let mid = 0.5 * (a + b);
    let out = Vec3::new(-(b - a).z, 0.0, (b - a).x).normalize();
    let out = if out.z < 0.0 { out } else { -out };
    let images: Vec<(String, Image)> = [
        ("uniform 2000".to_string(), uniform(2000)),
        ("uniform 8000".to_string(), uniform(8000)),
        ("hierarchical".to_string(), hr(Hierarchical::default())),
        (
            "hierarchical, no contact lines".to_string(),
            hr(Hierarchical {
                contact_lines: false,
                ..Hierarchical::default()
            }),
        ),
    ]
    .into_iter()
    .map(|(n, r)| {
        let (s, _) = solve(&scene, &r);
        (n, display(&s, &scene))
    })
    .collect();
    let mut md = String::from(
        "\n## The floor in front of the short block (mean of R, G, B radiance at the pixel)\n\n| mm from the base |",
    );
    for (n, _) in &images {
        write!(md, " {n} |").expect("string");
    }
    md.push_str(" Mitsuba |\n|---|");
    md.push_str(&"---|".repeat(images.len() + 1));
    md.push('\n');
    let mut csv = String::from("mm");
    for (n, _) in &images {
        write!(csv, ",{n}").expect("string");
    }
    csv.push_str(",mitsuba\n");
    for d in [2.0_f32, 4.0, 8.0, 12.0, 16.0, 24.0, 32.0, 48.0, 64.0] {
        let px = pixel(&scene, mid + d * out);
        write!(md, "| {d} |").expect("string");
        write!(csv, "{d}").expect("string");
        for (_, im) in &images {
            let v = lookup(im, px);
            write!(md, " {v:.4} |").expect("string");
            write!(csv, ",{v:.5}").expect("string");
        }
        let r = lookup(&reference, px);
        writeln!(md, " {r:.4} |").expect("string");
        writeln!(csv, ",{r:.5}").expect("string");
    }
    write("hierarchy_leaks.csv", &csv);
    println!("{md}");
}
