//! Hierarchical radiosity against closed forms: the furnace, Howell's two squares, energy
//! balance, and determinism.

mod common;

use common::*;
use glam::Vec3;
use strahl_geometry::PrimitiveList;
use strahl_radiosity::{Hierarchical, PatchMesh, Radiosity, Settings, Solved, Solver};
use strahl_scene::Material;

fn run(scene: &strahl_scene::Scene, h: Hierarchical) -> Solved {
    let r = Radiosity {
        hierarchical: Some(h),
        settings: Settings {
            solver: Solver::GaussSeidel,
            tolerance: 1e-7,
            max_iterations: 1000,
        },
        ..Radiosity::default()
    };
    let mesh = r.mesh(scene).expect("meshes");
    let geometry = PrimitiveList::new(mesh.primitives());
    r.solve(mesh, &geometry).expect("solves")
}

/// The furnace: the closed unit cube, every wall ρ = 0.5 and emitting E = 1, has B = 2
/// everywhere. Each leaf's links cover the rest of the cube once, at whatever levels, so its
/// form factors sum to 1 up to the contour integral's quadrature (< 10⁻⁶ at 8 × 8 points for
/// these squares, `analytic`'s table) and the solve's residual (10⁻⁷): every element within
/// 10⁻⁴ of 2 — the bound is the issue's, the expected error some 100 times smaller.
#[test]
fn furnace() {
    let le = Vec3::splat(1.0 / std::f32::consts::PI);
    let scene = cube(
        builder().material(
            "furnace",
            Material::diffuse(Vec3::splat(0.5)).with_emission(le),
        ),
        "furnace",
    );
    let s = run(
        &scene,
        Hierarchical {
            points: 8,
            ..Hierarchical::default()
        },
    );
    let stats = s.hierarchy.as_ref().expect("hierarchical");
    assert!(stats.levels > 3 && stats.leaves > 100, "refined: {stats:?}");
    let worst = s
        .solution
        .radiosity
        .iter()
        .map(|b| (*b - Vec3::splat(2.0)).abs().max_element())
        .fold(0.0_f32, f32::max);
    eprintln!(
        "furnace: {} leaves, {} links, {} levels, worst |B − 2| = {worst:.2e}",
        stats.leaves, stats.links, stats.levels
    );
    assert!(worst <= 1e-4, "{worst}");
    furnace_vertices(&s, "6 emitters, each whole");
    // Cut into a grid first, the cube has more than 16 emitting polygons: the vertices' direct
    // light then comes from their leaves' links.
    let s = run(
        &scene,
        Hierarchical {
            points: 8,
            base: 150,
            ..Hierarchical::default()
        },
    );
    let roots = s.hierarchy.as_ref().expect("hierarchical").roots;
    assert!(roots > 16, "{roots} roots");
    furnace_vertices(&s, "emitters by the links");
}

/// The final gather in the furnace: at every vertex the point factors to all sources add up to
/// 1 (the contour sum in f32, its error about 10⁻⁶), the direct light's rays are all open, so
/// `H_indirect = Σ F (B − E) = 1` and `B = E + ρ (1 + 1) = 2`, within the 10⁻⁴.
fn furnace_vertices(s: &Solved, what: &str) {
    let g = s.vertices.as_ref().expect("gathered");
    assert_eq!(g.radiosity.len(), s.mesh.positions.len());
    let worst = |v: &[Vec3], want: f32| {
        v.iter()
            .map(|b| (*b - Vec3::splat(want)).abs().max_element())
            .fold(0.0_f32, f32::max)
    };
    let (b, h) = (worst(&g.radiosity, 2.0), worst(&g.indirect, 1.0));
    eprintln!(
        "furnace vertices ({what}): {} of them, worst |B − 2| = {b:.2e}, |H_ind − 1| = {h:.2e}",
        g.radiosity.len()
    );
    assert!(b <= 1e-4 && h <= 1e-4, "{what}: {b}, {h}");
}

