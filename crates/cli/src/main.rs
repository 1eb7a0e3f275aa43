//! The `strahl` command-line renderer.
//!
//! Rendering from the command line arrives with the Whitted tracer; until then this binary only
//! says so. `cargo run --release --example preview` renders the built-in Cornell box.

use std::process::ExitCode;

fn main() -> ExitCode {
    eprintln!(
        "strahl {}: the command-line renderer is not built yet; \
         run `cargo run --release --example preview` for a preview of the Cornell box",
        env!("CARGO_PKG_VERSION")
    );
    ExitCode::from(2)
}
