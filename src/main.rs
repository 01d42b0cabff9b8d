//! The `gmsm` command line: run, check and list scenes.

use std::process::ExitCode;

use clap::{Parser, Subcommand};
use gmsm::mechanism::accuracy::{AskedRun, PrecisionError, run_as_asked, work_precision};
use gmsm::mechanism::builtin;
use gmsm::mechanism::error::SimError;
use gmsm::mechanism::interrupt;
use gmsm::mechanism::model::{Model, Overrides, Subintervals};
use gmsm::mechanism::modes::natural_modes;
use gmsm::mechanism::observe::{check_column, probe_columns};
use gmsm::mechanism::path::trace_path;
use gmsm::mechanism::progress::TerminalProgress;
use gmsm::mechanism::results::{self, OutputError, OutputFile, RunOutput, ShapedOutput};
use gmsm::mechanism::scene::{SceneError, apply_overrides};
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

/// `eprintln!` that never panics: a message that cannot reach stderr (a full device, a
/// closed pipe) is dropped, and the exit code still says how the command ended.
macro_rules! tell {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr().lock(), $($arg)*);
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

// What each command writes, for its `--help` (the files' columns are in docs/reference).
const WRITES_RUN: &str = "Writes:\n  OUTPUT (default SCENE.csv): a dynamic run's rows (t, the probe columns, energy.*, JOINT.Fx/Fy/M) streamed while it runs, and a last `# gmsm:` line saying how it ended; `.json`: the rows with the error estimate and a tolerance run's search as objects. A static scene: its outputs, and the shapes beside it in OUTPUT.shape.csv.\n  OUTPUT.checkpoint: while a dynamic run runs and when it stops (removed when it finishes), for --resume.\n  stdout: a summary and the error estimate (none with --quiet).\nExit: 0 finished, 1 stopped by the solver (OUTPUT holds every step computed), 2 bad input, 130/143 interrupted (OUTPUT and the checkpoint kept).";
const WRITES_PRECISION: &str = "Writes:\n  OUTPUT (default SCENE-precision.csv): knob, value, wall_time, max_error, end_error, mean_iterations, failure per run.\n  stdout: the same as a table (none with --quiet).";
const WRITES_MODES: &str = "Writes:\n  OUTPUT (default SCENE.modes.csv): per mode its omega2, frequency (Hz) and kind; the shapes beside it in OUTPUT.shape.csv (`.json`: one file with both).\n  stdout: the frequencies and the equilibrium's unstable count (none with --quiet).";
const WRITES_PATH: &str = "Writes:\n  OUTPUT (default SCENE.path.csv): lambda, every output, kind and unstable count per point; the shapes of the start, limit, bifurcation and end points beside it in OUTPUT.shape.csv (`.json`: one file).\n  stdout: a summary of the limit and bifurcation points (none with --quiet).\nAn interrupted path writes its points so far (exit 130/143).";
const WRITES_SWEEP: &str = "Writes:\n  OUTPUT (default SCENE.sweep.csv): one row per case, in case order, and a last `# gmsm:` line saying how the sweep ended.\n  OUTPUT.journal: each finished case as it finishes (removed when all are done), for --resume.\n  stdout: cases per second and the failed cases (none with --quiet).\nExit: 0 all cases ran, 1 some failed (their rows say why), 2 bad input, 130/143 interrupted.";

