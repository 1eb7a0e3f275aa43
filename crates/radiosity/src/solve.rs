//! Iterative solution of the discrete radiosity equation.
//!
//! For `n` planar diffuse patches with areas `Aᵢ` (m²), reflectance `ρᵢ` and
//! emitted radiant exitance `Eᵢ` (W/m²), the radiosity `Bᵢ` (W/m²) satisfies,
//! independently in each RGB channel, the equation of Goral, Torrance,
//! Greenberg and Battaile (1984, "Modeling the interaction of light between
//! diffuse surfaces", SIGGRAPH '84):
//!
//! ```text
//! Bᵢ = Eᵢ + ρᵢ Σⱼ Fᵢⱼ Bⱼ        ⇔        (I − diag ρ · F) B = E
//! ```
//!
//! `Fᵢⱼ` is the form factor from `i` to `j`: the fraction of the power leaving
//! `i` that arrives at `j`, which is also the weight with which `i` *gathers*
//! `Bⱼ`. Form factors obey reciprocity `Aᵢ Fᵢⱼ = Aⱼ Fⱼᵢ` and `Σⱼ Fᵢⱼ ≤ 1`, with
//! equality for a closed enclosure. With `0 ≤ ρᵢ < 1` the iteration matrix
//! `diag ρ · F` has `‖·‖∞ ≤ maxᵢ ρᵢ < 1`, so the Neumann series
//! `B = Σₖ (diag ρ · F)ᵏ E` converges and so do the three solvers below.
//!
//! # Residual
//!
//! The convergence measure is the relative, area-weighted (power) residual
//!
//! ```text
//! r(B) = Σᵢ Aᵢ ‖Eᵢ + ρᵢ Σⱼ Fᵢⱼ Bⱼ − Bᵢ‖₁  /  Σᵢ Aᵢ ‖Eᵢ‖₁
//! ```
//!
//! where `‖·‖₁` sums the three channels. Numerator and denominator are powers
//! (W), so `r` and [`Settings::tolerance`] are unitless. Patches of zero area
//! carry no power and have no weight in `r`. If `F` is reciprocal with row sums
//! `≤ 1`, the error obeys `Σᵢ Aᵢ‖Bᵢ − Bᵢ*‖₁ ≤ r · Σᵢ Aᵢ‖Eᵢ‖₁ / (1 − ρ_max)`,
//! because `‖diag ρ · F x‖_A ≤ ρ_max ‖x‖_A` in that norm.
//!
//! # Solvers
//!
//! * [`Solver::Jacobi`]: `B⁽ᵏ⁺¹⁾ = E + ρ ⊙ F B⁽ᵏ⁾`, from `B⁽⁰⁾ = E`.
//! * [`Solver::GaussSeidel`]: the same sweep done in place, so that row `i`
//!   gathers the values of rows `j < i` that were already updated in this sweep.
//! * [`Solver::Progressive`]: progressive refinement (Cohen, Chen, Wallace and
//!   Greenberg 1988, "A progressive refinement approach to fast radiosity image
//!   generation", SIGGRAPH '88), which Gortler, Cohen and Slusallek (1994,
//!   "Radiosity and relaxation methods", IEEE CG&A 14(6)) identified as
//!   Southwell iteration (Southwell 1940, "Relaxation Methods in Engineering
//!   Science"): always relax the equation with the largest residual. See
//!   [`shoot`], which also runs it with form-factor rows computed on demand.
//!
//! A diagonal entry `Fᵢᵢ` (a concave patch) is allowed; Jacobi and Gauss–Seidel
//! then solve row `i` for `Bᵢ`, dividing by `1 − ρᵢ Fᵢᵢ`, which is the
//! classical form of both methods and equals the formulas above when `Fᵢᵢ = 0`.
//! All accumulation is done in `f64`; results are rounded to `f32`.

use std::time::Instant;

use glam::{DVec3, Vec3};
use nalgebra_sparse::CsrMatrix;

#[path = "shoot.rs"]
mod shoot;

pub use shoot::shoot;

/// The radiosity system `Bᵢ = Eᵢ + ρᵢ Σⱼ Fᵢⱼ Bⱼ` per RGB channel.
///
/// The number of patches `n` is `areas.len()`; every other field must match it.
#[derive(Clone, Copy, Debug)]
pub struct System<'a> {
    /// `n × n`; row `i` holds the gathering form factors `Fᵢⱼ ∈ [0, 1]` (no
    /// diagonal for planar patches), column indices sorted as [`CsrMatrix`](https://docs.rs/nalgebra-sparse/0.10/nalgebra_sparse/csr/struct.CsrMatrix.html) keeps them.
    pub form_factors: &'a CsrMatrix<f32>,
    /// Patch areas `Aᵢ ≥ 0` (m²).
    pub areas: &'a [f32],
    /// Diffuse reflectance `ρᵢ`, each channel in `[0, 1)`.
    pub reflectance: &'a [Vec3],
    /// Emitted radiant exitance `Eᵢ ≥ 0` (W/m²).
    pub emission: &'a [Vec3],
}

