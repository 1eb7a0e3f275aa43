//! glTF textures, images and samplers onto strahl's [`Texture`]s and a material's [`Maps`]
//! (the mapping is in the module docs of [`crate::gltf`]).
//
// Images are read from the JSON rather than through `gltf::Image::source`, which panics on an
// image with a `bufferView` but no `mimeType`, or with neither a `uri` nor a `bufferView`.

use std::collections::HashMap;
use std::path::Path;

use gltf::texture::{MagFilter, MinFilter, WrappingMode};
use strahl_scene::{Filter, Maps, SceneBuilder, Texture, TextureId, Wrap};

use super::file::{invalid, read_uri};
use super::material::Pbr;
use crate::error::LoadError;
use crate::texture::decode;

/// Loads the textures of the materials, each (texture, colour space) once.
pub(super) struct Images<'a> {
    path: &'a Path,
    document: &'a gltf::Document,
    buffers: &'a [Vec<u8>],
    /// The scene's texture of each glTF texture read as sRGB colour.
    /// By (texture index, read as sRGB).
    added: HashMap<(usize, bool), TextureId>,
    /// The linear mean of each glTF texture read as data (metallic-roughness).
    means: HashMap<usize, glam::Vec4>,
}

impl<'a> Images<'a> {
    pub(super) fn new(
        path: &'a Path,
        document: &'a gltf::Document,
        buffers: &'a [Vec<u8>],
    ) -> Self {
        Self {
            path,
            document,
            buffers,
            added: HashMap::new(),
            means: HashMap::new(),
        }
    }

