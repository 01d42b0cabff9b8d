//! The docs' `gmsm` commands (issue 31's "a doc can never drift from the code", second part):
//! every `$ gmsm …` line of a fenced block in docs/*.md and the README runs, in a scratch
//! directory, to exit 0; a `run` is cut to `--t-end 0.02` so that the whole list stays cheap.
//! A `--resume` line needs the interrupted run before it, which a shortened run is not:
//! tests/suite/nothing_lost.rs resumes for real.

use std::process::Command;

/// Every `$ gmsm …` command in a fenced block of `text`, its comment left off.
fn commands(text: &str) -> Vec<Vec<String>> {
    let mut fenced = false;
    let mut out = Vec::new();
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        let Some(command) = line.trim_start().strip_prefix("$ gmsm ").filter(|_| fenced) else { continue };
        let command = command.split(" #").next().unwrap_or("");
        out.push(command.split_whitespace().map(String::from).collect());
    }
    out
}

#[test]
fn every_gmsm_command_in_the_docs_runs() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut pages: Vec<std::path::PathBuf> = std::fs::read_dir(root.join("docs"))
        .expect("docs/")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    pages.push(root.join("README.md"));
    pages.sort();
    let scratch = std::env::temp_dir().join(format!("gmsm-doc-commands-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).expect("a scratch directory");
    let mut ran = 0;
    for page in pages {
        for mut args in commands(&std::fs::read_to_string(&page).expect("readable")) {
            if args.iter().any(|a| a == "--resume") {
                continue;
            }
            if args.first().is_some_and(|a| a == "run") {
                match args.iter().position(|a| a == "--t-end") {
                    Some(i) if i + 1 < args.len() => args[i + 1] = "0.02".into(),
                    _ => args.extend(["--t-end".into(), "0.02".into()]),
                }
            }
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
            ran += 1;
        }
    }
    let _ = std::fs::remove_dir_all(&scratch);
    eprintln!("{ran} gmsm commands from the docs ran");
    assert!(ran >= 5, "only {ran} commands found");
}
