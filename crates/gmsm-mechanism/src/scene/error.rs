//! The one error of scene input: what is wrong, located by file, table and field.

use crate::joints::CountMismatch;
use crate::model::SettingError;

/// A scene that could not be read or is not a valid mechanism.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SceneError {
    /// The file could not be read.
    #[error("{file}: cannot read: {message}")]
    Io {
        /// The path.
        file: String,
        /// What the OS said.
        message: String,
    },
    /// Not valid TOML, or a key or value of the wrong shape (the message has line and column).
    #[error("{file}: {message}")]
    Parse {
        /// The path (or `<string>`).
        file: String,
        /// The parser's message, with line, column and the offending key.
        message: String,
    },
    /// A table whose keys do not fit its schema (a key of the wrong type, or one that does not
    /// apply), where the parser knows the table's line but not the key's.
    #[error("{file}: [{table}] (line {line}) {message}")]
    Schema {
        /// The path (or `<string>`).
        file: String,
        /// The table, e.g. `joints[1] "J2"`.
        table: String,
        /// The line the table starts on.
        line: usize,
        /// The schema's message, naming the key.
        message: String,
    },
    /// A value breaks a rule.
    #[error("{file}: [{table}] {field}: {message}")]
    Invalid {
        /// The path (or `<string>`).
        file: String,
        /// The table, e.g. `links[1] "rod"` or `joints[0] "J1"`.
        table: String,
        /// The field, e.g. `length`.
        field: String,
        /// The broken rule with the offending value.
        message: String,
    },
    /// A parameter override (`--set`, `Scene.with_values`) whose path names nothing.
    #[error("{file}: override `{path}`: {message}")]
    Override {
        /// The scene's path (or `<string>`).
        file: String,
        /// The dotted path, e.g. `links.rod.length`.
        path: String,
        /// What is wrong, with what is there.
        message: String,
    },
    /// A joint's equations do not match its link ends.
    #[error(
        "{file}: [joints \"{joint}\"] contributes {found} equations for its link ends, expected {expected} \
         ({state}-constrained)"
    )]
    ConstraintCount {
        /// The path.
        file: String,
        /// Joint name.
        joint: String,
        /// Equations required by its ends.
        expected: usize,
        /// Equations it produced.
        found: usize,
        /// `over` or `under`.
        state: &'static str,
    },
}

impl SceneError {
    /// An analysis or path setting of `origin` (a file, `command line`) that breaks its rule.
    pub fn setting(origin: &str, e: SettingError) -> Self {
        SceneError::Invalid { file: origin.into(), table: e.table.into(), field: e.field, message: e.message }
    }

    /// A joint of `origin` whose equations do not match its ends.
    pub fn count(origin: &str, e: CountMismatch) -> Self {
        let state = e.state();
        SceneError::ConstraintCount {
            file: origin.into(),
            joint: e.joint,
            expected: e.expected,
            found: e.found,
            state,
        }
    }
}
