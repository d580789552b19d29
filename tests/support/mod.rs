//! Helpers shared by the integration tests.

pub mod scene_log;
