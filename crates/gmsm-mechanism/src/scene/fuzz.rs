//! A small deterministic mutation fuzzer over the shipped scenes and the keys no shipped scene
//! uses ([`super::tests`] holds that corpus): every mutated scene loads to a model or a located
//! error, and every model solves briefly to finite numbers or a typed error, never a panic.

use super::from_toml;
use super::tests::{
    FLOATING, HELD, MOTION_INPUTS, RIGID_AND_SAMPLED, SHAPES, crank_with_bodies, crank_with_torque,
    slider_crank,
};
use crate::builtin;
use crate::joints::check_equation_counts;
use crate::model::Model;

/// What a user gets from a scene that loaded: a static solve, or three time steps, must give
/// finite numbers or a typed error, never a panic (checked by the fuzzer's `catch_unwind`).
fn solve_briefly(mut m: Model, thorough: bool, modes: bool) {
    // A scene turning steadily: its modes about the rotation (with the Coriolis force).
    if modes
        && thorough
        && let Ok(r) = crate::modes::natural_modes(&m, 1)
    {
        assert!(r.modes.iter().all(|md| md.omega2.is_finite()), "non-finite frequency");
    }
    // A mutated step of 1e-6 makes the count's dozens of marches take half a minute.
    let thorough = thorough && m.analysis.step >= 1e-4;
    if !m.analysis.dynamic {
        // The stability count (10-50 times a solve) and the modes on the thorough solves only.
        m.analysis.stability = thorough;
        if let Ok(r) = crate::statics::solve_static(&m) {
            assert!(r.probes.iter().all(|(_, v)| v.is_finite()), "{:?}", r.probes);
            assert!(r.unknowns.iter().all(|v| v.is_finite()));
        }
        // A scene with a path (the shapes scene's): a few of its points, and its lowest mode.
        if let Some(p) = &m.path {
            let p = crate::model::PathSettings {
                max_points: p.max_points.min(4),
                stability: p.stability && thorough,
                ..p.clone()
            };
            if let Ok(r) = crate::path::trace_path(&m, &p) {
                assert!(r.points.iter().all(|pt| pt.lambda.is_finite()), "non-finite load factor");
            }
            if thorough && let Ok(r) = crate::modes::natural_modes(&m, 1) {
                assert!(r.modes.iter().all(|md| md.omega2.is_finite()), "non-finite frequency");
            }
        }
        return;
    }
    let t_end = 3.0 * m.analysis.dt;
    if !(t_end.is_finite() && t_end > 0.0) {
        return;
    }
    // A mutated step below 1e-4 makes even three steps take tens of seconds (5e-6 on the crank
    // with bodies: 44 s) and reaches no code a coarser one does not: the scene was read and
    // checked at its own step above; the run goes at 1e-4.
    m.analysis.step = m.analysis.step.max(1e-4);
    m.analysis.t_end = t_end;
    if let Some(tolerance) = m.analysis.tolerance.clone() {
        // The search: every attempt a few steps long, any outcome but a panic or a NaN.
        let Ok(mut sim) = crate::stepping::Simulation::new(m) else { return };
        let run = crate::accuracy::run_to_tolerance(&mut sim, &tolerance, Some(t_end), |_, _| {});
        if let Ok(r) = run.outcome {
            assert!(r.rows.iter().all(|row| row.iter().all(|v| v.is_finite())), "non-finite row");
        }
        return;
    }
    let extrapolate = m.analysis.extrapolate.is_on();
    let Ok(mut sim) = crate::stepping::Simulation::new(m) else { return };
    if extrapolate {
        // The run, its companions and their extrapolation: finite values or a note.
        let (run, _) = crate::accuracy::run_with_error_estimate(&mut sim, Some(t_end), |_, _| {});
        if let Ok(r) = run {
            assert!(r.rows.iter().all(|row| row.iter().all(|v| v.is_finite())), "non-finite row");
        }
        return;
    }
    let rows = match sim.run(Some(t_end)) {
        Ok(r) => r.rows,
        Err(f) => f.partial.rows,
    };
    for row in rows {
        assert!(row.iter().all(|v| v.is_finite()), "non-finite result row {row:?}");
    }
}

