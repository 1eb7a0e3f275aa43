//! Wavefront OBJ with MTL, read through `tobj`: [`load_obj`] (a whole scene) and the mesh
//! loader of the TOML format.
//!
//! Files are read by this crate (bounded, see [`crate::MAX_FILE_BYTES`]) and handed to
//! `tobj::load_obj_buf`; before that, a line-by-line check gives the errors `tobj` does not
//! (or would give without a line): faces with fewer than three vertices, face indices that
//! are 0 or refer to vertices, texture coordinates or normals not yet defined, NaN or
//! infinite coordinates, `vt` without two numbers, `vn` without three, colour statements
//! without three numbers, a `usemtl` naming a material no MTL defines. Polygons are
//! triangulated as fans `(v₀, vᵢ, vᵢ₊₁)`; points (`p`) and lines (`l`) are not surfaces and are
//! skipped. Positions are never merged.
//!
//! **Vertex attributes.** `vn` are the mesh's shading normals and `vt` its texture
//! coordinates, stored as `(u, 1 − v)` (OBJ's v runs up the image, strahl's down). In
//! [`load_obj`] each model has one vertex per distinct `v/vt/vn` corner of its faces, in
//! first-use order (`tobj`'s single-index layout). The mesh of the TOML format's `mesh` key
//! keeps the file's own layout where the corners allow it (every `v` in file order, faces by
//! their indices; each corner's `vt` and `vn`, if any, of its `v`'s index, as
//! [`crate::write_toml`] writes them), so that a written mesh reads back identical; otherwise
//! it has one vertex per distinct corner too. An attribute that some corners of a model (or
//! of the TOML mesh) give and others do not is dropped for it. Vertex colours (`v x y z r g
//! b`) are not read.
//!
//! The MTL mapping, texture maps included, is documented on [`load_obj`].

use std::cell::RefCell;
use std::io::{BufRead, Read};
use std::path::{Path, PathBuf};

use glam::{Vec2, Vec3};
use strahl_scene::{
    Camera, Filter, Maps, Material, Mesh, ObjectDesc, Scene, SceneBuilder, TextureId,
};

use crate::LoadError;
use crate::error::read_file;

mod mtl;
mod scan;
use mtl::{MapFile, MapFiles, check_mtl, map_files, material};
use scan::{Scan, scan_obj};

/// The name and material given to OBJ models without a material: a Lambertian grey, ρ = 0.5.
pub const DEFAULT_MATERIAL: (&str, Material) = (
    "default",
    Material {
        diffuse: Vec3::splat(0.5),
        specular: Vec3::ZERO,
        shininess: 0.0,
        mirror: Vec3::ZERO,
        transmission: Vec3::ZERO,
        ior: 1.0,
        gloss: 0.0,
        emission: Vec3::ZERO,
        maps: Maps {
            diffuse: None,
            specular: None,
            emission: None,
            alpha: None,
            normal: None,
        },
        opacity: 1.0,
        alpha_cutoff: 0.0,
        normal_scale: 1.0,
    },
);

/// The resolution of the camera an OBJ scene is given.
pub const OBJ_RESOLUTION: [u32; 2] = [512, 512];

