//! The whole method on scenes: the furnace test for every solver, the three solvers against
//! each other on the Cornell box, energy balance, meshing and display.

mod common;

use common::*;
use glam::Vec3;
use strahl_geometry::PrimitiveList;
use strahl_radiosity::display::{render, vertex_radiance, write_ply};
use strahl_radiosity::{
    FormFactorMethod, FormFactors, Meshing, PatchMesh, Radiosity, Settings, Solved, Solver,
    row_sums,
};
use strahl_scene::{Material, presets};

fn run(scene: &strahl_scene::Scene, r: &Radiosity) -> Solved {
    let mesh = r.mesh(scene).expect("meshes");
    let geometry = PrimitiveList::new(mesh.primitives());
    r.solve(mesh, &geometry).expect("solves")
}

fn with_solver(r: Radiosity, solver: Solver, tolerance: f32) -> Radiosity {
    Radiosity {
        settings: Settings {
            solver,
            tolerance,
            max_iterations: 100_000,
        },
        ..r
    }
}

/// The furnace: the closed unit cube with uniform ρ = (0.3, 0.6, 0.9) and uniform emitted
/// radiance L_e (exitance E = π L_e) has B = E / (1 − ρ) on every patch when the rows sum to 1
/// (gathering) and, for shooting, when the columns `cⱼ = Σᵢ AᵢFᵢⱼ/Aⱼ` do (they do when `F` is
/// reciprocal). Analytic form factors come close to both; with `ε` the largest deviation of
/// a row (or column) sum from 1 in the computed matrix, the discrete solution differs from
/// E/(1 − ρ) by at most ε ρ/(1 − ρ)² relatively, and stopping at a residual (or unshot
/// fraction) of 10⁻⁷ adds ≤ 10⁻⁷/(1 − ρ); f32 rounding adds ~10⁻⁶.
#[test]
fn furnace_every_solver() {
    let rho = Vec3::new(0.3, 0.6, 0.9);
    let le = Vec3::new(1.0, 2.0, 0.5);
    let scene = cube(
        builder().material("furnace", Material::diffuse(rho).with_emission(le)),
        "furnace",
    );
    let base = Radiosity {
        meshing: Meshing::MaxEdge(0.34),
        form_factors: FormFactorMethod::Analytic { points: 4 },
        reciprocity: false,
        ..Radiosity::default()
    };
    let mesh = base.mesh(&scene).expect("meshes");
    assert_eq!(mesh.len(), 54);
    let geometry = PrimitiveList::new(mesh.primitives());
    let f = FormFactors::new(&mesh, &geometry, base.form_factors, 0).matrix();
    let rows = row_sums(&f)
        .iter()
        .map(|s| (s - 1.0).abs())
        .fold(0.0_f32, f32::max);
    let mut columns = vec![0.0_f64; mesh.len()];
    for (i, row) in f.row_iter().enumerate() {
        for (&j, &fij) in row.col_indices().iter().zip(row.values()) {
            columns[j] += f64::from(mesh.patches[i].area * fij / mesh.patches[j].area);
        }
    }
    let cols = columns
        .iter()
        .map(|c| (c - 1.0).abs())
        .fold(0.0_f64, f64::max) as f32;
    let want = std::f32::consts::PI * le / (Vec3::ONE - rho);
    let slack = |eps: f32| eps * 0.9 / (0.1 * 0.1) + 1e-7 / 0.1 + 2e-6;
    for solver in [Solver::Jacobi, Solver::GaussSeidel, Solver::Progressive] {
        let solved = run(&scene, &with_solver(base, solver, 1e-7));
        assert!(solved.solution.converged, "{solver:?}");
        let worst = solved
            .solution
            .radiosity
            .iter()
            .map(|b| ((*b - want).abs() / want).max_element())
            .fold(0.0_f32, f32::max);
        let bound = slack(if solver == Solver::Progressive {
            cols
        } else {
            rows
        });
        eprintln!(
            "furnace {solver:?}: {} iterations, worst relative error {worst:.2e} (bound {bound:.2e}; \
             row sums within {rows:.1e}, columns within {cols:.1e})",
            solved.solution.history.len() - 1
        );
        assert!(worst <= bound, "{solver:?}: {worst} > {bound}");
    }
}

