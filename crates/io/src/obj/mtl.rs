//! The MTL side of the OBJ loader: checking what `tobj` would misread, and mapping an MTL
//! entry onto a strahl [`Material`] (the table is in the parent module's docs).

use std::path::Path;

use glam::Vec3;
use strahl_scene::Material;

use super::{invalid, syntax};
use crate::LoadError;

/// The material of an MTL entry (see the [`obj` module docs](crate::obj) for the mapping).
pub(super) fn material(file: &Path, m: &tobj::Material) -> Result<Material, LoadError> {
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
    let diffuse = rgb("Kd", m.diffuse, 1.0, true)?;
    let ks = rgb("Ks", m.specular, 1.0, false)?;
    let ns = check("Ns", m.shininess.unwrap_or(0.0), f32::INFINITY, false)?;
    let emission = rgb("Ke", m.emissive, f32::INFINITY, false)?;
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
