//! Direct light from area lights for the distributed tracer: the emitter table, the choice of
//! an emitter and of a point on it, BRDF samples, and their combination. Documented on the
//! public [`DirectLight`] and its settings.

mod brdf;
mod direct;
mod emitter;
mod environment;
mod lambert;
mod settings;
mod tree;

pub(crate) use brdf::Lobes;
pub(crate) use direct::{Bounce, Mis, Shading, continuation_weight, direct};
pub(crate) use emitter::{Emitter, Receiver, Shape, mean};
pub(crate) use environment::EnvLight;
pub use settings::{DirectLight, EmitterSampling, LightSelection, Strategy};

use glam::Vec3;
use strahl_geometry::{Ray, Triangle};
use strahl_scene::{Scene, Shape as SceneShape};

use tree::LightTree;
pub(crate) use tree::Weights;

/// Whether `x` is positive (false for NaN).
#[inline]
pub(crate) fn positive(x: f32) -> bool {
    x > 0.0
}

/// The scene's emitters, ready for sampling.
#[derive(Clone, Debug, Default)]
pub(crate) struct Lights {
    pub(crate) emitters: Vec<Emitter>,
    /// The emitter of each scene primitive (`u32::MAX`: none).
    of_primitive: Vec<u32>,
    tree: LightTree,
    /// The cumulative power distribution (for [`LightSelection::Power`]).
    power_cdf: Vec<f32>,
}

/// If the triangles `a` and `b` share an edge and together form a rectangle with `a`'s
/// orientation, that rectangle as (corner, edge0, edge1) with edge0 × edge1 along `a`'s normal.
fn rectangle(a: &Triangle, b: &Triangle) -> Option<(Vec3, Vec3, Vec3)> {
    let (va, vb) = ([a.v0, a.v1, a.v2], [b.v0, b.v1, b.v2]);
    // The vertex of b not in a, and the edge of a it sits across.
    let free: Vec<Vec3> = vb.iter().copied().filter(|v| !va.contains(v)).collect();
    let [d] = free[..] else { return None };
    for i in 0..3 {
        let (p, q, r) = (va[i], va[(i + 1) % 3], va[(i + 2) % 3]);
        if !(vb.contains(&p) && vb.contains(&q)) {
            continue;
        }
        // The quad r, p, d, q (going around); it is a parallelogram if d = p + q − r.
        let (e0, e1) = (p - r, q - r);
        let scale = e0.length() + e1.length();
        let square = e0.dot(e1).abs() <= 1e-5 * e0.length() * e1.length();
        if (p + q - r - d).length() <= 1e-5 * scale && square {
            let n = a.cross();
            return Some(if e0.cross(e1).dot(n) > 0.0 {
                (r, e0, e1)
            } else {
                (r, e1, e0)
            });
        }
    }
    None
}

impl Lights {
    /// The emissive objects of `scene`, each triangle an emitter except where two consecutive
    /// triangles of a mesh form a rectangle, which becomes one.
    pub(crate) fn new(scene: &Scene) -> Self {
        let mut emitters = Vec::new();
        let mut of_primitive = Vec::new();
        for object in scene.objects() {
            let material = scene.material(object.material);
            let emissive = material.is_emissive();
            let push = |shape, emitters: &mut Vec<Emitter>| {
                emitters.push(Emitter::new(shape, material.emission, object.motion));
                emitters.len() as u32 - 1
            };
            match &object.shape {
                SceneShape::Sphere(s) => {
                    let id = if emissive {
                        push(Shape::Sphere(*s), &mut emitters)
                    } else {
                        u32::MAX
                    };
                    of_primitive.push(id);
                }
                SceneShape::Mesh(m) if emissive => {
                    let mut f = 0;
                    while f < m.len() {
                        let t = m.triangle(f);
                        if t.is_degenerate() {
                            of_primitive.push(u32::MAX);
                            f += 1;
                            continue;
                        }
                        let pair = (f + 1 < m.len())
                            .then(|| rectangle(&t, &m.triangle(f + 1)))
                            .flatten();
                        if let Some((corner, edge0, edge1)) = pair {
                            let id = push(
                                Shape::Rectangle {
                                    corner,
                                    edge0,
                                    edge1,
                                },
                                &mut emitters,
                            );
                            of_primitive.extend([id, id]);
                            f += 2;
                        } else {
                            let id = push(Shape::Triangle(t), &mut emitters);
                            of_primitive.push(id);
                            f += 1;
                        }
                    }
                }
                SceneShape::Mesh(m) => of_primitive.extend(std::iter::repeat_n(u32::MAX, m.len())),
            }
        }
        let mut total = 0.0f64;
        let mut power_cdf: Vec<f32> = emitters
            .iter()
            .map(|e| {
                total += f64::from(e.power);
                total as f32
            })
            .collect();
        for c in &mut power_cdf {
            *c /= total as f32;
        }
        Self {
            tree: LightTree::new(&emitters),
            emitters,
            of_primitive,
            power_cdf,
        }
    }

