//! Form factors of each method against closed forms from Howell's catalogue, row sums of a
//! closed enclosure, reciprocity, and independence of the thread count.

mod common;

use common::*;
use strahl_geometry::PrimitiveList;
use strahl_radiosity::closed_form::{
    differential_to_parallel_rectangle, disk_to_coaxial_parallel_disk, parallel_rectangles,
    perpendicular_rectangles_common_edge,
};
use strahl_radiosity::{
    FormFactorMethod, FormFactors, Meshing, PatchMesh, reciprocity_error, row_sums,
};
use strahl_scene::Scene;

/// `F_ab` of the objects "a" → "b": `Σ_{i∈a} (Aᵢ/A_a) Σ_{j∈b} Fᵢⱼ`.
fn f_ab(scene: &Scene, max_edge: f32, method: FormFactorMethod) -> f64 {
    let mesh = PatchMesh::new(scene, &Meshing::MaxEdge(max_edge)).expect("meshes");
    let geometry = PrimitiveList::new(mesh.primitives());
    let m = FormFactors::new(&mesh, &geometry, method, 1).matrix();
    let area_a: f64 = mesh
        .patches
        .iter()
        .filter(|p| p.object == 0)
        .map(|p| f64::from(p.area))
        .sum();
    let mut sum = 0.0;
    for (i, row) in m.row_iter().enumerate() {
        if mesh.patches[i].object != 0 {
            continue;
        }
        for (&j, &f) in row.col_indices().iter().zip(row.values()) {
            if mesh.patches[j].object == 1 {
                sum += f64::from(mesh.patches[i].area) * f64::from(f);
            }
        }
    }
    sum / area_a
}

/// The analytic method at its quadrature default (8 × 8 Gauss–Legendre) is within 10⁻⁴ of the
/// closed forms; two unoccluded configurations, each one patch per object, and coaxial disks
/// as area-preserving 64-gons of 64 patches each.
#[test]
fn analytic_within_1e4_of_closed_forms() {
    let method = FormFactorMethod::Analytic { points: 8 };
    let cases = [
        (
            "parallel squares",
            f_ab(&parallel_squares(), 2.0, method),
            parallel_rectangles(1.0, 1.0, 1.0),
        ),
        (
            "perpendicular squares",
            f_ab(&perpendicular_squares(), 2.0, method),
            perpendicular_rectangles_common_edge(1.0, 1.0, 1.0),
        ),
        (
            "coaxial disks",
            f_ab(
                &pair(disk(1.0, 0.0, 64, true), disk(0.5, 1.0, 64, false)),
                10.0,
                method,
            ),
            disk_to_coaxial_parallel_disk(1.0, 0.5, 1.0),
        ),
    ];
    for (name, got, want) in cases {
        eprintln!(
            "analytic {name}: {got:.6} vs {want:.6}, error {:.2e}",
            got - want
        );
        assert!((got - want).abs() <= 1e-4, "{name}: {got} vs {want}");
    }
}

/// Ray casting is unbiased: with K rays the error is within 4 standard deviations
/// √(F(1 − F)/K) (stratification only lowers the variance), at the default K = 1024 and at
/// K = 16384.
#[test]
fn raycast_within_its_standard_deviation() {
    for rays in [1024_u32, 16384] {
        let method = FormFactorMethod::RayCast {
            rays,
            exact_emitters: false,
        };
        for (name, got, want) in [
            (
                "parallel",
                f_ab(&parallel_squares(), 2.0, method),
                parallel_rectangles(1.0, 1.0, 1.0),
            ),
            (
                "perpendicular",
                f_ab(&perpendicular_squares(), 2.0, method),
                perpendicular_rectangles_common_edge(1.0, 1.0, 1.0),
            ),
        ] {
            let sigma = (want * (1.0 - want) / f64::from(rays)).sqrt();
            eprintln!(
                "raycast {rays} {name}: {got:.5} vs {want:.5}, error {:+.2e} = {:+.2} σ",
                got - want,
                (got - want) / sigma
            );
            assert!((got - want).abs() <= 4.0 * sigma, "{name}: {got} vs {want}");
        }
    }
}

/// The hemicube estimates the differential form factor at the patch centre (Nusselt): for the
/// parallel squares, 4 F(½, ½, 1) of the corner-rectangle formula. Cell aliasing at the
/// projected edges is bounded by the cells the edges cross, ≈ 4·(R/2) cells of at most
/// ΔA/π = 4/(πR²) each, half of each misassigned on average: ≤ 4/(πR) (0.02 at R = 64); the
/// error against the area-averaged value adds the centre-point approximation, reported.
#[test]
fn hemicube_against_centre_point_and_area_values() {
    for resolution in [32_u32, 64, 128] {
        let method = FormFactorMethod::Hemicube { resolution };
        let got = f_ab(&parallel_squares(), 2.0, method);
        let centre = 4.0 * differential_to_parallel_rectangle(0.5, 0.5, 1.0);
        let area = parallel_rectangles(1.0, 1.0, 1.0);
        eprintln!(
            "hemicube R = {resolution}: {got:.5}; centre-point {centre:.5} (error {:+.2e}), \
             area-averaged {area:.5} (error {:+.2e})",
            got - centre,
            got - area
        );
        assert!((got - centre).abs() <= 4.0 / (std::f64::consts::PI * f64::from(resolution)));
    }
}

