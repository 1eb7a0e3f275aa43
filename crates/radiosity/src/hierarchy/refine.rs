//! Linking and refinement: a link's form factor, visibility and error estimates, and the
//! oracle that splits receivers or moves a link to its source's children.

use glam::{Vec2, Vec3};
use strahl_geometry::{Intersect, Ray};
use strahl_sampling::Pcg32;
use strahl_sampling::hash::hash4;

use super::Hierarchical;
use super::element::{Element, Id, Link, NO_WEIGHTS, NONE, Tree};
use crate::analytic::{contour_f32, point_to_polygon, polygon_to_polygon_f32};
use crate::raycast::PolygonSampler;

/// What every tree's refinement reads: the previous pass's trees and solution.
pub(super) struct Context<'a> {
    pub(super) trees: &'a [Tree],
    /// Per tree and element: how far its leaves' radiosities lie from its own (0 for a leaf).
    pub(super) spread: &'a [Vec<f32>],
    pub(super) geometry: &'a dyn Intersect,
    pub(super) settings: &'a Hierarchical,
    /// The radiosity error a link may cause at its receiver (scene units).
    pub(super) tolerance: f32,
    /// The radiosity error a link may cause by its source's variation.
    pub(super) source_tolerance: f32,
    /// The smallest area an element is split at.
    pub(super) min_area: f32,
    /// Distances below this are zero.
    pub(super) epsilon: f32,
    pub(super) seed: u64,
}

/// What one tree's refinement did.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Work {
    pub(super) evaluated: u64,
    pub(super) rays: u64,
    pub(super) changed: bool,
}

impl Work {
    pub(super) fn add(self, o: Self) -> Self {
        Self {
            evaluated: self.evaluated + o.evaluated,
            rays: self.rays + o.rays,
            changed: self.changed || o.changed,
        }
    }
}

/// Tree `t` refined against `ctx` (links between its root and every other root first, if
/// `initial`): receivers split where a link's error estimate exceeds the tolerance, links moved
/// to their source's children where the source's radiosity varies.
pub(super) fn refine(t: u32, initial: bool, ctx: &Context<'_>) -> (Tree, Work) {
    let mut tree = ctx.trees[t as usize].clone();
    let mut work = Work::default();
    let mut queue: Vec<u32> = if initial {
        let links = (0..ctx.trees.len() as u32)
            .filter(|&s| s != t)
            .filter_map(|s| {
                let source = Id {
                    tree: s,
                    element: 0,
                };
                evaluate(ctx, &tree, t, 0, source, false, &mut work)
            })
            .collect();
        tree.links[0] = links;
        work.changed = true;
        vec![0]
    } else {
        tree.leaves()
            .filter(|&e| !tree.links[e as usize].is_empty())
            .collect()
    };
    queue.reverse();
    while let Some(r) = queue.pop() {
        let mut pending = std::mem::take(&mut tree.links[r as usize]);
        let mut kept = Vec::with_capacity(pending.len());
        let element = &tree.elements[r as usize];
        let splittable =
            element.area > ctx.min_area && u32::from(element.level) < ctx.settings.max_level;
        // The receiver's error is the sum over its links: each source's irradiance may vary
        // across it the same way.
        let split = splittable
            && pending.iter().map(|l| errors(ctx, &tree, l).0).sum::<f32>() > ctx.tolerance;
        if split {
            kept = pending;
            pending = Vec::new();
        }
        while let Some(mut link) = pending.pop() {
            let source =
                &ctx.trees[link.source.tree as usize].elements[link.source.element as usize];
            if !link.weighted() && !source.is_leaf() {
                link.weights = weights(ctx, &tree.elements[r as usize], tree.normal, link.source);
                work.changed = true;
            }
            let (_, source_error) = errors(ctx, &tree, &link);
            if source_error > ctx.source_tolerance && !source.is_leaf() {
                work.changed = true;
                for c in source.children..source.children + 4 {
                    let child = Id {
                        tree: link.source.tree,
                        element: c,
                    };
                    if let Some(l) = evaluate(ctx, &tree, t, r, child, !link.partial, &mut work) {
                        pending.push(l);
                    }
                }
            } else {
                kept.push(link);
            }
        }
        if split {
            work.changed = true;
            let first = tree.subdivide(r);
            for c in first..first + 4 {
                let links: Vec<Link> = kept
                    .iter()
                    .filter_map(|l| evaluate(ctx, &tree, t, c, l.source, !l.partial, &mut work))
                    .collect();
                tree.links[c as usize] = links;
            }
            queue.extend((first..first + 4).rev());
        } else {
            kept.sort_unstable_by_key(|l| l.source);
            tree.links[r as usize] = kept;
        }
    }
    (tree, work)
}

