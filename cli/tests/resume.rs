//! A run into `--out DIR` keeps its trials in a journal as they finish, and `--resume` ends a
//! killed or torn run with the files an uninterrupted run writes, byte for byte.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// A fresh, empty directory for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("scatter-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a scratch directory");
    dir
}

/// `args`, then `--out dir`, then `extra`.
fn with_out(args: &[&str], dir: &Path, extra: &[&str]) -> Vec<String> {
    let mut all: Vec<String> = args.iter().map(|s| s.to_string()).collect();
    all.extend(["--out".into(), dir.to_string_lossy().into_owned()]);
    all.extend(extra.iter().map(|s| s.to_string()));
    all
}

fn scatter(args: &[String]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_scatter"))
        .args(args)
        .output()
        .expect("scatter runs")
}

/// Runs `args`, which must succeed quietly.
fn ok(args: &[String]) {
    let out = scatter(args);
    assert!(
        out.status.success() && out.stderr.is_empty(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Runs `args`, which must be refused with one line and exit code 2; gives that line.
fn refused(args: &[String]) -> String {
    let out = scatter(args);
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
    assert!(out.stdout.is_empty(), "{args:?}");
    assert_eq!(stderr.trim().lines().count(), 1, "{args:?}: {stderr}");
    stderr
}

/// Every file under `dir`, by its path inside it, with its bytes.
fn files(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    fn walk(root: &Path, dir: &Path, into: &mut BTreeMap<PathBuf, Vec<u8>>) {
        for entry in std::fs::read_dir(dir).expect("a directory") {
            let path = entry.expect("an entry").path();
            if path.is_dir() {
                walk(root, &path, into);
            } else {
                let name = path.strip_prefix(root).expect("inside").to_path_buf();
                into.insert(name, std::fs::read(&path).expect("a file"));
            }
        }
    }
    let mut all = BTreeMap::new();
    walk(dir, dir, &mut all);
    all
}

/// `a` and `b` hold the same files with the same bytes (and the final files are there).
fn assert_same(a: &Path, b: &Path, finals: &[&str]) {
    let (fa, fb) = (files(a), files(b));
    for name in finals {
        assert!(fa.contains_key(Path::new(name)), "{name} missing");
    }
    assert_eq!(
        fa.keys().collect::<Vec<_>>(),
        fb.keys().collect::<Vec<_>>(),
        "{} and {} hold different files",
        a.display(),
        b.display()
    );
    for (name, bytes) in &fa {
        assert!(bytes == &fb[name], "{} differs", name.display());
    }
}

/// The whole records in a journal (its lines after the header that end in a newline).
fn records(journal: &Path) -> usize {
    std::fs::read(journal).map_or(0, |bytes| {
        bytes
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            .saturating_sub(1)
    })
}

/// Starts `args` and kills it (SIGKILL) once `journal` holds `at_least` records.
fn kill_part_way(args: &[String], journal: &Path, at_least: usize) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_scatter"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("scatter starts");
    let deadline = Instant::now() + Duration::from_secs(120);
    while records(journal) < at_least {
        assert!(
            child.try_wait().expect("waits").is_none(),
            "the run ended before it was killed"
        );
        assert!(Instant::now() < deadline, "no records in {journal:?}");
        std::thread::sleep(Duration::from_millis(2));
    }
    child.kill().expect("killed");
    let status = child.wait().expect("waits");
    assert!(!status.success(), "the run finished before it was killed");
}

const ENSEMBLE_FILES: [&str; 8] = [
    "summary.json",
    "trials.csv",
    "map.png",
    "map.csv",
    "ensemble.json",
    "theta.svg",
    "theta_vs_omega_tau.svg",
    "journal.jsonl",
];

const SWEEP_FILES: [&str; 4] = [
    "sweep.json",
    "sweep.csv",
    "theta70_vs_gap.svg",
    "phi85_vs_gap.svg",
];

#[test]
fn a_killed_ensemble_resumes_to_the_bytes_of_an_uninterrupted_one() {
    let dir = scratch("resume-killed");
    let common = [
        "ensemble",
        "--trials",
        // Enough that the first batch the journal writes (within 0.25 s of the first trial)
        // is well short of the end: trials that miss the post take well under a millisecond.
        "600",
        "--seed",
        "5",
        "--noise-resamples",
        "20",
        "--threads",
        "1",
    ];
    let (whole, killed) = (dir.join("whole"), dir.join("killed"));
    ok(&with_out(&common, &whole, &[]));
    let journal = killed.join("journal.jsonl");
    kill_part_way(&with_out(&common, &killed, &[]), &journal, 3);
    let kept = records(&journal);
    assert!((3..600).contains(&kept), "{kept} records kept");
    assert!(!killed.join("summary.json").exists(), "no final files yet");
    // A new run refuses the directory, and leaves it as it was.
    let before = files(&killed);
    let line = refused(&with_out(&common, &killed, &[]));
    assert!(line.contains("add --resume"), "{line}");
    assert!(
        files(&killed) == before,
        "the refusal changed the directory"
    );
    // With two threads this time: the threads are not part of the plan.
    let resumed: Vec<&str> = common[..common.len() - 1]
        .iter()
        .copied()
        .chain(["2"])
        .collect();
    ok(&with_out(&resumed, &killed, &["--resume"]));
    assert_same(&whole, &killed, &ENSEMBLE_FILES);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_torn_last_record_is_dropped_and_run_again() {
    let dir = scratch("resume-torn");
    // A shard, to resume one of those too.
    let common = [
        "ensemble",
        "--trials",
        "14",
        "--seed",
        "6",
        "--noise-resamples",
        "20",
        "--shard",
        "1/2",
    ];
    let whole = dir.join("whole");
    ok(&with_out(&common, &whole, &[]));
    let full = std::fs::read(whole.join("journal.jsonl")).expect("a journal");
    let ends: Vec<usize> = (0..full.len()).filter(|&i| full[i] == b'\n').collect();
    assert_eq!(ends.len(), 1 + 7, "a header and seven trials");
    let cut = |name: &str, bytes: Vec<u8>| {
        let to = dir.join(name);
        std::fs::create_dir_all(&to).expect("a directory");
        std::fs::write(to.join("journal.jsonl"), bytes).expect("written");
        ok(&with_out(&common, &to, &["--resume"]));
        assert_same(&whole, &to, &ENSEMBLE_FILES);
    };
    // Cut in the middle of its fifth record.
    let middle = (ends[4] + ends[5]) / 2;
    cut("half-a-line", full[..middle].to_vec());
    // Garbage after the last whole record, without a newline.
    let mut garbage = full[..=ends[3]].to_vec();
    garbage.extend_from_slice(b"{\"index\": 3, \"summ\0\0");
    cut("garbage", garbage);
    // A whole record whose newline was lost.
    cut("no-newline", full[..ends[6]].to_vec());
    // Only the header.
    cut("header", full[..=ends[0]].to_vec());
    // A record torn in the middle of the journal is not a torn end: an error naming its line.
    let broken = dir.join("broken");
    std::fs::create_dir_all(&broken).expect("a directory");
    let mut bytes = full[..ends[2]].to_vec();
    bytes.extend_from_slice(b"garbage\n");
    bytes.extend_from_slice(&full[ends[2] + 1..]);
    std::fs::write(broken.join("journal.jsonl"), &bytes).expect("written");
    let line = refused(&with_out(&common, &broken, &["--resume"]));
    assert!(line.contains("journal.jsonl line 3"), "{line}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn resuming_twice_or_a_finished_run_writes_the_same_bytes() {
    let dir = scratch("resume-twice");
    let common = [
        "ensemble",
        "--trials",
        "10",
        "--seed",
        "7",
        "--noise-resamples",
        "20",
    ];
    let (whole, again) = (dir.join("whole"), dir.join("again"));
    ok(&with_out(&common, &whole, &[]));
    // --resume without a journal starts from the first trial.
    ok(&with_out(&common, &again, &["--resume"]));
    assert_same(&whole, &again, &ENSEMBLE_FILES);
    // A finished run, resumed twice.
    for _ in 0..2 {
        ok(&with_out(&common, &again, &["--resume"]));
        assert_same(&whole, &again, &ENSEMBLE_FILES);
    }
    // An interrupted one (three trials kept, the final files missing), resumed twice.
    let part = dir.join("part");
    std::fs::create_dir_all(&part).expect("a directory");
    let full = std::fs::read(whole.join("journal.jsonl")).expect("a journal");
    let fourth = full
        .iter()
        .enumerate()
        .filter(|(_, b)| **b == b'\n')
        .nth(3)
        .map_or(0, |(i, _)| i + 1);
    std::fs::write(part.join("journal.jsonl"), &full[..fourth]).expect("written");
    for _ in 0..2 {
        ok(&with_out(&common, &part, &["--resume"]));
        assert_same(&whole, &part, &ENSEMBLE_FILES);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_journal_of_another_set_up_is_refused_and_left_alone() {
    let dir = scratch("resume-other");
    let common = [
        "ensemble",
        "--trials",
        "4",
        "--seed",
        "8",
        "--noise-resamples",
        "20",
        "--posts",
        "row",
    ];
    let first = dir.join("first");
    ok(&with_out(&common, &first, &[]));
    let before = files(&first);
    // The run, with `flag` set to `value` (or added).
    let other = |flag: &str, value: Option<&str>| {
        let mut args: Vec<&str> = common.to_vec();
        match args.iter().position(|a| *a == flag) {
            Some(at) => args[at + 1] = value.unwrap_or_default(),
            None => args.extend([flag].into_iter().chain(value)),
        }
        let line = refused(&with_out(&args, &first, &["--resume"]));
        assert!(
            line.contains(&format!(
                "{} holds the records of another set-up: ",
                first.display()
            )),
            "{line}"
        );
        assert!(files(&first) == before, "{flag} changed the directory");
        line
    };
    let line = other("--seed", Some("9"));
    assert!(line.contains("plan.seed is 8, this run's 9"), "{line}");
    let line = other("--gap", Some("5"));
    assert!(
        line.contains("plan.setup.physics.posts.gap is 0.069, this run's 0.05"),
        "{line}"
    );
    let line = other("--trials", Some("5"));
    assert!(line.contains("plan.trials is 4, this run's 5"), "{line}");
    let line = other("--shard", Some("0/2"));
    assert!(line.contains("plan.shard"), "{line}");
    let line = other("--grid", None);
    assert!(line.contains("plan.placement"), "{line}");
    // A sweep is not resumed from an ensemble's journal.
    let sweep = ["sweep", "--gaps", "9", "--trials", "2", "--out"]
        .iter()
        .map(|s| s.to_string())
        .chain([first.to_string_lossy().into_owned(), "--resume".into()])
        .collect::<Vec<_>>();
    let line = refused(&sweep);
    assert!(line.contains("another set-up"), "{line}");
    assert!(files(&first) == before, "the sweep changed the directory");
    // --resume needs a directory.
    let args: Vec<String> = common
        .iter()
        .map(|s| s.to_string())
        .chain(["--resume".into()])
        .collect();
    let line = refused(&args);
    assert!(line.contains("--resume needs --out"), "{line}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_killed_sweep_resumes_to_the_bytes_of_an_uninterrupted_one() {
    let dir = scratch("resume-sweep");
    let common = [
        "sweep",
        "--gaps",
        "5.7,9",
        "--trials",
        "24",
        "--seed",
        "3",
        "--threads",
        "1",
    ];
    let (whole, killed) = (dir.join("whole"), dir.join("killed"));
    ok(&with_out(&common, &whole, &[]));
    // Killed in its second point: the first one's journal is finished, the second's not.
    let second = killed.join("journal/point-1.jsonl");
    kill_part_way(&with_out(&common, &killed, &[]), &second, 1);
    assert_eq!(records(&killed.join("journal/point-0.jsonl")), 24);
    assert!(records(&second) < 24, "the second point was not finished");
    assert!(!killed.join("sweep.json").exists(), "no final files yet");
    let before = files(&killed);
    let line = refused(&with_out(&common, &killed, &[]));
    assert!(line.contains("add --resume"), "{line}");
    // Another sweep's points.
    let other: Vec<&str> = common
        .iter()
        .copied()
        .map(|a| if a == "5.7,9" { "5.7,12" } else { a })
        .collect();
    let line = refused(&with_out(&other, &killed, &["--resume"]));
    assert!(line.contains("another set-up"), "{line}");
    assert!(
        files(&killed) == before,
        "the refusals changed the directory"
    );
    ok(&with_out(&common, &killed, &["--resume"]));
    let mut finals = SWEEP_FILES.to_vec();
    finals.extend(["journal/point-0.jsonl", "journal/point-2.jsonl"]);
    assert_same(&whole, &killed, &finals);
    // And its shards resume too.
    let shard: Vec<&str> = common.iter().copied().chain(["--shard", "1/2"]).collect();
    let (a, b) = (dir.join("shard"), dir.join("shard-resumed"));
    ok(&with_out(&shard, &a, &[]));
    ok(&with_out(&shard, &b, &["--resume"]));
    ok(&with_out(&shard, &b, &["--resume"]));
    assert_same(&a, &b, &["sweep.json", "journal/point-1.jsonl"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_killed_study_of_bodies_resumes_and_its_shards_merge_to_the_whole() {
    let dir = scratch("resume-bodies");
    let common = [
        "bodies",
        "--media",
        "wheels",
        "--segment-counts",
        "13",
        "--wavelength-counts",
        "7",
        "--wave-numbers",
        "1",
        "--amplitudes",
        "0.605",
        "--trials",
        "12",
        "--seed",
        "3",
        "--threads",
        "1",
    ];
    let (whole, killed) = (dir.join("whole"), dir.join("killed"));
    ok(&with_out(&common, &whole, &[]));
    // Two bodies (the base, and 7 segments carrying its wave: k = 0.5), each at a single post
    // and behind a row.
    assert!(whole.join("journal/point-3.jsonl").exists());
    assert!(!whole.join("journal/point-4.jsonl").exists());
    let second = killed.join("journal/point-1.jsonl");
    kill_part_way(&with_out(&common, &killed, &[]), &second, 1);
    assert!(records(&second) < 12, "the second point was not finished");
    ok(&with_out(&common, &killed, &["--resume"]));
    let finals = [
        "bodies.json",
        "bodies.csv",
        "collapse.svg",
        "predictors.svg",
    ];
    assert_same(&whole, &killed, &finals);
    // Its shards, merged, are the whole study.
    let (a, b, merged) = (dir.join("a"), dir.join("b"), dir.join("merged"));
    for (shard, out) in [("0/2", &a), ("1/2", &b)] {
        let args: Vec<&str> = common.iter().copied().chain(["--shard", shard]).collect();
        ok(&with_out(&args, out, &[]));
    }
    let parts = [a.join("bodies.json"), b.join("bodies.json")];
    let mut args = vec!["merge".to_string()];
    args.extend(parts.iter().map(|p| p.to_string_lossy().into_owned()));
    ok(&with_out(
        &args.iter().map(String::as_str).collect::<Vec<_>>(),
        &merged,
        &[],
    ));
    let text = std::fs::read_to_string(whole.join("bodies.json")).expect("the whole's JSON");
    assert!(
        text.contains("\"waves\": 0.5"),
        "the wavelength axis's body is run"
    );
    for name in finals {
        let ours = std::fs::read(whole.join(name)).expect("the whole's file");
        assert!(
            std::fs::read(merged.join(name)).ok() == Some(ours),
            "{name} differs"
        );
    }
    // One shard alone is not the study.
    let line = refused(&with_out(
        &["merge", &parts[0].to_string_lossy()],
        &dir.join("half"),
        &[],
    ));
    assert!(line.contains("a shard is missing"), "{line}");
    let _ = std::fs::remove_dir_all(&dir);
}
