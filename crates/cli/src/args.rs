//! The command line, as clap parses it.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};
use strahl::sampling::Pattern;

pub(crate) use crate::values::{Pixel, Shutter};
use crate::values::{finite, non_negative, open_unit, part, pixel, positive, shutter};

/// The largest `--spp` (and the most samples adaptive supersampling may take, 4^8 + …).
pub(crate) const MAX_SPP: u32 = 1 << 16;
/// The deepest `--max-depth`: the recursion runs on the stack of the rendering threads.
pub(crate) const MAX_DEPTH: u32 = 256;
/// The deepest `--adaptive-depth` (4^8 sub-squares per pixel at most).
pub(crate) const MAX_ADAPTIVE_DEPTH: u32 = 8;

/// The most `--light-samples` (shadow rays per shading point and area light).
pub(crate) const MAX_LIGHT_SAMPLES: u32 = 1 << 12;

/// strahl: classic global illumination (Whitted, distributed and path tracing, photon mapping,
/// radiosity, rasterization) from the command line.
#[derive(Debug, Parser)]
#[command(name = "strahl", version, about, long_about = None)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub(crate) enum Command {
    /// Render a scene to a PNG or EXR image.
    Render(Box<RenderArgs>),
    /// Describe a scene: camera, objects, primitives, materials, lights, features.
    Info(InfoArgs),
    /// Merge the partial films of a render split by `strahl render --part K/N` into its image,
    /// equal bit for bit to the image of one process.
    Merge(MergeArgs),
    /// Render a scene with every pipeline at several settings; time and error against one
    /// reference, as a Markdown and CSV table and an error-versus-time SVG plot.
    Compare(CompareArgs),
}

/// The rendering pipelines.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum Pipeline {
    /// Recursive ray tracing: shadow rays, Phong, ideal reflection and refraction.
    Whitted,
    /// Distributed ray tracing: Whitted's settings plus soft shadows, glossy reflection and
    /// refraction, depth of field and motion blur.
    Distributed,
    /// The rasterizer with a z-buffer, the local model at the vertices, colours interpolated.
    Gouraud,
    /// The rasterizer with a z-buffer, normals interpolated, the local model per pixel.
    Phong,
    /// Radiosity (diffuse interreflection of the area lights), displayed by the rasterizer
    /// with Gouraud interpolation of the vertex radiosities.
    Radiosity,
    /// Radiosity for the indirect diffuse light, then distributed ray tracing for the view
    /// (direct light by shadow rays, mirrors and glass by rays).
    RadiosityTrace,
    /// Path tracing: the distributed tracer's direct light at every bounce of one path per
    /// sample, indirect light on every surface, paths ended by Russian roulette.
    Path,
    /// Stochastic progressive photon mapping: --spp passes of camera paths to visible points
    /// and photons from the lights; caustics, and every other light.
    Photon,
}

/// `--direct`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum DirectArg {
    /// Shadow rays toward points sampled on the lights.
    Light,
    /// Directions sampled from the BRDF that find the lights.
    Brdf,
    /// Both, by multiple importance sampling (power heuristic), where a Phong lobe is.
    Mis,
}

/// `--light-selection`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum SelectionArg {
    /// Every area light gets the light samples.
    All,
    /// One light per sample, in proportion to its power.
    Power,
    /// One light per sample, through the light tree.
    Tree,
}

/// `--emitter-sampling`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum EmitterSamplingArg {
    /// Uniform in area.
    Area,
    /// Uniform in solid angle.
    SolidAngle,
    /// In solid angle, warped by the receiver's cosine.
    Projected,
}

/// `--form-factors`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum FormFactorArg {
    /// The contour integral, with shadow rays for visibility (O(n²)).
    Analytic,
    /// Hemicubes rendered with the rasterizer's item buffer.
    Hemicube,
    /// Cosine-distributed rays per patch.
    Raycast,
}

/// `--solver`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum SolverArg {
    /// Jacobi iteration.
    Jacobi,
    /// Gauss–Seidel (gathering).
    GaussSeidel,
    /// Progressive refinement (shooting), with the ambient term for display.
    Progressive,
}

impl Pipeline {
    /// The name on the command line.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Self::Whitted => "whitted",
            Self::Distributed => "distributed",
            Self::Gouraud => "gouraud",
            Self::Phong => "phong",
            Self::Radiosity => "radiosity",
            Self::RadiosityTrace => "radiosity-trace",
            Self::Path => "path",
            Self::Photon => "photon",
        }
    }

    /// Whether this is a ray tracer (not the rasterizer).
    pub(crate) fn is_tracer(self) -> bool {
        matches!(
            self,
            Self::Whitted | Self::Distributed | Self::Path | Self::Photon
        )
    }
}