    /// Whether the scene has no area light.
    pub(crate) fn is_empty(&self) -> bool {
        self.emitters.is_empty()
    }

    /// The emitter that scene primitive `p` belongs to.
    pub(crate) fn emitter_of(&self, p: u32) -> Option<u32> {
        self.of_primitive
            .get(p as usize)
            .copied()
            .filter(|&e| e != u32::MAX)
    }

    /// The emitter choice at one receiver; `exclude` is the emitter the receiver lies on.
    pub(crate) fn selector(
        &self,
        selection: LightSelection,
        rx: Receiver,
        exclude: Option<u32>,
    ) -> Selector<'_> {
        // One emitter: always it (a sample that cannot light the point contributes 0).
        let root = match selection {
            LightSelection::Tree if self.emitters.len() > 1 => {
                self.tree.root_weights(&self.emitters, &rx, exclude)
            }
            _ => None,
        };
        self.selector_with(selection, rx, exclude, root)
    }

    /// [`Lights::selector`] again at the same receiver, with the root leaf's weights it
    /// computed there ([`Selector::root`]).
    pub(crate) fn selector_with(
        &self,
        selection: LightSelection,
        rx: Receiver,
        exclude: Option<u32>,
        root: Option<Weights>,
    ) -> Selector<'_> {
        Selector {
            lights: self,
            selection,
            rx,
            exclude,
            root,
        }
    }

    /// The share of emitter j in the total power.
    fn power_share(&self, j: u32) -> f32 {
        let j = j as usize;
        self.power_cdf[j] - if j == 0 { 0.0 } else { self.power_cdf[j - 1] }
    }

    /// Whether some emitter may subtend a solid angle of `omega` or more from the receiver:
    /// decided exactly for a handful of emitters (a cheap bound first), by the light tree's
    /// root sphere for more.
    pub(crate) fn some_solid_angle_reaches(
        &self,
        rx: &Receiver,
        omega: f32,
        angles: &mut SolidAngles,
    ) -> bool {
        if self.emitters.len() > tree::LEAF_SIZE {
            return self.tree.solid_angle_bound(rx.point) >= omega;
        }
        if self
            .emitters
            .iter()
            .all(|e| e.solid_angle_upper(rx) < omega)
        {
            return false;
        }
        angles.get(self, rx).iter().any(|&o| o >= omega)
    }

    /// The share of a diffuse receiver's cosine-weighted hemisphere that the emitters cover,
    /// unoccluded: F = (1/π) Σⱼ ∫ cos θ dω over the emitters that can light it (the form
    /// factor to them), exact for a handful of emitters (Lambert's formula, or the selector's
    /// weights when it has them); 0 for more. Below ½ only a bound is returned: Σ Ω/π, or the
    /// cheaper Σ min(2π, A/h²)/π with h the distance to an emitter's plane.
    pub(crate) fn coverage(
        &self,
        rx: &Receiver,
        selector: &Selector<'_>,
        angles: &mut SolidAngles,
    ) -> f32 {
        use std::f32::consts::{FRAC_PI_2, PI};
        if self.emitters.len() > tree::LEAF_SIZE {
            return 0.0;
        }
        let bound: f32 = self.emitters.iter().map(|e| e.solid_angle_upper(rx)).sum();
        if bound < FRAC_PI_2 {
            return bound / PI;
        }
        let share = |j: usize, importance: f32| {
            importance / (PI * emitter::mean(self.emitters[j].radiance))
        };
        if let Some(w) = &selector.root {
            return w.weights()[..self.emitters.len()]
                .iter()
                .enumerate()
                .map(|(j, &i)| share(j, i))
                .sum();
        }
        // F ≤ Ω/π: the exact solid angles settle most points without Lambert's formula.
        let omega: f32 = angles.get(self, rx).iter().sum();
        if omega < FRAC_PI_2 {
            return omega / PI;
        }
        (0..self.emitters.len())
            .filter(|&j| Some(j as u32) != selector.exclude)
            .map(|j| share(j, self.emitters[j].importance(rx)))
            .sum()
    }

    /// The nearest emitter other than `exclude` along `ray`: `(emitter, t, point, normal)`.
    pub(crate) fn intersect(
        &self,
        ray: &Ray,
        exclude: Option<u32>,
    ) -> Option<(u32, f32, Vec3, Vec3)> {
        self.tree.intersect(&self.emitters, ray, exclude)
    }
}

