//! Scene files and images for strahl.
//!
//! - [`load_scene`]: a TOML scene ([`toml_scene`], the format of `docs/scene-format.md`), an
//!   OBJ file with its MTL, or a glTF 2.0 file, by extension;
//! - errors arranged by who is at fault: [`LoadError`].

mod error;

pub use error::{LoadError, MAX_FILE_BYTES};
