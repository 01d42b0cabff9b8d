//! The `gmsm` command line: run, check and list scenes.

use std::process::ExitCode;

use clap::{Parser, Subcommand};
use gmsm::mechanism::accuracy::{AskedRun, run_as_asked, work_precision};
use gmsm::mechanism::builtin;
use gmsm::mechanism::model::{Model, Overrides, Subintervals};
use gmsm::mechanism::modes::natural_modes;
use gmsm::mechanism::observe::{check_column, probe_columns};
use gmsm::mechanism::path::trace_path;
use gmsm::mechanism::progress::TerminalProgress;
use gmsm::mechanism::results;
use gmsm::mechanism::scene::apply_overrides;
use gmsm::mechanism::statics::solve_static;
use gmsm::mechanism::stepping::Simulation;

/// `print!` that survives a closed stdout (`gmsm run … | head`) instead of panicking; see
/// [`stdout_failed`].
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        if let Err(e) = write!(std::io::stdout().lock(), $($arg)*) {
            stdout_failed(e);
        }
    }};
}

/// `println!` with [`say!`]'s handling of a closed stdout.
macro_rules! sayln {
    ($($arg:tt)*) => {
        say!("{}\n", format_args!($($arg)*))
    };
}

/// Highly elastic planar mechanisms by the generalized multiple shooting method.
#[derive(Parser)]
#[command(version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// A scene and the values overridden in it, as every command that reads one takes them.
#[derive(clap::Args)]
struct SceneArg {
    /// Scene file, or the name of a built-in scene (`gmsm scenes` lists them).
    scene: String,
    /// Override a scene value by dotted path, `KEY=VALUE` (repeatable): `links.rod.length=0.45`,
    /// `materials.aluminium.E=3e6`, `joints.J3.mass=0.1` (array tables by their `name`).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
}

impl SceneArg {
    fn load(&self) -> Result<Model, gmsm::mechanism::scene::SceneError> {
        gmsm::load_scene_with(&self.scene, &self.set)
    }
}

#[derive(Subcommand)]
enum Command {
    /// Run a scene (a TOML path or a built-in name) and write its probes and energies.
    Run {
        #[command(flatten)]
        scene: SceneArg,
        /// End time, s (default: the scene's `analysis.t_end`).
        #[arg(long)]
        t_end: Option<f64>,
        /// Time step, s.
        #[arg(long)]
        dt: Option<f64>,
        /// Shooting subintervals N (0 = automatic).
        #[arg(long)]
        subintervals: Option<usize>,
        /// RK4 step d in the arc-length parameter u.
        #[arg(long)]
        step: Option<f64>,
        /// Output file: `.csv` (default `SCENE.csv`) or `.json`.
        #[arg(long, short)]
        output: Option<String>,
        /// No summary and no progress bar.
        #[arg(long, short)]
        quiet: bool,
        /// Skip the error estimate (companion runs with 2dt and with 2d and 2dt, on another thread).
        #[arg(long)]
        no_estimate: bool,
    },
    /// Work-precision report: sweep dt, the RK4 step and N; wall time and error against a fine
    /// reference (dt/4, d/2) for a probe column.
    Precision {
        #[command(flatten)]
        scene: SceneArg,
        /// The column to measure (default: the first probe column).
        #[arg(long)]
        probe: Option<String>,
        /// End time, s (default: the scene's).
        #[arg(long)]
        t_end: Option<f64>,
        /// CSV output path (default: SCENE-precision.csv).
        #[arg(long, short)]
        output: Option<String>,
    },
    /// Natural frequencies and mode shapes about the scene's static equilibrium (its loads,
    /// holds and gravity applied), and how many directions that equilibrium is unstable in.
    Modes {
        #[command(flatten)]
        scene: SceneArg,
        /// How many of the lowest modes.
        #[arg(long, short, default_value_t = 6)]
        count: usize,
        /// Shooting subintervals N of the equilibrium and the modes.
        #[arg(long)]
        subintervals: Option<usize>,
        /// RK4 step d in the arc-length parameter u (the frequencies converge as d⁴).
        #[arg(long)]
        step: Option<f64>,
        /// Output: `.csv` (default `SCENE.modes.csv`, the shapes beside it in
        /// `SCENE.modes.shape.csv`) or `.json`.
        #[arg(long, short)]
        output: Option<String>,
    },
    /// Trace the equilibrium path of a static scene as its load factor goes from `from` to `to`
    /// (its `[path]` table, or 0 to 1), through limit points, with each point's stability.
    Path {
        #[command(flatten)]
        scene: SceneArg,
        /// End value of the load factor (default: the scene's `[path] to`, or 1).
        #[arg(long)]
        to: Option<f64>,
        /// Most points (default: the scene's, or 500).
        #[arg(long)]
        points: Option<usize>,
        /// Output: `.csv` (default `SCENE.path.csv`, the shapes of the start, limit,
        /// bifurcation and end points beside it in `SCENE.path.shape.csv`) or `.json`.
        #[arg(long, short)]
        output: Option<String>,
    },
    /// A design study: run the scene for the cartesian product of `--set` values, in-process on
    /// `--jobs` threads; one CSV row per case (the values, per probe column min/max/final/RMS,
    /// energy drift, Newton statistics, steps, status, message, wall time), in case order.
    Sweep {
        /// Scene file or built-in name.
        scene: String,
        /// A swept value (repeatable): `KEY=V1,V2,...`, `KEY=START:STOP:COUNT` (evenly
        /// spaced), or `KEY=V` (held for every case).
        #[arg(long = "set", value_name = "KEY=VALUES", required = true)]
        set: Vec<String>,
        /// Threads (default: the machine's cores).
        #[arg(long, short)]
        jobs: Option<usize>,
        /// CSV output (default `SCENE.sweep.csv`).
        #[arg(long, short)]
        output: Option<String>,
        /// No progress bar and no summary.
        #[arg(long, short)]
        quiet: bool,
        /// Each case with its error estimate (a `COLUMN.error` column per probe column; about
        /// twice the work of a case).
        #[arg(long)]
        estimate: bool,
    },
    /// Validate a scene and print its links, joints and equation counts.
    Check {
        #[command(flatten)]
        scene: SceneArg,
    },
    /// List the built-in scenes.
    Scenes,
    /// Print the TOML of a built-in scene, to copy and edit.
    Show {
        /// Built-in scene name.
        name: String,
    },
}