#[derive(Subcommand)]
enum Command {
    /// Run a scene (a TOML path or a built-in name) and write its probes and energies.
    #[command(after_help = WRITES_RUN)]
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
        /// No summary, notes or progress bar on stdout (errors still go to stderr).
        #[arg(long, short)]
        quiet: bool,
        /// Skip the error estimate (companion runs with 2dt and with 2d and 2dt, on another thread).
        #[arg(long)]
        no_estimate: bool,
        /// Go on with a run from its checkpoint (`OUTPUT.checkpoint`, written beside the output
        /// while it ran and when it stopped): the same scene and settings (only `--t-end` may
        /// change); the output gets every row, as if the run had never stopped.
        #[arg(long, value_name = "CHECKPOINT")]
        resume: Option<String>,
        /// Seconds of wall time between checkpoints (0: only when the run is interrupted or
        /// fails).
        #[arg(long, value_name = "SECONDS", default_value_t = gmsm::checkpoints::DEFAULT_EVERY)]
        checkpoint_every: f64,
    },
    /// Work-precision report: sweep dt, the RK4 step and N; wall time and error against a fine
    /// reference (dt/4, d/2) for a probe column.
    #[command(after_help = WRITES_PRECISION)]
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
        /// No summary, notes or progress bar on stdout (errors still go to stderr).
        #[arg(long, short)]
        quiet: bool,
    },
    /// Natural frequencies and mode shapes about the scene's static equilibrium (its loads,
    /// holds and gravity applied), and how many directions that equilibrium is unstable in.
    #[command(after_help = WRITES_MODES)]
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
        /// No summary, notes or progress bar on stdout (errors still go to stderr).
        #[arg(long, short)]
        quiet: bool,
    },
    /// Trace the equilibrium path of a static scene as its load factor goes from `from` to `to`
    /// (its `[path]` table, or 0 to 1), through limit points, with each point's stability.
    #[command(after_help = WRITES_PATH)]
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
        /// No summary, notes or progress bar on stdout (errors still go to stderr).
        #[arg(long, short)]
        quiet: bool,
    },
    /// A design study: run the scene for the cartesian product of `--set` values, in-process on
    /// `--jobs` threads; one CSV row per case (the values, per probe column min/max/final/RMS,
    /// energy drift, Newton statistics, steps, status, message, wall time), in case order.
    #[command(after_help = WRITES_SWEEP)]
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
        /// No summary, notes or progress bar on stdout (errors still go to stderr).
        #[arg(long, short)]
        quiet: bool,
        /// Each case with its error estimate (a `COLUMN.error` column per probe column; about
        /// twice the work of a case).
        #[arg(long)]
        estimate: bool,
        /// Go on with an interrupted sweep: the cases its journal (`OUTPUT.journal`) holds are
        /// not run again, and their rows join the new ones.
        #[arg(long)]
        resume: bool,
    },
    /// Validate a scene and print its links, joints and equation counts.
    #[command(
        after_help = "Writes: nothing; prints the report to stdout. Exit 0 for a valid scene, 2 for an invalid one."
    )]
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

/// Why a command did not succeed. Every command returns it with `?`; [`CliError::exit_code`] is
/// the one mapping to exit codes, and `main` the one place it is printed.
#[derive(Debug, thiserror::Error)]
enum CliError {
    /// Bad input: a scene, an override, a flag, a probe name (exit 2).
    #[error("{0}")]
    Input(String),
    /// An output that could not be written (exit 2).
    #[error(transparent)]
    Write(#[from] OutputError),
    /// A solve or run that stopped, with what became of its output (exit 1).
    #[error("{0}")]
    Solver(String),
    /// A signal stopped the work after a whole step; what was computed is written (exit
    /// 128 + the signal: 130 for SIGINT, 143 for SIGTERM).
    #[error("{message}")]
    Interrupted {
        /// What stopped, and what is on disk.
        message: String,
        /// The signal.
        signal: i32,
    },
    /// Cases of a sweep that failed; the others ran, and every row says why (exit 1).
    #[error("{failed} of {cases} cases failed (their rows say why)")]
    CasesFailed {
        /// Cases that failed.
        failed: usize,
        /// Cases run.
        cases: usize,
    },
}

impl CliError {
    /// 2 for bad input and unwritable outputs, 1 for a solver that stopped.
    fn exit_code(&self) -> ExitCode {
        match self {
            CliError::Input(_) | CliError::Write(_) => ExitCode::from(2),
            CliError::Solver(_) | CliError::CasesFailed { .. } => ExitCode::from(1),
            CliError::Interrupted { signal, .. } => ExitCode::from(u8::try_from(128 + signal).unwrap_or(1)),
        }
    }

    fn input(e: impl std::fmt::Display) -> Self {
        CliError::Input(e.to_string())
    }

