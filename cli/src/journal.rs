//! The journal of a run into `--out DIR`: every finished trial, kept on disk as it finishes, so
//! that `--resume` can continue a run that was killed and end with the files an uninterrupted
//! run writes, byte for byte.
//!
//! # Where
//!
//! `scatter ensemble --out DIR` keeps `DIR/journal.jsonl`; `scatter sweep --out DIR` keeps one
//! journal per point it runs, `DIR/journal/point-<k>.jsonl`, `k` being the point's number in
//! the whole sweep (over frequencies, then amplitudes, then the single post and each gap; the
//! numbers `--shard` counts); `scatter bodies --out DIR` keeps its points' the same way, numbered
//! over grounds, then bodies, then the single post and the row.
//!
//! # Format
//!
//! JSON Lines: one JSON object per line, each line ending in `\n`.
//!
//! - Line 1, the header, names the run: `{"schema": "scatter.journal/1", "grid": <the map's
//!   MapGrid>, "plan": <the sim::Plan: the whole calibrated set-up, placement, seed, trials and
//!   shard>}`; a sweep point's header also has `"sweep": {"point": k, "frequencies": [..],
//!   "amplitudes": [..], "gaps_cm": [..], "shard": {"index": i, "count": n}}` (the sweep's
//!   points and its shard of them); a study of bodies' point has `"sweep": {"point": k,
//!   "study": "bodies", "media": [..], "bodies": [..], "gap_cm": g, "shard": ..}`. A run
//!   resumes only from a header equal to its own.
//! - Every further line is one finished trial: `{"index": i, "summary": <sim::Summary>,
//!   "pixels": [..]}`, the pixels being the map's pixels its head crossed
//!   ([`sim::MapGrid::pixels_crossed`] on the header's grid): what
//!   [`sim::Ensemble::add_parts`] needs. Floats are written so that they read back exactly.
//!
//! While a run goes, the trials are in the order they finished; when every trial of the plan
//! is in, the journal is rewritten (into a temporary file, then renamed over it) with the
//! trials in index order, so that a finished journal is the same bytes however the run went.
//! A trial whose summary would not read back as itself (a NaN, which JSON cannot hold) is
//! left out, and runs again on a resume.
//!
//! # Flushing
//!
//! One thread writes the records. A record goes to the file at once if it is the run's first
//! or the last write is [`FLUSH_EVERY`] (0.25 s) old or more; otherwise it waits, with those
//! that follow, until it is (or until a megabyte of records has gathered): a killed run loses
//! at most the last 0.25 s of finished trials, and the file is written at most about four
//! times a second. The records are written to the operating system, not synced to the disk,
//! so they outlive the process (a kill, a crash, an out-of-memory end) but not necessarily a
//! power cut. The header, and the rewritten journal, are synced and renamed into place, so
//! a journal always starts with a whole header. A trial takes about 4 KB, mostly its pixels.
//!
//! # Refusals
//!
//! A run without `--resume` refuses a directory that holds a journal (an ensemble's or a
//! sweep point's), saying to add `--resume` or to pick another directory. A run with
//! `--resume` refuses a directory holding a journal that is not one of its own or whose header
//! differs from its own, naming the first field that differs; both refusals come before
//! anything is written. With `--resume` and no journal yet, the run starts from its first
//! trial.
//!
//! # Reading back
//!
//! On `--resume`, the last line, if it does not parse as a whole record (a write cut short),
//! is dropped, and the file cut back to the line before it. Any other line that is not a
//! record of this plan (not JSON, a trial outside the plan or shard, a trial twice) is an
//! error naming the file and the line. The run then skips the trials the journal holds, runs
//! the rest, appends them, and builds its ensemble from both.

use anyhow::{Context as _, Result, bail, ensure};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use sim::{Ensemble, MapGrid, Plan, Summary, TrialRecord};
use std::fs::{File, OpenOptions};
use std::io::{BufRead as _, BufReader, BufWriter, Write as _};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, RecvTimeoutError};
use std::time::{Duration, Instant};

/// The schema a journal's header names.
pub const SCHEMA: &str = "scatter.journal/1";

/// The longest a finished trial's record waits before it is written.
pub const FLUSH_EVERY: Duration = Duration::from_millis(250);

/// The journal of `scatter ensemble`, in its `--out` directory.
const ENSEMBLE_FILE: &str = "journal.jsonl";

