//! The journal of a design's search in `--out DIR`: every candidate's score, kept on disk as it
//! is scored, so that `--resume` can continue a search that was killed, or run more
//! generations of one that finished, and end with the files an uninterrupted search writes.
//!
//! The search is deterministic from its seed: resumed, CMA-ES proposes the same candidates
//! again, and each one the journal holds takes its score from there instead of running its
//! trials.
//!
//! `DIR/design_journal.jsonl` is JSON Lines. Line 1 names the search: `{"schema":
//! "scatter.design-journal/1", "search": {...}}`, everything that decides its candidates and
//! their scores but the number of generations. Every further line is one candidate:
//! `{"generation": g, "x": [..], "score": s}`, `x` its point as CMA-ES proposed it. Floats are
//! written so that they read back exactly. A last line cut short by a kill is dropped. While a
//! search runs, candidates are in the order they were scored; when it ends, the journal is
//! rewritten in generation order (into a temporary file, then renamed over it), so that a
//! finished journal is the same bytes however the search went. (It keeps every line it read
//! back: a search resumed for fewer generations than its journal holds ends with its own
//! `design.json`, but with the longer journal.) The header names the build's version and the
//! version of the trials' integration, so that scores from another build are not reused.
//!
//! A search cut into shards (`--shard i/n`, all into the same `DIR`) keeps shard `i`'s scores
//! in `DIR/design_journal.shard-i-of-n.jsonl`. Every journal reads every other one in `DIR`
//! too (the same header, or it is refused), so each shard takes the others' scores from their
//! files, and a search run without `--shard` after them finds every score the shards kept and
//! ends with the journal, in generation order, that an uninterrupted search writes.

use anyhow::{Context as _, Result, bail, ensure};
use serde::{Deserialize, Serialize};
use sim::Shard;
use std::collections::HashMap;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The journal's file name in `--out DIR`.
pub const FILE: &str = "design_journal.jsonl";

const SCHEMA: &str = "scatter.design-journal/1";

#[derive(Serialize, Deserialize)]
struct Header {
    schema: String,
    search: serde_json::Value,
}

#[derive(Clone, Serialize, Deserialize)]
struct Line {
    generation: u64,
    x: Vec<f64>,
    score: f64,
}

/// The journal's file name for `shard` ([`FILE`] for the whole search).
fn file_name(shard: Shard) -> String {
    if shard == Shard::WHOLE {
        FILE.into()
    } else {
        format!(
            "design_journal.shard-{}-of-{}.jsonl",
            shard.index, shard.count
        )
    }
}

/// Whether `name` is a design journal's file name, a shard's or the whole search's.
fn is_journal(name: &str) -> bool {
    name == FILE || (name.starts_with("design_journal.shard-") && name.ends_with(".jsonl"))
}

/// An open journal: the scores read back, and the file new ones go to.
pub struct Journal {
    kept: HashMap<(u64, Vec<u64>), f64>,
    header: Header,
    /// Every line of its own file, read back or kept since.
    lines: Mutex<Vec<Line>>,
    /// The lines of the other journals in its directory (other shards').
    others: Vec<Line>,
    /// The file, and its length after the last whole line.
    file: Mutex<(std::fs::File, u64)>,
    path: PathBuf,
}

impl Journal {
    /// Opens `dir`'s journal of `shard` for the search `search`: a new one, or (with
    /// `resume`) the one there, if it is this search's, beside every other journal in `dir`.
    /// Without `resume`, a journal already there (any shard's) is refused.
    pub fn open(dir: &Path, search: serde_json::Value, resume: bool, shard: Shard) -> Result<Self> {
        let path = dir.join(file_name(shard));
        let header = Header {
            schema: SCHEMA.into(),
            search,
        };
        let neighbours = journals(dir)?;
        ensure!(
            resume || neighbours.is_empty(),
            "{} holds a design's journal: add --resume to go on with it, or pick another --out",
            dir.display()
        );
        let mut lines = Vec::new();
        let mut others = Vec::new();
        for other in neighbours
            .iter()
            .filter(|p| p.file_name() != path.file_name())
        {
            others.extend(read(other, &header, false)?);
        }
        if path.exists() {
            lines = read(&path, &header, true)?;
        } else {
            std::fs::create_dir_all(dir).with_context(|| format!("making {}", dir.display()))?;
            let mut text = serde_json::to_string(&header).context("writing the journal")?;
            text.push('\n');
            // Whole or not at all: a kill while writing leaves no journal.
            let temporary = part(&path);
            std::fs::write(&temporary, text)
                .and_then(|()| std::fs::rename(&temporary, &path))
                .with_context(|| format!("writing {}", path.display()))?;
        }
        let file = std::fs::OpenOptions::new()
            .append(true)
            .open(&path)
            .with_context(|| format!("opening {}", path.display()))?;
        let length = file
            .metadata()
            .with_context(|| format!("reading {}", path.display()))?
            .len();
        Ok(Self {
            kept: others
                .iter()
                .chain(&lines)
                .map(|l| ((l.generation, bits(&l.x)), l.score))
                .collect(),
            header,
            lines: Mutex::new(lines),
            others,
            file: Mutex::new((file, length)),
            path,
        })
    }

