//! `--set dotted.path=value`: override any scalar of the parsed TOML tree. A path may start
//! with an object's name instead of its section (`cap.phosphor.volume_fraction` is
//! `body.cap.phosphor.volume_fraction`) when that name is unique across sections, or when
//! only one of the objects of that name has the field (`die.reflectance` is
//! `surface.die.reflectance`: `source.die` has no reflectance).
//!
//! The shorthand flags `--photons`, `--seed` and `--estimator` travel as `--seed=VALUE`
//! (see [`flag_override`]) so that a refusal names the flag the user typed.

use super::fields::field_names;
use super::types::{BodyConfig, DetectorConfig, SourceConfig, SurfaceConfig};

const SECTIONS: [&str; 4] = ["source", "body", "surface", "detector"];

/// How a shorthand flag's value is read.
#[derive(Clone, Copy)]
enum FlagValue {
    /// A TOML value (numbers; a whole number beyond i64 stays a string of digits).
    Toml,
    /// Always a string (a name such as `monochromatic`).
    Text,
}

/// The shorthand flags and the config scalar each one sets.
const FLAGS: [(&str, &str, FlagValue); 3] = [
    ("--photons", "run.photons", FlagValue::Toml),
    ("--seed", "run.seed", FlagValue::Toml),
    ("--estimator", "run.estimator", FlagValue::Text),
];

/// The override for a shorthand `flag` (`--photons`, `--seed` or `--estimator`) given
/// `value`: applied like `--set run.seed=VALUE`, but refusals name the flag.
pub fn flag_override(flag: &str, value: impl std::fmt::Display) -> String {
    debug_assert!(FLAGS.iter().any(|(f, _, _)| *f == flag), "{flag}");
    format!("{flag}={value}")
}

/// The flag entry an override came from, if it came from a shorthand flag.
fn flag_of(assignment: &str) -> Option<(&'static str, &'static str, FlagValue, &str)> {
    let (flag, raw) = assignment.split_once('=')?;
    FLAGS
        .iter()
        .find(|(f, _, _)| *f == flag)
        .map(|&(f, key, kind)| (f, key, kind, raw))
}

/// An override as the user wrote it: `--seed 5` or `--set KEY=VALUE`.
pub fn describe(assignment: &str) -> String {
    match flag_of(assignment) {
        Some((flag, _, _, raw)) => format!("{flag} {raw}"),
        None => format!("--set {assignment}"),
    }
}

/// The value an override assigns, as written.
pub fn raw_value(assignment: &str) -> &str {
    assignment.split_once('=').map_or("", |(_, v)| v.trim())
}

/// Apply one `path=value` (or a [`flag_override`]) to `tree`. The value is read as a TOML
/// value (number, bool, string, array), falling back to a bare string.
pub fn apply_override(tree: &mut toml::Table, assignment: &str) -> Result<(), String> {
    let (path, value) = match flag_of(assignment) {
        Some((_, key, FlagValue::Toml, raw)) => (key, parse_value(raw.trim())),
        Some((_, key, FlagValue::Text, raw)) => (key, toml::Value::String(raw.trim().into())),
        None => {
            let (path, raw) = assignment
                .split_once('=')
                .ok_or_else(|| "expected KEY=VALUE".to_string())?;
            (path, parse_value(raw.trim()))
        }
    };
    let mut keys: Vec<String> = path.trim().split('.').map(str::to_string).collect();
    if keys.iter().any(String::is_empty) {
        return Err(format!("'{path}' is not a dotted path"));
    }
    if !tree.contains_key(&keys[0]) {
        if let Some(section) = owning_section(tree, &keys)? {
            keys.insert(0, section.to_string());
        }
    }
    let (last, parents) = keys.split_last().unwrap();
    let mut table = tree;
    for (depth, k) in parents.iter().enumerate() {
        let entry = table
            .entry(k.clone())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        table = entry
            .as_table_mut()
            .ok_or_else(|| format!("'{}' is a value, not a table", keys[..=depth].join(".")))?;
    }
    if let Some(old) = table.get(last) {
        if old.is_table() {
            return Err(format!(
                "'{}' is a table; set one of its fields",
                keys.join(".")
            ));
        }
    }
    table.insert(last.clone(), value);
    Ok(())
}

/// The fields an object of `section` may have.
fn section_fields(section: &str) -> &'static [&'static str] {
    match section {
        "source" => field_names::<SourceConfig>(),
        "body" => field_names::<BodyConfig>(),
        "surface" => field_names::<SurfaceConfig>(),
        "detector" => field_names::<DetectorConfig>(),
        _ => &[],
    }
}

