//! The pipeline: the stages composed over a [`Scene`].
//!
//! [`Pipeline::render`] runs, in order,
//!
//! ```text
//! traverse ─→ front_end ───────────────────────────────────→ back_end ──→ Render
//! (scene       (trivial accept/reject, culling, lighting,     (rasterization, z-buffer,
//!  traversal,   viewing transform, clipping)                   shading, display)
//!  modeling)
//! ```
//!
//! [`traverse`] yields [`Batch`]es,
//! [`front_end`] a [`Geometry`] of screen triangles and
//! [`back_end`] the [`Render`]. Each is public: to replace or insert a
//! stage, call them yourself (transform the batches, filter the triangles) or pass your own
//! [`Shader`] to [`Pipeline::render_with`]. The three lecture variants are presets:
//! [`Pipeline::gouraud`], [`Pipeline::phong`] and [`Pipeline::baked`] (radiosity + Gouraud).
//!
//! The primitive ids in the item buffer are those of [`Scene::primitives`]: faces of meshes
//! and one id per sphere, counted over the objects in order.

use std::fmt;
use std::ops::AddAssign;

use glam::Vec3;
use strahl_sampling::PixelPattern;
use strahl_scene::{Image, LightUse, Scene, Unlit};

use crate::back::back_end;
use crate::front::{Batch, Geometry, front_end, traverse};
use crate::raster::{DepthBuffer, ItemBuffer};
use crate::shade::{SceneShader, Shading};
use crate::shader::Shader;
use crate::view::View;

/// The renderer's configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct Pipeline {
    /// How pixel colours are computed.
    pub shading: Shading,
    /// Whether back-facing triangles are discarded before clipping.
    pub cull_back_faces: bool,
    /// Rings of a sphere's tessellation (it has twice as many segments around).
    pub sphere_rings: u32,
    /// Supersampling: the sample positions in each pixel; `None` samples the pixel centre.
    pub samples: Option<PixelPattern>,
    /// Rows per tile of the back end (tiles rasterize in parallel; the image does not depend
    /// on it).
    pub tile_rows: u32,
}

impl Default for Pipeline {
    /// Gouraud shading, no culling, 24 rings per sphere.
    fn default() -> Self {
        Self {
            shading: Shading::Gouraud,
            cull_back_faces: false,
            sphere_rings: 24,
            samples: None,
            tile_rows: 16,
        }
    }
}

/// Counts per stage.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Objects whose box lies outside the view volume (skipped whole).
    pub objects_rejected: usize,
    /// Objects whose box lies inside it (their triangles skip clipping).
    pub objects_accepted: usize,
    /// Triangles that entered the pipeline (of objects not rejected).
    pub triangles: usize,
    /// Back-facing triangles culled.
    pub triangles_culled: usize,
    /// Triangles cut by the clipping planes.
    pub triangles_clipped: usize,
    /// Triangles found outside the view volume by clipping.
    pub triangles_rejected: usize,
    /// Triangles created by clipping (replacing the ones cut).
    pub triangles_created: usize,
    /// Pixel centres covered by rasterized triangles.
    pub fragments: usize,
    /// Fragments that passed the depth test and were shaded.
    pub fragments_shaded: usize,
    /// Fragments that failed the depth test.
    pub depth_failures: usize,
    /// Set by [`Pipeline::render`] when the scene has no light to shade with
    /// ([`Scene::unlit`]): the image is black but for emitters and the background.
    pub unlit: Option<Unlit>,
}

impl AddAssign for Stats {
    fn add_assign(&mut self, o: Self) {
        self.objects_rejected += o.objects_rejected;
        self.objects_accepted += o.objects_accepted;
        self.triangles += o.triangles;
        self.triangles_culled += o.triangles_culled;
        self.triangles_clipped += o.triangles_clipped;
        self.triangles_rejected += o.triangles_rejected;
        self.triangles_created += o.triangles_created;
        self.fragments += o.fragments;
        self.fragments_shaded += o.fragments_shaded;
        self.depth_failures += o.depth_failures;
        self.unlit = self.unlit.or(o.unlit);
    }
}

/// The pipeline's output.
#[derive(Clone, Debug, PartialEq)]
pub struct Render {
    /// The image (linear radiance).
    pub image: Image,
    /// The z-buffer (depth ∈ [0, 1], +∞ where nothing is visible).
    pub depth: DepthBuffer,
    /// The primitive visible at each pixel.
    pub items: ItemBuffer,
    /// Counts per stage.
    pub stats: Stats,
}