    /// A solver's error: settings that cannot be run (a limit, a value only the solve can
    /// check) are bad input (exit 2), the rest a solve that stopped (exit 1).
    fn solver(e: SimError) -> Self {
        match e {
            SimError::Setup(message) => CliError::Input(message),
            e => CliError::Solver(e.to_string()),
        }
    }
}

impl From<SceneError> for CliError {
    fn from(e: SceneError) -> Self {
        CliError::input(e)
    }
}

/// SIGINT and SIGTERM ask the work to stop after its current step ([`interrupt`]); a second
/// one stops at once. A write past a file-size limit fails with an error instead of killing the
/// process (SIGXFSZ is caught).
fn watch_signals() {
    use signal_hook::consts::{SIGINT, SIGTERM, SIGXFSZ};
    let _ =
        signal_hook::flag::register(SIGXFSZ, std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false)));
    let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM]) else { return };
    std::thread::spawn(move || {
        for signal in signals.forever() {
            if interrupt::requested().is_some() || !interrupt::stops_between_steps() {
                // Nothing to keep part way (a static solve), or asked twice: the rows streamed
                // so far stay in their `.partial` files, the empty ones go.
                results::remove_empty_temporaries();
                tell!("\n{}: stopped at once", interrupt::name(signal));
                std::process::exit(128 + signal);
            }
            interrupt::request(signal);
            tell!(
                "\n{}: stopping after the current step (send it again to stop at once)",
                interrupt::name(signal)
            );
        }
    });
}

fn main() -> ExitCode {
    watch_signals();
    match execute(Cli::parse().command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            tell!("error: {e}");
            e.exit_code()
        }
    }
}

fn execute(command: Command) -> Result<(), CliError> {
    match command {
        Command::Run {
            scene,
            t_end,
            dt,
            subintervals,
            step,
            output,
            quiet,
            no_estimate,
            resume,
            checkpoint_every,
        } => {
            let overrides = Overrides { t_end, dt, subintervals: subintervals.map(count_or_auto), step };
            let options = RunOptions { quiet, estimate: !no_estimate, resume, checkpoint_every };
            run(&scene, overrides, output, options)
        }
        Command::Check { scene } => {
            say!("{}", gmsm::check::report(&scene.load()?));
            Ok(())
        }
        Command::Sweep { scene, set, jobs, output, quiet, estimate, resume } => {
            sweep(&scene, &set, SweepOptions { jobs, output, quiet, estimate, resume })
        }
        Command::Path { scene, to, points, output, quiet } => path(&scene, to, points, output, quiet),
        Command::Modes { scene, count, subintervals, step, output, quiet } => {
            let subintervals = subintervals.map(count_or_auto);
            modes(&scene, count, Overrides { subintervals, step, ..Default::default() }, output, quiet)
        }
        Command::Precision { scene, probe, t_end, output, quiet } => {
            precision(&scene, probe, t_end, output, quiet)
        }
        Command::Scenes => {
            for name in builtin::names() {
                let description = builtin::load(name).map(|m| m.description).unwrap_or_default();
                sayln!("{name:<22} {description}");
            }
            Ok(())
        }
        Command::Show { name } => {
            let text = builtin::text(&name).ok_or_else(|| CliError::input(builtin::not_found(&name)))?;
            say!("{text}");
            Ok(())
        }
    }
}

/// A scene with the command line's analysis overrides applied.
fn load_with(scene: &SceneArg, overrides: &Overrides) -> Result<Model, CliError> {
    let mut model = scene.load()?;
    apply_overrides(&mut model, overrides, "command line")?;
    Ok(model)
}

/// Prints the paths written, unless quiet.
fn wrote(paths: &[String], quiet: bool) {
    if !quiet {
        paths.iter().for_each(|p| sayln!("  wrote {p}"));
    }
}

/// `gmsm run`'s flags besides the scene, its overrides and the output.
struct RunOptions {
    quiet: bool,
    estimate: bool,
    resume: Option<String>,
    checkpoint_every: f64,
}

/// A static or dynamic run of the scene, written to `output`.
fn run(
    scene: &SceneArg,
    overrides: Overrides,
    output: Option<String>,
    options: RunOptions,
) -> Result<(), CliError> {
    let quiet = options.quiet;
    let model = load_with(scene, &overrides)?;
    let output = output.unwrap_or_else(|| format!("{}.csv", gmsm::output_stem(&scene.scene)));
    if !quiet {
        say!("{}", gmsm::warnings(&model));
    }
    if options.checkpoint_every.is_nan() || options.checkpoint_every < 0.0 {
        return Err(CliError::input(format!(
            "--checkpoint-every {}: give the seconds between checkpoints, 0 for none",
            options.checkpoint_every
        )));
    }
    if model.analysis.dynamic {
        return run_dynamic(model, RunOutput::create(&output)?, options);
    }
    if options.resume.is_some() {
        return Err(CliError::input(format!(
            "--resume: scene \"{}\" is static; only a dynamic run resumes",
            model.name
        )));
    }
    let (r, out) = solved(solve_static(&model), ShapedOutput::create(&output)?)?;
    if !quiet {
        say!("{}", gmsm::static_summary(&model.name, &r));
    }
    wrote(&out.commit(&r)?, quiet);
    Ok(())
}

