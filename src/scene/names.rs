//! Names of scene objects. They are keys of summary.json and figures, and a detector's name
//! is the stem of its files in the output directory (`<name>.csv`, `<name>.png`), so every
//! name must be a plain identifier (no path separators, dots, NUL or empty names: a name
//! can never leave the output directory or hide a file), and no detector may take the stem
//! of a file the run writes itself. A leaf module, like `field`.

use super::field::{fail, FieldError};

/// Longest name accepted (bytes): names become file names and column headers.
pub const MAX_NAME_LEN: usize = 64;

/// Stems of the files fluoray writes into an output directory by itself: `run` and `report`
/// (summary.json, spectra.csv), `sweep` (sweep.csv/.json, fig7.png, fig8.png/.svg),
/// `optimise` (optimum.json) and `study` (study.json, fom.md, speed_accuracy.png/.svg).
/// The run's tally, `<scene name>.tally`, is reserved separately (its stem is the scene's).
pub const RESERVED_OUTPUT_STEMS: &[&str] = &[
    "summary",
    "spectra",
    "sweep",
    "fig7",
    "fig8",
    "optimum",
    "study",
    "fom",
    "speed_accuracy",
];

/// Whether `name` is a plain identifier: `[A-Za-z_][A-Za-z0-9_-]*`, at most
/// `MAX_NAME_LEN` bytes.
pub fn is_plain(name: &str) -> bool {
    let mut chars = name.chars();
    let Some(first) = chars.next() else {
        return false;
    };
    name.len() <= MAX_NAME_LEN
        && (first.is_ascii_alphabetic() || first == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

/// Refuse a `[section.name]` whose name is not a plain identifier.
pub fn check_name(section: &str, name: &str) -> Result<(), FieldError> {
    if is_plain(name) {
        return Ok(());
    }
    fail(
        format!("{section}.{name:?}"),
        format!(
            "a name must be a plain identifier ([A-Za-z_][A-Za-z0-9_-]*, at most \
             {MAX_NAME_LEN} characters): names become output file names"
        ),
    )
}

/// Refuse a detector name that is not plain or that is the stem of one of the run's own
/// output files (`scene_name` is the tally's stem).
pub fn check_detector_name(name: &str, scene_name: &str) -> Result<(), FieldError> {
    check_name("detector", name)?;
    if RESERVED_OUTPUT_STEMS.contains(&name) || name == scene_name {
        return fail(
            format!("detector.{name}"),
            format!(
                "the name is taken by an output file of the run ({}, and the tally \
                 {scene_name}.tally): its files would overwrite them; rename the detector",
                RESERVED_OUTPUT_STEMS.join(", ")
            ),
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_plain_identifiers_pass() {
        for ok in ["top_map", "a", "_x", "die-2", "A9"] {
            assert!(is_plain(ok), "{ok}");
        }
        let long = "a".repeat(MAX_NAME_LEN + 1);
        for bad in [
            "",
            "../data/blue_die_455nm",
            "/tmp/x",
            "a/b",
            "a\0b",
            ".hidden",
            "a.b",
            "9lives",
            "-x",
            "caf\u{e9}",
            "a b",
            long.as_str(),
        ] {
            assert!(!is_plain(bad), "{bad:?}");
        }
        assert!(is_plain(&"a".repeat(MAX_NAME_LEN)));
    }

    #[test]
    fn refusals_name_the_field() {
        let e = check_name("detector", "../x").unwrap_err();
        assert_eq!(e.field, "detector.\"../x\"");
        let e = check_detector_name("spectra", "led").unwrap_err();
        assert_eq!(e.field, "detector.spectra");
        assert!(check_detector_name("led", "led").is_err());
        assert!(check_detector_name("top_map", "led").is_ok());
    }
}