/// Loads the OBJ file `path` with its MTL files as a scene: one object per OBJ object or group
/// (named after it; a repeated name gets `~2`, `~3`, …) with the vertices its faces use in
/// first-use order, the MTL materials mapped as below (in the order of the MTL files, then
/// [`DEFAULT_MATERIAL`] if a model has none), and the camera [`Camera::framing`] the scene's
/// bounds at [`OBJ_RESOLUTION`].
///
/// # MTL → [`Material`]
///
/// With `T` the transmission: `Tf r g b` if given, else `(1 − d)·(1, 1, 1)` if `d` is given,
/// else `Tr·(1, 1, 1)` if `Tr` is given, else 0; `d` wins over `Tr` when both appear.
///
/// | `illum` | diffuse | specular, shininess | mirror | transmission |
/// | --- | --- | --- | --- | --- |
/// | absent, 2, 10 | `Kd` | `Ks`, `Ns` | 0 | `T` |
/// | 0, 1 | `Kd` | 0, 0 (`Ks` ignored) | 0 | `T` |
/// | 3, 4, 5, 6, 7, 8, 9 | `Kd` | 0, 0 | `Ks` | `T` |
///
/// Always: `Ni` → ior (default 1, must be > 0), `Ke` → emission (≥ 0); absent colours are 0.
/// Values are checked, not clamped: `Kd` must lie in [0, 1), `Ks`, `Tf`, `d` and `Tr` in
/// [0, 1], `Ns` ≥ 0, `illum` in 0–10, all finite. `Ka` (strahl's ambient term is the scene's
/// `ambient · diffuse`) and unknown statements are ignored. A model without a material gets
/// [`DEFAULT_MATERIAL`], a grey of ρ = 0.5.
///
/// # Texture maps
///
/// | MTL | strahl |
/// | --- | --- |
/// | `map_Kd file` | [`Maps::diffuse`]: ρ(uv) = `Kd` ⊙ T(uv) (the MTL convention: the map multiplies `Kd`); without `Kd`, `Kd` = 0.999 (ρ < 1) |
/// | `map_Ks file` | [`Maps::specular`]: kₛ(uv) = `Ks` ⊙ T(uv); without `Ks`, `Ks` = 1; it multiplies the Phong kₛ, so it has no effect under `illum` 0, 1 and 3–9 (where kₛ is 0) |
/// | `map_Ke file` | [`Maps::emission`]: L_e(uv) = `Ke` ⊙ T(uv); without `Ke`, `Ke` = 1 |
/// | `map_d file` | [`Maps::alpha`]: an alpha cut-out at coverage ½, the coverage the image's alpha, or its first channel if it has no alpha below 1 (a grey map) |
/// | `norm file` | [`Maps::normal`]: a tangent-space normal map, linear (`-bm` scales its x and y) |
/// | `map_Bump file`, `bump file` | [`Maps::normal`]: the height map (first channel, linear) made into a normal map by central differences, `n = normalize(−bm ∂h/∂x, bm ∂h/∂y, 1)` per texel (x right, y up; `-bm`, default 1); `norm` wins if both are given |
/// | `disp`, `decal`, `refl`, `map_Ka`, `map_Ns` | not read (their files are not opened) |
///
/// The keys are matched in any case (`map_kd`). Files are relative to the MTL file's folder
/// (a `\` in a name that does not exist is read as `/`), decoded as PNG or JPEG by content
/// ([`crate::texture`]), as sRGB colour, with [`Filter::Trilinear`] (mip-mapped) and
/// [`Wrap::Repeat`](strahl_scene::Wrap::Repeat), or [`Wrap::Clamp`](strahl_scene::Wrap::Clamp)
/// with the option `-clamp on`. The options `-blendu`, `-blendv`, `-bm`, `-boost`, `-cc`,
/// `-imfchan`, `-mm`, `-o`, `-s`, `-t` and `-texres` are accepted and ignored but for `-bm` (the multiplier of `map_Bump` and `norm`) (no texture
/// offset or scale: the map covers uv [0, 1]² once); another option is an error. An image
/// file used by several maps (with the same wrap mode) is loaded once and is one scene
/// texture, named by its file name.
///
/// # Errors
/// [`LoadError::Io`] if the OBJ or an MTL file it names cannot be read; [`LoadError::Limits`]
/// if one is too large; [`LoadError::Syntax`] (with the line) for a statement that cannot be
/// parsed; [`LoadError::Invalid`] for a value out of range (the table is `line N` or
/// `newmtl NAME`, the key the statement) or an unknown texture option; for a texture map's
/// image the errors of [`crate::texture::load_texture`], naming the image file, the map and
/// the material; [`LoadError::Scene`] if there is no surface, or for a NaN texture
/// coordinate (naming the object).
pub fn load_obj(path: impl AsRef<Path>) -> Result<Scene, LoadError> {
    let path = path.as_ref();
    let parsed = parse(path, true)?;
    let mut builder = Scene::builder().camera(Camera::new(
        Vec3::Z,
        Vec3::ZERO,
        Vec3::Y,
        40.0,
        OBJ_RESOLUTION[0],
        OBJ_RESOLUTION[1],
    ));
    let mut names: Vec<String> = Vec::new();
    let mut textures = Textures::default();
    let context = format!("material library of {}", path.display());
    for (file, m) in &parsed.materials {
        let table = format!("newmtl {}", m.name);
        if names.contains(&m.name) {
            let e = invalid(file, &table, "newmtl", "the material is defined twice");
            return Err(with_context(e, &context));
        }
        names.push(m.name.clone());
        let ctx = |e| with_context(e, &context);
        let files = map_files(file, m).map_err(ctx)?;
        let mut mapped = material(file, m, &files).map_err(ctx)?;
        mapped.maps = textures.maps(&mut builder, &table, file, &files)?;
        if mapped.maps.alpha.is_some() {
            // `map_d`: cut out where the coverage is below one half.
            mapped.alpha_cutoff = 0.5;
        }
        if let Some(n) = &files.normal {
            mapped.normal_scale = n.bm;
        }
        builder = builder.material(m.name.clone(), mapped);
    }
    let mut default = None;
    let mut objects: Vec<String> = Vec::new();
    for model in &parsed.models {
        if model.mesh.indices.is_empty() {
            continue;
        }
        let name = unique(&model.name, &objects);
        objects.push(name.clone());
        let material = match model.mesh.material_id {
            Some(i) => parsed.materials[i].1.name.clone(),
            None => default
                .get_or_insert_with(|| unique(DEFAULT_MATERIAL.0, &names))
                .clone(),
        };
        let mesh = mesh(path, &name, &model.mesh)?;
        builder = builder.object(ObjectDesc::mesh(name, mesh, material));
    }
    if let Some(name) = default {
        builder = builder.material(name, DEFAULT_MATERIAL.1);
    }
    let scene_err = |source| LoadError::Scene {
        path: path.to_path_buf(),
        source,
    };
    let scene = builder.build().map_err(scene_err)?;
    let camera = Camera::framing(scene.bounds(), OBJ_RESOLUTION[0], OBJ_RESOLUTION[1]);
    scene.with_camera(camera).map_err(scene_err)
}