/// The final gather's direct light against the closed form: the floor square lit by the unit
/// square one unit above it (E = 1, nothing else reflects) has at each vertex `B = ½ F(x)`,
/// `F` the factor from a point to the parallel square, by superposition of four corner
/// rectangles ([`differential_to_parallel_rectangle`]). The gather evaluates a vertex a
/// thousandth of the way to its leaf's centre, at most `δ = 10⁻³ · √½` from it, so each
/// vertex is allowed `√2 ·` the largest change of `F` over `δ` along the axes, plus 10⁻⁵ for
/// the f32 contour sum.
#[test]
fn final_gather_against_point_factors() {
    use strahl_radiosity::closed_form::differential_to_parallel_rectangle as corner;
    let v = |x: f32, y: f32, z: f32| Vec3::new(x, y, z);
    let floor = quad(v(0., 0., 0.), v(1., 0., 0.), v(1., 1., 0.), v(0., 1., 0.));
    let top = quad(v(0., 0., 1.), v(0., 1., 1.), v(1., 1., 1.), v(1., 0., 1.));
    let scene = lit(floor, top);
    // A tight tolerance, so that the floor is refined and has vertices inside it.
    let h = Hierarchical {
        tolerance: 0.002,
        ..Hierarchical::default()
    };
    let s = run(&scene, h);
    let g = s.vertices.as_ref().expect("gathered");
    let f = |x: f64, y: f64| {
        let (x, y) = (x.clamp(0.0, 1.0), y.clamp(0.0, 1.0));
        corner(x, y, 1.0)
            + corner(1.0 - x, y, 1.0)
            + corner(x, 1.0 - y, 1.0)
            + corner(1.0 - x, 1.0 - y, 1.0)
    };
    let delta = 1e-3 * 0.5_f64.sqrt();
    let (mut worst, mut count) = (0.0_f64, 0);
    for (k, p) in s.mesh.positions.iter().enumerate() {
        if p.z != 0.0 {
            continue;
        }
        let (x, y) = (f64::from(p.x), f64::from(p.y));
        let want = f(x, y);
        let slope = [(delta, 0.0), (-delta, 0.0), (0.0, delta), (0.0, -delta)]
            .iter()
            .map(|(dx, dy)| (f(x + dx, y + dy) - want).abs())
            .fold(0.0_f64, f64::max);
        let got = 2.0 * f64::from(g.radiosity[k].x);
        let error = (got - want).abs();
        assert!(
            error <= 2.0_f64.sqrt() * slope + 1e-5,
            "vertex {p}: {got} against {want}"
        );
        worst = worst.max(error / want);
        count += 1;
    }
    assert!(count > 9, "{count} floor vertices");
    eprintln!("final gather: {count} floor vertices, worst relative error {worst:.1e}");
}

/// `a` (ρ = 0.5) lit by `b` (E = 1, ρ = 0), nothing else in the scene.
fn lit(a: strahl_scene::Mesh, b: strahl_scene::Mesh) -> strahl_scene::Scene {
    builder()
        .material("half", Material::diffuse(Vec3::splat(0.5)))
        .material(
            "lamp",
            Material::emissive(Vec3::splat(1.0 / std::f32::consts::PI)),
        )
        .object(strahl_scene::ObjectDesc::mesh("a", a, "half"))
        .object(strahl_scene::ObjectDesc::mesh("b", b, "lamp"))
        .build()
        .expect("valid")
}

/// `a` lit by `b` ([`lit`]): the area-weighted mean of `a`'s radiosity is ½ F_ab.
fn lit_mean(a: strahl_scene::Mesh, b: strahl_scene::Mesh) -> f64 {
    let scene = lit(a, b);
    let s = run(
        &scene,
        Hierarchical {
            points: 8,
            ..Hierarchical::default()
        },
    );
    let (mut sum, mut area) = (0.0_f64, 0.0_f64);
    for (p, b) in s.mesh.patches.iter().zip(&s.solution.radiosity) {
        if p.object == 0 {
            sum += f64::from(p.area * b.x);
            area += f64::from(p.area);
        }
    }
    sum / area
}

/// A unit square as two triangles that do not form a quad (the second starts elsewhere).
fn triangles(a: Vec3, b: Vec3, c: Vec3, d: Vec3) -> strahl_scene::Mesh {
    strahl_scene::Mesh::new(vec![a, b, c, d], vec![[0, 1, 2], [2, 3, 0]])
}

