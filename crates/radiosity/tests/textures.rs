//! Textured materials and vertex colours in radiosity: each patch's reflectance (and emission)
//! is the exact mean over its area, checked against closed forms computed here: rectangle
//! overlaps with texel cells for an affinely textured quad, the value at the area centroid for
//! an affine colour, the furnace with a constant texture, and bit-identical results without
//! textures.

mod common;

use common::*;
use glam::{Vec2, Vec3, Vec4};
use strahl_geometry::PrimitiveList;
use strahl_radiosity::{
    FormFactorMethod, FormFactors, Meshing, PatchMesh, Radiosity, RadiosityError, Settings, Solver,
    row_sums,
};
use strahl_scene::{
    Material, Mesh, ObjectDesc, Scene, SceneBuilder, Shape, Texture, Wrap, presets,
};

/// The 4 × 4 texture of the tests: red a gradient in x and y, green a checker, blue a
/// pattern of x·y; all in [0.1, 1].
fn texel(x: usize, y: usize) -> Vec4 {
    Vec4::new(
        0.2 + 0.05 * x as f32 + 0.15 * y as f32,
        if (x + y).is_multiple_of(2) { 0.9 } else { 0.1 },
        0.3 + 0.2 * ((x * y) % 4) as f32,
        1.0,
    )
}

fn texture() -> Texture {
    let texels = (0..16).map(|k| texel(k % 4, k / 4)).collect();
    Texture::new(4, 4, texels).expect("valid texture")
}

/// The exact mean of [`texel`]'s nearest reconstruction, repeated, over the uv rectangle
/// `[u0, u1] × [v0, v1]`: in texel units `s = 4u`, `t = 4v`, the sum over the integer cells
/// `(i, j)` of `t(i mod 4, j mod 4)` times the overlap `|[s0, s1] ∩ [i, i+1]| · |[t0, t1] ∩
/// [j, j+1]|`, divided by the rectangle's area.
fn rectangle_mean(u0: f64, u1: f64, v0: f64, v1: f64) -> [f64; 3] {
    let (s0, s1, t0, t1) = (4.0 * u0, 4.0 * u1, 4.0 * v0, 4.0 * v1);
    let overlap = |a: f64, b: f64, k: f64| (b.min(k + 1.0) - a.max(k)).max(0.0);
    let mut sum = [0.0; 3];
    for j in (t0.floor() as i64)..(t1.ceil() as i64) {
        for i in (s0.floor() as i64)..(s1.ceil() as i64) {
            let w = overlap(s0, s1, i as f64) * overlap(t0, t1, j as f64);
            let t = texel(i.rem_euclid(4) as usize, j.rem_euclid(4) as usize);
            for (c, s) in sum.iter_mut().enumerate() {
                *s += w * f64::from(t[c]);
            }
        }
    }
    sum.map(|s| s / ((s1 - s0) * (t1 - t0)))
}

fn close(a: Vec3, b: Vec3, tol: f32) -> bool {
    (a - b).abs().max_element() <= tol
}

/// A scene of `mesh` with `material` (named "m"), textures registered by `textures`.
fn scene_of(mesh: Mesh, material: impl FnOnce(&mut SceneBuilder) -> Material) -> Scene {
    let mut b = builder();
    let m = material(&mut b);
    b.material("m", m)
        .object(ObjectDesc::mesh("surface", mesh, "m"))
        .build()
        .expect("valid scene")
}

/// The `w × 1` rectangle in z = 0 facing +z, with texture coordinates `uv(x, y) = (su x + ou,
/// sv y + ov)`.
fn textured_rectangle(w: f32, su: f32, ou: f32, sv: f32, ov: f32) -> Mesh {
    let p = [
        Vec3::ZERO,
        Vec3::new(w, 0.0, 0.0),
        Vec3::new(w, 1.0, 0.0),
        Vec3::new(0.0, 1.0, 0.0),
    ];
    let uvs = p
        .iter()
        .map(|p| Vec2::new(su * p.x + ou, sv * p.y + ov))
        .collect();
    Mesh::new(p.to_vec(), vec![[0, 1, 2], [0, 2, 3]]).with_uvs(uvs)
}

