//! The TOML scene format of `docs/scene-format.md`: [`load_toml`] and [`parse_toml`] read it,
//! [`write_toml`] writes it.
//!
//! The file is parsed with the `toml` crate into a table and then walked by hand, so that every
//! rejection names the file, the table and the key ([`LoadError::Invalid`]): unknown keys and
//! tables, wrong types, arrays of the wrong length, missing keys, NaN and infinities, colours
//! out of range (diffuse ρ ∈ [0, 1), specular, mirror and transmission ∈ [0, 1], emission ≥ 0),
//! an object with both or neither of `mesh` and `sphere`, an undefined material, a duplicate
//! object name, a lens without a focus distance, a light that is not a point light. TOML
//! syntax errors are [`LoadError::Syntax`] with the parser's line and column.
//!
//! An object is placed by `p ↦ translate + scale ⊙ p` (the scale first, then the
//! translation); its `motion` is the displacement from shutter open to shutter close.
//!
//! A material's `diffuse_texture`, `specular_texture` and `emission_texture` are PNG or JPEG
//! files (relative to the scene file, sRGB, repeated, mip-mapped; each file loaded once) that
//! multiply `diffuse`, `specular` and `emission`; a texture whose colour key is absent gets
//! that colour 1 (diffuse 0.999, as ρ < 1). A mesh object's `normals` is `"file"` (the
//! default: the mesh file's `vn`), `"flat"` (none) or `"smooth"`
//! ([`Mesh::smoothed`](strahl_scene::Mesh::smoothed) by `crease_angle` degrees, default 30).

use std::path::{Path, PathBuf};

use glam::{Affine3A, Quat, Vec3};
use strahl_scene::{
    Camera, Environment, Light, MAX_PIXELS, MAX_RESOLUTION, Material, ObjectDesc, Scene,
};
use toml::{Table, Value};

use crate::LoadError;
use crate::error::read_file;
use crate::obj::with_context;
use crate::texture::load_environment;

mod maps;
mod table;
mod write;

use maps::{TEXTURE_KEYS, Textures};
use table::{Tbl, describe};
pub use write::write_toml;

/// The keys of each table (unknown keys are rejected).
const TOP_KEYS: &[&str] = &[
    "camera",
    "material",
    "object",
    "light",
    "render",
    "environment",
];
const ENVIRONMENT_KEYS: &[&str] = &["radiance", "image", "scale"];
const CAMERA_KEYS: &[&str] = &[
    "position",
    "look_at",
    "up",
    "vertical_fov_degrees",
    "resolution",
    "aperture_radius",
    "focus_distance",
    "shutter",
];
const MATERIAL_KEYS: &[&str] = &[
    "diffuse",
    "specular",
    "shininess",
    "mirror",
    "transmission",
    "ior",
    "gloss",
    "emission",
    "diffuse_texture",
    "specular_texture",
    "emission_texture",
];
const OBJECT_KEYS: &[&str] = &[
    "name",
    "mesh",
    "sphere",
    "material",
    "translate",
    "scale",
    "motion",
    "normals",
    "crease_angle",
];
const SPHERE_KEYS: &[&str] = &["center", "radius"];
const LIGHT_KEYS: &[&str] = &["type", "position", "intensity"];
const RENDER_KEYS: &[&str] = &["background", "ambient"];

/// The name used for the top level of the file in error messages.
const TOP: &str = "top level";

