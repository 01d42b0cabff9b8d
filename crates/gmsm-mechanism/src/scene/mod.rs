//! TOML scene files: the schema (serde, unknown keys rejected) and its validation, table by
//! table, into a [`Model`]. The format is documented in `docs/reference/scene.md` (every key) and docs/guides/.
//!
//! Errors name the file, the table and the field, and the line and column wherever the TOML
//! parser knows them; nothing here panics on any input.
//!
//! | piece | file |
//! |---|---|
//! | the file as written (serde types; joints kind by kind) | `schema.rs` |
//! | the error, located by file, table, field (and line where known) | `error.rs` |
//! | that location as fields, the line looked up in the text | `locate.rs` |
//! | the checks every table uses (positive, finite, bounded; link ends; values) | `check.rs` |
//! | `[analysis]`, by the rules of [`crate::model::rules`] | `analysis.rs` |
//! | `[materials]`, `[sections]`, `[[links]]` | `links.rs` |
//! | `[inputs]` | `inputs.rs` |
//! | `[[joints]]` | `joints.rs` |
//! | a joint's lumped body and torsional spring; `[[springs]]` between link ends | `lumped.rs` |
//! | `[[probes]]`, `[[initial.hold]]`, `[[initial.velocity]]` | `probes.rs` |
//! | the mechanism as a whole: grounded, equations that count | `topology.rs` |
//! | values valid but implausible in SI (unit mistakes): warnings | `plausibility.rs` |
//! | parameter overrides by dotted path (`links.rod.length = 0.45`) on the text | `overrides.rs` |
//! | what the docs' tests ask of the schema: a block accepted, every table's keys | `doc_blocks.rs` |

mod analysis;
mod check;
mod doc_blocks;
mod error;
mod inputs;
mod joints;
mod links;
mod locate;
mod lumped;
mod obstacles;
pub mod overrides;
mod path;
mod plausibility;
mod probes;
mod schema;
mod topology;

use std::path::Path;

use self::check::Validator;
#[doc(hidden)]
pub use self::doc_blocks::{schema_accepts, schema_keys};
pub use self::error::SceneError;
pub use self::locate::Location;
pub use self::overrides::{parse_assignment, with_input_samples, with_values};
use self::schema::SceneFile;
use crate::model::{Model, Overrides, step_following_dt};

/// Reads and validates a scene file.
pub fn from_file(path: impl AsRef<Path>) -> Result<Model, SceneError> {
    let path = path.as_ref();
    from_toml(&read_file(path)?, &path.display().to_string())
}

/// The largest scene file read, bytes: a table input of a few hundred thousand points fits,
/// and a 95 MB file no longer takes gigabytes to check.
pub const MAX_SCENE_BYTES: u64 = 16 << 20;

/// A scene file's text, unread (for overrides of it): a file, or anything that reads as one (a
/// pipe, `/dev/stdin`). A directory, a file past [`MAX_SCENE_BYTES`] or one that is not UTF-8
/// is [`SceneError::Io`], saying which.
pub fn read_file(path: impl AsRef<Path>) -> Result<String, SceneError> {
    use std::io::Read;
    let path = path.as_ref();
    let fail = |message: String| SceneError::Io { file: path.display().to_string(), message };
    if path.is_dir() {
        return Err(fail("it is a directory: give a scene file (.toml)".into()));
    }
    let file = std::fs::File::open(path).map_err(|e| fail(e.to_string()))?;
    let mut bytes = Vec::new();
    file.take(MAX_SCENE_BYTES + 1).read_to_end(&mut bytes).map_err(|e| fail(e.to_string()))?;
    if bytes.len() as u64 > MAX_SCENE_BYTES {
        return Err(fail(format!(
            "more than {} MB: a scene file is at most that (a table input needs fewer points, or \
             an expression)",
            MAX_SCENE_BYTES >> 20
        )));
    }
    String::from_utf8(bytes).map_err(|e| fail(format!("not UTF-8 text: {e}")))
}

/// Parses and validates scene text; `origin` names it in messages (a path or `<string>`).
pub fn from_toml(text: &str, origin: &str) -> Result<Model, SceneError> {
    let raw: SceneFile = toml::from_str(text).map_err(|e| SceneError::Parse {
        file: origin.to_string(),
        message: e.to_string().trim_end().into(),
    })?;
    Validator { file: origin, text }.model(raw)
}