/// How an MTL map's image is read.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Reading {
    /// sRGB colour (`map_Kd`, `map_Ks`, `map_Ke`).
    Colour,
    /// Coverage in alpha (`map_d`): the image's alpha, or its first channel if it has none.
    Coverage,
    /// A linear tangent-space normal map (`norm`).
    Normal,
    /// A height map (`map_Bump`) made into a normal map, with `-bm` as bits.
    Height(u32),
}

/// The textures of the MTL maps, each image file (with its wrap mode and reading) loaded once.
#[derive(Default)]
struct Textures {
    loaded: std::collections::HashMap<(PathBuf, strahl_scene::Wrap, Reading), TextureId>,
}

/// `t` with its coverage in alpha: its own alpha where some texel has one below 1, else its
/// first channel (a grey `map_d`).
fn coverage(t: &strahl_scene::Texture) -> Result<strahl_scene::Texture, strahl_scene::SceneError> {
    let [w, h] = t.resolution();
    let texels: Vec<glam::Vec4> = (0..i64::from(h))
        .flat_map(|y| (0..i64::from(w)).map(move |x| (x, y)))
        .map(|(x, y)| t.texel(0, x, y))
        .collect();
    let has_alpha = texels.iter().any(|c| c.w < 1.0);
    let texels = texels
        .into_iter()
        .map(|c| if has_alpha { c } else { c.with_w(c.x) })
        .collect();
    strahl_scene::Texture::new(w, h, texels)
}