/// Loads the TOML scene file `path` (mesh paths in it are relative to its folder).
///
/// ```no_run
/// let scene = strahl_io::load_toml("tests/scenes/cornell-box/scene.toml")?;
/// assert_eq!(scene.primitive_count(), 38);
/// # Ok::<(), strahl_io::LoadError>(())
/// ```
///
/// # Errors
/// [`LoadError::Io`] if the file (or a mesh file) cannot be read; [`LoadError::Limits`] if it
/// is larger than [`crate::MAX_FILE_BYTES`] or asks for an absurd image size;
/// [`LoadError::Syntax`] for malformed TOML (or OBJ); [`LoadError::Invalid`] naming the table
/// and key for a wrong value; [`LoadError::Scene`] if the scene fails validation as a whole
/// (e.g. it has no surface).
pub fn load_toml(path: impl AsRef<Path>) -> Result<Scene, LoadError> {
    let path = path.as_ref();
    let bytes = read_file(path)?;
    let text = String::from_utf8(bytes).map_err(|e| LoadError::Syntax {
        path: path.to_path_buf(),
        message: format!(
            "not UTF-8 text (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        ),
    })?;
    parse_toml(&text, path)
}

/// Parses the TOML scene `text`; `path` names the file in messages, and mesh paths are relative
/// to its folder.
///
/// ```
/// let text = r#"
/// [camera]
/// position = [0, 0, -5]
/// look_at = [0, 0, 0]
/// up = [0, 1, 0]
/// vertical_fov_degrees = 40
/// resolution = [64, 64]
///
/// [material.grey]
/// diffuse = [0.5, 0.5, 0.5]
///
/// [[object]]
/// name = "ball"
/// sphere = { center = [0, 0, 0], radius = 1 }
/// material = "grey"
/// translate = [0, 1, 0]
/// "#;
/// let scene = strahl_io::parse_toml(text, "inline.toml")?;
/// assert_eq!(scene.primitive_count(), 1);
/// let bad = text.replace("0.5, 0.5, 0.5", "1.0, 0.5, 0.5");
/// let err = strahl_io::parse_toml(&bad, "inline.toml").unwrap_err();
/// assert!(err.to_string().contains("[material.grey] diffuse"));
/// # Ok::<(), strahl_io::LoadError>(())
/// ```
///
/// # Errors
/// As [`load_toml`].
pub fn parse_toml(text: &str, path: impl AsRef<Path>) -> Result<Scene, LoadError> {
    let path = path.as_ref();
    let root: Table = text
        .parse()
        .map_err(|e: toml::de::Error| LoadError::Syntax {
            path: path.to_path_buf(),
            message: e.to_string().trim_end().to_string(),
        })?;
    let top = Tbl::new(path, TOP, &root);
    top.check_keys(TOP_KEYS)?;

    let camera_table = top.required("camera", top.table("camera")?)?;
    let camera = camera(&Tbl::new(path, "camera", camera_table))?;
    let mut builder = Scene::builder().camera(camera);

    let base = path.parent().unwrap_or(Path::new(""));
    let mut textures = Textures {
        base,
        loaded: Default::default(),
    };
    let materials = materials(&top, text, &mut textures, &mut builder)?;
    let names: Vec<&str> = materials.iter().map(|(n, _)| n.as_str()).collect();
    let mut objects: Vec<String> = Vec::new();
    for (i, t) in array_of_tables(&top, "object")?.into_iter().enumerate() {
        let desc = object(path, base, i, t, &names, &objects)?;
        objects.push(desc.name.clone());
        builder = builder.object(desc);
    }
    for (name, m) in materials {
        builder = builder.material(name, m);
    }
    for (i, t) in array_of_tables(&top, "light")?.into_iter().enumerate() {
        builder = builder.light(light(&Tbl::new(path, format!("light #{}", i + 1), t))?);
    }
    if let Some(t) = top.table("render")? {
        let r = Tbl::new(path, "render", t);
        r.check_keys(RENDER_KEYS)?;
        let inf = f32::INFINITY;
        if let Some(v) = r.rgb("background", inf, false)? {
            builder = builder.background(v);
        }
        if let Some(v) = r.rgb("ambient", inf, false)? {
            builder = builder.ambient(v);
        }
    }
    if let Some(t) = top.table("environment")? {
        builder = builder.environment(environment(&Tbl::new(path, "environment", t), base)?);
    }
    builder.build().map_err(|source| LoadError::Scene {
        path: path.to_path_buf(),
        source,
    })
}

/// The `[environment]` table: a uniform `radiance`, or an `image` (relative to the scene
/// file) times `scale`.
fn environment(t: &Tbl<'_>, base: &Path) -> Result<Environment, LoadError> {
    t.check_keys(ENVIRONMENT_KEYS)?;
    let inf = f32::INFINITY;
    let radiance = t.rgb("radiance", inf, false)?;
    let scale = t.rgb("scale", inf, false)?;
    match (radiance, t.string("image")?) {
        (Some(_), Some(_)) => Err(t.err("image", "give either `radiance` or `image`, not both")),
        (Some(r), None) => {
            if scale.is_some() {
                return Err(t.err("scale", "`scale` goes with `image`"));
            }
            Ok(Environment::uniform(r))
        }
        (None, Some(file)) => load_environment(base.join(file), scale.unwrap_or(Vec3::ONE)),
        (None, None) => Err(t.err("radiance", "missing: give `radiance` or `image`")),
    }
}

/// The tables of the array of tables `key` (`[[object]]`, `[[light]]`); none if absent.
fn array_of_tables<'a>(top: &Tbl<'a>, key: &str) -> Result<Vec<&'a Table>, LoadError> {
    let Some(v) = top.get(key) else {
        return Ok(Vec::new());
    };
    let expected = format!("expected an array of tables ([[{key}]])");
    let Value::Array(a) = v else {
        return Err(top.err(key, format!("{expected}, found {}", describe(v))));
    };
    a.iter()
        .enumerate()
        .map(|(i, e)| match e {
            Value::Table(t) => Ok(t),
            other => Err(top.err(
                key,
                format!("{expected}, but element {} is {}", i + 1, describe(other)),
            )),
        })
        .collect()
}

