//! Hierarchical radiosity (Hanrahan, Salzman and Aupperle 1991): each input polygon the root
//! of a quadtree of elements, light carried by *links* between elements at whatever level an
//! error estimate accepts, so that the work grows with the number of elements `N` and not
//! with the `N²` form factors of a uniform mesh.
//!
//! # Elements and links
//!
//! The input polygons are [`PatchMesh::faces`]: every face of the scene as it is (or cut into
//! a uniform grid first, [`Hierarchical::base`]), cut along its contact lines (below). A quad splits into four at its edge midpoints and bilinear centre, a
//! triangle into four at its edge midpoints. A link `r ← s` from a *leaf* `r` to an element `s`
//! of any level carries
//!
//! ```text
//! F_rs = (1/A_r) ∫_{A_r} ∫_{A_s} V cos θ_r cos θ_s / (π d²) dA_s dA_r
//!      ≈ F°_rs · v_rs,
//! ```
//!
//! the unoccluded factor `F°_rs` by the contour integral ([`crate::analytic::polygon_to_polygon`],
//! [`Hierarchical::points`]² points on `r`) and the visible fraction `v_rs` of
//! [`Hierarchical::visibility_rays`]² shadow rays between stratified points of the two, a
//! quarter from each child of `r` (inherited as 1 by the refinements of a link no ray of
//! which was blocked, if [`Hierarchical::inherit_visibility`]). The solve gathers at the
//! leaves and pulls up:
//!
//! ```text
//! H_r = Σ_{s ∈ links(r)} F_rs B̃_s,     B_r = E_r + ρ_r H_r          (leaves, per channel),
//! B_p = Σ_{c ∈ children(p)} A_c B_c / A_p                            (parents),
//! ```
//!
//! (`B̃_s` is `B_s`, or for a source with children their weighted radiosities, below),
//! Gauss–Seidel over the leaves in order, each leaf's change added to its ancestors at once
//! (the pull; the push of Hanrahan et al. carries a parent's gathered irradiance down to its
//! leaves, and is empty here, as parents hold no links). Links are held by leaves: when an
//! element is split, its links move to its four children, each re-evaluated. A source at a coarse level is exact where its radiosity is uniform
//! (`F_rs = Σ_c F_rc`: form factors add over the source), so what a coarse source costs is
//! only its radiosity's variation; the receiver's side is never averaged. That keeps the
//! furnace exact (every leaf's links cover its whole environment once, so `Σ F = 1` in a
//! closed box whatever the levels), where classic links between two coarse elements push one
//! irradiance to all of the receiver's leaves. The price is more links per leaf (about the
//! number of input polygons it sees, plus the refinements near it); the count still grows
//! linearly with the elements.
//!
//! # The refinement oracle
//!
//! Errors are measured against `ε = tolerance · Ē` with `Ē = Σ A ‖E‖_max / Σ A` (the emitted
//! exitance spread over every surface, so the settings are scale-free):
//!
//! ```text
//! receiver r:  Σ_{s ∈ links(r)} ‖ρ_r ⊙ B_s‖_max · σ_rs  > ε             → split r
//!              σ_rs = max_k |F°(x_k → s) − F°_rs|   (x_k: r's corners pulled 10 % to its centre;
//!                     partly occluded: also F°_rs times the visible fraction's spread over
//!                     r's four children, and at least F°_rs · ½ min(v, 1 − v))
//! source s:    ‖ρ_r‖_max · F_rs · σ_s  > ε_s = source_tolerance · Ē   → move the link to s's children
//! ```
//!
//! The receiver's estimate is the variation of its irradiance: the BF refinement (the
//! shooter's radiosity times the form factor's variation), with a visibility term, summed over
//! the receiver's links because each source's irradiance tends to vary across it the same way.
//! It splits receivers where the solution changes across them (the adaptive subdivision of
//! Cohen et al. 1986), down to [`Hierarchical::min_area`] or [`Hierarchical::max_level`]. A
//! link to an element `s` with children does not gather `s`'s mean radiosity but
//! `F_rs Σ_c w_c B_c`, the shares `w_c` being the point factors from the receiver's centre to
//! the children, normalised: the first-order correlation of the form factor with the source's
//! radiosity (a bright floor under the light, seen from the ceiling) that a plain mean misses.
//! `σ_s` is then how far the children's leaves lie from the children's means. Each *pass*
//! refines every tree against the last solution (the first against `B = E`, with links
//! between every pair of input polygons), then solves; passes stop when one changes nothing
//! or after [`Hierarchical::passes`].
//!
//! # Contact lines
//!
//! Where one object stands on another (the Cornell box's blocks on its floor), a floor element
//! half under a block averages the lit floor with the covered part: a shadow leak along the
//! block's base, which no subdivision removes, only narrows. Discontinuity meshing of the D0
//! lines (Heckbert 1992; Lischinski, Tampieri and Greenberg 1992) cuts each face along the
//! segments where another surface touches it from the front (an edge of the other surface in
//! the face's plane, the rest of it in front) before the quadtrees are built, so every element
//! lies wholly under or wholly beside the block ([`Hierarchical::contact_lines`]). A quad with
//! contacts is first cut into a grid of cells about as long as its shortest contact segment,
//! so the lines through the segments cut only the cells they cross and no piece is a sliver
//! across the whole face. The covered pieces see nothing: they have no links and radiosity
//! `E`.
//!
//! # Display
//!
//! [`Hierarchy::mesh`] holds the leaves as patches for Gouraud display ([`crate::display`]):
//! vertices are shared by the leaves of one plane of an object (not across its creases), and
//! each leaf is a fan of triangles about its centre through its corners and the corners of
//! finer neighbours on its edges (T-vertices), so there are no cracks. A leaf with no links
//! and no emission (covered) keeps its own vertices, so that its black does not bleed into its
//! neighbours' vertex values.
//!
//! # The final gather
//!
//! The vertices do not show averages of the leaves' constant radiosities but a *final gather*
//! at each vertex `x` (a local pass after the global one, as in Lischinski, Tampieri and
//! Greenberg 1993, whose display mesh is not their solution's), over the links of one leaf `r`
//! it belongs to:
//!
//! ```text
//! B(x) = E_r + ρ_r (H_direct(x) + H_indirect(x)),
//! H_indirect(x) = Σ_{s ∈ links(r)} v_rs F°(x → s) Σ_c w_c (B_c − E_c)   (or B_s − E_s for a leaf s),
//! H_direct(x)   = Σ_{emitting polygons e} F°(x → e) V(x, e) E_e,
//! ```
//!
//! `F°(x → s)` the unoccluded point factor ([`crate::analytic::point_to_polygon`]), `v_rs` the
//! link's visible fraction, and `V(x, e)` the visible share of the point factor:
//! [`Hierarchical::gather_rays`]² stratified shadow rays from `x` to the whole emitter, each
//! weighted by its kernel `cos θ cos θ' / d²`. A partly occluded link (`0 < v_rs < 1`) has its
//! `v_rs` recast the same way from `x`. `x` is taken a thousandth of the way from the vertex
//! to its leaf's centre, off the edges that other polygons stand on. The leaves' solution
//! enters only through the sources' radiosities, so the gather adds the irradiance's variation
//! *within* a leaf, to first order exact, and the shadows at the vertex itself (occluders that
//! the links' coarse rays missed included); a vertex of a leaf with no links is given its
//! leaf's radiosity. With more than 16 emitting input polygons, the direct light comes from
//! the leaf's links to emitters, as the indirect does. In a closed furnace the gather is exact
//! too: the point factors to all of a leaf's sources add up to 1. The indirect irradiance
//! `H_indirect` at the vertices is what radiosity + ray tracing interpolates ([`Gathered`]).
//!
//! Measured on the Cornell box against Mitsuba's 8192-spp reference (`cargo bench --bench
//! hierarchy`), the gather took the Gouraud image's error from 1.26 % to 0.90 % MAE / mean at
//! otherwise equal settings (against fans whose centres showed their leaf's radiosity and whose
//! corners the mean of their leaves'), for about 0.2 s; recasting the partly occluded links
//! from the vertex took 0.91 % to 0.87 %.
//!
//! # Determinism
//!
//! Each tree is refined from the previous pass's state alone, in parallel (feature
//! `parallel`), and each link's rays are seeded by its two elements, so the solution is the
//! same at any thread count. The textures of [`crate::mesh`] enter by their mean over each
//! input polygon (elements do not yet take their own).

