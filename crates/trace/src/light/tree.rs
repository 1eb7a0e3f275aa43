//! The light tree over the emitters (Conty Estevez and Kulla 2018); documented on the
//! public [`LightSelection::Tree`](crate::LightSelection::Tree).

use std::f32::consts::{FRAC_PI_2, PI};

use glam::Vec3;
use strahl_geometry::{Aabb, Ray};
use strahl_sampling::warp::angle_between;

use super::emitter::{Emitter, Receiver};
use super::positive;

/// The most emitters in the root when it is a leaf (half as many in deeper leaves); within a
/// leaf the choice follows each one's exact irradiance.
pub(crate) const LEAF_SIZE: usize = 8;

/// The depth below which the build halves lists instead of searching splits.
const MAX_SAOH_DEPTH: u32 = 30;

/// Buckets of the split search per axis.
const BUCKETS: usize = 12;

/// The importances of a leaf's members at a receiver.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Weights {
    weights: [f32; LEAF_SIZE],
    total: f32,
}

impl Weights {
    /// The weights, in the root leaf's order (the emitters' order when it is the root).
    pub(crate) fn weights(&self) -> &[f32] {
        &self.weights
    }

    /// How many members can be chosen.
    pub(crate) fn choices(&self) -> usize {
        self.weights.iter().filter(|&&w| w > 0.0).count()
    }
}

/// A cone of directions: unit axis and half-angle θ (π: every direction).
#[derive(Clone, Copy, Debug)]
struct Cone {
    axis: Vec3,
    theta: f32,
}

impl Cone {
    /// The smallest cone (of this construction) holding both; pbrt-v4's `Union`.
    fn union(self, o: Self) -> Self {
        let d = angle_between(self.axis, o.axis);
        if (d + o.theta).min(PI) <= self.theta {
            return self;
        }
        if (d + self.theta).min(PI) <= o.theta {
            return o;
        }
        let theta = 0.5 * (self.theta + d + o.theta);
        if theta >= PI {
            return Self {
                axis: self.axis,
                theta: PI,
            };
        }
        let rotate = theta - self.theta;
        let Some(perp) = (o.axis - o.axis.dot(self.axis) * self.axis).try_normalize() else {
            return Self {
                axis: self.axis,
                theta: PI,
            };
        };
        Self {
            axis: (self.axis * rotate.cos() + perp * rotate.sin()).normalize(),
            theta,
        }
    }
}

#[derive(Clone, Copy, Debug)]
enum Kind {
    Inner { left: u32, right: u32 },
    Leaf { first: u32, count: u32 },
}

#[derive(Clone, Copy, Debug)]
struct Node {
    bounds: Aabb,
    /// The centre and squared radius of the bounding sphere of `bounds`.
    centre: Vec3,
    r2: f32,
    power: f32,
    cone: Cone,
    /// cos θ_o and sin θ_o of the cone.
    cos_o: f32,
    sin_o: f32,
    kind: Kind,
}

/// A cluster of emitters: bounds, power, normal cone.
#[derive(Clone, Copy, Debug)]
struct Cluster {
    bounds: Aabb,
    power: f32,
    cone: Cone,
}

impl Cluster {
    fn of(e: &Emitter) -> Self {
        let cone = if e.normal == Vec3::ZERO {
            Cone {
                axis: Vec3::Z,
                theta: PI,
            }
        } else {
            Cone {
                axis: e.normal,
                theta: 0.0,
            }
        };
        Self {
            bounds: e.bounds,
            power: e.power,
            cone,
        }
    }

    fn union(self, o: Self) -> Self {
        Self {
            bounds: self.bounds.union(o.bounds),
            power: self.power + o.power,
            cone: self.cone.union(o.cone),
        }
    }

    /// The surface area orientation heuristic of Conty Estevez and Kulla: Φ · M_Ω · area, with
    /// M_Ω = 2π(1 − cos θ_o) + π/2 (2θ_w sin θ_o − cos(θ_o − 2θ_w) − 2θ_o sin θ_o + cos θ_o),
    /// θ_w = min(θ_o + π/2, π).
    fn cost(&self) -> f32 {
        let to = self.cone.theta;
        let tw = (to + FRAC_PI_2).min(PI);
        let (so, co) = to.sin_cos();
        let m = 2.0 * PI * (1.0 - co)
            + FRAC_PI_2 * (2.0 * tw * so - (to - 2.0 * tw).cos() - 2.0 * to * so + co);
        self.power * m * self.bounds.surface_area().max(f32::MIN_POSITIVE)
    }
}

