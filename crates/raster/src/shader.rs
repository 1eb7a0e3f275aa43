//! The programmable stages: lighting per vertex and shading per fragment, as a trait.
//!
//! The pipeline's fixed stages (traversal, trivial accept/reject, culling, viewing transform,
//! clipping, rasterization, z-buffer, display) call a [`Shader`] at two points, as a GPU calls
//! its vertex and fragment programs:
//!
//! - *lighting* ([`Shader::vertex`], once per vertex of each [`Batch`], before clipping, and
//!   [`Shader::face`], once per triangle): up to [`ATTRS`] numbers per vertex, interpolated
//!   perspective-correctly across the triangle, and one constant per triangle;
//! - *shading* ([`Shader::fragment`], once per fragment that passes the depth test): the colour
//!   from the interpolated numbers.
//!
//! The built-in [`Shading`](crate::Shading) modes are one implementation
//! ([`SceneShader`](crate::SceneShader)); a user's own shading is another, passed to
//! [`Pipeline::render_with`](crate::Pipeline::render_with) without forking the pipeline. A
//! shader may also wrap another and change its output (an inserted stage).

use glam::Vec3;

use crate::clip::ATTRS;
use crate::front::Batch;

/// Lighting and shading, called by the pipeline; one required method, [`Shader::fragment`].
/// `Sync`, because tiles shade in parallel.
pub trait Shader: Sync {
    /// The attributes carried by vertex `vertex` of `batch` (e.g. a Gouraud colour). The
    /// default carries the world position in `[0..3]` and the unit normal in `[3..6]`, what
    /// per-pixel lighting needs.
    fn vertex(&self, batch: &Batch, vertex: usize) -> [f32; ATTRS] {
        let mut attrs = [0.0; ATTRS];
        attrs[..3].copy_from_slice(&batch.mesh.positions[vertex].to_array());
        attrs[3..6].copy_from_slice(&batch.mesh.normals[vertex].to_array());
        attrs
    }

    /// A constant of face `face` of `batch` handed to every fragment of it (flat shading).
    /// The default is zero.
    fn face(&self, batch: &Batch, face: usize) -> Vec3 {
        let _ = (batch, face);
        Vec3::ZERO
    }

    /// Whether [`Shader::discard`] may discard anything; when false (the default) the
    /// pipeline skips the alpha test.
    fn discards(&self) -> bool {
        false
    }

    /// Whether the fragment is discarded before the depth test (an alpha test: a cut-out
    /// surface writes neither depth nor colour there), asked only if [`Shader::discards`].
    /// `face_constant` is not set yet (zero). The default keeps every fragment.
    fn discard(&self, fragment: &ShadeInput<'_>) -> bool {
        let _ = fragment;
        false
    }

    /// The colour (linear radiance) of a fragment that passed the depth test.
    fn fragment(&self, fragment: &ShadeInput<'_>) -> Vec3;
}

/// What the shading stage knows about a fragment.
#[derive(Clone, Copy, Debug)]
pub struct ShadeInput<'a> {
    /// The object's triangles.
    pub batch: &'a Batch,
    /// The face of `batch` the fragment belongs to.
    pub face: u32,
    /// Column.
    pub x: u32,
    /// Row.
    pub y: u32,
    /// Depth Z ∈ [0, 1].
    pub depth: f32,
    /// The perspective-correct interpolation of [`Shader::vertex`]'s attributes.
    pub attrs: &'a [f32; ATTRS],
    /// [`Shader::face`] of the face.
    pub face_constant: Vec3,
}
