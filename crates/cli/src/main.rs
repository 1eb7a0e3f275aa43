//! The `strahl` command-line renderer.
//!
//! ```text
//! strahl render [SCENE] [--pipeline whitted|distributed|gouraud|phong|radiosity|radiosity-trace|path|photon]
//!               [--width W] [--height H] [--spp N]
//!               [--pattern grid|random|jitter|poisson|sobol] [--adaptive] [--max-depth D]
//!               [--min-weight W] [--fresnel] [--seed S] [--threads T] [--exposure E]
//!               [--out FILE.png|FILE.exr] [--stats FILE.json] [--ray-tree X,Y]
//!               distributed, path and photon: [--light-samples K] [--direct light|brdf|mis]
//!               [--light-selection all|power|tree] [--emitter-sampling area|solid-angle|projected]
//!               [--aperture-radius R] [--focus-distance D] [--shutter OPEN,CLOSE]
//!               path and photon: [--rr-depth D] [--rr-threshold T]
//!               photon only: [--photons M] [--radius R] [--alpha A]
//!               radiosity-trace only: [--no-caustics] [--caustic-photons N]
//!               radiosity only: [--patch-area A | --patches N]
//!               [--form-factors analytic|hemicube|raycast] [--hemicube-resolution R]
//!               [--ff-rays K] [--ff-points P] [--solver jacobi|gauss-seidel|progressive]
//!               [--tolerance T] [--max-iterations N] [--no-reciprocity] [--radiosity-out FILE.ply]
//!               [--part K/N [--split samples|tiles]] (whitted, distributed, radiosity-trace, path,
//!               photon)
//! strahl merge PART… --out FILE.exr|FILE.png [--stats FILE.json] [--allow-missing] [--exposure E]
//! strahl info [SCENE]
//! strahl compare [SCENE] [--reference FILE.exr] [--size N] [--out DIR] [--quick]
//! ```
//!
//! SCENE is a TOML, OBJ or glTF file; without it, the built-in Cornell box. Every error is one
//! line on stderr, `strahl: <message>`, and exit status 1; usage errors (clap's message, on
//! one line) exit with status 2.
//! The distributed-only flags with `--pipeline whitted` are such an error, and so are the ray
//! tracers' flags with the rasterizer's pipelines (`gouraud`, `phong`).

mod args;
mod compare;
mod flags;
mod info;
mod parts;
mod radiosity;
mod render;
mod tracer;
mod values;

use std::path::Path;
use std::process::ExitCode;

use clap::Parser as _;
use strahl::scene::Scene;

use crate::args::{Cli, Command};

/// An error for the user: one line, printed as `strahl: <message>`.
#[derive(Debug)]
struct Failure(String);

impl<E: std::fmt::Display> From<E> for Failure {
    fn from(e: E) -> Self {
        Self(e.to_string())
    }
}

/// `message` on one line: multi-line messages (a TOML parser's excerpt with its caret) keep
/// their first line and their last, joined by " — ".
fn one_line(message: &str) -> String {
    let lines: Vec<&str> = message
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect();
    match lines.as_slice() {
        [] => "unknown error".into(),
        [one] => (*one).to_string(),
        [first, .., last] => format!("{first} — {last}"),
    }
}

/// The scene at `path` (by extension), or the built-in Cornell box; with its name for reports.
fn load_scene(path: Option<&Path>) -> Result<(Scene, String), Failure> {
    match path {
        Some(p) => {
            let gltf = p
                .extension()
                .and_then(|e| e.to_str())
                .is_some_and(|e| e.eq_ignore_ascii_case("gltf") || e.eq_ignore_ascii_case("glb"));
            let scene = if gltf {
                // What the loader decided for the user (a default environment) is said.
                let (scene, report) = strahl::io::load_gltf_with_report(p)?;
                for note in &report.notes {
                    eprintln!("note: {}: {note}", p.display());
                }
                scene
            } else {
                strahl::io::load_scene(p)?
            };
            Ok((scene, p.display().to_string()))
        }
        None => Ok((
            strahl::scene::presets::cornell_box(),
            "the built-in Cornell box".into(),
        )),
    }
}

/// Creates the folder `path` is to be written in.
fn create_parent(path: &Path) -> Result<(), Failure> {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => std::fs::create_dir_all(dir)
            .map_err(|e| Failure(format!("{}: cannot create the folder: {e}", dir.display()))),
        _ => Ok(()),
    }
}

