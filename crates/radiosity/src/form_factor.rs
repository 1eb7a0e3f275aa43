//! Form factors `Fᵢⱼ` with visibility: the fraction of the power leaving patch `i` that
//! arrives at patch `j`,
//!
//! ```text
//! Fᵢⱼ = (1/Aᵢ) ∫_{Aᵢ} ∫_{Aⱼ} V(x, y) cos θᵢ cos θⱼ / (π r²) dAⱼ dAᵢ,
//! ```
//!
//! reciprocal (`Aᵢ Fᵢⱼ = Aⱼ Fⱼᵢ`), zero for back-facing and occluded pairs, `Σⱼ Fᵢⱼ = 1` in a
//! closed enclosure (Goral et al. 1984). Three methods behind one switch, [`FormFactorMethod`]:
//!
//! | method | what | error | cost per row |
//! |---|---|---|---|
//! | [`Analytic`](FormFactorMethod::Analytic) | the point-to-polygon contour integral ([`crate::analytic`]) integrated over `i` by a `p × p` Gauss–Legendre rule, times the fraction of `p²` shadow rays between stratified points of `i` and `j` that are unblocked | quadrature: < 10⁻⁴ at `p = 8` for unoccluded pairs, even sharing an edge; visibility: sampled by `p²` rays | O(n p²) contour integrals and rays |
//! | [`Hemicube`](FormFactorMethod::Hemicube) | five z-buffer renders of the patch ids at the patch centre ([`crate::hemicube`]) | cell aliasing, `O(1/R²)` in the row sum, centre-point approximation | O(n) triangles rasterized five times, 3R² cells |
//! | [`RayCast`](FormFactorMethod::RayCast) | `K` cosine-distributed rays from stratified points ([`crate::raycast`]); optionally the entries of emitting patches as for the analytic method (4 × 4) | unbiased, standard deviation ≤ √(Fᵢⱼ(1 − Fᵢⱼ)/K) | K closest-hit rays (+ 16 shadow rays per emitter) |
//!
//! Rows are computed in parallel (feature `parallel`) and each row is a pure function of the
//! mesh, the method and the seed, so the matrix is the same for any thread count. It is stored
//! as a [`CsrMatrix`](https://docs.rs/nalgebra-sparse/0.10/nalgebra_sparse/csr/struct.CsrMatrix.html) (row `i` holds the `Fᵢⱼ`; zeros left out).

use glam::{Vec2, Vec3};
use nalgebra_sparse::{CooMatrix, CsrMatrix};
use strahl_geometry::{Intersect, Ray};

use crate::analytic::polygon_to_polygon;
use crate::hemicube::Hemicube;
use crate::mesh::PatchMesh;
use crate::raycast::{self, patch_point};

/// How form factors are computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FormFactorMethod {
    /// The contour integral over a `points × points` rule on the receiver, times the fraction
    /// of `points²` unblocked shadow rays.
    Analytic {
        /// Points per side of the receiver's quadrature grid (≥ 1).
        points: u32,
    },
    /// A hemicube of `resolution × resolution` cells on its top face.
    Hemicube {
        /// Cells across the top face (even, ≥ 2).
        resolution: u32,
    },
    /// `rays` cosine-distributed rays per patch.
    RayCast {
        /// Rays per patch (≥ 1).
        rays: u32,
        /// Entries toward emitting patches by the contour integral (4 × 4 points) times the
        /// fraction of 16 unblocked shadow rays instead, rays that hit an emitter ignored, and
        /// the emitters' own rows from those entries by reciprocity: a small light gets few
        /// of the `rays`, and its entries carry the direct light.
        exact_emitters: bool,
    },
}

impl FormFactorMethod {
    /// The method's name: `analytic`, `hemicube` or `raycast`.
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            Self::Analytic { .. } => "analytic",
            Self::Hemicube { .. } => "hemicube",
            Self::RayCast { .. } => "raycast",
        }
    }
}

impl Default for FormFactorMethod {
    /// Ray casting with 1024 rays per patch, emitters' entries exact.
    fn default() -> Self {
        Self::RayCast {
            rays: 1024,
            exact_emitters: true,
        }
    }
}

