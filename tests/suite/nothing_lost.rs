//! Nothing lost: a run or a sweep stopped by a signal keeps what it computed, says so in its
//! output's last line and exits 128 + the signal; an interrupted sweep resumes where it stopped.

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use crate::cli::{gmsm, tmp};
use crate::common::csv_lines;

/// SIGINT and SIGTERM stop a run after its current step: exit 130 and 143, and the output holds
/// every step computed, ending with a line that says so. SIGKILL cannot be caught: the rows
/// streamed so far are in the temporary file beside the output, which is never half written.
#[cfg(unix)]
#[test]
fn an_interrupted_run_keeps_its_rows_and_says_so() {
    for (name, code) in [("INT", 130), ("TERM", 143)] {
        let csv = tmp(&format!("interrupted_{name}.csv"));
        let child = long_run_with_rows(&csv, 100);
        signal(&child, name);
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "{err}");
        assert!(err.contains("holds everything up to there"), "{err}");
        let text = std::fs::read_to_string(&csv).unwrap();
        let rows = csv_lines(&text);
        assert!(rows.len() > 100, "{} rows", rows.len());
        assert!(rows[1..].iter().all(|r| r.split(',').all(|v| v.parse::<f64>().is_ok())), "every row whole");
        let last = text.lines().last().unwrap();
        assert!(last.starts_with(&format!("# gmsm: interrupted by SIG{name}")), "{last}");
    }
    let csv = tmp("killed.csv");
    let mut child = long_run_with_rows(&csv, 100);
    signal(&child, "KILL");
    let _ = child.wait();
    assert!(!std::path::Path::new(&csv).exists(), "the output is never half written");
}

/// A sweep stopped by SIGINT writes the cases finished (ending with a line that says how many
/// remain) and keeps its journal; `--resume` runs only the others, and the table is the
/// uninterrupted sweep's (but for wall times). Resuming another sweep is refused, and a new
/// sweep never overwrites an unfinished one's journal.
#[cfg(unix)]
#[test]
fn an_interrupted_sweep_keeps_its_rows_and_resumes_to_the_same_table() {
    let axis = ["--set", "materials.aluminium.E=50e9:90e9:24", "--set", "analysis.t_end=1.5"];
    let csv = tmp("interrupted_sweep.csv");
    let journal = format!("{csv}.journal");
    let _ = std::fs::remove_file(&journal);
    let sweep = |extra: &[&str]| {
        let mut args = vec!["sweep", "slider_crank", "-j", "1", "-q", "-o", &csv];
        args.extend(axis);
        args.extend(extra);
        args.iter().map(|s| s.to_string()).collect::<Vec<_>>()
    };
    let child = spawn(&sweep(&[]));
    wait_for_lines(
        &child,
        |name| name == "interrupted_sweep.csv.journal",
        Path::new(&csv).parent().unwrap(),
        4,
    );
    signal(&child, "INT");
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{err}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let done = csv_lines(&text).len() - 1;
    assert!((3..24).contains(&done), "{done} cases\n{err}");
    let last = text.lines().last().unwrap();
    assert!(last.contains(&format!("interrupted by SIGINT (Ctrl-C) after {done} of 24 cases")), "{last}");
    assert!(Path::new(&journal).exists(), "the journal stays for --resume");

    let again = gmsm(&sweep(&[]).iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("add --resume"), "never overwritten");
    let mut other = sweep(&["--resume"]);
    other[8] = "materials.aluminium.E=50e9:90e9:25".into();
    let other = gmsm(&other.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(other.status.code(), Some(2));
    let says = String::from_utf8_lossy(&other.stderr);
    assert!(says.contains("another sweep (the --set values differ)"), "{says}");

    let resumed = gmsm(&sweep(&["--resume"]).iter().map(String::as_str).collect::<Vec<_>>());
    assert!(resumed.status.success(), "{}", String::from_utf8_lossy(&resumed.stderr));
    assert!(!Path::new(&journal).exists(), "a finished sweep needs no journal");
    let whole = tmp("uninterrupted_sweep.csv");
    let mut args = sweep(&[]);
    args[6].clone_from(&whole);
    assert!(gmsm(&args.iter().map(String::as_str).collect::<Vec<_>>()).status.success());
    let without_wall_time = |path: &str| -> Vec<String> {
        let text = std::fs::read_to_string(path).unwrap();
        csv_lines(&text).iter().map(|l| l.rsplit_once(',').unwrap().0.to_string()).collect()
    };
    assert_eq!(without_wall_time(&csv), without_wall_time(&whole));
}

fn spawn(args: &[String]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_gmsm"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run gmsm")
}

/// Waits until a file of `dir` whose name `matches` holds at least `lines` lines (the child
/// killed after 60 s without).
fn wait_for_lines(child: &Child, matches: impl Fn(&str) -> bool, dir: &Path, lines: usize) {
    let start = Instant::now();
    loop {
        let file =
            std::fs::read_dir(dir).unwrap().flatten().find(|e| matches(&e.file_name().to_string_lossy()));
        let count = file.map_or(0, |e| std::fs::read_to_string(e.path()).unwrap_or_default().lines().count());
        if count >= lines {
            return;
        }
        if start.elapsed() > Duration::from_secs(60) {
            signal(child, "KILL");
            panic!("fewer than {lines} lines after 60 s");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// A long run in the background writing `csv`, once the temporary file beside it holds at
/// least `rows` lines.
#[cfg(unix)]
fn long_run_with_rows(csv: &str, rows: usize) -> Child {
    let args = ["run", "four_bar", "--t-end", "600", "--no-estimate", "-q", "-o", csv];
    let child = spawn(&args.map(String::from));
    let path = Path::new(csv);
    let name = path.file_name().unwrap().to_string_lossy().to_string();
    let partial = |n: &str| n.starts_with(&format!(".{name}.")) && n.ends_with(".partial");
    wait_for_lines(&child, partial, path.parent().unwrap(), rows);
    child
}

#[cfg(unix)]
fn signal(child: &Child, name: &str) {
    let ok = Command::new("kill").args([&format!("-{name}"), &child.id().to_string()]).status().unwrap();
    assert!(ok.success());
}
