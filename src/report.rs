//! What the command line and the examples print: the summaries of a run, its error estimate, a
//! static solve, the modes and a path, and a scene's warnings.

use std::fmt::Write as _;

use gmsm_mechanism::model::{Extrapolation, Model, SpaceMarch};
use gmsm_mechanism::results::{ErrorEstimate, ModesResult, PathResult, PointKind, RunResult, StaticResult};
use gmsm_mechanism::stepping::{
    COARSE_LAMBDA_PER_RK4_STEP, MAX_LAMBDA_PER_RK4_STEP, MAX_LAMBDA_PER_SUBINTERVAL, shifted_step_limit,
};

/// Smallest and largest value of a series.
pub fn range(v: &[f64]) -> (f64, f64) {
    v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(*x), b.max(*x)))
}

/// The scene's warnings (values that look like unit mistakes), one line each.
pub fn warnings(model: &Model) -> String {
    model.warnings.iter().map(|w| format!("  warning: {w}\n")).collect()
}

/// A human summary of a dynamic run of `model` to `t`: steps, Newton work, how the steps were
/// marched, wall time, energy drift, and the extremes of every probe column.
pub fn summary(model: &Model, t: f64, res: &RunResult) -> String {
    let (name, dt, march) = (&model.name, model.analysis.dt, model.analysis.march);
    let s = &res.stats;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{name}: {} steps of {} s to t = {:.4} s, N = {} subintervals, {:.3} s wall",
        s.steps, dt, t, s.subintervals, s.wall_time
    );
    let _ = writeln!(
        out,
        "  Newton iterations  {:.2} per step on average, {} at most ({} Jacobians)",
        s.mean_iterations(),
        s.max_iterations,
        s.jacobian_evaluations
    );
    if let SpaceMarch::Shifted { max_lambda_step } = march {
        // A step just past the limit marches plain, with the plain march's far larger space
        // error: the summary names the step that would not.
        let plain = match (s.shifted_steps < s.steps, shifted_step_limit(model, dt)) {
            (false, _) => String::new(),
            (true, Some(largest)) => format!(
                " (the others plain: lambda d above {max_lambda_step:.3}; analysis.step <= {largest:.4} marches shifted at this dt, gmsm check says more)"
            ),
            (true, None) => " (the others plain: the integrator leaves its highest modes undamped, or the links are rigid; gmsm check says more)".into(),
        };
        let _ = writeln!(out, "  shifted march      {} of the {} steps{plain}", s.shifted_steps, s.steps);
    }
    if let Some(n) = s.subintervals_raised_from {
        let _ = writeln!(
            out,
            "  subintervals       raised from the scene's {n} to {} (the step's stiffness exponent may be at most {} per subinterval and {} per RK4 step)",
            s.subintervals, MAX_LAMBDA_PER_SUBINTERVAL, MAX_LAMBDA_PER_RK4_STEP
        );
    }
    if s.stiffness_per_rk4_step() > COARSE_LAMBDA_PER_RK4_STEP {
        let _ = writeln!(
            out,
            "  note: the RK4 step resolves the time step's stiffness coarsely (lambda h = {:.2}, lambda = {:.0}): long runs of soft links stay stable with lambda h <= 0.3, analysis.step <= {:.1e}",
            s.stiffness_per_rk4_step(),
            s.stiffness_exponent,
            0.3 / s.stiffness_exponent
        );
    }
    if s.recoveries > 0 {
        let halved = s.recoveries - s.refinements;
        let _ = write!(
            out,
            "  recoveries         {} failed steps redone: {halved} with halved steps",
            s.recoveries
        );
        let _ =
            writeln!(out, ", {} with more subintervals (N = {} from then on)", s.refinements, s.subintervals);
    }
    if let Some(e) = res.energy_drift() {
        let drift = e.drift;
        let _ = match e.relative() {
            Some(rel) => writeln!(
                out,
                "  energy drift       {drift:+.3e} J ({rel:+.2e} of the {:.4e} J in play)",
                e.in_play
            ),
            None => writeln!(out, "  energy drift       {drift:+.3e} J (no energy in play)"),
        };
        if let Some(d) = e.dissipated {
            let _ = writeln!(out, "  damping            {d:.4e} J dissipated (in the balance)");
        }
        if let Some(d) = e.impacts {
            let _ = writeln!(out, "  impacts            {} ({d:.4e} J lost, in the balance)", s.impacts());
        }
    }
    for c in res.columns.iter().skip(1).filter(|c| !c.starts_with("energy.")) {
        if let Some(v) = res.column(c) {
            let (lo, hi) = range(&v);
            let _ = writeln!(out, "  {c:<18} min {lo:+.6e}  max {hi:+.6e}");
        }
    }
    out
}

