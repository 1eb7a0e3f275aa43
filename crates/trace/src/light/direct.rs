//! The direct-light estimator at one shading point: light samples and BRDF samples, weighted
//! by the power heuristic (see [`DirectLight`](crate::DirectLight)).

use glam::Vec3;
use strahl_geometry::{Intersect, Ray, SurfacePoint};
use strahl_scene::Material;

use super::brdf::Lobes;
use super::emitter::{Prepared, Receiver};
use super::{
    DirectLight, LightSelection, Lights, Selector, SolidAngles, Strategy, Weights, positive,
};
use crate::optics::reflect;
use crate::sampler::Dist;
use crate::stats::RenderStats;

/// What the estimator needs to know of the shading point.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Shading<'a> {
    pub(crate) at: &'a SurfacePoint,
    /// The unit (shading) normal, turned toward the viewer.
    pub(crate) normal: Vec3,
    /// The unit geometric normal on the viewer's side: a direction below it carries no light,
    /// whatever the shading normal says.
    pub(crate) geometric: Vec3,
    /// The unit direction of the ray that hit the point.
    pub(crate) eye: Vec3,
    pub(crate) material: &'a Material,
    /// The scene primitive hit (an emitter among them never lights itself).
    pub(crate) primitive: u32,
    pub(crate) time: f32,
    pub(crate) depth: u32,
    /// The lobes of the material's local model at the point (`Lobes::new`), if computed
    /// already (the path tracer's, for the estimators and its continuation); `None`: the
    /// estimators compute them.
    pub(crate) lobes: Option<Lobes>,
}

/// BRDF samples join light samples for an emitter of solid angle Ω at a Phong lobe of
/// exponent n where n Ω ≥ 8π. Sampling a cosⁿ lobe through the light (uniformly over Ω) has
/// a relative variance of about n Ω/(4π) − 1 (the lobe's effective solid angle
/// (∫cosⁿ)²/∫cos²ⁿ is ≈ 4π/n), so this is where it exceeds 1 and BRDF samples, which then
/// mostly land on the light, win; below, the lobe is smooth over the light and the BRDF
/// samples' hit-or-miss noise made multiple importance sampling worse than light samples
/// alone (measured by `cargo bench --bench direct_light -- glossy`).
const BRDF_PAYS: f32 = 8.0 * std::f32::consts::PI;

/// The power heuristic's weight of a sample of the strategy with density `a` (times its
/// sample count) against the other's `b`: a² / (a² + b²).
pub(crate) fn power_heuristic(a: f32, b: f32) -> f32 {
    if !positive(a) {
        0.0
    } else if !positive(b) {
        1.0
    } else {
        let r = b / a;
        1.0 / (1.0 + r * r)
    }
}

/// The estimator's state at one shading point.
struct Estimator<'a> {
    lights: &'a Lights,
    config: DirectLight,
    geometry: &'a dyn Intersect,
    s: &'a Shading<'a>,
    rx: Receiver,
    lobes: Lobes,
    exclude: Option<u32>,
    selector: Selector<'a>,
    /// Light samples per shading point.
    n_light: u32,
    /// The factor of the BRDF density in the weights: B, the BRDF samples per shading point,
    /// or for the path tracer the probability P that its continuation samples the local
    /// model's lobes (its one sample then has density P p_B); 0 where BRDF samples take no
    /// part.
    brdf_scale: f32,
    /// BRDF samples drawn here (B; 0 for the path tracer, whose continuation is the sample).
    n_brdf: u32,
    /// The lights cover half the receiver's cosine-weighted hemisphere or more.
    covered: bool,
    /// The emitters' solid angles, when there are few.
    angles: SolidAngles,
    /// The last emitter prepared for the receiver (its map, warp weights): the K light
    /// samples and the BRDF samples mostly meet the same one.
    cache: Option<(u32, Prepared)>,
}