use std::time::Instant;

use glam::Vec3;
use strahl_geometry::Intersect;

use crate::RadiosityError;
use crate::mesh::PatchMesh;
use crate::solve::{Settings, Solution};

mod display;
mod element;
mod gather;
mod refine;
mod vertex;

use element::{Element, NONE, Tree};
use gather::Flat;
use refine::{Context, Work};

/// The settings of hierarchical radiosity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hierarchical {
    /// The radiosity error a link may cause, relative to the mean emitted exitance `Ē` (see the
    /// [module docs](self#the-refinement-oracle)).
    pub tolerance: f32,
    /// The smallest element, as a fraction of the scene's total surface area: elements at or
    /// below it are not split.
    pub min_area: f32,
    /// The deepest level (the input polygons are level 0).
    pub max_level: u32,
    /// The radiosity error a link may cause by its source's radiosity varying over the source,
    /// relative to `Ē` like `tolerance`: above it, the link moves to the source's children.
    pub source_tolerance: f32,
    /// Whether a link no shadow ray of which was blocked passes "unoccluded" on to its
    /// refinements without casting theirs: about half the rays, but a small occluder the
    /// coarse link's rays missed then casts no shadow on the finer receivers.
    pub inherit_visibility: bool,
    /// Points per side of the contour integral's rule on the receiver.
    pub points: u32,
    /// Shadow rays per side: `k²` rays decide a link's visibility.
    pub visibility_rays: u32,
    /// Shadow rays per side in the final gather: `k²` rays from each vertex to each emitter and
    /// to the source of each partly occluded link.
    pub gather_rays: u32,
    /// At most this many refine-and-solve passes.
    pub passes: u32,
    /// Whether faces are cut along the lines where other surfaces stand on them.
    pub contact_lines: bool,
    /// About this many input polygons: faces larger than a [`crate::Meshing::PatchCount`] of
    /// it are cut into a uniform grid before the quadtrees grow (0: the faces as they are).
    pub base: u32,
}

