//! The MTL side of the OBJ loader: checking what `tobj` would misread, mapping an MTL entry
//! onto a strahl [`Material`], and finding its texture maps (the tables are in the parent
//! module's docs).

use std::path::{Path, PathBuf};

use glam::Vec3;
use strahl_scene::{Maps, Material, Wrap};

use super::{invalid, syntax};
use crate::LoadError;

/// The largest diffuse reflectance: strahl needs ρ < 1, so a `map_Kd` without `Kd` gets this.
const MAX_DIFFUSE: f32 = 0.999;

/// A texture map statement strahl reads: its key, the image file (relative to the MTL file's
/// folder), the wrap mode (`-clamp on`: clamp, else repeat) and the bump multiplier (`-bm`,
/// default 1).
#[derive(Clone, Debug, PartialEq)]
pub(super) struct MapFile {
    pub(super) key: &'static str,
    pub(super) file: PathBuf,
    pub(super) wrap: Wrap,
    pub(super) bm: f32,
}

/// The texture maps of an MTL entry that strahl reads.
#[derive(Clone, Debug, Default)]
pub(super) struct MapFiles {
    /// `map_Kd`.
    pub(super) diffuse: Option<MapFile>,
    /// `map_Ks`.
    pub(super) specular: Option<MapFile>,
    /// `map_Ke`.
    pub(super) emission: Option<MapFile>,
    /// `map_d`: coverage, for an alpha cut-out.
    pub(super) alpha: Option<MapFile>,
    /// `norm`: a tangent-space normal map.
    pub(super) normal: Option<MapFile>,
    /// `map_Bump` or `bump`: a height map, made into a normal map.
    pub(super) bump: Option<MapFile>,
}

/// The `map_Kd`, `map_Ks` and `map_Ke` statements of MTL entry `m` of file `file` (keys in any
/// case), their options parsed: `-clamp on|off` sets the wrap mode; `-blendu`, `-blendv`,
/// `-bm`, `-boost`, `-cc`, `-imfchan`, `-mm`, `-o`, `-s`, `-t` and `-texres` are accepted and
/// ignored; another option is an error.
pub(super) fn map_files(file: &Path, m: &tobj::Material) -> Result<MapFiles, LoadError> {
    let table = format!("newmtl {}", m.name);
    let unknown = |key: &str| {
        m.unknown_param
            .iter()
            .find(|(k, _)| k.eq_ignore_ascii_case(key))
            .map(|(_, v)| v.clone())
    };
    let dir = file.parent().unwrap_or(Path::new(""));
    let parse = |key: &'static str, value: Option<String>| -> Result<Option<MapFile>, LoadError> {
        let Some(value) = value else { return Ok(None) };
        let (name, wrap, bm) = map_statement(&value).map_err(|e| invalid(file, &table, key, e))?;
        let relative = PathBuf::from(&name);
        let mut path = dir.join(&relative);
        // Windows exporters write `dir\\file.png`.
        if !path.exists() && name.contains('\\') {
            path = dir.join(name.replace('\\', "/"));
        }
        Ok(Some(MapFile {
            key,
            file: path,
            wrap,
            bm,
        }))
    };
    Ok(MapFiles {
        diffuse: parse(
            "map_Kd",
            m.diffuse_texture.clone().or_else(|| unknown("map_Kd")),
        )?,
        specular: parse(
            "map_Ks",
            m.specular_texture.clone().or_else(|| unknown("map_Ks")),
        )?,
        emission: parse("map_Ke", unknown("map_Ke"))?,
        alpha: parse(
            "map_d",
            m.dissolve_texture.clone().or_else(|| unknown("map_d")),
        )?,
        normal: parse("norm", unknown("norm"))?,
        bump: parse(
            "map_Bump",
            m.normal_texture
                .clone()
                .or_else(|| unknown("map_Bump"))
                .or_else(|| unknown("bump")),
        )?,
    })
}

/// The file name and wrap mode of a texture map statement's arguments `[options] file` (the
/// file name may contain spaces).
fn map_statement(value: &str) -> Result<(String, Wrap, f32), String> {
    fn split(s: &str) -> (&str, &str) {
        let s = s.trim_start();
        let end = s.find(char::is_whitespace).unwrap_or(s.len());
        (&s[..end], s[end..].trim_start())
    }
    let mut rest = value.trim();
    let mut wrap = Wrap::Repeat;
    let mut bm = 1.0;
    while rest.starts_with('-') {
        let (option, mut after) = split(rest);
        let (min, max) = match option {
            "-blendu" | "-blendv" | "-bm" | "-boost" | "-cc" | "-clamp" | "-imfchan"
            | "-texres" => (1, 1),
            "-mm" => (2, 2),
            "-o" | "-s" | "-t" => (1, 3),
            other => return Err(format!("unknown texture option `{other}`")),
        };
        let mut args = Vec::new();
        while args.len() < max {
            let (word, next) = split(after);
            if word.is_empty() || (args.len() >= min && word.parse::<f32>().is_err()) {
                break;
            }
            args.push(word);
            after = next;
        }
        if args.len() < min {
            return Err(format!("`{option}` needs {min} argument(s)"));
        }
        if option == "-bm" {
            bm = match args[0].parse::<f32>() {
                Ok(v) if v.is_finite() => v,
                _ => return Err(format!("`-bm {}`: expected a finite number", args[0])),
            };
        }
        if option == "-clamp" {
            wrap = match args[0] {
                "on" => Wrap::Clamp,
                "off" => Wrap::Repeat,
                other => return Err(format!("`-clamp {other}`: expected on or off")),
            };
        }
        rest = after;
    }
    if rest.is_empty() {
        return Err("no image file after the options".into());
    }
    Ok((rest.to_string(), wrap, bm))
}

