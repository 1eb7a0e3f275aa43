//! The line-by-line pass over an OBJ file: the checks `tobj` does not make (or would make
//! without a line), and the geometry in file order, from which the mesh of the TOML format's
//! `mesh` key is built ([`Scan::mesh`]).

use std::collections::HashMap;
use std::path::Path;

use glam::{Vec2, Vec3};
use strahl_scene::Mesh;

use super::{invalid, syntax};
use crate::LoadError;

/// One face corner: 0-based indices of its position, texture coordinate and normal.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) struct Corner {
    v: u32,
    vt: Option<u32>,
    vn: Option<u32>,
}

/// The geometry of an OBJ file in file order, and its `usemtl` statements.
#[derive(Default)]
pub(super) struct Scan {
    /// Every `v`, in file order (divided by `w` where one is given).
    positions: Vec<Vec3>,
    /// Every `vt` as strahl's texture coordinates: `(u, 1 − v)`, computed in f64 (so that
    /// the writer's `1 − v` reads back exactly).
    uvs: Vec<Vec2>,
    /// Every `vn`.
    normals: Vec<Vec3>,
    /// Every face, fan-triangulated.
    faces: Vec<[Corner; 3]>,
    /// The `usemtl` statements: (line, material name).
    pub(super) uses: Vec<(usize, String)>,
}

impl Scan {
    /// The mesh of all faces (of all objects and groups), with the normals and texture
    /// coordinates (`1 − v` stored: strahl's v runs down) the faces give, in one of two layouts:
    ///
    /// - **the file's**, when every corner's `vt` and `vn` (where given) have the index of its
    ///   `v`, and there are as many `vt` (and `vn`) as `v` or none: every `v` in file order
    ///   (also those no face uses), each with the `vt` and `vn` of its own index, faces by their
    ///   indices (what [`crate::write_toml`] writes, so that it reads back identical); the same
    ///   for a file without `vt` and `vn`;
    /// - otherwise one vertex per distinct (v, vt, vn) corner, in first-use order (`tobj`'s
    ///   single-index layout, as [`super::load_obj`] has it).
    ///
    /// An attribute that some corners give and others do not is dropped.
    pub(super) fn mesh(&self) -> Mesh {
        let corners = || self.faces.iter().flatten();
        let has_uv = corners().all(|c| c.vt.is_some());
        let has_normal = corners().all(|c| c.vn.is_some());
        let aligned = |count: usize, index: fn(&Corner) -> Option<u32>, used: bool| {
            !used || (count == self.positions.len() && corners().all(|c| index(c) == Some(c.v)))
        };
        if aligned(self.uvs.len(), |c| c.vt, has_uv)
            && aligned(self.normals.len(), |c| c.vn, has_normal)
        {
            let mut mesh = Mesh::new(
                self.positions.clone(),
                self.faces.iter().map(|f| f.map(|c| c.v)).collect(),
            );
            if has_uv && !self.faces.is_empty() {
                mesh.uvs.clone_from(&self.uvs);
            }
            if has_normal && !self.faces.is_empty() {
                mesh.normals = self.normals.clone();
            }
            return mesh;
        }
        let mut index: HashMap<Corner, u32> = HashMap::new();
        let mut mesh = Mesh::default();
        for face in &self.faces {
            let f = face.map(|c| {
                // A dropped attribute does not tell vertices apart.
                let c = Corner {
                    v: c.v,
                    vt: c.vt.filter(|_| has_uv),
                    vn: c.vn.filter(|_| has_normal),
                };
                *index.entry(c).or_insert_with(|| {
                    mesh.positions.push(self.positions[c.v as usize]);
                    if let Some(t) = c.vt {
                        mesh.uvs.push(self.uvs[t as usize]);
                    }
                    if let Some(n) = c.vn {
                        mesh.normals.push(self.normals[n as usize]);
                    }
                    mesh.positions.len() as u32 - 1
                })
            });
            mesh.indices.push(f);
        }
        mesh
    }
}

/// Parses the numbers after a statement's keyword as `T`; `None` if one is not a number or
/// their count is not one of `counts`.
fn numbers<T: std::str::FromStr>(words: &[&str], counts: &[usize]) -> Option<Vec<T>> {
    let v: Vec<T> = words
        .iter()
        .map(|w| w.parse().ok())
        .collect::<Option<_>>()?;
    counts.contains(&v.len()).then_some(v)
}