/// `strahl render`.
#[derive(Debug, Args)]
pub(crate) struct RenderArgs {
    /// The scene: a .toml, .obj, .gltf or .glb file [default: the built-in Cornell box].
    pub(crate) scene: Option<PathBuf>,
    /// The renderer.
    #[arg(long, value_enum, default_value_t = Pipeline::Whitted)]
    pub(crate) pipeline: Pipeline,
    /// Light from far away, in place of the background: an equirectangular image (EXR, or
    /// PNG / JPEG in sRGB; the top row up) or a uniform radiance R,G,B [default: the scene's,
    /// if any].
    #[arg(long, value_name = "FILE.exr|R,G,B")]
    pub(crate) environment: Option<String>,
    /// Image width in pixels [default: the scene camera's].
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    pub(crate) width: Option<u32>,
    /// Image height in pixels [default: the scene camera's].
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    pub(crate) height: Option<u32>,
    /// Samples per pixel (at most 65536) [default: 16 for distributed, radiosity-trace and
    /// path, else 1].
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=i64::from(MAX_SPP)))]
    pub(crate) spp: Option<u32>,
    /// Where the samples go in the pixel: grid, random, jitter, poisson or sobol (Owen-scrambled
    /// Sobol' points; the distributed tracer then draws every dimension from them) [default:
    /// grid for 1 sample per pixel (the pixel centre), else sobol for distributed,
    /// radiosity-trace and path, jitter for the others].
    #[arg(long)]
    pub(crate) pattern: Option<Pattern>,
    /// Adaptive supersampling (corners, subdivided where they differ) instead of --spp.
    #[arg(long)]
    pub(crate) adaptive: bool,
    /// The radiance difference between corners that subdivides [default: 0.3].
    #[arg(long, requires = "adaptive", value_parser = non_negative)]
    pub(crate) adaptive_threshold: Option<f32>,
    /// The deepest subdivision, 0 to 8 [default: 3].
    #[arg(long, requires = "adaptive", value_parser = clap::value_parser!(u32).range(..=i64::from(MAX_ADAPTIVE_DEPTH)))]
    pub(crate) adaptive_depth: Option<u32>,
    /// The deepest reflection or refraction ray, 0 (eye rays only) to 256 [default: 5; for
    /// path, no cap: Russian roulette ends paths, and D caps them at D bounces].
    #[arg(long, value_parser = clap::value_parser!(u32).range(..=i64::from(MAX_DEPTH)))]
    pub(crate) max_depth: Option<u32>,
    /// Adaptive depth control: skip reflection/refraction rays of smaller weight [default: 1/255].
    #[arg(long, value_parser = non_negative)]
    pub(crate) min_weight: Option<f32>,
    /// Split transmission by the Fresnel reflectance.
    #[arg(long)]
    pub(crate) fresnel: bool,
    /// Distributed, radiosity-trace and path: light samples per shading point (each to one
    /// area light; to every one with --light-selection all), 1 to 4096 [default: 2; 1 for
    /// path].
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=i64::from(MAX_LIGHT_SAMPLES)))]
    pub(crate) light_samples: Option<u32>,
    /// Distributed: the direct light of area lights by light samples, BRDF samples, or both
    /// combined by multiple importance sampling [default: mis].
    #[arg(long, value_enum)]
    pub(crate) direct: Option<DirectArg>,
    /// Distributed: which area light a light sample goes to [default: tree].
    #[arg(long, value_enum)]
    pub(crate) light_selection: Option<SelectionArg>,
    /// Distributed: how a point on the chosen area light is drawn [default: projected].
    #[arg(long, value_enum)]
    pub(crate) emitter_sampling: Option<EmitterSamplingArg>,
    /// Path: the bounces traced before Russian roulette plays [default: 5].
    #[arg(long, value_parser = clap::value_parser!(u32).range(..=i64::from(MAX_DEPTH)))]
    pub(crate) rr_depth: Option<u32>,
    /// Path: the throughput below which a path's survival probability falls (min(T / t,
    /// 0.95)); 1 with --rr-depth 5 is Mitsuba's rule [default: 0.1].
    #[arg(long, value_parser = positive)]
    pub(crate) rr_threshold: Option<f32>,
    /// Photon: photons shot per pass, 1 to 2³⁰ [default: one per pixel].
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1 << 30))]
    pub(crate) photons: Option<u32>,
    /// Photon: the initial gather radius in scene units, positive [default: 1 % of the
    /// scene's bounding-box diagonal].
    #[arg(long, value_parser = positive)]
    pub(crate) radius: Option<f32>,
    /// Radiosity-trace: no photon pass (caustics, and the light of point lights and the
    /// environment, left out of the indirect light) [default: a photon pass where the scene
    /// has mirrors, glass, point lights or an environment].
    #[arg(long)]
    pub(crate) no_caustics: bool,
    /// Radiosity-trace: photons the photon pass shoots, 1 to 2³⁰ [default: 2097152].
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1 << 30))]
    pub(crate) caustic_photons: Option<u32>,
    /// Photon: the share α of each pass's photons a pixel keeps, in (0, 1) [default: 2/3].
    #[arg(long, value_parser = open_unit)]
    pub(crate) alpha: Option<f32>,
    /// Distributed: the camera's thin-lens aperture radius in scene units, 0 a pinhole
    /// [default: the scene camera's].
    #[arg(long, value_parser = non_negative)]
    pub(crate) aperture_radius: Option<f32>,
    /// Distributed: the distance of the plane in focus along the view [default: the scene
    /// camera's; needed when the aperture is > 0].
    #[arg(long, value_parser = positive)]
    pub(crate) focus_distance: Option<f32>,
    /// Distributed: the shutter interval for motion blur, OPEN ≤ CLOSE (objects move by their
    /// motion over it) [default: the scene camera's].
    #[arg(long, value_name = "OPEN,CLOSE", value_parser = shutter, allow_hyphen_values = true)]
    pub(crate) shutter: Option<Shutter>,
    /// The seed of the sample patterns.
    #[arg(long, default_value_t = 0)]
    pub(crate) seed: u64,
    /// Rendering threads [default: all cores]; the image is the same for any number.
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..))]
    pub(crate) threads: Option<u16>,
    /// PNG exposure in stops (values times 2^E before the sRGB curve).
    #[arg(long, default_value_t = 0.0, value_parser = finite, allow_negative_numbers = true)]
    pub(crate) exposure: f32,
    /// The image: .png (8-bit sRGB) or .exr (linear 32-bit float); the folder is created.
    #[arg(long, default_value = "out/render.png")]
    pub(crate) out: PathBuf,
    /// Write the render statistics as JSON (rays by kind, stop reasons, time).
    #[arg(long, value_name = "FILE.json")]
    pub(crate) stats: Option<PathBuf>,
    /// Radiosity: the largest patch area (scene units²) [default: --patches 2000].
    #[arg(long, value_parser = positive, conflicts_with = "patches")]
    pub(crate) patch_area: Option<f32>,
    /// Radiosity: about this many patches, whatever the scene's unit [default: 2000].
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
    pub(crate) patches: Option<u32>,
    /// Radiosity: how form factors are computed [default: raycast].
    #[arg(long)]
    pub(crate) form_factors: Option<FormFactorArg>,
    /// Radiosity: hemicube cells across its top face, 2 to 4096 [default: 64].
    #[arg(long, value_parser = clap::value_parser!(u32).range(2..=4096))]
    pub(crate) hemicube_resolution: Option<u32>,
    /// Radiosity: rays per patch of ray-cast form factors, 1 to 1048576 [default: 1024].
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1_048_576))]
    pub(crate) ff_rays: Option<u32>,
    /// Radiosity: ray-cast the entries of emitting patches too (by default they are computed
    /// by the contour integral with 16 shadow rays).
    #[arg(long)]
    pub(crate) raycast_emitters: bool,
    /// Radiosity: Gauss–Legendre points per side of analytic form factors, 1 to 64 [default: 8, within 10⁻⁴ of closed forms].
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=64))]
    pub(crate) ff_points: Option<u32>,
    /// Radiosity: the solver [default: gauss-seidel].
    #[arg(long)]
    pub(crate) solver: Option<SolverArg>,
    /// Radiosity: stop at this relative residual (or unshot power fraction) [default: 1e-4].
    #[arg(long, value_parser = non_negative)]
    pub(crate) tolerance: Option<f32>,
    /// Radiosity: stop after this many sweeps (or shots) [default: 200; progressive 100000].
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    pub(crate) max_iterations: Option<u32>,
    /// Radiosity: do not average Fᵢⱼ for reciprocity (progressive then computes rows on demand).
    #[arg(long)]
    pub(crate) no_reciprocity: bool,
    /// Radiosity: hierarchical radiosity (quadtrees of the scene's faces, links refined by an
    /// error estimate, faces cut along contact lines) instead of a uniform mesh.
    #[arg(long)]
    pub(crate) hierarchical: bool,
    /// Hierarchical radiosity: the error a link may cause at its receiver, relative to the
    /// mean emitted exitance [default: 0.05].
    #[arg(long, value_parser = positive)]
    pub(crate) hr_tolerance: Option<f32>,
    /// Hierarchical radiosity: the error a link may cause by its source's variation
    /// [default: 0.0015].
    #[arg(long, value_parser = positive)]
    pub(crate) hr_source_tolerance: Option<f32>,
    /// Hierarchical radiosity: the smallest element, a fraction of the surface area
    /// [default: 1/6000].
    #[arg(long, value_parser = positive)]
    pub(crate) hr_min_area: Option<f32>,
    /// Hierarchical radiosity: do not cut faces along contact lines.
    #[arg(long)]
    pub(crate) no_contact_lines: bool,
    /// Radiosity: write the solved mesh with vertex colours as PLY.
    #[arg(long, value_name = "FILE.ply")]
    pub(crate) radiosity_out: Option<PathBuf>,
    /// Record the ray tree of the eye ray through the centre of pixel X,Y.
    #[arg(long, value_name = "X,Y", value_parser = pixel)]
    pub(crate) ray_tree: Option<Pixel>,
    /// Where the ray tree goes as JSON; its OBJ lines go next to it (same name, .obj).
    #[arg(long, value_name = "FILE.json", default_value = "out/ray-tree.json")]
    pub(crate) ray_tree_out: PathBuf,
    /// Render only part K (0-based) of N of this render, and write its partial film to --out
    /// (whatever its extension; `.part` in the docs) for `strahl merge`.
    #[arg(long, value_name = "K/N", value_parser = part)]
    pub(crate) part: Option<(u32, u32)>,
    /// How --part divides the render: each part a range of every pixel's samples, or every
    /// N-th tile [default: samples].
    #[arg(long, value_enum)]
    pub(crate) split: Option<SplitArg>,
}