/// A dynamic run: as given, or (`analysis.tolerance`) at the steps that meet the tolerance.
/// Its rows stream into `out` as they are computed; a run that stops writes what it computed,
/// and the error says what is on disk.
fn run_dynamic(model: Model, mut out: RunOutput, options: RunOptions) -> Result<(), CliError> {
    let RunOptions { quiet, estimate, resume, checkpoint_every } = options;
    let mut progress = TerminalProgress::new(!quiet);
    if model.analysis.tolerance.is_some() && !estimate && !quiet {
        sayln!("  note: --no-estimate is ignored: a run to analysis.tolerance steers by its estimate");
    }
    if model.analysis.extrapolate.is_on() && !estimate && !quiet {
        sayln!("  note: --no-estimate is ignored: analysis.extrapolate needs the estimate's companion runs");
    }
    // A run to a tolerance makes attempts from t = 0: it neither checkpoints nor resumes.
    let searching = model.analysis.tolerance.is_some();
    let (mut sim, earlier) = start_or_resume(model, resume.as_deref(), quiet)?;
    let columns = sim.current_row().columns;
    if earlier.is_empty() {
        out.stream(&columns, &sim.current_row().rows[0]);
    }
    for row in &earlier {
        out.stream(&columns, row);
    }
    let mut checkpoint =
        gmsm::checkpoints::CheckpointFile::beside(out.path(), if searching { 0.0 } else { checkpoint_every });
    let observe = |s: &Simulation, t_end: f64| {
        progress.update(s.t(), t_end);
        out.stream(&columns, &s.current_row().rows[0]);
        if !searching {
            checkpoint.maybe_write(s);
        }
    };
    let stepping = interrupt::StopsBetweenSteps::begin();
    let AskedRun { outcome, estimate: errors, tolerance: target } =
        run_as_asked(&mut sim, None, estimate, observe);
    drop(stepping);
    progress.finish();
    let (res, failure) = match outcome {
        Ok(r) => (r, None),
        Err(f) => (f.partial.clone(), Some(f)),
    };
    let t = res.rows.last().map_or(0.0, |r| r[0]);
    if !quiet {
        say!("{}", gmsm::summary(sim.model(), t, &res));
        if let Some(e) = &errors {
            say!("{}", gmsm::error_summary(e));
        }
        if let Some(r) = &target {
            sayln!("  {}", r.line());
        }
    }
    let steps = res.stats.steps;
    let ending = match &failure {
        None => format!("finished at t = {t:.6} s after {steps} steps"),
        Some(f) if matches!(f.error, SimError::Interrupted { .. }) => {
            format!("{} after {steps} steps", f.error)
        }
        Some(f) => format!("stopped at t = {t:.6} s after {steps} steps: {}", f.error),
    };
    let path = out.path().to_string();
    let written = out.commit(&res, errors.as_ref(), target.as_ref(), &ending);
    if let Ok(done) = &written {
        wrote(std::slice::from_ref(&path), quiet);
        if done.replaced_another && !quiet {
            sayln!("  note: another run wrote {path} while this one ran; this run's result replaced it");
        }
    }
    let Some(f) = failure else {
        checkpoint.remove();
        return written.map(|_| ()).map_err(CliError::from);
    };
    let on_disk = match written {
        Ok(_) => format!("{path} holds everything up to there"),
        Err(e) => format!("the steps computed could not be written: {e}"),
    };
    let interrupted = matches!(f.error, SimError::Interrupted { .. });
    let resumable = if searching {
        String::new()
    } else if !checkpoint.write_at_stop(&sim, &f.partial) {
        format!("; no checkpoint: {}", checkpoint.failure().unwrap_or_default())
    } else if interrupted {
        format!("; `--resume {}` goes on from there", checkpoint.path())
    } else {
        // The same settings would meet the same failure: the checkpoint is the state to look at.
        format!("; the state there is in {}", checkpoint.path())
    };
    let message = format!("{}\nstopped at t = {t:.6} s after {steps} steps; {on_disk}{resumable}", f.error);
    Err(match f.error {
        SimError::Interrupted { signal, .. } => CliError::Interrupted { message, signal },
        _ => CliError::Solver(message),
    })
}