/// One to three mutations of a scene's lines (see [`fuzz`]), drawn by
/// `next(n)` (a number below `n`).
fn mutate(lines: &mut Vec<String>, next: &mut impl FnMut(usize) -> usize) {
    let specials =
        ["-1.0", "0.0", "-0.0", "nan", "inf", "-inf", "1e308", "1e-308", "\"x\"", "[]", "{}", "true"];
    for _ in 0..1 + next(3) {
        let i = next(lines.len());
        match next(8) {
            0 => {
                lines.remove(i);
            }
            1 => {
                let l = lines[i].clone();
                lines.insert(i, l);
            }
            2 => {
                let j = next(lines.len());
                lines.swap(i, j);
            }
            3 => {
                if let Some((k, _)) = lines[i].split_once(" = ") {
                    lines[i] = format!("{k} = {}", specials[next(specials.len())]);
                }
            }
            4 => {
                let cut = next(lines[i].len() + 1);
                lines[i].truncate(cut);
            }
            5 => lines.insert(i, format!("bogus_{} = 1", next(100))),
            // A vector of the wrong length: an entry more (a 3D habit) or one less.
            6 => {
                if let (Some(open), Some(close)) = (lines[i].find('['), lines[i].rfind(']')) {
                    lines[i] = if next(2) == 0 {
                        format!("{}, 0.0{}", &lines[i][..close], &lines[i][close..])
                    } else {
                        let inner = &lines[i][open + 1..close];
                        let kept = inner.rsplit_once(',').map_or("", |(a, _)| a);
                        format!("{}{kept}{}", &lines[i][..=open], &lines[i][close..])
                    };
                }
            }
            // A number in the wrong unit: a thousand times too large or too small.
            _ => {
                if let Some((k, v)) = lines[i].split_once(" = ") {
                    if let Ok(x) = v.split('#').next().unwrap_or("").trim().parse::<f64>() {
                        let factor = [1e3, 1e-3, 1e6, 1e-6][next(4)];
                        lines[i] = format!("{k} = {:e}", x * factor);
                    }
                }
            }
        }
        if lines.is_empty() {
            break;
        }
    }
}

/// The shipped cantilever in numbers without units (`[scene] units = "none"`): no warnings.
fn unit_free() -> String {
    let text = builtin::text("cantilever")
        .expect("shipped")
        .replace("[scene]", "[scene]\nunits = \"none\"")
        .replace("E = 200e9", "E = 1.0")
        .replace("rho = 7850.0", "rho = 1.0")
        .replace("rectangle = { b = 0.02, t = 0.001 }", "A = 1.0\nI = 1.0")
        .replace("length = 0.5", "length = 1.0")
        .replace("force = [0.0, 13.333333333333334]", "force = [0.0, 10.0]");
    assert!(from_toml(&text, "corpus.toml").expect("the corpus loads").warnings.is_empty());
    text
}

/// The spin-up beam turning steadily with a tip mass: its modes are about the rotation.
fn spinning_blade() -> String {
    let text = builtin::text("spin_up")
        .expect("shipped")
        .replace("kind = \"spin_up\"\nomega = 2.0\nramp_time = 15.0", "kind = \"ramp\"\nrate = 2.0")
        .replacen("ends = [\"beam.end\"]", "ends = [\"beam.end\"]\nmass = 0.5", 1);
    assert!(text.contains("rate = 2.0") && text.contains("mass = 0.5"));
    text
}