/// The iterative method used by [`solve`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Solver {
    /// Simultaneous gathering sweeps: `B⁽ᵏ⁺¹⁾ = E + ρ ⊙ F B⁽ᵏ⁾`.
    Jacobi,
    /// In-place gathering sweeps in patch order.
    GaussSeidel,
    /// Progressive refinement (Southwell iteration): one shot per iteration.
    Progressive,
}

/// How [`solve`] and [`shoot`] iterate and when they stop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// The method; [`shoot`] ignores it and always refines progressively.
    pub solver: Solver,
    /// Stop once the relative residual (Jacobi, Gauss–Seidel) or the unshot
    /// power fraction (progressive) is `≤ tolerance`. Unitless, `≥ 0`.
    pub tolerance: f32,
    /// Stop after this many sweeps (or shots) even if not converged.
    pub max_iterations: u32,
}

/// The state after one iteration; iteration `0` is the starting guess `B = E`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Iteration {
    /// Sweeps (Jacobi, Gauss–Seidel) or shots (progressive) done so far.
    pub iteration: u32,
    /// The relative residual `r(B)` of the module docs for Jacobi and
    /// Gauss–Seidel. For progressive refinement it is the unshot fraction, as
    /// in [`Iteration::unshot`]; [`shoot`] tells why and how it bounds `r`.
    pub residual: f32,
    /// The unshot power fraction `Σᵢ Aᵢ‖ΔBᵢ‖₁ / Σᵢ Aᵢ‖Eᵢ‖₁` of progressive
    /// refinement. The gathering solvers shoot nothing; for them it repeats `residual`.
    pub unshot: f32,
    /// Form-factor entries read so far to produce this iterate, a measure of
    /// work: `k · nnz` after `k` sweeps, the summed shooter row lengths after
    /// `k` shots. Entries read only to evaluate the residual are not counted.
    pub entries: u64,
    /// Seconds from the start of the call to the end of this iteration.
    pub seconds: f64,
}

/// The result of [`solve`] or [`shoot`].
#[derive(Clone, Debug, PartialEq)]
pub struct Solution {
    /// Radiosity `Bᵢ` (W/m²) per patch.
    pub radiosity: Vec<Vec3>,
    /// The ambient term of Cohen et al. (1988) for the power not yet shot,
    /// `R ⊙ Σᵢ ΔBᵢ Aᵢ / Σᵢ Aᵢ` with `R = 1 / (1 − ρ_avg)` and
    /// `ρ_avg = Σᵢ ρᵢ Aᵢ / Σᵢ Aᵢ` per channel. Zero for the gathering solvers.
    pub ambient: Vec3,
    /// One entry per iteration, starting with iteration 0.
    pub history: Vec<Iteration>,
    /// Whether the tolerance was met (else `max_iterations` was reached or
    /// the residual stopped being finite: the iteration diverged).
    pub converged: bool,
}

impl Solution {
    /// The radiosity to display for patch `i`: `Bᵢ + ρᵢ ⊙ ambient`, the
    /// estimate of Cohen et al. (1988) that adds the reflected share of the
    /// unshot power. Equals `Bᵢ` for the gathering solvers.
    ///
    /// # Panics
    /// If `i` is out of range of `self.radiosity` or `reflectance`.
    #[must_use]
    pub fn display(&self, i: usize, reflectance: &[Vec3]) -> Vec3 {
        self.radiosity[i] + reflectance[i] * self.ambient
    }
}

/// A source of form-factor rows for [`shoot`]: `row(i, out)` pushes the
/// pairs `(j, Fᵢⱼ)` of row `i` onto `out`, which it is handed empty.
pub type RowFn<'a> = dyn FnMut(usize, &mut Vec<(u32, f32)>) + 'a;

/// A form-factor row: pairs `(j, Fᵢⱼ)`.
type Row = Vec<(u32, f32)>;