    /// How many scores it held when it was opened.
    pub fn len(&self) -> usize {
        self.kept.len()
    }

    /// The score kept for the candidate `x` of generation `generation`, if any.
    pub fn score(&self, generation: u64, x: &[f64]) -> Option<f64> {
        self.kept.get(&(generation, bits(x))).copied()
    }

    /// Keeps a candidate's score, written to the file at once. A score or point that is not
    /// finite (which JSON cannot hold; the search stops on it) is not kept. A write that fails
    /// part-way is cut back off the file.
    pub fn keep(&self, generation: u64, x: &[f64], score: f64) -> Result<()> {
        if !score.is_finite() || x.iter().any(|v| !v.is_finite()) {
            return Ok(());
        }
        let line = Line {
            generation,
            x: x.to_vec(),
            score,
        };
        let mut text = serde_json::to_string(&line).context("writing the journal")?;
        text.push('\n');
        let mut file = self.file.lock().unwrap_or_else(|e| e.into_inner());
        let (handle, length) = &mut *file;
        if let Err(e) = handle.write_all(text.as_bytes()) {
            let _ = handle.set_len(*length);
            return Err(e).with_context(|| format!("writing {}", self.path.display()));
        }
        *length += text.len() as u64;
        self.lines
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push(line);
        Ok(())
    }

    /// Rewrites the journal in generation order, each generation's candidates by their
    /// coordinates' bits, with every other journal's scores it read (each candidate once).
    pub fn finish(self) -> Result<()> {
        let mut lines = self.lines.into_inner().unwrap_or_else(|e| e.into_inner());
        lines.extend(self.others);
        lines.sort_by_key(|l| (l.generation, bits(&l.x)));
        lines.dedup_by_key(|l| (l.generation, bits(&l.x)));
        let mut text = serde_json::to_string(&self.header).context("writing the journal")?;
        text.push('\n');
        for line in &lines {
            text += &serde_json::to_string(line).context("writing the journal")?;
            text.push('\n');
        }
        let temporary = part(&self.path);
        std::fs::write(&temporary, text)
            .with_context(|| format!("writing {}", self.path.display()))?;
        std::fs::rename(&temporary, &self.path)
            .with_context(|| format!("writing {}", self.path.display()))
    }
}

/// Where a journal at `path` is written before it is renamed over it.
fn part(path: &Path) -> PathBuf {
    let mut name = path.as_os_str().to_os_string();
    name.push(".part");
    PathBuf::from(name)
}

/// Every design journal in `dir` (none if `dir` does not exist).
fn journals(dir: &Path) -> Result<Vec<PathBuf>> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Ok(Vec::new());
    };
    let mut found = Vec::new();
    for entry in entries {
        let entry = entry.with_context(|| format!("reading {}", dir.display()))?;
        if entry.file_name().to_str().is_some_and(is_journal) {
            found.push(entry.path());
        }
    }
    found.sort();
    Ok(found)
}

/// The candidates' scores in the journal at `path`, checked against `header`; a last line
/// cut short is dropped, and with `cut`, cut off the file.
fn read(path: &Path, header: &Header, cut: bool) -> Result<Vec<Line>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let mut lines = text.split_inclusive('\n');
    let first = lines.next().unwrap_or_default();
    let theirs: Header = serde_json::from_str(first.trim_end()).with_context(|| {
        format!(
            "{}: line 1 is not a design journal's header",
            path.display()
        )
    })?;
    if theirs.schema != header.schema {
        bail!("{}: not a {SCHEMA} journal", path.display());
    }
    if theirs.search != header.search {
        let field = differing(&theirs.search, &header.search).unwrap_or_default();
        bail!(
            "{} is another search's journal (its {field} differs): pick another --out",
            path.display()
        );
    }
    let mut kept = Vec::new();
    let mut good = first.len();
    for (k, line) in lines.enumerate() {
        let whole = line.ends_with('\n');
        match serde_json::from_str::<Line>(line.trim_end()) {
            Ok(l) if whole => {
                kept.push(l);
                good += line.len();
            }
            // The last line, cut short: dropped.
            _ if !whole => break,
            Ok(_) | Err(_) => bail!(
                "{}: line {} is not a candidate's score",
                path.display(),
                k + 2
            ),
        }
    }
    if cut && good < text.len() {
        let file = std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .with_context(|| format!("opening {}", path.display()))?;
        file.set_len(good as u64)
            .with_context(|| format!("cutting {}", path.display()))?;
    }
    Ok(kept)
}