/// The section a short path `name.field...` means: the one section with an object `name`,
/// or, where several have one, the one whose objects have `field`. None: no object has that
/// name (the path is taken as written).
fn owning_section(tree: &toml::Table, keys: &[String]) -> Result<Option<&'static str>, String> {
    let owners: Vec<&'static str> = SECTIONS
        .iter()
        .copied()
        .filter(|s| {
            tree.get(*s)
                .and_then(|v| v.as_table())
                .is_some_and(|t| t.contains_key(&keys[0]))
        })
        .collect();
    if owners.len() < 2 {
        return Ok(owners.first().copied());
    }
    let with_field: Vec<&'static str> = match keys.get(1) {
        Some(field) => owners
            .iter()
            .copied()
            .filter(|s| section_fields(s).contains(&field.as_str()))
            .collect(),
        None => Vec::new(),
    };
    if let [one] = with_field.as_slice() {
        return Ok(Some(one));
    }
    let rest = keys.join(".");
    let candidates: Vec<String> = owners.iter().map(|s| format!("{s}.{rest}")).collect();
    let why = match (keys.get(1), with_field.is_empty()) {
        (None, _) => "an object itself cannot be set".to_string(),
        (Some(f), true) => format!("none of them has a field '{f}'"),
        (Some(f), false) => format!("each of them has a field '{f}'"),
    };
    Err(format!(
        "'{rest}' is ambiguous: it could be {} ('{}' names objects in several sections, and {why}); write the full path",
        candidates.join(" or "),
        keys[0]
    ))
}

fn parse_value(raw: &str) -> toml::Value {
    let doc = format!("v = {raw}");
    match doc.parse::<toml::Table>() {
        Ok(mut t) => t.remove("v").unwrap_or(toml::Value::String(raw.into())),
        Err(_) => toml::Value::String(raw.into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resolves_names_and_parses_values() {
        let mut t: toml::Table = "[body.cap.phosphor]\nvolume_fraction = 0.1\n"
            .parse()
            .unwrap();
        apply_override(&mut t, "cap.phosphor.volume_fraction=0.12").unwrap();
        assert_eq!(
            t["body"]["cap"]["phosphor"]["volume_fraction"].as_float(),
            Some(0.12)
        );
        apply_override(&mut t, "run.estimator=monochromatic").unwrap();
        assert_eq!(t["run"]["estimator"].as_str(), Some("monochromatic"));
        assert!(apply_override(&mut t, "body.cap=1").is_err());
        assert!(apply_override(&mut t, "novalue").is_err());
    }

    const SAME_NAME: &str = "[source.die]\nkind = \"rectangle\"\n\
        [surface.die]\nshape = \"rectangle\"\n";

    #[test]
    fn a_name_in_two_sections_resolves_by_its_field() {
        let mut t: toml::Table = SAME_NAME.parse().unwrap();
        apply_override(&mut t, "die.reflectance=0.9").unwrap();
        assert_eq!(t["surface"]["die"]["reflectance"].as_float(), Some(0.9));
        apply_override(&mut t, "die.luminous_flux_lm=2").unwrap();
        assert_eq!(t["source"]["die"]["luminous_flux_lm"].as_integer(), Some(2));
        assert!(t["source"]["die"].get("reflectance").is_none());
    }

    #[test]
    fn a_name_still_ambiguous_is_refused_with_both_paths() {
        let mut t: toml::Table = SAME_NAME.parse().unwrap();
        for (set, why) in [
            ("die.position_mm=[0, 0, 1]", "each of them"),
            ("die.reflectanse=0.9", "none of them"),
            ("die=1", "itself cannot be set"),
        ] {
            let e = apply_override(&mut t, set).unwrap_err();
            let path = set.split('=').next().unwrap();
            assert!(
                e.contains(&format!("source.{path}"))
                    && e.contains(&format!("surface.{path}"))
                    && e.contains(why),
                "{set}: {e}"
            );
        }
        assert_eq!(
            t,
            SAME_NAME.parse::<toml::Table>().unwrap(),
            "nothing applied"
        );
    }

    #[test]
    fn shorthand_flags_set_their_key_and_name_the_flag() {
        let mut t = toml::Table::new();
        apply_override(&mut t, &flag_override("--seed", u64::MAX)).unwrap();
        // beyond i64, TOML's integers: carried as a string of digits (see config::seed)
        assert_eq!(t["run"]["seed"].as_str(), Some("18446744073709551615"));
        apply_override(&mut t, &flag_override("--estimator", "true")).unwrap();
        assert_eq!(t["run"]["estimator"].as_str(), Some("true"));
        apply_override(&mut t, &flag_override("--photons", 5)).unwrap();
        assert_eq!(t["run"]["photons"].as_integer(), Some(5));
        assert_eq!(describe(&flag_override("--seed", 3)), "--seed 3");
        assert_eq!(describe("run.seed=3"), "--set run.seed=3");
    }
}