/// Why a system cannot be solved.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SolveError {
    /// A reflectance channel is negative, `≥ 1` or not finite.
    #[error("patch {patch}: reflectance {value} must be finite and in [0, 1) in every channel")]
    Reflectance {
        /// The patch.
        patch: usize,
        /// Its reflectance.
        value: Vec3,
    },
    /// An emission channel is negative or not finite.
    #[error("patch {patch}: emission {value} must be finite and non-negative")]
    Emission {
        /// The patch.
        patch: usize,
        /// Its emission.
        value: Vec3,
    },
    /// An area is negative or not finite.
    #[error("patch {patch}: area {value} must be finite and non-negative")]
    Area {
        /// The patch.
        patch: usize,
        /// Its area.
        value: f32,
    },
    /// A form factor is negative, greater than one or not finite.
    #[error("form factor F[{row}][{col}] = {value} must be finite and in [0, 1]")]
    FormFactor {
        /// The row `i` of `Fᵢⱼ`.
        row: usize,
        /// The column `j` of `Fᵢⱼ`.
        col: usize,
        /// The form factor.
        value: f32,
    },
    /// A row given to [`shoot`] names a patch that does not exist.
    #[error("form-factor row {row} names patch {col}, but there are {patches} patches")]
    Column {
        /// The row.
        row: usize,
        /// The patch it names.
        col: usize,
        /// The number of patches.
        patches: usize,
    },
    /// A field does not have one entry per patch.
    #[error("{field} has length {got}, expected {expected}")]
    Length {
        /// The field.
        field: &'static str,
        /// The number of patches (`areas.len()`).
        expected: usize,
        /// The field's length.
        got: usize,
    },
    /// More patches than `u32` indices can name.
    #[error("{0} patches exceed the u32 patch indices")]
    TooManyPatches(usize),
    /// The tolerance is negative or NaN.
    #[error("tolerance {0} must be non-negative")]
    Tolerance(f32),
}

impl System<'_> {
    /// The relative residual `r(B)` of the module docs for `radiosity` (`0`
    /// if nothing is emitted and `B` solves the system, else `+∞` then).
    ///
    /// # Panics
    /// If the lengths of the fields and of `radiosity` differ.
    #[must_use]
    pub fn residual(&self, radiosity: &[Vec3]) -> f32 {
        let p = Patches::new(self.areas, self.reflectance, self.emission);
        let b: Vec<DVec3> = radiosity.iter().map(|v| v.as_dvec3()).collect();
        let sum = jacobi_product(self.form_factors, &p, &b, &mut vec![DVec3::ZERO; b.len()]);
        if sum == 0.0 {
            0.0
        } else {
            (sum / p.power) as f32
        }
    }

    fn validate(&self, settings: &Settings) -> Result<(), SolveError> {
        validate_patches(self.areas, self.reflectance, self.emission, settings)?;
        let (n, f) = (self.areas.len(), self.form_factors);
        same_len("form_factors rows", n, f.nrows())?;
        same_len("form_factors columns", n, f.ncols())?;
        match f.triplet_iter().find(|(_, _, v)| !(0.0..=1.0).contains(*v)) {
            Some((row, col, &value)) => Err(SolveError::FormFactor { row, col, value }),
            None => Ok(()),
        }
    }
}

/// Solves `system` with the method of `settings` (see the [module docs](self)).
///
/// If nothing is emitted (`Σᵢ Aᵢ‖Eᵢ‖₁ = 0`) it returns `B = E` at once, which is
/// zero except on emitting patches of zero area, and reports convergence.
///
/// # Complexity
/// `O(nnz)` time per Jacobi or Gauss–Seidel sweep (plus `O(nnz / 2)` for the
/// Gauss–Seidel residual), `O(n + row length)` per shot; `O(n)` memory.
///
/// # Errors
/// [`SolveError`] if a field has the wrong length or an invalid value.
///
/// # Example
/// Two facing patches, one lit, each seeing half of the other:
/// ```
/// use glam::Vec3;
/// use nalgebra_sparse::{CooMatrix, CsrMatrix};
/// use strahl_radiosity::solve::{solve, Settings, Solver, System};
///
/// let coo = CooMatrix::try_from_triplets(2, 2, vec![0, 1], vec![1, 0], vec![0.5, 0.5]).unwrap();
/// let system = System {
///     form_factors: &CsrMatrix::from(&coo),
///     areas: &[1.0, 1.0],
///     reflectance: &[Vec3::splat(0.5); 2],
///     emission: &[Vec3::ONE, Vec3::ZERO],
/// };
/// let settings = Settings { solver: Solver::GaussSeidel, tolerance: 1e-6, max_iterations: 100 };
/// let solution = solve(&system, &settings).unwrap();
/// // B₀ = 1 + ¼ B₁ and B₁ = ¼ B₀, so B₀ = 16/15 and B₁ = 4/15.
/// assert!(solution.converged);
/// assert!((solution.radiosity[1] - Vec3::splat(4.0 / 15.0)).abs().max_element() < 1e-5);
/// ```
#[must_use = "the solution is the only result"]
pub fn solve(system: &System<'_>, settings: &Settings) -> Result<Solution, SolveError> {
    let run = Run::new(settings);
    system.validate(settings)?;
    let p = Patches::new(system.areas, system.reflectance, system.emission);
    if p.power == 0.0 {
        return Ok(run.nothing_emitted(&p));
    }
    let f = system.form_factors;
    Ok(match settings.solver {
        Solver::Jacobi => gather(f, &p, run, false),
        Solver::GaussSeidel => gather(f, &p, run, true),
        Solver::Progressive => {
            let mut row = |i: usize, out: &mut Vec<(u32, f32)>| {
                let r = f.row(i);
                // `validate` checked n ≤ u32::MAX, so the cast is lossless.
                let cols = r.col_indices().iter().map(|&j| j as u32);
                out.extend(cols.zip(r.values().iter().copied()));
            };
            shoot::progressive(&p, run, &mut row)?
        }
    })
}

