//! `gmsm sweep`: a scene run for the cartesian product of `--set` values, in-process on N
//! threads (rayon), one row per case with the same columns as Python's `gmsm.sweep`: the case's
//! values, its metrics ([`run_metrics`], [`static_metrics`]), `status`, `message` and
//! `wall_time`. Rows are in case order whatever the order the cases finish in. Each finished
//! case is kept at once in the sweep's [`journal`], so that an interrupted sweep resumes.

pub mod journal;

use std::time::Instant;

use gmsm_mechanism::accuracy::run_as_asked;
use gmsm_mechanism::error::SimError;
use gmsm_mechanism::interrupt;
use gmsm_mechanism::results::{SweepRow, run_metrics, static_metrics};
use gmsm_mechanism::statics::solve_static;
use gmsm_mechanism::stepping::Simulation;

use crate::scene_arg::load_scene_with;

/// Most cases a sweep runs (a row each, kept in memory): a COUNT of 1e12 or three axes of 1000
/// values are refused before anything is built.
pub const MAX_CASES: usize = 1_000_000;

/// One swept path and its values, as TOML value texts.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// The dotted path (`links.rod.length`).
    pub path: String,
    /// Its values, in order.
    pub values: Vec<String>,
}

/// `KEY=V1,V2,...` (a list; commas inside brackets or quotes belong to a value),
/// `KEY=START:STOP:COUNT` (`COUNT` evenly spaced values from `START` to `STOP`), or `KEY=V`.
pub fn parse_axis(arg: &str) -> Result<Axis, String> {
    let Some((path, rest)) = arg.split_once('=') else {
        return Err(format!("`{arg}`: give KEY=V1,V2,... or KEY=START:STOP:COUNT"));
    };
    let (path, rest) = (path.trim().to_string(), rest.trim());
    if path.is_empty() || rest.is_empty() {
        return Err(format!("`{arg}`: give KEY=V1,V2,... or KEY=START:STOP:COUNT"));
    }
    let parts: Vec<&str> = rest.split(':').collect();
    if parts.len() == 3 && !rest.contains(['[', '"', '\'']) {
        let number = |s: &str| s.trim().parse::<f64>().ok().filter(|v| v.is_finite());
        let (Some(a), Some(b), Ok(n)) =
            (number(parts[0]), number(parts[1]), parts[2].trim().parse::<usize>())
        else {
            return Err(format!("`{arg}`: START:STOP:COUNT takes two finite numbers and a count"));
        };
        if n < 2 {
            return Err(format!("`{arg}`: COUNT must be at least 2"));
        }
        if n > MAX_CASES {
            return Err(format!("`{arg}`: COUNT {n} is more than a sweep's {MAX_CASES} cases"));
        }
        let values = (0..n).map(|k| format!("{:?}", a + (b - a) * k as f64 / (n - 1) as f64)).collect();
        return Ok(Axis { path, values });
    }
    Ok(Axis { path, values: split_top_level(rest) })
}

/// `rest` split at the commas outside brackets and quotes.
fn split_top_level(rest: &str) -> Vec<String> {
    let (mut out, mut current, mut depth, mut quote) = (Vec::new(), String::new(), 0i32, None);
    for c in rest.chars() {
        match (c, quote) {
            ('"' | '\'', None) => quote = Some(c),
            (q, Some(open)) if q == open => quote = None,
            ('[' | '{', None) => depth += 1,
            (']' | '}', None) => depth -= 1,
            (',', None) if depth == 0 => {
                out.push(current.trim().to_string());
                current.clear();
                continue;
            }
            _ => {}
        }
        current.push(c);
    }
    out.push(current.trim().to_string());
    out
}

