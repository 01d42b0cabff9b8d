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
    if values.is_empty() {
        return scene::from_toml(&text, &origin);
    }
    scene::from_toml_with_values(&text, &origin, &values).map(|(_, model)| model)
}

/// The TOML text of the scene `arg` names and where it came from (the file, or the built-in's
/// origin for messages). `builtin:NAME` is always the built-in; a file named like a built-in is
/// read instead of it, and a note on stderr says so.
pub fn scene_text(arg: &str) -> Result<(String, String), SceneError> {
    if let Some(name) = arg.strip_prefix("builtin:") {
        let text = builtin::text(name)
            .ok_or_else(|| SceneError::Io { file: arg.to_string(), message: builtin::not_found(name) })?;
        return Ok((text.to_string(), builtin::origin(name)));
    }
    // Whatever exists by that name is read: a file, a pipe, /dev/stdin; a directory is an error.
    if Path::new(arg).exists() {
        if builtin::text(arg).is_some() {
            use std::io::Write as _;
            // A note that cannot be written (a full stderr) is dropped, never a panic.
            let _ = writeln!(
                std::io::stderr(),
                "note: reading the file ./{arg}, not the built-in scene {arg} (builtin:{arg} names that)"
            );
        }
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

/// The stem of the default output names of the scene `arg`: its file's name without `.toml`
/// (or the built-in's name), with every character but letters, digits, `-`, `_` and `.` made
/// `_` and no leading dot. So the output lands in the working folder whatever the scene's path
/// or its `[scene] name` (a shared scene file named "../x" wrote outside it).
pub fn output_stem(arg: &str) -> String {
    let name = arg.strip_prefix("builtin:").unwrap_or(arg);
    let file = Path::new(name).file_name().map_or(String::new(), |f| f.to_string_lossy().into_owned());
    let stem = file.strip_suffix(".toml").unwrap_or(&file);
    let clean: String = stem
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.') { c } else { '_' })
        .collect();
    let clean = clean.trim_start_matches('.');
    if clean.is_empty() { "scene".into() } else { clean.into() }
}

#[cfg(test)]
mod tests {
    use super::output_stem;

    #[test]
    fn default_outputs_stay_in_the_working_folder() {
        assert_eq!(output_stem("four_bar"), "four_bar");
        assert_eq!(output_stem("builtin:four_bar"), "four_bar");
        assert_eq!(output_stem("scenes/gripper.toml"), "gripper");
        assert_eq!(output_stem("/abs/dir/my scene.toml"), "my_scene");
        assert_eq!(output_stem(".."), "scene");
        assert_eq!(output_stem("../.hidden.toml"), "hidden");
        assert_eq!(output_stem("/dev/stdin"), "stdin");
    }
}