impl RenderArgs {
    /// `--spp`, or its default: the library's, 16 for the distributed tracer (alone or after
    /// radiosity, `Distributed::default()`) and the path tracer (`PathTracer::default()`), else 1.
    pub(crate) fn spp(&self) -> u32 {
        self.spp.unwrap_or(match self.pipeline {
            Pipeline::Distributed | Pipeline::RadiosityTrace => {
                strahl::trace::Distributed::default().base.samples_per_pixel
            }
            Pipeline::Path => {
                strahl::trace::PathTracer::default()
                    .base
                    .base
                    .samples_per_pixel
            }
            Pipeline::Photon => {
                strahl::trace::Sppm::default()
                    .base
                    .base
                    .base
                    .samples_per_pixel
            }
            _ => 1,
        })
    }

    /// `--max-depth`, or its default: the library's (`Whitted::default()`, 5; for the path
    /// tracer `PathTracer::default()`, no cap).
    pub(crate) fn max_depth(&self) -> u32 {
        self.max_depth.unwrap_or(match self.pipeline {
            Pipeline::Path | Pipeline::Photon => {
                strahl::trace::PathTracer::default().base.base.max_depth
            }
            _ => strahl::trace::Whitted::default().max_depth,
        })
    }

    /// The radiosity flags that were given, by name (only for `--pipeline radiosity`).
    pub(crate) fn radiosity_flags(&self) -> Vec<&'static str> {
        [
            ("--patch-area", self.patch_area.is_some()),
            ("--patches", self.patches.is_some()),
            ("--form-factors", self.form_factors.is_some()),
            ("--hemicube-resolution", self.hemicube_resolution.is_some()),
            ("--ff-rays", self.ff_rays.is_some()),
            ("--raycast-emitters", self.raycast_emitters),
            ("--ff-points", self.ff_points.is_some()),
            ("--solver", self.solver.is_some()),
            ("--tolerance", self.tolerance.is_some()),
            ("--max-iterations", self.max_iterations.is_some()),
            ("--no-reciprocity", self.no_reciprocity),
            ("--hierarchical", self.hierarchical),
            ("--hr-tolerance", self.hr_tolerance.is_some()),
            ("--hr-source-tolerance", self.hr_source_tolerance.is_some()),
            ("--hr-min-area", self.hr_min_area.is_some()),
            ("--no-contact-lines", self.no_contact_lines),
            ("--radiosity-out", self.radiosity_out.is_some()),
        ]
        .into_iter()
        .filter_map(|(n, on)| on.then_some(n))
        .collect()
    }

    /// The ray tracers' flags that were given, by name (not for the rasterizer).
    pub(crate) fn tracer_flags(&self) -> Vec<&'static str> {
        [
            ("--spp", self.spp.is_some()),
            ("--pattern", self.pattern.is_some()),
            ("--adaptive", self.adaptive),
            ("--adaptive-threshold", self.adaptive_threshold.is_some()),
            ("--adaptive-depth", self.adaptive_depth.is_some()),
            ("--max-depth", self.max_depth.is_some()),
            ("--min-weight", self.min_weight.is_some()),
            ("--fresnel", self.fresnel),
            ("--part", self.part.is_some()),
            ("--split", self.split.is_some()),
            ("--ray-tree", self.ray_tree.is_some()),
            ("--light-samples", self.light_samples.is_some()),
            ("--rr-depth", self.rr_depth.is_some()),
            ("--rr-threshold", self.rr_threshold.is_some()),
            ("--photons", self.photons.is_some()),
            ("--radius", self.radius.is_some()),
            ("--alpha", self.alpha.is_some()),
            ("--no-caustics", self.no_caustics),
            ("--caustic-photons", self.caustic_photons.is_some()),
            ("--direct", self.direct.is_some()),
            ("--light-selection", self.light_selection.is_some()),
            ("--emitter-sampling", self.emitter_sampling.is_some()),
            ("--aperture-radius", self.aperture_radius.is_some()),
            ("--focus-distance", self.focus_distance.is_some()),
            ("--shutter", self.shutter.is_some()),
        ]
        .into_iter()
        .filter_map(|(n, on)| on.then_some(n))
        .collect()
    }
}