/// (a) A quad with an affine texture mapping over a 4 × 4 texture, meshed with patch grids
/// aligned with the texels and not (and with more cells one way than the other, so that cells
/// straddle the quad's diagonal): every patch's reflectance is ρ times the texture's exact
/// integral over the patch's uv rectangle divided by its area, the closed form of
/// [`rectangle_mean`]; the texture (values ≤ 1, ρ ≤ 0.7) never reaches the clamp. Tolerance
/// 2·10⁻⁶: the grid's corners are f32 (relative rounding ~10⁻⁷ on uv of size ≤ 2, amplified
/// by the texel contrast over a patch of ≥ 1/8 texel) and the means are rounded to f32.
#[test]
fn quad_patches_average_the_texture_exactly() {
    let rho = Vec3::new(0.5, 0.6, 0.7);
    // (width, max edge, uv map): 2 × 1 quad, 4 × 4 texels over uv [0, 1]² unless scaled.
    let cases = [
        // Aligned: cells of 0.25 = half a texel in x, one texel in y.
        (2.0, 0.25, (0.5, 0.0, 1.0, 0.0)),
        // Not aligned: 7 × 4 and 6 × 3 cells.
        (2.0, 0.3, (0.5, 0.0, 1.0, 0.0)),
        (2.0, 0.37, (0.5, 0.0, 1.0, 0.0)),
        // Scaled and offset, wrapping (v < 0, u > 1): 5 × 3 cells.
        (2.0, 0.4, (0.65, 0.1, 0.7, -0.15)),
        // One cell over the whole quad (both faces).
        (2.0, 10.0, (0.65, 0.1, 0.7, -0.15)),
    ];
    for (w, h, (su, ou, sv, ov)) in cases {
        let scene = scene_of(textured_rectangle(w, su, ou, sv, ov), |b| {
            let t = b.add_texture("t", texture());
            Material::diffuse(rho).with_diffuse_map(t)
        });
        let mesh = PatchMesh::new(&scene, &Meshing::MaxEdge(h)).expect("meshes");
        let mut worst = 0.0_f32;
        for i in 0..mesh.len() {
            let poly = mesh.polygon(i);
            assert_eq!(poly.len(), 4, "grid cells are quads");
            let (lo, hi) = poly
                .iter()
                .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(l, u), p| {
                    (l.min(*p), u.max(*p))
                });
            let (x0, x1, y0, y1) = (
                f64::from(lo.x),
                f64::from(hi.x),
                f64::from(lo.y),
                f64::from(hi.y),
            );
            let (su, ou, sv, ov) = (f64::from(su), f64::from(ou), f64::from(sv), f64::from(ov));
            let m = rectangle_mean(su * x0 + ou, su * x1 + ou, sv * y0 + ov, sv * y1 + ov);
            let want = rho * Vec3::new(m[0] as f32, m[1] as f32, m[2] as f32);
            let got = mesh.reflectance[i];
            worst = worst.max((got - want).abs().max_element());
            assert!(close(got, want, 2e-6), "h {h}, patch {i}: {got} vs {want}");
        }
        eprintln!("h {h}: {} patches, worst deviation {worst:.1e}", mesh.len());
    }
}

/// (a′) A quad whose two faces carry different affine uv maps (the fourth vertex's uv off the
/// parallelogram), cut by a grid that straddles the diagonal: the pieces on either side take
/// their own face's map, so the area-weighted sum of the patches' means is the sum of the two
/// faces' exact means (each face's uv triangle averaged by the texture), within f32 rounding.
#[test]
fn quad_with_two_uv_maps_integrates_each_face() {
    let rho = Vec3::new(0.5, 0.6, 0.7);
    let p = vec![
        Vec3::ZERO,
        Vec3::new(2.0, 0.0, 0.0),
        Vec3::new(2.0, 1.0, 0.0),
        Vec3::new(0.0, 1.0, 0.0),
    ];
    let uvs = vec![
        Vec2::new(0.0, 0.0),
        Vec2::new(1.0, 0.0),
        Vec2::new(1.0, 1.0),
        Vec2::new(0.3, 0.6),
    ];
    let scene = scene_of(
        Mesh::new(p.clone(), vec![[0, 1, 2], [0, 2, 3]]).with_uvs(uvs.clone()),
        |b| {
            let t = b.add_texture("t", texture());
            Material::diffuse(rho).with_diffuse_map(t)
        },
    );
    let t = texture();
    let face = |a: usize, b: usize, c: usize| t.triangle_average(uvs[a], uvs[b], uvs[c]).truncate();
    // Both faces have area 1.
    let want = rho * (face(0, 1, 2) + face(0, 2, 3)) / 2.0;
    for h in [0.3, 0.13] {
        let mesh = PatchMesh::new(&scene, &Meshing::MaxEdge(h)).expect("meshes");
        let total: f32 = mesh.patches.iter().map(|p| p.area).sum();
        let got = mesh
            .patches
            .iter()
            .zip(&mesh.reflectance)
            .map(|(p, r)| (p.area * *r).as_dvec3())
            .sum::<glam::DVec3>()
            .as_vec3()
            / total;
        assert!(close(got, want, 2e-6), "h {h}: {got} vs {want}");
    }
}