impl Default for Hierarchical {
    /// Tolerances 0.05 (receiver) and 0.0015 (source) of the mean emitted exitance, elements
    /// down to 1/6000 of the surface area and level 12, 2 × 2 quadrature points, 4 × 4 shadow
    /// rays with visibility inherited, 4 × 4 in the final gather, 4 passes, contact lines on,
    /// the faces as they are: on the Cornell box about 9000 elements and a million links in
    /// under 2 s on 2 cores.
    fn default() -> Self {
        Self {
            tolerance: 0.05,
            source_tolerance: 0.0015,
            inherit_visibility: true,
            min_area: 1.0 / 6000.0,
            max_level: 12,
            points: 2,
            visibility_rays: 4,
            gather_rays: 4,
            passes: 4,
            contact_lines: true,
            base: 0,
        }
    }
}

/// What a pass did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pass {
    /// Elements after the pass's refinement (parents included).
    pub elements: usize,
    /// Of them, leaves.
    pub leaves: usize,
    /// Links after the refinement.
    pub links: usize,
    /// Links evaluated (form factor and visibility) during the refinement.
    pub evaluated: u64,
    /// Shadow rays cast during the refinement.
    pub rays: u64,
    /// Seconds of refinement.
    pub refine_seconds: f64,
    /// Seconds of the solve that followed.
    pub solve_seconds: f64,
    /// Gauss–Seidel sweeps of that solve.
    pub sweeps: u32,
}

/// The size of a hierarchy and how it was built.
#[derive(Clone, Debug, PartialEq)]
pub struct Stats {
    /// Input polygons (quadtree roots).
    pub roots: usize,
    /// Elements, parents included.
    pub elements: usize,
    /// Leaves.
    pub leaves: usize,
    /// Links.
    pub links: usize,
    /// Levels (the deepest leaf's level + 1).
    pub levels: u32,
    /// Each pass.
    pub passes: Vec<Pass>,
    /// Seconds building the display mesh.
    pub display_seconds: f64,
    /// Seconds of the final gather at its vertices.
    pub gather_seconds: f64,
}