/// The `[camera]` table.
fn camera(t: &Tbl<'_>) -> Result<Camera, LoadError> {
    t.check_keys(CAMERA_KEYS)?;
    let position = t.required("position", t.vec3("position")?)?;
    let look_at = t.required("look_at", t.vec3("look_at")?)?;
    let up = t.required("up", t.vec3("up")?)?;
    let view = look_at - position;
    if view.length_squared() == 0.0 {
        return Err(t.err("look_at", "equals position (no view direction)"));
    }
    if view.normalize().cross(up).length_squared() < 1e-12 {
        return Err(t.err("up", "is zero or parallel to the view direction"));
    }
    let fov_key = "vertical_fov_degrees";
    let fov = t.required(fov_key, t.number(fov_key)?)?;
    if !(fov > 0.0 && fov < 180.0) {
        return Err(t.err(fov_key, format!("{fov} is outside (0, 180)")));
    }
    let resolution = resolution(t)?;
    let aperture = t.number("aperture_radius")?.unwrap_or(0.0);
    t.check_range(
        "aperture_radius",
        "aperture_radius",
        aperture,
        0.0,
        f32::INFINITY,
        false,
    )?;
    let focus = t.number("focus_distance")?;
    if let Some(f) = focus {
        if f <= 0.0 {
            return Err(t.err("focus_distance", format!("{f} is not positive")));
        }
    }
    if aperture > 0.0 && focus.is_none() {
        return Err(t.err("focus_distance", "required when aperture_radius > 0"));
    }
    let mut camera = Camera::new(position, look_at, up, fov, resolution[0], resolution[1]);
    if aperture > 0.0 || focus.is_some() {
        camera = camera.with_thin_lens(aperture, focus.unwrap_or(0.0));
    }
    if let Some(s) = t.array("shutter", 2)? {
        let open = t.number_of("shutter", "shutter[0]", &s[0])?;
        let close = t.number_of("shutter", "shutter[1]", &s[1])?;
        if open > close {
            return Err(t.err(
                "shutter",
                format!("opens at {open} after it closes at {close}"),
            ));
        }
        camera = camera.with_shutter(open, close);
    }
    Ok(camera)
}

/// `[camera] resolution`: two integers ≥ 1, each at most [`MAX_RESOLUTION`], at most
/// [`MAX_PIXELS`] together.
fn resolution(t: &Tbl<'_>) -> Result<[u32; 2], LoadError> {
    let key = "resolution";
    let a = t.required(key, t.array(key, 2)?)?;
    let mut r = [0u32; 2];
    for (i, (side, v)) in ["width", "height"].iter().zip(a).enumerate() {
        let Value::Integer(n) = v else {
            return Err(t.err(
                key,
                format!(
                    "{key}[{i}] ({side}): expected an integer, found {}",
                    describe(v)
                ),
            ));
        };
        if *n < 1 {
            return Err(t.err(key, format!("{key}[{i}] ({side}) = {n} is not at least 1")));
        }
        if *n > i64::from(MAX_RESOLUTION) {
            return Err(LoadError::Limits {
                path: t.path.to_path_buf(),
                what: format!("[camera] {key}[{i}] ({side})"),
                value: *n as u64,
                limit: u64::from(MAX_RESOLUTION),
            });
        }
        r[i] = *n as u32;
    }
    let pixels = u64::from(r[0]) * u64::from(r[1]);
    if pixels > MAX_PIXELS {
        return Err(LoadError::Limits {
            path: t.path.to_path_buf(),
            what: format!("[camera] {key} (width × height pixels)"),
            value: pixels,
            limit: MAX_PIXELS,
        });
    }
    Ok(r)
}