/// The simulation a run starts from: new, or (`resume`) at a checkpoint, with the rows it
/// carries (the caller's output, dropped on an error, leaves nothing).
fn start_or_resume(
    model: Model,
    resume: Option<&str>,
    quiet: bool,
) -> Result<(Simulation, Vec<Vec<f64>>), CliError> {
    let Some(path) = resume else {
        return Simulation::new(model).map(|sim| (sim, Vec::new())).map_err(CliError::solver);
    };
    if model.analysis.tolerance.is_some() {
        return Err(CliError::input(
            "--resume: a run to analysis.tolerance makes its attempts from t = 0, and cannot resume",
        ));
    }
    let checkpoint = gmsm::checkpoints::read(path).map_err(CliError::Input)?;
    let earlier = checkpoint.rows().rows.clone();
    if !quiet {
        sayln!("  resuming at t = {:.6} s after {} steps ({path})", checkpoint.t(), checkpoint.steps());
    }
    let sim = Simulation::resume(model, checkpoint)
        .map_err(|e| CliError::Input(format!("--resume {path}: {e}")))?;
    Ok((sim, earlier))
}

/// The load path of a static scene (its `[path]`, with `--to` and `--points`).
fn path(
    scene: &SceneArg,
    to: Option<f64>,
    points: Option<usize>,
    output: Option<String>,
    quiet: bool,
) -> Result<(), CliError> {
    let model = scene.load()?;
    let mut settings = model.path.clone().unwrap_or_default();
    if let Some(to) = to {
        settings.to = to;
    }
    if let Some(n) = points {
        settings.max_points = n;
    }
    let settings = settings.checked().map_err(|e| SceneError::setting("command line", e))?;
    if !quiet {
        say!("{}", gmsm::warnings(&model));
    }
    let output = output.unwrap_or_else(|| format!("{}.path.csv", gmsm::output_stem(&scene.scene)));
    let out = ShapedOutput::create(&output)?;
    let tracing = interrupt::StopsBetweenSteps::begin();
    let r = solved(trace_path(&model, &settings), out)?;
    drop(tracing);
    if !quiet {
        say!("{}", gmsm::path_summary(&r.0));
    }
    wrote(&r.1.commit(&r.0)?, quiet);
    match interrupt::requested() {
        Some(signal) => Err(CliError::Interrupted {
            message: format!(
                "interrupted by {}: the path's {} points so far are written",
                interrupt::name(signal),
                r.0.points.len()
            ),
            signal,
        }),
        None => Ok(()),
    }
}

/// The lowest natural modes about the scene's static equilibrium.
fn modes(
    scene: &SceneArg,
    count: usize,
    overrides: Overrides,
    output: Option<String>,
    quiet: bool,
) -> Result<(), CliError> {
    let model = load_with(scene, &overrides)?;
    if !quiet {
        say!("{}", gmsm::warnings(&model));
    }
    let output = output.unwrap_or_else(|| format!("{}.modes.csv", gmsm::output_stem(&scene.scene)));
    let out = ShapedOutput::create(&output)?;
    let r = solved(natural_modes(&model, count), out)?;
    if !quiet {
        say!("{}", gmsm::modes_summary(&r.0));
    }
    wrote(&r.1.commit(&r.0)?, quiet);
    match &r.0.stopped {
        Some(why) => Err(CliError::Solver(format!(
            "{why}\n{output} holds the {} lowest of the {count} modes asked",
            r.0.modes.len()
        ))),
        None => Ok(()),
    }
}

/// The result of a solve with its opened output, or the solver's error with the output removed.
fn solved<R>(outcome: Result<R, SimError>, out: ShapedOutput) -> Result<(R, ShapedOutput), CliError> {
    match outcome {
        Ok(r) => Ok((r, out)),
        Err(e) => {
            out.discard();
            Err(CliError::solver(e))
        }
    }
}

