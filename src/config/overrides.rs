//! `--set dotted.path=value`: override any scalar of the parsed TOML tree. A path may start
//! with an object's name instead of its section (`cap.phosphor.volume_fraction` is
//! `body.cap.phosphor.volume_fraction`) when that name is unique across sections.

const SECTIONS: [&str; 4] = ["source", "body", "surface", "detector"];

/// Apply one `path=value` to `tree`. The value is read as a TOML value (number, bool,
/// string, array), falling back to a bare string.
pub fn apply_override(tree: &mut toml::Table, assignment: &str) -> Result<(), String> {
    let (path, raw) = assignment
        .split_once('=')
        .ok_or_else(|| "expected KEY=VALUE".to_string())?;
    let mut keys: Vec<String> = path.trim().split('.').map(str::to_string).collect();
    if keys.iter().any(String::is_empty) {
        return Err(format!("'{path}' is not a dotted path"));
    }
    if !tree.contains_key(&keys[0]) {
        let owners: Vec<&str> = SECTIONS
            .iter()
            .copied()
            .filter(|s| {
                tree.get(*s)
                    .and_then(|v| v.as_table())
                    .is_some_and(|t| t.contains_key(&keys[0]))
            })
            .collect();
        match owners.as_slice() {
            [one] => keys.insert(0, one.to_string()),
            [] => {}
            many => {
                return Err(format!(
                    "'{}' names objects in several sections ({}); write the section first",
                    keys[0],
                    many.join(", ")
                ))
            }
        }
    }
    let value = parse_value(raw.trim());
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
}
