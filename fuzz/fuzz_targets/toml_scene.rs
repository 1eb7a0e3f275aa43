//! `strahl_io::parse_toml` (what `load_toml` does after reading the file) on any UTF-8 text,
//! as the file `fuzz.toml` of a working folder that holds the repository's test meshes and a
//! few textures (so `mesh` and `*_texture` keys can name real files).
#![no_main]

use std::path::PathBuf;
use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;

static FILE: OnceLock<PathBuf> = OnceLock::new();

fuzz_target!(|data: &[u8]| {
    let file = FILE.get_or_init(|| strahl_io_fuzz::workdir("toml_scene").join("fuzz.toml"));
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = strahl_io::parse_toml(text, file);
    }
});