impl Estimator<'_> {
    /// Whether BRDF samples take part for emitter `j` (see [`BRDF_PAYS`]): always for BRDF
    /// sampling alone; with multiple importance sampling, where the lights cover half the
    /// cosine-weighted hemisphere or more (then for every emitter), or where the Phong lobe is
    /// narrow against the light, n Ω_j(x) ≥ [`BRDF_PAYS`]. Elsewhere the light samples carry emitter
    /// `j` alone (weight 1) and BRDF samples that find it are dropped (weight 0): a
    /// deterministic choice per point and emitter, so the weights still add up to 1.
    fn brdf_for(&mut self, j: u32) -> bool {
        brdf_for(
            self.lights,
            &self.rx,
            (self.n_light, self.brdf_scale, self.covered),
            self.s.material.shininess,
            &mut self.angles,
            j,
        )
    }

    /// What the estimator's weights depend on.
    fn mis(&self) -> Mis {
        Mis {
            rx: self.rx,
            exclude: self.exclude,
            n_light: self.n_light,
            brdf_scale: self.brdf_scale,
            covered: self.covered,
            root: self.selector.root(),
        }
    }

    /// Emitter `j` prepared for the receiver, from the cache when it was the last one.
    fn prepared(&mut self, j: u32) -> Prepared {
        match self.cache {
            Some((k, p)) if k == j => p,
            _ => {
                let p = self.lights.emitters[j as usize].prepare(&self.rx, self.config.sampling);
                self.cache = Some((j, p));
                p
            }
        }
    }

    fn brdf(&self, l: Vec3) -> Vec3 {
        let m = self.s.material;
        m.diffuse_brdf() + m.phong_brdf(reflect(self.s.eye, self.s.normal).dot(l))
    }

    /// f L_e cos θ / (K p_L) · w_L of one light sample on emitter `j` chosen with probability
    /// `pmf`, with the 2-D number `u`.
    fn light_sample(&mut self, j: u32, pmf: f32, u: glam::Vec2, stats: &mut RenderStats) -> Vec3 {
        let prep = self.prepared(j);
        let e = &self.lights.emitters[j as usize];
        let Some(ls) = e.sample_prepared(&self.rx, &prep, u) else {
            return Vec3::ZERO;
        };
        ls.method.count(&mut stats.drawn.light_methods);
        let cos = self.s.normal.dot(ls.direction);
        let f = self.brdf(ls.direction);
        if cos <= 0.0 || f == Vec3::ZERO || self.s.geometric.dot(ls.direction) <= 0.0 {
            return Vec3::ZERO;
        }
        let p_light = pmf * ls.pdf;
        let w = if self.brdf_for(j) {
            let p_brdf = self.lobes.pdf(ls.direction);
            power_heuristic(self.n_light as f32 * p_light, self.brdf_scale * p_brdf)
        } else {
            1.0
        };
        if w == 0.0 {
            return Vec3::ZERO;
        }
        if w < 1.0 {
            stats.drawn.mis_weighted += 1;
        }
        stats.rays.shadow += 1;
        let shadow = self.s.at.spawn_between(&ls.at).with_time(self.s.time);
        if self.geometry.occluded(&shadow) {
            return Vec3::ZERO;
        }
        Self::checked(
            f * e.radiance * (w * cos / (self.n_light as f32 * p_light)),
            stats,
        )
    }

    /// f L_e cos θ / (B p_B) · w_B of one BRDF sample with the numbers (`choice`, `u`).
    fn brdf_sample(&mut self, choice: f32, u: glam::Vec2, stats: &mut RenderStats) -> Vec3 {
        let w_dir = self.lobes.sample(choice, u);
        let cos = self.s.normal.dot(w_dir);
        let p_brdf = self.lobes.pdf(w_dir);
        if cos <= 0.0 || !positive(p_brdf) || self.s.geometric.dot(w_dir) <= 0.0 {
            return Vec3::ZERO;
        }
        // From the point itself, not offset: the direction and the light point then agree
        // with the ones the light samples' density is a function of (an offset origin shifts
        // the light's image near an edge, and the weights would no longer add up to 1 there).
        // Only the lights are tested, and the one the point lies on is skipped; the shadow ray
        // below is offset as usual.
        let ray = Ray::new(self.s.at.point, w_dir).with_time(self.s.time);
        let Some((j, _, y, ny)) = self.lights.intersect(&ray, self.exclude) else {
            return Vec3::ZERO;
        };
        // The back of a light, or a light that the light samples carry alone.
        if ny.dot(w_dir) >= 0.0 || !self.brdf_for(j) {
            return Vec3::ZERO;
        }
        let p_light = if self.n_light > 0 {
            let prep = self.prepared(j);
            let e = &self.lights.emitters[j as usize];
            self.selector.pmf(j) * e.pdf_prepared(&self.rx, &prep, w_dir, y)
        } else {
            0.0
        };
        let e = &self.lights.emitters[j as usize];
        let w = power_heuristic(self.brdf_scale * p_brdf, self.n_light as f32 * p_light);
        if w == 0.0 {
            return Vec3::ZERO;
        }
        if w < 1.0 {
            stats.drawn.mis_weighted += 1;
        }
        let target = SurfacePoint {
            point: y,
            normal: ny,
            magnitude: e.magnitude,
        };
        stats.rays.shadow += 1;
        if self
            .geometry
            .occluded(&self.s.at.spawn_between(&target).with_time(self.s.time))
        {
            return Vec3::ZERO;
        }
        let f = self.brdf(w_dir);
        Self::checked(
            f * e.radiance * (w * cos / (self.n_brdf as f32 * p_brdf)),
            stats,
        )
    }

    /// `c` if finite; else 0, counted (a guard: the maps are built not to produce it).
    fn checked(c: Vec3, stats: &mut RenderStats) -> Vec3 {
        if c.is_finite() {
            c
        } else {
            stats.drawn.dropped += 1;
            Vec3::ZERO
        }
    }
}

