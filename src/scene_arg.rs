//! A scene as the command line names it: a file path, or a built-in name when no such file
//! exists, with `--set KEY=VALUE` overrides applied to its text.

use std::path::Path;

use gmsm_mechanism::builtin;
use gmsm_mechanism::model::Model;
use gmsm_mechanism::scene::{self, SceneError};

/// A scene by file path, or by built-in name when no such file exists, with the command line's
/// `--set KEY=VALUE` overrides applied to its text ([`scene::overrides`]) before it is validated.
pub fn load_scene_with(arg: &str, sets: &[String]) -> Result<Model, SceneError> {
    let (text, origin) = scene_text(arg)?;
    let values = sets
        .iter()
        .map(|s| {
            scene::parse_assignment(s).map_err(|message| SceneError::Override {
                file: origin.clone(),
                path: s.clone(),
                message,
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let text = if values.is_empty() { text } else { scene::with_values(&text, &origin, &values)? };
    scene::from_toml(&text, &origin)
}

/// The TOML text of the scene `arg` names and where it came from (the file, or the built-in's
/// origin for messages).
pub fn scene_text(arg: &str) -> Result<(String, String), SceneError> {
    if Path::new(arg).is_file() {
        Ok((scene::read_file(arg)?, arg.to_string()))
    } else if let Some(text) = builtin::text(arg) {
        Ok((text.to_string(), builtin::origin(arg)))
    } else {
        Err(SceneError::Io {
            file: arg.to_string(),
            message: format!("no such file, and {}", builtin::not_found(arg)),
        })
    }
}
