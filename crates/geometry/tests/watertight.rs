//! Watertightness of the ray–triangle test on closed meshes: a ray that enters a closed mesh
//! hits one of its triangles, also when it passes exactly through a shared edge or vertex.

mod common;

use common::{Mesh, Rng, grid_cube, icosphere};
use glam::{DVec3, Vec3};
use strahl_geometry::{Ray, Triangle, WatertightRay};

/// Whether any of the listed triangles (or, failing that, any triangle of the mesh) is hit.
/// A leak is a ray that hits no triangle at all; the candidate list only makes the common case
/// fast.
fn hits_mesh(ray: &Ray, mesh: &[Triangle], candidates: &[usize]) -> bool {
    let w = WatertightRay::new(ray);
    candidates.iter().any(|&f| w.intersect(&mesh[f]).is_some())
        || mesh.iter().any(|t| w.intersect(t).is_some())
}

/// A ray from a point outside through the surface point `p`, entering the solid across every
/// face in `faces` at an angle whose cosine is at least `min_cos`: returns `None` if the random
/// direction is not such.
fn entering_ray(rng: &mut Rng, mesh: &Mesh, p: Vec3, faces: &[usize], min_cos: f64) -> Option<Ray> {
    let u = rng.unit();
    if !faces
        .iter()
        .all(|&f| mesh.normal64(f).dot(u.as_dvec3()) > min_cos)
    {
        return None;
    }
    let distance = rng.log_range(1e-2, 1e5);
    let origin = p + distance * u;
    Some(Ray::new(origin, p - origin))
}

/// ≥ 10⁶ rays aimed exactly at shared edges and vertices of a finely tessellated sphere (5120
/// triangles), from origins 10⁻² to 10⁵ units away: 0 leaks.
#[test]
fn no_leaks_through_shared_edges_and_vertices() {
    let mesh = icosphere(4);
    let tris = mesh.triangles();
    let edges = mesh.edges();
    let vertex_faces = mesh.vertex_faces();
    assert!(
        edges.iter().all(|(_, f)| f.len() == 2),
        "the mesh is closed"
    );
    let mut rng = Rng::new(1);
    let (mut rays, mut leaks) = (0u32, 0u32);
    while rays < 1_000_000 {
        let (p, faces): (Vec3, Vec<usize>) = if rng.below(10) < 7 {
            let ([a, b], faces) = &edges[rng.below(edges.len())];
            let (a, b) = (mesh.vertices[*a as usize], mesh.vertices[*b as usize]);
            // An exact endpoint now and then, else a point along the edge.
            let s = if rng.below(8) == 0 { 0.5 } else { rng.f32() };
            (a + s * (b - a), faces.clone())
        } else {
            let v = rng.below(mesh.vertices.len());
            (mesh.vertices[v], vertex_faces[v].clone())
        };
        let Some(ray) = entering_ray(&mut rng, &mesh, p, &faces, 0.1) else {
            continue;
        };
        rays += 1;
        if !hits_mesh(&ray, &tris, &faces) {
            leaks += 1;
        }
    }
    assert_eq!(
        leaks, 0,
        "{leaks} of {rays} rays leaked through the closed mesh"
    );
}

/// Axis-aligned and diagonal rays with small integer directions through grid vertices and
/// edge midpoints of a tessellated cube: the edge functions are exactly zero, the f64 fallback
/// decides; 0 leaks.
#[test]
fn no_leaks_on_axis_aligned_grid() {
    let n = 16;
    let mesh = grid_cube(n);
    let tris = mesh.triangles();
    let vertex_faces = mesh.vertex_faces();
    let edges = mesh.edges();
    assert!(
        edges.iter().all(|(_, f)| f.len() == 2),
        "the mesh is closed"
    );
    let mut rng = Rng::new(2);
    let (mut rays, mut leaks) = (0u32, 0u32);
    let dirs: Vec<Vec3> = (0..27)
        .map(|i| {
            Vec3::new(
                (i % 3) as f32 - 1.0,
                ((i / 3) % 3) as f32 - 1.0,
                (i / 9) as f32 - 1.0,
            )
        })
        .filter(|d| *d != Vec3::ZERO)
        .flat_map(|d| {
            [
                d,
                d + Vec3::new(0.5, 0.25, 0.0),
                d * 2.0 + Vec3::new(0.0, 1.0, 0.5),
            ]
        })
        .collect();
    for _ in 0..200_000 {
        let (p, faces) = if rng.below(2) == 0 {
            let v = rng.below(mesh.vertices.len());
            (mesh.vertices[v], vertex_faces[v].clone())
        } else {
            let ([a, b], faces) = &edges[rng.below(edges.len())];
            (
                0.5 * (mesh.vertices[*a as usize] + mesh.vertices[*b as usize]),
                faces.clone(),
            )
        };
        let d = dirs[rng.below(dirs.len())].normalize();
        if !faces
            .iter()
            .all(|&f| mesh.normal64(f).dot(d.as_dvec3()) > 1e-6)
        {
            continue;
        }
        let origin = p + d * 4.0;
        let ray = Ray::new(origin, p - origin);
        rays += 1;
        if !hits_mesh(&ray, &tris, &faces) {
            leaks += 1;
        }
    }
    assert!(rays > 20_000, "only {rays} rays were entering");
    assert_eq!(
        leaks, 0,
        "{leaks} of {rays} rays leaked through the grid cube"
    );
}