/// The affine colour of the colour tests: `c(x) = (0.2, 0.9, 0.5) + (0.3, −0.2, 0.1) x +
/// (0.1, 0, 0.4) y`, positive on [0, 1]².
fn affine_color(p: Vec3) -> Vec4 {
    (Vec3::new(0.2, 0.9, 0.5) + Vec3::new(0.3, -0.2, 0.1) * p.x + Vec3::new(0.1, 0.0, 0.4) * p.y)
        .extend(1.0)
}

/// (b) Vertex colours that are an affine function of position, on a quad and on a triangle:
/// a linearly interpolated colour's mean over a planar patch is its value at the patch's area
/// centroid, so every patch's reflectance is `ρ ⊙ c(centre)`.
#[test]
fn patches_average_the_vertex_colours() {
    let rho = Vec3::new(0.8, 0.7, 0.6);
    let quad_p = vec![
        Vec3::ZERO,
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(1.0, 1.0, 0.0),
        Vec3::new(0.0, 1.0, 0.0),
    ];
    let tri_p = vec![
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(1.0, 0.1, 0.0),
        Vec3::new(0.3, 0.9, 0.0),
    ];
    let meshes = [
        Mesh::new(quad_p.clone(), vec![[0, 1, 2], [0, 2, 3]])
            .with_colors(quad_p.iter().map(|&p| affine_color(p)).collect()),
        Mesh::new(tri_p.clone(), vec![[0, 1, 2]])
            .with_colors(tri_p.iter().map(|&p| affine_color(p)).collect()),
    ];
    for (k, m) in meshes.into_iter().enumerate() {
        let scene = scene_of(m, |_| Material::diffuse(rho));
        for h in [0.3, 0.17] {
            let mesh = PatchMesh::new(&scene, &Meshing::MaxEdge(h)).expect("meshes");
            assert!(mesh.len() > 4);
            for (i, p) in mesh.patches.iter().enumerate() {
                let want = rho * affine_color(p.centre).truncate();
                let got = mesh.reflectance[i];
                assert!(
                    close(got, want, 2e-6),
                    "mesh {k}, h {h}, patch {i}: {got} vs {want}"
                );
            }
        }
    }
}

/// The inside of the unit cube of [`cube`], each face with texture coordinates `(0, 0), (1, 0),
/// (1, 1), (0, 1)` at its corners.
fn textured_cube(b: SceneBuilder, material: &str) -> Scene {
    let plain = cube(b, material);
    let mut out = plain.to_builder().retain_objects(|_| false);
    for o in plain.objects() {
        let Shape::Mesh(m) = &o.shape else {
            unreachable!("the cube is meshes")
        };
        let uvs = vec![Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y];
        out = out.object(ObjectDesc::mesh(
            o.name.clone(),
            m.clone().with_uvs(uvs),
            material,
        ));
    }
    out.build().expect("valid cube")
}

