//! The `gmsm` binary: outputs, exit codes and messages.

use std::process::Command;

use crate::common::csv_lines;

pub(crate) fn gmsm(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_gmsm")).args(args).output().expect("run gmsm")
}

pub(crate) fn tmp(name: &str) -> String {
    let dir = std::env::temp_dir().join(format!("gmsm-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name).to_string_lossy().into_owned()
}

#[test]
fn run_writes_csv_and_json_and_prints_a_summary() {
    let csv = tmp("sc.csv");
    let out = gmsm(&["run", "slider_crank", "--t-end", "0.2", "--output", &csv]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    for part in ["40 steps", "Newton iterations", "energy drift", "slider.x", "wall", "error estimate"] {
        assert!(stdout.contains(part), "summary lacks {part}: {stdout}");
    }
    let text = std::fs::read_to_string(&csv).unwrap();
    let header = text.lines().next().unwrap();
    assert!(header.starts_with("t,slider.x,slider.y,crank.psi"), "{header}");
    assert!(header.ends_with("energy.kinetic,energy.strain,energy.potential,energy.input_work,energy.total"));
    // The header, 41 rows, and how the run ended.
    assert_eq!(text.lines().count(), 43);
    assert_eq!(text.lines().last(), Some("# gmsm: finished at t = 0.200000 s after 40 steps"));
    let json = tmp("sc.json");
    let out = gmsm(&["run", "slider_crank", "--t-end", "0.05", "--dt", "0.0025", "--quiet", "-o", &json]);
    assert!(out.status.success());
    assert!(out.stdout.is_empty(), "--quiet prints nothing");
    let j = std::fs::read_to_string(&json).unwrap();
    assert!(
        j.starts_with("{\"columns\": [\"t\", ") && j.contains("\"steps\": 20"),
        "{}",
        &j[..200.min(j.len())]
    );
    // The JSON carries the error estimate the summary prints, per column; without the estimate
    // it has none.
    let doc: serde_json::Value = serde_json::from_str(&j).unwrap();
    let e = &doc["error_estimate"];
    assert!(e["columns"]["slider.x"]["time_max"].as_f64().unwrap() > 0.0, "{e}");
    assert!(e["time_order"] == 2 && e["space_from"] == "2d_2dt" && e["time_until"].is_null(), "{e}");
    let out = gmsm(&["run", "slider_crank", "--t-end", "0.05", "--no-estimate", "--quiet", "-o", &json]);
    assert!(out.status.success());
    let doc: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert!(doc.get("error_estimate").is_none() && doc.get("stats").is_some());
    assert_eq!(doc["ended"], "finished at t = 0.050000 s after 10 steps");
}

#[test]
fn check_scenes_and_show() {
    let out = gmsm(&["check", "four_bar"]);
    assert!(out.status.success());
    let s = String::from_utf8_lossy(&out.stdout);
    assert!(s.contains("equations 18 = states 18"), "{s}");
    let out = gmsm(&["scenes"]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("spin_up_case2"));
    let out = gmsm(&["show", "cantilever"]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("[[links]]"));
    assert_eq!(gmsm(&["show", "nope"]).status.code(), Some(2));
}

#[test]
fn bad_input_exits_2_with_a_located_message() {
    let path = tmp("bad.toml");
    let text =
        gmsm_mechanism::builtin::text("slider_crank").unwrap().replace("length = 0.2", "length = -0.2");
    std::fs::write(&path, text).unwrap();
    let out = gmsm(&["run", &path]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(&path) && err.contains("links[0] \"crank\"") && err.contains("length"), "{err}");
    let out = gmsm(&["run", "slider_crank", "--dt=-1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("[analysis] dt"));
    assert_eq!(gmsm(&["run", "no_such_scene"]).status.code(), Some(2));
}

#[test]
fn a_solver_failure_exits_1_and_keeps_the_steps_computed() {
    let path = tmp("four_bar_newmark.toml");
    let text = gmsm_mechanism::builtin::text("four_bar").unwrap().replace(
        "integrator = { kind = \"generalized_alpha\", rho_inf = 0.9 }",
        "integrator = { kind = \"newmark\", a1 = 0.5, a2 = 0.5 }",
    );
    std::fs::write(&path, text).unwrap();
    let csv = tmp("partial.csv");
    let out = gmsm(&["run", &path, "--quiet", "--output", &csv]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        (err.contains("instability") || err.contains("energy balance broken"))
            && err.contains("stopped at t ="),
        "{err}"
    );
    let rows = std::fs::read_to_string(&csv).unwrap().lines().count();
    assert!(rows > 50, "partial result has {rows} lines");
    // The file ends with how the run ended.
    let last = std::fs::read_to_string(&csv).unwrap().lines().last().unwrap().to_string();
    assert!(last.starts_with("# gmsm: stopped at t = "), "{last}");
    // An output that cannot be written is found before the run, which does not start.
    let out = gmsm(&["run", &path, "--quiet", "--no-estimate", "--output", "no_such_dir/partial.csv"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("cannot write no_such_dir/partial.csv: the directory no_such_dir does not exist"),
        "{err}"
    );
}

#[test]
fn exit_codes_name_bad_input_an_unwritable_output_and_failed_cases() {
    let no_dir = "no_such_dir/out.csv";
    let out = gmsm(&["run", "cantilever", "--output", no_dir]);
    assert_eq!(out.status.code(), Some(2), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot write no_such_dir/out.csv"));
    let out = gmsm(&["path", "cantilever", "--to", "0"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("[path] to: must differ from `from`"));
    // The rubber crank under undamped Newmark runs 0.1 s and fails near 3.4 s (an instability).
    let csv = tmp("failing_sweep.csv");
    let out = gmsm(&["sweep", "slider_crank_rubber", "--set", "analysis.t_end=0.1,4.0", "-q", "-o", &csv]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("1 of 2 cases failed"));
    let table = std::fs::read_to_string(&csv).unwrap();
    assert!(table.contains(",ok,") && table.contains(",failed,"), "{table}");
}

#[test]
fn a_closed_stdout_is_not_a_panic_and_the_file_is_still_written() {
    use std::process::Stdio;
    let csv = tmp("piped.csv");
    let mut child = Command::new(env!("CARGO_BIN_EXE_gmsm"))
        .args(["run", "slider_crank", "--t-end", "0.05", "--no-estimate", "-o", &csv])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run gmsm");
    drop(child.stdout.take()); // the reader goes away before the summary is printed (`| head -0`)
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().filter(|l| !l.starts_with('#')).count(), 12, "{text}");
    assert!(text.ends_with("# gmsm: finished at t = 0.050000 s after 10 steps\n"), "{text}");
}

#[test]
fn precision_prints_a_table_and_writes_its_csv() {
    let csv = tmp("precision.csv");
    let out = gmsm(&["precision", "slider_crank", "--probe", "slider.x", "--t-end", "0.1", "-o", &csv]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("subintervals") && stdout.contains("reference"), "{stdout}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("knob,value,wall_time,max_error,end_error,mean_iterations,failure"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 12, "4 values of each of dt, step, subintervals");
    // Halving dt cuts the error about 4x (Newmark is second order).
    let dt_err: Vec<f64> = rows.iter().filter(|r| r[0] == "dt").map(|r| r[3].parse().unwrap()).collect();
    assert!(dt_err.windows(2).all(|w| w[0] / w[1] > 2.5), "{dt_err:?}");
    let bad = gmsm(&["precision", "slider_crank", "--probe", "nope"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("nope"));
}

#[test]
fn check_shows_what_a_hold_replaces_and_a_static_scene_refuses_time_settings() {
    let out = gmsm(&["check", "four_bar"]);
    let s = String::from_utf8_lossy(&out.stdout);
    assert!(s.contains("force balance x (before t = 0: held x)"), "{s}");
    for flag in ["--dt", "--t-end"] {
        let out = gmsm(&["run", "cantilever", flag, "0.1"]);
        assert_eq!(out.status.code(), Some(2));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("does not apply to a static analysis"), "{err}");
    }
}

/// `gmsm check` says how a dynamic scene is marched, with `λ` at its `dt` and the largest step
/// the shifted march (the default) takes; an undamped integrator's scene is run plain, and says
/// why.
#[test]
fn check_says_how_the_steps_are_marched() {
    let says = |scene: &str, set: &[&str]| {
        let mut args = vec!["check", scene];
        args.extend(set.iter().flat_map(|s| ["--set", s]));
        let out = gmsm(&args);
        assert_eq!(out.status.code(), Some(0));
        let s = String::from_utf8_lossy(&out.stdout).into_owned();
        s.lines().find(|l| l.trim_start().starts_with("march:")).unwrap_or_else(|| panic!("{s}")).to_string()
    };
    let plain = says("hub_strip_move", &["analysis.march=plain"]);
    assert!(plain.contains("plain (λ = 9.2"), "{plain}");
    let shifted = says("hub_strip_move", &[]);
    assert!(shifted.contains("shifted (") && shifted.contains("at most d = 0.038"), "{shifted}");
    let coarse = says("hub_strip_move", &["analysis.step=0.05"]);
    assert!(coarse.contains("plain, the step is too coarse"), "{coarse}");
    let undamped = says("spin_up", &[]);
    assert!(undamped.contains("plain: the integrator leaves its highest modes undamped"), "{undamped}");
}

/// A run's summary counts the steps marched shifted, and when a given step is past the shifted
/// march's limit (marched plain, with the plain march's far larger space error), it names the
/// step that would march shifted; an undamped integrator's run says why instead.
#[test]
fn the_run_summary_says_how_many_steps_were_marched_shifted_and_what_would_march_the_rest() {
    let csv = tmp("marched.csv");
    let line = |args: &[&str]| {
        let out = gmsm(&[args, &["--no-estimate", "-o", &csv]].concat());
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let s = String::from_utf8_lossy(&out.stdout).into_owned();
        s.lines().find(|l| l.contains("shifted march")).unwrap_or_else(|| panic!("{s}")).to_string()
    };
    let all = line(&["run", "strip_pendulum", "--t-end", "0.02"]);
    assert!(all.contains("10 of the 10 steps") && !all.contains("plain"), "{all}");
    // λ = 52 at dt = 2.5e-4: d = 0.007 (0.0069 on the automatic grid) has λ d = 0.36.
    let coarse = line(&["run", "strip_pendulum", "--dt", "2.5e-4", "--step", "0.007", "--t-end", "0.005"]);
    assert!(coarse.contains("0 of the 20 steps") && coarse.contains("analysis.step <= 0.0068"), "{coarse}");
    let undamped = line(&["run", "spin_up", "--t-end", "0.01"]);
    assert!(undamped.contains("highest modes undamped"), "{undamped}");
}

#[test]
fn the_run_summary_measures_the_drift_against_the_energy_in_play() {
    let csv = tmp("pendulum.csv");
    let out = gmsm(&["run", "flexible_pendulum", "--t-end", "1.0", "--no-estimate", "-o", &csv]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let s = String::from_utf8_lossy(&out.stdout);
    // m g L / 2 = 0.530 J is in play (the scale was 2.2e-308 J, the relative drift 1e303).
    let line = s.lines().find(|l| l.contains("energy drift")).unwrap();
    assert!(line.contains("of the 5.297") && line.contains("J in play"), "{line}");
}

#[test]
fn the_run_summary_notes_an_rk4_step_too_coarse_for_the_stiffness() {
    // The very flexible pendulum at dt = 1e-3 with d = 0.005: N = 105 subintervals of two RK4
    // steps, lambda h = 1.49 (at lambda h = 1.0 the full run fails at 0.33 s). The note names
    // the step that resolves it.
    let csv = tmp("very_flexible.csv");
    let args = ["run", "very_flexible_pendulum", "--dt", "1e-3", "--step", "0.005", "--t-end", "0.005"];
    let out = gmsm(&[&args[..], &["--no-estimate", "-o", &csv]].concat());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let s = String::from_utf8_lossy(&out.stdout);
    let line = s.lines().find(|l| l.contains("note: the RK4 step")).unwrap_or_else(|| panic!("{s}"));
    assert!(line.contains("lambda h = 1.49") && line.contains("analysis.step <= 9.6e-4"), "{line}");
    let shipped = gmsm(&["run", "very_flexible_pendulum", "--t-end", "0.001", "--no-estimate", "-o", &csv]);
    assert!(!String::from_utf8_lossy(&shipped.stdout).contains("note: the RK4 step"));
}

#[test]
fn modes_prints_the_table_and_writes_csv_and_json() {
    let csv = tmp("guide.modes.csv");
    let out = gmsm(&["modes", "compliant_guide", "--count", "3", "-o", &csv]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    for part in ["3 modes", "frequency (Hz)", "elastic", "stable"] {
        assert!(stdout.contains(part), "summary lacks {part}: {stdout}");
    }
    let table = std::fs::read_to_string(&csv).unwrap();
    assert!(table.starts_with("mode,omega2,frequency,kind\n1,"), "{table}");
    assert_eq!(table.lines().count(), 4);
    let shapes = std::fs::read_to_string(tmp("guide.modes.shape.csv")).unwrap();
    assert!(shapes.starts_with("mode,link,u,dx,dy,dpsi\n1,left,"), "{}", &shapes[..80]);
    let json = tmp("guide.modes.json");
    assert!(gmsm(&["modes", "compliant_guide", "-c", "2", "-o", &json]).status.success());
    let j = std::fs::read_to_string(&json).unwrap();
    assert!(j.contains("\"unstable\":0") && j.contains("\"kind\":\"elastic\""), "{}", &j[..200]);
    // Bad input, as on every command.
    assert_eq!(gmsm(&["modes", "compliant_guide", "--count", "0"]).status.code(), Some(2));
}

#[test]
fn path_traces_a_static_scene_and_writes_its_rows() {
    let csv = tmp("cantilever.path.csv");
    let out = gmsm(&["path", "cantilever", "--to", "0.5", "-o", &csv]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("path points") && stdout.contains("end value"), "{stdout}");
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with("lambda,"), "{}", &text[..60]);
    let last = text.lines().last().unwrap();
    assert!(last.starts_with("5.000000000000e-1,") && last.ends_with(",0,end"), "{last}");
    let shapes = std::fs::read_to_string(tmp("cantilever.path.shape.csv")).unwrap();
    assert!(shapes.starts_with("point,link,u,x,y,"));
    // A dynamic scene has no load path: bad input.
    let out = gmsm(&["path", "slider_crank"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("static scene"));
}

/// `--set KEY=VALUE` overrides a scene value by dotted path before it is validated: a changed
/// stiffness changes the run; a path that names nothing, or a value out of range, exits 2 with
/// the override named.
#[test]
fn set_overrides_scene_values_by_dotted_path() {
    let (stiff, soft) = (tmp("stiff.csv"), tmp("soft.csv"));
    for (e, file) in [("70e9", &stiff), ("7e9", &soft)] {
        let set = format!("materials.aluminium.E={e}");
        let out = gmsm(&[
            "run",
            "slider_crank",
            "--set",
            &set,
            "--set",
            "analysis.t_end=0.2",
            "-q",
            "--no-estimate",
            "-o",
            file,
        ]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    }
    let read = |f: &str| std::fs::read_to_string(f).unwrap();
    let last = |f: &str| csv_lines(&read(f)).last().unwrap().to_string();
    assert_eq!(csv_lines(&read(&stiff)).len(), 42, "t_end = 0.2 s: 40 steps");
    assert_ne!(last(&stiff), last(&soft), "a softer rod moves differently");
    for (set, says) in [
        ("links.shaft.length=0.3", "override `links.shaft.length`: no `links` entry named \"shaft\""),
        ("materials.aluminium.E=-1", "E"),
        ("analysis.t_end", "give KEY=VALUE"),
        // A key the table does not take, or a value of the wrong type: the override is named,
        // not a line of the edited text.
        ("links.rod.lenth=1", "override `links.rod.lenth`: unknown field `lenth`, expected one of"),
        ("links.rod.length=abc", "override `links.rod.length`: invalid type: string \"abc\""),
    ] {
        let out = gmsm(&["check", "slider_crank", "--set", set]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{set}: {stderr}");
        assert!(stderr.contains("builtin:slider_crank") && stderr.contains(says), "{set}: {stderr}");
    }
}

/// `gmsm sweep`: the cartesian product of `--set` values, a row per case in case order, each
/// row's final slider position that of a single run with the same values; a case that fails is
/// a row with its status (exit 1); a path that names nothing fails before any case (exit 2).
#[test]
fn sweep_runs_the_cartesian_product_and_rows_equal_single_runs() {
    let csv = tmp("sweep.csv");
    let out = gmsm(&[
        "sweep",
        "slider_crank",
        "--set",
        "analysis.t_end=0.1",
        "--set",
        "materials.aluminium.E=7e9:70e9:3",
        "--set",
        "links.crank.damping=[0.0, 0.0],[0.5, 0.5]",
        "-j",
        "2",
        "-o",
        &csv,
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).contains("6 cases on 2 threads"));
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines = csv_lines(&text);
    assert_eq!(lines.len(), 7);
    assert_eq!(text.lines().last(), Some("# gmsm: finished: 6 cases, 0 failed"));
    let header: Vec<&str> = lines[0].split(',').collect();
    assert_eq!(&header[..3], ["analysis.t_end", "materials.aluminium.E", "links.crank.damping"]);
    let final_x = header.iter().position(|h| *h == "slider.x.final").expect("a summary column");
    // Row 3 (from 0): E = 38.5e9 (second value), damping [0.5, 0.5] (second).
    let single = tmp("single.csv");
    let out = gmsm(&[
        "run",
        "slider_crank",
        "--set",
        "analysis.t_end=0.1",
        "--set",
        "materials.aluminium.E=38500000000.0",
        "--set",
        "links.crank.damping=[0.5, 0.5]",
        "-q",
        "--no-estimate",
        "-o",
        &single,
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let run = std::fs::read_to_string(&single).unwrap();
    let x_end: f64 = csv_lines(&run).last().unwrap().split(',').nth(1).unwrap().parse().unwrap();
    // The row's cells, split at the commas outside quotes.
    let mut cells = vec![String::new()];
    let mut quoted = false;
    for c in lines[4].chars() {
        match c {
            '"' => quoted = !quoted,
            ',' if !quoted => cells.push(String::new()),
            _ => cells.last_mut().unwrap().push(c),
        }
    }
    assert_eq!(cells.len(), header.len());
    assert_eq!((cells[1].as_str(), cells[2].as_str()), ("38500000000.0", "[0.5, 0.5]"));
    let swept: f64 = cells[final_x].parse().unwrap();
    assert!((swept - x_end).abs() <= 1e-12 * x_end.abs(), "{swept} vs {x_end}");
    assert!(!header.contains(&"slider.x.error"), "no estimate unless asked");

    // --estimate: each row gets the estimate's columns, the same as a single run's.
    let out = gmsm(&["sweep", "slider_crank", "--set", "analysis.t_end=0.1", "--estimate", "-q", "-o", &csv]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&csv).unwrap();
    let (header, row) = (text.lines().next().unwrap(), text.lines().nth(1).unwrap());
    let k = header.split(',').position(|h| h == "slider.x.error").expect("an error column");
    let swept_error: f64 = row.split(',').nth(k).unwrap().parse().unwrap();
    let json = tmp("single.json");
    let out = gmsm(&["run", "slider_crank", "--set", "analysis.t_end=0.1", "-q", "-o", &json]);
    assert!(out.status.success());
    let doc: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let e = &doc["error_estimate"]["columns"]["slider.x"];
    let single_error = e["space_max"].as_f64().unwrap() + e["time_max"].as_f64().unwrap();
    assert!((swept_error - single_error).abs() <= 1e-9 * single_error, "{swept_error} vs {single_error}");

    let out = gmsm(&[
        "sweep",
        "slider_crank",
        "--set",
        "analysis.t_end=0.05",
        "--set",
        "analysis.dt=0.005,-1",
        "-q",
        "-o",
        &csv,
    ]);
    assert_eq!(out.status.code(), Some(2), "a bad value fails before any case runs");
    let out = gmsm(&["sweep", "slider_crank", "--set", "links.shaft.length=0.3,0.4", "-q", "-o", &csv]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no `links` entry named \"shaft\""));
}

#[test]
fn a_run_to_a_tolerance_reports_its_search_in_the_summary_and_the_json() {
    let json = tmp("tol.json");
    let tol = ["--set", "analysis.tolerance=1e-4", "--set", "analysis.tolerance_on=[\"slider.x\"]"];
    let out = gmsm(&[&["run", "slider_crank", "-o", &json][..], &tol[..]].concat());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("tolerance 1.0e-4 on slider.x: met with dt ="), "{stdout}");
    let j: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let report = &j["tolerance"];
    assert!(report["met"] == true && report["attempts"].is_array(), "{report}");
    // The chosen attempt's estimate comes along, below the tolerance.
    let e = &j["error_estimate"]["columns"]["slider.x"];
    let total = e["space_max"].as_f64().unwrap() + e["time_max"].as_f64().unwrap();
    assert!(total <= 1e-4, "{e}");
    let out = gmsm(&[
        "run",
        "slider_crank",
        "--set",
        "analysis.tolerance=1e-4",
        "--set",
        "analysis.tolerance_on=[\"slider.z\"]",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("tolerance_on") && err.contains("slider.z") && err.contains("slider.x"), "{err}");
}

#[test]
fn an_extrapolated_run_says_so_and_a_tolerance_steers_by_its_estimate() {
    let json = tmp("x.json");
    let set = ["--set", "analysis.extrapolate=true", "--t-end", "0.2"];
    let out = gmsm(&[&["run", "slider_crank", "--no-estimate", "-o", &json][..], &set[..]].concat());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("--no-estimate is ignored") && stdout.contains("values extrapolated"),
        "{stdout}"
    );
    let j: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert!(j["error_estimate"]["extrapolated"] == true, "{}", j["error_estimate"]);
    // The extrapolated values' own error, from the (d, 4 dt) run, below the run's.
    let c = &j["error_estimate"]["columns"]["slider.x"];
    assert!(c["extrapolated_max"].as_f64().unwrap() < c["time_max"].as_f64().unwrap(), "{c}");
    assert_eq!(j["data"]["t"].as_array().unwrap().len(), 41, "every row of the run");
    // With a tolerance the search steers by the extrapolated values' estimate.
    let out = gmsm(
        &[&["run", "slider_crank", "-o", &json, "--set", "analysis.tolerance=1e-5"][..], &set[..]].concat(),
    );
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("tolerance 1.0e-5") && stdout.contains("of the extrapolated values"), "{stdout}");
    let j: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let report = &j["tolerance"];
    let chosen = &report["attempts"][report["chosen"].as_u64().unwrap() as usize];
    assert!(chosen["extrapolated_error"].as_f64().unwrap() <= 0.5e-5, "{report}");
}

#[test]
fn a_run_extrapolated_in_space_says_so_and_a_wrong_value_is_named() {
    let json = tmp("xs.json");
    let args = ["run", "four_bar", "-o", &json, "--t-end", "0.05", "--dt", "0.00125", "--step", "0.01"];
    let out = gmsm(&[&args[..], &["--set", "analysis.extrapolate=space"][..]].concat());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("values extrapolated out of their space error"), "{stdout}");
    let j: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let e = &j["error_estimate"];
    assert!(e["extrapolated"] == true && e["extrapolation"] == "space" && e["space_from"] == "2d_dt", "{e}");
    // What is left is the run's time error (and a remainder of higher order in space).
    let c = &e["columns"]["B.dx"];
    let (left, time) = (c["extrapolated_max"].as_f64().unwrap(), c["time_max"].as_f64().unwrap());
    assert!(left > 0.5 * time && left < 2.0 * time, "{c}");
    let out = gmsm(&[&args[..], &["--set", "analysis.extrapolate=time"][..]].concat());
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("[analysis] extrapolate") && err.contains("\"space\""), "{err}");
}

/// A sweep over one entry of a vector (`joints.tip.force.1`, the tip force's y): each row is the
/// run with that whole vector; case values and counts are plain CSV cells (no quotes, no
/// exponent), a vector's cell quoted.
#[test]
fn a_sweep_ranges_one_entry_of_a_vector() {
    let csv = tmp("vector_sweep.csv");
    let out = gmsm(&["sweep", "cantilever", "--set", "joints.tip.force.1=-1:-3:2", "-q", "-o", &csv]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines = csv_lines(&text);
    let header: Vec<&str> = lines[0].split(',').collect();
    let (dy, iterations) = (
        header.iter().position(|h| *h == "tip.dy").unwrap(),
        header.iter().position(|h| *h == "newton.iterations").unwrap(),
    );
    let row: Vec<&str> = lines[2].split(',').collect();
    assert_eq!((header[0], row[0]), ("joints.tip.force.1", "-3.0"), "{text}");
    assert!(row[iterations].parse::<u32>().is_ok(), "a count: {}", row[iterations]);
    let single = tmp("vector_single.csv");
    let out = gmsm(&["run", "cantilever", "--set", "joints.tip.force=[0.0, -3.0]", "-q", "-o", &single]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let run = std::fs::read_to_string(&single).unwrap();
    let run_header: Vec<&str> = csv_lines(&run)[0].split(',').collect();
    let k = run_header.iter().position(|h| *h == "tip.dy").unwrap();
    let direct = csv_lines(&run)[1].split(',').nth(k).unwrap().to_string();
    assert_eq!(row[dy], direct);
    let out = gmsm(&["sweep", "cantilever", "--set", "joints.tip.force.2=1.0", "-q", "-o", &csv]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("an array of 2 entries"));
}

/// Every command that writes a file takes `-o` and `-q` alike: `--quiet` leaves stdout empty,
/// and its `--help` says what it writes.
#[test]
fn the_same_flags_mean_the_same_on_every_command() {
    let cases: [(&str, &[&str]); 5] = [
        ("run", &["slider_crank", "--t-end", "0.02"]),
        ("path", &["cantilever", "--to", "0.1"]),
        ("modes", &["cantilever", "--count", "1"]),
        ("precision", &["slider_crank", "--t-end", "0.02"]),
        ("sweep", &["cantilever", "--set", "joints.tip.force=[0.0,1.0]", "--jobs", "1"]),
    ];
    for (command, args) in cases {
        let help = gmsm(&[command, "--help"]);
        let help = String::from_utf8_lossy(&help.stdout);
        for part in ["-o, --output", "-q, --quiet", "Writes:\n  OUTPUT (default"] {
            assert!(help.contains(part), "gmsm {command} --help lacks {part:?}:\n{help}");
        }
        let output = tmp(&format!("flags-{command}.csv"));
        let mut all = vec![command];
        all.extend_from_slice(args);
        all.extend_from_slice(&["-q", "-o", &output]);
        let out = gmsm(&all);
        assert!(out.status.success(), "gmsm {all:?}: {}", String::from_utf8_lossy(&out.stderr));
        assert!(out.stdout.is_empty(), "gmsm {all:?} -q printed {}", String::from_utf8_lossy(&out.stdout));
        assert!(std::path::Path::new(&output).exists(), "gmsm {all:?} wrote no {output}");
    }
}