/// `strahl compare`.
#[derive(Debug, Args)]
pub(crate) struct CompareArgs {
    /// The scene: a .toml, .obj, .gltf or .glb file [default: the built-in Cornell box].
    pub(crate) scene: Option<PathBuf>,
    /// The reference image (linear EXR, e.g. a converged path tracing by Mitsuba 3) [default:
    /// strahl's own radiosity + ray tracing at 10⁴ patches and 256 spp, rendered first].
    #[arg(long, value_name = "FILE.exr")]
    pub(crate) reference: Option<PathBuf>,
    /// Image size (square) when there is no reference [default: 128].
    #[arg(long, value_parser = clap::value_parser!(u32).range(8..=4096))]
    pub(crate) size: Option<u32>,
    /// Where compare.md, compare.csv and compare.svg go (the folder is created).
    #[arg(long, default_value = "out/compare")]
    pub(crate) out: PathBuf,
    /// One small setting per pipeline (a smoke test).
    #[arg(long)]
    pub(crate) quick: bool,
}

/// How `--part` divides a render.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum SplitArg {
    /// Every part renders the whole image, a range of each pixel's samples.
    Samples,
    /// Part K renders the tiles whose row-major index is K modulo N.
    Tiles,
}

/// `strahl merge`.
#[derive(Debug, Args)]
pub(crate) struct MergeArgs {
    /// The partial films of `strahl render --part K/N`, in any order.
    #[arg(required = true, value_name = "PART")]
    pub(crate) parts: Vec<PathBuf>,
    /// The merged image: .exr (linear) or .png.
    #[arg(long, value_name = "FILE.exr|FILE.png")]
    pub(crate) out: PathBuf,
    /// Write what was merged as JSON: the parts, samples per pixel, the parts' statistics.
    #[arg(long, value_name = "FILE.json")]
    pub(crate) stats: Option<PathBuf>,
    /// Merge the parts that are there even if some are missing (and say how many samples each
    /// pixel got).
    #[arg(long)]
    pub(crate) allow_missing: bool,
    /// PNG exposure in stops, as for `strahl render`.
    #[arg(long, default_value_t = 0.0, value_parser = finite, allow_negative_numbers = true)]
    pub(crate) exposure: f32,
}

/// `strahl info`.
#[derive(Debug, Args)]
pub(crate) struct InfoArgs {
    /// The scene: a .toml, .obj, .gltf or .glb file [default: the built-in Cornell box].
    pub(crate) scene: Option<PathBuf>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory as _;

    #[test]
    fn the_command_line_is_consistent() {
        Cli::command().debug_assert();
    }
}