/// The material of an MTL entry with the texture maps `maps` (see the [`obj` module
/// docs](crate::obj) for the mapping; the maps' textures are set by the caller).
pub(super) fn material(
    file: &Path,
    m: &tobj::Material,
    maps: &MapFiles,
) -> Result<Material, LoadError> {
    let table = format!("newmtl {}", m.name);
    let err = |key: &str, msg: String| invalid(file, &table, key, msg);
    let check = |key: &str, v: f32, hi: f32, open: bool| -> Result<f32, LoadError> {
        let above = if open { v >= hi } else { v > hi };
        if !v.is_finite() || v < 0.0 || above {
            let range = match (hi.is_finite(), open) {
                (false, _) => "[0, ∞)".to_string(),
                (true, true) => format!("[0, {hi})"),
                (true, false) => format!("[0, {hi}]"),
            };
            return Err(err(key, format!("{v} is outside {range}")));
        }
        Ok(v)
    };
    let rgb = |key: &str, v: Option<[f32; 3]>, hi: f32, open: bool| -> Result<Vec3, LoadError> {
        let v = v.unwrap_or([0.0; 3]);
        for c in v {
            check(key, c, hi, open)?;
        }
        Ok(Vec3::from_array(v))
    };
    let illum = m.illumination_model.unwrap_or(2);
    if illum > 10 {
        return Err(err(
            "illum",
            format!("{illum} is not an illumination model (0–10)"),
        ));
    }
    // A map without its colour: the colour defaults to (nearly) one, so the map alone shows.
    let or_map = |v: Option<[f32; 3]>, map: &Option<MapFile>, one: f32| {
        v.or_else(|| map.as_ref().map(|_| [one; 3]))
    };
    let diffuse = rgb(
        "Kd",
        or_map(m.diffuse, &maps.diffuse, MAX_DIFFUSE),
        1.0,
        true,
    )?;
    let ks = rgb("Ks", or_map(m.specular, &maps.specular, 1.0), 1.0, false)?;
    let ns = check("Ns", m.shininess.unwrap_or(0.0), f32::INFINITY, false)?;
    let emission = rgb(
        "Ke",
        or_map(m.emissive, &maps.emission, 1.0),
        f32::INFINITY,
        false,
    )?;
    let ior = m.optical_density.unwrap_or(1.0);
    if !(ior.is_finite() && ior > 0.0) {
        return Err(err(
            "Ni",
            format!("{ior} is not a positive index of refraction"),
        ));
    }
    let transmission = if let Some(tf) = m.unknown_param.get("Tf") {
        rgb(
            "Tf",
            Some(numbers3(tf).unwrap_or([f32::NAN; 3])),
            1.0,
            false,
        )?
    } else if let Some(d) = m.dissolve {
        Vec3::splat(1.0 - check("d", d, 1.0, false)?)
    } else if let Some(tr) = m.unknown_param.get("Tr") {
        let tr = tr.trim().parse::<f32>().unwrap_or(f32::NAN);
        Vec3::splat(check("Tr", tr, 1.0, false)?)
    } else {
        Vec3::ZERO
    };
    let (specular, shininess, mirror) = match illum {
        0 | 1 => (Vec3::ZERO, 0.0, Vec3::ZERO),
        3..=9 => (Vec3::ZERO, 0.0, ks),
        _ => (ks, ns, Vec3::ZERO),
    };
    Ok(Material {
        diffuse,
        specular,
        shininess,
        mirror,
        transmission,
        ior,
        gloss: 0.0,
        emission,
        maps: Maps::default(),
        opacity: 1.0,
        alpha_cutoff: 0.0,
        normal_scale: 1.0,
    })
}

/// Three numbers separated by white space.
fn numbers3(s: &str) -> Option<[f32; 3]> {
    let v: Vec<f32> = s
        .split_whitespace()
        .map(str::parse)
        .collect::<Result<_, _>>()
        .ok()?;
    v.try_into().ok()
}

/// Checks the MTL statements that `tobj` would misread (or report without a line).
pub(super) fn check_mtl(path: &Path, text: &str) -> Result<(), LoadError> {
    for (i, line) in text.lines().enumerate() {
        let n = i + 1;
        let mut words = line.split_whitespace();
        let Some(key) = words.next() else { continue };
        let rest: Vec<&str> = words.collect();
        let numbers = |k: usize| rest.len() == k && rest.iter().all(|w| w.parse::<f32>().is_ok());
        match key {
            "Ka" | "Kd" | "Ks" | "Ke" | "Tf" if !numbers(3) => {
                return Err(syntax(
                    path,
                    n,
                    format!("`{key}` needs three numbers r g b"),
                ));
            }
            "Ns" | "Ni" | "d" | "Tr" if !numbers(1) => {
                return Err(syntax(path, n, format!("`{key}` needs one number")));
            }
            "illum" if !(rest.len() == 1 && rest[0].parse::<u8>().is_ok()) => {
                return Err(syntax(path, n, "`illum` needs an integer 0–10"));
            }
            "newmtl" if rest.is_empty() => {
                return Err(syntax(path, n, "`newmtl` needs a name"));
            }
            _ => {}
        }
    }
    Ok(())
}