/// `--subintervals N`: 0 is automatic.
fn count_or_auto(n: usize) -> Subintervals {
    if n == 0 { Subintervals::Auto } else { Subintervals::Count(n) }
}

/// A work-precision report for one probe column.
fn precision(
    scene: &SceneArg,
    probe: Option<String>,
    t_end: Option<f64>,
    output: Option<String>,
    quiet: bool,
) -> Result<(), CliError> {
    let model = scene.load()?;
    let column = probe.or_else(|| probe_columns(&model).into_iter().next()).ok_or_else(|| {
        CliError::input("the scene has no probes; give --probe energy.total or add a [[probes]] table")
    })?;
    check_column(&model, &column).map_err(|e| CliError::Input(format!("--probe: {e}")))?;
    if model.analysis.extrapolate.is_on() && !quiet {
        sayln!("  note: analysis.extrapolate is not applied here: the report measures plain runs");
    }
    let path = output.unwrap_or_else(|| format!("{}-precision.csv", gmsm::output_stem(&scene.scene)));
    let out = OutputFile::create(&path)?;
    let report = match work_precision(&model, &column, t_end) {
        Ok(r) => r,
        Err(e) => {
            out.discard();
            return Err(match e {
                PrecisionError::Column(m) => CliError::Input(m),
                PrecisionError::Reference { failure, .. } if matches!(failure.error, SimError::Setup(_)) => {
                    CliError::solver(failure.error)
                }
                e => CliError::Solver(e.to_string()),
            });
        }
    };
    if !quiet {
        say!("{}", report.table());
    }
    out.commit(&report.to_csv())?;
    wrote(&[path], quiet);
    Ok(())
}

/// Most threads of a sweep: more only spend memory and start-up (100000 took over a minute to
/// spawn).
const MAX_JOBS: usize = 1024;

/// `gmsm sweep`'s flags besides the scene and the axes.
struct SweepOptions {
    jobs: Option<usize>,
    output: Option<String>,
    quiet: bool,
    estimate: bool,
    resume: bool,
}

