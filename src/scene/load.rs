//! A scene from its file: load the config (with `KEY=VALUE` overrides by dotted path) and
//! build it. Errors name the file, the field and the reason.

use super::{build_scene, Scene};
use crate::config::load_config;
use crate::error::Error;
use std::path::Path;

/// Load `path` with `overrides` (e.g. `cap.phosphor.volume_fraction=0.12`) and build it.
pub fn load(path: &Path, overrides: &[String]) -> Result<Scene, Error> {
    build_scene(&load_config(path, overrides)?)
}