/// The folder of a sweep's journals, one per point, in its `--out` directory.
const SWEEP_FOLDER: &str = "journal";

/// One finished trial, as a journal's line holds it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Record {
    /// The trial's index in its ensemble.
    pub index: u64,
    /// What the statistics need of it.
    pub summary: Summary,
    /// The map's pixels its head crossed.
    pub pixels: Vec<u32>,
}

impl Record {
    /// What the journal keeps of `record`, on the map `grid`.
    pub fn of(record: &TrialRecord, grid: &MapGrid) -> Self {
        Self {
            index: record.index,
            summary: Summary::of(record),
            pixels: grid.pixels_crossed(&record.path),
        }
    }

    /// Its line (without the newline), or `None` if that would not read back as this record.
    pub fn line(&self) -> Option<String> {
        let line = serde_json::to_string(self).ok()?;
        let back: Self = serde_json::from_str(&line).ok()?;
        (back == *self).then_some(line)
    }
}

/// The ensemble of `records`, on `grid`: the same as adding their trials one by one.
pub fn ensemble_of(grid: MapGrid, records: &[Record]) -> Ensemble {
    let mut ensemble = Ensemble::new(grid);
    for record in records {
        ensemble.add_parts(record.summary.clone(), &record.pixels);
    }
    ensemble
}

/// A journal a run keeps: where, and the header that names the run.
pub struct Journal {
    /// The run's `--out` directory, for messages.
    dir: PathBuf,
    /// The journal file.
    path: PathBuf,
    /// Its first line.
    header: Value,
}

impl Journal {
    /// The journal of `scatter ensemble --out dir` running `plan` on `grid`.
    pub fn ensemble(dir: &Path, plan: &Plan, grid: &MapGrid) -> Result<Self> {
        Self::new(dir, dir.join(ENSEMBLE_FILE), plan, grid, None)
    }

    /// The journal of point `number` of `scatter sweep --out dir`, running `plan` on `grid`;
    /// `sweep` names the sweep's points and shard.
    pub fn sweep_point(
        dir: &Path,
        number: u64,
        sweep: &Value,
        plan: &Plan,
        grid: &MapGrid,
    ) -> Result<Self> {
        let mut sweep = sweep.clone();
        sweep["point"] = number.into();
        let path = dir.join(SWEEP_FOLDER).join(format!("point-{number}.jsonl"));
        Self::new(dir, path, plan, grid, Some(sweep))
    }

    fn new(
        dir: &Path,
        path: PathBuf,
        plan: &Plan,
        grid: &MapGrid,
        sweep: Option<Value>,
    ) -> Result<Self> {
        let mut header = serde_json::json!({
            "schema": SCHEMA,
            "grid": serde_json::to_value(grid).context("writing the journal's header")?,
            "plan": serde_json::to_value(plan).context("writing the journal's header")?,
        });
        if let Some(sweep) = sweep {
            header["sweep"] = sweep;
        }
        Ok(Self {
            dir: dir.to_path_buf(),
            path,
            header,
        })
    }

    /// The map grid the header names.
    pub fn grid(&self) -> Result<MapGrid> {
        serde_json::from_value(self.header["grid"].clone()).context("the journal's grid")
    }

    /// The journal's path inside the `--out` directory, for messages.
    fn name(&self) -> String {
        self.path
            .strip_prefix(&self.dir)
            .unwrap_or(&self.path)
            .display()
            .to_string()
    }

    /// The refusal of a resumed run whose journal names another run: the first field that
    /// differs.
    fn another_setup(&self, theirs: &Value) -> anyhow::Error {
        let what = difference(theirs, &self.header).map_or_else(
            || format!("{} names another run", self.name()),
            |(path, theirs, ours)| {
                format!("{}'s {path} is {theirs}, this run's {ours}", self.name())
            },
        );
        anyhow::anyhow!(
            "{} holds the records of another set-up: {what}",
            self.dir.display()
        )
    }

    /// Refuses a journal whose header is not this run's, reading only its first line.
    fn check_header(&self) -> Result<()> {
        let file = File::open(&self.path).with_context(|| self.reading())?;
        let mut line = Vec::new();
        BufReader::new(file)
            .read_until(b'\n', &mut line)
            .with_context(|| self.reading())?;
        let header = self.parse_header(&line)?;
        if header != self.header {
            return Err(self.another_setup(&header));
        }
        Ok(())
    }

    fn reading(&self) -> String {
        format!("reading {}", self.path.display())
    }