/// Reads the geometry in file order and checks what `tobj` does not check (or would not report
/// with a line).
pub(super) fn scan_obj(path: &Path, text: &str) -> Result<Scan, LoadError> {
    let mut scan = Scan::default();
    for (i, line) in text.lines().enumerate() {
        let n = i + 1;
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => {
                let words: Vec<&str> = words.collect();
                let parsed: Option<Vec<f32>> = words.iter().map(|w| w.parse().ok()).collect();
                let p = match parsed {
                    Some(p) if p.len() == 3 || p.len() == 6 => Vec3::new(p[0], p[1], p[2]),
                    Some(p) if p.len() == 4 && p[3] != 0.0 => Vec3::new(p[0], p[1], p[2]) / p[3],
                    _ => {
                        return Err(syntax(
                            path,
                            n,
                            "`v` needs three numbers x y z (and an optional w ≠ 0 or r g b)",
                        ));
                    }
                };
                if !p.is_finite() {
                    return Err(invalid(
                        path,
                        &format!("line {n}"),
                        "v",
                        format!("the vertex `{}` is not finite", words.join(" ")),
                    ));
                }
                scan.positions.push(p);
            }
            Some("vt") => {
                let words: Vec<&str> = words.collect();
                // u as f32; v in f64, so that 1 − v is exact for the writer's values.
                let (Some(u), Some(v)) = (
                    numbers::<f32>(&words, &[2, 3]),
                    numbers::<f64>(&words, &[2, 3]),
                ) else {
                    return Err(syntax(
                        path,
                        n,
                        "`vt` needs two numbers u v (and an optional w)",
                    ));
                };
                scan.uvs.push(Vec2::new(u[0], (1.0 - v[1]) as f32));
            }
            Some("vn") => {
                let words: Vec<&str> = words.collect();
                let Some(v) = numbers::<f32>(&words, &[3]) else {
                    return Err(syntax(path, n, "`vn` needs three numbers x y z"));
                };
                scan.normals.push(Vec3::new(v[0], v[1], v[2]));
            }
            Some("f") => {
                let corners: Vec<&str> = words.collect();
                if corners.len() < 3 {
                    return Err(syntax(path, n, "a face needs at least three vertices"));
                }
                let counts = [scan.positions.len(), scan.uvs.len(), scan.normals.len()];
                let mut face = Vec::with_capacity(corners.len());
                for c in corners {
                    face.push(corner(path, n, c, counts)?);
                }
                scan.faces
                    .extend((2..face.len()).map(|k| [face[0], face[k - 1], face[k]]));
            }
            Some("usemtl") => {
                let name = line.trim().get(6..).unwrap_or("").trim();
                if name.is_empty() {
                    return Err(syntax(path, n, "`usemtl` needs a material name"));
                }
                scan.uses.push((n, name.to_string()));
            }
            _ => {}
        }
    }
    if scan.positions.len() > u32::MAX as usize {
        return Err(LoadError::Limits {
            path: path.to_path_buf(),
            what: "vertices".into(),
            value: scan.positions.len() as u64,
            limit: u64::from(u32::MAX),
        });
    }
    Ok(scan)
}

/// Checks one face corner `v`, `v/vt`, `v//vn` or `v/vt/vn` of line `n` against the numbers of
/// positions, texture coordinates and normals defined before it; returns its 0-based indices.
fn corner(path: &Path, n: usize, corner: &str, counts: [usize; 3]) -> Result<Corner, LoadError> {
    let parts: Vec<&str> = corner.split('/').collect();
    if parts.len() > 3 || parts[0].is_empty() {
        return Err(syntax(path, n, format!("malformed face vertex `{corner}`")));
    }
    let mut indices = [None; 3];
    let kinds = ["vertex", "texture coordinate", "normal"];
    for (j, ((part, count), what)) in parts.iter().zip(counts).zip(kinds).enumerate() {
        if part.is_empty() {
            continue;
        }
        let Ok(k) = part.parse::<i64>() else {
            return Err(syntax(path, n, format!("malformed face vertex `{corner}`")));
        };
        if k == 0 || k.unsigned_abs() > count as u64 {
            return Err(invalid(
                path,
                &format!("line {n}"),
                "f",
                format!(
                    "`{corner}` refers to {what} {k}, but {count} {what}(s) precede it \
                     (OBJ indices start at 1; negative ones count back)"
                ),
            ));
        }
        let index = if k > 0 { k - 1 } else { count as i64 + k };
        indices[j] = Some(index as u32);
    }
    Ok(Corner {
        v: indices[0].unwrap_or(0),
        vt: indices[1],
        vn: indices[2],
    })
}
