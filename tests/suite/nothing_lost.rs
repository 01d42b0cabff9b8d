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

/// A run interrupted by SIGINT leaves a checkpoint beside its output; `--resume` goes on from
/// it, and the output is then the uninterrupted run's byte for byte (its error estimate and
/// its summary line included) and the checkpoint goes. A checkpoint of other settings, or a
/// file that is none, is refused with exit 2 before anything runs.
#[cfg(unix)]
#[test]
fn an_interrupted_run_resumes_to_the_uninterrupted_output() {
    let csv = tmp("resumed.csv");
    let checkpoint = format!("{csv}.checkpoint");
    let child = run_with_rows(&["--t-end", "4", "-o", &csv], 50);
    signal(&child, "INT");
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{err}");
    assert!(err.contains(&format!("`--resume {checkpoint}` goes on from there")), "{err}");

    let other = gmsm(&[
        "run",
        "four_bar",
        "--t-end",
        "4",
        "--dt",
        "0.004",
        "-q",
        "-o",
        &csv,
        "--resume",
        &checkpoint,
    ]);
    assert_eq!(other.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&other.stderr).contains("another scene or other settings"));
    let garbage = tmp("garbage.checkpoint");
    std::fs::write(&garbage, "t,x\n0,1\n").unwrap();
    let none = gmsm(&["run", "four_bar", "-q", "-o", &tmp("never.csv"), "--resume", &garbage]);
    assert_eq!(none.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&none.stderr).contains("not a gmsm checkpoint"));

    let resumed = gmsm(&["run", "four_bar", "--t-end", "4", "-q", "-o", &csv, "--resume", &checkpoint]);
    assert!(resumed.status.success(), "{}", String::from_utf8_lossy(&resumed.stderr));
    assert!(!Path::new(&checkpoint).exists(), "a finished run needs no checkpoint");
    let whole = tmp("not_resumed.csv");
    assert!(gmsm(&["run", "four_bar", "--t-end", "4", "-q", "-o", &whole]).status.success());
    let (a, b) = (std::fs::read_to_string(&csv).unwrap(), std::fs::read_to_string(&whole).unwrap());
    assert!(a == b, "the resumed output differs from the uninterrupted one");
}

/// A run killed outright (SIGKILL: nothing to catch) still has the checkpoint it wrote last
/// (`--checkpoint-every`), and `--resume` goes on from it to the uninterrupted output.
#[cfg(unix)]
#[test]
fn a_killed_run_resumes_from_its_last_periodic_checkpoint() {
    let csv = tmp("killed_resumed.csv");
    let checkpoint = format!("{csv}.checkpoint");
    let _ = std::fs::remove_file(&checkpoint);
    let args = ["--t-end", "6", "--no-estimate", "--checkpoint-every", "0.2", "-o", &csv];
    let child = run_with_rows(&args, 20);
    let start = Instant::now();
    while !Path::new(&checkpoint).exists() {
        assert!(start.elapsed() < Duration::from_secs(60), "no checkpoint after 60 s");
        std::thread::sleep(Duration::from_millis(20));
    }
    signal(&child, "KILL");
    let _ = child.wait_with_output();
    assert!(!Path::new(&csv).exists(), "the output is never half written");
    let resumed = gmsm(&[
        "run",
        "four_bar",
        "-q",
        "--t-end",
        "6",
        "--no-estimate",
        "-o",
        &csv,
        "--resume",
        &checkpoint,
    ]);
    assert!(resumed.status.success(), "{}", String::from_utf8_lossy(&resumed.stderr));
    let whole = tmp("never_killed.csv");
    assert!(gmsm(&["run", "four_bar", "-q", "--t-end", "6", "--no-estimate", "-o", &whole]).status.success());
    assert!(std::fs::read(&csv).unwrap() == std::fs::read(&whole).unwrap(), "the resumed output differs");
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
    run_with_rows(&["--t-end", "600", "--no-estimate", "-o", csv], rows)
}