/// The normal map of height map `t` (its first channel, heights in [0, 1]) with bump
/// multiplier `bm`: central differences per texel under the wrap mode,
/// `n = normalize(−bm ∂h/∂x, bm ∂h/∂y, 1)` with x right and y up in the image (so ∂h/∂y is
/// `(h(y − 1) − h(y + 1))/2` in rows counted down), stored as `n/2 + ½`.
fn bump_to_normals(
    t: &strahl_scene::Texture,
    bm: f32,
) -> Result<strahl_scene::Texture, strahl_scene::SceneError> {
    let [w, h] = t.resolution();
    let height = |x: i64, y: i64| t.texel(0, x, y).x;
    let texels = (0..i64::from(h))
        .flat_map(|y| (0..i64::from(w)).map(move |x| (x, y)))
        .map(|(x, y)| {
            let dx = (height(x + 1, y) - height(x - 1, y)) * 0.5;
            let dy = (height(x, y - 1) - height(x, y + 1)) * 0.5;
            let n = glam::Vec3::new(-bm * dx, -bm * dy, 1.0).normalize();
            (n * 0.5 + glam::Vec3::splat(0.5)).extend(1.0)
        })
        .collect();
    strahl_scene::Texture::new(w, h, texels)
}

impl Textures {
    /// The maps of a material's MTL entry `table` of file `mtl`, the images (sRGB, mip-mapped)
    /// added to `builder` on first use; errors name the image and the entry.
    fn maps(
        &mut self,
        builder: &mut SceneBuilder,
        table: &str,
        mtl: &Path,
        files: &MapFiles,
    ) -> Result<Maps, LoadError> {
        let mut load =
            |map: &Option<MapFile>, reading: Reading| -> Result<Option<TextureId>, LoadError> {
                let Some(map) = map else { return Ok(None) };
                let reading = match reading {
                    Reading::Height(_) => Reading::Height(map.bm.to_bits()),
                    r => r,
                };
                let key = (map.file.clone(), map.wrap, reading);
                if let Some(&id) = self.loaded.get(&key) {
                    return Ok(Some(id));
                }
                let context = format!("{} of {table} in {}", map.key, mtl.display());
                let image = crate::texture::load_texture(&map.file, reading == Reading::Colour)
                    .map_err(|e| with_context(e, &context))?
                    .with_wrap(map.wrap);
                let scene_error = |source| {
                    with_context(
                        LoadError::Scene {
                            path: map.file.clone(),
                            source,
                        },
                        &context,
                    )
                };
                let texture = match reading {
                    Reading::Colour | Reading::Normal => image,
                    Reading::Coverage => coverage(&image).map_err(scene_error)?,
                    Reading::Height(_) => bump_to_normals(&image, map.bm).map_err(scene_error)?,
                }
                .with_wrap(map.wrap)
                .with_filter(Filter::Trilinear);
                let name = map.file.file_name().map_or_else(
                    || map.file.display().to_string(),
                    |n| n.to_string_lossy().into_owned(),
                );
                let id = builder.add_texture(name, texture);
                self.loaded.insert(key, id);
                Ok(Some(id))
            };
        // `norm` wins over `map_Bump` where an entry gives both.
        let normal = match load(&files.normal, Reading::Normal)? {
            Some(id) => Some(id),
            None => load(&files.bump, Reading::Height(0))?,
        };
        Ok(Maps {
            diffuse: load(&files.diffuse, Reading::Colour)?,
            specular: load(&files.specular, Reading::Colour)?,
            emission: load(&files.emission, Reading::Colour)?,
            alpha: load(&files.alpha, Reading::Coverage)?,
            normal,
        })
    }
}

/// Loads the OBJ file `path` as one mesh, for the `mesh` key of the TOML format: every face
/// (of all objects and groups, polygons fan-triangulated), with its normals and texture
/// coordinates, in the layout of the [module docs](self) (the file's own where it can); the
/// file is parsed by `tobj` too, so that it is accepted or rejected as by [`load_obj`]. Its
/// MTL files are not read.
///
/// # Errors
/// As [`load_obj`], without the MTL errors.
pub(crate) fn load_obj_mesh(path: &Path) -> Result<Mesh, LoadError> {
    let parsed = parse(path, false)?;
    Ok(parsed.scan.mesh())
}

/// What `tobj` read: the models, and the materials with the MTL file of each.
struct Parsed {
    models: Vec<tobj::Model>,
    materials: Vec<(PathBuf, tobj::Material)>,
    /// The same geometry in file order.
    scan: Scan,
}