/// Says on stderr that the render is black for lack of light, if it is (the library reports
/// it in the render's statistics).
fn warn_unlit(pipeline: &str, unlit: Option<strahl::scene::Unlit>) {
    if let Some(u) = unlit {
        eprintln!("warning: --pipeline {pipeline}: {u}");
    }
}

/// `unlit` as a JSON value, as `strahl::trace::RenderStats::to_json` writes it.
fn unlit_json(unlit: Option<strahl::scene::Unlit>) -> String {
    unlit.map_or_else(|| "null".to_owned(), |u| format!("\"{}\"", u.name()))
}

/// Writes `text` to `path`, creating its folder.
fn write_text(path: &Path, text: &str) -> Result<(), Failure> {
    create_parent(path)?;
    std::fs::write(path, text).map_err(|e| Failure(format!("{}: {e}", path.display())))
}

/// A clap usage error on one line: its message and tips, without the usage and the pointer to
/// `--help` (`error: a\n\n  tip: b\n\nUsage: …` becomes `a; tip: b`).
fn usage_line(rendered: &str) -> String {
    let parts: Vec<&str> = rendered
        .lines()
        .map(str::trim)
        .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
        .filter(|l| !l.is_empty())
        .collect();
    let line = parts.join("; ");
    match line.strip_prefix("error: ") {
        Some(rest) => rest.to_string(),
        None => one_line(&line),
    }
}

/// Flags users try that strahl names otherwise, with the flag they mean.
const SYNONYMS: &[(&str, &str)] = &[
    ("--samples", "--spp"),
    ("--samples-per-pixel", "--spp"),
    ("--sample-count", "--spp"),
    ("--output", "--out"),
    ("-o", "--out"),
    ("--resolution", "--width W --height H"),
    ("--size", "--width W --height H"),
    ("--depth", "--max-depth"),
    ("--bounces", "--max-depth"),
    ("--renderer", "--pipeline"),
    ("--integrator", "--pipeline"),
    ("--jobs", "--threads"),
];

/// A clap usage error on one line. An unknown flag that is a known synonym gets "did you mean"
/// instead of clap's tip to pass it as a value after `--`, which no strahl command takes.
fn usage_message(e: &clap::Error) -> String {
    use clap::error::{ContextKind, ContextValue, ErrorKind};
    let line = usage_line(&e.render().to_string());
    if e.kind() != ErrorKind::UnknownArgument {
        return line;
    }
    let Some(ContextValue::String(arg)) = e.get(ContextKind::InvalidArg) else {
        return line;
    };
    let flag = arg.split('=').next().unwrap_or(arg);
    let head = line.split("; tip:").next().unwrap_or(&line).to_string();
    match SYNONYMS.iter().find(|(s, _)| *s == flag) {
        Some((_, meant)) => format!("{head}; did you mean {meant}? (see --help)"),
        None if line.contains("-- ") => format!("{head}; see --help for the flags"),
        None => line,
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        // Help and version go to stdout as clap prints them.
        Err(e) if !e.use_stderr() => e.exit(),
        Err(e) => {
            eprintln!("strahl: {}", usage_message(&e));
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        Command::Render(a) => render::run(&a),
        Command::Info(a) => info::run(&a),
        Command::Compare(a) => compare::run(&a),
        Command::Merge(a) => parts::merge(&a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure(message)) => {
            eprintln!("strahl: {}", one_line(&message));
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{one_line, usage_line};

    #[test]
    fn messages_become_one_line() {
        assert_eq!(one_line("a: b\n"), "a: b");
        assert_eq!(
            one_line(
                "f.toml: TOML parse error at line 1\n  |\n1 | x =\n  |    ^\nexpected a value"
            ),
            "f.toml: TOML parse error at line 1 — expected a value"
        );
        assert_eq!(one_line(""), "unknown error");
        assert_eq!(
            usage_line(
                "error: unexpected argument '--x' found\n\n  tip: use '-- --x'\n\nUsage: strahl \
                 render [OPTIONS]\n\nFor more information, try '--help'.\n"
            ),
            "unexpected argument '--x' found; tip: use '-- --x'"
        );
    }
}