/// The error estimate of a run, one line per probe column and for the total energy.
pub fn error_summary(e: &ErrorEstimate) -> String {
    let mut out = format!(
        "  error estimate (Richardson: 2dt for time, order {} in time; {}; {:.3} s with the run, the companions' steps {:.3} s)\n",
        e.time_order,
        e.space_from.describe(),
        e.wall_time,
        e.companions_wall_time
    );
    let fmt = |v: Option<(f64, f64)>| v.map_or("n/a".to_string(), |(m, _)| format!("{m:.2e}"));
    let span = match e.covered_until {
        (None, None) => "largest over the run",
        _ => "largest over the span each covers, see the notes",
    };
    for c in e.columns.iter().filter(|c| !c.column.starts_with("energy.") || c.column == "energy.total") {
        let extrapolated =
            if e.extrapolated { format!("  extrapolated {:>9}", fmt(c.extrapolated)) } else { String::new() };
        let _ = writeln!(
            out,
            "  {:<18} space {:>9}  time {:>9}{extrapolated}  ({span})",
            c.column,
            fmt(c.space),
            fmt(c.time)
        );
    }
    if e.extrapolated {
        let (out_of, from) = match e.extrapolation {
            Extrapolation::Space => ("their space error", "the time error left, from the run with 2 dt"),
            _ => ("their time and space errors", "from a run with 4 dt"),
        };
        let _ = writeln!(
            out,
            "  values extrapolated out of {out_of} with the companion runs (analysis.extrapolate): space and time are the run's errors before, extrapolated the values' own ({from})"
        );
    }
    for n in &e.notes {
        let _ = writeln!(out, "  note: {n}");
    }
    out
}