/// The `[material.NAME]` tables, in the order they appear in the file.
fn materials(
    top: &Tbl<'_>,
    text: &str,
    textures: &mut Textures<'_>,
    builder: &mut strahl_scene::SceneBuilder,
) -> Result<Vec<(String, Material)>, LoadError> {
    let Some(all) = top.table("material")? else {
        return Ok(Vec::new());
    };
    let mut out = Vec::with_capacity(all.len());
    for name in document_order(text, "material", all) {
        let t = match &all[name.as_str()] {
            Value::Table(t) => Tbl::new(top.path, format!("material.{name}"), t),
            other => {
                let parent = Tbl::new(top.path, "material", all);
                return Err(parent.err(
                    &name,
                    format!(
                        "expected a table [material.{name}], found {}",
                        describe(other)
                    ),
                ));
            }
        };
        let mut m = material(&t)?;
        m.maps = textures.maps(&t, builder)?;
        out.push((name, m));
    }
    Ok(out)
}

/// The keys of the table `key` of the top level, in the order they appear in `text` (the
/// parsed table is sorted by key; the scene keeps the file's order of materials).
fn document_order(text: &str, key: &str, table: &Table) -> Vec<String> {
    let mut keys: Vec<(usize, String)> = Vec::new();
    if let Ok(doc) = toml::de::DeTable::parse(text) {
        if let Some((_, v)) = doc.get_ref().iter().find(|(k, _)| k.get_ref() == key) {
            if let toml::de::DeValue::Table(t) = v.get_ref() {
                keys = t
                    .iter()
                    .map(|(k, _)| (k.span().start, k.get_ref().to_string()))
                    .collect();
            }
        }
    }
    keys.sort();
    let mut names: Vec<String> = keys.into_iter().map(|(_, k)| k).collect();
    // Whatever the span pass missed (it cannot, for a file that parsed) keeps the sorted order.
    names.retain(|n| table.contains_key(n));
    for k in table.keys() {
        if !names.contains(k) {
            names.push(k.clone());
        }
    }
    names
}

/// One `[material.NAME]` table.
fn material(t: &Tbl<'_>) -> Result<Material, LoadError> {
    t.check_keys(MATERIAL_KEYS)?;
    let inf = f32::INFINITY;
    let d = Material::default();
    let scalar = |key: &str, default: f32| -> Result<f32, LoadError> {
        let v = t.number(key)?.unwrap_or(default);
        t.check_range(key, key, v, 0.0, inf, false)?;
        Ok(v)
    };
    let ior = t.number("ior")?.unwrap_or(d.ior);
    if ior <= 0.0 {
        return Err(t.err("ior", format!("{ior} is not positive")));
    }
    // A texture without its colour: the colour defaults to (nearly) one, so that the texture
    // alone shows (ρ stays below 1).
    let textured = |colour: &str, default: Vec3, one: f32| {
        let texture = TEXTURE_KEYS.iter().find(|(_, c)| *c == colour);
        match texture {
            Some((key, _)) if t.get(key).is_some() => Vec3::splat(one),
            _ => default,
        }
    };
    Ok(Material {
        diffuse: t
            .rgb("diffuse", 1.0, true)?
            .unwrap_or(textured("diffuse", d.diffuse, 0.999)),
        specular: t
            .rgb("specular", 1.0, false)?
            .unwrap_or(textured("specular", d.specular, 1.0)),
        shininess: scalar("shininess", d.shininess)?,
        mirror: t.rgb("mirror", 1.0, false)?.unwrap_or(d.mirror),
        transmission: t.rgb("transmission", 1.0, false)?.unwrap_or(d.transmission),
        ior,
        gloss: scalar("gloss", d.gloss)?,
        emission: t
            .rgb("emission", inf, false)?
            .unwrap_or(textured("emission", d.emission, 1.0)),
        maps: d.maps,
        opacity: d.opacity,
        alpha_cutoff: d.alpha_cutoff,
        normal_scale: d.normal_scale,
    })
}