/// What the weights of one shading point's estimator depend on: the path tracer keeps it to
/// weight the emitter its continuation finds.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Mis {
    /// The receiver.
    pub(crate) rx: Receiver,
    /// The emitter the point lies on.
    pub(crate) exclude: Option<u32>,
    /// Light samples per shading point (K).
    pub(crate) n_light: u32,
    /// The factor of the BRDF density in the weights (see `Estimator::brdf_scale`).
    pub(crate) brdf_scale: f32,
    /// The lights cover half the receiver's cosine-weighted hemisphere or more.
    pub(crate) covered: bool,
    /// The light tree's choice at the point, when the tree is one leaf: its weights.
    pub(crate) root: Option<Weights>,
}

/// Whether BRDF samples take part for emitter `j` at the receiver `rx` (see
/// `Estimator::brdf_for`), with (K, the BRDF density's factor, covered) of the point: a
/// function of the point alone, so the path tracer's next vertex decides it as the estimator
/// did.
fn brdf_for(
    lights: &Lights,
    rx: &Receiver,
    (n_light, brdf_scale, covered): (u32, f32, bool),
    shininess: f32,
    angles: &mut SolidAngles,
    j: u32,
) -> bool {
    if !positive(brdf_scale) {
        return false;
    }
    if n_light == 0 || covered {
        return true;
    }
    let omega = match angles.get(lights, rx).get(j as usize) {
        Some(&o) => o,
        None => lights.emitters[j as usize].solid_angle(rx),
    };
    shininess * omega >= BRDF_PAYS
}

