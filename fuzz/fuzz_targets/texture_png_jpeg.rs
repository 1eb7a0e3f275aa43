//! `strahl_io::texture::decode_texture` (PNG and JPEG by content) on any bytes; the colour is
//! decoded as sRGB for inputs of odd length, as linear for even ones.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let srgb = data.len() % 2 == 1;
    let _ = strahl_io::texture::decode_texture(data, "fuzz", srgb);
});