/// The light tree over a scene's emitters.
#[derive(Clone, Debug, Default)]
pub(crate) struct LightTree {
    nodes: Vec<Node>,
    /// Emitter indices in leaf order.
    order: Vec<u32>,
    /// Each emitter's leaf node.
    leaf: Vec<u32>,
    /// Each node's parent (the root's is itself).
    parent: Vec<u32>,
}

impl LightTree {
    pub(crate) fn new(emitters: &[Emitter]) -> Self {
        let mut tree = Self {
            leaf: vec![0; emitters.len()],
            ..Self::default()
        };
        if emitters.is_empty() {
            return tree;
        }
        let mut ids: Vec<u32> = (0..emitters.len() as u32).collect();
        tree.build(emitters, &mut ids, 0, 0, 0);
        tree
    }

    /// Builds the subtree over `ids` (starting at `first` in leaf order) below `parent`, at
    /// `depth`; below [`MAX_SAOH_DEPTH`] the lists are halved, so that no path is longer than
    /// that plus log₂ n (the traversal's fixed stack).
    fn build(
        &mut self,
        emitters: &[Emitter],
        ids: &mut [u32],
        first: u32,
        parent: u32,
        depth: u32,
    ) -> u32 {
        let cluster = ids
            .iter()
            .map(|&i| Cluster::of(&emitters[i as usize]))
            .reduce(Cluster::union)
            .expect("a non-empty cluster");
        let index = self.nodes.len() as u32;
        self.parent.push(parent);
        let (sin_o, cos_o) = cluster.cone.theta.sin_cos();
        self.nodes.push(Node {
            bounds: cluster.bounds,
            centre: cluster.bounds.center(),
            r2: 0.25 * cluster.bounds.extent().length_squared(),
            power: cluster.power,
            cone: cluster.cone,
            cos_o,
            sin_o,
            kind: Kind::Leaf { first, count: 0 },
        });
        // A handful of emitters share one leaf at the root (each chosen exactly); below,
        // leaves are smaller, so that a light sample evaluates few exact importances.
        let leaf_size = if index == 0 { LEAF_SIZE } else { LEAF_SIZE / 2 };
        let split = if ids.len() <= leaf_size {
            None
        } else {
            Some(Self::split(emitters, ids, depth < MAX_SAOH_DEPTH))
        };
        let Some(mid) = split else {
            for &i in ids.iter() {
                self.leaf[i as usize] = index;
            }
            self.order.extend_from_slice(ids);
            self.nodes[index as usize].kind = Kind::Leaf {
                first,
                count: ids.len() as u32,
            };
            return index;
        };
        let (lo, hi) = ids.split_at_mut(mid);
        let left = self.build(emitters, lo, first, index, depth + 1);
        let right = self.build(emitters, hi, first + mid as u32, index, depth + 1);
        self.nodes[index as usize].kind = Kind::Inner { left, right };
        index
    }

    /// Reorders `ids` and returns where to split them: with `saoh`, the bucket boundary of
    /// least orientation-weighted cost over the three axes; else (or if all fall on one side)
    /// the median of the longest axis.
    fn split(emitters: &[Emitter], ids: &mut [u32], saoh: bool) -> usize {
        let centre = |i: u32| emitters[i as usize].bounds.center();
        let cb = Aabb::from_points(ids.iter().map(|&i| centre(i)));
        let extent = cb.extent();
        let mut best: Option<(f32, usize, f32)> = None; // cost, axis, split coordinate
        for axis in (0..3).filter(|_| saoh) {
            if extent[axis] <= 0.0 {
                continue;
            }
            let bucket = |i: u32| {
                let t = (centre(i)[axis] - cb.min[axis]) / extent[axis];
                ((t * BUCKETS as f32) as usize).min(BUCKETS - 1)
            };
            let mut buckets: [Option<Cluster>; BUCKETS] = [None; BUCKETS];
            for &i in ids.iter() {
                let c = Cluster::of(&emitters[i as usize]);
                let b = &mut buckets[bucket(i)];
                *b = Some(b.map_or(c, |x| x.union(c)));
            }
            // Kr: penalise splitting a thin axis of a box long in another.
            let kr = extent.max_element() / extent[axis];
            for s in 1..BUCKETS {
                let join =
                    |r: &[Option<Cluster>]| r.iter().flatten().copied().reduce(Cluster::union);
                let (Some(l), Some(r)) = (join(&buckets[..s]), join(&buckets[s..])) else {
                    continue;
                };
                let cost = kr * (l.cost() + r.cost());
                if best.is_none_or(|(c, ..)| cost < c) {
                    let at = cb.min[axis] + extent[axis] * s as f32 / BUCKETS as f32;
                    best = Some((cost, axis, at));
                }
            }
        }
        let mid = match best {
            Some((_, axis, at)) => {
                let mut k = 0;
                for j in 0..ids.len() {
                    if centre(ids[j])[axis] < at {
                        ids.swap(j, k);
                        k += 1;
                    }
                }
                k
            }
            None => 0,
        };
        if mid > 0 && mid < ids.len() {
            return mid;
        }
        // All centroids in one place (or one bucket): split the list in half.
        let axis = cb.longest_axis();
        ids.sort_by(|&a, &b| centre(a)[axis].total_cmp(&centre(b)[axis]));
        ids.len() / 2
    }