/// A small deterministic mutation fuzzer: shipped scenes with lines deleted, duplicated,
/// swapped or truncated, numbers replaced by extreme values or scaled as by a unit mistake, and
/// vectors given an entry more or less. Every outcome must be a model or a located error, and
/// every model must solve briefly ([`solve_briefly`]) to finite numbers or a typed error; a
/// panic fails the test.
///
/// `cargo test -p gmsm-mechanism fuzz` runs 400 mutations per scene, in [`PARTS`] tests of a
/// quarter each (each its own sequence of mutations, so that a test runner spreads them over
/// the cores); `GMSM_FUZZ_ROUNDS=100000` a longer campaign, and `GMSM_FUZZ_SEED=K` (K = 1, 2, …)
/// other sequences, so that a campaign can also run in several processes.
fn fuzz(part: u64) {
    let rounds: usize = std::env::var("GMSM_FUZZ_ROUNDS").ok().and_then(|s| s.parse().ok()).unwrap_or(400);
    let seed: u64 = std::env::var("GMSM_FUZZ_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(0);
    let stream = seed.wrapping_mul(PARTS).wrapping_add(part);
    let mut state: u64 = (0x9e37_79b9_7f4a_7c15 ^ stream.wrapping_mul(0xd1b5_4a32_d192_ed03)) | 1;
    let mut next = move |n: usize| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state % n.max(1) as u64) as usize
    };
    let rounds = rounds.div_ceil(PARTS as usize);
    let (mut ok, mut rejected) = (0, 0);
    // The shipped scenes, and the keys no shipped scene uses yet.
    let (motion_inputs, bodies) = (crank_with_torque(MOTION_INPUTS), crank_with_bodies());
    let tolerance = slider_crank()
        .replace("step = 0.005", "step = 0.005\ntolerance = 1e-4\ntolerance_on = [\"slider.x\"]");
    let extrapolated = slider_crank().replace("step = 0.005", "step = 0.005\nextrapolate = true");
    let extrapolated_to = extrapolated.replace("extrapolate = true", "extrapolate = true\ntolerance = 1e-6");
    let space_extrapolated = extrapolated.replace("extrapolate = true", "extrapolate = \"space\"");
    let space_extrapolated_to = extrapolated_to.replace("extrapolate = true", "extrapolate = \"space\"");
    let (unit_free, spinning) = (unit_free(), spinning_blade());
    let shifted =
        builtin::text("hub_strip_move").unwrap().replace("[analysis]", "[analysis]\nmarch = \"shifted\"");
    let corpus = builtin::SCENES.iter().copied().chain([
        ("motion_inputs", motion_inputs.as_str()),
        ("bodies", bodies.as_str()),
        ("rigid_and_sampled", RIGID_AND_SAMPLED),
        ("shapes", SHAPES),
        ("held", HELD),
        ("floating", FLOATING),
        ("stops", STOPS),
        ("impacts", IMPACTS),
        ("tolerance", tolerance.as_str()),
        ("extrapolated", extrapolated.as_str()),
        ("extrapolated_to_tolerance", extrapolated_to.as_str()),
        ("space_extrapolated", space_extrapolated.as_str()),
        ("space_extrapolated_to_tolerance", space_extrapolated_to.as_str()),
        ("unit_free", unit_free.as_str()),
        ("spinning", spinning.as_str()),
        ("shifted", shifted.as_str()),
    ]);
    for (name, text) in corpus {
        for _ in 0..rounds {
            let mut lines: Vec<String> = text.lines().map(String::from).collect();
            mutate(&mut lines, &mut next);
            let mutated = lines.join("\n");
            // One in eight solves also counts stability and finds a mode (the slow part).
            let thorough = next(8) == 0;
            let outcome = std::panic::catch_unwind(|| match from_toml(&mutated, "fuzz.toml") {
                Ok(m) => {
                    let _ = crate::joints::JointSet::of(&m);
                    let counted = check_equation_counts(&m).map(|_| true);
                    if counted.is_ok() {
                        solve_briefly(m, thorough, name == "spinning");
                    }
                    counted
                }
                Err(e) => {
                    assert!(e.to_string().starts_with("fuzz.toml: "), "unlocated error: {e}");
                    Ok(false)
                }
            });
            match outcome {
                Ok(Ok(true)) => ok += 1,
                Ok(_) => rejected += 1,
                Err(_) => panic!("scene {name} mutated into a panic:\n{mutated}"),
            }
        }
    }
    eprintln!(
        "fuzz (seed {seed}, part {part} of {PARTS}): {ok} mutated scenes loaded, {rejected} rejected with located errors, no panic"
    );
    assert!(ok > 0 && rejected > 0, "ok {ok}, rejected {rejected}");
}