/// (c) The furnace with textures of constant value: the closed unit cube with ρ = (0.3, 0.6,
/// 0.9), a diffuse map of constant `c = (0.5, 0.8, 1)` and an emission map of constant `k =
/// (2, 0.5, 1)` behaves as the untextured furnace of `ρ_eff = ρ ⊙ c`, `E = π L_e ⊙ k`:
/// `B = E / (1 − ρ_eff)` on every patch, within the bound of `furnace_every_solver` (row sums
/// within ε: relative error ≤ ε ρ/(1 − ρ)² + 10⁻⁷/(1 − ρ) + 2·10⁻⁶, ρ_max = 0.9).
#[test]
fn furnace_with_constant_textures() {
    let rho = Vec3::new(0.3, 0.6, 0.9);
    let le = Vec3::new(1.0, 2.0, 0.5);
    let c = Vec4::new(0.5, 0.8, 1.0, 1.0);
    let k = Vec4::new(2.0, 0.5, 1.0, 1.0);
    let mut b = builder();
    let td = b.add_texture("c", Texture::new(2, 2, vec![c; 4]).expect("valid"));
    let te = b.add_texture("k", Texture::new(3, 1, vec![k; 3]).expect("valid"));
    let material = Material::diffuse(rho)
        .with_emission(le)
        .with_diffuse_map(td)
        .with_emission_map(te);
    let scene = textured_cube(b.material("furnace", material), "furnace");
    let r = Radiosity {
        meshing: Meshing::MaxEdge(0.34),
        form_factors: FormFactorMethod::Analytic { points: 4 },
        reciprocity: false,
        settings: Settings {
            solver: Solver::GaussSeidel,
            tolerance: 1e-7,
            max_iterations: 100_000,
        },
        ..Radiosity::default()
    };
    let mesh = r.mesh(&scene).expect("meshes");
    assert_eq!(mesh.len(), 54);
    let rho_eff = rho * c.truncate();
    let e = std::f32::consts::PI * le * k.truncate();
    for (got, emitted) in mesh.reflectance.iter().zip(&mesh.emission) {
        assert!(close(*got, rho_eff, 1e-7), "{got} vs {rho_eff}");
        assert!(close(*emitted, e, 1e-6), "{emitted} vs {e}");
    }
    let geometry = PrimitiveList::new(mesh.primitives());
    let f = FormFactors::new(&mesh, &geometry, r.form_factors, 0).matrix();
    let eps = row_sums(&f)
        .iter()
        .map(|s| (s - 1.0).abs())
        .fold(0.0_f32, f32::max);
    let solved = r.solve(mesh, &geometry).expect("solves");
    assert!(solved.solution.converged);
    let want = e / (Vec3::ONE - rho_eff);
    let worst = solved
        .solution
        .radiosity
        .iter()
        .map(|b| ((*b - want).abs() / want).max_element())
        .fold(0.0_f32, f32::max);
    let bound = eps * 0.9 / (0.1 * 0.1) + 1e-7 / 0.1 + 2e-6;
    eprintln!("textured furnace: worst relative error {worst:.2e} (bound {bound:.2e})");
    assert!(worst <= bound, "{worst} > {bound}");
}

/// Every patch's reflectance and emission, bit for bit, against the material's own `ρ` and
/// `π L_e`.
fn assert_untextured(scene: &Scene, meshing: Meshing) {
    let mesh = PatchMesh::new(scene, &meshing).expect("meshes");
    assert!(!mesh.is_empty());
    let bits = |v: Vec3| v.to_array().map(f32::to_bits);
    for (i, p) in mesh.patches.iter().enumerate() {
        let m = scene.material(scene.objects()[p.object as usize].material);
        assert_eq!(bits(mesh.reflectance[i]), bits(m.diffuse), "patch {i}");
        assert_eq!(
            bits(mesh.emission[i]),
            bits(std::f32::consts::PI * m.emission),
            "patch {i}"
        );
    }
}

/// (d) Without textures or colours the patches have exactly the materials' values: the Cornell
/// box (quads, emitter unsubdivided), the box with spheres (tessellated), and a quad with
/// texture coordinates but no maps (texture coordinates alone change nothing).
#[test]
fn untextured_scenes_are_unchanged() {
    assert_untextured(&presets::cornell_box(), Meshing::PatchCount(300));
    assert_untextured(&presets::cornell_box_spheres(), Meshing::PatchCount(300));
    let scene = scene_of(textured_rectangle(2.0, 0.5, 0.0, 1.0, 0.0), |_| {
        Material::diffuse(Vec3::new(0.3, 0.2, 0.1)).with_emission(Vec3::new(0.5, 0.25, 2.0))
    });
    assert_untextured(&scene, Meshing::MaxEdge(0.3));
    // A map where it does not matter (a diffuse map on ρ = 0, an emission map on L_e = 0)
    // changes nothing either.
    let scene = scene_of(textured_rectangle(2.0, 0.5, 0.0, 1.0, 0.0), |b| {
        let t = b.add_texture("t", texture());
        Material::emissive(Vec3::ONE)
            .with_diffuse_map(t)
            .with_specular_map(t)
    });
    assert_untextured(&scene, Meshing::MaxEdge(0.3));
}

