//! `strahl_io::load_gltf_with_report` on a `.glb` (binary) file, `fuzz.glb` in a working
//! folder that holds the external buffers and images the seeds name. The input's first four
//! bytes are replaced by the magic `glTF`, so that every input takes the GLB path (the seeds
//! are real GLB files).
#![no_main]

use std::path::PathBuf;
use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;

static FILE: OnceLock<PathBuf> = OnceLock::new();

fuzz_target!(|data: &[u8]| {
    if data.len() < 4 {
        return;
    }
    let file = FILE.get_or_init(|| strahl_io_fuzz::workdir("glb").join("fuzz.glb"));
    let mut bytes = data.to_vec();
    bytes[..4].copy_from_slice(b"glTF");
    strahl_io_fuzz::write(file, &bytes);
    let _ = strahl_io::load_gltf_with_report(file);
});
