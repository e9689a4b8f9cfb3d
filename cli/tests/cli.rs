//! The command line's contract: JSON on stdout, and exit code 2 with one line for bad input.

use std::process::Command;

fn scatter(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_scatter"))
        .args(args)
        .output()
        .expect("scatter runs")
}

#[test]
fn bad_input_exits_2_with_one_line() {
    for args in [
        &["bogus"][..],
        &["free", "--amplitude", "9"],
        &["free", "--frequency", "nan"],
        &["trial", "--place", "1,2,3"],
        &["trial", "--gap", "-1", "--posts", "row"],
        &["trial", "--grid", "--trials", "10", "--index", "10"],
        &["model", "--eta-bins", "0"],
        &[
            "remap",
            "--single",
            "/nonexistent.json",
            "--row",
            "/nonexistent.json",
        ],
        &["compare", "--ensemble", "/nonexistent.json"],
        &["free", "--config", "/nonexistent.json"],
        &["free", "--duration", "3"],
        &["free", "--time-cap", "0.5"],
        &["free", "--dt", "-1"],
        &["trial", "--radius", "0"],
        &["trial", "--trials", "0"],
        &["ensemble", "--trials", "0"],
        &["ensemble", "--shard", "2/2"],
        &["ensemble", "--threads", "0", "--trials", "2"],
        &["sweep", "--trials", "1"],
        &["sweep", "--gaps", "-1,5", "--trials", "3"],
        &["sweep", "--amplitudes", "0.3,2", "--trials", "3"],
        &["merge", "/nonexistent.json"],
        &["free", "--engine", "compliant", "--stiffness", "0"],
        &["free", "--engine", "compliant", "--torque-limit", "-1"],
        &["sweep", "--torque-limits", "strong", "--trials", "3"],
        &["sweep", "--stiffnesses", "50,-2", "--trials", "3"],
        &["field", "--stiffnesses", "1e9", "--trials", "2"],
        &["free", "--nose-radius", "5"],
        &["bodies", "--segment-counts", "2", "--trials", "3"],
        &["bodies", "--media", "sand", "--trials", "3"],
        &["bodies", "--resume", "--trials", "3"],
        &[
            "field", "--layout", "square", "--fields", "2", "--trials", "2",
        ],
        &["field", "--fields", "0", "--trials", "2"],
    ] {
        refusal(args);
    }
}