/// On the Cornell box (~300 patches, ray-cast rows with reciprocity enforced, so gathering
/// and shooting solve the same system): Jacobi, Gauss–Seidel and progressive refinement, each to a
/// relative residual of 10⁻⁶, agree within the bound their residuals imply: the error of
/// each is ≤ r / (1 − ρ_max) in the area-weighted power norm, so two differ by at most
/// 2·10⁻⁶/(1 − 0.8) = 10⁻⁵ of the emitted power, checked in that norm.
#[test]
fn solvers_agree_on_the_cornell_box() {
    let scene = presets::cornell_box();
    let base = Radiosity {
        meshing: Meshing::PatchCount(300),
        form_factors: FormFactorMethod::RayCast {
            rays: 512,
            exact_emitters: true,
        },
        reciprocity: true,
        ..Radiosity::default()
    };
    let solved: Vec<Solved> = [Solver::Jacobi, Solver::GaussSeidel, Solver::Progressive]
        .into_iter()
        .map(|s| run(&scene, &with_solver(base, s, 1e-6)))
        .collect();
    let mesh = &solved[0].mesh;
    let power: f64 = mesh
        .patches
        .iter()
        .zip(&mesh.emission)
        .map(|(p, e)| f64::from(p.area) * f64::from(e.x + e.y + e.z))
        .sum();
    for s in &solved[1..] {
        let diff: f64 = mesh
            .patches
            .iter()
            .zip(
                s.display_radiosity()
                    .iter()
                    .zip(solved[0].display_radiosity()),
            )
            .map(|(p, (a, b))| {
                let d = (*a - b).abs();
                f64::from(p.area) * f64::from(d.x + d.y + d.z)
            })
            .sum();
        eprintln!(
            "{} iterations; difference from Jacobi {:.2e} of the emitted power",
            s.solution.history.len() - 1,
            diff / power
        );
        assert!(diff / power <= 1e-5, "{}", diff / power);
    }
}

/// Energy on the (open) Cornell box: the power emitted equals the power absorbed,
/// `Σ Aᵢ (1 − ρᵢ) Hᵢ` with `Hᵢ = Σⱼ Fᵢⱼ Bⱼ`, plus the power leaving through the open front,
/// `Σ Aᵢ Bᵢ (1 − Σⱼ Fᵢⱼ)` — exactly for the solved system, so within the residual (10⁻⁶ of
/// the emitted power) plus f32 rounding.
#[test]
fn energy_is_conserved() {
    let scene = presets::cornell_box();
    let r = with_solver(
        Radiosity {
            meshing: Meshing::PatchCount(200),
            form_factors: FormFactorMethod::RayCast {
                rays: 512,
                exact_emitters: true,
            },
            ..Radiosity::default()
        },
        Solver::GaussSeidel,
        1e-7,
    );
    let s = run(&scene, &r);
    let f = s.form_factors.as_ref().expect("matrix");
    let (mesh, b) = (&s.mesh, &s.solution.radiosity);
    let sums = row_sums(f);
    let (mut emitted, mut absorbed, mut escaped) = (0.0_f64, 0.0_f64, 0.0_f64);
    for (i, row) in f.row_iter().enumerate() {
        let a = f64::from(mesh.patches[i].area);
        let h: Vec3 = row
            .col_indices()
            .iter()
            .zip(row.values())
            .map(|(&j, &fij)| fij * b[j])
            .sum();
        let l1 = |v: Vec3| f64::from(v.x + v.y + v.z);
        emitted += a * l1(mesh.emission[i]);
        absorbed += a * l1((Vec3::ONE - mesh.reflectance[i]) * h);
        escaped += a * l1(b[i] * (1.0 - sums[i]));
    }
    let imbalance = (emitted - absorbed - escaped).abs() / emitted;
    eprintln!(
        "emitted {emitted:.4e}, absorbed {absorbed:.4e}, escaped {escaped:.4e}, imbalance {imbalance:.2e}"
    );
    assert!(escaped > 0.0 && absorbed > 0.0);
    assert!(imbalance <= 1e-5, "{imbalance}");
}

