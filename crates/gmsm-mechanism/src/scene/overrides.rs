//! Parameter overrides by dotted path over the scene format, for design studies:
//! `materials.aluminium.E = 3e6`, `links.rod.length = 0.45`, `inputs.M.amplitude = 0.02`,
//! `joints.J3.mass = 0.1`, `analysis.dt = 0.0025`. An array table (`[[links]]`, `[[joints]]`,
//! `[[loads]]`, …) is addressed by an entry's `name` (or its index, `initial.hold.0.dx`), and
//! inline tables by their keys (`sections.blade.rectangle.t`).
//!
//! The overrides edit the scene's text in place (`toml_edit` keeps its layout and comments, so
//! the line numbers of a validation error still point into the file as written) and the result
//! is validated like a file: a value of the wrong type or out of its range is the usual located
//! error. A path that names nothing is an error here, listing what is there.

use toml_edit::{DocumentMut, Item, TableLike, Value};

use super::error::SceneError;

/// The scene text `text` (from `origin`, for messages) with every `(path, value)` of `values`
/// set in turn; a key a table does not have yet is added to it (an optional key, or one the
/// validation then refuses as unknown).
pub fn with_values(text: &str, origin: &str, values: &[(String, Value)]) -> Result<String, SceneError> {
    let mut doc: DocumentMut = text.parse().map_err(|e: toml_edit::TomlError| SceneError::Parse {
        file: origin.into(),
        message: e.to_string(),
    })?;
    for (path, value) in values {
        let segments: Vec<&str> = path.split('.').collect();
        if path.is_empty() || segments.iter().any(|s| s.is_empty()) {
            return Err(failed(origin, path, "give a dotted path such as links.rod.length".into()));
        }
        set(doc.as_table_mut(), &segments, "", value.clone()).map_err(|m| failed(origin, path, m))?;
    }
    Ok(doc.to_string())
}

/// `text` with the input `[inputs.NAME]` replaced by samples: a `spline` through them
/// (`smooth`) or a `table`, the scene's own kinds, so that a scene given sampled inputs in code
/// still is its TOML (pickled, swept, edited by `with_values`). The samples are checked when the
/// text is read.
pub fn with_input_samples(
    text: &str,
    origin: &str,
    name: &str,
    smooth: bool,
    t: &[f64],
    value: &[f64],
) -> Result<String, SceneError> {
    let mut doc: DocumentMut = text.parse().map_err(|e: toml_edit::TomlError| SceneError::Parse {
        file: origin.into(),
        message: e.to_string(),
    })?;
    let path = format!("inputs.{name}");
    let inputs = doc.get_mut("inputs").and_then(Item::as_table_like_mut);
    let Some(inputs) = inputs.filter(|i| i.contains_key(name)) else {
        return Err(failed(origin, &path, format!("the scene has no input \"{name}\"")));
    };
    let numbers = |v: &[f64]| Item::Value(Value::Array(v.iter().copied().collect()));
    let mut table = toml_edit::Table::new();
    table.insert("kind", Item::Value(Value::from(if smooth { "spline" } else { "table" })));
    table.insert("t", numbers(t));
    table.insert("value", numbers(value));
    inputs.insert(name, Item::Table(table));
    Ok(doc.to_string())
}

/// A `KEY=VALUE` assignment (the command line's `--set`): the value as TOML (`0.45`,
/// `"steel"`, `[0.0, 1.0]`, `true`), or a bare word taken as a string (`steel`).
pub fn parse_assignment(arg: &str) -> Result<(String, Value), String> {
    let Some((key, value)) = arg.split_once('=') else {
        return Err(format!("`{arg}`: give KEY=VALUE, such as links.rod.length=0.45"));
    };
    let (key, value) = (key.trim(), value.trim());
    if key.is_empty() || value.is_empty() {
        return Err(format!("`{arg}`: give KEY=VALUE, such as links.rod.length=0.45"));
    }
    Ok((key.to_string(), parse_value(value)))
}

/// A TOML value from its text, or the text itself as a string when it is not one.
pub fn parse_value(text: &str) -> Value {
    text.parse::<Value>().unwrap_or_else(|_| Value::from(text))
}

fn failed(origin: &str, path: &str, message: String) -> SceneError {
    SceneError::Override { file: origin.into(), path: path.into(), message }
}

