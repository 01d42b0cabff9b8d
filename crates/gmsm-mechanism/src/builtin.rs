//! The shipped scenes (`scenes/*.toml` at the workspace root), compiled in so that the CLI,
//! the Python wheel, tests and benches all run the same files by name.

use crate::model::Model;
use crate::scene::{SceneError, from_toml};

/// `(name, TOML text)` of every shipped scene.
pub const SCENES: &[(&str, &str)] = &[
    ("cantilever", include_str!("../../../scenes/cantilever.toml")),
    ("slider_crank", include_str!("../../../scenes/slider_crank.toml")),
    ("slider_crank_rubber", include_str!("../../../scenes/slider_crank_rubber.toml")),
    ("spin_up", include_str!("../../../scenes/spin_up.toml")),
    ("spin_up_case2", include_str!("../../../scenes/spin_up_case2.toml")),
    ("four_bar", include_str!("../../../scenes/four_bar.toml")),
    ("chain", include_str!("../../../scenes/chain.toml")),
    ("flexible_pendulum", include_str!("../../../scenes/flexible_pendulum.toml")),
    ("very_flexible_pendulum", include_str!("../../../scenes/very_flexible_pendulum.toml")),
    ("flexible_slider_crank", include_str!("../../../scenes/flexible_slider_crank.toml")),
    ("robot_arm_payload", include_str!("../../../scenes/robot_arm_payload.toml")),
    ("robot_arm_payload_move", include_str!("../../../scenes/robot_arm_payload_move.toml")),
    ("compliant_guide", include_str!("../../../scenes/compliant_guide.toml")),
    ("bistable_beam", include_str!("../../../scenes/bistable_beam.toml")),
    ("strip_pendulum", include_str!("../../../scenes/strip_pendulum.toml")),
    ("hub_strip_move", include_str!("../../../scenes/hub_strip_move.toml")),
    ("finger_stop", include_str!("../../../scenes/finger_stop.toml")),
    ("gripper_grasp", include_str!("../../../scenes/gripper_grasp.toml")),
    ("pendulum_wall", include_str!("../../../scenes/pendulum_wall.toml")),
    ("strip_lift_off", include_str!("../../../scenes/strip_lift_off.toml")),
    ("strip_on_drum", include_str!("../../../scenes/strip_on_drum.toml")),
];

/// The TOML text of a shipped scene.
pub fn text(name: &str) -> Option<&'static str> {
    SCENES.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// Names of the shipped scenes.
pub fn names() -> impl Iterator<Item = &'static str> {
    SCENES.iter().map(|(n, _)| *n)
}

/// The message for a name that is no shipped scene: `no built-in scene "NAME" (built-in: …)`.
pub fn not_found(name: &str) -> String {
    format!("no built-in scene \"{name}\" (built-in: {})", names().collect::<Vec<_>>().join(", "))
}

/// How messages name the shipped scene `name`: `builtin:NAME`.
pub fn origin(name: &str) -> String {
    format!("builtin:{name}")
}

/// A shipped scene, validated.
pub fn load(name: &str) -> Result<Model, SceneError> {
    let text = text(name).ok_or_else(|| SceneError::Invalid {
        file: origin(name),
        table: "scene".into(),
        field: "name".into(),
        message: not_found(name),
    })?;
    from_toml(text, &origin(name))
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_shipped_scene_validates() {
        for name in super::names() {
            super::load(name).unwrap_or_else(|e| panic!("{e}"));
        }
        assert!(super::load("nope").is_err());
    }
}
