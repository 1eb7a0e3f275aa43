//! The bad-input suite: every malformed file in `tests/data/bad/` gives the documented
//! `LoadError` variant, with the file, the table and the key in its message, and nothing
//! panics. `base.toml` is the valid scene each TOML file there changes in one place.

use std::path::{Path, PathBuf};

use strahl_io::{LoadError, MAX_FILE_BYTES, load_scene, load_toml};

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/bad");

/// The variant's name.
fn kind(e: &LoadError) -> &'static str {
    match e {
        LoadError::Io { .. } => "Io",
        LoadError::Syntax { .. } => "Syntax",
        LoadError::Invalid { .. } => "Invalid",
        LoadError::Scene { .. } => "Scene",
        LoadError::Unsupported { .. } => "Unsupported",
        LoadError::Limits { .. } => "Limits",
        _ => "other",
    }
}

/// (file, expected variant, substrings of the message besides the file's own name).
const CASES: &[(&str, &str, &[&str])] = &[
    // TOML syntax
    ("truncated.toml", "Syntax", &["line 22"]),
    ("syntax_error.toml", "Syntax", &["line 6"]),
    ("not_utf8.toml", "Syntax", &["UTF-8", "offset 40"]),
    // wrong types and shapes
    (
        "string_for_number.toml",
        "Invalid",
        &["[camera] vertical_fov_degrees", "string"],
    ),
    (
        "number_for_array.toml",
        "Invalid",
        &["[camera] position", "array of 3"],
    ),
    (
        "array_too_short.toml",
        "Invalid",
        &["[camera] position", "found 2"],
    ),
    (
        "float_resolution.toml",
        "Invalid",
        &["[camera] resolution", "integer", "float"],
    ),
    (
        "mesh_wrong_type.toml",
        "Invalid",
        &["[object \"floor\"] mesh", "string"],
    ),
    (
        "object_not_array.toml",
        "Invalid",
        &["[top level] object", "array of tables"],
    ),
    // unknown keys, in every kind of table
    (
        "unknown_key_camera.toml",
        "Invalid",
        &["[camera] fov", "unknown key"],
    ),
    (
        "unknown_key_material.toml",
        "Invalid",
        &["[material.white] albedo", "unknown key"],
    ),
    (
        "unknown_key_object.toml",
        "Invalid",
        &["[object \"floor\"] rotate", "unknown key"],
    ),
    (
        "unknown_key_sphere.toml",
        "Invalid",
        &["[object \"ball\".sphere] segments", "unknown"],
    ),
    (
        "unknown_key_light.toml",
        "Invalid",
        &["[light #1] color", "unknown key"],
    ),
    (
        "unknown_key_render.toml",
        "Invalid",
        &["[render] exposure", "unknown key"],
    ),
    (
        "unknown_table.toml",
        "Invalid",
        &["[top level] integrator", "unknown key"],
    ),
    // missing keys
    (
        "missing_camera.toml",
        "Invalid",
        &["[top level] camera", "missing"],
    ),
    (
        "missing_camera_key.toml",
        "Invalid",
        &["[camera] up", "missing"],
    ),
    (
        "neither_mesh_nor_sphere.toml",
        "Invalid",
        &["[object \"ball\"] mesh", "missing"],
    ),
    (
        "aperture_without_focus.toml",
        "Invalid",
        &["[camera] focus_distance", "aperture_radius"],
    ),
    // numbers
    (
        "nan.toml",
        "Invalid",
        &["[material.white] diffuse", "diffuse[0]", "not a finite"],
    ),
    (
        "inf.toml",
        "Invalid",
        &["[camera] position", "position[1]", "not a finite"],
    ),
    (
        "radius_beyond_f32.toml",
        "Invalid",
        &["[object \"ball\".sphere] radius", "f32"],
    ),
    (
        "diffuse_one.toml",
        "Invalid",
        &["[material.white] diffuse", "green", "[0, 1)"],
    ),
    (
        "diffuse_above_one.toml",
        "Invalid",
        &["[material.white] diffuse", "1.2"],
    ),
    (
        "specular_above_one.toml",
        "Invalid",
        &["[material.white] specular", "1.5", "[0, 1]"],
    ),
    (
        "negative_emission.toml",
        "Invalid",
        &["[material.lamp] emission", "-1"],
    ),
    (
        "light_negative.toml",
        "Invalid",
        &["[light #1] intensity", "-10"],
    ),
    (
        "negative_radius.toml",
        "Invalid",
        &["[object \"ball\".sphere] radius", "not positive"],
    ),
    (
        "fov_zero.toml",
        "Invalid",
        &["[camera] vertical_fov_degrees", "(0, 180)"],
    ),
    (
        "fov_180.toml",
        "Invalid",
        &["[camera] vertical_fov_degrees", "(0, 180)"],
    ),
    (
        "resolution_zero.toml",
        "Invalid",
        &["[camera] resolution", "width"],
    ),
    (
        "resolution_absurd.toml",
        "Limits",
        &["[camera] resolution", "100000", "65536"],
    ),
    (
        "shutter_reversed.toml",
        "Invalid",
        &["[camera] shutter", "after it closes"],
    ),
    (
        "up_along_view.toml",
        "Invalid",
        &["[camera] up", "parallel"],
    ),
    // objects
    (
        "mesh_and_sphere.toml",
        "Invalid",
        &["[object \"ball\"] sphere", "not both"],
    ),
    (
        "undefined_material.toml",
        "Invalid",
        &["[object \"ball\"] material", "\"chrome\""],
    ),
    (
        "duplicate_names.toml",
        "Invalid",
        &["[object \"floor\"] name", "object #1"],
    ),
    (
        "sphere_nonuniform_scale.toml",
        "Invalid",
        &["[object \"ball\"] scale", "uniform"],
    ),
    (
        "light_spot.toml",
        "Invalid",
        &["[light #1] type", "\"spot\""],
    ),
    ("no_objects.toml", "Scene", &["no objects"]),
    // mesh files named by a scene
    (
        "missing_mesh.toml",
        "Io",
        &["nowhere.obj", "[object \"floor\"]"],
    ),
    (
        "mesh_is_directory.toml",
        "Io",
        &["directory", "[object \"floor\"]"],
    ),
    (
        "mesh_dev_zero.toml",
        "Io",
        &["/dev/zero", "not a regular file", "[object \"floor\"]"],
    ),
    (
        "mesh_bad_number.toml",
        "Syntax",
        &["bad_number.obj", "line 2", "[object \"floor\"]"],
    ),
    (
        "mesh_index_out_of_range.toml",
        "Invalid",
        &[
            "index_out_of_range.obj",
            "[line 4] f",
            "vertex 9",
            "[object \"floor\"]",
        ],
    ),
    ("mesh_degenerate_only.toml", "Scene", &["non-degenerate"]),
    (
        "mesh_without_faces.toml",
        "Invalid",
        &["[object \"floor\"] mesh", "empty.obj has no faces"],
    ),
    // OBJ and MTL files
    ("bad_number.obj", "Syntax", &["line 2", "three numbers"]),
    (
        "index_out_of_range.obj",
        "Invalid",
        &["[line 4] f", "vertex 9", "3 vertex(s)"],
    ),
    ("index_zero.obj", "Invalid", &["[line 4] f", "vertex 0"]),
    ("nan_vertex.obj", "Invalid", &["[line 2] v", "not finite"]),
    (
        "face_two_vertices.obj",
        "Syntax",
        &["line 4", "three vertices"],
    ),
    ("empty.obj", "Scene", &["no objects"]),
    ("missing_mtl.obj", "Io", &["nothere.mtl", "missing_mtl.obj"]),
    (
        "kd_too_high.obj",
        "Invalid",
        &["kd_too_high.mtl", "[newmtl hot] Kd", "1.5"],
    ),
    (
        "short_color.obj",
        "Syntax",
        &["short_color.mtl", "line 2", "three numbers"],
    ),
    (
        "bad_illum.obj",
        "Invalid",
        &["bad_illum.mtl", "[newmtl odd] illum", "12"],
    ),
    (
        "negative_ke.obj",
        "Invalid",
        &["negative_ke.mtl", "[newmtl neg] Ke", "-2"],
    ),
    (
        "mtl_bad_number.obj",
        "Syntax",
        &["mtl_bad_number.mtl", "line 3", "`Ns`"],
    ),
    (
        "usemtl_undefined.obj",
        "Invalid",
        &["[line 5] usemtl", "\"chrome\""],
    ),
];