#[test]
fn howell_squares() {
    let v = |x: f32, y: f32, z: f32| Vec3::new(x, y, z);
    let parallel = strahl_radiosity::closed_form::parallel_rectangles(1.0, 1.0, 1.0);
    let perpendicular =
        strahl_radiosity::closed_form::perpendicular_rectangles_common_edge(1.0, 1.0, 1.0);
    let floor = [v(0., 0., 0.), v(1., 0., 0.), v(1., 1., 0.), v(0., 1., 0.)];
    let top = quad(v(0., 0., 1.), v(0., 1., 1.), v(1., 1., 1.), v(1., 0., 1.));
    let wall = quad(v(0., 0., 0.), v(0., 0., 1.), v(1., 0., 1.), v(1., 0., 0.));
    for (name, receiver, source, want) in [
        (
            "parallel, quad",
            quad(floor[0], floor[1], floor[2], floor[3]),
            top.clone(),
            parallel,
        ),
        (
            "parallel, triangles",
            triangles(floor[0], floor[1], floor[2], floor[3]),
            top,
            parallel,
        ),
        (
            "perpendicular, quad",
            quad(floor[0], floor[1], floor[2], floor[3]),
            wall.clone(),
            perpendicular,
        ),
        (
            "perpendicular, triangles",
            triangles(floor[0], floor[1], floor[2], floor[3]),
            wall,
            perpendicular,
        ),
    ] {
        let got = 2.0 * lit_mean(receiver, source);
        let error = (got - want).abs() / want;
        eprintln!("{name}: {got:.6} against {want:.6} (relative {error:.1e})");
        // The analytic rule's error at 8 × 8 points is below 10⁻⁴ even for the shared edge;
        // the solve stops at a residual of 10⁻⁷.
        assert!(error <= 1e-4, "{name}: {error}");
    }
}

/// A closed box (the unit cube, ρ = 0.5 everywhere, only its top emitting): the power that
/// arrives at the surfaces, `Σ A H`, equals the power that leaves them, `Σ A B` (nothing
/// escapes), and what is emitted equals what is absorbed, `Σ A (1 − ρ) H`, with
/// `H = (B − E)/ρ` at each leaf. A link carries `A_r F_rs B̄_s` with the source's *mean*
/// radiosity, which conserves power only where `B` is uniform over the source; the source
/// tolerance bounds each link's error, so with it at 10⁻⁴ of `Ē` (and 8 × 8 quadrature points,
/// residual 10⁻⁷) the balance holds within 10⁻⁴ of the emitted power. (With
/// `Hierarchical::default()` it is 1.4·10⁻⁴, escaped 1.4·10⁻⁴ of the emitted power: measured,
/// not asserted.)
#[test]
fn energy_balance() {
    let lamp = Material::diffuse(Vec3::splat(0.5)).with_emission(Vec3::splat(3.0));
    let box_ = cube(builder().material("lamp", lamp), "grey");
    let mut b = box_.to_builder().retain_objects(|_| false);
    for o in box_.objects() {
        let strahl_scene::Shape::Mesh(m) = &o.shape else {
            unreachable!("the cube is meshes")
        };
        let material = if o.name == "top" { "lamp" } else { "grey" };
        b = b.object(strahl_scene::ObjectDesc::mesh(
            o.name.clone(),
            m.clone(),
            material,
        ));
    }
    let scene = b.build().expect("valid");
    let s = run(
        &scene,
        Hierarchical {
            points: 8,
            tolerance: 0.3,
            source_tolerance: 1e-4,
            ..Hierarchical::default()
        },
    );
    let (mut emitted, mut absorbed, mut arrived, mut left) = (0.0_f64, 0.0, 0.0, 0.0);
    for (k, p) in s.mesh.patches.iter().enumerate() {
        let (b, e, rho) = (
            s.solution.radiosity[k],
            s.mesh.emission[k],
            s.mesh.reflectance[k],
        );
        let h = (b - e) / rho;
        let a = f64::from(p.area);
        let l1 = |x: Vec3| f64::from(x.element_sum());
        emitted += a * l1(e);
        absorbed += a * l1((Vec3::ONE - rho) * h);
        arrived += a * l1(h);
        left += a * l1(b);
    }
    let escaped = left - arrived;
    let imbalance = (emitted - absorbed).abs() / emitted;
    eprintln!(
        "emitted {emitted:.6e}, absorbed {absorbed:.6e}, escaped {escaped:.2e}, imbalance {imbalance:.2e}, {} leaves",
        s.hierarchy.as_ref().expect("hierarchical").leaves
    );
    assert!(imbalance <= 1e-4, "{imbalance}");
    assert!(escaped.abs() / emitted <= 1e-4, "{escaped}");
}