/// Random rays from outside toward random points inside a closed sphere mesh (1280 triangles),
/// tested against every triangle: each hits; and a ray from inside always hits, too.
#[test]
fn random_rays_into_a_closed_mesh_all_hit() {
    let mesh = icosphere(3);
    let tris = mesh.triangles();
    let mut rng = Rng::new(3);
    let mut leaks = 0;
    let n = 100_000;
    for i in 0..n {
        // Inside the mesh's inscribed ball (radius > 0.99 at level 3), so inside the mesh.
        let target = rng.unit() * rng.range(0.0, 0.98);
        let origin = if i % 4 == 0 {
            target
        } else {
            rng.unit() * rng.log_range(1.01, 1e5)
        };
        let dir = if i % 4 == 0 {
            rng.unit()
        } else {
            target - origin
        };
        let ray = Ray::new(origin, dir);
        if !hits_mesh(&ray, &tris, &[]) {
            leaks += 1;
        }
    }
    assert_eq!(
        leaks, 0,
        "{leaks} of {n} rays into the closed mesh hit nothing"
    );
}

/// Sanity of the f64 normals used above: the meshes are wound outward.
#[test]
fn meshes_are_wound_outward() {
    for mesh in [icosphere(2), grid_cube(4)] {
        for f in 0..mesh.faces.len() {
            let c: DVec3 = mesh.triangle(f).centroid().as_dvec3();
            assert!(mesh.normal64(f).dot(c) > 0.0);
        }
    }
}

/// Möller–Trumbore in f32 (the common non-watertight test, like obvhs's), used only to show that
/// the rays above do probe the cracks: it leaks where the watertight test does not.
fn moller_trumbore(ray: &Ray, t: &Triangle) -> bool {
    let e1 = t.v1 - t.v0;
    let e2 = t.v2 - t.v0;
    let p = ray.direction.cross(e2);
    let det = e1.dot(p);
    if det == 0.0 {
        return false;
    }
    let inv = 1.0 / det;
    let s = ray.origin - t.v0;
    let u = s.dot(p) * inv;
    let q = s.cross(e1);
    let v = ray.direction.dot(q) * inv;
    u >= 0.0 && v >= 0.0 && u + v <= 1.0 && e2.dot(q) * inv > 0.0
}

#[test]
fn the_edge_rays_find_cracks_in_a_non_watertight_test() {
    let mesh = icosphere(4);
    let tris = mesh.triangles();
    let edges = mesh.edges();
    let mut rng = Rng::new(4);
    let (mut rays, mut leaks) = (0u32, 0u32);
    while rays < 200_000 {
        let ([a, b], faces) = &edges[rng.below(edges.len())];
        let (a, b) = (mesh.vertices[*a as usize], mesh.vertices[*b as usize]);
        let p = a + rng.f32() * (b - a);
        let Some(ray) = entering_ray(&mut rng, &mesh, p, faces, 0.1) else {
            continue;
        };
        rays += 1;
        if !tris.iter().any(|t| moller_trumbore(&ray, t)) {
            leaks += 1;
        }
        assert!(hits_mesh(&ray, &tris, faces));
    }
    assert!(
        leaks > 0,
        "the probe rays found no crack even in Möller–Trumbore"
    );
    eprintln!("Möller–Trumbore leaked {leaks} of {rays} edge rays; the watertight test none");
}
