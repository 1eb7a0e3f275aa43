//! [`Radiosity`]: meshing, form factors and a solver as one configuration.

use std::time::Instant;

use glam::Vec3;
use nalgebra_sparse::CsrMatrix;
use strahl_geometry::Intersect;
use strahl_scene::{Scene, Unlit};

use crate::RadiosityError;
use crate::form_factor::{FormFactorMethod, FormFactors, enforce_reciprocity};
use crate::hierarchy::{self, Gathered, Hierarchical, Stats};
use crate::mesh::{Meshing, PatchMesh};
use crate::solve::{Settings, Solution, Solver, System, shoot, solve};

/// The radiosity method's configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Radiosity {
    /// How finely surfaces are cut into patches.
    pub meshing: Meshing,
    /// How form factors are computed.
    pub form_factors: FormFactorMethod,
    /// Whether to enforce `Aᵢ Fᵢⱼ = Aⱼ Fⱼᵢ` by averaging ([`enforce_reciprocity`]). This needs
    /// the whole matrix, so progressive refinement then shoots from the computed matrix; without
    /// it, progressive refinement computes each shooter's row on demand (once) and never the
    /// rest. Shooting distributes `Aᵢ ΔBᵢ Fᵢⱼ` to `j`, gathering reads `Fᵢⱼ Bⱼ`: the two solve
    /// the same system only for a reciprocal matrix, so with noisy (ray-cast) rows and no
    /// enforcement they differ by the rows' noise.
    pub reciprocity: bool,
    /// The solver, its tolerance and iteration limit.
    pub settings: Settings,
    /// The seed of the ray-cast form factors (and of hierarchical radiosity's shadow rays).
    pub seed: u64,
    /// Hierarchical radiosity instead of a uniform mesh ([`crate::hierarchy`]): `meshing`,
    /// `form_factors`, `reciprocity` and the `solver` of `settings` are then not used (the
    /// input polygons are the scene's faces, the links' form factors analytic with ray-cast
    /// visibility, the solve Gauss–Seidel to `settings`' tolerance in every pass).
    pub hierarchical: Option<Hierarchical>,
}

impl Default for Radiosity {
    /// About 2000 patches whatever the scene's unit ([`Meshing::default`]), ray-cast form
    /// factors with 1024 rays per patch ([`FormFactorMethod::default`]), reciprocity enforced,
    /// Gauss–Seidel to a relative residual of 10⁻⁴ in at most 200 sweeps, seed 0. The
    /// command-line tool's `--pipeline radiosity` has the same defaults.
    fn default() -> Self {
        Self {
            meshing: Meshing::default(),
            form_factors: FormFactorMethod::default(),
            reciprocity: true,
            settings: Settings {
                solver: Solver::GaussSeidel,
                tolerance: 1e-4,
                max_iterations: 200,
            },
            seed: 0,
            hierarchical: None,
        }
    }
}

/// A solved scene.
#[derive(Clone, Debug)]
pub struct Solved {
    /// The patches.
    pub mesh: PatchMesh,
    /// The radiosities and the residual history.
    pub solution: Solution,
    /// The form-factor matrix (`None` for progressive refinement, which computes only the
    /// shooters' rows).
    pub form_factors: Option<CsrMatrix<f32>>,
    /// Form-factor rows computed (all of them, except for progressive refinement on demand;
    /// none for hierarchical radiosity, whose links are counted in [`Solved::hierarchy`]).
    pub rows_computed: usize,
    /// Seconds spent on form factors (for hierarchical radiosity: on everything but the
    /// solves, i.e. refinement, links and the display mesh).
    pub form_factor_seconds: f64,
    /// Seconds spent solving (for progressive refinement, shooting minus its form factors).
    pub solve_seconds: f64,
    /// For hierarchical radiosity, the hierarchy's size and passes.
    pub hierarchy: Option<Stats>,
    /// For hierarchical radiosity, the final gather at the mesh's vertices: the radiosity
    /// shown, and the indirect light of radiosity + ray tracing (without it, that is computed
    /// from the form-factor matrix).
    pub vertices: Option<Gathered>,
    /// Set when no patch emits ([`Scene::unlit`] with
    /// [`LightUse::Emitters`](strahl_scene::LightUse::Emitters)): every
    /// radiosity is 0 and the image is black but for the background.
    pub unlit: Option<Unlit>,
}

