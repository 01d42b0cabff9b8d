//! A deterministic fuzzer of the command line: short commands of every kind, their values
//! replaced by extreme or malformed ones (NaN, 5e-324, 1e300, negative counts, text), flags
//! added (`--dt`, `--step`, `--subintervals`, `--set`, `--jobs`, `--resume`, `-o`), dropped and
//! repeated, and the scene replaced by paths that are no scene. Every outcome must be an exit
//! 0, 1 or 2 within the time bound: never a panic (101), an abort or a signal, and never a hang.
//!
//! The suite runs 120 commands; `GMSM_CLI_FUZZ_ROUNDS=100000` a campaign, `GMSM_CLI_FUZZ_SEED=K`
//! another sequence.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// A command that has not finished by then hangs.
const BOUND: Duration = Duration::from_secs(60);

/// The commands mutated: each short when run as given.
const BASES: &[&[&str]] = &[
    &["run", "slider_crank", "--t-end", "0.05", "-q"],
    &["run", "slider_crank", "--t-end", "0.05", "--no-estimate", "-q"],
    &["run", "cantilever"],
    &["modes", "cantilever", "--count", "3"],
    &["path", "cantilever", "--to", "0.5"],
    &[
        "sweep",
        "slider_crank",
        "--set",
        "analysis.t_end=0.02",
        "--set",
        "materials.aluminium.E=5e10,7e10",
        "-j",
        "1",
        "-q",
    ],
    &["check", "four_bar"],
    &["show", "four_bar"],
];

/// Values a user or an attacker might give anywhere.
const VALUES: &[&str] = &[
    "NaN",
    "inf",
    "-inf",
    "-1",
    "0",
    "1",
    "2",
    "0.5",
    "1e-300",
    "5e-324",
    "1e300",
    "1e",
    "abc",
    "",
    "0x10",
    "99999999999999999999999",
    "-0",
    "1,2",
    "1:2:3",
    "[1, 2]",
    "\"text\"",
    "{ a = 1 }",
    "true",
];

/// Dotted paths for `--set`: real ones and others.
const PATHS: &[&str] = &[
    "analysis.dt",
    "analysis.t_end",
    "analysis.step",
    "analysis.subintervals",
    "analysis.tolerance",
    "analysis.extrapolate",
    "analysis.energy_guard",
    "materials.aluminium.E",
    "materials.aluminium.rho",
    "links.crank.length",
    "links.rod.damping",
    "joints.J2.mass",
    "probes",
    "links.nosuch.length",
    "a.b.c",
    "",
    "analysis",
    "analysis.kind",
];

/// What a scene argument might be instead of a scene.
const SCENES: &[&str] =
    &["nosuch", "builtin:nosuch", "builtin:four_bar", ".", "/", "/dev/null", "scene.toml"];

/// Output paths that are no good, and odd ones that are.
const OUTPUTS: &[&str] = &["", "/", ".", "nodir/x.csv", "x.json", "a\nb.csv", "-", "x.csv/", "y.csv"];

fn rounds() -> usize {
    std::env::var("GMSM_CLI_FUZZ_ROUNDS").ok().and_then(|s| s.parse().ok()).unwrap_or(120)
}

fn seed() -> u64 {
    std::env::var("GMSM_CLI_FUZZ_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(0)
}

/// One mutated command line from the generator `next` (`next(n)` in `0..n`).
fn mutated(next: &mut impl FnMut(usize) -> usize) -> Vec<String> {
    let mut args: Vec<String> = BASES[next(BASES.len())].iter().map(|s| s.to_string()).collect();
    let pick = |pool: &[&str], next: &mut dyn FnMut(usize) -> usize| pool[next(pool.len())].to_string();
    for _ in 0..1 + next(3) {
        match next(9) {
            // A value replaced (never the command itself).
            0 | 1 if args.len() > 2 => {
                let i = 2 + next(args.len() - 2);
                args[i] = pick(VALUES, next);
            }
            2 => {
                let flag = [
                    "--dt",
                    "--step",
                    "--subintervals",
                    "--t-end",
                    "--checkpoint-every",
                    "--jobs",
                    "--count",
                    "--to",
                    "--points",
                ][next(9)];
                args.extend([flag.to_string(), pick(VALUES, next)]);
            }
            3 => {
                let (path, value) = (pick(PATHS, next), pick(VALUES, next));
                args.extend(["--set".to_string(), format!("{path}={value}")]);
            }
            4 => args.extend(["-o".to_string(), pick(OUTPUTS, next)]),
            5 => args.extend(["--resume".to_string(), pick(SCENES, next)]),
            6 if args.len() > 1 => args[1] = pick(SCENES, next),
            7 if args.len() > 2 => {
                let i = 2 + next(args.len() - 2);
                args.remove(i);
            }
            _ if args.len() > 2 => {
                let i = 2 + next(args.len() - 2);
                let a = args[i].clone();
                args.insert(i, a);
            }
            _ => {}
        }
    }
    args
}

#[test]
fn fuzzed_command_lines_never_panic_or_hang() {
    let dir = std::env::temp_dir().join(format!("gmsm-cli-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // A scene file where the fuzzer names one.
    let text =
        Command::new(env!("CARGO_BIN_EXE_gmsm")).args(["show", "slider_crank"]).output().unwrap().stdout;
    std::fs::write(dir.join("scene.toml"), text).unwrap();
    let mut state: u64 = (0x2545_f491_4f6c_dd1d ^ seed().wrapping_mul(0x9e37_79b9_7f4a_7c15)) | 1;
    let mut next = move |n: usize| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state % n.max(1) as u64) as usize
    };
    let mut codes = [0usize; 3];
    for _ in 0..rounds() {
        let args = mutated(&mut next);
        let start = Instant::now();
        let mut child = Command::new(env!("CARGO_BIN_EXE_gmsm"))
            .args(&args)
            .current_dir(&dir)
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("run gmsm");
        let status = loop {
            if let Some(status) = child.try_wait().unwrap() {
                break status;
            }
            if start.elapsed() > BOUND {
                let _ = child.kill();
                let _ = child.wait();
                panic!("gmsm {args:?} did not finish in {BOUND:?}");
            }
            std::thread::sleep(Duration::from_millis(5));
        };
        let mut err = String::new();
        std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut err).unwrap();
        match status.code() {
            Some(c @ 0..=2) => codes[c as usize] += 1,
            other => panic!("gmsm {args:?} ended with {other:?} ({status}):\n{err}"),
        }
        assert!(!err.contains("panicked"), "gmsm {args:?} panicked:\n{err}");
    }
    let _ = std::fs::remove_dir_all(Path::new(&dir));
    eprintln!(
        "CLI fuzz (seed {}): {} commands, exit 0/1/2: {:?}, no panic, no hang",
        seed(),
        rounds(),
        codes
    );
}