/// The solve is the same at any thread count: each tree is refined from the last pass's state
/// alone and each link's rays are seeded by its elements.
#[test]
fn deterministic_across_threads() {
    let scene = strahl_scene::presets::cornell_box();
    let h = Hierarchical {
        tolerance: 0.3,
        min_area: 1.0 / 4096.0,
        ..Hierarchical::default()
    };
    let pool = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .expect("pool")
    };
    let one = pool(1).install(|| run(&scene, h));
    let two = pool(2).install(|| run(&scene, h));
    let four = pool(4).install(|| run(&scene, h));
    assert_eq!(one.solution.radiosity, two.solution.radiosity);
    assert_eq!(one.solution.radiosity, four.solution.radiosity);
    assert_eq!(one.mesh, two.mesh);
    assert_eq!(one.vertices, two.vertices);
    assert_eq!(one.vertices, four.vertices);
    assert_eq!(
        one.hierarchy,
        four.hierarchy.map(|mut s| {
            // Only the times differ.
            for (p, q) in s
                .passes
                .iter_mut()
                .zip(&one.hierarchy.as_ref().expect("stats").passes)
            {
                p.refine_seconds = q.refine_seconds;
                p.solve_seconds = q.solve_seconds;
            }
            let o = one.hierarchy.as_ref().expect("stats");
            (s.display_seconds, s.gather_seconds) = (o.display_seconds, o.gather_seconds);
            s
        })
    );
}

/// No cracks: on the Cornell box's walls (one quad each, refined to several levels), every
/// edge of a display patch is either shared with a neighbour (in the opposite direction, the
/// T-vertices triangulated in) or lies on the wall's outline.
#[test]
fn display_mesh_has_no_cracks() {
    let scene = strahl_scene::presets::cornell_box();
    let s = run(
        &scene,
        Hierarchical {
            tolerance: 0.2,
            min_area: 1.0 / 16384.0,
            ..Hierarchical::default()
        },
    );
    let mesh = &s.mesh;
    let faces = PatchMesh::faces(&scene, f32::INFINITY, true).expect("meshes");
    for wall in ["back_wall", "left_wall", "right_wall"] {
        let object = scene
            .objects()
            .iter()
            .position(|o| o.name == wall)
            .expect("wall") as u32;
        let mut edges = std::collections::HashSet::new();
        let mut levels = 0;
        for p in mesh.patches.iter().filter(|p| p.object == object) {
            let n = if p.quad { 4 } else { 3 };
            for k in 0..n {
                edges.insert((p.corners[k], p.corners[(k + 1) % n]));
            }
            levels += 1;
        }
        assert!(levels > 16, "{wall} is refined");
        // The wall's outline: its one face.
        let face = faces
            .patches
            .iter()
            .position(|p| p.object == object)
            .expect("a face");
        let outline = faces.polygon(face);
        let on_outline = |p: Vec3| {
            (0..outline.len()).any(|k| {
                let (a, b) = (outline[k], outline[(k + 1) % outline.len()]);
                let t = ((p - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
                (a + t * (b - a) - p).length() < 1e-3
            })
        };
        for &(a, b) in &edges {
            if edges.contains(&(b, a)) {
                continue;
            }
            let (pa, pb) = (mesh.positions[a as usize], mesh.positions[b as usize]);
            assert!(
                on_outline(pa) && on_outline(pb) && on_outline(0.5 * (pa + pb)),
                "{wall}: edge {pa} – {pb} is a crack"
            );
        }
    }
}