/// In the closed unit cube (2 × 2 patches per face) every row sums to 1: exactly up to noise
/// for ray casting (every ray hits a face), within the quadrature error for the analytic
/// method, and within the hemicube's O(1/R²) for the hemicube. Reciprocity is reported for
/// each; the analytic method's is within its quadrature error.
#[test]
fn closed_enclosure_rows_sum_to_one() {
    let scene = cube(builder(), "grey");
    let mesh = PatchMesh::new(&scene, &Meshing::MaxEdge(0.5)).expect("meshes");
    assert_eq!(mesh.len(), 24);
    let geometry = PrimitiveList::new(mesh.primitives());
    let areas: Vec<f32> = mesh.patches.iter().map(|p| p.area).collect();
    for (method, tolerance) in [
        (FormFactorMethod::Analytic { points: 8 }, 1e-3),
        (
            FormFactorMethod::RayCast {
                rays: 4096,
                exact_emitters: true,
            },
            1e-6,
        ),
        (FormFactorMethod::Hemicube { resolution: 128 }, 1e-3),
    ] {
        let m = FormFactors::new(&mesh, &geometry, method, 3).matrix();
        let sums = row_sums(&m);
        let worst = sums.iter().map(|s| (s - 1.0).abs()).fold(0.0_f32, f32::max);
        let recip = reciprocity_error(&m, &areas);
        eprintln!(
            "{}: worst |Σⱼ Fᵢⱼ − 1| = {worst:.2e}, reciprocity error {recip:.2e}",
            method.name()
        );
        assert!(worst <= tolerance, "{}: {worst}", method.name());
        if let FormFactorMethod::Analytic { .. } = method {
            assert!(recip <= 1e-3, "analytic reciprocity {recip}");
        }
    }
}

/// The matrix is the same on 1 and 2 threads, for every method.
#[test]
fn identical_for_any_thread_count() {
    let scene = cube(builder(), "grey");
    let mesh = PatchMesh::new(&scene, &Meshing::MaxEdge(0.5)).expect("meshes");
    let geometry = PrimitiveList::new(mesh.primitives());
    for method in [
        FormFactorMethod::Analytic { points: 2 },
        FormFactorMethod::RayCast {
            rays: 256,
            exact_emitters: true,
        },
        FormFactorMethod::Hemicube { resolution: 16 },
    ] {
        let run = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("pool")
                .install(|| FormFactors::new(&mesh, &geometry, method, 9).matrix())
        };
        assert!(run(1) == run(2), "{}", method.name());
    }
}

/// Ray casting with exact emitters: when "b" emits, `F_ab` is the contour integral (4 × 4
/// Gauss–Legendre, 8.7·10⁻⁷ from the closed form for these squares) times the visible
/// fraction (1: nothing between them), whatever the rays; and the emitter's row follows by
/// reciprocity, `F_ba = A_a F_ab / A_b` (= `F_ab` for equal areas), where pure ray casting
/// is off by its noise.
#[test]
fn raycast_with_exact_emitters() {
    use glam::Vec3;
    use strahl_scene::{Material, ObjectDesc};
    let v = |x: f32, y: f32, z: f32| Vec3::new(x, y, z);
    let scene = builder()
        .material("lamp", Material::emissive(Vec3::ONE))
        .object(ObjectDesc::mesh(
            "a",
            quad(v(0., 0., 0.), v(1., 0., 0.), v(1., 1., 0.), v(0., 1., 0.)),
            "grey",
        ))
        .object(ObjectDesc::mesh(
            "b",
            quad(v(0., 0., 1.), v(0., 1., 1.), v(1., 1., 1.), v(1., 0., 1.)),
            "lamp",
        ))
        .build()
        .expect("valid");
    let mesh = PatchMesh::new(&scene, &Meshing::MaxEdge(2.0)).expect("meshes");
    let geometry = PrimitiveList::new(mesh.primitives());
    let want = parallel_rectangles(1.0, 1.0, 1.0);
    let method = FormFactorMethod::RayCast {
        rays: 16,
        exact_emitters: true,
    };
    let m = FormFactors::new(&mesh, &geometry, method, 0).matrix();
    let (fab, fba) = (m.get_entry(0, 1), m.get_entry(1, 0));
    let value = |e: Option<nalgebra_sparse::SparseEntry<'_, f32>>| match e {
        Some(nalgebra_sparse::SparseEntry::NonZero(v)) => f64::from(*v),
        _ => 0.0,
    };
    let (fab, fba) = (value(fab), value(fba));
    eprintln!("exact emitters: F_ab = {fab:.7}, F_ba = {fba:.7}, closed form {want:.7}");
    assert!((fab - want).abs() <= 1e-5, "{fab}");
    assert!((fba - fab).abs() <= 1e-6, "{fba}");
}

/// A tiny patch facing a large one closely (`F₀₁ ≈ 1`) with a noisy `F₁₀` above its true
/// `A₀/A₁`: the average would be above 1; the pair is scaled together so that the larger is
/// exactly 1 and the pair stays reciprocal. Found by a glTF sphere standing on a floor.
#[test]
fn reciprocity_never_makes_a_form_factor_above_one() {
    use nalgebra_sparse::{CooMatrix, CsrMatrix};
    let areas = [1.0f32, 1000.0];
    let mut coo = CooMatrix::new(2, 2);
    coo.push(0, 1, 0.999);
    coo.push(1, 0, 0.0025); // true value 0.001
    let f = strahl_radiosity::enforce_reciprocity(&CsrMatrix::from(&coo), &areas);
    let get = |i, j| match f.get_entry(i, j) {
        Some(nalgebra_sparse::SparseEntry::NonZero(v)) => *v,
        _ => 0.0,
    };
    // Unclamped: F₀₁ = 1000 · 1.0015 / 1001 = 1.0005.
    assert!(get(0, 1) <= 1.0 && get(0, 1) > 0.9999, "{}", get(0, 1));
    let (g01, g10) = (areas[0] * get(0, 1), areas[1] * get(1, 0));
    assert!((g01 - g10).abs() <= 1e-6 * g01, "{g01} {g10}");
}
