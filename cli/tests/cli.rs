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
    ] {
        let out = scatter(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(stderr.trim().lines().count(), 1, "{args:?}: {stderr}");
        assert!(out.stdout.is_empty(), "{args:?}");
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