/// One `[[object]]` table (the `index`-th, 0-based), given the defined materials and the names
/// of the objects before it.
fn object(
    path: &Path,
    base: &Path,
    index: usize,
    table: &Table,
    materials: &[&str],
    earlier: &[String],
) -> Result<ObjectDesc, LoadError> {
    let mut t = Tbl::new(path, format!("object #{}", index + 1), table);
    let name = t.required("name", t.string("name")?)?;
    if name.is_empty() {
        return Err(t.err("name", "must not be empty"));
    }
    t.name = format!("object {name:?}");
    t.check_keys(OBJECT_KEYS)?;
    if let Some(j) = earlier.iter().position(|n| n == name) {
        return Err(t.err(
            "name",
            format!("object #{} is already named {name:?}", j + 1),
        ));
    }
    let material = t.required("material", t.string("material")?)?;
    if !materials.contains(&material) {
        return Err(t.err(
            "material",
            format!(
                "the material {material:?} is not defined (defined: {})",
                if materials.is_empty() {
                    "none".to_string()
                } else {
                    materials.join(", ")
                }
            ),
        ));
    }
    let translate = t.vec3("translate")?;
    let scale = scale(&t)?;
    let motion = t.vec3("motion")?.unwrap_or(Vec3::ZERO);
    let desc = match (t.get("mesh"), t.get("sphere")) {
        (Some(_), Some(_)) => {
            return Err(t.err(
                "sphere",
                "an object has either `mesh` or `sphere`, not both",
            ));
        }
        (None, None) => {
            return Err(t.err("mesh", "missing: an object needs `mesh` or `sphere`"));
        }
        (Some(_), None) => {
            let file = t.string("mesh")?.unwrap_or_default();
            if file.is_empty() {
                return Err(t.err("mesh", "the path is empty"));
            }
            let full = base.join(file);
            let context = format!("mesh of [{}] in {}", t.name, path.display());
            let mesh = crate::obj::load_obj_mesh(&full).map_err(|e| with_context(e, &context))?;
            if mesh.is_empty() {
                return Err(t.err("mesh", format!("{} has no faces", full.display())));
            }
            ObjectDesc::mesh(name, maps::normals(&t, mesh)?, material)
        }
        (None, Some(_)) => {
            maps::no_normals_on_spheres(&t)?;
            let s = t.required("sphere", t.table("sphere")?)?;
            let s = Tbl::new(path, format!("{}.sphere", t.name), s);
            s.check_keys(SPHERE_KEYS)?;
            let center = s.required("center", s.vec3("center")?)?;
            let radius = s.required("radius", s.number("radius")?)?;
            if radius <= 0.0 {
                return Err(s.err("radius", format!("{radius} is not positive")));
            }
            if let Some(v) = scale {
                let a = v.abs();
                if a.x != a.y || a.x != a.z {
                    return Err(t.err(
                        "scale",
                        "an analytic sphere takes only a uniform scale (one number)",
                    ));
                }
            }
            ObjectDesc::sphere(name, center, radius, material)
        }
    };
    let desc = if translate.is_some() || scale.is_some() {
        desc.transformed(Affine3A::from_scale_rotation_translation(
            scale.unwrap_or(Vec3::ONE),
            Quat::IDENTITY,
            translate.unwrap_or(Vec3::ZERO),
        ))
    } else {
        desc
    };
    Ok(desc.moving(motion))
}

/// `scale`: a number or three numbers, none zero.
fn scale(t: &Tbl<'_>) -> Result<Option<Vec3>, LoadError> {
    let v = match t.get("scale") {
        None => return Ok(None),
        Some(Value::Array(_)) => t.vec3("scale")?.unwrap_or(Vec3::ONE),
        Some(_) => Vec3::splat(t.number("scale")?.unwrap_or(1.0)),
    };
    if v.cmpeq(Vec3::ZERO).any() {
        return Err(t.err("scale", "a scale of 0 flattens the object"));
    }
    Ok(Some(v))
}

/// One `[[light]]` table.
fn light(t: &Tbl<'_>) -> Result<Light, LoadError> {
    t.check_keys(LIGHT_KEYS)?;
    let kind = t.required("type", t.string("type")?)?;
    if kind != "point" {
        return Err(t.err(
            "type",
            format!(
                "unsupported light type {kind:?}: only \"point\" lights are supported \
                 (area lights are objects with an emissive material)"
            ),
        ));
    }
    let position = t.required("position", t.vec3("position")?)?;
    let intensity = t.required("intensity", t.rgb("intensity", f32::INFINITY, false)?)?;
    Ok(Light::point(position, intensity))
}

/// The file a mesh object is written to by [`write_toml`]: `NAME_INDEX_OBJECT.obj` with the
/// object's name reduced to `[A-Za-z0-9_-]`.
pub(crate) fn mesh_file_name(name: &str, index: usize, object: &str) -> PathBuf {
    let clean: String = object
        .chars()
        .take(40)
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    PathBuf::from(format!("{name}_{index}_{clean}.obj"))
}