/// The number of cases of `axes`, or why there are too many ([`MAX_CASES`]).
pub fn case_count(axes: &[Axis]) -> Result<usize, String> {
    let sizes: Vec<String> = axes.iter().map(|a| a.values.len().to_string()).collect();
    axes.iter().try_fold(1usize, |n, a| n.checked_mul(a.values.len()).filter(|&n| n <= MAX_CASES)).ok_or_else(
        || {
            format!(
                "{} values make more than {MAX_CASES} cases, the most a sweep runs: sweep fewer values, \
                 or split the study into sweeps",
                sizes.join(" x ")
            )
        },
    )
}

/// The cartesian product of `axes`, the last varying fastest: each case a list of `KEY=VALUE`.
pub fn cases(axes: &[Axis]) -> Vec<Vec<String>> {
    let mut out: Vec<Vec<String>> = vec![Vec::new()];
    for axis in axes {
        out = out
            .into_iter()
            .flat_map(|case| {
                axis.values.iter().map(move |v| {
                    let mut c = case.clone();
                    c.push(format!("{}={v}", axis.path));
                    c
                })
            })
            .collect();
    }
    out
}

/// Runs `scene` with `case` applied: a dynamic scene to its `t_end` (with the error estimate's
/// `COLUMN.error` columns when `estimate`; with `analysis.tolerance` at the steps that meet it,
/// with the estimate's and the search's columns), a static one solved. A case that cannot be
/// loaded or that stops is a `failed` row. `None`: a Ctrl-C stopped the sweep before the case
/// started or during its run, and it has no row.
pub fn run_case(scene: &str, case: &[String], estimate: bool) -> Option<SweepRow> {
    if interrupt::requested().is_some() {
        return None;
    }
    let start = Instant::now();
    let outcome = load_scene_with(scene, case).map_err(|e| Some(e.to_string())).and_then(|model| {
        if model.analysis.dynamic {
            let mut sim = Simulation::new(model).map_err(|e| Some(e.to_string()))?;
            let run = run_as_asked(&mut sim, None, estimate, |_, _| {});
            let res = run.outcome.map_err(|f| match f.error {
                SimError::Interrupted { .. } => None,
                _ => Some(f.to_string()),
            })?;
            Ok(run_metrics(&res, run.estimate.as_ref(), run.tolerance.as_ref()))
        } else {
            Ok(static_metrics(&solve_static(&model).map_err(|e| Some(e.to_string()))?))
        }
    });
    let (values, status, message) = match outcome {
        Ok(values) => (values, "ok", String::new()),
        Err(Some(message)) => (Vec::new(), "failed", message),
        Err(None) => return None,
    };
    Some(SweepRow { case: case.to_vec(), values, status, message, wall_time: start.elapsed().as_secs_f64() })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_read_lists_ranges_and_bracketed_values() {
        let a = parse_axis("links.rod.length=0.3,0.4, 0.5").unwrap();
        assert_eq!(a.values, ["0.3", "0.4", "0.5"]);
        let r = parse_axis("materials.aluminium.E=1e9:3e9:3").unwrap();
        assert_eq!(r.values, ["1000000000.0", "2000000000.0", "3000000000.0"]);
        let v = parse_axis("links.crank.damping=[0.0, 0.0],[0.5, 0.5]").unwrap();
        assert_eq!(v.values, ["[0.0, 0.0]", "[0.5, 0.5]"]);
        assert!(parse_axis("x=1:2:1").is_err() && parse_axis("x").is_err() && parse_axis("x=a:b:3").is_err());
        assert!(parse_axis("x=1:2:1000000000000").unwrap_err().contains("more than a sweep's 1000000 cases"));
        let thousand = parse_axis("x=1:2:1000").unwrap();
        let e = case_count(&[thousand.clone(), thousand.clone(), thousand]).unwrap_err();
        assert!(e.starts_with("1000 x 1000 x 1000 values make more than 1000000 cases"), "{e}");
        let c = cases(&[a, parse_axis("analysis.dt=0.01,0.02").unwrap()]);
        assert_eq!(c.len(), 6);
        assert_eq!(c[1], ["links.rod.length=0.3", "analysis.dt=0.02"]);
    }
}