/// A solved hierarchy.
#[derive(Clone, Debug)]
pub struct Hierarchy {
    /// The leaves as display patches ([module docs](self#display)); each patch has its leaf's
    /// reflectance, emission and radiosity.
    pub mesh: PatchMesh,
    /// Radiosity per patch of [`Hierarchy::mesh`], and the residual history of every pass's
    /// solve (one numbering across passes).
    pub solution: Solution,
    /// The irradiance `H` gathered by each patch's leaf.
    pub irradiance: Vec<Vec3>,
    /// Of it, the part from reflected light, `Σ F (B − E)`: the indirect light of
    /// radiosity + ray tracing.
    pub indirect: Vec<Vec3>,
    /// The final gather at the vertices of [`Hierarchy::mesh`].
    pub vertices: Gathered,
    /// Sizes and passes.
    pub stats: Stats,
}

/// The final gather's values at each vertex of a display mesh ([module
/// docs](self#the-final-gather)).
#[derive(Clone, Debug, PartialEq)]
pub struct Gathered {
    /// The radiosity `E + ρ (H_direct + H_indirect)`.
    pub radiosity: Vec<Vec3>,
    /// The irradiance from reflected light, `H_indirect`: the indirect light of
    /// radiosity + ray tracing.
    pub indirect: Vec<Vec3>,
}

