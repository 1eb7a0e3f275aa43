//! The tracer `strahl render` configures from its flags: Whitted, distributed or path tracing,
//! or photon mapping.

use strahl::geometry::Intersect;
use strahl::sampling::Pattern;
use strahl::scene::{Part, Scene};
use strahl::trace::{
    Adaptive, Cancelled, Control, DirectLight, Distributed, EmitterSampling, LightSelection, Pass,
    PathTracer, Render, Roulette, Sppm, Strategy, Whitted,
};

use crate::args::{DirectArg, EmitterSamplingArg, Pipeline, RenderArgs, SelectionArg};

/// The pattern of `--pattern`, or its default: the pixel centre for one sample, else the
/// distributed tracer's default (Sobol') for the pipelines that trace it, jittered for the
/// others.
pub(crate) fn pattern(a: &RenderArgs) -> Pattern {
    a.pattern.unwrap_or(if a.spp() == 1 {
        Pattern::Grid
    } else if matches!(
        a.pipeline,
        Pipeline::Distributed | Pipeline::RadiosityTrace | Pipeline::Path | Pipeline::Photon
    ) {
        Distributed::default().base.pattern
    } else {
        Pattern::Jittered
    })
}

/// The tracer the arguments describe.
pub(crate) fn whitted(a: &RenderArgs) -> Whitted {
    let d = Whitted::default();
    let adaptive = a.adaptive.then(|| {
        let da = Adaptive::default();
        Adaptive {
            threshold: a.adaptive_threshold.unwrap_or(da.threshold),
            max_level: a.adaptive_depth.unwrap_or(da.max_level),
        }
    });
    Whitted {
        max_depth: a.max_depth(),
        min_weight: a.min_weight.unwrap_or(d.min_weight),
        samples_per_pixel: a.spp(),
        pattern: pattern(a),
        adaptive,
        fresnel: a.fresnel,
        seed: a.seed,
        ..d
    }
}

/// The distributed tracer's direct-light settings from `--direct`, `--light-selection` and
/// `--emitter-sampling` (each not given: the library's default).
pub(crate) fn direct(a: &RenderArgs) -> DirectLight {
    let d = DirectLight::default();
    DirectLight {
        strategy: a.direct.map_or(d.strategy, |s| match s {
            DirectArg::Light => Strategy::Light,
            DirectArg::Brdf => Strategy::Brdf,
            DirectArg::Mis => Strategy::Mis,
        }),
        selection: a.light_selection.map_or(d.selection, |s| match s {
            SelectionArg::All => LightSelection::All,
            SelectionArg::Power => LightSelection::Power,
            SelectionArg::Tree => LightSelection::Tree,
        }),
        sampling: a.emitter_sampling.map_or(d.sampling, |s| match s {
            EmitterSamplingArg::Area => EmitterSampling::Area,
            EmitterSamplingArg::SolidAngle => EmitterSampling::SolidAngle,
            EmitterSamplingArg::Projected => EmitterSampling::Projected,
        }),
    }
}

/// The settings of `direct` as a JSON object.
pub(crate) fn direct_json(d: &DirectLight) -> String {
    format!(
        "{{\"strategy\": \"{:?}\", \"selection\": \"{:?}\", \"sampling\": \"{:?}\"}}",
        d.strategy, d.selection, d.sampling
    )
    .to_lowercase()
}

/// The renderer `--pipeline` names, configured by the other flags.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Tracer {
    Whitted(Whitted),
    Distributed(Distributed),
    Path(PathTracer),
    Photon(Sppm),
}

