//! The lecture's last pipeline, radiosity + ray tracing (the two-pass method of Wallace, Cohen
//! and Greenberg 1987): radiosity solves the diffuse interreflection once, view-independently;
//! the ray tracer renders the view, tracing specular reflection and refraction and the direct
//! light (shadow rays to the point and area lights: sharp, or soft with the distributed tracer)
//! and reading the *indirect* diffuse light from the radiosity solution at each hit.
//!
//! The indirect irradiance of patch `i` is the light it receives from every patch's reflected
//! (not emitted) radiosity,
//!
//! ```text
//! H_ind,i = Σⱼ Fᵢⱼ (Bⱼ − Eⱼ),
//! ```
//!
//! so the direct light `Σⱼ Fᵢⱼ Eⱼ`, which the tracer computes by shadow rays, is not counted
//! twice. Vertex values (area-weighted, as for Gouraud display; for hierarchical radiosity its
//! final gather at the vertices) are interpolated over the patch found below each hit (a short
//! ray along −n into the patch mesh), and the tracer adds `ρ/π · H_ind(x)` through
//! [`Ambient`]. The radiosity pass sees every surface as diffuse with
//! its diffuse reflectance: mirrors and glass absorb there, but are traced exactly in the
//! second pass. Where the scene has mirrors, glass, point lights or an environment, a photon
//! pass ([`Caustics`], Jensen's multi-pass method) adds what the patches cannot see: the
//! caustics at the eye's hits, and the caustics' and the point lights' and environment's
//! light to the patches' emission, so that it is interreflected (which paths each part
//! carries: [`Caustics`]).
//!
//! The composition lives here, in the facade: `strahl-trace` knows only the [`Ambient`] trait,
//! `strahl-radiosity` nothing of the tracer.

use glam::Vec3;
use strahl_bvh::Accelerator;
use strahl_geometry::{Intersect, Ray};
use strahl_radiosity::{FormFactors, PatchMesh, Radiosity, RadiosityError, Solved};
use strahl_scene::Scene;
use strahl_trace::{Ambient, Control, Distributed, Render};

mod caustics;
mod glass;

pub use caustics::{CAUSTIC_RADIUS, Caustics};

/// The radiosity solution's indirect light, looked up at surface points.
pub struct IndirectLight {
    mesh: PatchMesh,
    triangles: Vec<[u32; 3]>,
    geometry: Accelerator,
    /// `H_ind / π` per vertex.
    vertex_ambient: Vec<Vec3>,
    /// How far above and below a hit the patch mesh is looked for.
    reach: (f32, f32),
}

impl std::fmt::Debug for IndirectLight {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("IndirectLight")
            .field("patches", &self.mesh.len())
            .finish_non_exhaustive()
    }
}

impl IndirectLight {
    /// The indirect light of `solved`: hierarchical radiosity's final gather at the vertices
    /// ([`Solved::vertices`]), or
    /// from the form-factor matrix. Without a matrix in it (progressive refinement on
    /// demand), the matrix is computed with `radiosity`'s method.
    #[must_use]
    pub fn new(solved: &Solved, radiosity: &Radiosity) -> Self {
        Self::with_geometry(
            solved,
            radiosity,
            Accelerator::new(solved.mesh.primitives()),
        )
    }

    /// [`IndirectLight::new`] with `geometry` already built over the solution's
    /// [`PatchMesh::primitives`] (the structure its form factors were computed with).
    fn with_geometry(solved: &Solved, radiosity: &Radiosity, geometry: Accelerator) -> Self {
        let mesh = solved.mesh.clone();
        let vertex_ambient = match &solved.vertices {
            Some(g) => g
                .indirect
                .iter()
                .map(|h| *h / std::f32::consts::PI)
                .collect(),
            None => mesh.vertex_values(&indirect(solved, radiosity, &geometry)),
        };
        let extent = extent(&mesh);
        let (triangles, _) = mesh.triangles();
        Self {
            mesh,
            triangles,
            geometry,
            vertex_ambient,
            reach: (1e-3 * extent, 0.05 * extent),
        }
    }

    /// The patch mesh.
    #[must_use]
    pub fn mesh(&self) -> &PatchMesh {
        &self.mesh
    }
}

/// The diagonal of `mesh`'s bounding box (the scale of its lookups' offsets).
fn extent(mesh: &PatchMesh) -> f32 {
    mesh.positions
        .iter()
        .fold(strahl_geometry::Aabb::EMPTY, |b, p| b.grow(*p))
        .extent()
        .length()
}

/// `H_ind / π` per patch from the solution's form-factor matrix (computed with `radiosity`'s
/// method over `geometry` if the solution has none).
fn indirect(solved: &Solved, radiosity: &Radiosity, geometry: &Accelerator) -> Vec<Vec3> {
    let computed;
    let matrix = match &solved.form_factors {
        Some(m) => m,
        None => {
            computed = FormFactors::new(
                &solved.mesh,
                geometry,
                radiosity.form_factors,
                radiosity.seed,
            )
            .matrix();
            &computed
        }
    };
    let b = solved.display_radiosity();
    let reflected: Vec<Vec3> = b
        .iter()
        .zip(&solved.mesh.emission)
        .map(|(b, e)| *b - *e)
        .collect();
    matrix
        .row_iter()
        .map(|row| {
            let h: Vec3 = row
                .col_indices()
                .iter()
                .zip(row.values())
                .map(|(&j, &f)| f * reflected[j])
                .sum();
            h / std::f32::consts::PI
        })
        .collect()
}