    /// The header on `line` (line 1), or an error naming the file.
    fn parse_header(&self, line: &[u8]) -> Result<Value> {
        let header: Value = serde_json::from_slice(line.strip_suffix(b"\n").unwrap_or(line))
            .ok()
            .filter(|h: &Value| h.get("schema").is_some_and(Value::is_string))
            .with_context(|| {
                format!(
                    "{} line 1 is not a scatter journal's header",
                    self.path.display()
                )
            })?;
        Ok(header)
    }

    /// Opens the journal for `plan`'s trials: reads the records it holds, if it exists (cutting
    /// off a torn last line), or makes it with its header. Run [`check`] first.
    pub fn open(&self, plan: &Plan) -> Result<(Vec<Record>, Writer)> {
        let tmp = temporary(&self.path);
        let records = if self.path.exists() {
            let records = self.read(plan)?;
            // A temporary file left by a run killed while rewriting the journal.
            remove_if_there(&tmp)?;
            records
        } else {
            let parent = self.path.parent().unwrap_or(Path::new("."));
            std::fs::create_dir_all(parent)
                .with_context(|| format!("making {}", parent.display()))?;
            let mut text = self.header_line()?;
            text.push('\n');
            replace(&self.path, text.as_bytes())?;
            Vec::new()
        };
        let file = OpenOptions::new()
            .append(true)
            .open(&self.path)
            .with_context(|| format!("opening {}", self.path.display()))?;
        // One run at a time: a second one on the same journal (a requeued shard overlapping
        // the first, say) would append the same trials again.
        if file.try_lock().is_err() {
            bail!(
                "another scatter run is writing {}: wait for it to end",
                self.path.display()
            );
        }
        let writer = Writer {
            path: self.path.clone(),
            header: self.header_line()?,
            file: BufWriter::with_capacity(1 << 20, file),
            last: None,
        };
        Ok((records, writer))
    }

    fn header_line(&self) -> Result<String> {
        serde_json::to_string(&self.header).context("writing the journal's header")
    }

    /// The records of an existing journal, checked against `plan`; a torn last line is cut
    /// off the file.
    fn read(&self, plan: &Plan) -> Result<Vec<Record>> {
        let bytes = std::fs::read(&self.path).with_context(|| self.reading())?;
        // Each line with the offset just past it (its newline, if it has one).
        let mut lines: Vec<(&[u8], usize)> = Vec::new();
        let mut from = 0;
        while from < bytes.len() {
            let end = bytes[from..]
                .iter()
                .position(|&b| b == b'\n')
                .map_or(bytes.len(), |at| from + at + 1);
            lines.push((&bytes[from..end], end));
            from = end;
        }
        let Some(((first, _), rest)) = lines.split_first() else {
            bail!("{} is empty: no header", self.path.display());
        };
        let header = self.parse_header(first)?;
        if header != self.header {
            return Err(self.another_setup(&header));
        }
        let mut records: Vec<Record> = Vec::new();
        let mut seen = std::collections::BTreeSet::new();
        let mut keep = lines[0].1;
        for (k, &(line, end)) in rest.iter().enumerate() {
            let number = k + 2;
            let at = || format!("{} line {number}", self.path.display());
            let text = line.strip_suffix(b"\n").unwrap_or(line);
            let record: Record = match serde_json::from_slice(text) {
                Ok(record) => record,
                // The last line, cut short by a kill or a crash.
                Err(_) if k + 1 == rest.len() => break,
                Err(e) => bail!("{} is not a trial's record ({e})", at()),
            };
            ensure!(
                record.index == record.summary.index,
                "{}: its index {} is not its summary's {}",
                at(),
                record.index,
                record.summary.index
            );
            ensure!(
                record.index < plan.trials && plan.shard.holds(record.index),
                "{}: trial {} is not one of this plan's",
                at(),
                record.index
            );
            ensure!(
                seen.insert(record.index),
                "{}: trial {} a second time",
                at(),
                record.index
            );
            records.push(record);
            keep = end;
        }
        let ends_a_line = bytes[..keep].ends_with(b"\n");
        if keep < bytes.len() || !ends_a_line {
            let file = OpenOptions::new()
                .write(true)
                .open(&self.path)
                .with_context(|| format!("opening {}", self.path.display()))?;
            file.set_len(keep as u64)
                .with_context(|| format!("cutting the torn end off {}", self.path.display()))?;
            if !ends_a_line {
                // A whole record whose newline was lost.
                let mut file = OpenOptions::new()
                    .append(true)
                    .open(&self.path)
                    .with_context(|| format!("opening {}", self.path.display()))?;
                file.write_all(b"\n")
                    .with_context(|| format!("writing {}", self.path.display()))?;
            }
        }
        Ok(records)
    }
}