fn main() -> ExitCode {
    match Cli::parse().command {
        Command::Run { scene, t_end, dt, subintervals, step, output, quiet, no_estimate } => run(
            &scene,
            Overrides { t_end, dt, subintervals: subintervals.map(count_or_auto), step },
            output,
            quiet,
            !no_estimate,
        ),
        Command::Check { scene } => check(&scene),
        Command::Sweep { scene, set, jobs, output, quiet, estimate } => {
            sweep(&scene, &set, SweepOptions { jobs, output, quiet, estimate })
        }
        Command::Path { scene, to, points, output } => path(&scene, to, points, output),
        Command::Modes { scene, count, subintervals, step, output } => {
            let subintervals = subintervals.map(count_or_auto);
            modes(&scene, count, Overrides { subintervals, step, ..Default::default() }, output)
        }
        Command::Precision { scene, probe, t_end, output } => precision(&scene, probe, t_end, output),
        Command::Scenes => {
            for name in builtin::names() {
                let description = builtin::load(name).map(|m| m.description).unwrap_or_default();
                sayln!("{name:<22} {description}");
            }
            ExitCode::SUCCESS
        }
        Command::Show { name } => match builtin::text(&name) {
            Some(text) => {
                say!("{text}");
                ExitCode::SUCCESS
            }
            None => input_error(builtin::not_found(&name)),
        },
    }
}

/// Exit code 2: bad input; 1: the solver stopped early (what was computed is written).
fn run(
    scene: &SceneArg,
    overrides: Overrides,
    output: Option<String>,
    quiet: bool,
    estimate: bool,
) -> ExitCode {
    let mut model = match scene.load() {
        Ok(m) => m,
        Err(e) => return input_error(e),
    };
    if let Err(e) = apply_overrides(&mut model, &overrides, "command line") {
        return input_error(e);
    }
    let output = output.unwrap_or_else(|| format!("{}.csv", model.name));
    if !quiet {
        say!("{}", gmsm::warnings(&model));
    }
    if !model.analysis.dynamic {
        return match solve_static(&model) {
            Ok(r) => {
                if !quiet {
                    say!("{}", gmsm::static_summary(&model.name, &r));
                }
                match results::write_static(&r, &output) {
                    Ok(paths) => {
                        if !quiet {
                            paths.iter().for_each(|p| sayln!("  wrote {p}"));
                        }
                        ExitCode::SUCCESS
                    }
                    Err(e) => {
                        eprintln!("error: cannot write {output}: {e}");
                        ExitCode::from(2)
                    }
                }
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(1)
            }
        };
    }
    run_dynamic(model, &output, quiet, estimate)
}