/// Meshing: areas add up to each object's, patches respect the maximum edge (but for the
/// light, which reflects nothing and stays whole), quads are
/// found (the Cornell box's walls and blocks are all quads), vertex values of a constant are
/// that constant, and a finer mesh has more patches.
#[test]
fn meshing_of_the_cornell_box() {
    let scene = presets::cornell_box();
    let max_edge = 60.0;
    let mesh = PatchMesh::new(&scene, &Meshing::MaxEdge(max_edge)).expect("meshes");
    for (k, o) in scene.objects().iter().enumerate() {
        let a: f32 = mesh
            .patches
            .iter()
            .filter(|p| p.object as usize == k)
            .map(|p| p.area)
            .sum();
        assert!(
            (a - o.area()).abs() <= 1e-4 * o.area(),
            "{}: {a} vs {}",
            o.name,
            o.area()
        );
    }
    for i in 0..mesh.len() {
        if mesh.emission[i] != Vec3::ZERO && mesh.reflectance[i] == Vec3::ZERO {
            // A non-reflecting emitter (the light) stays one patch per face.
            assert!(mesh.patches[i].quad);
            continue;
        }
        let poly = mesh.polygon(i);
        for k in 0..poly.len() {
            let e = (poly[(k + 1) % poly.len()] - poly[k]).length();
            // A quad cell's sides are at most max_edge; its diagonals are not sides.
            assert!(e <= max_edge * 1.0001, "patch {i}: side {e}");
        }
    }
    let quads = mesh.patches.iter().filter(|p| p.quad).count();
    eprintln!("{} patches, {quads} quads", mesh.len());
    assert!(quads * 10 >= mesh.len() * 9, "most patches are quad cells");
    let ones = mesh.vertex_values(&vec![Vec3::ONE; mesh.len()]);
    assert!(
        ones.iter()
            .all(|v| (*v - Vec3::ONE).abs().max_element() < 1e-6)
    );
    let finer = PatchMesh::new(&scene, &Meshing::MaxEdge(30.0)).expect("meshes");
    assert!(finer.len() > 3 * mesh.len());
    let bad = PatchMesh::new(&scene, &Meshing::MaxEdge(0.0));
    assert!(bad.unwrap_err().to_string().contains("max_edge"));
    let absurd = PatchMesh::new(&scene, &Meshing::MaxEdge(1e-3));
    assert!(absurd.unwrap_err().to_string().contains("patches"));
}

/// The display pipeline: the baked render of the solution shows the light's radiance on the
/// light and the solved wall colours elsewhere; the PLY file has one vertex line per vertex
/// and one face line per triangle.
#[test]
fn display_and_ply() {
    let scene = presets::cornell_box();
    let scene = scene
        .to_builder()
        .camera(scene.camera().with_resolution(48, 48))
        .build()
        .expect("valid");
    let r = Radiosity {
        meshing: Meshing::PatchCount(150),
        form_factors: FormFactorMethod::RayCast {
            rays: 256,
            exact_emitters: true,
        },
        ..Radiosity::default()
    };
    let s = run(&scene, &r);
    let image = render(&s, &scene, &strahl_raster::Pipeline::default())
        .expect("renders")
        .image;
    // The top of the image sees the light (radiance (17, 12, 4) plus reflected light).
    let top = (0..12 * 48)
        .map(|k| image.get(k % 48, k / 48).x)
        .fold(0.0_f32, f32::max);
    assert!(top >= 17.0, "{top}");
    let red = image.get(3, 24);
    assert!(red.x > 2.0 * red.y && red.x > 2.0 * red.z, "red wall {red}");
    let mut ply = Vec::new();
    let vertices = s.mesh.vertex_values(&s.radiance());
    write_ply(&s.mesh, &vertices, 1.0, &mut ply).expect("writes");
    let text = String::from_utf8(ply).expect("utf-8");
    let (tris, _) = s.mesh.triangles();
    assert!(text.contains(&format!("element vertex {}", s.mesh.positions.len())));
    assert!(text.contains(&format!("element face {}", tris.len())));
    let body = text.split("end_header\n").nth(1).expect("header");
    assert_eq!(body.lines().count(), s.mesh.positions.len() + tris.len());
    assert_eq!(vertex_radiance(&s).len(), scene.objects().len());
}