/// Reads and parses `path`; the MTL files too when `with_materials`.
fn parse(path: &Path, with_materials: bool) -> Result<Parsed, LoadError> {
    let bytes = read_file(path)?;
    let text = utf8(path, bytes)?;
    let scan = scan_obj(path, &text)?;
    let dir = path.parent().unwrap_or(Path::new(""));
    // The first error of an MTL file (tobj's loader can only return tobj's own error), and
    // the materials read so far with their files.
    let failure: RefCell<Option<LoadError>> = RefCell::new(None);
    let loaded: RefCell<Vec<(PathBuf, tobj::Material)>> = RefCell::new(Vec::new());
    let load_mtl = |name: &Path| -> tobj::MTLLoadResult {
        if !with_materials {
            return Ok((Vec::new(), Default::default()));
        }
        let file = dir.join(name);
        let context = format!("material library of {}", path.display());
        match read_mtl(&file).map_err(|e| with_context(e, &context)) {
            Ok((materials, map)) => {
                loaded
                    .borrow_mut()
                    .extend(materials.iter().map(|m| (file.clone(), m.clone())));
                Ok((materials, map))
            }
            Err(e) => {
                failure.borrow_mut().get_or_insert(e);
                Err(tobj::LoadError::GenericFailure)
            }
        }
    };
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ignore_points: true,
        ignore_lines: true,
    };
    // tobj reads `l a b c` as a triangle: blank out line statements (keeping the line count).
    let is_line = |l: &str| l.split_whitespace().next() == Some("l");
    let text = if text.lines().any(is_line) {
        let kept: Vec<&str> = text
            .lines()
            .map(|l| if is_line(l) { "#" } else { l })
            .collect();
        kept.join("\n")
    } else {
        text
    };
    let mut reader = Tracked::new(text.as_bytes());
    let result = tobj::load_obj_buf(&mut reader, &options, load_mtl);
    if let Some(e) = failure.into_inner() {
        return Err(e);
    }
    let (models, _) = result.map_err(|e| tobj_error(path, &reader, e))?;
    let materials = loaded.into_inner();
    if with_materials {
        for (line, name) in &scan.uses {
            if !materials.iter().any(|(_, m)| &m.name == name) {
                return Err(invalid(
                    path,
                    &format!("line {line}"),
                    "usemtl",
                    format!("no MTL file of this OBJ defines the material {name:?}"),
                ));
            }
        }
    }
    Ok(Parsed {
        models,
        materials,
        scan,
    })
}

/// Reads and parses one MTL file.
fn read_mtl(path: &Path) -> Result<MtlMaterials, LoadError> {
    let text = utf8(path, read_file(path)?)?;
    check_mtl(path, &text)?;
    let mut reader = Tracked::new(text.as_bytes());
    let result = tobj::load_mtl_buf(&mut reader);
    result.map_err(|e| tobj_error(path, &reader, e))
}

/// The materials of an MTL file and their index by name, as `tobj` gives them.
type MtlMaterials = (
    Vec<tobj::Material>,
    std::collections::HashMap<String, usize>,
);

/// The scene model's mesh of a `tobj` model (single-index: one vertex per distinct corner),
/// with finite positions, its normals, and its texture coordinates with v flipped (`1 − v`:
/// OBJ's v runs up, strahl's down). An attribute that only some corners give (then `tobj`
/// gives fewer values than vertices) is dropped.
fn mesh(path: &Path, object: &str, m: &tobj::Mesh) -> Result<Mesh, LoadError> {
    let positions: Vec<Vec3> = m
        .positions
        .chunks_exact(3)
        .map(|p| Vec3::new(p[0], p[1], p[2]))
        .collect();
    if let Some((k, p)) = positions.iter().enumerate().find(|(_, p)| !p.is_finite()) {
        return Err(invalid(
            path,
            &format!("object {object:?}"),
            "v",
            format!("vertex {} (in first-use order) is not finite: {p}", k + 1),
        ));
    }
    let indices = m
        .indices
        .chunks_exact(3)
        .map(|f| [f[0], f[1], f[2]])
        .collect();
    let mut mesh = Mesh::new(positions, indices);
    if m.normals.len() == 3 * mesh.positions.len() {
        mesh.normals = m
            .normals
            .chunks_exact(3)
            .map(|n| Vec3::new(n[0], n[1], n[2]))
            .collect();
    }
    if m.texcoords.len() == 2 * mesh.positions.len() {
        mesh.uvs = m
            .texcoords
            .chunks_exact(2)
            .map(|t| Vec2::new(t[0], 1.0 - t[1]))
            .collect();
    }
    Ok(mesh)
}

