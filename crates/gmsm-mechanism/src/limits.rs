//! Limits checked before any work. Each is legal input taken to where the work would crash,
//! hang or take the machine's memory, so it is refused at once. The message gives the figure and
//! the key that lowers it.
//!
//! - The time steps of a run, `t_end / dt`: at most [`MAX_STEPS`]. A dt of 5e-324 made the
//!   release's sub-steps underflow, and the run looped for ever.
//! - dt itself: at least [`MIN_DT`]. Below that the start-up's pre-step, a fraction of dt,
//!   leaves the range where its tolerances are numbers.
//! - The memory a run needs: every link's profile and integrator history on the half-step
//!   grid, and the rows. It must fit in the memory the machine has free. A step of 1e-6 on the
//!   four-bar went past 6 GB.

use crate::grid::Grid;
use crate::model::Model;
use crate::observe::output_columns;

/// Most time steps of a run.
pub const MAX_STEPS: f64 = 1e9;

/// The smallest time step, s.
pub const MIN_DT: f64 = 1e-12;

/// Bytes a run keeps per state value of its half-step grid, an upper bound measured over the
/// shipped scenes' peaks (profiles, their derivatives, the integrator's four histories per
/// field, the march's workspace and the start-up's finer grids; docs/benchmarks.md).
const BYTES_PER_STATE_VALUE: f64 = 1000.0;

/// Why a dynamic run of `model` on `subintervals` cannot be done here, or `Ok`.
pub fn check_run(model: &Model, subintervals: usize) -> Result<(), String> {
    check_steps(model)?;
    check_memory(model, subintervals)
}

/// Why the time steps of `model` cannot be taken ([`MIN_DT`], [`MAX_STEPS`]), or `Ok`.
pub fn check_steps(model: &Model) -> Result<(), String> {
    let a = &model.analysis;
    if a.dt < MIN_DT {
        return Err(format!(
            "analysis.dt = {:e} s is below the smallest time step, {MIN_DT:e} s: give a larger dt",
            a.dt
        ));
    }
    let steps = (a.t_end / a.dt).ceil();
    if steps > MAX_STEPS {
        return Err(format!(
            "analysis.dt = {:e} s makes {steps:.2e} steps to t_end = {} s, and a run takes at most \
             {MAX_STEPS:e}: give dt = {:.1e} s or more, or a shorter t_end",
            a.dt,
            a.t_end,
            a.t_end / MAX_STEPS
        ));
    }
    Ok(())
}

/// Why a run of `model` on `subintervals` would not fit in the memory free, or `Ok`.
pub fn check_memory(model: &Model, subintervals: usize) -> Result<(), String> {
    let a = &model.analysis;
    let steps = (a.t_end / a.dt).ceil();
    let need = run_memory(model, subintervals);
    if let Some(free) = memory_available() {
        if need > 0.9 * free {
            let points = Grid::new(subintervals, a.step).points();
            return Err(format!(
                "this run needs about {} of memory ({points} grid points on each of {} links at \
                 analysis.step = {:e}, and the rows of {steps:.0} steps) and {} is free: give a \
                 larger analysis.step (or --step), fewer analysis.subintervals or a larger dt",
                bytes(need),
                model.links.len(),
                a.step,
                bytes(free),
            ));
        }
    }
    Ok(())
}

/// The memory a dynamic run of `model` on `subintervals` needs at its peak, bytes (an upper
/// bound).
pub fn run_memory(model: &Model, subintervals: usize) -> f64 {
    let a = &model.analysis;
    let points = Grid::new(subintervals, a.step).points() as f64;
    let values: f64 = model.links.iter().map(|l| l.props.dim() as f64).sum::<f64>() * points;
    // The rows, for the run and its error estimate's companions.
    let rows = (a.t_end / a.dt).ceil() * (output_columns(model).len() + 1) as f64 * 8.0 * 2.0;
    values * BYTES_PER_STATE_VALUE + rows
}

/// The memory free for a new process, bytes: `MemAvailable` of /proc/meminfo (`None` where
/// there is none).
pub fn memory_available() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024.0)
}

/// `b` bytes for a message.
fn bytes(b: f64) -> String {
    if b >= 1e9 { format!("{:.1} GB", b / 1e9) } else { format!("{:.0} MB", (b / 1e6).max(1.0)) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn absurd_steps_are_refused_with_the_figure_and_the_key() {
        let mut m = crate::builtin::load("four_bar").unwrap();
        assert!(check_run(&m, 20).is_ok());
        m.analysis.dt = 5e-324;
        assert!(check_run(&m, 20).unwrap_err().contains("below the smallest time step"));
        m.analysis.dt = 1e-11;
        let e = check_run(&m, 20).unwrap_err();
        assert!(e.contains("2.00e11 steps") && e.contains("give dt = 2.0e-9 s or more"), "{e}");
        m.analysis.dt = 0.005;
        m.analysis.step = 1e-6;
        // 20 subintervals of 50000 RK4 steps on 3 links of 6 states: 36 GB at the bound.
        assert!(run_memory(&m, 20) > 3e10);
        if memory_available().is_some_and(|free| free < 3e10) {
            let e = check_run(&m, 20).unwrap_err();
            assert!(e.contains("analysis.step = 1e-6") && e.contains("is free"), "{e}");
        }
    }
}