/// Sets `segments` (the rest of the path, below `done`) in `table` to `value`.
fn set(table: &mut dyn TableLike, segments: &[&str], done: &str, value: Value) -> Result<(), String> {
    let (key, rest) = (segments[0], &segments[1..]);
    let here = if done.is_empty() { key.to_string() } else { format!("{done}.{key}") };
    if rest.is_empty() {
        return match table.get_mut(key) {
            Some(Item::Value(old)) => {
                *old = keep_decor(old, like(old, value));
                Ok(())
            }
            Some(_) => Err(format!(
                "`{here}` is a table, not a value: set one of its keys ({})",
                keys_below(table, key)
            )),
            None => {
                table.insert(key, Item::Value(value));
                Ok(())
            }
        };
    }
    let known = keys_of(table);
    match table.get_mut(key) {
        None => Err(format!("the scene has no `{here}` ({})", listed(done, &known))),
        Some(Item::ArrayOfTables(entries)) => {
            let (which, rest) = (rest[0], &rest[1..]);
            let names: Vec<String> = entries
                .iter()
                .enumerate()
                .map(|(i, t)| t.get("name").and_then(|n| n.as_str()).map_or(i.to_string(), String::from))
                .collect();
            let index = names.iter().position(|n| n == which).or_else(|| which.parse::<usize>().ok());
            let Some(entry) = index.and_then(|i| entries.get_mut(i)) else {
                return Err(format!("no `{here}` entry named \"{which}\" (entries: {})", names.join(", ")));
            };
            if rest.is_empty() {
                return Err(format!(
                    "`{here}.{which}` is an entry: set one of its keys, such as `{here}.{which}.name`"
                ));
            }
            set(entry, rest, &format!("{here}.{which}"), value)
        }
        Some(Item::Value(Value::Array(array))) => set_entry(array, rest, &here, value),
        Some(item) => match item.as_table_like_mut() {
            Some(inner) => set(inner, rest, &here, value),
            None => {
                Err(format!("`{here}` is a value, not a table: `{here}.{}` names nothing", rest.join(".")))
            }
        },
    }
}

/// Sets the entry `rest[0]` (an index from 0) of the array at `here` to `value`: one component
/// of a vector (`joints.tip.force.1`, a sweep's axis over a force's y).
fn set_entry(array: &mut toml_edit::Array, rest: &[&str], here: &str, value: Value) -> Result<(), String> {
    let n = array.len();
    let index = rest[0].parse::<usize>().ok().filter(|&i| i < n);
    match (index, rest.len()) {
        (Some(i), 1) => {
            let old = array.get(i).expect("in range");
            let new = keep_decor(old, like(old, value));
            array.replace(i, new);
            Ok(())
        }
        (Some(i), _) => Err(format!("`{here}.{i}` is a value: `{here}.{}` names nothing", rest.join("."))),
        (None, _) => Err(format!(
            "`{here}` is an array of {n} entries: `{here}.{}` names none (give an index from 0 to {})",
            rest[0],
            n.saturating_sub(1)
        )),
    }
}

/// `value` in the old value's kind where that is what was meant: an integer given for a float
/// (`E = 3000000` for `E = 3e6`) becomes a float.
fn like(old: &Value, value: Value) -> Value {
    match (old, &value) {
        (Value::Float(_), Value::Integer(i)) => Value::from(*i.value() as f64),
        _ => value,
    }
}

/// `new` with `old`'s surrounding whitespace and comment (`length = 0.45   # m`).
fn keep_decor(old: &Value, mut new: Value) -> Value {
    *new.decor_mut() = old.decor().clone();
    new
}

fn keys_of(table: &dyn TableLike) -> Vec<String> {
    table.iter().map(|(k, _)| k.to_string()).collect()
}

/// The keys of the table under `key` in `table`, for a message.
fn keys_below(table: &dyn TableLike, key: &str) -> String {
    let Some(Item::Table(t)) = table.get(key) else { return String::new() };
    keys_of(t).join(", ")
}