/// Points per side of the analytic rule for emitters' entries in ray casting.
const EMITTER_POINTS: u32 = 4;

/// A receiver's quadrature and visibility points: the centres of a `points × points` grid of
/// the unit square, mapped onto the patch.
struct Grid {
    patch: usize,
    points: u32,
    polygon: Vec<Vec3>,
    us: Vec<Vec2>,
    receivers: Vec<Vec3>,
}

impl Grid {
    fn new(mesh: &PatchMesh, patch: usize, points: u32) -> Self {
        let points = points.max(1);
        let us: Vec<Vec2> = (0..points * points)
            .map(|k| {
                Vec2::new(
                    ((k % points) as f32 + 0.5) / points as f32,
                    ((k / points) as f32 + 0.5) / points as f32,
                )
            })
            .collect();
        let receivers = us.iter().map(|&u| patch_point(mesh, patch, u)).collect();
        Self {
            patch,
            points,
            polygon: mesh.polygon(patch),
            us,
            receivers,
        }
    }
}

/// Form-factor rows of one mesh by one method, on demand ([`FormFactors::row`]) or all at
/// once ([`FormFactors::matrix`]).
pub struct FormFactors<'a> {
    mesh: &'a PatchMesh,
    geometry: &'a dyn Intersect,
    owner: Vec<u32>,
    hemicube: Option<Hemicube>,
    method: FormFactorMethod,
    seed: u64,
    emitting: Vec<bool>,
    emitters: Vec<u32>,
}

impl std::fmt::Debug for FormFactors<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FormFactors")
            .field("patches", &self.mesh.len())
            .field("method", &self.method)
            .field("seed", &self.seed)
            .finish_non_exhaustive()
    }
}

impl<'a> FormFactors<'a> {
    /// Form factors of `mesh` by `method`. `geometry` holds the triangles of
    /// [`PatchMesh::primitives`] (primitive id = index; a `strahl::bvh::Bvh` or a
    /// `PrimitiveList`) for the shadow rays of the analytic method and the rays of ray casting;
    /// the hemicube rasterizes instead. `seed` selects the ray casting's samples.
    #[must_use]
    pub fn new(
        mesh: &'a PatchMesh,
        geometry: &'a dyn Intersect,
        method: FormFactorMethod,
        seed: u64,
    ) -> Self {
        let (_, owner) = mesh.triangles();
        let hemicube =
            matches!(method, FormFactorMethod::Hemicube { .. }).then(|| Hemicube::new(mesh));
        let emitting: Vec<bool> = mesh
            .emission
            .iter()
            .map(|e| e.max_element() > 0.0)
            .collect();
        let emitters = (0..mesh.len() as u32)
            .filter(|&j| emitting[j as usize])
            .collect();
        Self {
            mesh,
            geometry,
            owner,
            hemicube,
            method,
            seed,
            emitting,
            emitters,
        }
    }

    /// The method.
    #[must_use]
    pub fn method(&self) -> FormFactorMethod {
        self.method
    }

    /// Row `i`: `(j, Fᵢⱼ)` in increasing `j`, zeros left out.
    #[must_use]
    pub fn row(&self, i: usize) -> Vec<(u32, f32)> {
        match self.method {
            FormFactorMethod::RayCast {
                rays,
                exact_emitters,
            } => {
                if !exact_emitters {
                    return raycast::row(
                        self.mesh,
                        self.geometry,
                        &self.owner,
                        i,
                        rays,
                        self.seed,
                        None,
                    );
                }
                if self.emitting[i] {
                    return self.emitter_row(i);
                }
                let mut row = raycast::row(
                    self.mesh,
                    self.geometry,
                    &self.owner,
                    i,
                    rays,
                    self.seed,
                    Some(&self.emitting),
                );
                let grid = Grid::new(self.mesh, i, EMITTER_POINTS);
                for &j in &self.emitters {
                    if j as usize != i {
                        let f = self.analytic_entry(&grid, j as usize);
                        if f > 0.0 {
                            row.push((j, f));
                        }
                    }
                }
                row.sort_unstable_by_key(|e| e.0);
                row
            }
            FormFactorMethod::Hemicube { resolution } => {
                let hemicube = self
                    .hemicube
                    .as_ref()
                    .expect("built for the hemicube method");
                hemicube.row(self.mesh, &self.owner, i, resolution)
            }
            FormFactorMethod::Analytic { points } => self.analytic_row(i, points.max(1)),
        }
    }

