//! `strahl_io::load_obj` on an OBJ file with its MTL file: the input is split at
//! `strahl_io_fuzz::MTL_SEPARATOR` into `fuzz.obj` (after a first line `mtllib fuzz.mtl`) and
//! `fuzz.mtl`, written side by side in a working folder that also holds the repository's test
//! meshes, MTL files and a few textures. The OBJ is then loaded a second time as the mesh of a
//! TOML scene (the loader of the `mesh` key, with `normals = "smooth"`), unless `load_obj`
//! rejected the OBJ file itself (a syntax error or invalid value there: the mesh loader
//! parses the OBJ the same way and would reject it too).
#![no_main]

use std::path::PathBuf;
use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;
use strahl_io::LoadError;

static DIR: OnceLock<PathBuf> = OnceLock::new();

const SCENE: &str = r#"
[camera]
position = [0, 0, 5]
look_at = [0, 0, 0]
up = [0, 1, 0]
vertical_fov_degrees = 40
resolution = [8, 8]

[material.m]
diffuse = [0.5, 0.5, 0.5]

[[object]]
name = "o"
mesh = "fuzz.obj"
material = "m"
normals = "smooth"
"#;

fuzz_target!(|data: &[u8]| {
    let dir = DIR.get_or_init(|| strahl_io_fuzz::workdir("obj_mtl"));
    let (obj, mtl) = strahl_io_fuzz::split_obj_mtl(data);
    let mut text = b"mtllib fuzz.mtl\n".to_vec();
    text.extend_from_slice(obj);
    let obj_path = dir.join("fuzz.obj");
    strahl_io_fuzz::write(&obj_path, &text);
    strahl_io_fuzz::write(&dir.join("fuzz.mtl"), mtl);
    let obj_rejected = match strahl_io::load_obj(&obj_path) {
        Err(e @ (LoadError::Syntax { .. } | LoadError::Invalid { .. })) => e.path() == obj_path,
        _ => false,
    };
    if !obj_rejected {
        let _ = strahl_io::parse_toml(SCENE, dir.join("scene.toml"));
    }
});
