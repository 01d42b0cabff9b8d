//! What the docs' tests (tests/suite/docs.rs) ask of the scene format, which is private: whether
//! a TOML block of a page is a scene the schema accepts, and every key of every table, so that
//! the reference can be checked to list each one.
//!
//! The keys are read off the schema itself: a table given an unknown key makes serde list the
//! keys it expects, so a key added to a `*Def` type is a key the reference must document, with
//! no second list to keep.

use super::schema::{JOINT_KINDS, SceneFile, parse_joint};

/// Whether `block` (a whole scene, or a fragment that is headed by `[scene]` here) is a scene
/// file the schema accepts, each joint one its kind accepts; the error says why not.
#[doc(hidden)]
pub fn schema_accepts(block: &str) -> Result<(), String> {
    let scene = if block.contains("[scene]") {
        block.to_string()
    } else {
        format!("[scene]\nname = \"doc\"\n{block}")
    };
    let file: SceneFile = toml::from_str(&scene).map_err(|e| e.to_string())?;
    for joint in file.joints {
        parse_joint(joint.into_inner()).map_err(|e| format!("a joint: {e:?}"))?;
    }
    Ok(())
}

/// An unknown key, to make a table list the keys it takes.
const PROBE: &str = "zz_not_a_key = 1";

/// Every table of the scene format with its keys: `(label, keys)`, the label as the reference
/// heads its section (`[analysis]`, `[[links]]`, `[[joints]] kind = "ground"`, `[inputs.NAME]
/// kind = "spline"`, `integrator kind = "newmark"`).
#[doc(hidden)]
pub fn schema_keys() -> Vec<(String, Vec<String>)> {
    let scene = "[scene]\nname = \"k\"\n";
    let mut out = Vec::new();
    let mut table = |label: &str, text: String| out.push((label.to_string(), listed(&parse_error(&text))));
    table("[scene]", format!("[scene]\nname = \"k\"\n{PROBE}\n"));
    table("[analysis]", format!("{scene}[analysis]\n{PROBE}\n"));
    for kind in ["generalized_alpha", "newmark"] {
        table(
            &format!("integrator kind = \"{kind}\""),
            format!("{scene}[analysis]\nintegrator = {{ kind = \"{kind}\", {PROBE} }}\n"),
        );
    }
    table("[materials.NAME]", format!("{scene}[materials.m]\n{PROBE}\n"));
    table("[sections.NAME]", format!("{scene}[sections.s]\n{PROBE}\n"));
    table("rectangle", format!("{scene}[sections.s]\nrectangle = {{ {PROBE} }}\n"));
    table("[[links]]", format!("{scene}[[links]]\n{PROBE}\n"));
    table("curvature_table", format!("{scene}[[links]]\ncurvature_table = {{ {PROBE} }}\n"));
    for kind in input_kinds() {
        table(
            &format!("[inputs.NAME] kind = \"{kind}\""),
            format!("{scene}[inputs.i]\nkind = \"{kind}\"\n{PROBE}\n"),
        );
    }
    table("[[probes]]", format!("{scene}[[probes]]\n{PROBE}\n"));
    table("[[springs]]", format!("{scene}[[springs]]\n{PROBE}\n"));
    table("[[loads]]", format!("{scene}[[loads]]\n{PROBE}\n"));
    table("[[obstacles]]", format!("{scene}[[obstacles]]\n{PROBE}\n"));
    table("[[initial.hold]]", format!("{scene}[[initial.hold]]\n{PROBE}\n"));
    table("[[initial.velocity]]", format!("{scene}[[initial.velocity]]\n{PROBE}\n"));
    table("[path]", format!("{scene}[path]\n{PROBE}\n"));
    table("[path] stop", format!("{scene}[path]\nstop = {{ {PROBE} }}\n"));
    for kind in JOINT_KINDS.split(", ") {
        out.push((format!("[[joints]] kind = \"{kind}\""), joint_keys(kind)));
    }
    out
}

/// The message of a text the schema rejects.
fn parse_error(text: &str) -> String {
    toml::from_str::<SceneFile>(text).err().map(|e| e.to_string()).unwrap_or_default()
}

/// The input kinds, as an unknown kind's error lists them.
fn input_kinds() -> Vec<String> {
    listed(&parse_error("[scene]\nname = \"k\"\n[inputs.i]\nkind = \"zz_not_a_kind\"\n"))
}

/// The keys a joint of `kind` takes: its head (`name`, `kind`, `ends`), the lumped body's, and
/// its kind's.
fn joint_keys(kind: &str) -> Vec<String> {
    // The joint's rejection of `extra` beside its head: the keys the table it lands in takes.
    let rejected = |key: &str, extra: toml::Value| {
        let mut t = toml::Table::new();
        t.insert("name".into(), "j".into());
        t.insert("kind".into(), kind.into());
        t.insert("ends".into(), toml::Value::Array(vec!["a.start".into()]));
        t.insert(key.into(), extra);
        listed(&parse_joint(t).err().map(|e| format!("{e:?}")).unwrap_or_default())
    };
    let mut keys: Vec<String> =
        ["name", "kind", "ends", "mass", "inertia", "center_of_mass", "spring"].map(String::from).into();
    keys.extend(rejected("zz_not_a_key", 1.into()));
    let spring = toml::Table::from_iter([("zz_not_a_key".to_string(), toml::Value::from(1))]);
    keys.extend(rejected("spring", toml::Value::Table(spring)).into_iter().map(|k| format!("spring.{k}")));
    keys
}

/// The names serde lists after "expected" in `message` (`` expected one of `a`, `b` `` or
/// `` expected `a` ``).
fn listed(message: &str) -> Vec<String> {
    let Some(at) = message.find("expected") else { return Vec::new() };
    // `... in `spring``: the table's own name is not one of its keys.
    let list = message[at..].split(" in `").next().unwrap_or_default();
    list.split('`').skip(1).step_by(2).map(String::from).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_table_lists_its_keys() {
        let keys = schema_keys();
        let of =
            |label: &str| keys.iter().find(|(l, _)| l == label).map(|(_, k)| k.clone()).unwrap_or_default();
        assert!(of("[analysis]").contains(&"extrapolate".to_string()), "{:?}", of("[analysis]"));
        assert!(of("[[links]]").contains(&"section_end".to_string()));
        assert!(of("[[joints]] kind = \"slider\"").contains(&"axis".to_string()));
        assert!(of("[[joints]] kind = \"pin\"").contains(&"spring.rest_angle".to_string()));
        assert!(of("[inputs.NAME] kind = \"cycloidal\"").contains(&"duration".to_string()));
        assert!(of("integrator kind = \"newmark\"").contains(&"a2".to_string()));
        assert!(!of("[[joints]] kind = \"pin\"").contains(&"spring.spring".to_string()));
        assert!(keys.iter().all(|(_, k)| !k.is_empty()), "{keys:?}");
    }
}