fn listed(done: &str, known: &[String]) -> String {
    let place = if done.is_empty() { "top-level tables".to_string() } else { format!("`{done}` has") };
    format!("{place}: {}", known.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = r#"
[analysis]
dt = 0.01   # s
[materials.aluminium]
E = 7e10
[sections.bar]
rectangle = { b = 0.01, t = 0.002 }
[[links]]
name = "crank"
length = 0.15
start = [0.0, 0.0]
[[links]]
name = "rod"
length = 0.3    # m
[[initial.hold]]
at = "rod.end"
dx = 0.1
"#;

    fn set_all(values: &[(&str, &str)]) -> Result<String, SceneError> {
        let v: Vec<(String, Value)> = values.iter().map(|(k, v)| (k.to_string(), parse_value(v))).collect();
        with_values(TEXT, "s.toml", &v)
    }

    #[test]
    fn every_kind_of_path_is_set_in_place() {
        let out = set_all(&[
            ("analysis.dt", "0.0025"),
            ("materials.aluminium.E", "3000000"),
            ("sections.bar.rectangle.t", "0.003"),
            ("links.rod.length", "0.45"),
            ("links.0.length", "0.2"),
            ("links.crank.start.1", "0.25"),
            ("sections.bar.rectangle.b", "0.02"),
            ("initial.hold.0.dx", "0.05"),
            ("analysis.t_end", "2.0"),
        ])
        .unwrap();
        for wanted in [
            "dt = 0.0025   # s",
            "E = 3000000.0",
            "t = 0.003",
            "length = 0.45    # m",
            "length = 0.2",
            "start = [0.0, 0.25]",
            "dx = 0.05",
            "t_end = 2.0",
        ] {
            assert!(out.contains(wanted), "{wanted} in\n{out}");
        }
        // The layout is kept: the same number of lines but the one key added.
        assert_eq!(out.lines().count(), TEXT.lines().count() + 1);
    }

    #[test]
    fn a_path_that_names_nothing_says_what_is_there() {
        for (path, says) in [
            ("links.arm.length", "entries: crank, rod"),
            ("materials.steel.E", "`materials` has: aluminium"),
            ("analysis.dt.x", "is a value"),
            ("links.crank.start.2", "an array of 2 entries"),
            ("links.crank.start.y", "give an index from 0 to 1"),
            ("links.crank.start.0.x", "is a value"),
            ("links.rod", "is an entry"),
            ("materials", "is a table"),
            ("geometry.x", "top-level tables"),
            ("links..length", "dotted path"),
        ] {
            let e = set_all(&[(path, "1.0")]).unwrap_err().to_string();
            assert!(
                e.starts_with("s.toml: override `") && e.contains(path) && e.contains(says),
                "{path}: {e}"
            );
        }
    }

    /// Every leaf path of `table` (array-table entries by name, or index), below `done`.
    fn leaves(table: &dyn TableLike, done: &str, out: &mut Vec<String>) {
        for (key, item) in table.iter() {
            let here = if done.is_empty() { key.to_string() } else { format!("{done}.{key}") };
            match item {
                Item::ArrayOfTables(entries) => {
                    for (i, t) in entries.iter().enumerate() {
                        let name = t.get("name").and_then(|n| n.as_str()).map_or(i.to_string(), String::from);
                        leaves(t, &format!("{here}.{name}"), out);
                    }
                }
                other => match other.as_table_like() {
                    Some(inner) => leaves(inner, &here, out),
                    None => out.push(here),
                },
            }
        }
    }

    /// Overrides of every leaf of every shipped scene with extreme or ill-typed values, and of
    /// mangled paths: each is a model or an error that names the scene, never a panic.
    #[test]
    fn fuzzed_overrides_never_panic() {
        let values =
            ["0.0", "-1.0", "1e308", "nan", "inf", "\"x\"", "true", "[]", "[1.0, 2.0, 3.0]", "{}", "7"];
        let mut state: u64 = 0x2545_f491_4f6c_dd1d;
        let mut next = move |n: usize| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state % n as u64) as usize
        };
        let mut tried = 0;
        for (name, text) in crate::builtin::SCENES {
            let doc: DocumentMut = text.parse().unwrap();
            let mut paths = Vec::new();
            leaves(doc.as_table(), "", &mut paths);
            for path in &paths {
                let mut path = path.clone();
                match next(6) {
                    0 => path.push_str(".extra"),
                    1 => path = path.replacen('.', "..", 1),
                    2 => path = path.rsplit_once('.').map_or(path.clone(), |(head, _)| head.to_string()),
                    _ => {}
                }
                let value = parse_value(values[next(values.len())]);
                let origin = crate::builtin::origin(name);
                let outcome = std::panic::catch_unwind(|| {
                    with_values(text, &origin, &[(path.clone(), value.clone())])
                        .and_then(|t| crate::scene::from_toml(&t, &origin))
                });
                match outcome {
                    Ok(Ok(_)) => {}
                    Ok(Err(e)) => assert!(e.to_string().starts_with(&origin), "{path}: {e}"),
                    Err(_) => panic!("override {path} of {name} panicked"),
                }
                tried += 1;
            }
        }
        assert!(tried > 500, "{tried}");
    }

    #[test]
    fn assignments_read_toml_values_or_bare_words() {
        let (k, v) = parse_assignment("links.rod.length=0.45").unwrap();
        assert_eq!((k.as_str(), v.as_float()), ("links.rod.length", Some(0.45)));
        assert_eq!(parse_assignment("links.rod.material=steel").unwrap().1.as_str(), Some("steel"));
        assert!(parse_assignment("links.rod.start=[0.0, 1.0]").unwrap().1.is_array());
        assert!(parse_assignment("nothing").is_err() && parse_assignment("a=").is_err());
    }
}