/// A bad size of the body is refused naming the option and the value given; a good one is
/// the body's.
#[test]
fn the_body_s_sizes_are_options() {
    let line = refusal(&["free", "--segment-length", "0"]);
    assert!(line.contains("--segment-length 0 cm"), "{line}");
    assert!(line.contains("robot.segment_length"), "{line}");
    let line = refusal(&["free", "--nose-radius", "5"]);
    assert!(line.contains("caps must fit"), "{line}");
    assert!(line.contains("--nose-radius 5 cm"), "{line}");
    // A width whose joints' discs would be under 1 mm names the width.
    let line = refusal(&["free", "--body-width", "0.15"]);
    assert!(line.contains("--body-width 0.15 cm"), "{line}");
    let out = scatter(&[
        "free",
        "--duration",
        "25",
        "--segment-length",
        "6",
        "--body-width",
        "4",
        "--head-length",
        "8",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let value: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let robot = &value["config"]["robot"];
    assert_eq!(robot["segment_length"], 0.06);
    assert_eq!(robot["width"], 0.04);
    assert_eq!(robot["head_length"], 0.08);
    // The joints' discs keep their size against the width: 1.85 cm at 3.2 cm wide.
    let disc = robot["joint_radius"].as_f64().unwrap_or(f64::NAN);
    assert!((disc - 0.0185 * 4.0 / 3.2).abs() < 1e-12, "{disc}");
}

/// A bad servo value is refused naming the option and the value given.
#[test]
fn a_bad_servo_value_names_its_option() {
    let line = refusal(&["free", "--engine", "compliant", "--stiffness", "0"]);
    assert!(line.contains("--stiffness 0"), "{line}");
    assert!(line.contains("servos.stiffness"), "{line}");
    let line = refusal(&["sweep", "--torque-limits", "strong", "--trials", "3"]);
    assert!(line.contains("none"), "{line}");
}

/// Runs `args`, expecting the one-line refusal, and gives that line.
fn refusal(args: &[&str]) -> String {
    let out = scatter(args);
    assert_eq!(out.status.code(), Some(2), "{args:?}");
    assert!(out.stdout.is_empty(), "{args:?}");
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(stderr.trim().lines().count(), 1, "{args:?}: {stderr}");
    stderr
}

#[test]
fn a_crowds_second_body_is_refused_with_the_reason() {
    let line = refusal(&["crowd", "--other-segments", "1", "--pair-trials", "0"]);
    assert!(
        line.contains("second kind") && line.contains("robot.joints"),
        "{line}"
    );
    let line = refusal(&["crowd", "--other-body", "sand"]);
    assert!(line.contains("no body \"sand\""), "{line}");
    let narrow = ["crowd", "--other-segments", "40", "--side", "3.5"];
    let line = refusal(&[&narrow[..], &["--pair-trials", "0"]].concat());
    assert!(line.contains("both bodies"), "{line}");
}

#[test]
fn a_crowds_posts_out_of_range_are_refused_with_the_reason() {
    let line = refusal(&["crowd", "--post-fraction", "0.03", "--post-trials", "1"]);
    assert!(line.contains("--post-trials"), "{line}");
    let line = refusal(&["crowd", "--post-fraction", "0.5", "--pair-trials", "0"]);
    assert!(line.contains("area fraction"), "{line}");
}

#[test]
fn posts_that_yield_are_refused_by_the_option_at_fault() {
    let line = refusal(&["trial", "--tether-stiffness", "50"]);
    assert!(
        line.contains("--tether-stiffness needs --post-mass"),
        "{line}"
    );
    let line = refusal(&["trial", "--post-mass", "0"]);
    assert!(
        line.contains("--post-mass 0") && line.contains("give.mass"),
        "{line}"
    );
    let line = refusal(&["trial", "--post-mass", "0.2", "--floor-friction", "-1"]);
    assert!(line.contains("--floor-friction -1"), "{line}");
    let line = refusal(&["trial", "--post-mass", "0.2", "--engine", "rapier"]);
    assert!(
        line.contains("--engine rapier") && line.contains("ideal engine"),
        "{line}"
    );
    // And a post that yields runs.
    let out = scatter(&["trial", "--post-mass", "0.2", "--tether-stiffness", "50"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn negative_numbers_are_values() {
    // Read as a gap, then refused by its range, not by the parser.
    let line = refusal(&["trial", "--gap", "-1", "--posts", "row"]);
    assert!(
        line.contains("--gap") && line.contains("gap must be"),
        "{line}"
    );
    assert!(!line.contains("unexpected argument"), "{line}");
    let line = refusal(&["free", "--amplitude", "-0.5"]);
    assert!(line.contains("gait.amplitude must be"), "{line}");
    // A start to the left of and behind the post runs.
    let out = scatter(&["trial", "--place", "-2,-40"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    let start = &json["record"]["start"];
    assert!(
        (start[0].as_f64().unwrap_or(f64::NAN) + 0.02).abs() < 1e-12,
        "{start}"
    );
    assert!(
        (start[1].as_f64().unwrap_or(f64::NAN) + 0.40).abs() < 1e-12,
        "{start}"
    );
}

/// Whether `scatter` takes `args` past the check of its configuration. Each probe adds
/// `--threads 0`, which is refused right after that check and before any trial runs.
fn cli_accepts(args: &[&str]) -> bool {
    let line = refusal(&[&["ensemble", "--threads", "0"], args].concat());
    line.contains("--threads must be at least 1")
}

#[test]
fn the_options_and_a_configuration_file_accept_the_same_values() {
    for value in ["-1", "0", "0.5", "1", "120", "3600", "3600.5", "1e9"] {
        let file = sim::Config::from_json(&format!("{{\"time_cap\": {value}}}")).is_ok();
        assert_eq!(
            cli_accepts(&["--time-cap", value]),
            file,
            "time_cap {value}"
        );
    }
    for value in ["0", "1", "10000000", "10000001"] {
        let file = sim::Config::from_json(&format!("{{\"trials\": {value}}}")).is_ok();
        assert_eq!(cli_accepts(&["--trials", value]), file, "trials {value}");
    }
    for value in ["-0.1", "0", "0.605", "1.5", "1.6"] {
        let json = format!("{{\"physics\": {{\"gait\": {{\"amplitude\": {value}}}}}}}");
        let file = sim::Config::from_json(&json).is_ok();
        assert_eq!(
            cli_accepts(&["--amplitude", value]),
            file,
            "amplitude {value}"
        );
    }
}

#[test]
fn a_trial_writes_its_record_as_json() {
    let out = scatter(&["trial", "--place", "2,-30"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    assert_eq!(json["schema"], "scatter.trial/1");
    let start = &json["record"]["start"];
    assert!((start[0].as_f64().unwrap_or(f64::NAN) - 0.02).abs() < 1e-12);
    assert!(json["record"]["outcome"]["Ok"]["theta"].is_number());
}

#[test]
fn a_configuration_files_time_cap_counts_unless_the_option_is_given() {
    let dir = std::env::temp_dir().join(format!("scatter-time-cap-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    let file = dir.join("config.json");
    std::fs::write(&file, r#"{"time_cap": 2}"#).expect("written");
    let file = file.to_string_lossy().into_owned();
    let outcome = |extra: &[&str]| {
        let mut args = vec!["trial", "--place", "2,-30", "--config", file.as_str()];
        args.extend_from_slice(extra);
        let out = scatter(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
        json["record"]["outcome"].clone()
    };
    // The file's 2 s cut the trial short; the option's 120 s let it finish.
    assert_eq!(outcome(&[])["Err"], "TimedOut");
    assert!(outcome(&["--time-cap", "120"])["Ok"]["theta"].is_number());
    std::fs::remove_dir_all(&dir).ok();
}

/// Runs `common` three times into `dir`: as shard 0/2 (`a`), shard 1/2 (`b`), and whole.
fn run_shards(common: &[&str], dir: &std::path::Path) {
    for (shard, out) in [(Some("0/2"), "a"), (Some("1/2"), "b"), (None, "whole")] {
        let mut args: Vec<String> = common.iter().map(|s| s.to_string()).collect();
        if let Some(shard) = shard {
            args.extend(["--shard".into(), shard.into()]);
        }
        args.extend(["--out".into(), dir.join(out).to_string_lossy().into_owned()]);
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let run = scatter(&refs);
        assert!(
            run.status.success(),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
        // No progress bar when stderr is not a terminal.
        assert!(
            run.stderr.is_empty(),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
    }
}

#[test]
fn shards_merge_into_the_whole_ensemble() {
    let dir = std::env::temp_dir().join(format!("scatter-merge-{}", std::process::id()));
    // Left by an earlier run that failed: a run refuses a directory with a journal in it.
    let _ = std::fs::remove_dir_all(&dir);
    let path = |name: &str| dir.join(name).to_string_lossy().into_owned();
    let common = [
        "ensemble",
        "--trials",
        "6",
        "--seed",
        "4",
        "--noise-resamples",
        "50",
    ];
    run_shards(&common, &dir);
    let (a, b, merged) = (
        path("a/ensemble.json"),
        path("b/ensemble.json"),
        path("merged"),
    );
    let run = scatter(&[
        "merge",
        &a,
        &b,
        "--seed",
        "4",
        "--noise-resamples",
        "50",
        "--out",
        &merged,
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    for file in ["summary.json", "trials.csv", "map.csv", "map.png"] {
        let whole = std::fs::read(dir.join("whole").join(file)).expect("whole");
        let merged = std::fs::read(dir.join("merged").join(file)).expect("merged");
        assert!(
            whole == merged,
            "{file} differs between the merged shards and the whole"
        );
    }
    // The same shard twice is refused.
    let again = scatter(&["merge", &a, &a, "--out", &path("twice")]);
    assert_eq!(again.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn sweep_shards_merge_into_the_whole_sweep() {
    let dir = std::env::temp_dir().join(format!("scatter-sweep-{}", std::process::id()));
    // Left by an earlier run that failed: a run refuses a directory with a journal in it.
    let _ = std::fs::remove_dir_all(&dir);
    let path = |name: &str| dir.join(name).to_string_lossy().into_owned();
    let common = ["sweep", "--gaps", "6,9,12", "--trials", "3", "--seed", "2"];
    run_shards(&common, &dir);
    let (a, b, merged) = (path("a/sweep.json"), path("b/sweep.json"), path("merged"));
    let run = scatter(&["merge", &a, &b, "--out", &merged]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    for file in ["sweep.json", "sweep.csv", "theta70_vs_gap.svg"] {
        let whole = std::fs::read(dir.join("whole").join(file)).expect("whole");
        let merged = std::fs::read(dir.join("merged").join(file)).expect("merged");
        assert!(
            whole == merged,
            "{file} differs between the merged shards and the whole"
        );
    }
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("whole/sweep.json")).expect("json"))
            .expect("valid");
    assert_eq!(
        json["points"].as_array().map(Vec::len),
        Some(4),
        "single post and three gaps"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_particle_model_compare_and_remap_write_their_figures() {
    let dir = std::env::temp_dir().join(format!("scatter-model-{}", std::process::id()));
    // Left by an earlier run that failed: a run refuses a directory with a journal in it.
    let _ = std::fs::remove_dir_all(&dir);
    let path = |name: &str| dir.join(name).to_string_lossy().into_owned();
    let ok = |args: &[&str]| {
        let run = scatter(args);
        assert!(
            run.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&run.stderr)
        );
    };
    let read = |name: &str| -> serde_json::Value {
        let text = std::fs::read_to_string(dir.join(name)).expect(name);
        serde_json::from_str(&text).expect("JSON")
    };
    ok(&[
        "model",
        "--eta-bins",
        "40",
        "--phi-bins",
        "20",
        "--out",
        &path("model"),
    ]);
    let model = read("model/model.json");
    assert_eq!(model["schema"], "scatter.model/1");
    assert_eq!(model["states"], 800);
    let allowed = model["allowed_fraction"].as_f64().unwrap_or(f64::NAN);
    assert!(allowed > 0.2 && allowed < 0.8, "allowed fraction {allowed}");
    let common = [
        "ensemble",
        "--trials",
        "8",
        "--seed",
        "3",
        "--noise-resamples",
        "10",
    ];
    ok(&[&common[..], &["--out", &path("single")]].concat());
    ok(&[&common[..], &["--posts", "row", "--out", &path("row")]].concat());
    ok(&[
        "compare",
        "--ensemble",
        &path("single/ensemble.json"),
        "--out",
        &path("compare"),
    ]);
    let compare = read("compare/compare.json");
    assert_eq!(compare["schema"], "scatter.compare/1");
    assert!(compare["head_trials"].as_u64().is_some());
    for file in [
        "compare.csv",
        "compare_t0.svg",
        "compare_tau.svg",
        "states_model.svg",
    ] {
        assert!(dir.join("compare").join(file).exists(), "{file}");
    }
    let (single, row) = (path("single/ensemble.json"), path("row/ensemble.json"));
    ok(&[
        "remap",
        "--single",
        &single,
        "--row",
        &row,
        "--out",
        &path("remap"),
    ]);
    let remap = read("remap/remap.json");
    assert_eq!(remap["schema"], "scatter.remap/1");
    assert_eq!(remap["single_starts"].as_u64(), Some(8));
    // The two the wrong way round are refused with a reason.
    let swapped = scatter(&["remap", "--single", &row, "--row", &single]);
    assert_eq!(swapped.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&swapped.stderr).contains("single post"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// `scatter trial --out` writes each servo's torque and each joint's error on the compliant
/// engine (a column per joint each, and the two plots), and nothing of the kind for ideal
/// servos, whose shape is the gait.
#[test]
fn a_compliant_trial_writes_its_servos() {
    let dir = std::env::temp_dir().join(format!("scatter-servos-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    for (engine, expect) in [("compliant", true), ("ideal", false)] {
        let out = dir.join(engine);
        let run = scatter(&[
            "trial",
            "--place",
            "8,-30",
            "--engine",
            engine,
            "--stiffness",
            "0.5",
            "--time-cap",
            "20",
            "--out",
            out.to_str().expect("utf-8"),
        ]);
        assert!(
            run.status.success(),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
        let csv = std::fs::read_to_string(out.join("servos.csv"));
        assert_eq!(csv.is_ok(), expect, "{engine}");
        if let Ok(csv) = csv {
            let header = csv.lines().next().unwrap_or_default();
            assert_eq!(header.split(',').count(), 1 + 12 + 12, "{header}");
            assert!(csv.lines().count() > 100, "a row a step");
            assert!(out.join("servo_torques.svg").exists());
            assert!(out.join("tracking_errors.svg").exists());
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `scatter track` on the real robot's peg trial writes its table in words: where the
/// contacts came from is said plainly, not in Rust's debug format.
#[test]
fn a_tracked_run_says_where_its_contacts_came_from() {
    let data = concat!(env!("CARGO_MANIFEST_DIR"), "/../data/robot/");
    let out = std::env::temp_dir().join(format!("scatter-track-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let run = scatter(&[
        "track",
        &format!("{data}peg_trial_markers.csv"),
        "--posts",
        "0.008605,0.497101,0.022225",
        "--force",
        &format!("{data}peg_trial_post_force.csv"),
        "--no-sensitivity",
        "--out",
        out.to_str().expect("utf-8"),
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let table = std::fs::read_to_string(out.join("track.md")).expect("track.md");
    assert!(
        table.contains(
            "Contacts from: robot, the post's force record; simulation, the post's force record."
        ),
        "{table}"
    );
    assert!(!table.contains("Some("), "{table}");
    // With the robot's own body by default, which the JSON's configuration shows.
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("track.json")).expect("json"))
            .expect("JSON");
    assert_eq!(json["config"]["robot"]["segment_length"], 0.058);
    for plot in ["track_paths.svg", "track_heading.svg", "track_force.svg"] {
        assert!(out.join(plot).exists(), "{plot}");
    }
    let _ = std::fs::remove_dir_all(&out);
}

/// `scatter field --fields M` runs M random fields per density, each from its own seed, and
/// gives the spread over them; one field is the run without the option, to the byte.
#[test]
fn several_fields_per_density_each_have_their_own_seed() {
    let dir = std::env::temp_dir().join(format!("scatter-fields-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let common = [
        "field",
        "--fractions",
        "0.01",
        "--trials",
        "6",
        "--single-trials",
        "20",
        "--depth",
        "1",
    ];
    let run = |extra: &[&str], out: &str| {
        let mut args: Vec<String> = common.iter().map(|s| s.to_string()).collect();
        args.extend(extra.iter().map(|s| s.to_string()));
        args.extend(["--out".into(), dir.join(out).to_string_lossy().into_owned()]);
        let output = Command::new(env!("CARGO_BIN_EXE_scatter"))
            .args(&args)
            .output()
            .expect("scatter runs");
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
    };
    run(&[], "plain");
    run(&["--fields", "1"], "one");
    run(&["--fields", "3"], "three");
    let read = |out: &str, name: &str| std::fs::read(dir.join(out).join(name)).ok();
    assert_eq!(read("plain", "field.json"), read("one", "field.json"));
    assert!(read("one", "field_realisations.csv").is_none());
    let csv = String::from_utf8(read("three", "field_realisations.csv").unwrap_or_default())
        .unwrap_or_default();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 4, "{csv}");
    let seeds: Vec<&str> = rows[..3]
        .iter()
        .map(|r| r.split(',').nth(2).unwrap_or(""))
        .collect();
    assert_eq!(seeds, ["1", "4294967297", "8589934593"], "{csv}");
    assert!(rows[3].contains(",all,"), "{csv}");
    let json: serde_json::Value =
        serde_json::from_slice(&read("three", "field.json").unwrap_or_default()).expect("JSON");
    let point = &json["points"][0];
    assert_eq!(point["over_fields"]["fields"], 3);
    assert_eq!(
        point["statistics"]["trials"], 18,
        "every field's trials together"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