/// A textured emitter that reflects nothing is subdivided (its exitance varies), and each
/// patch emits `π L_e ⊙` the texture's exact mean over it ([`rectangle_mean`]).
#[test]
fn emission_maps_are_averaged_per_patch() {
    let le = Vec3::new(3.0, 2.0, 1.0);
    let scene = scene_of(textured_rectangle(2.0, 0.5, 0.0, 1.0, 0.0), |b| {
        let t = b.add_texture("t", texture());
        Material::emissive(le).with_emission_map(t)
    });
    let mesh = PatchMesh::new(&scene, &Meshing::MaxEdge(0.3)).expect("meshes");
    assert_eq!(mesh.len(), 7 * 4);
    for i in 0..mesh.len() {
        let poly = mesh.polygon(i);
        let (lo, hi) = poly
            .iter()
            .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(l, u), p| {
                (l.min(*p), u.max(*p))
            });
        let m = rectangle_mean(
            0.5 * f64::from(lo.x),
            0.5 * f64::from(hi.x),
            f64::from(lo.y),
            f64::from(hi.y),
        );
        let want = std::f32::consts::PI * le * Vec3::new(m[0] as f32, m[1] as f32, m[2] as f32);
        assert!(
            close(mesh.emission[i], want, 2e-5),
            "patch {i}: {} vs {want}",
            mesh.emission[i]
        );
        assert_eq!(mesh.reflectance[i], Vec3::ZERO);
    }
}

/// A textured sphere: with a 2 × 2 texture (u < ½ / u > ½ by y ≷ 0, v < ½ / v > ½ by
/// z ≷ 0 in [`strahl_geometry::Sphere::uv`]'s convention) no tessellated patch straddles a
/// texel edge (the tessellation's equator is y = 0, and its meridians at φ = 0, π lie in
/// z = 0), so each patch's mean is the one texel its centre lies in: also the patches at the
/// seam `u = 0 ≡ 1` (y = 0, x > 0), which are unwrapped, and those at the poles ±z of the uv
/// convention, where `u` is undefined. Without the unwrapping a seam patch would average
/// across the whole u range.
#[test]
fn sphere_patches_take_their_texel() {
    let rho = Vec3::new(0.5, 0.5, 0.5);
    let values = [
        Vec4::new(0.1, 0.2, 0.3, 1.0),
        Vec4::new(0.9, 0.8, 0.7, 1.0),
        Vec4::new(0.4, 0.6, 0.1, 1.0),
        Vec4::new(0.2, 0.9, 0.5, 1.0),
    ];
    for wrap in [Wrap::Repeat, Wrap::Clamp, Wrap::Mirror] {
        let mut b = builder();
        let t = b.add_texture(
            "t",
            Texture::new(2, 2, values.to_vec())
                .expect("valid")
                .with_wrap(wrap),
        );
        let scene = b
            .material("m", Material::diffuse(rho).with_diffuse_map(t))
            .object(ObjectDesc::sphere(
                "ball",
                Vec3::new(0.5, 0.5, 0.5),
                0.4,
                "m",
            ))
            .build()
            .expect("valid");
        let mesh = PatchMesh::new(&scene, &Meshing::default()).expect("meshes");
        let centre = Vec3::new(0.5, 0.5, 0.5);
        for (i, p) in mesh.patches.iter().enumerate() {
            let d = p.centre - centre;
            let texel = usize::from(d.y < 0.0) + 2 * usize::from(d.z < 0.0);
            let want = rho * values[texel].truncate();
            let got = mesh.reflectance[i];
            assert!(
                close(got, want, 1e-5),
                "{wrap:?}, patch {i} at {d}: {got} vs {want}"
            );
        }
    }
}

/// A texture that makes ρ negative (an unchecked constant) is rejected, naming the object.
#[test]
fn negative_textured_reflectance_is_rejected() {
    let scene = scene_of(textured_rectangle(1.0, 1.0, 0.0, 1.0, 0.0), |b| {
        let t = b.add_texture("t", Texture::constant(Vec4::new(1.0, -1.0, 1.0, 1.0)));
        Material::diffuse(Vec3::splat(0.5)).with_diffuse_map(t)
    });
    match PatchMesh::new(&scene, &Meshing::MaxEdge(0.5)) {
        Err(RadiosityError::Reflectance {
            object, channel, ..
        }) => {
            assert_eq!((object.as_str(), channel), ("surface", 1));
        }
        other => panic!("expected a reflectance error, got {other:?}"),
    }
}