/// The patch data in `f64`, and the emitted power `Σᵢ Aᵢ ‖Eᵢ‖₁`.
struct Patches {
    area: Vec<f64>,
    rho: Vec<DVec3>,
    emission: Vec<DVec3>,
    power: f64,
}

impl Patches {
    fn new(areas: &[f32], reflectance: &[Vec3], emission: &[Vec3]) -> Self {
        let area: Vec<f64> = areas.iter().map(|&a| f64::from(a)).collect();
        let emission: Vec<DVec3> = emission.iter().map(|e| e.as_dvec3()).collect();
        let power = area
            .iter()
            .zip(&emission)
            .map(|(a, e)| a * e.element_sum())
            .sum();
        let rho = reflectance.iter().map(|r| r.as_dvec3()).collect();
        Self {
            area,
            rho,
            emission,
            power,
        }
    }
}

fn same_len(field: &'static str, expected: usize, got: usize) -> Result<(), SolveError> {
    let error = SolveError::Length {
        field,
        expected,
        got,
    };
    if got == expected { Ok(()) } else { Err(error) }
}

fn validate_patches(
    areas: &[f32],
    reflectance: &[Vec3],
    emission: &[Vec3],
    settings: &Settings,
) -> Result<(), SolveError> {
    let n = areas.len();
    if u32::try_from(n).is_err() {
        return Err(SolveError::TooManyPatches(n));
    }
    same_len("reflectance", n, reflectance.len())?;
    same_len("emission", n, emission.len())?;
    let non_negative = |v: Vec3| v.is_finite() && v.cmpge(Vec3::ZERO).all();
    let reflectance_ok = |r: Vec3| non_negative(r) && r.cmplt(Vec3::ONE).all();
    if let Some(patch) = areas.iter().position(|&a| !(a.is_finite() && a >= 0.0)) {
        Err(SolveError::Area {
            patch,
            value: areas[patch],
        })
    } else if let Some(patch) = reflectance.iter().position(|&r| !reflectance_ok(r)) {
        Err(SolveError::Reflectance {
            patch,
            value: reflectance[patch],
        })
    } else if let Some(patch) = emission.iter().position(|&e| !non_negative(e)) {
        Err(SolveError::Emission {
            patch,
            value: emission[patch],
        })
    } else if settings.tolerance.is_nan() || settings.tolerance < 0.0 {
        Err(SolveError::Tolerance(settings.tolerance))
    } else {
        Ok(())
    }
}

/// The bookkeeping that every solver shares.
struct Run<'s> {
    settings: &'s Settings,
    start: Instant,
    history: Vec<Iteration>,
    /// Form-factor entries read so far (see [`Iteration::entries`]).
    entries: u64,
}

impl<'s> Run<'s> {
    fn new(settings: &'s Settings) -> Self {
        let (start, history) = (Instant::now(), Vec::new());
        Self {
            settings,
            start,
            history,
            entries: 0,
        }
    }

