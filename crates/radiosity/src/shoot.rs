//! Progressive refinement ("shooting", Cohen, Chen, Wallace and Greenberg 1988): Southwell
//! iteration on the radiosity system, one shooter's row at a time, with the ambient term for
//! display. [`shoot`] takes the rows on demand; [`super::solve`] with
// [`Solver::Progressive`](super::Solver::Progressive) feeds it the rows of a matrix.

use glam::DVec3;
use glam::Vec3;

use super::{Patches, Row, RowFn, Run, Settings, Solution, SolveError, validate_patches};

/// Progressive refinement with form-factor rows computed on demand.
///
/// `row(i, out)` (see [`RowFn`]) may leave out entries with `Fᵢⱼ = 0`. It is
/// called once per shot, for the shooter only — as the hemicube is placed on
/// the shooting patch in Cohen et al. (1988) — and once at the end for each
/// patch of zero area. `settings.solver` is ignored.
///
/// The solver keeps `B` and the unshot radiosity `ΔB`, both starting at `E`.
/// Each iteration shoots from the patch `i` with the largest unshot power
/// `Aᵢ‖ΔBᵢ‖₁` (the first shot is from the brightest emitter): it sets
/// `ΔBᵢ = 0`, and each `(j, Fᵢⱼ)` of its row receives, by reciprocity
/// `Fⱼᵢ = Fᵢⱼ Aᵢ / Aⱼ`,
///
/// ```text
/// Δ = ρⱼ ⊙ ΔBᵢ Fᵢⱼ Aᵢ / Aⱼ,     Bⱼ += Δ,     ΔBⱼ += Δ
/// ```
///
/// (a diagonal `Fᵢᵢ` thus returns power to `i`). This keeps
/// `B = E + ρ ⊙ F (B − ΔB)` for a reciprocal `F`, so the true residual is
/// `ρ ⊙ F ΔB`: its norm would cost a product with all of `F`, `n` times the
/// work of a shot. Each [`Iteration`](super::Iteration) therefore reports the unshot fraction
/// `u = Σᵢ Aᵢ‖ΔBᵢ‖₁ / Σᵢ Aᵢ‖Eᵢ‖₁` as both `residual` and `unshot`. For a
/// reciprocal `F` with row sums `≤ 1`, `r ≤ ρ_max · u`, so `u ≤ tolerance`
/// implies `r ≤ tolerance`; [`System::residual`](super::System::residual) computes `r` from a matrix.
///
/// Patches of zero area shoot nothing and are not shot at (`Aᵢ / Aⱼ` would
/// divide by zero; a consistent row holds `Fᵢⱼ = 0` for them); at the end each
/// gathers `Bⱼ = Eⱼ + ρⱼ Σₖ Fⱼₖ Bₖ` through its own row. A patch with an empty
/// row shoots its power out of the scene.
///
/// # Complexity
/// Per shot `O(n)` to find the shooter plus the length of its row.
///
/// # Errors
/// [`SolveError`] for invalid inputs, including a row entry naming a patch
/// out of range or a form factor outside `[0, 1]`.
#[must_use = "the solution is the only result"]
pub fn shoot(
    areas: &[f32],
    reflectance: &[Vec3],
    emission: &[Vec3],
    settings: &Settings,
    row: &mut RowFn<'_>,
) -> Result<Solution, SolveError> {
    let run = Run::new(settings);
    validate_patches(areas, reflectance, emission, settings)?;
    let p = Patches::new(areas, reflectance, emission);
    if p.power == 0.0 {
        return Ok(run.nothing_emitted(&p));
    }
    progressive(&p, run, row)
}

/// Fetches row `i` of the `patches` into `out` and checks its entries.
fn fetch(row: &mut RowFn<'_>, i: usize, patches: usize, out: &mut Row) -> Result<(), SolveError> {
    out.clear();
    row(i, out);
    let bad = |&&(j, f): &&(u32, f32)| j as usize >= patches || !(0.0..=1.0).contains(&f);
    match out.iter().find(bad) {
        Some(&(j, _)) if j as usize >= patches => Err(SolveError::Column {
            row: i,
            col: j as usize,
            patches,
        }),
        Some(&(j, value)) => Err(SolveError::FormFactor {
            row: i,
            col: j as usize,
            value,
        }),
        None => Ok(()),
    }
}

pub(super) fn progressive(
    p: &Patches,
    mut run: Run<'_>,
    row: &mut RowFn<'_>,
) -> Result<Solution, SolveError> {
    let n = p.area.len();
    let (mut b, mut unshot) = (p.emission.clone(), p.emission.clone());
    let mut buf = Vec::new();
    let converged = loop {
        // Select the shooter; the same scan sums the unshot power.
        let (mut total, mut best, mut best_power) = (0.0, 0, 0.0);
        for (i, (a, d)) in p.area.iter().zip(&unshot).enumerate() {
            let power = a * d.element_sum();
            total += power;
            if power > best_power {
                (best, best_power) = (i, power);
            }
        }
        if let Some(converged) = run.record(total / p.power) {
            break converged;
        }
        fetch(row, best, n, &mut buf)?;
        run.entries += buf.len() as u64;
        let sent = std::mem::take(&mut unshot[best]) * p.area[best];
        for &(j, fij) in &buf {
            let j = j as usize;
            if p.area[j] > 0.0 {
                let received = p.rho[j] * sent * (f64::from(fij) / p.area[j]);
                b[j] += received;
                unshot[j] += received;
            }
        }
    };
    for j in (0..n).filter(|&j| p.area[j] == 0.0) {
        fetch(row, j, n, &mut buf)?;
        let gathered: DVec3 = buf.iter().map(|&(k, f)| b[k as usize] * f64::from(f)).sum();
        b[j] = p.emission[j] + p.rho[j] * gathered;
    }
    let total_area: f64 = p.area.iter().sum();
    let mean = |v: &[DVec3]| p.area.iter().zip(v).map(|(&a, &x)| x * a).sum::<DVec3>() / total_area;
    let ambient = mean(&unshot) / (DVec3::ONE - mean(&p.rho));
    Ok(run.finish(&b, ambient, converged))
}
