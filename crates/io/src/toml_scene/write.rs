//! The TOML writer: a [`Scene`] as `NAME.toml` plus one OBJ file per mesh object
//! ([`write_toml`]).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use glam::Vec3;
use strahl_scene::{Light, Material, Mesh, Scene, Shape};

use crate::LoadError;

/// Writes `scene` as `dir/NAME.toml` in the format of `docs/scene-format.md`, with each mesh
/// object in `dir/NAME_INDEX_OBJECT.obj` (`INDEX` the object's 0-based index, `OBJECT` its
/// name reduced to `[A-Za-z0-9_-]`), and returns the path of the TOML file. `dir` is created
/// if needed; existing files of those names are replaced.
///
/// The scene holds world-space geometry (transforms were applied when it was built), so no
/// `translate` or `scale` is written: meshes go to their OBJ files as they are, spheres
/// inline. Numbers are written in Rust's shortest round-trip form of `f32` (`{:?}`), so every
/// value reads back bit for bit.
///
/// Materials are written with their non-default keys, the camera with its lens and shutter
/// when set, the point lights, and `[render]` when the background or ambient term is not
/// zero. Meshes are written exactly: every vertex in order (also unused ones), every face
/// with its indices, so [`crate::load_toml`] gives back the same scene (`==`, but for the
/// last bit of shading normals, below).
///
/// ```
/// let scene = strahl_scene::presets::cornell_box();
/// let dir = std::env::temp_dir().join(format!("strahl-doc-write-{}", std::process::id()));
/// let file = strahl_io::write_toml(&scene, &dir, "box")?;
/// assert_eq!(strahl_io::load_toml(&file)?, scene);
/// std::fs::remove_dir_all(&dir).ok();
/// # Ok::<(), strahl_io::LoadError>(())
/// ```
///
/// Shading normals and texture coordinates go to the OBJ files (one `vn` and one `vt` per
/// vertex, faces `f a/a/a`) and read back with the mesh (the TOML format's default
/// `normals = "file"`): texture coordinates bit for bit (for |v| ≥ 2⁻³⁰ or v = 0, where
/// `1 − v` is exact in f64), shading normals to within an ulp, since the scene normalises
/// them again when it is built. A scene without shading normals reads back equal (`==`).
///
/// # Errors
/// [`LoadError::Io`] if `name` is not a plain file name (empty, or with a path separator or
/// `..`), or if a file cannot be written; [`LoadError::Unsupported`] (naming the material or
/// object, before anything is written) for what the format cannot hold: a material with
/// textures (the texture images are not written), a mesh with vertex colours, an environment
/// light.
pub fn write_toml(scene: &Scene, dir: impl AsRef<Path>, name: &str) -> Result<PathBuf, LoadError> {
    let dir = dir.as_ref();
    let toml_path = dir.join(format!("{name}.toml"));
    if name.is_empty() || name.contains(['/', '\\']) || name.contains("..") {
        return Err(LoadError::Io {
            path: toml_path,
            source: std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                "the scene name must be a plain file name",
            ),
        });
    }
    // What the format cannot hold is refused before anything is written.
    let unsupported = |what: String| LoadError::Unsupported {
        path: toml_path.clone(),
        what,
    };
    if let Some((n, _)) = scene.materials().iter().find(|(_, m)| !m.maps.is_empty()) {
        return Err(unsupported(format!(
            "material {n:?} has textures: write_toml does not write textures"
        )));
    }
    for o in scene.objects() {
        if let Shape::Mesh(m) = &o.shape {
            if m.has_colors() {
                return Err(unsupported(format!(
                    "object {:?} has vertex colours: OBJ files hold none",
                    o.name
                )));
            }
        }
    }
    if scene.environment().is_some() {
        return Err(unsupported(
            "the scene has an environment light: the format has none".into(),
        ));
    }
    std::fs::create_dir_all(dir).map_err(|source| LoadError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut out = String::from("# Written by strahl-io; the format is docs/scene-format.md.\n");
    camera(&mut out, scene);
    for (n, m) in scene.materials() {
        material(&mut out, n, m);
    }
    for (i, o) in scene.objects().iter().enumerate() {
        let _ = write!(out, "\n[[object]]\nname = {}\n", string(&o.name));
        match &o.shape {
            Shape::Mesh(m) => {
                let file = super::mesh_file_name(name, i, &o.name);
                let path = dir.join(&file);
                std::fs::write(&path, obj_text(m)).map_err(|source| LoadError::Io {
                    path: path.clone(),
                    source,
                })?;
                let _ = writeln!(out, "mesh = {}", string(&file.to_string_lossy()));
            }
            Shape::Sphere(s) => {
                let _ = writeln!(
                    out,
                    "sphere = {{ center = {}, radius = {:?} }}",
                    vec3(s.center),
                    s.radius
                );
            }
        }
        let material = &scene.materials()[o.material].0;
        let _ = writeln!(out, "material = {}", string(material));
        if o.motion != Vec3::ZERO {
            let _ = writeln!(out, "motion = {}", vec3(o.motion));
        }
    }
    for l in scene.lights() {
        match l {
            Light::Point {
                position,
                intensity,
            } => {
                let _ = write!(
                    out,
                    "\n[[light]]\ntype = \"point\"\nposition = {}\nintensity = {}\n",
                    vec3(*position),
                    vec3(*intensity)
                );
            }
        }
    }
    if scene.background() != Vec3::ZERO || scene.ambient() != Vec3::ZERO {
        out.push_str("\n[render]\n");
        let _ = writeln!(out, "background = {}", vec3(scene.background()));
        let _ = writeln!(out, "ambient = {}", vec3(scene.ambient()));
    }
    std::fs::write(&toml_path, out).map_err(|source| LoadError::Io {
        path: toml_path.clone(),
        source,
    })?;
    Ok(toml_path)
}