    /// The importance of node `i` seen from the receiver (see [`LightSelection::Tree`](crate::LightSelection::Tree)), with the
    /// angle arithmetic on cosines and sines (pbrt-v4's `cosSubClamped`): no trigonometric
    /// function.
    fn importance(&self, i: u32, rx: &Receiver) -> f32 {
        let node = &self.nodes[i as usize];
        let to_x = rx.point - node.centre;
        let d2 = to_x.length_squared();
        if d2 <= node.r2 {
            // Inside the bounding sphere every direction may carry light.
            return node.power / node.r2.max(f32::MIN_POSITIVE);
        }
        let sin2_b = node.r2 / d2;
        let (sin_b, cos_b) = (sin2_b.sqrt(), (1.0 - sin2_b).sqrt());
        // cos(max(0, a − b)) from the cosines and sines of a and b.
        let sub = |cos_a: f32, sin_a: f32, cos_b: f32, sin_b: f32| {
            if cos_a > cos_b {
                (1.0, 0.0)
            } else {
                (cos_a * cos_b + sin_a * sin_b, sin_a * cos_b - cos_a * sin_b)
            }
        };
        let wi = to_x / d2.sqrt();
        let cos_w = node.cone.axis.dot(wi);
        let sin_w = (1.0 - cos_w * cos_w).max(0.0).sqrt();
        let (cos_x, sin_x) = sub(cos_w, sin_w, node.cos_o, node.sin_o);
        let (cos_p, _) = sub(cos_x, sin_x, cos_b, sin_b);
        if cos_p <= 0.0 {
            return 0.0;
        }
        let cos_i = -rx.normal.dot(wi);
        let sin_i = (1.0 - cos_i * cos_i).max(0.0).sqrt();
        let (cos_pi, _) = sub(cos_i, sin_i, cos_b, sin_b);
        if cos_pi <= 0.0 {
            return 0.0;
        }
        node.power * cos_p * cos_pi / d2
    }

    /// An upper bound of the solid angle that any one emitter subtends from `p`: the root's
    /// bounding sphere's (2π from inside it).
    pub(crate) fn solid_angle_bound(&self, p: Vec3) -> f32 {
        let Some(root) = self.nodes.first() else {
            return 0.0;
        };
        let d2 = (p - root.centre).length_squared();
        if d2 <= root.r2 {
            return 2.0 * PI;
        }
        let sin2 = root.r2 / d2;
        2.0 * PI * sin2 / (1.0 + (1.0 - sin2).sqrt())
    }

    /// The importances of the members of leaf `node` (0 for the excluded one) and their sum.
    /// Alone in the root, only whether it can light x matters.
    pub(crate) fn leaf_weights(
        &self,
        emitters: &[Emitter],
        node: u32,
        rx: &Receiver,
        exclude: Option<u32>,
    ) -> Weights {
        let Kind::Leaf { first, count } = self.nodes[node as usize].kind else {
            unreachable!("a leaf")
        };
        let members = &self.order[first as usize..(first + count) as usize];
        let mut weights = [0.0f32; LEAF_SIZE];
        for (w, &j) in weights.iter_mut().zip(members) {
            let e = &emitters[j as usize];
            *w = if Some(j) == exclude {
                0.0
            } else if node == 0 && count == 1 {
                f32::from(u8::from(e.can_light(rx)))
            } else {
                e.importance(rx)
            };
        }
        Weights {
            weights,
            total: weights.iter().sum(),
        }
    }

    /// The root's weights if the root is a leaf (a handful of emitters): computed once per
    /// shading point and passed to [`LightTree::sample`] and [`LightTree::pmf`].
    pub(crate) fn root_weights(
        &self,
        emitters: &[Emitter],
        rx: &Receiver,
        exclude: Option<u32>,
    ) -> Option<Weights> {
        match self.nodes.first()?.kind {
            Kind::Leaf { .. } => Some(self.leaf_weights(emitters, 0, rx, exclude)),
            Kind::Inner { .. } => None,
        }
    }

