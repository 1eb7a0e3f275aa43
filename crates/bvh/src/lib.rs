//! Acceleration structures for strahl: a BVH on obvhs, an octree and the Light Buffer.
//!
//! This crate is a placeholder in the workspace's dependency graph: it compiles and holds no API
//! yet. The issue "BVH acceleration on obvhs" fills it; see `ARCHITECTURE.md` for where it sits.
