//! Reading a scene file: TOML syntax and unknown fields are reported with line and column
//! from the text; `--set` overrides are applied to the parsed tree and re-checked.

use super::overrides::apply_override;
use super::types::Config;
use crate::error::Error;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// A parsed config and where it came from (relative data paths resolve against `dir`).
#[derive(Clone, Debug)]
pub struct LoadedConfig {
    pub config: Config,
    pub path: PathBuf,
    pub dir: PathBuf,
    /// The file stem, used as the scene's name and the default output directory.
    pub name: String,
    /// The config with overrides applied, as TOML (stored in tally files).
    pub resolved_toml: String,
}

/// Load `path` and apply `overrides` (each `dotted.path=value`).
pub fn load_config(path: &Path, overrides: &[String]) -> Result<LoadedConfig, Error> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| Error::input(format!("{file}: cannot read config: {e}")))?;
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "scene".into());
    load_config_text(&text, path, &dir, &name, overrides)
}

/// Parse config `text` as if read from `path`, with data paths relative to `dir`.
pub fn load_config_text(
    text: &str,
    path: &Path,
    dir: &Path,
    name: &str,
    overrides: &[String],
) -> Result<LoadedConfig, Error> {
    let file = path.display().to_string();
    let mut tree: toml::Table =
        toml::from_str(text).map_err(|e| Error::input(format!("{file}: invalid TOML: {e}")))?;
    // Deserialise once from text, so that unknown fields and wrong types get line/column.
    let _checked: Config =
        toml::from_str(text).map_err(|e| Error::input(format!("{file}: {e}")))?;
    for ov in overrides {
        apply_override(&mut tree, ov)
            .map_err(|e| Error::input(format!("{file}: --set {ov}: {e}")))?;
    }
    let resolved_toml =
        toml::to_string(&tree).map_err(|e| Error::runtime(format!("{file}: {e}")))?;
    let config = Config::deserialize(toml::Value::Table(tree))
        .map_err(|e| Error::input(format!("{file}: after --set overrides: {e}")))?;
    // data paths must keep working from any working directory (reports of tally files)
    let dir = std::fs::canonicalize(dir).unwrap_or_else(|_| dir.to_path_buf());
    Ok(LoadedConfig {
        config,
        path: path.to_path_buf(),
        dir,
        name: name.to_string(),
        resolved_toml,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    fn write(text: &str) -> tempfile::NamedTempFile {
        let mut f = tempfile::Builder::new().suffix(".toml").tempfile().unwrap();
        f.write_all(text.as_bytes()).unwrap();
        f
    }

    const MINIMAL: &str = r#"
[source.beam]
kind = "pencil"
direction = [0, 0, 1]
power_w = 1.0
spectrum = { gaussian = { peak_nm = 450, fwhm_nm = 20 } }
"#;

    #[test]
    fn unknown_field_is_named_with_line() {
        let f = write(&format!("{MINIMAL}\n[world]\nrefractive_indx = 1.0\n"));
        let e = load_config(f.path(), &[]).unwrap_err().to_string();
        assert!(e.contains("refractive_indx") && e.contains("line"), "{e}");
    }

    #[test]
    fn syntax_error_has_line_and_column() {
        let f = write("[source.beam\nkind = 1");
        let e = load_config(f.path(), &[]).unwrap_err().to_string();
        assert!(e.contains("line 1") && e.contains("column"), "{e}");
    }

    #[test]
    fn set_overrides_a_scalar_and_rejects_typos() {
        let f = write(MINIMAL);
        let c = load_config(f.path(), &["source.beam.power_w=2.5".into()]).unwrap();
        assert_eq!(c.config.source["beam"].power_w, Some(2.5));
        let c = load_config(f.path(), &["beam.power_w=3".into()]).unwrap();
        assert_eq!(c.config.source["beam"].power_w, Some(3.0));
        let e = load_config(f.path(), &["source.beam.powr_w=2".into()]).unwrap_err();
        assert!(e.to_string().contains("powr_w"), "{e}");
    }
}
