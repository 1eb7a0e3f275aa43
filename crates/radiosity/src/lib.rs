//! Radiosity for strahl: patches, form factors, Jacobi, Gauss-Seidel and progressive refinement.
//!
//! This crate is a placeholder in the workspace's dependency graph: it compiles and holds no API
//! yet. The issue "Radiosity" fills it; see `ARCHITECTURE.md` for where it sits.
