//! The docs (an mdBook in docs/, and the READMEs) are tested so that they cannot drift from the
//! code (issue 31):
//! - every ```toml block is a scene the schema accepts (a fragment headed by `[scene]` here);
//! - every `$ gmsm …` line of a fenced block runs to exit 0, a page's commands in order in one
//!   scratch directory (`> FILE` writes stdout there; a TOML block headed `# FILE.toml` is saved
//!   there under that name), a dynamic `run` cut to `--t-end 0.02`; a
//!   `--resume` line needs the interrupted run before it, which a shortened run is not
//!   (tests/suite/nothing_lost.rs resumes for real);
//! - the reference (docs/reference/scene.md) has a row for every key of every table of the
//!   schema, and no reference cell is longer than about 300 characters.
//!
//! The Python snippets run in tests/python/test_docs.py.

use std::path::{Path, PathBuf};
use std::process::Command;

use gmsm::mechanism::scene::{schema_accepts, schema_keys};

/// The longest reference cell: a sentence or two; the explanation goes in a guide.
const MAX_CELL: usize = 300;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Every page: docs/**/*.md, the README and the Python README.
fn pages() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).expect("a docs directory").filter_map(Result::ok) {
            let path = entry.path();
            if path.is_dir() {
                walk(&path, out);
            } else if path.extension().is_some_and(|x| x == "md") {
                out.push(path);
            }
        }
    }
    let mut out = vec![root().join("README.md"), root().join("python/README.md")];
    walk(&root().join("docs"), &mut out);
    out.sort();
    out
}

/// The fenced blocks of `text` whose info string starts with `lang`, with their contents.
fn blocks(text: &str, lang: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut current: Option<String> = None;
    let mut fenced = false;
    for line in text.lines() {
        if let Some(info) = line.trim_start().strip_prefix("```") {
            if fenced {
                out.extend(current.take());
            } else if info.starts_with(lang) && !lang.is_empty() {
                current = Some(String::new());
            }
            fenced = !fenced;
            continue;
        }
        if let Some(block) = &mut current {
            block.push_str(line);
            block.push('\n');
        }
    }
    out
}

#[test]
fn every_toml_block_in_the_docs_is_a_scene_the_schema_accepts() {
    let mut checked = 0;
    for page in pages() {
        let text = std::fs::read_to_string(&page).expect("readable");
        for (i, block) in blocks(&text, "toml").into_iter().enumerate() {
            if let Err(e) = schema_accepts(&block) {
                panic!("{} block {}: {e}\n{block}", page.display(), i + 1);
            }
            checked += 1;
        }
    }
    eprintln!("{checked} TOML blocks in the docs accepted by the scene format");
    assert!(checked >= 8, "only {checked} TOML blocks found");
}

/// Every `$ gmsm …` command of a fenced block in `text`, its comment left off, with the file
/// its stdout goes to (`> FILE`).
fn commands(text: &str) -> Vec<(Vec<String>, Option<String>)> {
    let mut fenced = false;
    let mut out = Vec::new();
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        let Some(command) = line.trim_start().strip_prefix("$ gmsm ").filter(|_| fenced) else { continue };
        let command = command.split(" #").next().unwrap_or("");
        let (command, into) = match command.split_once(" > ") {
            Some((c, file)) => (c, Some(file.trim().to_string())),
            None => (command, None),
        };
        out.push((command.split_whitespace().map(String::from).collect(), into));
    }
    out
}

/// A `run` of a dynamic scene, shortened: its `--t-end` cut to 0.02 s, or one added.
fn shortened(mut args: Vec<String>, dir: &Path) -> Vec<String> {
    if args.first().is_none_or(|a| a != "run") || args.len() < 2 {
        return args;
    }
    let file = dir.join(&args[1]);
    let scene = if file.exists() { file.to_string_lossy().into_owned() } else { args[1].clone() };
    let dynamic = gmsm::load_scene_with(&scene, &[]).is_ok_and(|m| m.analysis.dynamic);
    match args.iter().position(|a| a == "--t-end") {
        Some(i) if i + 1 < args.len() => args[i + 1] = "0.02".into(),
        _ if dynamic => args.extend(["--t-end".into(), "0.02".into()]),
        _ => {}
    }
    args
}

