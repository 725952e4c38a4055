//! `--set KEY=VALUE` on the parsed TOML table: dotted paths, with numeric
//! parts indexing arrays of tables (`vehicle.axle.1.track`).

use super::ConfigError;

/// Applies `KEY=VALUE`, where KEY is a dotted path and VALUE a TOML value. A
/// bare word that is not valid TOML (`plate`) is taken as a string.
pub(super) fn apply_override(table: &mut toml::Table, assignment: &str) -> Result<(), ConfigError> {
    let fail = |message: String| ConfigError::Override {
        assignment: assignment.to_string(),
        message,
    };
    let (key, value_text) = assignment
        .split_once('=')
        .ok_or_else(|| fail("expected KEY=VALUE, e.g. bridge.d1=0.3".into()))?;
    let key = key.trim();
    let value_text = value_text.trim();
    let path: Vec<&str> = key.split('.').map(str::trim).collect();
    if key.is_empty() || path.iter().any(|part| part.is_empty()) {
        return Err(fail(format!("`{key}` is not a dotted key path")));
    }
    if value_text.is_empty() {
        return Err(fail(format!("no value given for {key}")));
    }
    let value = parse_value(value_text).ok_or_else(|| {
        fail(format!(
            "`{value_text}` is not a TOML value (numbers as 0.3, strings as \"text\", lists as [1, 2])"
        ))
    })?;
    let (leaf, parents) = path.split_last().expect("path is not empty");
    let mut node = table;
    let mut depth = 0;
    while depth < parents.len() {
        let here = path[..=depth].join(".");
        let entry = node
            .entry(parents[depth].to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        (node, depth) = match entry {
            toml::Value::Table(t) => (t, depth + 1),
            toml::Value::Array(entries) => match parents.get(depth + 1) {
                Some(index) => (
                    array_entry(entries, index, &here).map_err(&fail)?,
                    depth + 2,
                ),
                None => {
                    return Err(fail(format!(
                        "{here}.{leaf}: name a key inside the entry, e.g. {here}.{leaf}.KEY"
                    )));
                }
            },
            _ => return Err(fail(format!("{here} is a value, not a table"))),
        };
    }
    node.insert(leaf.to_string(), value);
    // The two integrators exclude each other; the later override wins, so
    // that `--set solver.tolerance=1e-8` works on a config with a `step`.
    if let [section, chosen] = path.as_slice()
        && *section == "solver"
        && let Some(other) = match *chosen {
            "step" => Some("tolerance"),
            "tolerance" => Some("step"),
            _ => None,
        }
    {
        node.remove(other);
    }
    Ok(())
}

/// The entry `index` of the array of tables `here`.
fn array_entry<'a>(
    entries: &'a mut [toml::Value],
    index: &str,
    here: &str,
) -> Result<&'a mut toml::Table, String> {
    let count = entries.len();
    let position = index
        .parse::<usize>()
        .ok()
        .filter(|&i| i < count)
        .ok_or_else(|| {
            format!(
                "{here} has {count} entries: `{index}` is not an index from 0 to {}",
                count.max(1) - 1
            )
        })?;
    match &mut entries[position] {
        toml::Value::Table(t) => Ok(t),
        _ => Err(format!("{here}.{index} is a value, not a table")),
    }
}

fn parse_value(text: &str) -> Option<toml::Value> {
    if text.contains('\n') {
        return None;
    }
    let wrapped = format!("value = {text}");
    if let Ok(mut t) = toml::from_str::<toml::Table>(&wrapped) {
        return t.remove("value");
    }
    let bare = text
        .chars()
        .all(|c| c.is_alphanumeric() || c == '_' || c == '-')
        && text.starts_with(char::is_alphabetic);
    bare.then(|| toml::Value::String(text.to_string()))
}
