//! Where in the source a [`SceneError`] points: its file, table, key and line, as fields (the
//! Python binding's `SceneError` carries them as attributes, an editor jumps to the line).
//!
//! Validation works on the deserialised scene, which has no spans; the line of a rule broken
//! there is found afterwards by looking the table and key up in the text (toml_edit keeps
//! spans), so that no check has to carry offsets around.

use toml_edit::{Document, Item, Table};

use super::error::SceneError;

/// A scene error's place, each part `None` where the error has none.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Location {
    /// The path, `<string>`, or `builtin:NAME`.
    pub file: Option<String>,
    /// The table as the message names it: `links[1] "rod"`, `analysis`, `materials.steel`.
    pub table: Option<String>,
    /// The key (field) within it: `length`, `ends[0]`; for an override its dotted path.
    pub key: Option<String>,
    /// 1-based line of the key, or of its table where the key is not written (a missing one).
    pub line: Option<usize>,
}

impl SceneError {
    /// Where this error points in `text`, the source it was read from.
    pub fn location(&self, text: &str) -> Location {
        let file = |f: &String| Some(f.clone());
        match self {
            SceneError::Io { file: f, .. } => Location { file: file(f), ..Location::default() },
            SceneError::Parse { file: f, message } => {
                Location { file: file(f), line: parser_line(message), ..Location::default() }
            }
            SceneError::Schema { file: f, table, line, .. } => {
                Location { file: file(f), table: Some(table.clone()), key: None, line: Some(*line) }
            }
            SceneError::Invalid { file: f, table, field, .. } => Location {
                file: file(f),
                table: Some(table.clone()),
                key: Some(field.clone()),
                line: line_of(text, table, field),
            },
            SceneError::Override { file: f, path, .. } => {
                Location { file: file(f), key: Some(path.clone()), ..Location::default() }
            }
            SceneError::ConstraintCount { file: f, joint, .. } => {
                let table = format!("joints \"{joint}\"");
                let line = joint_index(text, joint).and_then(|i| line_of(text, &format!("joints[{i}]"), ""));
                Location { file: file(f), table: Some(table), key: None, line }
            }
        }
    }
}

/// The line a TOML parser's message names (`TOML parse error at line 3, column 5`).
fn parser_line(message: &str) -> Option<usize> {
    let rest = &message[message.find("line ")? + 5..];
    rest.split(|c: char| !c.is_ascii_digit()).next()?.parse().ok()
}

/// The 1-based line of `field` in the table labelled `table` (`links[1] "rod"`, `joints[0]`,
/// `materials.steel`, `analysis`), or of the table's header when the field is not written
/// there; `None` when the table is not in the text.
fn line_of(text: &str, table: &str, field: &str) -> Option<usize> {
    let doc = Document::parse(text).ok()?;
    let at = |span: std::ops::Range<usize>| Some(text.get(..span.start)?.matches('\n').count() + 1);
    let t = find_table(doc.as_table(), table)?;
    // `ends[0]`, `section.t`: the key written in the table is the part before the index or dot.
    let key = field.split(['[', '.']).next().unwrap_or(field);
    if let Some((k, _)) = t.get_key_value(key)
        && let Some(span) = k.span()
    {
        return at(span);
    }
    at(t.span()?)
}

/// The table a label names: its head without the trailing `"name"`, split at dots, the last
/// part with an optional `[index]` into an array of tables.
fn find_table<'a>(root: &'a Table, label: &str) -> Option<&'a Table> {
    let head = label.split(" \"").next().unwrap_or(label).trim();
    let mut table = root;
    for part in head.split('.') {
        let (name, index) = match part.split_once('[') {
            Some((name, rest)) => (name, Some(rest.trim_end_matches(']').parse::<usize>().ok()?)),
            None => (part, None),
        };
        table = match (table.get(name)?, index) {
            (Item::Table(t), None) => t,
            (Item::ArrayOfTables(a), Some(i)) => a.get(i)?,
            _ => return None,
        };
    }
    Some(table)
}

/// The index of the joint named `name` among `[[joints]]`.
fn joint_index(text: &str, name: &str) -> Option<usize> {
    let doc = Document::parse(text).ok()?;
    let joints = doc.as_table().get("joints")?.as_array_of_tables()?;
    joints.iter().position(|j| j.get("name").and_then(Item::as_str) == Some(name))
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "[scene]\nname = \"x\"\n\n[materials.steel]\nE = 2e11\n\n[[links]]\nname = \"a\"\n\n[[links]]\nname = \"rod\"\nlength = -1\n";

    #[test]
    fn a_broken_rule_is_found_on_its_line() {
        assert_eq!(line_of(TEXT, "links[1] \"rod\"", "length"), Some(12));
        assert_eq!(line_of(TEXT, "links[1] \"rod\"", "material"), Some(10), "unwritten: the header");
        assert_eq!(line_of(TEXT, "materials.steel", "E"), Some(5));
        assert_eq!(line_of(TEXT, "scene", "name"), Some(2));
        assert_eq!(line_of(TEXT, "links[7]", "length"), None);
        assert_eq!(parser_line("TOML parse error at line 3, column 5\n  |"), Some(3));
    }
}
