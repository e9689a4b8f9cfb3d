//! `scatter design`: its refusals, and a small search's files and verdict.

use std::process::Command;

fn scatter<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_scatter"))
        .args(args)
        .output()
        .expect("scatter runs")
}

/// An empty directory under the system's temporary one, for this test and this process.
fn temporary(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("scatter-design-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// A small search's arguments: two posts, three candidates of three trials a generation,
/// into `dir`.
fn search_args(dir: &std::path::Path, seed: &str, generations: &str) -> Vec<String> {
    [
        "design",
        "--count",
        "2",
        "--region",
        "-12,0,12,15",
        "--population",
        "3",
        "--trials",
        "3",
        "--fresh",
        "4",
        "--seed",
        seed,
        "--generations",
        generations,
        "--out",
        dir.to_str().expect("a path"),
    ]
    .map(String::from)
    .to_vec()
}

/// Whether the files `names` in `a` and `b` are the same bytes.
fn assert_same_files(a: &std::path::Path, b: &std::path::Path, names: &[&str]) {
    for name in names {
        let read = |dir: &std::path::Path| std::fs::read(dir.join(name)).expect(name);
        assert!(read(a) == read(b), "{name} differs");
    }
}

#[test]
fn a_bad_design_is_refused_in_one_line_naming_the_option() {
    for (args, words) in [
        (&["design", "--count", "0"][..], "--count"),
        (&["design", "--count", "40"], "1 to 16 posts"),
        (&["design", "--region", "1,2,3"], "--region"),
        (&["design", "--region", "20,0,-20,30"], "--region"),
        (&["design", "--min-gap", "-1"], "gap"),
        (&["design", "--target", "400"], "--target"),
        (&["design", "--target", "120"], "[-90, 90]"),
        (&["design", "--region", "300,0,320,30"], "within 2 m"),
        (&["design", "--beam", "500"], "beam"),
        (
            &["design", "--region", "150,0,190,30", "--beam", "100"],
            "beam reaches",
        ),
        (&["design", "--objective", "sort"], "second gait"),
        (&["design", "--other-amplitude", "0.8"], "--objective sort"),
        (
            &["design", "--objective", "gate", "--other-amplitude", "0.8"],
            "--objective sort",
        ),
        (&["design", "--window", "20"], "--objective gate"),
        (
            &[
                "design",
                "--objective",
                "collimate",
                "--other-amplitude",
                "0.8",
            ],
            "--objective sort",
        ),
        (
            &["design", "--diffuser", "1"],
            "--diffuser must be 5.25 to 200 cm",
        ),
        (
            &["design", "--diffuser", "20", "--diffuser-posts", "0"],
            "--diffuser-posts must be 1 to 10",
        ),
        (
            &["design", "--diffuser", "20", "--diffuser-gap", "0"],
            "--diffuser-gap must be above 0",
        ),
        (&["design", "--diffuser-posts", "2"], "--diffuser"),
        (
            &[
                "design",
                "--objective",
                "sort",
                "--other-amplitude",
                "0.8",
                "--target",
                "20",
            ],
            "--target is for --objective steer or gate",
        ),
        (
            &["design", "--objective", "gate", "--window", "0"],
            "--window",
        ),
        (
            &["design", "--objective", "gate", "--window", "200"],
            "(0, 180]",
        ),
        (
            &["design", "--objective", "gate", "--target", "-95"],
            "--target",
        ),
        (&["design", "--trials", "1"], "--trials"),
        (&["design", "--shard", "0/2"], "--shard needs --out"),
        (&["design", "--shard", "2/2"], "--shard"),
        (
            &[
                "design",
                "--shard",
                "0/2",
                "--generations",
                "0",
                "--out",
                "/tmp",
            ],
            "--shard",
        ),
        (&["design", "--sigma", "0"], "--sigma"),
        (&["design", "--beam", "0"], "beam"),
        (&["design", "--start", "/nonexistent.json"], "--family free"),
        (
            &["design", "--family", "free", "--start", "/nonexistent.json"],
            "--start: reading",
        ),
        (
            &["design", "--obstacle", "disc:3"],
            "lays out its own posts",
        ),
    ] {
        let out = scatter(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(stderr.trim().lines().count(), 1, "{args:?}: {stderr}");
        assert!(stderr.contains(words), "{args:?}: {stderr}");
    }
}

/// Two generations of a small search: every generation is reported, the fresh trials ran on a
/// seed no generation used, the verdict follows from the intervals, and the layout it writes
/// is a configuration that verifies to the same figures.
#[test]
fn a_small_design_writes_its_search_its_verdict_and_its_layout() {
    let dir = temporary("small");
    let common = [
        "--family",
        "free",
        "--count",
        "3",
        "--region",
        "-15,0,15,20",
        "--trials",
        "4",
        "--fresh",
        "12",
        "--seed",
        "5",
    ];
    let dir_text = dir.to_str().expect("a path");
    let mut args = vec!["design", "--generations", "2", "--population", "4"];
    args.extend(common);
    args.extend(["--out", dir_text]);
    let out = scatter(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let read = |name: &str| std::fs::read_to_string(dir.join(name)).expect(name);
    let json: serde_json::Value = serde_json::from_str(&read("design.json")).expect("JSON");
    let generations = json["search"]["generations"]
        .as_array()
        .expect("generations");
    assert_eq!(generations.len(), 2);
    assert_eq!(json["search"]["evaluations"], 8);
    let fresh = &json["fresh"];
    let fresh_seed = fresh["seed"].as_u64().expect("a seed");
    assert!(
        generations
            .iter()
            .all(|g| g["seed"].as_u64() != Some(fresh_seed))
    );
    let design = &fresh["design"]["objective"];
    let beats = fresh["baselines"]
        .as_array()
        .expect("baselines")
        .iter()
        .all(
            |b| match (design["high"].as_f64(), b["objective"]["low"].as_f64()) {
                (Some(high), Some(low)) => high < low,
                // A baseline that let too few robots through scores the worst there is.
                (Some(_), None) => true,
                (None, _) => false,
            },
        );
    let shortfall = fresh["shortfall"].as_f64().expect("a shortfall");
    // A micrometre short counts as kept (sim::experiment::design::GAP_TOLERANCE).
    let beats = beats && shortfall <= 1e-6;
    assert_eq!(fresh["beats_every_baseline"], beats);
    assert_eq!(fresh["baselines"].as_array().map(Vec::len), Some(4));
    assert!(read("design_curve.svg").starts_with("<svg"));
    assert!(std::fs::metadata(dir.join("design_map.png")).is_ok_and(|m| m.len() > 1000));

    // The layout written out, verified again from the same seed, scores the same.
    let config = dir.join("design_config.json");
    let again = dir.join("again");
    let mut args = vec!["design", "--generations", "0", "--start"];
    args.push(config.to_str().expect("a path"));
    args.extend(common);
    args.extend(["--out", again.to_str().expect("a path")]);
    let out = scatter(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(again.join("design.json")).expect("design.json");
    let verified: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    assert_eq!(verified["fresh"]["design"]["objective"], *design);
    assert_eq!(
        verified["search"]["generations"].as_array().map(Vec::len),
        Some(0)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A gate counts the robots that leave inside its window, in percent: without posts every robot
/// goes straight on, so a window about 0 degrees holds them all and one about 40 holds none.
#[test]
fn a_gate_scores_the_percentage_inside_its_window() {
    for (target, no_posts) in [("0", -100.0), ("40", 0.0)] {
        let out = scatter(&[
            "design",
            "--objective",
            "gate",
            "--target",
            target,
            "--window",
            "20",
            "--count",
            "2",
            "--generations",
            "1",
            "--population",
            "2",
            "--trials",
            "3",
            "--fresh",
            "6",
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
        assert_eq!(json["objective"]["kind"], "gate");
        let empty = &json["fresh"]["baselines"][0];
        assert_eq!(empty["name"], "no posts");
        assert_eq!(
            empty["objective"]["value"].as_f64(),
            Some(no_posts),
            "{empty}"
        );
    }
}

/// A diffuser stands in front of every layout, the baselines' too, and spreads the beam; the
/// layout file lists it first, and starting again from that file verifies the same layout.
#[test]
fn a_diffuser_stands_in_every_layout_and_its_file_starts_again() {
    let dir = temporary("diffuser");
    let common = [
        "--objective",
        "collimate",
        "--diffuser",
        "15",
        "--diffuser-posts",
        "2",
        "--beam",
        "8",
        "--family",
        "free",
        "--count",
        "2",
        "--region",
        "-15,0,15,20",
        "--trials",
        "3",
        "--fresh",
        "6",
        "--seed",
        "3",
    ];
    let mut args = vec!["design", "--generations", "1", "--population", "2"];
    args.extend(common);
    args.extend(["--out", dir.to_str().expect("a path")]);
    let out = scatter(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let read = |dir: &std::path::Path| -> serde_json::Value {
        let text = std::fs::read_to_string(dir.join("design.json")).expect("design.json");
        serde_json::from_str(&text).expect("JSON")
    };
    let json = read(&dir);
    assert_eq!(json["diffuser"].as_array().map(Vec::len), Some(2));
    let empty = &json["fresh"]["baselines"][0];
    assert_eq!(empty["name"], "no posts");
    let spread = empty["objective"]["value"].as_f64().expect("a spread");
    assert!(
        spread > 0.1,
        "the diffuser alone spreads the beam: {spread}"
    );
    let config = dir.join("design_config.json");
    let text = std::fs::read_to_string(&config).expect("design_config.json");
    let layout: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    let posts = layout["physics"]["posts"]["posts"]
        .as_array()
        .expect("posts");
    assert_eq!(posts.len(), 4, "the diffuser's two, then the design's two");
    assert_eq!(posts[0], json["diffuser"][0]);

    let again = dir.join("again");
    let mut args = vec!["design", "--generations", "0", "--start"];
    args.push(config.to_str().expect("a path"));
    args.extend(common);
    args.extend(["--out", again.to_str().expect("a path")]);
    let out = scatter(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let verified = read(&again);
    assert_eq!(
        verified["fresh"]["design"]["posts"],
        json["fresh"]["design"]["posts"]
    );
    // The file, with another diffuser or none.
    let config_text = config.to_str().expect("a path");
    for (diffuser, words) in [
        (Some("16"), "are not this --diffuser's"),
        (None, "lists the diffuser's posts first"),
    ] {
        let mut args = vec!["design", "--generations", "0", "--start", config_text];
        let without: Vec<&str> = match diffuser {
            Some(d) => common
                .iter()
                .map(|&a| if a == "15" { d } else { a })
                .collect(),
            None => {
                let mut rest = common.to_vec();
                let at = rest
                    .iter()
                    .position(|&a| a == "--diffuser")
                    .expect("--diffuser");
                rest.drain(at..at + 4);
                rest
            }
        };
        args.extend(without);
        let out = scatter(&args);
        assert_eq!(out.status.code(), Some(2));
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains(words), "{stderr}");
    }
    assert_eq!(
        verified["fresh"]["design"]["objective"],
        json["fresh"]["design"]["objective"]
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A search of one generation, resumed for two, ends with the files a search of two writes; a
/// directory with its journal is refused without `--resume`, and with another seed.
#[test]
fn a_search_resumed_for_more_generations_ends_as_an_uninterrupted_one() {
    let base = temporary("resume");
    let (whole, cut) = (base.join("whole"), base.join("cut"));
    let run = |generations: &str, dir: &std::path::Path, seed: &str, resume: bool| {
        let mut args = search_args(dir, seed, generations);
        if resume {
            args.push("--resume".into());
        }
        scatter(&args)
    };
    assert!(run("2", &whole, "8", false).status.success());
    assert!(run("1", &cut, "8", false).status.success());
    let refused = run("2", &cut, "8", false);
    assert_eq!(refused.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("add --resume"));
    let other = run("2", &cut, "9", true);
    assert_eq!(other.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&other.stderr).contains("its seed differs"));
    let resumed = run("2", &cut, "8", true);
    assert!(
        resumed.status.success(),
        "{}",
        String::from_utf8_lossy(&resumed.stderr)
    );
    assert!(
        String::from_utf8_lossy(&resumed.stderr).contains("3 candidates' scores from the journal")
    );
    let names = [
        "design.json",
        "design_journal.jsonl",
        "design_curve.svg",
        "design_map.png",
    ];
    assert_same_files(&whole, &cut, &names);
    let _ = std::fs::remove_dir_all(&base);
}

/// Two shards, run in turn into one directory until each has scored every generation, then a
/// run without `--shard`, end with the files one uninterrupted search writes.
#[test]
fn shards_run_in_turn_end_with_the_uninterrupted_files() {
    let base = temporary("shards");
    let (whole, cut) = (base.join("whole"), base.join("cut"));
    assert!(scatter(&search_args(&whole, "8", "2")).status.success());
    let mut rounds = 0;
    loop {
        let mut complete = 0;
        for shard in ["0/2", "1/2"] {
            let mut args = search_args(&cut, "8", "2");
            args.extend(["--shard", shard, "--resume"].map(String::from));
            let out = scatter(&args);
            let stderr = String::from_utf8_lossy(&out.stderr);
            assert!(out.status.success(), "{stderr}");
            assert!(
                !cut.join("design.json").exists(),
                "a shard writes no results"
            );
            complete += usize::from(stderr.contains("every generation is scored"));
        }
        rounds += 1;
        if complete == 2 {
            break;
        }
        assert!(rounds <= 2, "each round scores at least a generation");
    }
    let mut args = search_args(&cut, "8", "2");
    args.push("--resume".into());
    let out = scatter(&args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains("6 candidates' scores from the journals"),
        "{stderr}"
    );
    let names = [
        "design.json",
        "design_journal.jsonl",
        "design_curve.svg",
        "design_map.png",
        "design_config.json",
    ];
    assert_same_files(&whole, &cut, &names);
    let _ = std::fs::remove_dir_all(&base);
}

/// A search killed part-way through, resumed, ends with the files an uninterrupted search
/// writes: the journal keeps every candidate scored before the kill.
#[test]
fn a_killed_search_resumes_to_the_uninterrupted_files() {
    let base = temporary("kill");
    let (whole, killed) = (base.join("whole"), base.join("killed"));
    let args = |dir: &std::path::Path| search_args(dir, "6", "40");
    let mut child = Command::new(env!("CARGO_BIN_EXE_scatter"))
        .args(args(&killed))
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("scatter starts");
    let journal = killed.join("design_journal.jsonl");
    let lines = || std::fs::read_to_string(&journal).map_or(0, |t| t.lines().count());
    let started = std::time::Instant::now();
    while lines() < 5 && started.elapsed() < std::time::Duration::from_secs(120) {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let running = child.try_wait().expect("its status").is_none();
    child.kill().expect("killed");
    let _ = child.wait();
    assert!(running, "the search ended before it could be killed");
    let before = lines();
    assert!((5..121).contains(&before), "{before} lines when killed");

    let mut resume = args(&killed);
    resume.push("--resume".into());
    for run in [resume, args(&whole)] {
        let out = scatter(&run);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let names = ["design.json", "design_journal.jsonl", "design_map.png"];
    assert_same_files(&whole, &killed, &names);
    let _ = std::fs::remove_dir_all(&base);
}