/// The first field (as a dotted path) in which two JSON values differ.
fn differing(a: &serde_json::Value, b: &serde_json::Value) -> Option<String> {
    match (a, b) {
        (serde_json::Value::Object(x), serde_json::Value::Object(y)) => {
            let keys = x.keys().chain(y.keys());
            for key in keys {
                match (x.get(key), y.get(key)) {
                    (Some(u), Some(v)) if u == v => {}
                    (Some(u), Some(v)) => {
                        return Some(match differing(u, v) {
                            Some(inner) if !inner.is_empty() => format!("{key}.{inner}"),
                            _ => key.clone(),
                        });
                    }
                    _ => return Some(key.clone()),
                }
            }
            None
        }
        _ if a == b => None,
        _ => Some(String::new()),
    }
}

/// A point's coordinates as their bits, to look it up exactly.
fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("design-journal-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        dir
    }

    #[test]
    fn scores_read_back_exactly_and_a_cut_line_is_dropped() {
        let dir = dir("read");
        let search = serde_json::json!({"seed": 3, "space": {"posts": 2}});
        let journal =
            Journal::open(&dir, search.clone(), false, Shard::WHOLE).expect("a new journal");
        let x = [0.1 + 0.2, 1.0 / 3.0];
        journal.keep(0, &x, 12.345_678_901_234_567).expect("kept");
        journal.keep(1, &[0.5, 0.5], -3.0).expect("kept");
        drop(journal);
        // A kill in the middle of a line.
        let path = dir.join(FILE);
        let mut text = std::fs::read_to_string(&path).expect("the file");
        text.push_str("{\"generation\": 2, \"x\": [0.");
        std::fs::write(&path, &text).expect("written");
        let again = Journal::open(&dir, search.clone(), true, Shard::WHOLE).expect("resumed");
        assert_eq!(again.len(), 2);
        assert_eq!(again.score(0, &x), Some(12.345_678_901_234_567));
        assert_eq!(again.score(1, &[0.5, 0.5]), Some(-3.0));
        assert_eq!(again.score(0, &[0.5, 0.5]), None, "another generation's");
        assert!(
            std::fs::read_to_string(&path)
                .expect("the file")
                .ends_with("}\n")
        );
        // Finished, in generation order whatever the order they were kept in.
        again.keep(0, &[0.9, 0.9], 1.0).expect("kept");
        again.finish().expect("finished");
        let text = std::fs::read_to_string(&path).expect("the file");
        let generations: Vec<u64> = text
            .lines()
            .skip(1)
            .map(|l| serde_json::from_str::<Line>(l).expect("a line").generation)
            .collect();
        assert_eq!(generations, [0, 0, 1]);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn shards_read_each_others_scores_and_the_whole_search_ends_with_them_all() {
        let dir = dir("shards");
        let search = serde_json::json!({"seed": 3, "space": {"posts": 2}});
        let shard = |i| Shard::new(i, 2).expect("a shard");
        let first = Journal::open(&dir, search.clone(), false, shard(0)).expect("shard 0");
        first.keep(0, &[0.1, 0.1], 1.0).expect("kept");
        drop(first);
        let refused = Journal::open(&dir, search.clone(), false, shard(1));
        assert!(
            refused.is_err(),
            "another shard's journal is there: --resume"
        );
        let second = Journal::open(&dir, search.clone(), true, shard(1)).expect("shard 1");
        assert_eq!(second.score(0, &[0.1, 0.1]), Some(1.0), "shard 0's score");
        second.keep(0, &[0.2, 0.2], 2.0).expect("kept");
        drop(second);
        assert!(dir.join("design_journal.shard-1-of-2.jsonl").exists());
        let whole = Journal::open(&dir, search.clone(), true, Shard::WHOLE).expect("the whole");
        assert_eq!(whole.len(), 2);
        assert_eq!(whole.score(0, &[0.2, 0.2]), Some(2.0), "shard 1's score");
        whole.keep(1, &[0.3, 0.3], 3.0).expect("kept");
        whole.finish().expect("finished");
        let text = std::fs::read_to_string(dir.join(FILE)).expect("the whole journal");
        let scores: Vec<f64> = text
            .lines()
            .skip(1)
            .map(|l| serde_json::from_str::<Line>(l).expect("a line").score)
            .collect();
        assert_eq!(scores, [1.0, 2.0, 3.0]);
        let other = serde_json::json!({"seed": 4, "space": {"posts": 2}});
        let err = Journal::open(&dir, other, true, shard(0))
            .err()
            .expect("refused");
        assert!(err.to_string().contains("its seed differs"), "{err}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn another_search_or_no_resume_is_refused() {
        let dir = dir("refuse");
        let search = serde_json::json!({"seed": 3, "space": {"posts": 2}});
        drop(Journal::open(&dir, search.clone(), false, Shard::WHOLE).expect("a new journal"));
        let err = Journal::open(&dir, search.clone(), false, Shard::WHOLE)
            .err()
            .expect("refused");
        assert!(err.to_string().contains("add --resume"), "{err}");
        let other = serde_json::json!({"seed": 3, "space": {"posts": 4}});
        let err = Journal::open(&dir, other, true, Shard::WHOLE)
            .err()
            .expect("refused");
        assert!(err.to_string().contains("its space.posts differs"), "{err}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
