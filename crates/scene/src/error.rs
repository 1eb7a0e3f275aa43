//! What can be wrong with a scene, named by the object, material or field at fault.

use thiserror::Error;

/// A scene that cannot be rendered. Every variant names the camera field, material, object or
/// light at fault; loaders in `strahl-io` add the file, table and key.
#[derive(Clone, Debug, Error, PartialEq)]
#[non_exhaustive]
pub enum SceneError {
    /// A number is NaN or infinite.
    #[error("{what} is not a finite number ({value})")]
    NonFinite {
        /// The field, e.g. "material `white`: diffuse".
        what: String,
        /// The offending value.
        value: f32,
    },
    /// A number lies outside the range the field accepts.
    #[error("{what} = {value} is outside {range}")]
    OutOfRange {
        /// The field.
        what: String,
        /// The offending value.
        value: f32,
        /// The accepted range, e.g. "[0, 1]".
        range: &'static str,
    },
    /// A camera that cannot form an image.
    #[error("camera: {0}")]
    Camera(String),
    /// An object refers to a material that is not defined.
    #[error("object `{object}` uses the undefined material `{material}`")]
    UnknownMaterial {
        /// The object.
        object: String,
        /// The missing material's name.
        material: String,
    },
    /// A material refers to a texture the scene does not have.
    #[error("material `{material}` uses texture {index}, but the scene has {textures}")]
    UnknownTexture {
        /// The material.
        material: String,
        /// The texture index.
        index: u32,
        /// The number of textures.
        textures: usize,
    },
    /// Two materials or two objects share a name.
    #[error("two {kind}s are named `{name}`")]
    DuplicateName {
        /// "material" or "object".
        kind: &'static str,
        /// The name.
        name: String,
    },
    /// A mesh's face refers to a vertex it does not have.
    #[error("object `{object}`: face {face} refers to vertex {index}, but the mesh has {vertices}")]
    BadIndex {
        /// The object.
        object: String,
        /// The face (0-based).
        face: usize,
        /// The vertex index.
        index: u32,
        /// The number of vertices.
        vertices: usize,
    },
    /// A mesh's vertex attribute (normals, texture coordinates, colours) has neither none nor
    /// one value per vertex.
    #[error("object `{object}`: {count} {attribute} for {vertices} vertices")]
    AttributeCount {
        /// The object.
        object: String,
        /// "normals", "texture coordinates" or "colours".
        attribute: &'static str,
        /// How many values it has.
        count: usize,
        /// The number of vertices.
        vertices: usize,
    },
    /// A transform that would turn an analytic sphere into an ellipsoid, or is singular.
    #[error("object `{object}`: {reason}")]
    BadTransform {
        /// The object.
        object: String,
        /// Why.
        reason: &'static str,
    },
    /// A size beyond what the renderer is built for.
    #[error("{what} = {value} exceeds the limit {limit}")]
    TooLarge {
        /// The field.
        what: String,
        /// The size.
        value: u64,
        /// The limit.
        limit: u64,
    },
    /// A scene with nothing to render.
    #[error("the scene has no objects with a non-degenerate surface")]
    Empty,
}

/// Checks that every component is finite.
pub(crate) fn finite3(what: impl FnOnce() -> String, v: glam::Vec3) -> Result<(), SceneError> {
    match v.to_array().into_iter().find(|c| !c.is_finite()) {
        Some(value) => Err(SceneError::NonFinite {
            what: what(),
            value,
        }),
        None => Ok(()),
    }
}

/// Checks that `v` is finite and within `[lo, hi]` (or `[lo, hi)` when `open_hi`).
pub(crate) fn range(
    what: impl Fn() -> String,
    v: f32,
    lo: f32,
    hi: f32,
    open_hi: bool,
    range: &'static str,
) -> Result<(), SceneError> {
    if !v.is_finite() {
        return Err(SceneError::NonFinite {
            what: what(),
            value: v,
        });
    }
    let above = if open_hi { v >= hi } else { v > hi };
    if v < lo || above {
        return Err(SceneError::OutOfRange {
            what: what(),
            value: v,
            range,
        });
    }
    Ok(())
}