    /// Records the next iteration, with relative residual `rel`, and says
    /// whether to stop: `Some(converged)` once `rel ≤ tolerance`, `rel` is
    /// not finite (diverged) or `max_iterations` is reached.
    fn record(&mut self, rel: f64) -> Option<bool> {
        let iteration = u32::try_from(self.history.len()).unwrap_or(u32::MAX);
        let (residual, entries) = (rel as f32, self.entries);
        let (unshot, seconds) = (residual, self.start.elapsed().as_secs_f64());
        let it = Iteration {
            iteration,
            residual,
            unshot,
            entries,
            seconds,
        };
        self.history.push(it);
        if residual <= self.settings.tolerance {
            Some(true)
        } else if !residual.is_finite() || iteration >= self.settings.max_iterations {
            Some(false)
        } else {
            None
        }
    }

    fn finish(self, b: &[DVec3], ambient: DVec3, converged: bool) -> Solution {
        Solution {
            radiosity: b.iter().map(|v| v.as_vec3()).collect(),
            ambient: ambient.as_vec3(),
            history: self.history,
            converged,
        }
    }

    fn nothing_emitted(mut self, p: &Patches) -> Solution {
        let _ = self.record(0.0);
        self.finish(&p.emission, DVec3::ZERO, true)
    }
}

/// One Jacobi product: writes the Jacobi update of `b` into `next` and returns
/// the unnormalised residual `Σᵢ Aᵢ ‖Eᵢ + ρᵢ (F b)ᵢ − bᵢ‖₁` of `b`, which the
/// same pass over `F` yields for free.
fn jacobi_product(f: &CsrMatrix<f32>, p: &Patches, b: &[DVec3], next: &mut [DVec3]) -> f64 {
    let mut residual = 0.0;
    for (i, row) in f.row_iter().enumerate() {
        let (mut gathered, mut diagonal) = (DVec3::ZERO, 0.0);
        for (&j, &fij) in row.col_indices().iter().zip(row.values()) {
            gathered += b[j] * f64::from(fij);
            diagonal = if j == i { f64::from(fij) } else { diagonal };
        }
        let full = p.emission[i] + p.rho[i] * gathered;
        residual += p.area[i] * (full - b[i]).abs().element_sum();
        let self_term = p.rho[i] * diagonal;
        next[i] = (full - self_term * b[i]) / (DVec3::ONE - self_term);
    }
    residual
}

/// Jacobi (`in_place = false`) or Gauss–Seidel from `B⁽⁰⁾ = E`.
fn gather(f: &CsrMatrix<f32>, p: &Patches, mut run: Run<'_>, in_place: bool) -> Solution {
    let mut b = p.emission.clone();
    let mut scratch = vec![DVec3::ZERO; b.len()];
    let mut residual = jacobi_product(f, p, &b, &mut scratch);
    let converged = loop {
        if let Some(converged) = run.record(residual / p.power) {
            break converged;
        }
        run.entries += f.nnz() as u64;
        residual = if in_place {
            gauss_seidel(f, p, &mut b, &mut scratch)
        } else {
            std::mem::swap(&mut b, &mut scratch);
            // The product that yields the residual of the new `b` is also the next sweep.
            jacobi_product(f, p, &b, &mut scratch)
        };
    };
    run.finish(&b, DVec3::ZERO, converged)
}

/// One in-place Gauss–Seidel sweep over `b`; returns the unnormalised
/// residual of the result. Row `i` was solved with the new values of `j < i`
/// and the old ones of `j > i`, so with `δ = B_new − B_old` its residual is
/// `ρᵢ Σ_{j>i} Fᵢⱼ δⱼ`: measuring it reads only the strictly upper triangle.
fn gauss_seidel(f: &CsrMatrix<f32>, p: &Patches, b: &mut [DVec3], delta: &mut [DVec3]) -> f64 {
    for (i, row) in f.row_iter().enumerate() {
        let (mut gathered, mut diagonal) = (DVec3::ZERO, 0.0);
        for (&j, &fij) in row.col_indices().iter().zip(row.values()) {
            if j == i {
                diagonal = f64::from(fij);
            } else {
                gathered += b[j] * f64::from(fij);
            }
        }
        let new = (p.emission[i] + p.rho[i] * gathered) / (DVec3::ONE - p.rho[i] * diagonal);
        delta[i] = new - b[i];
        b[i] = new;
    }
    let mut residual = 0.0;
    for (i, row) in f.row_iter().enumerate() {
        let (cols, values) = (row.col_indices(), row.values());
        let first = cols.partition_point(|&j| j <= i);
        let upper: DVec3 = (cols[first..].iter().zip(&values[first..]))
            .map(|(&j, &fij)| delta[j] * f64::from(fij))
            .sum();
        residual += p.area[i] * (p.rho[i] * upper).abs().element_sum();
    }
    residual
}

#[cfg(test)]
#[path = "solve_tests.rs"]
mod tests;
