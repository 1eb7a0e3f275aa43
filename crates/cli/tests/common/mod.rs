//! Helpers of the command-line tests: run `strahl` in a scratch folder and read its output.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

/// A fresh folder for one test.
pub(crate) fn dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("cli")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `strahl` with `args` in folder `cwd`.
pub(crate) fn strahl(cwd: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_strahl"))
        .current_dir(cwd)
        .args(args)
        .output()
        .unwrap()
}

pub(crate) fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Runs `strahl` and expects success.
pub(crate) fn ok(cwd: &Path, args: &[&str]) -> Output {
    let o = strahl(cwd, args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    o
}

pub(crate) fn json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// One line on stderr, `strahl: …`, exit status 1.
pub(crate) fn one_line_error(o: &Output) -> String {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.starts_with("strahl: "), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(!err.contains("panicked"), "{err}");
    err
}

/// The CLI's EXR of the box at 16 × 16 with `extra` arguments, read back.
pub(crate) fn exr_bytes(d: &Path, name: &str, extra: &[&str]) -> Vec<u8> {
    let args = ["render", "--width", "16", "--height", "16", "--out", name];
    ok(d, &[&args[..], extra].concat());
    std::fs::read(d.join(name)).unwrap()
}
