//! Reading kept runs back: a run's trials when it resumes ([`Keeper::read`]), and the
//! batches another tab writes while this one watches ([`Keeper::read_from`]).

use super::keeper::Keeper;
use super::keys::{batch_key, plan_key};
use super::record;
use sim::Plan;
use sim::experiment::ensemble::Summary;
use std::collections::BTreeSet;

impl Keeper {
    /// The trials kept of `plan`, in the order they were kept. Records that do not read, or
    /// that are not of the plan, are dropped from the shelf, and the user is told; a trial
    /// kept twice (two tabs ran it) is kept once.
    pub fn read(&mut self, plan: &Plan) -> Vec<(Summary, Vec<u32>)> {
        self.sync();
        let key = plan_key(plan);
        let Some(at) = self.index.runs.iter().position(|r| r.plan == key) else {
            return Vec::new();
        };
        let batches = self.index.runs[at].batches;
        let (mut out, mut seen, mut dropped, mut size) = (Vec::new(), BTreeSet::new(), 0, 0);
        let mut missing = 0;
        for n in 0..batches {
            let name = batch_key(key, n);
            let text = self.shelf.get(&name);
            missing += usize::from(text.is_none());
            let batch = Batch::decode(text.as_deref().unwrap_or(""), plan, &mut seen, &mut out);
            dropped += batch.unreadable;
            let value = batch.good.join("\n");
            // A batch missing is left as it is: another tab's write of it may still be on
            // its way here. One with bad or repeated lines is written again without them
            // (smaller than it was, so the shelf takes it; if it does not, the user hears).
            if text.is_some()
                && batch.changed
                && let Err(why) = self.shelf.set(&name, &value)
            {
                self.said.push(format!(
                    "could not rewrite a kept run without its bad lines: {why}"
                ));
            }
            size += name.len() + value.len();
        }
        let run = &mut self.index.runs[at];
        let kept = out.len() as u64;
        if (run.kept, run.size) != (kept, size) {
            (run.kept, run.size) = (kept, size);
            self.write_index();
        }
        if dropped > 0 {
            self.said.push(format!(
                "{dropped} kept record{} of this set-up could not be read and {} dropped; \
                 {} will run again.",
                if dropped == 1 { "" } else { "s" },
                if dropped == 1 { "was" } else { "were" },
                if dropped == 1 {
                    "its trial"
                } else {
                    "their trials"
                },
            ));
        }
        if missing > 0 {
            self.said.push(
                "Part of the trials kept of this set-up was missing; those trials will run \
                 again."
                    .into(),
            );
        }
        out
    }

    /// The trials of `plan` that another tab has kept in its batches from number `from` on,
    /// and the number of the first batch not read yet, to pass next time. It only reads:
    /// this is how a tab watches a run that another tab runs. A batch the index lists but
    /// the shelf does not hold yet (the page's shelf hears of other tabs' writes a moment
    /// after their index names them) is waited for: read next time, unless a later batch is
    /// there, in which case it was lost and is passed over.
    pub fn read_from(&mut self, plan: &Plan, from: u32) -> (Vec<(Summary, Vec<u32>)>, u32) {
        self.sync();
        let key = plan_key(plan);
        let batches = self
            .index
            .runs
            .iter()
            .find(|r| r.plan == key)
            .map_or(0, |r| r.batches);
        let texts: Vec<Option<String>> = (from..batches)
            .map(|n| self.shelf.get(&batch_key(key, n)))
            .collect();
        // Up to the last batch held: those before it that are missing are lost.
        let held = texts.iter().rposition(Option::is_some).map_or(0, |i| i + 1);
        let (mut out, mut seen) = (Vec::new(), BTreeSet::new());
        for text in texts[..held].iter().flatten() {
            Batch::decode(text, plan, &mut seen, &mut out);
        }
        (out, from + held as u32)
    }
}

/// One batch as read: its good lines, and what was wrong with the rest.
struct Batch<'a> {
    /// The lines kept.
    good: Vec<&'a str>,
    /// Lines that do not read, or are not of the plan.
    unreadable: usize,
    /// Whether any line was left out (unreadable, or a trial read already).
    changed: bool,
}

impl<'a> Batch<'a> {
    /// Reads `text`'s lines, adding each trial of `plan` not in `seen` to it and to `out`.
    fn decode(
        text: &'a str,
        plan: &Plan,
        seen: &mut BTreeSet<u64>,
        out: &mut Vec<(Summary, Vec<u32>)>,
    ) -> Self {
        let mut batch = Self {
            good: Vec::new(),
            unreadable: 0,
            changed: false,
        };
        for line in text.split('\n').filter(|l| !l.is_empty()) {
            match record::decode(line) {
                Ok((s, p)) if s.index < plan.trials && plan.shard.holds(s.index) => {
                    if seen.insert(s.index) {
                        batch.good.push(line);
                        out.push((s, p));
                    } else {
                        batch.changed = true;
                    }
                }
                _ => {
                    batch.unreadable += 1;
                    batch.changed = true;
                }
            }
        }
        batch
    }
}