/// The exact solid angles of a handful of emitters from one receiver, computed once, when
/// first needed.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct SolidAngles {
    angles: Option<([f32; tree::LEAF_SIZE], usize)>,
}

impl SolidAngles {
    /// The solid angles of the emitters (empty if there are more than a handful).
    pub(crate) fn get(&mut self, lights: &Lights, rx: &Receiver) -> &[f32] {
        let (a, n) = self.angles.get_or_insert_with(|| {
            let mut a = [0.0; tree::LEAF_SIZE];
            let n = lights.emitters.len();
            if n > tree::LEAF_SIZE {
                return (a, 0);
            }
            for (o, e) in a.iter_mut().zip(&lights.emitters) {
                *o = e.solid_angle(rx);
            }
            (a, n)
        });
        &a[..*n]
    }
}

/// How light samples choose an emitter at one receiver.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Selector<'a> {
    lights: &'a Lights,
    selection: LightSelection,
    rx: Receiver,
    exclude: Option<u32>,
    /// The root leaf's weights (with a handful of emitters), computed once.
    root: Option<Weights>,
}

impl Selector<'_> {
    /// The root leaf's weights at the receiver, if the light tree is one leaf.
    pub(crate) fn root(&self) -> Option<Weights> {
        self.root
    }

    /// The share of the total power of the emitter the receiver lies on (0 if none).
    fn excluded_power(&self) -> f32 {
        self.exclude.map_or(0.0, |j| self.lights.power_share(j))
    }

    /// Whether a light sample needs its 1-D number: not when only one emitter can be chosen.
    pub(crate) fn chooses(&self) -> bool {
        if self.lights.emitters.len() == 1 {
            return false;
        }
        match (self.selection, &self.root) {
            (LightSelection::All, _) => false,
            (LightSelection::Tree, Some(w)) => w.choices() > 1,
            _ => self.lights.emitters.len() > 1,
        }
    }

    /// One emitter for a light sample with the number `u`, and its probability (not for
    /// [`LightSelection::All`], which samples each).
    pub(crate) fn select(&self, u: f32) -> Option<(u32, f32)> {
        let l = self.lights;
        if l.emitters.len() == 1 && self.selection != LightSelection::All {
            return (self.exclude != Some(0)).then_some((0, 1.0));
        }
        match self.selection {
            LightSelection::Tree => {
                l.tree
                    .sample(&l.emitters, &self.rx, self.exclude, self.root.as_ref(), u)
            }
            LightSelection::Power => {
                // Renormalised without the excluded emitter: u scaled onto the rest.
                let skip = self.excluded_power();
                let mut u = u * (1.0 - skip);
                if let Some(j) = self.exclude {
                    let lo = if j == 0 {
                        0.0
                    } else {
                        l.power_cdf[j as usize - 1]
                    };
                    if u >= lo {
                        u += skip;
                    }
                }
                let j = l
                    .power_cdf
                    .partition_point(|&c| c <= u)
                    .min(l.power_cdf.len() - 1) as u32;
                let p = l.power_share(j) / (1.0 - skip);
                (Some(j) != self.exclude && p > 0.0).then_some((j, p))
            }
            LightSelection::All => unreachable!("LightSelection::All samples every emitter"),
        }
    }

    /// The probability that [`Selector::select`] chooses emitter `j`; for
    /// [`LightSelection::All`], 1 if `j` is sampled at all.
    pub(crate) fn pmf(&self, j: u32) -> f32 {
        let l = self.lights;
        if Some(j) == self.exclude {
            return 0.0;
        }
        if l.emitters.len() == 1 && self.selection != LightSelection::All {
            return 1.0;
        }
        match self.selection {
            LightSelection::Tree => {
                l.tree
                    .pmf(&l.emitters, &self.rx, self.exclude, self.root.as_ref(), j)
            }
            LightSelection::Power => l.power_share(j) / (1.0 - self.excluded_power()),
            LightSelection::All => f32::from(u8::from(l.emitters[j as usize].can_light(&self.rx))),
        }
    }
}

#[cfg(test)]
mod tests;
