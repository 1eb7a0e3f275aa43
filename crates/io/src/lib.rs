//! Scene files and images for strahl.
//!
//! - [`load_scene`]: a TOML scene ([`load_toml`], the format of `docs/scene-format.md`), an
//!   OBJ file with its MTL ([`load_obj`]), or a glTF 2.0 file ([`load_gltf`]), by extension;
//! - [`write_toml`]: a scene as TOML plus one OBJ file per mesh;
//! - [`image`]: EXR in and out (linear float RGB, bit-exact), PNG out (exposure, sRGB);
//! - [`part`]: partial films, the parts of a render split across processes, written and read
//!   with their sums exact;
//! - [`texture`]: PNG and JPEG textures in ([`load_texture`], [`decode_texture`]), for the
//!   loaders' texture maps;
//! - errors arranged by who is at fault: [`LoadError`] and [`image::ImageError`]. Bad input is an error naming the file,
//!   and the table (or object, or line) and key; it never panics.
//!
//! **Paths.** This crate is also `strahl::io` in the facade crate `strahl`, and its
//! examples' `strahl_io::…`, `strahl_scene::…` and `glam::…` are `strahl::io::…`,
//! `strahl::scene::…` and `strahl::glam::…` there: a crate that depends on `strahl` alone
//! writes those (the facade's [`paths` page](https://docs.rs/strahl/latest/strahl/paths/)
//! has an example per crate).

mod error;
pub mod gltf;
pub mod image;
pub mod obj;
pub mod part;
pub mod texture;
pub mod toml_scene;

use std::path::Path;

pub use error::{LoadError, MAX_FILE_BYTES};
#[doc(inline)]
pub use gltf::{GltfReport, load_gltf, load_gltf_with_report};
#[doc(inline)]
pub use obj::{DEFAULT_MATERIAL, OBJ_RESOLUTION, load_obj};
#[doc(inline)]
pub use texture::{decode_texture, load_environment, load_texture};
#[doc(inline)]
pub use toml_scene::{load_toml, parse_toml, write_toml};

use strahl_scene::Scene;

/// Loads a scene by the extension of `path` (case-insensitive): `.toml` ([`load_toml`]),
/// `.obj` ([`load_obj`]), `.gltf` and `.glb` ([`load_gltf`]).
///
/// # Errors
/// [`LoadError::Io`] for a directory, [`LoadError::Unsupported`] for another
/// extension; otherwise those of the loader.
pub fn load_scene(path: impl AsRef<Path>) -> Result<Scene, LoadError> {
    let path = path.as_ref();
    if path.is_dir() {
        return Err(LoadError::Io {
            path: path.to_path_buf(),
            source: std::io::Error::other(
                "a directory, not a scene file (expected a .toml, .obj, .gltf or .glb file)",
            ),
        });
    }
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("toml") => load_toml(path),
        Some("obj") => load_obj(path),
        Some("gltf" | "glb") => load_gltf(path),
        _ => Err(LoadError::Unsupported {
            path: path.to_path_buf(),
            what: "this file extension (expected .toml, .obj, .gltf or .glb)".into(),
        }),
    }
}
