//! Scenes from TOML text for unit tests of the stages (systems need a built scene). Data
//! paths in the text resolve against the repository's `configs/`.

use super::Scene;

/// Build a scene from `text`, or panic with the input error.
pub fn scene_from_toml(text: &str) -> Scene {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("test_scene.toml");
    let configs = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("configs");
    let text = text.replace("@CONFIGS@", &configs.display().to_string());
    std::fs::write(&path, text).expect("write scene");
    super::load(&path, &[]).unwrap_or_else(|e| panic!("test scene: {e}"))
}
