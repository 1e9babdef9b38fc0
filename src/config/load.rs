//! Reading a scene file: TOML syntax and unknown fields are reported with line and column
//! from the text; `--set` overrides are applied to the parsed tree and re-checked, and a
//! refusal names the override (or shorthand flag) that caused it. Config files are read
//! with a size bound (`crate::io::read_config_text`).

use super::overrides::{apply_override, describe, raw_value};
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
    let text = crate::io::read_config_text(path).map_err(Error::input)?;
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
    let base: toml::Table = toml::from_str(text).map_err(|e| {
        let e = e.to_string();
        // the one TOML limit users meet: integers are i64 (seeds are u64, see config::seed)
        let hint = if e.contains("too large to fit") {
            "TOML integers stop at 9223372036854775807 (a larger seed is written as a string of digits, seed = \"18446744073709551615\")\n"
        } else {
            ""
        };
        Error::input(format!("{file}: invalid TOML: {e}{hint}"))
    })?;
    // Deserialise once from text, so that unknown fields and wrong types get line/column.
    let _checked: Config =
        toml::from_str(text).map_err(|e| Error::input(format!("{file}: {e}")))?;
    let mut tree = base.clone();
    for ov in overrides {
        apply_override(&mut tree, ov)
            .map_err(|e| Error::input(format!("{file}: {}: {e}", describe(ov))))?;
    }
    let resolved_toml =
        toml::to_string(&tree).map_err(|e| Error::runtime(format!("{file}: {e}")))?;
    let config = Config::deserialize(toml::Value::Table(tree))
        .map_err(|e| override_refusal(&file, &base, overrides, &e.to_string()))?;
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

/// The refusal of overrides that make the file's valid config invalid: names the first
/// override after which the config no longer reads (only computed on failure).
fn override_refusal(file: &str, base: &toml::Table, overrides: &[String], error: &str) -> Error {
    let mut tree = base.clone();
    for ov in overrides {
        if apply_override(&mut tree, ov).is_err() {
            break;
        }
        if let Err(e) = Config::deserialize(toml::Value::Table(tree.clone())) {
            return Error::input(format!(
                "{file}: {}: {}{}",
                describe(ov),
                e.to_string().trim_end(),
                integer_hint(raw_value(ov))
            ));
        }
    }
    Error::input(format!("{file}: after the overrides: {error}"))
}

/// Why a whole number became a string: TOML integers are i64.
fn integer_hint(raw: &str) -> &'static str {
    let digits = raw.strip_prefix(['+', '-']).unwrap_or(raw);
    let whole = !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit());
    if whole && raw.parse::<i64>().is_err() {
        " (a whole number beyond 9223372036854775807 does not fit TOML's integers)"
    } else {
        ""
    }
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

    #[test]
    fn a_seed_beyond_i64_loads_from_a_flag_a_set_and_the_file() {
        use crate::config::overrides::flag_override;
        let f = write(MINIMAL);
        for ov in [
            flag_override("--seed", u64::MAX),
            "run.seed=18446744073709551615".to_string(),
        ] {
            let c = load_config(f.path(), std::slice::from_ref(&ov)).unwrap();
            assert_eq!(c.config.run.seed, u64::MAX, "{ov}");
            // the resolved config (stored in tally files) reads back to the same seed
            let again = load_config_text(&c.resolved_toml, f.path(), Path::new("."), "x", &[]);
            assert_eq!(again.unwrap().config.run.seed, u64::MAX);
        }
        let g = write(&format!(
            "[run]\nseed = \"18446744073709551615\"\n{MINIMAL}"
        ));
        assert_eq!(
            load_config(g.path(), &[]).unwrap().config.run.seed,
            u64::MAX
        );
        let bare = write(&format!("[run]\nseed = 18446744073709551615\n{MINIMAL}"));
        let e = load_config(bare.path(), &[]).unwrap_err().to_string();
        assert!(
            e.contains("line 2") && e.contains("as a string of digits"),
            "{e}"
        );
    }

    #[test]
    fn a_refused_flag_value_names_the_flag_not_set() {
        use crate::config::overrides::flag_override;
        let f = write(MINIMAL);
        let e = load_config(f.path(), &[flag_override("--photons", u64::MAX)])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("--photons 18446744073709551615")
                && e.contains("run.photons")
                && e.contains("TOML's integers")
                && !e.contains("--set"),
            "{e}"
        );
        let e = load_config(
            f.path(),
            &[
                "beam.power_w=2".into(),
                flag_override("--estimator", "fast"),
            ],
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("--estimator fast") && !e.contains("--set"),
            "{e}"
        );
    }

    #[test]
    fn an_unbounded_config_is_refused_by_kind_and_size() {
        if Path::new("/dev/zero").exists() {
            let e = load_config(Path::new("/dev/zero"), &[]).unwrap_err();
            assert_eq!(e.exit_code(), 2);
            assert!(e.to_string().contains("/dev/zero"), "{e}");
        }
        let big = tempfile::NamedTempFile::new().unwrap();
        big.as_file()
            .set_len(crate::io::CONFIG_LIMIT_BYTES + 1)
            .unwrap();
        let e = load_config(big.path(), &[]).unwrap_err().to_string();
        assert!(e.contains("limit of 16 MiB"), "{e}");
    }
}