/// `gmsm run four_bar -q ARGS` in the background (`-o` among them), once the temporary file
/// beside its output holds at least `rows` lines.
#[cfg(unix)]
fn run_with_rows(args: &[&str], rows: usize) -> Child {
    let csv = args[args.iter().position(|a| *a == "-o").expect("-o") + 1];
    let args: Vec<String> = ["run", "four_bar", "-q"].iter().chain(args).map(|s| s.to_string()).collect();
    let child = spawn(&args);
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

/// A run resumed from a checkpoint (written to bytes and read back) records the rows of the
/// run that never stopped, bit for bit, with the same statistics: a release with its sub-steps
/// (the four-bar), Newmark (the slider crank), axial stretch (the very flexible pendulum). A
/// checkpoint of another scene is refused; only the end time may change.
#[test]
fn a_resumed_run_records_the_uninterrupted_rows_bit_for_bit() {
    use gmsm_mechanism::stepping::{Checkpoint, Simulation};
    for (name, t_stop, t_end) in
        [("four_bar", 0.003, 0.02), ("slider_crank", 0.4, 0.8), ("very_flexible_pendulum", 0.05, 0.1)]
    {
        let model = crate::common::scene(name, None, None);
        let whole = Simulation::new(model.clone()).unwrap().run(Some(t_end)).unwrap();
        let mut first = Simulation::new(model.clone()).unwrap();
        let part = first.run(Some(t_stop)).unwrap();
        let bytes = first.checkpoint_with(&part).to_bytes();
        let checkpoint = Checkpoint::from_bytes(&bytes, "test").unwrap();
        assert_eq!(checkpoint.t(), part.rows.last().unwrap()[0]);
        let mut resumed = Simulation::resume(model.clone(), checkpoint).unwrap();
        let rest = resumed.run(Some(t_end)).unwrap();
        assert_eq!(rest.columns, whole.columns);
        assert_eq!(rest.rows.len(), whole.rows.len(), "{name}");
        for (a, b) in rest.rows.iter().zip(&whole.rows) {
            let same = a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits());
            assert!(same, "{name}: t = {}: {a:?} vs {b:?}", b[0]);
        }
        let (r, w) = (&rest.stats, &whole.stats);
        assert_eq!(
            (r.steps, r.newton_iterations, r.rhs_evaluations),
            (w.steps, w.newton_iterations, w.rhs_evaluations)
        );

        let mut other = model.clone();
        other.analysis.dt *= 0.5;
        let refused =
            Simulation::resume(other, Checkpoint::from_bytes(&bytes, "test").unwrap()).err().unwrap();
        assert!(refused.to_string().contains("another scene or other settings"), "{refused}");
    }
    let cut = Checkpoint::from_bytes(b"\x93garbage", "cp.bin").unwrap_err().to_string();
    assert!(cut.starts_with("cp.bin: not a gmsm checkpoint"), "{cut}");
}

/// Legal input taken to where the work would crash, hang or take the machine's memory is
/// refused before any work (exit 2), with the figure and the key that lowers it; misleading
/// messages say what happened.
#[test]
fn absurd_input_is_refused_at_once_and_says_what_to_change() {
    let refused = |args: &[&str], says: &str| {
        let start = Instant::now();
        let out = gmsm(args);
        let err = String::from_utf8_lossy(&out.stderr).to_string();
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
        assert!(start.elapsed() < Duration::from_secs(20), "{args:?} took {:?}", start.elapsed());
    };
    let out = tmp("absurd.csv");
    refused(&["run", "four_bar", "--dt", "5e-324", "-o", &out], "below the smallest time step, 1e-12 s");
    refused(&["run", "four_bar", "--dt", "1e-11", "-o", &out], "give dt = 2.0e-9 s or more");
    refused(&["precision", "four_bar", "--t-end", "NaN", "-o", &out], "t_end");
    refused(
        &["sweep", "four_bar", "--set", "analysis.dt=1:2:1000000000000", "-o", &out],
        "more than a sweep's",
    );
    let axis = "analysis.step=0.01:0.02:1000";
    refused(
        &["sweep", "four_bar", "--set", axis, "--set", axis, "--set", axis, "-o", &out],
        "1000 x 1000 x 1000",
    );
    refused(&["check", &std::env::temp_dir().display().to_string()], "it is a directory");
    if gmsm_mechanism::limits::memory_available().is_some_and(|free| free < 3e10) {
        refused(&["run", "four_bar", "--step", "1e-6", "-o", &out], "analysis.step = 1e-6");
    }
    assert!(!Path::new(&out).exists(), "nothing ran, nothing written");

    // A name that would break the CSV header is refused where it is written.
    let text = String::from_utf8(gmsm(&["show", "slider_crank"]).stdout).unwrap();
    let evil = tmp("evil.toml");
    std::fs::write(&evil, text.replace("name = \"slider\"", "name = \"tip,evil\"")).unwrap();
    refused(&["check", &evil], "[probes[0] \"tip,evil\"] name");

    // Too many modes: those found are written, and the failure of the next is said (exit 1).
    let modes = tmp("twenty.modes.csv");
    let out = gmsm(&["modes", "cantilever", "--count", "20", "-o", &modes]);
    let err = String::from_utf8_lossy(&out.stderr);
    if !out.status.success() {
        assert_eq!(out.status.code(), Some(1), "{err}");
        assert!(err.contains("lowest of the 20 modes asked"), "{err}");
    }
    assert!(csv_lines(&std::fs::read_to_string(&modes).unwrap()).len() > 10);
}