/// Bad input to [`Pipeline::render`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PipelineError {
    /// [`Shading::Baked`] colours that do not match the scene.
    BakedColours {
        /// The object (or `"<objects>"` for the number of lists).
        object: String,
        /// How many were needed.
        expected: usize,
        /// How many were given.
        got: usize,
    },
}

impl fmt::Display for PipelineError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::BakedColours {
                object,
                expected,
                got,
            } => write!(
                f,
                "baked colours of {object}: expected {expected} colours, got {got}"
            ),
        }
    }
}

impl std::error::Error for PipelineError {}

impl Pipeline {
    /// The lecture's "Gouraud shading with z-buffer": lighting per vertex before rasterization.
    #[must_use]
    pub fn gouraud() -> Self {
        Self::default()
    }

    /// The lecture's "Phong shading with z-buffer": lighting per pixel during rasterization.
    #[must_use]
    pub fn phong() -> Self {
        Self {
            shading: Shading::Phong,
            ..Self::default()
        }
    }

    /// The lecture's "radiosity with Gouraud and z-buffer": the given vertex colours (one list
    /// per object, one colour per vertex, see [`Shading::Baked`]) interpolated.
    #[must_use]
    pub fn baked(colours: Vec<Vec<Vec3>>) -> Self {
        Self {
            shading: Shading::Baked(colours),
            ..Self::default()
        }
    }

    /// Renders `scene` from its camera with the built-in [`Shading`].
    ///
    /// # Errors
    /// [`PipelineError::BakedColours`] when baked colours do not match the scene's objects.
    pub fn render(&self, scene: &Scene) -> Result<Render, PipelineError> {
        let batches = traverse(scene, self.sphere_rings);
        if let Shading::Baked(colours) = &self.shading {
            check_baked(scene, &batches, colours)?;
        }
        let view = View::for_bounds(scene.camera(), scene.bounds());
        let lights = scene.point_sources();
        let shader = SceneShader {
            scene,
            lights: &lights,
            shading: &self.shading,
            eye: view.eye,
        };
        let mut render = self.draw(&view, &batches, &shader, background(scene));
        // Baked colours bring their own light.
        if !matches!(self.shading, Shading::Baked(_)) {
            render.stats.unlit = scene.unlit(LightUse::All);
        }
        Ok(render)
    }

    /// Renders `scene` from its camera with a user's `shader` in place of the built-in
    /// lighting and shading stages ([`Pipeline::shading`] is ignored).
    #[must_use]
    pub fn render_with(&self, scene: &Scene, shader: &dyn Shader) -> Render {
        let batches = traverse(scene, self.sphere_rings);
        let view = View::for_bounds(scene.camera(), scene.bounds());
        self.draw(&view, &batches, shader, background(scene))
    }

    /// The stages after traversal on given `batches`: the front end, then the back end over
    /// `background`, at the size of `view`.
    #[must_use]
    pub fn draw(
        &self,
        view: &View,
        batches: &[Batch],
        shader: &dyn Shader,
        background: Vec3,
    ) -> Render {
        let geometry: Geometry = front_end(view, batches, shader, self.cull_back_faces);
        back_end(
            &geometry,
            batches,
            shader,
            view.width,
            view.height,
            background,
            self.samples.as_ref(),
            self.tile_rows.max(1),
        )
    }
}

fn check_baked(
    scene: &Scene,
    batches: &[Batch],
    colours: &[Vec<Vec3>],
) -> Result<(), PipelineError> {
    if colours.len() != batches.len() {
        return Err(PipelineError::BakedColours {
            object: "<objects>".into(),
            expected: batches.len(),
            got: colours.len(),
        });
    }
    for (batch, c) in batches.iter().zip(colours) {
        if c.len() != batch.mesh.positions.len() {
            return Err(PipelineError::BakedColours {
                object: scene.objects()[batch.object].name.clone(),
                expected: batch.mesh.positions.len(),
                got: c.len(),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
#[path = "pipeline_tests.rs"]
mod tests;

/// The colour of pixels no triangle covers: the background, or an environment's mean radiance
/// (the rasterizer draws no environment image).
fn background(scene: &Scene) -> Vec3 {
    scene
        .environment()
        .map_or(scene.background(), |e| e.mean_radiance())
}