    fn analytic_row(&self, i: usize, points: u32) -> Vec<(u32, f32)> {
        if self.mesh.patches[i].area <= 0.0 {
            return Vec::new();
        }
        let grid = Grid::new(self.mesh, i, points);
        (0..self.mesh.len())
            .filter(|&j| j != i)
            .filter_map(|j| {
                let f = self.analytic_entry(&grid, j);
                (f > 0.0).then_some((j as u32, f))
            })
            .collect()
    }

    /// The row of emitter `i` from the other patches' exact entries toward it, by
    /// reciprocity: `Fᵢⱼ = Aⱼ Fⱼᵢ / Aᵢ`, so that it agrees with them exactly.
    fn emitter_row(&self, i: usize) -> Vec<(u32, f32)> {
        let ai = self.mesh.patches[i].area;
        if ai <= 0.0 {
            return Vec::new();
        }
        (0..self.mesh.len())
            .filter(|&j| j != i)
            .filter_map(|j| {
                let grid = Grid::new(self.mesh, j, EMITTER_POINTS);
                let f = self.analytic_entry(&grid, i) * self.mesh.patches[j].area / ai;
                (f > 0.0).then_some((j as u32, f))
            })
            .collect()
    }

    /// `Fᵢⱼ` for the receiver of `grid`: the contour integral over a `points × points` rule on
    /// `i`, times the fraction of unblocked shadow rays among the `points²` pairs of stratified
    /// points of `i` and `j` that face each other (the centres if none does).
    fn analytic_entry(&self, grid: &Grid, j: usize) -> f32 {
        let mesh = self.mesh;
        let (pi, pj) = (&mesh.patches[grid.patch], &mesh.patches[j]);
        if pj.area <= 0.0 || pi.area <= 0.0 {
            return 0.0;
        }
        let unoccluded = polygon_to_polygon(&grid.polygon, &mesh.polygon(j), grid.points);
        if unoccluded.is_nan() || unoccluded <= 0.0 {
            return 0.0;
        }
        // Only pairs in front of each other can see each other; the others would be blocked
        // by the patches' own surfaces.
        let (mut pairs, mut visible) = (0_u32, 0_u32);
        for (&p, &u) in grid.receivers.iter().zip(&grid.us) {
            let q = patch_point(mesh, j, u);
            if pi.normal.dot(q - p) <= 0.0 || pj.normal.dot(p - q) <= 0.0 {
                continue;
            }
            pairs += 1;
            let ray = Ray::spawn_between(p, pi.normal, q, pj.normal);
            visible += u32::from(!self.geometry.occluded(&ray));
        }
        if pairs == 0 {
            // No stratified pair faces each other: one ray between the centres, if they do.
            let (p, q) = (pi.centre, pj.centre);
            if pi.normal.dot(q - p) <= 0.0 || pj.normal.dot(p - q) <= 0.0 {
                return 0.0;
            }
            let ray = Ray::spawn_between(p, pi.normal, q, pj.normal);
            return if self.geometry.occluded(&ray) {
                0.0
            } else {
                unoccluded
            };
        }
        unoccluded * visible as f32 / pairs as f32
    }

    /// Every row, in parallel, as a sparse matrix.
    #[must_use]
    pub fn matrix(&self) -> CsrMatrix<f32> {
        let n = self.mesh.len();
        let rows = par_rows(n, |i| self.row(i));
        let mut coo = CooMatrix::new(n, n);
        for (i, row) in rows.iter().enumerate() {
            for &(j, f) in row {
                coo.push(i, j as usize, f);
            }
        }
        CsrMatrix::from(&coo)
    }
}

#[cfg(feature = "parallel")]
fn par_rows(n: usize, f: impl Fn(usize) -> Vec<(u32, f32)> + Sync + Send) -> Vec<Vec<(u32, f32)>> {
    use rayon::prelude::*;
    (0..n).into_par_iter().map(f).collect()
}