/// The radiosity error of a link at the receiver (the irradiance from the source varying over
/// it, times ρ) and at the source (the source's radiosity varying over it, times `ρ F`).
fn errors(ctx: &Context<'_>, tree: &Tree, link: &Link) -> (f32, f32) {
    let s = link.source;
    let b = ctx.trees[s.tree as usize].radiosity[s.element as usize];
    let receiver = (tree.reflectance * b).max_element() * link.spread;
    let spread = &ctx.spread[s.tree as usize];
    let element = &ctx.trees[s.tree as usize].elements[s.element as usize];
    // Gathered through its children's weights, a source errs by their leaves' spread.
    let varies = if link.weighted() && !element.is_leaf() {
        (element.children..element.children + 4)
            .map(|c| spread[c as usize])
            .fold(0.0_f32, f32::max)
    } else {
        spread[s.element as usize]
    };
    let source = tree.reflectance.max_element() * link.f * varies;
    (receiver, source)
}

/// The link from leaf `r` of `tree` (tree number `t`) to `source`, if they see each other;
/// `visible` when the link it refines was wholly unoccluded (its visibility is inherited).
fn evaluate(
    ctx: &Context<'_>,
    tree: &Tree,
    t: u32,
    r: u32,
    source: Id,
    visible: bool,
    work: &mut Work,
) -> Option<Link> {
    work.evaluated += 1;
    let receiver = &tree.elements[r as usize];
    let other = &ctx.trees[source.tree as usize];
    let emitter = &other.elements[source.element as usize];
    let (rn, sn) = (tree.normal, other.normal);
    let eps = ctx.epsilon;
    let in_front = |poly: &[Vec3], n: Vec3, at: Vec3| poly.iter().any(|v| n.dot(*v - at) > eps);
    if source.tree == t
        || receiver.area <= 0.0
        || emitter.area <= 0.0
        || !in_front(emitter.polygon(), rn, receiver.verts[0])
        || !in_front(receiver.polygon(), sn, emitter.verts[0])
    {
        return None;
    }
    let unoccluded =
        polygon_to_polygon_f32(receiver.polygon(), emitter.polygon(), ctx.settings.points);
    if unoccluded.is_nan() || unoccluded <= 0.0 {
        return None;
    }
    let (fraction, varies) = if visible && ctx.settings.inherit_visibility {
        (1.0, 0.0)
    } else {
        let id = Id {
            tree: t,
            element: r,
        };
        visibility(ctx, tree, id, source, work)
    };
    if fraction <= 0.0 {
        return None;
    }
    let partial = fraction < 1.0;
    let emitter_polygon = emitter.polygon();
    if receiver.area <= ctx.min_area || u32::from(receiver.level) >= ctx.settings.max_level {
        // Never split: its spread is not needed.
        return Some(Link {
            source,
            f: (unoccluded * fraction).min(1.0),
            spread: 0.0,
            partial,
            visible: fraction,
            weights: weights(ctx, receiver, rn, source),
        });
    }
    let mut spread = receiver
        .polygon()
        .iter()
        .map(|&v| {
            let x = receiver.centre + 0.9 * (v - receiver.centre);
            let f = estimate(x, rn, emitter_polygon);
            if f.is_finite() {
                (f - unoccluded).abs()
            } else {
                unoccluded
            }
        })
        .fold(0.0_f32, f32::max);
    if partial {
        // The visibility's variation between the children, and at least half the smaller of
        // the visible and the blocked part (a shadow edge may cross all four alike).
        let edge = 0.5 * fraction.min(1.0 - fraction);
        spread = spread.max(unoccluded * varies.max(edge));
    }
    Some(Link {
        source,
        f: (unoccluded * fraction).min(1.0),
        spread,
        partial,
        visible: fraction,
        weights: weights(ctx, receiver, rn, source),
    })
}

/// The point factor from `p` (normal `n`) to `polygon` for the estimates (the spread and the
/// children's weights), in f32: the contour sum where no vertex of the polygon lies behind
/// `p`'s tangent plane, else [`point_to_polygon`] (which clips).
pub(super) fn estimate(p: Vec3, n: Vec3, polygon: &[Vec3]) -> f32 {
    let mut rel = [Vec3::ZERO; 4];
    for (r, v) in rel.iter_mut().zip(polygon) {
        *r = *v - p;
        if n.dot(*r) < 0.0 {
            return point_to_polygon(p, n, polygon);
        }
    }
    contour_f32(n, &rel[..polygon.len()])
}