/// The `[camera]` table.
fn camera(out: &mut String, scene: &Scene) {
    let c = scene.camera();
    let _ = write!(
        out,
        "\n[camera]\nposition = {}\nlook_at = {}\nup = {}\nvertical_fov_degrees = {:?}\n\
         resolution = [{}, {}]\n",
        vec3(c.position),
        vec3(c.look_at),
        vec3(c.up),
        c.vertical_fov_degrees,
        c.resolution[0],
        c.resolution[1]
    );
    if c.aperture_radius != 0.0 {
        let _ = writeln!(out, "aperture_radius = {:?}", c.aperture_radius);
    }
    if c.focus_distance > 0.0 {
        let _ = writeln!(out, "focus_distance = {:?}", c.focus_distance);
    }
    if c.shutter != [0.0, 0.0] {
        let _ = writeln!(out, "shutter = [{:?}, {:?}]", c.shutter[0], c.shutter[1]);
    }
}

/// One `[material.NAME]` table with the keys that differ from the defaults.
fn material(out: &mut String, name: &str, m: &Material) {
    let d = Material::default();
    let _ = writeln!(out, "\n[material.{}]", key(name));
    for (k, v, dv) in [
        ("diffuse", m.diffuse, d.diffuse),
        ("specular", m.specular, d.specular),
        ("mirror", m.mirror, d.mirror),
        ("transmission", m.transmission, d.transmission),
        ("emission", m.emission, d.emission),
    ] {
        if v != dv {
            let _ = writeln!(out, "{k} = {}", vec3(v));
        }
    }
    for (k, v, dv) in [
        ("shininess", m.shininess, d.shininess),
        ("ior", m.ior, d.ior),
        ("gloss", m.gloss, d.gloss),
    ] {
        if v != dv {
            let _ = writeln!(out, "{k} = {v:?}");
        }
    }
}

/// An OBJ file of `mesh`: one `v` line per vertex, in order, its texture coordinates as one
/// `vt u v` line per vertex (`v = 1 − v_strahl`, computed and written in f64, so that the
/// reader's `1 − v` gives the value back) and its normals as one `vn` line per vertex, and one
/// `f` line per face (1-based indices, the same index for `v`, `vt` and `vn`).
pub(crate) fn obj_text(mesh: &Mesh) -> String {
    let mut out = String::from("# Written by strahl-io.\n");
    for p in &mesh.positions {
        let _ = writeln!(out, "v {:?} {:?} {:?}", p.x, p.y, p.z);
    }
    for t in &mesh.uvs {
        let _ = writeln!(out, "vt {:?} {:?}", t.x, 1.0 - f64::from(t.y));
    }
    for n in &mesh.normals {
        let _ = writeln!(out, "vn {:?} {:?} {:?}", n.x, n.y, n.z);
    }
    let corner = |i: u32| match (mesh.has_uvs(), mesh.has_normals()) {
        (false, false) => format!("{}", i + 1),
        (true, false) => format!("{0}/{0}", i + 1),
        (false, true) => format!("{0}//{0}", i + 1),
        (true, true) => format!("{0}/{0}/{0}", i + 1),
    };
    for [a, b, c] in &mesh.indices {
        let _ = writeln!(out, "f {} {} {}", corner(*a), corner(*b), corner(*c));
    }
    out
}

/// `[x, y, z]` with round-trip numbers.
fn vec3(v: Vec3) -> String {
    format!("[{:?}, {:?}, {:?}]", v.x, v.y, v.z)
}

/// A TOML basic string.
fn string(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            '\r' => out.push_str("\\r"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04X}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// A TOML key: bare when it can be, quoted otherwise.
fn key(s: &str) -> String {
    let bare = !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
    if bare { s.to_string() } else { string(s) }
}