#[cfg(not(feature = "parallel"))]
fn par_rows(n: usize, f: impl Fn(usize) -> Vec<(u32, f32)>) -> Vec<Vec<(u32, f32)>> {
    (0..n).map(f).collect()
}

/// `A ⊙ F`: row `i` scaled by `areas[i]` (the symmetric matrix of a reciprocal `F`).
fn area_weighted(f: &CsrMatrix<f32>, areas: &[f32]) -> CsrMatrix<f32> {
    let mut w = f.clone();
    for (i, mut row) in w.row_iter_mut().enumerate() {
        row.values_mut().iter_mut().for_each(|v| *v *= areas[i]);
    }
    w
}

/// Reciprocity enforced by inverse-variance averaging of the two estimates of the symmetric
/// `Gᵢⱼ = AᵢFᵢⱼ = AⱼFⱼᵢ`: a ray-cast row estimates `AᵢFᵢⱼ` with variance ∝ `Aᵢ Gᵢⱼ / K`, so
/// weighting by `1/Aᵢ` and `1/Aⱼ` gives
///
/// ```text
/// G = AᵢAⱼ (Fᵢⱼ + Fⱼᵢ) / (Aᵢ + Aⱼ),   Fᵢⱼ ← G / Aᵢ = Aⱼ (Fᵢⱼ + Fⱼᵢ) / (Aᵢ + Aⱼ),
/// ```
///
/// the plain mean `(Fᵢⱼ + Fⱼᵢ)/2` for equal areas, unchanged for a pair that is reciprocal
/// already, and — unlike `(AᵢFᵢⱼ + AⱼFⱼᵢ)/(2Aᵢ)` — never amplifying the noise of a large
/// patch's row into a tiny patch's. Rows of zero-area patches become zero.
///
/// A form factor cannot exceed 1, but the average can where a tiny patch faces a large one
/// closely (`Fᵢⱼ ≈ 1`) and the large one's noisy estimate `Fⱼᵢ` is above its true `Aᵢ/Aⱼ`:
/// such a pair is scaled down together until the larger of `Fᵢⱼ`, `Fⱼᵢ` is 1, which keeps it
/// reciprocal (a real asset, a tessellated sphere standing on a floor, met this).
///
/// # Panics
/// If `areas.len()` is not the matrix's size.
#[must_use]
pub fn enforce_reciprocity(f: &CsrMatrix<f32>, areas: &[f32]) -> CsrMatrix<f32> {
    assert_eq!(areas.len(), f.nrows(), "one area per row");
    let mut s = f + &f.transpose();
    for (i, mut row) in s.row_iter_mut().enumerate() {
        let ai = areas[i];
        let (cols, values) = row.cols_and_values_mut();
        for (&j, v) in cols.iter().zip(values) {
            let sum = ai + areas[j];
            *v = if ai > 0.0 && sum > 0.0 {
                let f = *v * areas[j] / sum;
                let larger = *v * ai.max(areas[j]) / sum;
                if larger > 1.0 { f / larger } else { f }
            } else {
                0.0
            };
        }
    }
    s
}

/// How far `F` is from reciprocal: `Σᵢⱼ |AᵢFᵢⱼ − AⱼFⱼᵢ| / Σᵢⱼ AᵢFᵢⱼ` (0 when reciprocal).
///
/// # Panics
/// If `areas.len()` is not the matrix's size.
#[must_use]
pub fn reciprocity_error(f: &CsrMatrix<f32>, areas: &[f32]) -> f64 {
    assert_eq!(areas.len(), f.nrows(), "one area per row");
    let w = area_weighted(f, areas);
    let d = &w - &w.transpose();
    let total: f64 = w.values().iter().map(|&v| f64::from(v)).sum();
    let diff: f64 = d.values().iter().map(|&v| f64::from(v).abs()).sum();
    if total > 0.0 { diff / total } else { 0.0 }
}

/// The row sums `Σⱼ Fᵢⱼ`.
#[must_use]
pub fn row_sums(f: &CsrMatrix<f32>) -> Vec<f32> {
    f.row_iter().map(|r| r.values().iter().sum()).collect()
}