    /// The maps of material `m` (named `table` in messages and notes): `baseColorTexture` →
    /// diffuse, `emissiveTexture` → emission, both sRGB and added to `builder`;
    /// `metallicRoughnessTexture`'s mean metallic (B) and roughness (G) multiply `pbr`'s
    /// factors; `normalTexture` (linear) → normal, its scale to `normal_scale`. What is lost
    /// is listed in `ignored`.
    pub(super) fn maps(
        &mut self,
        builder: &mut SceneBuilder,
        table: &str,
        m: &gltf::Material<'a>,
        pbr: &mut Pbr,
        normal_scale: &mut f32,
        ignored: &mut Vec<String>,
    ) -> Result<Maps, LoadError> {
        let pbr_json = m.pbr_metallic_roughness();
        let mut usable = |key: &str, info: Option<gltf::texture::Info<'a>>| {
            let info = info?;
            if info.tex_coord() == 0 {
                Some(info.texture())
            } else {
                ignored.push(format!(
                    "{table}: {key} uses TEXCOORD_{} (only TEXCOORD_0 is read; the factor alone is used)",
                    info.tex_coord()
                ));
                None
            }
        };
        let base = usable("baseColorTexture", pbr_json.base_color_texture());
        let emissive = usable("emissiveTexture", m.emissive_texture());
        let mr = usable(
            "metallicRoughnessTexture",
            pbr_json.metallic_roughness_texture(),
        );
        if let Some(t) = mr {
            let mean = self.mean(&t)?;
            pbr.metallic *= mean.z;
            pbr.roughness *= mean.y;
            ignored.push(format!(
                "{table}: metallicRoughnessTexture (its mean is used: metallic × {} and roughness × {}, \
                 giving {} and {}; strahl's materials have one metallic and roughness)",
                mean.z, mean.y, pbr.metallic, pbr.roughness
            ));
        }
        let mut maps = Maps::default();
        if let Some(t) = base {
            maps.diffuse = Some(self.add(builder, &t, ignored)?);
            if pbr.metallic > 0.0 {
                ignored.push(format!(
                    "{table}: baseColorTexture multiplies the diffuse reflectance only; the \
                     metallic part (specular, mirror) uses baseColorFactor alone"
                ));
            }
        }
        if let Some(t) = emissive {
            maps.emission = Some(self.add(builder, &t, ignored)?);
        }
        if let Some(n) = m.normal_texture() {
            if n.tex_coord() == 0 {
                maps.normal = Some(self.add_as(builder, &n.texture(), ignored, false)?);
                *normal_scale = n.scale();
            } else {
                ignored.push(format!(
                    "{table}: normalTexture uses TEXCOORD_{} (only TEXCOORD_0 is read)",
                    n.tex_coord()
                ));
            }
        }
        Ok(maps)
    }

    /// The scene's texture of glTF texture `t` read as sRGB colour, added on first use.
    fn add(
        &mut self,
        builder: &mut SceneBuilder,
        t: &gltf::Texture<'_>,
        ignored: &mut Vec<String>,
    ) -> Result<TextureId, LoadError> {
        self.add_as(builder, t, ignored, true)
    }

    /// The scene's texture of glTF texture `t` read as sRGB colour or linear data, added on
    /// first use.
    fn add_as(
        &mut self,
        builder: &mut SceneBuilder,
        t: &gltf::Texture<'_>,
        ignored: &mut Vec<String>,
        srgb: bool,
    ) -> Result<TextureId, LoadError> {
        if let Some(&id) = self.added.get(&(t.index(), srgb)) {
            return Ok(id);
        }
        let (wrap, filter) = sampler(t, ignored);
        let texture = self.decode(t, srgb)?.with_wrap(wrap).with_filter(filter);
        let id = builder.add_texture(self.name(t), texture);
        self.added.insert((t.index(), srgb), id);
        Ok(id)
    }

    /// The mean of glTF texture `t` read as linear data.
    fn mean(&mut self, t: &gltf::Texture<'_>) -> Result<glam::Vec4, LoadError> {
        if let Some(&m) = self.means.get(&t.index()) {
            return Ok(m);
        }
        let m = self.decode(t, false)?.average();
        self.means.insert(t.index(), m);
        Ok(m)
    }

    /// A texture's name in the scene: its own name, else its image's, else the image's file,
    /// else `#INDEX` (the texture's index).
    fn name(&self, t: &gltf::Texture<'_>) -> String {
        let image = &self.document.as_json().images[t.source().index()];
        t.name()
            .or(image.name.as_deref())
            .or(image.uri.as_deref().filter(|u| !u.starts_with("data:")))
            .map_or_else(|| format!("#{}", t.index()), str::to_string)
    }

    /// Decodes the image of texture `t`.
    fn decode(&self, t: &gltf::Texture<'_>, srgb: bool) -> Result<Texture, LoadError> {
        let index = t.source().index();
        let table = format!("images[{index}]");
        let image = &self.document.as_json().images[index];
        match (&image.uri, &image.buffer_view) {
            (Some(_), Some(_)) => Err(invalid(
                self.path,
                table,
                "bufferView",
                "an image has either `uri` or `bufferView`, not both",
            )),
            (None, None) => Err(invalid(
                self.path,
                table,
                "uri",
                "missing: an image needs `uri` or `bufferView`",
            )),
            (Some(uri), None) => match read_uri(self.path, &table, uri)? {
                (bytes, Some(file)) => decode(&bytes, &file, None, srgb),
                (bytes, None) => decode(&bytes, self.path, Some(&table), srgb),
            },
            (None, Some(view)) => {
                let bytes = self.view(&table, view.value())?;
                decode(bytes, self.path, Some(&table), srgb)
            }
        }
    }

    /// The bytes of buffer view `index`, checked against its buffer.
    fn view(&self, table: &str, index: usize) -> Result<&'a [u8], LoadError> {
        let Some(view) = self.document.views().nth(index) else {
            return Err(invalid(
                self.path,
                table,
                "bufferView",
                format!("buffer view {index} does not exist"),
            ));
        };
        let buffer = &self.buffers[view.buffer().index()];
        view.offset()
            .checked_add(view.length())
            .and_then(|end| buffer.get(view.offset()..end))
            .ok_or_else(|| {
                invalid(
                    self.path,
                    format!("bufferViews[{index}]"),
                    "byteLength",
                    format!(
                        "bytes {}..+{} lie outside buffer {} of {} bytes",
                        view.offset(),
                        view.length(),
                        view.buffer().index(),
                        buffer.len()
                    ),
                )
            })
    }
}

/// The wrap mode and filter of texture `t`'s sampler: `wrapS` (and `wrapT`, listed in
/// `ignored` where it differs), and [`Filter::Nearest`] for `NEAREST` magnification and
/// minification, [`Filter::Trilinear`] for a mip-mapped or absent `minFilter`, else
/// [`Filter::Bilinear`].
fn sampler(t: &gltf::Texture<'_>, ignored: &mut Vec<String>) -> (Wrap, Filter) {
    let s = t.sampler();
    let wrap = |w| match w {
        WrappingMode::ClampToEdge => Wrap::Clamp,
        WrappingMode::MirroredRepeat => Wrap::Mirror,
        WrappingMode::Repeat => Wrap::Repeat,
    };
    if s.wrap_s() != s.wrap_t() {
        ignored.push(format!(
            "textures[{}]: wrapT {:?} (one wrap mode per texture: wrapS {:?} is used)",
            t.index(),
            s.wrap_t(),
            s.wrap_s()
        ));
    }
    let filter = match (s.mag_filter(), s.min_filter()) {
        (Some(MagFilter::Nearest), Some(MinFilter::Nearest)) => Filter::Nearest,
        (_, Some(MinFilter::Nearest | MinFilter::Linear)) => Filter::Bilinear,
        _ => Filter::Trilinear,
    };
    (wrap(s.wrap_s()), filter)
}