impl Radiosity {
    /// Meshes `scene` ([`PatchMesh::new`]); for hierarchical radiosity, its input polygons
    /// ([`PatchMesh::faces`]).
    ///
    /// # Errors
    /// As [`PatchMesh::new`].
    pub fn mesh(&self, scene: &Scene) -> Result<PatchMesh, RadiosityError> {
        match &self.hierarchical {
            Some(h) => {
                let edge = if h.base == 0 {
                    f32::INFINITY
                } else {
                    Meshing::PatchCount(h.base).max_edge(scene)
                };
                PatchMesh::faces(scene, edge, h.contact_lines)
            }
            None => PatchMesh::new(scene, &self.meshing),
        }
    }

    /// Computes form factors over `geometry` (the triangles of [`PatchMesh::primitives`]) and
    /// solves.
    ///
    /// # Errors
    /// [`RadiosityError::Solve`] when the solver rejects the system.
    pub fn solve(
        &self,
        mesh: PatchMesh,
        geometry: &dyn Intersect,
    ) -> Result<Solved, RadiosityError> {
        self.solve_received(mesh, geometry, None)
    }

    /// [`Radiosity::solve`] with irradiance `received` by each patch from outside the
    /// patches' exchange (light of point lights, the environment or caustics, which a photon
    /// pass found): patch i then leaves with
    ///
    /// ```text
    /// Bᵢ = Eᵢ + ρᵢ (Hᵢ + Σⱼ Fᵢⱼ Bⱼ),
    /// ```
    ///
    /// solved as emission Eᵢ + ρᵢ Hᵢ; the form factors, and the mesh's emission in the
    /// solution, are the patches' own. Hierarchical radiosity (uniform emission per input
    /// polygon) does not take it.
    ///
    /// # Errors
    /// As [`Radiosity::solve`]; [`RadiosityError::Meshing`] if `received` is not one value
    /// per patch, or the solution is hierarchical.
    pub fn solve_received(
        &self,
        mesh: PatchMesh,
        geometry: &dyn Intersect,
        received: Option<&[Vec3]>,
    ) -> Result<Solved, RadiosityError> {
        if let Some(h) = received {
            if h.len() != mesh.len() || self.hierarchical.is_some() {
                return Err(RadiosityError::Meshing(format!(
                    "received irradiance: {} values for {} patches{}",
                    h.len(),
                    mesh.len(),
                    if self.hierarchical.is_some() {
                        ", and hierarchical radiosity takes none"
                    } else {
                        ""
                    }
                )));
            }
        }
        let emission: Vec<Vec3> = match received {
            Some(h) => mesh
                .emission
                .iter()
                .zip(&mesh.reflectance)
                .zip(h)
                .map(|((e, rho), h)| *e + *rho * *h)
                .collect(),
            None => mesh.emission.clone(),
        };
        let unlit = if emission.iter().any(|e| e.max_element() > 0.0) {
            None
        } else {
            unlit(&mesh)
        };
        if let Some(h) = &self.hierarchical {
            let t = Instant::now();
            let solved = hierarchy::solve(&mesh, geometry, h, &self.settings, self.seed)?;
            let seconds = t.elapsed().as_secs_f64();
            let solve_seconds: f64 = solved.stats.passes.iter().map(|p| p.solve_seconds).sum();
            return Ok(Solved {
                rows_computed: 0,
                mesh: solved.mesh,
                solution: solved.solution,
                form_factors: None,
                form_factor_seconds: seconds - solve_seconds,
                solve_seconds,
                hierarchy: Some(solved.stats),
                vertices: Some(solved.vertices),
                unlit,
            });
        }
        let ff = FormFactors::new(&mesh, geometry, self.form_factors, self.seed);
        let areas: Vec<f32> = mesh.patches.iter().map(|p| p.area).collect();
        if self.settings.solver == Solver::Progressive && !self.reciprocity {
            let t = Instant::now();
            let (mut ff_seconds, mut rows) = (0.0, 0);
            // A patch may shoot again later: its row is computed once.
            let mut cache: Vec<Option<Vec<(u32, f32)>>> = vec![None; mesh.len()];
            let solution = shoot(
                &areas,
                &mesh.reflectance,
                &emission,
                &self.settings,
                &mut |i, out: &mut Vec<(u32, f32)>| {
                    let t = Instant::now();
                    let row = cache[i].get_or_insert_with(|| {
                        rows += 1;
                        ff.row(i)
                    });
                    out.clear();
                    out.extend_from_slice(row);
                    ff_seconds += t.elapsed().as_secs_f64();
                },
            )?;
            let total = t.elapsed().as_secs_f64();
            drop(ff);
            return Ok(Solved {
                mesh,
                solution,
                form_factors: None,
                rows_computed: rows,
                form_factor_seconds: ff_seconds,
                solve_seconds: total - ff_seconds,
                hierarchy: None,
                vertices: None,
                unlit,
            });
        }
        let t = Instant::now();
        let mut matrix = ff.matrix();
        if self.reciprocity {
            matrix = enforce_reciprocity(&matrix, &areas);
        }
        let ff_seconds = t.elapsed().as_secs_f64();
        drop(ff);
        let t = Instant::now();
        let solution = solve(
            &System {
                form_factors: &matrix,
                areas: &areas,
                reflectance: &mesh.reflectance,
                emission: &emission,
            },
            &self.settings,
        )?;
        let solve_seconds = t.elapsed().as_secs_f64();
        Ok(Solved {
            rows_computed: mesh.len(),
            mesh,
            solution,
            form_factors: Some(matrix),
            form_factor_seconds: ff_seconds,
            solve_seconds,
            hierarchy: None,
            vertices: None,
            unlit,
        })
    }
}