/// How many tests share the fuzzer's rounds.
const PARTS: u64 = 4;

#[test]
fn fuzzed_scenes_never_panic_part_0() {
    fuzz(0);
}

#[test]
fn fuzzed_scenes_never_panic_part_1() {
    fuzz(1);
}

#[test]
fn fuzzed_scenes_never_panic_part_2() {
    fuzz(2);
}

#[test]
fn fuzzed_scenes_never_panic_part_3() {
    fuzz(3);
}

/// A run with a stop that strikes and a contact (its `restitution`).
const IMPACTS: &str = r#"
[scene]
name = "impacts"
[analysis]
t_end = 0.5
dt = 0.002
gravity = [0.0, -9.81]
[materials.steel]
E = 200e9
rho = 7850.0
[sections.strip]
rectangle = { b = 0.02, t = 0.004 }
[[links]]
name = "bar"
length = 0.5
start = [0.0, 0.0]
rigid = true
mass = 2.0
inertia = 0.1
[[links]]
name = "arm"
length = 0.5
material = "steel"
section = "strip"
start = [1.0, 0.0]
[[joints]]
name = "pivot"
kind = "ground"
ends = ["bar.start"]
rotation = "free"
stops = [-1.5707963267948966, 1.0]
restitution = 0.5
[[joints]]
name = "tip"
kind = "free"
ends = ["bar.end"]
[[joints]]
name = "hinge"
kind = "ground"
ends = ["arm.start"]
rotation = "free"
[[joints]]
name = "arm_tip"
kind = "free"
ends = ["arm.end"]
touches = "floor"
restitution = 1.0
[[obstacles]]
name = "floor"
kind = "line"
point = [1.0, -0.3]
normal = [0.0, 1.0]
"#;

/// Stops on a free hub (with a spring), on a pin without a spring and on a slider, and
/// obstacles: a finger pressed onto its hub's stop, a tip link turned onto its pin's stop, a
/// post pushed into its slider's end stop and its top against a wall (and a peg no end
/// touches, for the mutations to point one at).
const STOPS: &str = r#"
[scene]
name = "stops"
[analysis]
kind = "static"
subintervals = 2
[materials.steel]
E = 200e9
rho = 7850.0
[sections.leaf]
rectangle = { b = 0.01, t = 0.0005 }
[[links]]
name = "finger"
length = 0.08
material = "steel"
section = "leaf"
start = [0.0, 0.0]
[[links]]
name = "nail"
length = 0.02
material = "steel"
section = "leaf"
start = [0.08, 0.0]
[[links]]
name = "post"
length = 0.05
material = "steel"
section = "leaf"
start = [0.0, -0.1]
angle_deg = 90.0
[[joints]]
name = "root"
kind = "ground"
ends = ["finger.start"]
rotation = "free"
spring = { stiffness = 0.05 }
stops = [-0.05, 0.2]
[[joints]]
name = "knuckle"
kind = "pin"
ends = ["finger.end", "nail.start"]
stops = [-0.3, inf]
[[joints]]
name = "tip"
kind = "free"
ends = ["nail.end"]
force = [0.0, -2.0]
[[joints]]
name = "base"
kind = "slider"
ends = ["post.start"]
axis = [1.0, 0.0]
rotation = "clamped"
stops = [-0.01, 0.02]
[[joints]]
name = "top"
kind = "free"
ends = ["post.end"]
force = [0.5, 0.0]
touches = "wall"
[[obstacles]]
name = "wall"
kind = "line"
point = [0.0205, 0.0]
normal = [-1.0, 0.0]
friction = 0.2
[[obstacles]]
name = "peg"
kind = "circle"
center = [0.2, -0.1]
radius = 0.01
move = [0.0, 0.05]
[path]
to = 1.0
"#;