/// The direct light of the area lights at the shading point `s` toward the viewer.
///
/// `continuation` is `None` for the distributed tracer (the estimator draws its own BRDF
/// samples where they pay); for the path tracer, `Some((P, weights))`: its continuation
/// samples the local model's lobes with probability P, and is the one BRDF sample of density
/// P p_B that the light samples are weighted against (none is drawn here); what the weights
/// depend on goes to `weights`.
pub(crate) fn direct(
    lights: &Lights,
    config: DirectLight,
    geometry: &dyn Intersect,
    s: &Shading<'_>,
    dist: &mut Dist,
    stats: &mut RenderStats,
    continuation: Option<(f32, &mut Mis)>,
) -> Vec3 {
    let Some(lobes) = s.lobes.or_else(|| Lobes::new(s.material, s.normal, s.eye)) else {
        return Vec3::ZERO;
    };
    let k = dist.light_samples;
    let phong = s.material.specular.max_element() > 0.0;
    let rx = Receiver {
        point: s.at.point,
        normal: s.normal,
        time: s.time,
    };
    let exclude = lights.emitter_of(s.primitive);
    let selector = lights.selector(config.selection, rx, exclude);
    // With multiple importance sampling, BRDF samples only where they pay for some emitter:
    // where the lights cover half the cosine-weighted hemisphere of a mostly diffuse point (a
    // room of lights: cosine samples then mostly find one, and the estimate is nearly exact;
    // the furnace's MSE × time is 4× lower with them), or where the Phong lobe is narrow
    // against a light (see [`BRDF_PAYS`]). Not at a diffuse point under a small light (the Cornell box: no lower
    // error, a quarter more time).
    let mis = config.strategy == Strategy::Mis;
    let mut angles = SolidAngles::default();
    let covered =
        mis && lobes.mostly_diffuse() && lights.coverage(&rx, &selector, &mut angles) >= 0.5;
    let pays = mis
        && phong
        && !covered
        && lights.some_solid_angle_reaches(&rx, BRDF_PAYS / s.material.shininess, &mut angles);
    let (n_light, n_brdf) = match config.strategy {
        Strategy::Light => (k, 0),
        Strategy::Brdf => (0, k),
        Strategy::Mis => (k, if covered || pays { k } else { 0 }),
    };
    // The path tracer's continuation takes the BRDF samples' place.
    let (brdf_scale, n_brdf) = match &continuation {
        None => (n_brdf as f32, n_brdf),
        Some((p, _)) if n_brdf > 0 => (*p, 0),
        Some(_) => (0.0, 0),
    };
    let mut est = Estimator {
        lights,
        config,
        geometry,
        s,
        rx,
        lobes,
        exclude,
        selector,
        n_light,
        brdf_scale,
        n_brdf,
        covered,
        angles,
        cache: None,
    };
    let mut sum = Vec3::ZERO;
    if n_light > 0 {
        if config.selection == LightSelection::All {
            for j in 0..lights.emitters.len() as u32 {
                if Some(j) == est.exclude || !lights.emitters[j as usize].can_light(&est.rx) {
                    continue;
                }
                for i in 0..n_light {
                    let (_, u) = dist.light(i, s.depth, false);
                    stats.drawn.light += 1;
                    sum += est.light_sample(j, 1.0, u, stats);
                }
                dist.next_slot(s.depth);
            }
        } else {
            let choose = est.selector.chooses();
            for i in 0..n_light {
                let (choice, u) = dist.light(i, s.depth, choose);
                stats.drawn.light += 1;
                match est.selector.select(choice) {
                    Some((j, pmf)) => sum += est.light_sample(j, pmf, u, stats),
                    None => stats.drawn.no_light += 1,
                }
            }
            dist.next_slot(s.depth);
        }
    }
    for i in 0..n_brdf {
        let (choice, u) = dist.brdf(i, s.depth, est.lobes.chooses());
        stats.drawn.brdf += 1;
        sum += est.brdf_sample(choice, u, stats);
    }
    if n_brdf > 0 {
        dist.next_slot(s.depth);
    }
    if let Some((_, weights)) = continuation {
        *weights = est.mis();
    }
    sum
}

/// A path tracer's bounce from the local model's lobes: the weights of the direct light at
/// the point it left, and the continuation's density.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Bounce {
    pub(crate) mis: Mis,
    pub(crate) shininess: f32,
    /// P p_B(ω) of the direction taken.
    pub(crate) density: f32,
    /// The environment's light samples at the point (0: none, the continuation carries it
    /// alone).
    pub(crate) env_samples: u32,
}

/// The multiple importance sampling weight of the emission of emitter `j`, found at `y`
/// along the unit direction `w` by the continuation of a path from `from`: the power
/// heuristic of the continuation's density against the K light samples' there (0 where the
/// light samples carry emitter `j` alone, 1 where there are none).
pub(crate) fn continuation_weight(
    lights: &Lights,
    config: DirectLight,
    from: &Bounce,
    j: u32,
    w: Vec3,
    y: Vec3,
) -> f32 {
    let mut angles = SolidAngles::default();
    let m = from.mis;
    let share = (m.n_light, m.brdf_scale, m.covered);
    if !brdf_for(lights, &m.rx, share, from.shininess, &mut angles, j) {
        return 0.0;
    }
    if m.n_light == 0 {
        return 1.0;
    }
    let selector = lights.selector_with(config.selection, m.rx, m.exclude, m.root);
    let e = &lights.emitters[j as usize];
    let prep = e.prepare(&m.rx, config.sampling);
    let p_light = selector.pmf(j) * e.pdf_prepared(&m.rx, &prep, w, y);
    power_heuristic(from.density, m.n_light as f32 * p_light)
}