/// Refuses, before anything is written into `dir`: a new run (not `resume`) in a directory
/// that holds a journal; a resumed one whose directory holds a journal that is not one of
/// `journals` (every journal this run keeps) or names another run.
pub fn check(dir: &Path, journals: &[Journal], resume: bool) -> Result<()> {
    let existing = existing(dir)?;
    if !resume {
        if let Some(first) = existing.first() {
            bail!(
                "{} already holds a journal ({}): add --resume to continue its run, or pick \
                 another --out directory",
                dir.display(),
                first.display()
            );
        }
        return Ok(());
    }
    for path in &existing {
        if !journals.iter().any(|j| j.path == *path) {
            bail!(
                "{} holds the records of another set-up: {} is not a journal of this run",
                dir.display(),
                path.strip_prefix(dir).unwrap_or(path).display()
            );
        }
    }
    for journal in journals {
        if journal.path.exists() {
            journal.check_header()?;
        }
    }
    Ok(())
}

/// The journals in `dir`: an ensemble's, and a sweep's points'.
fn existing(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut found = Vec::new();
    let ensemble = dir.join(ENSEMBLE_FILE);
    if ensemble.exists() {
        found.push(ensemble);
    }
    let folder = dir.join(SWEEP_FOLDER);
    if folder.is_dir() {
        let entries =
            std::fs::read_dir(&folder).with_context(|| format!("reading {}", folder.display()))?;
        let mut points = Vec::new();
        for entry in entries {
            let path = entry
                .with_context(|| format!("reading {}", folder.display()))?
                .path();
            let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
            if name.starts_with("point-") && name.ends_with(".jsonl") {
                points.push(path);
            }
        }
        points.sort();
        found.extend(points);
    }
    Ok(found)
}

/// Appends records to a journal, and rewrites it in index order at the end.
pub struct Writer {
    path: PathBuf,
    /// The header's line, without its newline.
    header: String,
    file: BufWriter<File>,
    /// When records were last written to the file, if they have been.
    last: Option<Instant>,
}

impl Writer {
    /// Writes every line `lines` brings, at most [`FLUSH_EVERY`] after it comes, until its
    /// senders are gone.
    pub fn keep(mut self, lines: &Receiver<String>) -> Result<Self> {
        let mut waiting = false;
        loop {
            let next = if waiting {
                lines.recv_timeout(FLUSH_EVERY.saturating_sub(self.since_last()))
            } else {
                lines.recv().map_err(|_| RecvTimeoutError::Disconnected)
            };
            match next {
                Ok(line) => {
                    self.file
                        .write_all(line.as_bytes())
                        .and_then(|()| self.file.write_all(b"\n"))
                        .with_context(|| format!("writing {}", self.path.display()))?;
                    waiting = true;
                }
                Err(RecvTimeoutError::Timeout) => {}
                Err(RecvTimeoutError::Disconnected) => {
                    self.flush()?;
                    return Ok(self);
                }
            }
            if waiting && self.since_last() >= FLUSH_EVERY {
                self.flush()?;
                waiting = false;
            }
        }
    }

    /// How long since records were last written: forever, before the first.
    fn since_last(&self) -> Duration {
        self.last.map_or(Duration::MAX, |t| t.elapsed())
    }

    fn flush(&mut self) -> Result<()> {
        self.file
            .flush()
            .with_context(|| format!("writing {}", self.path.display()))?;
        self.last = Some(Instant::now());
        Ok(())
    }

    /// Rewrites the journal with its header and `records` (every trial of the plan), in index
    /// order.
    pub fn finish(mut self, records: &[Record]) -> Result<()> {
        self.flush()?;
        drop(self.file);
        let mut sorted: Vec<&Record> = records.iter().collect();
        sorted.sort_by_key(|r| r.index);
        // Streamed into the temporary file, not built in memory: a big run's journal is
        // gigabytes.
        let tmp = temporary(&self.path);
        let file = File::create(&tmp).with_context(|| format!("writing {}", tmp.display()))?;
        let mut out = BufWriter::with_capacity(1 << 20, file);
        let mut write = || -> std::io::Result<()> {
            out.write_all(self.header.as_bytes())?;
            out.write_all(b"\n")?;
            for record in &sorted {
                if let Some(line) = record.line() {
                    out.write_all(line.as_bytes())?;
                    out.write_all(b"\n")?;
                }
            }
            out.flush()?;
            out.get_ref().sync_all()
        };
        write().with_context(|| format!("writing {}", tmp.display()))?;
        drop(out);
        std::fs::rename(&tmp, &self.path)
            .with_context(|| format!("writing {}", self.path.display()))
    }
}