#[test]
fn every_gmsm_command_in_the_docs_runs() {
    let mut ran = 0;
    for (k, page) in pages().into_iter().enumerate() {
        let scratch = std::env::temp_dir().join(format!("gmsm-doc-commands-{}-{k}", std::process::id()));
        std::fs::create_dir_all(&scratch).expect("a scratch directory");
        let text = std::fs::read_to_string(&page).expect("readable");
        // A TOML block headed `# FILE.toml` is the file the page's commands read.
        for block in blocks(&text, "toml") {
            let first = block.lines().next().unwrap_or("").trim();
            if let Some(name) = first.strip_prefix("# ").filter(|n| n.ends_with(".toml") && !n.contains(' '))
            {
                std::fs::write(scratch.join(name), &block).expect("a scene of the page");
            }
        }
        for (args, into) in commands(&text) {
            if args.iter().any(|a| a == "--resume") {
                continue;
            }
            let args = shortened(args, &scratch);
            let out = Command::new(env!("CARGO_BIN_EXE_gmsm")).args(&args).current_dir(&scratch).output();
            let out = out.expect("run gmsm");
            assert!(
                out.status.success(),
                "{}: gmsm {} exited {:?}:\n{}",
                page.display(),
                args.join(" "),
                out.status.code(),
                String::from_utf8_lossy(&out.stderr)
            );
            if let Some(file) = into {
                std::fs::write(scratch.join(file), &out.stdout).expect("the redirected output");
            }
            ran += 1;
        }
        let _ = std::fs::remove_dir_all(&scratch);
    }
    eprintln!("{ran} gmsm commands from the docs ran");
    assert!(ran >= 5, "only {ran} commands found");
}

/// The reference's sections: heading text, then the first cell of each table row under it.
fn reference_rows(text: &str) -> Vec<(String, Vec<String>)> {
    let mut out: Vec<(String, Vec<String>)> = Vec::new();
    for line in text.lines() {
        if let Some(heading) = line.strip_prefix("## ").or_else(|| line.strip_prefix("### ")) {
            out.push((heading.trim().to_string(), Vec::new()));
        } else if let (Some(first), Some((_, rows))) = (line.strip_prefix('|'), out.last_mut()) {
            let cell = first.split('|').next().unwrap_or("").trim();
            // `angle` / `angle_deg` and `name`, `kind`, … are rows of several keys.
            rows.extend(cell.split([',', '/']).map(|c| c.trim().trim_matches('`').to_string()));
        }
    }
    out
}

#[test]
fn the_reference_has_a_row_for_every_key_of_the_schema() {
    let text = std::fs::read_to_string(root().join("docs/reference/scene.md")).expect("the reference");
    let sections = reference_rows(&text);
    let mut missing = Vec::new();
    for (table, keys) in schema_keys() {
        let Some((_, rows)) = sections.iter().find(|(heading, _)| heading.replace('`', "") == table) else {
            missing.push(format!("no section headed `{table}`"));
            continue;
        };
        missing.extend(keys.iter().filter(|k| !rows.contains(k)).map(|k| format!("{table}: {k}")));
    }
    assert!(missing.is_empty(), "docs/reference/scene.md lacks:\n  {}", missing.join("\n  "));
}

#[test]
fn no_reference_cell_is_longer_than_a_sentence_or_two() {
    let dir = root().join("docs/reference");
    for entry in std::fs::read_dir(&dir).expect("docs/reference").filter_map(Result::ok) {
        let text = std::fs::read_to_string(entry.path()).expect("readable");
        for (n, line) in text.lines().enumerate() {
            if !line.starts_with('|') {
                continue;
            }
            for cell in line.split('|') {
                let chars = cell.trim().chars().count();
                assert!(
                    chars <= MAX_CELL,
                    "{}:{}: a cell of {chars} characters (at most {MAX_CELL}; the explanation goes in a guide): {}",
                    entry.path().display(),
                    n + 1,
                    cell.trim()
                );
            }
        }
    }
}

#[test]
fn the_command_line_reference_has_a_row_for_every_flag() {
    let text = std::fs::read_to_string(root().join("docs/reference/cli.md")).expect("the CLI reference");
    for command in ["run", "precision", "modes", "path", "sweep", "check"] {
        let heading = format!("## `gmsm {command}`");
        let section = text.split(&heading).nth(1).unwrap_or_else(|| panic!("no section {heading}"));
        let section = section.split("\n## ").next().unwrap_or("");
        let help = Command::new(env!("CARGO_BIN_EXE_gmsm")).args([command, "--help"]).output().expect("gmsm");
        let help = String::from_utf8_lossy(&help.stdout);
        // The option lines: `  -o, --output <OUTPUT>  …`, the long flag their first `--` word.
        let options = help.lines().filter(|l| l.trim_start().starts_with('-'));
        let flags = options.filter_map(|l| l.split_whitespace().find(|w| w.starts_with("--")));
        for flag in flags.filter(|f| *f != "--help") {
            assert!(
                section.contains(&format!("| `{flag}")) || section.contains(&format!(", {flag}")),
                "{heading} lacks {flag}"
            );
        }
    }
}