impl Tracer {
    /// The tracer the arguments describe (Whitted for the rasterizer's pipelines, which
    /// `run` hands to [`raster`] or the radiosity pipeline before).
    pub(crate) fn of(a: &RenderArgs) -> Self {
        let distributed = || Distributed {
            base: whitted(a),
            light_samples: a
                .light_samples
                .unwrap_or(Distributed::default().light_samples),
            stratified: true,
            direct: direct(a),
        };
        let path = || {
            let d = PathTracer::default();
            let r = Roulette::default();
            let mut base = distributed();
            base.light_samples = a.light_samples.unwrap_or(d.base.light_samples);
            base.base.min_weight = d.base.base.min_weight;
            PathTracer {
                base,
                roulette: Roulette {
                    depth: a.rr_depth.unwrap_or(r.depth),
                    threshold: a.rr_threshold.unwrap_or(r.threshold),
                    ..r
                },
            }
        };
        match a.pipeline {
            Pipeline::Distributed => Self::Distributed(distributed()),
            Pipeline::Path => Self::Path(path()),
            Pipeline::Photon => {
                let d = Sppm::default();
                Self::Photon(Sppm {
                    base: path(),
                    photons: a.photons.or(d.photons),
                    alpha: a.alpha.unwrap_or(d.alpha),
                    radius: a.radius.or(d.radius),
                })
            }
            Pipeline::Whitted
            | Pipeline::Gouraud
            | Pipeline::Phong
            | Pipeline::Radiosity
            | Pipeline::RadiosityTrace => Self::Whitted(whitted(a)),
        }
    }

    /// The same tracer rendering `part` of the render.
    pub(crate) fn with_part(self, part: Part) -> Self {
        match self {
            Self::Whitted(w) => Self::Whitted(Whitted { part, ..w }),
            Self::Distributed(mut d) => {
                d.base.part = part;
                Self::Distributed(d)
            }
            Self::Path(mut p) => {
                p.base.base.part = part;
                Self::Path(p)
            }
            Self::Photon(mut p) => {
                p.base.base.base.part = part;
                Self::Photon(p)
            }
        }
    }

    /// The distributed settings, for the distributed and the path tracer.
    fn distributed(&self) -> Option<&Distributed> {
        match self {
            Self::Whitted(_) => None,
            Self::Distributed(d)
            | Self::Path(PathTracer { base: d, .. })
            | Self::Photon(Sppm {
                base: PathTracer { base: d, .. },
                ..
            }) => Some(d),
        }
    }

    /// The Whitted settings (all of them, for Whitted; the base, for the others).
    pub(crate) fn base(&self) -> &Whitted {
        match self {
            Self::Whitted(w) => w,
            Self::Distributed(d)
            | Self::Path(PathTracer { base: d, .. })
            | Self::Photon(Sppm {
                base: PathTracer { base: d, .. },
                ..
            }) => &d.base,
        }
    }

    /// Light samples per shading point, for the distributed and the path tracer.
    pub(crate) fn light_samples(&self) -> Option<u32> {
        self.distributed().map(|d| d.light_samples)
    }

    /// The direct-light settings, for the distributed and the path tracer.
    pub(crate) fn direct(&self) -> Option<DirectLight> {
        self.distributed().map(|d| d.direct)
    }

    /// The Russian roulette, for the path tracer.
    pub(crate) fn roulette(&self) -> Option<Roulette> {
        match self {
            Self::Path(p) => Some(p.roulette),
            Self::Photon(p) => Some(p.base.roulette),
            _ => None,
        }
    }

    /// Photon mapping's settings.
    pub(crate) fn photon(&self) -> Option<&Sppm> {
        match self {
            Self::Photon(p) => Some(p),
            _ => None,
        }
    }

    pub(crate) fn render_with(
        &self,
        scene: &Scene,
        geometry: &dyn Intersect,
        control: &Control<'_>,
    ) -> Result<(Render, Vec<Pass>), Cancelled> {
        let alone = |r: Render| (r, Vec::new());
        match self {
            Self::Whitted(w) => w.render_with(scene, geometry, control).map(alone),
            Self::Distributed(d) => d.render_with(scene, geometry, control).map(alone),
            Self::Path(p) => p.render_with(scene, geometry, control).map(alone),
            Self::Photon(p) => p
                .render_with(scene, geometry, control)
                .map(|r| (r.render, r.passes)),
        }
    }
}
