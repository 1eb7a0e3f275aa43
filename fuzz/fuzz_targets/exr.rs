//! `strahl_io::image::read_exr` on `fuzz.exr` in a per-process working folder.
#![no_main]

use std::path::PathBuf;
use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;

static FILE: OnceLock<PathBuf> = OnceLock::new();

fuzz_target!(|data: &[u8]| {
    let file = FILE.get_or_init(|| strahl_io_fuzz::workdir("exr").join("fuzz.exr"));
    strahl_io_fuzz::write(file, data);
    let _ = strahl_io::image::read_exr(file);
});