/// A dynamic run: as given, or (`analysis.tolerance`) at the steps that meet the tolerance.
fn run_dynamic(model: Model, output: &str, quiet: bool, estimate: bool) -> ExitCode {
    let name = model.name.clone();
    let mut progress = TerminalProgress::new(!quiet);
    let observe = |s: &Simulation, t_end: f64| progress.update(s.t(), t_end);
    if model.analysis.tolerance.is_some() && !estimate && !quiet {
        sayln!("  note: --no-estimate is ignored: a run to analysis.tolerance steers by its estimate");
    }
    if model.analysis.extrapolate.is_on() && !estimate && !quiet {
        sayln!("  note: --no-estimate is ignored: analysis.extrapolate needs the estimate's companion runs");
    }
    let mut sim = match Simulation::new(model) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    };
    let AskedRun { outcome, estimate: errors, tolerance: target } =
        run_as_asked(&mut sim, None, estimate, observe);
    let dt = sim.dt();
    progress.finish();
    let (res, failure) = match outcome {
        Ok(r) => (r, None),
        Err(f) => (f.partial.clone(), Some(f)),
    };
    let t = res.rows.last().map_or(0.0, |r| r[0]);
    if !quiet {
        say!("{}", gmsm::summary(&name, dt, t, &res));
        if let Some(e) = &errors {
            say!("{}", gmsm::error_summary(e));
        }
        if let Some(r) = &target {
            sayln!("  {}", r.line());
        }
    }
    let text = results::run_text(&res, output, errors.as_ref(), target.as_ref());
    let written = write_or_fail(output, &text, quiet);
    match failure {
        Some(f) => {
            eprintln!("error: {}", f.error);
            eprintln!(
                "stopped at t = {t:.6} s after {} steps; {output} holds everything up to there",
                res.stats.steps
            );
            ExitCode::from(1)
        }
        None => written,
    }
}