/// Why `mesh` will solve to black, if it will: no patch emits.
fn unlit(mesh: &PatchMesh) -> Option<Unlit> {
    if mesh.emission.iter().any(|e| e.max_element() > 0.0) {
        None
    } else if mesh.point_lights > 0 {
        Some(Unlit::PointLightsOnly {
            count: mesh.point_lights,
        })
    } else {
        Some(Unlit::NoLight)
    }
}

impl Solved {
    /// The radiosity shown for patch `i`: `Bᵢ`, plus `ρᵢ` times the ambient term of
    /// progressive refinement (zero for the other solvers).
    #[must_use]
    pub fn display_radiosity(&self) -> Vec<Vec3> {
        (0..self.mesh.len())
            .map(|i| self.solution.display(i, &self.mesh.reflectance))
            .collect()
    }

    /// The radiance `L = B/π` at each vertex of the mesh, as shown: the final gather's
    /// ([`Solved::vertices`]), else the area-weighted mean of the vertex's patches
    /// ([`PatchMesh::vertex_values`]).
    #[must_use]
    pub fn vertex_radiance(&self) -> Vec<Vec3> {
        match &self.vertices {
            Some(g) => g
                .radiosity
                .iter()
                .map(|b| *b / std::f32::consts::PI)
                .collect(),
            None => self.mesh.vertex_values(&self.radiance()),
        }
    }

    /// The radiance `L = B/π` of each patch (Lambertian), as shown.
    #[must_use]
    pub fn radiance(&self) -> Vec<Vec3> {
        self.display_radiosity()
            .into_iter()
            .map(|b| b / std::f32::consts::PI)
            .collect()
    }
}