/// The default output is named by the scene file, in the working folder: a shared scene whose
/// `[scene] name` is a path cannot write outside it.
#[test]
fn the_default_output_stays_in_the_working_folder() {
    let dir = std::env::temp_dir().join(format!("gmsm-default-output-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("work")).unwrap();
    let text = String::from_utf8(gmsm(&["show", "slider_crank"]).stdout).unwrap();
    let scene = dir.join("shared.toml");
    std::fs::write(&scene, text.replace("name = \"slider_crank\"", "name = \"../escaped\"")).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_gmsm"))
        .args(["run", &scene.display().to_string(), "--t-end", "0.02", "-q"])
        .current_dir(dir.join("work"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(dir.join("work/shared.csv").exists());
    assert!(!dir.join("escaped.csv").exists());
}

/// An input that is not a number part way through the run (an expression undefined there)
/// stops the run before that step with a message naming the input, not the integrator; the
/// rows before are kept.
#[test]
fn an_input_that_turns_nan_is_named() {
    let text = String::from_utf8(gmsm(&["show", "robot_arm_payload"]).stdout).unwrap();
    let scene = tmp("nan_input.toml");
    let edited =
        text.replace("value = \"0.5 * sin(2 * pi * t) * (t < 1)\"", "value = \"0.5 * sqrt(0.1 - t)\"");
    assert_ne!(edited, text);
    std::fs::write(&scene, edited).unwrap();
    let csv = tmp("nan_input.csv");
    let out = gmsm(&["run", &scene, "--t-end", "0.3", "-q", "-o", &csv]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("input \"torque\" is NaN at t = 0.1") && !err.contains("generalized_alpha"),
        "{err}"
    );
    assert!(csv_lines(&std::fs::read_to_string(&csv).unwrap()).len() > 40);
}

/// A write that fails part way (here the file-size limit, as a full disk would) leaves the
/// previous output as it was and no temporary beside it, and the message says so; stderr on a
/// full device is no panic.
#[cfg(unix)]
#[test]
fn a_write_that_fails_part_way_leaves_the_previous_output() {
    let dir = Path::new(&tmp("file-size-limit")).to_path_buf();
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("out.csv");
    std::fs::write(&out, "previous content\n").unwrap();
    // One kilobyte: the four-bar's rows pass it in the first tenth of a second.
    let script = format!(
        "ulimit -f 1; exec '{}' run four_bar --t-end 0.1 -o '{}'",
        env!("CARGO_BIN_EXE_gmsm"),
        out.display()
    );
    let run = Command::new("sh").args(["-c", &script]).output().unwrap();
    let err = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{err}");
    assert!(err.contains("File too large") && err.contains("previous content is untouched"), "{err}");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "previous content\n");
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(left.len(), 1, "left beside the output: {left:?}");
    let full = std::fs::File::create("/dev/full");
    if let Ok(full) = full {
        let status = Command::new(env!("CARGO_BIN_EXE_gmsm"))
            .args(["check", "four_bar"])
            .stderr(full)
            .status()
            .unwrap();
        assert!(matches!(status.code(), Some(0..=2)), "{status:?}");
    }
}
