//! The TOML format's texture keys of a material (`diffuse_texture`, `specular_texture`,
//! `emission_texture`) and shading-normal keys of an object (`normals`, `crease_angle`).

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use strahl_scene::{Filter, Maps, Mesh, SceneBuilder, TextureId};

use super::table::Tbl;
use crate::LoadError;
use crate::obj::with_context;

/// The texture keys of a material table: (key, the colour key it multiplies).
pub(super) const TEXTURE_KEYS: [(&str, &str); 3] = [
    ("diffuse_texture", "diffuse"),
    ("specular_texture", "specular"),
    ("emission_texture", "emission"),
];

/// The default crease angle of `normals = "smooth"`, in degrees.
pub(super) const DEFAULT_CREASE_DEGREES: f32 = 30.0;

/// The textures of a scene file, each image file loaded once.
pub(super) struct Textures<'a> {
    /// The folder paths are relative to.
    pub(super) base: &'a Path,
    pub(super) loaded: HashMap<PathBuf, TextureId>,
}

impl Textures<'_> {
    /// The maps of the material table `t`: each texture key's image (sRGB, repeat, mip-mapped)
    /// added to `builder` on first use.
    pub(super) fn maps(
        &mut self,
        t: &Tbl<'_>,
        builder: &mut SceneBuilder,
    ) -> Result<Maps, LoadError> {
        let mut maps = Maps::default();
        for (key, _) in TEXTURE_KEYS {
            let Some(file) = t.string(key)? else {
                continue;
            };
            if file.is_empty() {
                return Err(t.err(key, "the path is empty"));
            }
            let full = self.base.join(file);
            let id = match self.loaded.get(&full) {
                Some(&id) => id,
                None => {
                    let context = format!("{key} of [{}] in {}", t.name, t.path.display());
                    let texture = crate::texture::load_texture(&full, true)
                        .map_err(|e| with_context(e, &context))?
                        .with_filter(Filter::Trilinear);
                    let id = builder.add_texture(file, texture);
                    self.loaded.insert(full, id);
                    id
                }
            };
            match key {
                "diffuse_texture" => maps.diffuse = Some(id),
                "specular_texture" => maps.specular = Some(id),
                _ => maps.emission = Some(id),
            }
        }
        Ok(maps)
    }
}

/// The mesh of object table `t` with its `normals` key applied: `"file"` (the default) keeps
/// the mesh file's normals, `"flat"` drops them, `"smooth"` replaces them by
/// [`Mesh::smoothed`] with `crease_angle` (degrees in [0, 180], default 30).
pub(super) fn normals(t: &Tbl<'_>, mesh: Mesh) -> Result<Mesh, LoadError> {
    let mode = t.string("normals")?.unwrap_or("file");
    let crease = t.number("crease_angle")?;
    if crease.is_some() && mode != "smooth" {
        return Err(t.err(
            "crease_angle",
            format!("only with normals = \"smooth\" (normals is {mode:?})"),
        ));
    }
    match mode {
        "file" => Ok(mesh),
        "flat" => Ok(Mesh {
            normals: Vec::new(),
            ..mesh
        }),
        "smooth" => {
            let degrees = crease.unwrap_or(DEFAULT_CREASE_DEGREES);
            t.check_range("crease_angle", "crease_angle", degrees, 0.0, 180.0, false)?;
            Ok(mesh.smoothed(degrees))
        }
        other => Err(t.err(
            "normals",
            format!("{other:?}: expected \"file\", \"smooth\" or \"flat\""),
        )),
    }
}

/// Rejects the shading-normal keys on a sphere's table `t`.
pub(super) fn no_normals_on_spheres(t: &Tbl<'_>) -> Result<(), LoadError> {
    for key in ["normals", "crease_angle"] {
        if t.get(key).is_some() {
            return Err(t.err(
                key,
                "only for a mesh (an analytic sphere's normals are exact)",
            ));
        }
    }
    Ok(())
}