/// How the factor to `source` divides among its children, by the point factors from the
/// receiver's centre ([`NO_WEIGHTS`] for a leaf source, or if they all vanish).
fn weights(ctx: &Context<'_>, receiver: &Element, normal: Vec3, source: Id) -> [f32; 4] {
    let tree = &ctx.trees[source.tree as usize];
    let s = &tree.elements[source.element as usize];
    if s.is_leaf() {
        return NO_WEIGHTS;
    }
    let mut w = [0.0_f32; 4];
    for (k, c) in (s.children..s.children + 4).enumerate() {
        let f = estimate(receiver.centre, normal, tree.elements[c as usize].polygon());
        w[k] = if f.is_finite() { f.max(0.0) } else { 0.0 };
    }
    let sum: f32 = w.iter().sum();
    if sum > 0.0 {
        w.map(|x| x / sum)
    } else {
        NO_WEIGHTS
    }
}

/// The visible fraction of the source from the receiver, and how much it differs between the
/// receiver's four children: `k²` shadow rays between stratified points of the two (a quarter
/// of them from each child of the receiver, the fractions weighted by the children's areas),
/// among the pairs that face each other; seeded by the pair.
fn visibility(ctx: &Context<'_>, tree: &Tree, r: Id, s: Id, work: &mut Work) -> (f32, f32) {
    let receiver = &tree.elements[r.element as usize];
    let other = &ctx.trees[s.tree as usize];
    let emitter = &other.elements[s.element as usize];
    let (rn, sn) = (tree.normal, other.normal);
    let children = receiver.split().map(|v| {
        let child = Element::new(v, receiver.quad, NONE, receiver.level + 1);
        (PolygonSampler::new(v, receiver.quad), child.area)
    });
    let source_points = PolygonSampler::new(emitter.verts, emitter.quad);
    let k = ctx.settings.visibility_rays.max(2);
    let n = k * k;
    let per = n / 4;
    let mut rng = Pcg32::new(hash4(ctx.seed, r.packed(), s.packed(), 0x7669_7369), 0x5eed);
    // A random pairing of the receiver's strata with the source's (Latin-hypercube style).
    let mut perm: Vec<u32> = (0..4 * per).collect();
    for i in (1..perm.len()).rev() {
        perm.swap(i, rng.next_u32() as usize % (i + 1));
    }
    let side = (per as f32).sqrt().ceil() as u32;
    let cell = |c: u32, m: u32, rng: &mut Pcg32| {
        Vec2::new(
            ((c % m) as f32 + rng.next_f32()) / m as f32,
            ((c / m % m) as f32 + rng.next_f32()) / m as f32,
        )
    };
    let big = (4 * per as u64).isqrt().max(1) as u32;
    let (mut pairs, mut open) = ([0_u32; 4], [0_u32; 4]);
    for (c, &d) in perm.iter().enumerate() {
        let q_child = c / per as usize;
        let p = children[q_child]
            .0
            .point(cell(c as u32 % per, side, &mut rng));
        let q = source_points.point(cell(d, big, &mut rng));
        if rn.dot(q - p) <= 0.0 || sn.dot(p - q) <= 0.0 {
            continue;
        }
        pairs[q_child] += 1;
        work.rays += 1;
        open[q_child] += u32::from(!ctx.geometry.occluded(&Ray::spawn_between(p, rn, q, sn)));
    }
    let (mut area, mut sum) = (0.0_f32, 0.0_f32);
    let mut fractions = [None; 4];
    for q in 0..4 {
        if pairs[q] > 0 {
            let v = open[q] as f32 / pairs[q] as f32;
            fractions[q] = Some(v);
            area += children[q].1;
            sum += children[q].1 * v;
        }
    }
    if area <= 0.0 {
        let (p, q) = (receiver.centre, emitter.centre);
        if rn.dot(q - p) <= 0.0 || sn.dot(p - q) <= 0.0 {
            return (0.0, 0.0);
        }
        work.rays += 1;
        let open = !ctx.geometry.occluded(&Ray::spawn_between(p, rn, q, sn));
        return (if open { 1.0 } else { 0.0 }, 0.0);
    }
    let v = sum / area;
    let spread = fractions
        .iter()
        .flatten()
        .map(|f| (f - v).abs())
        .fold(0.0_f32, f32::max);
    (v, spread)
}