/// Where `path` is written before it is renamed over it.
fn temporary(path: &Path) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".tmp");
    path.with_file_name(name)
}

/// Puts `contents` at `path` whole or not at all: into a temporary file, synced, then renamed.
fn replace(path: &Path, contents: &[u8]) -> Result<()> {
    let tmp = temporary(path);
    let mut file = File::create(&tmp).with_context(|| format!("writing {}", tmp.display()))?;
    file.write_all(contents)
        .and_then(|()| file.sync_all())
        .with_context(|| format!("writing {}", tmp.display()))?;
    drop(file);
    std::fs::rename(&tmp, path).with_context(|| format!("writing {}", path.display()))
}

fn remove_if_there(path: &Path) -> Result<()> {
    match std::fs::remove_file(path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            Err(e).with_context(|| format!("removing {}", path.display()))
        }
        _ => Ok(()),
    }
}

/// The first field in which two headers differ, as (its path, theirs, ours), looking first at
/// what a person sets (seed, trials, placement, shard, the sweep, the physics, the time cap)
/// and only then at what follows from it (the calibration).
fn difference(theirs: &Value, ours: &Value) -> Option<(String, String, String)> {
    const FIRST: [&str; 9] = [
        "schema",
        "plan.seed",
        "plan.trials",
        "plan.placement",
        "plan.shard",
        "sweep",
        "plan.setup.physics",
        "plan.setup.time_cap",
        "",
    ];
    FIRST.iter().find_map(|path| {
        let at = |v: &Value| {
            path.split('.')
                .filter(|k| !k.is_empty())
                .try_fold(v, |v, k| v.get(k))
                .cloned()
                .unwrap_or(Value::Null)
        };
        first_difference(path, &at(theirs), &at(ours))
    })
}

/// The first place, depth first, where `a` and `b` (at `path`) differ.
fn first_difference(path: &str, a: &Value, b: &Value) -> Option<(String, String, String)> {
    if a == b {
        return None;
    }
    let join = |key: &str| {
        if path.is_empty() {
            key.to_string()
        } else {
            format!("{path}.{key}")
        }
    };
    match (a, b) {
        // The same fields (not another variant of an enum): the first that differs.
        (Value::Object(x), Value::Object(y)) if x.keys().eq(y.keys()) => x
            .iter()
            .zip(y.values())
            .find_map(|((k, a), b)| first_difference(&join(k), a, b)),
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => x
            .iter()
            .zip(y)
            .enumerate()
            .find_map(|(i, (a, b))| first_difference(&join(&i.to_string()), a, b)),
        _ => Some((path.to_string(), brief(a), brief(b))),
    }
}

/// `value` as compact JSON, cut to 60 characters.
fn brief(value: &Value) -> String {
    let text = value.to_string();
    if text.chars().count() > 60 {
        format!("{}...", text.chars().take(57).collect::<String>())
    } else {
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_difference_names_what_a_person_set_first() {
        let a = serde_json::json!({"schema": SCHEMA, "plan": {"seed": 1, "setup": {"advance": 1.0, "physics": {"gap": 0.05}}}});
        let b = serde_json::json!({"schema": SCHEMA, "plan": {"seed": 1, "setup": {"advance": 2.0, "physics": {"gap": 0.06}}}});
        let (path, theirs, ours) = difference(&a, &b).unwrap_or_default();
        assert_eq!(
            (path.as_str(), theirs.as_str(), ours.as_str()),
            ("plan.setup.physics.gap", "0.05", "0.06")
        );
        let c = serde_json::json!({"schema": SCHEMA, "plan": {"seed": 2, "setup": {"advance": 2.0, "physics": {"gap": 0.06}}}});
        assert_eq!(
            difference(&c, &b).map(|d| d.0),
            Some("plan.seed".to_string())
        );
        assert_eq!(difference(&b, &b), None);
    }
}