/// A `tobj` error with the file and the line it was read at.
fn tobj_error(path: &Path, reader: &Tracked<'_>, e: tobj::LoadError) -> LoadError {
    use tobj::LoadError as T;
    let line = reader.line();
    let message = match e {
        T::FaceVertexOutOfBounds
        | T::FaceTexCoordOutOfBounds
        | T::FaceNormalOutOfBounds
        | T::FaceColorOutOfBounds => {
            format!("{e} (in the object that ends at line {line})")
        }
        _ => format!("line {line}: {e}"),
    };
    LoadError::Syntax {
        path: path.to_path_buf(),
        message,
    }
}

/// The text of a file, or a syntax error if it is not UTF-8.
fn utf8(path: &Path, bytes: Vec<u8>) -> Result<String, LoadError> {
    String::from_utf8(bytes).map_err(|e| LoadError::Syntax {
        path: path.to_path_buf(),
        message: format!(
            "not UTF-8 text (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        ),
    })
}

/// `e` with `context` (e.g. which object of which scene file) added to its message; the kind and
/// the file it names stay.
pub(crate) fn with_context(e: LoadError, context: &str) -> LoadError {
    match e {
        LoadError::Io { path, source } => LoadError::Io {
            path,
            source: std::io::Error::new(source.kind(), format!("{context}: {source}")),
        },
        LoadError::Syntax { path, message } => LoadError::Syntax {
            path,
            message: format!("{message} ({context})"),
        },
        LoadError::Invalid {
            path,
            table,
            key,
            message,
        } => LoadError::Invalid {
            path,
            table,
            key,
            message: format!("{message} ({context})"),
        },
        LoadError::Limits {
            path,
            what,
            value,
            limit,
        } => LoadError::Limits {
            path,
            what: format!("{what} ({context})"),
            value,
            limit,
        },
        other => other,
    }
}

/// A syntax error at line `n`.
fn syntax(path: &Path, n: usize, message: impl std::fmt::Display) -> LoadError {
    LoadError::Syntax {
        path: path.to_path_buf(),
        message: format!("line {n}: {message}"),
    }
}

/// An invalid value.
fn invalid(path: &Path, table: &str, key: &str, message: impl Into<String>) -> LoadError {
    LoadError::Invalid {
        path: path.to_path_buf(),
        table: table.into(),
        key: key.into(),
        message: message.into(),
    }
}

/// `name`, or `name~2`, `name~3`, … if `taken` has it.
fn unique(name: &str, taken: &[String]) -> String {
    let mut candidate = name.to_string();
    let mut k = 1;
    while taken.contains(&candidate) {
        k += 1;
        candidate = format!("{name}~{k}");
    }
    candidate
}

/// A reader over a byte slice that knows how far it has been read (for line numbers).
struct Tracked<'a> {
    data: &'a [u8],
    pos: usize,
}

impl<'a> Tracked<'a> {
    fn new(data: &'a [u8]) -> Self {
        Self { data, pos: 0 }
    }

    /// The line of the last byte read (1-based).
    fn line(&self) -> usize {
        let read = &self.data[..self.pos];
        let newlines = read.iter().filter(|&&b| b == b'\n').count();
        if read.last() == Some(&b'\n') {
            newlines
        } else {
            newlines + 1
        }
    }
}

impl Read for Tracked<'_> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = buf.len().min(self.data.len() - self.pos);
        buf[..n].copy_from_slice(&self.data[self.pos..self.pos + n]);
        self.pos += n;
        Ok(n)
    }
}

impl BufRead for Tracked<'_> {
    fn fill_buf(&mut self) -> std::io::Result<&[u8]> {
        Ok(&self.data[self.pos..])
    }

    fn consume(&mut self, amount: usize) {
        self.pos = (self.pos + amount).min(self.data.len());
    }
}
