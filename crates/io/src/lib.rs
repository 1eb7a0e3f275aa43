//! Scene files (TOML, OBJ/MTL, glTF) and image files (EXR, PNG) for strahl.
//!
//! This crate is a placeholder in the workspace's dependency graph: it compiles and holds no API
//! yet. The issue "Scene model, scene files, film" fills it; see `ARCHITECTURE.md` for where it sits.