    /// Chooses an emitter for the receiver with the number u ∈ [0, 1): `(emitter,
    /// probability)`, or `None` if no emitter can light it. `exclude` is the emitter the
    /// receiver lies on; `root`, [`LightTree::root_weights`].
    pub(crate) fn sample(
        &self,
        emitters: &[Emitter],
        rx: &Receiver,
        exclude: Option<u32>,
        root: Option<&Weights>,
        mut u: f32,
    ) -> Option<(u32, f32)> {
        let mut node = 0u32;
        let mut pmf = 1.0f32;
        while let Kind::Inner { left, right } = self.nodes.get(node as usize)?.kind {
            let (il, ir) = (self.importance(left, rx), self.importance(right, rx));
            let total = il + ir;
            if !positive(total) {
                return None;
            }
            let pl = il / total;
            if u < pl {
                u = (u / pl).min(ONE_MINUS_EPSILON);
                pmf *= pl;
                node = left;
            } else {
                // ir/total, not 1 − pl, which cancels when the left child dominates.
                let pr = ir / total;
                u = ((u - pl) / pr).min(ONE_MINUS_EPSILON);
                pmf *= pr;
                node = right;
            }
        }
        let w = match root {
            Some(r) if node == 0 => *r,
            _ => self.leaf_weights(emitters, node, rx, exclude),
        };
        if !positive(w.total) {
            return None;
        }
        let members = self.members(node);
        let target = u * w.total;
        let mut acc = 0.0;
        let mut last = None;
        for (k, &weight) in w.weights[..members.len()].iter().enumerate() {
            if weight > 0.0 {
                acc += weight;
                last = Some(k);
                if target < acc {
                    break;
                }
            }
        }
        // Rounding may leave u past the last positive weight: that one.
        let k = last?;
        Some((members[k], pmf * w.weights[k] / w.total))
    }

    /// The emitters of leaf `node`.
    fn members(&self, node: u32) -> &[u32] {
        match self.nodes[node as usize].kind {
            Kind::Leaf { first, count } => &self.order[first as usize..(first + count) as usize],
            Kind::Inner { .. } => &[],
        }
    }

    /// The probability that [`LightTree::sample`] chooses emitter `j` for the receiver.
    pub(crate) fn pmf(
        &self,
        emitters: &[Emitter],
        rx: &Receiver,
        exclude: Option<u32>,
        root: Option<&Weights>,
        j: u32,
    ) -> f32 {
        let leaf = self.leaf[j as usize];
        let w = match root {
            Some(r) if leaf == 0 => *r,
            _ => self.leaf_weights(emitters, leaf, rx, exclude),
        };
        let Some(k) = self.members(leaf).iter().position(|&m| m == j) else {
            return 0.0;
        };
        if !positive(w.weights[k]) {
            return 0.0;
        }
        let mut pmf = w.weights[k] / w.total;
        let mut node = leaf;
        while node != 0 {
            let parent = self.parent[node as usize];
            let Kind::Inner { left, right } = self.nodes[parent as usize].kind else {
                unreachable!("a parent is an inner node")
            };
            let (il, ir) = (self.importance(left, rx), self.importance(right, rx));
            let mine = if node == left { il } else { ir };
            pmf *= mine / (il + ir);
            node = parent;
        }
        pmf
    }

    /// The nearest emitter other than `exclude` that `ray` meets within its range:
    /// `(emitter, t, point, normal)`.
    pub(crate) fn intersect(
        &self,
        emitters: &[Emitter],
        ray: &Ray,
        exclude: Option<u32>,
    ) -> Option<(u32, f32, Vec3, Vec3)> {
        if self.nodes.is_empty() {
            return None;
        }
        let inv = ray.direction.recip();
        let mut best: Option<(u32, f32, Vec3, Vec3)> = None;
        let mut t_max = ray.t_max;
        // Depth-first: at most one pending sibling per level.
        let mut stack = [0u32; MAX_SAOH_DEPTH as usize + 34];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let node = &self.nodes[stack[top] as usize];
            if node
                .bounds
                .intersect_inv(ray.origin, inv, ray.t_min, t_max)
                .is_none()
            {
                continue;
            }
            match node.kind {
                Kind::Inner { left, right } => {
                    stack[top] = right;
                    stack[top + 1] = left;
                    top += 2;
                }
                Kind::Leaf { first, count } => {
                    for &j in &self.order[first as usize..(first + count) as usize] {
                        if Some(j) == exclude {
                            continue;
                        }
                        let r = ray.with_range(ray.t_min, t_max);
                        if let Some((t, y, n)) = emitters[j as usize].intersect(&r) {
                            t_max = t;
                            best = Some((j, t, y, n));
                        }
                    }
                }
            }
        }
        best
    }
}

/// The largest f32 below 1.
const ONE_MINUS_EPSILON: f32 = 1.0 - f32::EPSILON / 2.0;
