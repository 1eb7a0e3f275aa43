//! `strahl_io::load_gltf_with_report` on a `.gltf` (JSON) file, `fuzz.gltf` in a working
//! folder that holds the external buffers and images the seeds name (`the data.bin`,
//! `base.png`, …). An input that starts with the GLB magic takes the GLB path, as a real file
//! would; the `glb` target covers that path.
#![no_main]

use std::path::PathBuf;
use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;

static FILE: OnceLock<PathBuf> = OnceLock::new();

fuzz_target!(|data: &[u8]| {
    let file = FILE.get_or_init(|| strahl_io_fuzz::workdir("gltf").join("fuzz.gltf"));
    strahl_io_fuzz::write(file, data);
    let _ = strahl_io::load_gltf_with_report(file);
});