/// Loads `path`, turning a panic into a test failure that names the file.
fn load(path: &Path) -> Result<strahl_scene::Scene, LoadError> {
    std::panic::catch_unwind(|| load_scene(path))
        .unwrap_or_else(|_| panic!("{} made the loader panic", path.display()))
}

#[test]
fn the_base_scene_is_valid() {
    let scene = load(&Path::new(DIR).join("base.toml")).unwrap();
    assert_eq!(scene.primitive_count(), 3);
}

#[test]
fn every_malformed_file_gives_its_documented_error() {
    assert!(CASES.len() >= 25);
    let mut failures = Vec::new();
    for (file, expected, parts) in CASES {
        let path = PathBuf::from(DIR).join(file);
        assert!(path.exists(), "fixture {file} is missing");
        match load(&path) {
            Ok(_) => failures.push(format!("{file}: loaded, expected {expected}")),
            Err(e) => {
                let message = e.to_string();
                if kind(&e) != *expected {
                    failures.push(format!(
                        "{file}: {} ({message}), expected {expected}",
                        kind(&e)
                    ));
                }
                for part in parts.iter().chain([file]) {
                    if !message.contains(part) {
                        failures.push(format!("{file}: {message:?} lacks {part:?}"));
                    }
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn every_file_in_the_folder_is_a_case() {
    let names: Vec<String> = std::fs::read_dir(DIR)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".toml"))
        .collect();
    for n in names {
        assert!(
            n == "base.toml" || CASES.iter().any(|(f, _, _)| *f == n),
            "{n} is not in the table"
        );
    }
}

/// A mesh file larger than [`MAX_FILE_BYTES`] (sparse: it takes no disk space) is rejected
/// from its size, without being read.
#[test]
fn a_huge_mesh_file_is_a_limits_error() {
    let dir = std::env::temp_dir().join(format!("strahl-io-huge-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let huge = dir.join("huge.obj");
    let file = std::fs::File::create(&huge).unwrap();
    file.set_len(MAX_FILE_BYTES + 1).unwrap();
    let base = std::fs::read_to_string(Path::new(DIR).join("base.toml")).unwrap();
    let scene = dir.join("huge.toml");
    std::fs::write(&scene, base.replace("quad.obj", "huge.obj")).unwrap();
    let e = load_toml(&scene).unwrap_err();
    let _ = std::fs::remove_dir_all(&dir);
    assert!(
        matches!(e, LoadError::Limits { value, .. } if value == MAX_FILE_BYTES + 1),
        "{e}"
    );
    assert!(e.to_string().contains("huge.obj"), "{e}");
    assert!(e.to_string().contains("[object \"floor\"]"), "{e}");
}

/// A mesh path far longer than any file system allows is an `Io` error, not a panic.
#[test]
fn an_absurd_mesh_path_is_an_io_error() {
    let base = std::fs::read_to_string(Path::new(DIR).join("base.toml")).unwrap();
    let long = "x/".repeat(5000) + "mesh.obj";
    let text = base.replace("quad.obj", &long);
    let e = strahl_io::parse_toml(&text, Path::new(DIR).join("long.toml")).unwrap_err();
    assert!(matches!(e, LoadError::Io { .. }), "{e}");
}

/// Mutilated versions of a valid scene — every prefix of it (truncation at every byte) —
/// give errors or scenes, never a panic.
#[test]
fn no_prefix_of_a_scene_panics() {
    let base = std::fs::read_to_string(Path::new(DIR).join("base.toml")).unwrap();
    let path = Path::new(DIR).join("base.toml");
    for end in 0..base.len() {
        let text = &base[..end];
        let r = std::panic::catch_unwind(|| strahl_io::parse_toml(text, &path));
        assert!(r.is_ok(), "the prefix of {end} bytes made the loader panic");
    }
}