fn write_or_fail(path: &str, text: &str, quiet: bool) -> ExitCode {
    match std::fs::write(path, text) {
        Ok(()) => {
            if !quiet {
                sayln!("  wrote {path}");
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: cannot write {path}: {e}");
            ExitCode::from(2)
        }
    }
}

/// Exit code 2: bad input; 1: the first equilibrium was not found (a path that stops later
/// writes what it traced and says why).
fn path(scene: &SceneArg, to: Option<f64>, points: Option<usize>, output: Option<String>) -> ExitCode {
    let model = match scene.load() {
        Ok(m) => m,
        Err(e) => return input_error(e),
    };
    let mut settings = model.path.clone().unwrap_or_default();
    if let Some(to) = to {
        settings.to = to;
    }
    if let Some(n) = points {
        settings.max_points = n;
    }
    let settings = match settings.checked() {
        Ok(s) => s,
        Err(e) => return input_error(gmsm::mechanism::scene::SceneError::setting("command line", e)),
    };
    say!("{}", gmsm::warnings(&model));
    let output = output.unwrap_or_else(|| format!("{}.path.csv", model.name));
    report(trace_path(&model, &settings), gmsm::path_summary, results::write_path, &output)
}

/// Exit code 2: bad input; 1: the equilibrium or a frequency was not found.
fn modes(scene: &SceneArg, count: usize, overrides: Overrides, output: Option<String>) -> ExitCode {
    let mut model = match scene.load() {
        Ok(m) => m,
        Err(e) => return input_error(e),
    };
    if let Err(e) = apply_overrides(&mut model, &overrides, "command line") {
        return input_error(e);
    }
    say!("{}", gmsm::warnings(&model));
    let output = output.unwrap_or_else(|| format!("{}.modes.csv", model.name));
    report(natural_modes(&model, count), gmsm::modes_summary, results::write_modes, &output)
}

/// Prints an analysis' summary and writes it to `output` (exit 2 when that fails), or prints
/// its error (exit 1).
fn report<R, E: std::fmt::Display>(
    outcome: Result<R, E>,
    summary: fn(&R) -> String,
    write: fn(&R, &str) -> std::io::Result<Vec<String>>,
    output: &str,
) -> ExitCode {
    let r = match outcome {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    };
    say!("{}", summary(&r));
    match write(&r, output) {
        Ok(paths) => {
            paths.iter().for_each(|p| sayln!("  wrote {p}"));
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: cannot write {output}: {e}");
            ExitCode::from(2)
        }
    }
}

/// `--subintervals N`: 0 is automatic.
fn count_or_auto(n: usize) -> Subintervals {
    if n == 0 { Subintervals::Auto } else { Subintervals::Count(n) }
}

fn input_error(e: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {e}");
    ExitCode::from(2)
}

fn precision(
    scene: &SceneArg,
    probe: Option<String>,
    t_end: Option<f64>,
    output: Option<String>,
) -> ExitCode {
    let model = match scene.load() {
        Ok(m) => m,
        Err(e) => return input_error(e),
    };
    let Some(column) = probe.or_else(|| probe_columns(&model).into_iter().next()) else {
        return input_error("the scene has no probes; give --probe energy.total or add a [[probes]] table");
    };
    if let Err(e) = check_column(&model, &column) {
        return input_error(format!("--probe: {e}"));
    }
    if model.analysis.extrapolate.is_on() {
        sayln!("  note: analysis.extrapolate is not applied here: the report measures plain runs");
    }
    match work_precision(&model, &column, t_end) {
        Ok(report) => {
            say!("{}", report.table());
            let path = output.unwrap_or_else(|| format!("{}-precision.csv", model.name));
            write_or_fail(&path, &report.to_csv(), false)
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}

/// Exit code 2: bad input (a path that names nothing fails before any case runs); 1: some
/// case failed (its row says why; the others ran).
/// `gmsm sweep`'s flags besides the scene and the axes.
struct SweepOptions {
    jobs: Option<usize>,
    output: Option<String>,
    quiet: bool,
    estimate: bool,
}

fn sweep(scene: &str, set: &[String], options: SweepOptions) -> ExitCode {
    use rayon::prelude::*;
    let SweepOptions { jobs, output, quiet, estimate } = options;
    let axes: Result<Vec<_>, _> = set.iter().map(|a| gmsm::sweep::parse_axis(a)).collect();
    let axes = match axes {
        Ok(a) => a,
        Err(e) => return input_error(format!("--set {e}")),
    };
    let cases = gmsm::sweep::cases(&axes);
    // Every value of every axis loads, beside the other axes' first values (a bad path or value
    // fails here, not in every case; a key that needs another, as `tolerance_on` needs
    // `tolerance`, is checked with it).
    let first: Vec<String> =
        axes.iter().map(|a| format!("{}={}", a.path, a.values.first().map_or("", String::as_str))).collect();
    for (i, axis) in axes.iter().enumerate() {
        for v in &axis.values {
            let mut case = first.clone();
            case[i] = format!("{}={v}", axis.path);
            if let Err(e) = gmsm::load_scene_with(scene, &case) {
                return input_error(e);
            }
        }
    }
    let threads = jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let pool = match rayon::ThreadPoolBuilder::new().num_threads(threads.max(1)).build() {
        Ok(p) => p,
        Err(e) => return input_error(format!("--jobs {threads}: {e}")),
    };
    let bar = if quiet {
        indicatif::ProgressBar::hidden()
    } else {
        indicatif::ProgressBar::new(cases.len() as u64)
    };
    let start = std::time::Instant::now();
    let rows: Vec<_> = pool.install(|| {
        cases
            .par_iter()
            .map(|case| {
                let row = gmsm::sweep::run_case(scene, case, estimate);
                bar.inc(1);
                row
            })
            .collect()
    });
    bar.finish_and_clear();
    let wall = start.elapsed().as_secs_f64();
    let name = scene.rsplit('/').next().unwrap_or(scene).trim_end_matches(".toml");
    let path = output.unwrap_or_else(|| format!("{name}.sweep.csv"));
    if let Err(e) = std::fs::write(&path, gmsm::sweep::to_csv(&rows)) {
        return input_error(format!("cannot write {path}: {e}"));
    }
    let failed = rows.iter().filter(|r| r.status != "ok").count();
    if !quiet {
        sayln!(
            "{name}: {} cases on {threads} threads in {wall:.2} s ({:.2} cases/s), {failed} failed",
            rows.len(),
            rows.len() as f64 / wall
        );
        for r in rows.iter().filter(|r| r.status != "ok").take(5) {
            sayln!("  failed: {}: {}", r.case.join(" "), r.message);
        }
        sayln!("  wrote {path}");
    }
    if failed > 0 { ExitCode::from(1) } else { ExitCode::SUCCESS }
}

fn check(scene: &SceneArg) -> ExitCode {
    let model = match scene.load() {
        Ok(m) => m,
        Err(e) => return input_error(e),
    };
    say!("{}", gmsm::check::report(&model));
    ExitCode::SUCCESS
}

/// A reader that stopped reading (a pipe into `head`) is not an error of the run: the rest of
/// the output is dropped and the run still writes its files and returns its exit code. Any
/// other write error is reported once on stderr.
fn stdout_failed(e: std::io::Error) {
    static REPORTED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);
    if e.kind() != std::io::ErrorKind::BrokenPipe
        && !REPORTED.swap(true, std::sync::atomic::Ordering::Relaxed)
    {
        eprintln!("error: cannot write to standard output: {e}");
    }
}