/// Scene text `text` (from `origin`) with every `(path, value)` of `values` set
/// ([`with_values`]), read and validated: the edited text and its model. The command line's
/// `--set` and Python's `Scene.with_values` both read a scene this way.
///
/// A key a table does not take (`links.rod.lenth`) or a value of the wrong type fails the
/// parse of the edited text, at a line the file as written does not have: when the scene as
/// written parses, the error names the first override that alone fails it, with the parser's
/// description. Any other error is validation's own.
pub fn from_toml_with_values(
    text: &str,
    origin: &str,
    values: &[(String, toml_edit::Value)],
) -> Result<(String, Model), SceneError> {
    let edited = with_values(text, origin, values)?;
    match from_toml(&edited, origin) {
        Ok(model) => Ok((edited, model)),
        Err(e) => Err(blame_override(text, origin, values, e)),
    }
}

/// The error `e` of `text` edited by `values`, in the override's words when it is one's
/// ([`from_toml_with_values`]).
fn blame_override(
    text: &str,
    origin: &str,
    values: &[(String, toml_edit::Value)],
    e: SceneError,
) -> SceneError {
    let structural = |e: &SceneError| matches!(e, SceneError::Parse { .. } | SceneError::Schema { .. });
    if !structural(&e) || from_toml(text, origin).as_ref().is_err_and(structural) {
        return e;
    }
    for (path, value) in values {
        let Ok(one) = with_values(text, origin, std::slice::from_ref(&(path.clone(), value.clone()))) else {
            continue;
        };
        let message = match from_toml(&one, origin) {
            // The parser's description is its message's last line (the lines before quote the text).
            Err(SceneError::Parse { message, .. }) => {
                message.lines().rev().find(|l| !l.trim().is_empty()).unwrap_or_default().trim().to_string()
            }
            Err(SceneError::Schema { table, message, .. }) => format!("[{table}] {message}"),
            _ => continue,
        };
        return SceneError::Override { file: origin.into(), path: path.clone(), message };
    }
    e
}

impl Validator<'_> {
    /// Every table in turn, then the mechanism as a whole.
    fn model(&self, raw: SceneFile) -> Result<Model, SceneError> {
        if raw.scene.name.trim().is_empty() {
            return Err(self.err("scene", "name", "must not be empty"));
        }
        let mut analysis = self.analysis(&raw.analysis)?;
        let inputs = self.inputs(&raw.inputs)?;
        let input_names: Vec<String> = raw.inputs.keys().cloned().collect();
        let mut links = self.links(&raw, &analysis)?;
        if analysis.dynamic && raw.analysis.step.is_none() {
            let omega = links
                .iter()
                .filter(|l| !l.props.rigid)
                .map(|l| (l.props.ei / (l.props.rho_a * l.props.length.powi(4))).sqrt())
                .fold(0.0, f64::max);
            analysis.step = step_following_dt(&analysis, omega);
            analysis.step_follows_dt = Some(omega);
        }
        let path_loads = raw.path.as_ref().and_then(|p| p.loads.as_deref());
        self.point_loads(&raw.loads, &mut links, path_loads)?;
        let obstacles = self.obstacles(&raw.obstacles)?;
        let joints = self.joints(&raw.joints, &links, &input_names, &obstacles)?;
        let holds = self.holds(&raw.initial.hold, &links)?;
        let initial_velocities = self.initial_velocities(&raw.initial.velocity, &links)?;
        let springs = self.springs(&raw.springs, &links)?;
        let probes = self.probes(&raw.probes, &links, &joints)?;
        let path = raw.path.as_ref().map(|p| self.path(p, &analysis)).transpose()?;
        self.friction_supported(&joints, &obstacles, analysis.dynamic)?;
        let mut model = Model {
            name: raw.scene.name.clone(),
            description: raw.scene.description.clone(),
            analysis,
            links,
            joints,
            inputs,
            input_names,
            probes,
            holds,
            initial_velocities,
            springs,
            path,
            obstacles,
            warnings: Vec::new(),
        };
        if let Some(names) = path_loads {
            self.path_loads(names, &raw, &mut model)?;
        }
        self.topology(&model)?;
        self.tolerance_columns(&model)?;
        model.assign_lying().map_err(|(j, why)| {
            self.err(
                format!("joints[{j}] \"{}\"", model.joints[j].name),
                "wraps",
                format!("cannot wrap: {why}"),
            )
        })?;
        model.warnings = self.warnings(&raw, &model);
        Ok(model)
    }
}

/// Applies analysis overrides to `model`; `origin` names their source in messages
/// (`command line`, `with_params`). Checked by the same rules as the scene file.
pub fn apply_overrides(model: &mut Model, o: &Overrides, origin: &str) -> Result<(), SceneError> {
    o.apply(&mut model.analysis).map_err(|e| SceneError::setting(origin, e))
}

#[cfg(test)]
mod fuzz;
#[cfg(test)]
mod tests;