impl Ambient for IndirectLight {
    fn ambient(&self, point: Vec3, normal: Vec3, _primitive: u32) -> Vec3 {
        let (above, below) = self.reach;
        let ray = Ray::new(point + above * normal, -normal).with_range(0.0, above + below);
        let Some(hit) = self.geometry.intersect(&ray) else {
            return Vec3::ZERO;
        };
        let t = self.triangles[hit.primitive as usize];
        let w = hit.barycentrics();
        w.x * self.vertex_ambient[t[0] as usize]
            + w.y * self.vertex_ambient[t[1] as usize]
            + w.z * self.vertex_ambient[t[2] as usize]
    }
}

/// The combined renderer: a radiosity pass, then the distributed tracer with the indirect
/// light of the solution (a `Distributed` with one light sample and a pinhole is Whitted with
/// area lights sampled), with a photon pass where the scene needs one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RadiosityTrace {
    /// The first pass.
    pub radiosity: Radiosity,
    /// The second pass.
    pub tracer: Distributed,
    /// The photon pass, used where [`Caustics::needed`] says so; `None`: never.
    pub caustics: Option<Caustics>,
}

impl Default for RadiosityTrace {
    /// The radiosity, tracer and photon passes' defaults.
    fn default() -> Self {
        Self {
            radiosity: Radiosity::default(),
            tracer: Distributed::default(),
            caustics: Some(Caustics::default()),
        }
    }
}

/// What [`RadiosityTrace::render`] returns.
#[derive(Debug)]
pub struct CombinedRender {
    /// The traced image and its statistics.
    pub render: Render,
    /// The radiosity solution of the first pass.
    pub solved: Solved,
    /// Seconds of the first pass (meshing, form factors, solve, lookup structure).
    pub radiosity_seconds: f64,
    /// Photons stored by the photon pass (0 without one), and its seconds.
    pub photons: (u64, f64),
}

impl RadiosityTrace {
    /// Renders `scene`.
    ///
    /// # Errors
    /// As [`crate::solve_radiosity`].
    pub fn render(&self, scene: &Scene) -> Result<CombinedRender, RadiosityError> {
        self.render_with(scene, &Control::default())
    }

    /// [`RadiosityTrace::render`] with progress reports and cancellation of the tracing pass
    /// (a cancelled pass returns its partial film).
    ///
    /// # Errors
    /// As [`crate::solve_radiosity`].
    pub fn render_with(
        &self,
        scene: &Scene,
        control: &Control<'_>,
    ) -> Result<CombinedRender, RadiosityError> {
        let t = std::time::Instant::now();
        let geometry = crate::geometry_of(scene);
        let map = self
            .caustics
            .filter(|_| Caustics::needed(scene))
            .map(|c| c.shoot(scene, &geometry, &self.tracer));
        let photon_seconds = t.elapsed().as_secs_f64();
        // One BVH over the patches serves the form factors and the lookups.
        let flat = self.radiosity.hierarchical.is_none();
        let clear = match &map {
            Some(_) if flat => caustics::without_glass(scene)?,
            _ => None,
        };
        let mesh = self.radiosity.mesh(clear.as_ref().unwrap_or(scene))?;
        let patches = Accelerator::new(mesh.primitives());
        let received = match &map {
            Some(m) if flat => Some(caustics::received(&mesh, &patches, m)),
            _ => None,
        };
        // With the photon pass, form-factor rays refract through glass.
        let through = clear
            .as_ref()
            .and_then(|_| glass::ThroughGlass::new(scene, &patches));
        let geometry_ff: &dyn Intersect = match &through {
            Some(t) => t,
            None => &patches,
        };
        let solved = self
            .radiosity
            .solve_received(mesh, geometry_ff, received.as_deref())?;
        // Hierarchical radiosity solves on the input polygons and returns its leaves.
        let patches = if solved.hierarchy.is_some() {
            Accelerator::new(solved.mesh.primitives())
        } else {
            patches
        };
        let indirect = IndirectLight::with_geometry(&solved, &self.radiosity, patches);
        let ambient = caustics::WithCaustics::new(&indirect, map.as_ref());
        let radiosity_seconds = t.elapsed().as_secs_f64() - photon_seconds;
        let render = match self
            .tracer
            .render_with_ambient(scene, &geometry, &ambient, control)
        {
            Ok(r) => r,
            Err(c) => *c.partial,
        };
        Ok(CombinedRender {
            render,
            solved,
            radiosity_seconds,
            photons: (
                map.as_ref().map_or(0, |m| m.photons().len() as u64),
                photon_seconds,
            ),
        })
    }
}