/// Solves the input polygons `roots` ([`PatchMesh::faces`]) hierarchically; `geometry` holds
/// their triangles ([`PatchMesh::primitives`]) for the shadow rays. `settings` bound each
/// pass's Gauss–Seidel solve (its `solver` is not used); `seed` seeds the shadow rays.
///
/// # Errors
/// [`RadiosityError::Hierarchical`] for settings out of range.
pub fn solve(
    roots: &PatchMesh,
    geometry: &dyn Intersect,
    hierarchical: &Hierarchical,
    settings: &Settings,
    seed: u64,
) -> Result<Hierarchy, RadiosityError> {
    let h = hierarchical;
    check(
        "tolerance",
        h.tolerance,
        h.tolerance.is_finite() && h.tolerance > 0.0,
    )?;
    check(
        "source_tolerance",
        h.source_tolerance,
        h.source_tolerance.is_finite() && h.source_tolerance > 0.0,
    )?;
    check(
        "min_area",
        h.min_area,
        h.min_area.is_finite() && h.min_area >= 0.0,
    )?;
    check("points", h.points as f32, h.points >= 1)?;
    check(
        "visibility_rays",
        h.visibility_rays as f32,
        h.visibility_rays >= 1,
    )?;
    check("gather_rays", h.gather_rays as f32, h.gather_rays >= 1)?;
    check("passes", h.passes as f32, h.passes >= 1)?;
    let start = Instant::now();
    let mut trees: Vec<Tree> = (0..roots.len())
        .map(|p| {
            let patch = &roots.patches[p];
            let c = patch.corners.map(|i| roots.positions[i as usize]);
            Tree {
                object: patch.object,
                normal: patch.normal,
                reflectance: roots.reflectance[p],
                emission: roots.emission[p],
                elements: vec![Element::new(c, patch.quad, NONE, 0)],
                radiosity: vec![roots.emission[p]],
                links: vec![Vec::new()],
            }
        })
        .collect();
    let total_area: f32 = roots.patches.iter().map(|p| p.area).sum();
    let emitted: f32 = (0..roots.len())
        .map(|p| roots.patches[p].area * roots.emission[p].max_element())
        .sum();
    let extent = roots
        .positions
        .iter()
        .fold(strahl_geometry::Aabb::EMPTY, |b, p| b.grow(*p))
        .extent()
        .length();
    let mean_emitted = if total_area > 0.0 {
        emitted / total_area
    } else {
        0.0
    };
    let (mut history, mut entries, mut converged) = (Vec::new(), 0_u64, true);
    let mut passes = Vec::new();
    let mut flat = Flat::new(&trees);
    for pass in 0..h.passes {
        let t = Instant::now();
        let spread = if pass == 0 {
            trees.iter().map(|t| vec![0.0; t.elements.len()]).collect()
        } else {
            flat.spreads(&trees)
        };
        let ctx = Context {
            trees: &trees,
            spread: &spread,
            geometry,
            settings: h,
            tolerance: h.tolerance * mean_emitted,
            source_tolerance: h.source_tolerance * mean_emitted,
            min_area: h.min_area * total_area,
            epsilon: 1e-6 * extent,
            seed,
        };
        let (refined, work) = refine_all(&ctx, pass == 0);
        if !work.changed {
            break;
        }
        trees = refined;
        let refine_seconds = t.elapsed().as_secs_f64();
        let t = Instant::now();
        flat = Flat::new(&trees);
        let before = history.len();
        converged = flat.solve(settings, &mut history, &mut entries, start);
        flat.store(&mut trees);
        passes.push(Pass {
            elements: flat.parent.len(),
            leaves: flat.leaves.len(),
            links: flat.f.len(),
            evaluated: work.evaluated,
            rays: work.rays,
            refine_seconds,
            solve_seconds: t.elapsed().as_secs_f64(),
            sweeps: (history.len() - before).saturating_sub(1) as u32,
        });
    }
    let t = Instant::now();
    let (mesh, leaf_of) = display::mesh(&trees, roots.object_vertices.len(), roots.point_lights);
    let gathered: Vec<(Vec3, Vec3)> = (0..flat.leaves.len())
        .map(|k| flat.gathered(k, &flat.radiosity))
        .collect();
    let gather = vertex::Gather {
        trees: &trees,
        flat: &flat,
        geometry,
        rays: h.gather_rays,
        seed,
    };
    let display_seconds = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let (vertex_radiosity, vertex_indirect) = vertex::vertices(&gather, &mesh, &leaf_of)
        .into_iter()
        .unzip();
    let gather_seconds = t.elapsed().as_secs_f64();
    let per_patch = |f: &dyn Fn(usize) -> Vec3| leaf_of.iter().map(|&k| f(k as usize)).collect();
    let radiosity = per_patch(&|k| flat.radiosity[flat.leaves[k] as usize]);
    let stats = Stats {
        roots: roots.len(),
        elements: flat.parent.len(),
        leaves: flat.leaves.len(),
        links: flat.f.len(),
        levels: trees
            .iter()
            .flat_map(|t| t.elements.iter().map(|e| u32::from(e.level) + 1))
            .max()
            .unwrap_or(0),
        passes,
        display_seconds,
        gather_seconds,
    };
    Ok(Hierarchy {
        irradiance: per_patch(&|k| gathered[k].0),
        indirect: per_patch(&|k| gathered[k].1),
        mesh,
        vertices: Gathered {
            radiosity: vertex_radiosity,
            indirect: vertex_indirect,
        },
        solution: Solution {
            radiosity,
            ambient: Vec3::ZERO,
            history,
            converged,
        },
        stats,
    })
}

fn check(field: &'static str, value: f32, ok: bool) -> Result<(), RadiosityError> {
    if ok {
        Ok(())
    } else {
        Err(RadiosityError::Hierarchical { field, value })
    }
}

#[cfg(feature = "parallel")]
fn refine_all(ctx: &Context<'_>, initial: bool) -> (Vec<Tree>, Work) {
    use rayon::prelude::*;
    let out: Vec<(Tree, Work)> = (0..ctx.trees.len() as u32)
        .into_par_iter()
        .map(|t| refine::refine(t, initial, ctx))
        .collect();
    collect(out)
}

#[cfg(not(feature = "parallel"))]
fn refine_all(ctx: &Context<'_>, initial: bool) -> (Vec<Tree>, Work) {
    collect(
        (0..ctx.trees.len() as u32)
            .map(|t| refine::refine(t, initial, ctx))
            .collect(),
    )
}

fn collect(out: Vec<(Tree, Work)>) -> (Vec<Tree>, Work) {
    let mut work = Work::default();
    let trees = out
        .into_iter()
        .map(|(t, w)| {
            work = work.add(w);
            t
        })
        .collect();
    (trees, work)
}
