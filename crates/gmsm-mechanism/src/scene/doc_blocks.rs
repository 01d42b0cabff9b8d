//! The docs' TOML blocks against the scene format (issue 31's "a doc can never drift from the
//! code", first part): every ```toml block of docs/*.md and the README, headed by a `[scene]`
//! table where it is a fragment, must be a scene file the schema accepts, and each of its
//! joints one its kind accepts: a key renamed in the code and not in the docs fails here.

use super::schema::{SceneFile, parse_joint};

/// Every ```toml block of the Markdown file `text`.
fn toml_blocks(text: &str) -> Vec<String> {
    let mut blocks = Vec::new();
    let mut current: Option<String> = None;
    for line in text.lines() {
        match (&mut current, line.trim_start()) {
            (None, l) if l.starts_with("```toml") => current = Some(String::new()),
            (Some(_), l) if l.starts_with("```") => blocks.extend(current.take()),
            (Some(block), _) => {
                block.push_str(line);
                block.push('\n');
            }
            (None, _) => {}
        }
    }
    blocks
}

#[test]
fn every_toml_block_in_the_docs_is_a_scene_the_schema_accepts() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .expect("the repository");
    let mut pages: Vec<std::path::PathBuf> = std::fs::read_dir(root.join("docs"))
        .expect("docs/")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    pages.push(root.join("README.md"));
    let mut checked = 0;
    for page in pages {
        let text = std::fs::read_to_string(&page).expect("readable");
        for (i, block) in toml_blocks(&text).into_iter().enumerate() {
            let scene =
                if block.contains("[scene]") { block } else { format!("[scene]\nname = \"doc\"\n{block}") };
            let where_ = format!("{} block {}", page.display(), i + 1);
            let file: SceneFile = toml::from_str(&scene).unwrap_or_else(|e| panic!("{where_}: {e}\n{scene}"));
            for joint in file.joints {
                parse_joint(joint.into_inner()).unwrap_or_else(|e| panic!("{where_}: a joint: {e:?}"));
            }
            checked += 1;
        }
    }
    eprintln!("{checked} TOML blocks in the docs accepted by the scene format");
    assert!(checked >= 8, "only {checked} TOML blocks found");
}
