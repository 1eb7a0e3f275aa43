//! Whitted and distributed ray tracing for strahl.
//!
//! This crate is a placeholder in the workspace's dependency graph: it compiles and holds no API
//! yet. The issue "Whitted ray tracer" and "Distributed ray tracing" fills it; see `ARCHITECTURE.md` for where it sits.