/// A design study. Bad input (a path that names nothing, a bad value) fails before any case
/// runs; a case that fails is a row that says why, and the others run. Each finished case goes
/// to the journal at once; a Ctrl-C starts no new case, lets the running ones stop after their
/// step and writes the finished rows; `--resume` runs only the cases the journal lacks.
fn sweep(scene: &str, set: &[String], options: SweepOptions) -> Result<(), CliError> {
    use gmsm::sweep::journal::{Journal, SweepId};
    use rayon::prelude::*;
    let SweepOptions { jobs, output, quiet, estimate, resume } = options;
    let axes: Vec<_> = set
        .iter()
        .map(|a| gmsm::sweep::parse_axis(a))
        .collect::<Result<_, _>>()
        .map_err(|e| CliError::Input(format!("--set {e}")))?;
    gmsm::sweep::case_count(&axes).map_err(|e| CliError::Input(format!("--set: {e}")))?;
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
            gmsm::load_scene_with(scene, &case)?;
        }
    }
    let name = gmsm::output_stem(scene);
    let path = output.unwrap_or_else(|| format!("{name}.sweep.csv"));
    let out = OutputFile::create(&path)?;
    let id = SweepId { scene: gmsm::scene_text(scene)?.0, set: set.to_vec(), estimate };
    let journal_path = Journal::path_for(&path);
    let (finished, journal) = sweep_journal(&journal_path, &id, resume, quiet)?;
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let threads = jobs.unwrap_or(cores);
    if threads == 0 || threads > MAX_JOBS {
        return Err(CliError::Input(format!(
            "--jobs {threads}: give 1 to {MAX_JOBS} threads (this machine has {cores} cores)"
        )));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| CliError::Input(format!("--jobs {threads}: {e}")))?;
    let to_run = cases.iter().filter(|c| !finished.contains_key(*c)).count();
    let bar =
        if quiet { indicatif::ProgressBar::hidden() } else { indicatif::ProgressBar::new(to_run as u64) };
    let journal_error = std::sync::Mutex::new(None);
    let start = std::time::Instant::now();
    let stepping = interrupt::StopsBetweenSteps::begin();
    let rows: Vec<Option<_>> = pool.install(|| {
        cases
            .par_iter()
            .map(|case| {
                if let Some(row) = finished.get(case) {
                    return Some(row.clone());
                }
                let row = gmsm::sweep::run_case(scene, case, estimate)?;
                if let Err(e) = journal.record(&row) {
                    journal_error.lock().unwrap_or_else(|p| p.into_inner()).get_or_insert(e);
                }
                bar.inc(1);
                Some(row)
            })
            .collect()
    });
    drop(stepping);
    bar.finish_and_clear();
    let wall = start.elapsed().as_secs_f64();
    let rows: Vec<_> = rows.into_iter().flatten().collect();
    let failed = rows.iter().filter(|r| r.status != "ok").count();
    let remaining = cases.len() - rows.len();
    let signal = interrupt::requested().filter(|_| remaining > 0);
    let ending = match signal {
        None => format!("finished: {} cases, {failed} failed", rows.len()),
        Some(s) => format!(
            "interrupted by {} after {} of {} cases ({failed} failed); gmsm sweep ... --resume runs the other {remaining}",
            interrupt::name(s),
            rows.len(),
            cases.len()
        ),
    };
    let mut text = results::sweep_csv(&rows);
    text.push_str(&format!("# gmsm: {ending}\n"));
    out.commit(&text)?;
    let journal_error = journal_error.into_inner().unwrap_or_else(|p| p.into_inner());
    if signal.is_none() {
        journal.remove();
    }
    if !quiet {
        let resumed = cases.len() - to_run;
        let ran = rows.len() - resumed;
        sayln!(
            "{name}: {ran} cases on {threads} threads in {wall:.2} s ({:.2} cases/s), {failed} failed",
            ran as f64 / wall
        );
        if resumed > 0 {
            sayln!("  {resumed} cases were done already ({journal_path})");
        }
        for r in rows.iter().filter(|r| r.status != "ok").take(5) {
            sayln!("  failed: {}: {}", r.case.join(" "), r.message);
        }
        sayln!("  wrote {path}");
    }
    if let Some(e) = &journal_error {
        tell!("warning: {e}; the rows are in {path}, but an interrupted sweep could not resume from it");
    }
    if let Some(signal) = signal {
        let message = format!(
            "{ending}\n{path} holds the {} finished cases; {journal_path} keeps them for --resume",
            rows.len()
        );
        return Err(CliError::Interrupted { message, signal });
    }
    if failed > 0 { Err(CliError::CasesFailed { failed, cases: rows.len() }) } else { Ok(()) }
}

/// The finished cases of an earlier run of the sweep `id` (with `resume`) and its journal,
/// open for the new ones. Without `resume` an unfinished sweep's journal is never overwritten.
fn sweep_journal(
    path: &str,
    id: &gmsm::sweep::journal::SweepId,
    resume: bool,
    quiet: bool,
) -> Result<(gmsm::sweep::journal::Finished, gmsm::sweep::journal::Journal), CliError> {
    use gmsm::sweep::journal::{Finished, Journal};
    let exists = std::path::Path::new(path).exists();
    let finished = match (resume, exists) {
        (true, true) => Journal::read(path, id).map_err(CliError::Input)?,
        (true, false) => {
            if !quiet {
                sayln!("  note: --resume: no journal {path}, so every case runs");
            }
            Finished::new()
        }
        (false, true) => {
            let done = Journal::read(path, id).map_or(0, |f| f.len());
            return Err(CliError::Input(format!(
                "{path} holds {done} finished cases of an unfinished sweep: add --resume to go on \
                 with it, or remove it to start again"
            )));
        }
        (false, false) => Finished::new(),
    };
    let journal = Journal::open(path, id, resume && exists).map_err(CliError::Input)?;
    Ok((finished, journal))
}

/// A reader that stopped reading (a pipe into `head`) is not an error of the run: the rest of
/// the output is dropped and the run still writes its files and returns its exit code. Any
/// other write error is reported once on stderr.
fn stdout_failed(e: std::io::Error) {
    static REPORTED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);
    if e.kind() != std::io::ErrorKind::BrokenPipe
        && !REPORTED.swap(true, std::sync::atomic::Ordering::Relaxed)
    {
        tell!("error: cannot write to standard output: {e}");
    }
}