/// A human summary of a static solve.
pub fn static_summary(name: &str, r: &StaticResult) -> String {
    let steps = if r.load_steps > 1 { format!(" in {} load steps", r.load_steps) } else { String::new() };
    let mut out = format!(
        "{name}: static equilibrium in {:.2} ms, {} Newton iterations{steps}\n",
        1e3 * r.wall_time,
        r.newton_iterations
    );
    for (k, v) in &r.probes {
        let _ = writeln!(out, "  {k:<18} {v:+.9e}");
    }
    for re in &r.reactions {
        let _ = writeln!(
            out,
            "  reaction {:<9} Fx {:+.6e} N  Fy {:+.6e} N  M {:+.6e} N m",
            re.joint, re.force[0], re.force[1], re.moment
        );
    }
    for s in &r.stops {
        let (travel, force) = s.units();
        let state = match s.at {
            "open" => "open".to_string(),
            limit => format!("on its {limit} stop, pushing {:+.6e} {force}", s.reaction),
        };
        let _ = writeln!(out, "  stops {:<12} travel {:+.6e} {travel}, {state}", s.joint, s.travel);
    }
    for c in &r.contacts {
        let state = if !c.touching && c.gap == 0.0 && c.lying == Some(0.0) {
            "on its surface at the end only, nothing lying along it".to_string()
        } else if c.touching {
            format!("touching at ({:+.6e}, {:+.6e}) m, pushed {:+.6e} N", c.point[0], c.point[1], c.force)
        } else {
            format!("apart, gap {:+.6e} m", c.gap)
        };
        let _ = writeln!(out, "  contact {:<10} on {}: {state}", c.joint, c.obstacle);
        if let (Some(length), Some(u)) = (c.lying, c.lift_off_u)
            && length > 0.0
        {
            let _ = writeln!(
                out,
                "  lying {:<12} along it over {length:.6e} m, lifting off at u = {u:.6}",
                c.joint
            );
        }
        if c.mu > 0.0 && c.touching {
            let holds = if c.sticking { "sticks" } else { "slides" };
            let _ = writeln!(
                out,
                "  friction {:<9} {holds}: {:+.6e} N along the surface (mu N {:.6e} N), slid {:+.6e} m",
                c.joint,
                c.friction,
                c.mu * c.force,
                c.slip
            );
        }
        if c.penetration > 0.0 {
            let _ = writeln!(
                out,
                "  warning: the link of {} reaches {:.3e} m into {} along its length, where only its end's \
                 contact is modelled: the obstacle does not hold it there",
                c.joint, c.penetration, c.obstacle
            );
        }
    }
    let _ = writeln!(out, "  strain energy      {:.6e} J", r.strain_energy);
    let _ = match r.unstable {
        Some(0) => writeln!(out, "  equilibrium        stable"),
        Some(n) => writeln!(
            out,
            "  equilibrium        UNSTABLE in {n} direction{}: a load path (continuation) or a dynamic run finds the stable one",
            if n == 1 { "" } else { "s" }
        ),
        None => writeln!(
            out,
            "  equilibrium        stability not counted: {}",
            r.stability_note.as_deref().unwrap_or("not determined")
        ),
    };
    out
}

/// The modes as a table: number, kind, ω², frequency; then the equilibrium's stability.
pub fn modes_summary(r: &ModesResult) -> String {
    let mut out = format!("{}: {} modes in {:.1} ms\n", r.scene, r.modes.len(), 1e3 * r.wall_time);
    let _ = writeln!(out, "  about              {}", r.linearised_about);
    let _ =
        writeln!(out, "  {:>4}  {:<9} {:>16} {:>16}", "mode", "kind", "omega^2 (1/s^2)", "frequency (Hz)");
    for (i, m) in r.modes.iter().enumerate() {
        let _ =
            writeln!(out, "  {:>4}  {:<9} {:>16.9e} {:>16.9e}", i + 1, m.kind.name(), m.omega2, m.frequency);
    }
    let _ = match r.unstable {
        0 => writeln!(out, "  equilibrium        stable (no direction with omega^2 < 0)"),
        n => writeln!(
            out,
            "  equilibrium        UNSTABLE in {n} direction{} (omega^2 < 0; the frequency column shows minus the growth rate over 2 pi)",
            if n == 1 { "" } else { "s" }
        ),
    };
    if r.complex > 0 {
        let _ = writeln!(
            out,
            "  warning: {} complex omega^2 (a non-conservative load: follower or pressure); they are not listed",
            r.complex
        );
    }
    for note in &r.notes {
        let _ = writeln!(out, "  note: {note}");
    }
    out
}

/// A path's summary: points, the limit and bifurcation points, why it ended.
pub fn path_summary(r: &PathResult) -> String {
    let mut out = format!(
        "{}: {} path points in {:.1} ms, {} Newton iterations; ended at {}\n",
        r.scene,
        r.points.len(),
        1e3 * r.wall_time,
        r.newton_iterations,
        r.stop
    );
    for (i, p) in r.points.iter().enumerate() {
        if matches!(p.kind, PointKind::Limit | PointKind::Bifurcation | PointKind::Contact | PointKind::End) {
            // None: not counted ([path] stability = false) or not determined (see the docs).
            let stability = p
                .unstable
                .map_or("stability not counted or not determined".to_string(), |n| format!("unstable {n}"));
            let _ =
                writeln!(out, "  point {i:>4}  {:<12} lambda {:+.9e}  {stability}", p.kind.name(), p.lambda);
        }
    }
    out
}
