//! The composable rasterization pipeline of strahl: clipping, z-buffer, Gouraud and Phong shading.
//!
//! This crate is a placeholder in the workspace's dependency graph: it compiles and holds no API
//! yet. The issue "Composable rasterization pipeline" fills it; see `ARCHITECTURE.md` for where it sits.
