//! The status hook's report of the runs beside the ensemble: the *Robots* window's robots and
//! pair ensemble, and the *Design* window's search.

use super::places::Places;
use super::runs::Runs;
use super::windows::Windows;
use crate::live::design::Phase;

/// Tells what the *Robots* window runs (robots, simulated time, steps in which two touched,
/// why nothing runs) and where its choices of a pair, overtaking and a crowd are.
pub(super) fn report_robots(
    sink: &mut impl FnMut(&str, &str),
    places: &Places<'_>,
    windows: &Windows,
) {
    let figures = windows.robots.figures();
    let f = figures.as_ref();
    sink("robots", &f.map_or(String::new(), |f| f.robots.to_string()));
    sink(
        "robots-time",
        &f.map_or(String::new(), |f| format!("{:.1}", f.time)),
    );
    sink(
        "robots-contact-steps",
        &f.map_or(String::new(), |f| f.contact_steps.to_string()),
    );
    sink("robots-bodies", f.map_or("", |f| f.bodies.as_str()));
    sink(
        "robots-error",
        f.and_then(|f| f.error.as_deref()).unwrap_or(""),
    );
    for (key, name) in [
        ("robots-pair-at", crate::views::robots::PAIR_CHOICE),
        ("robots-overtake-at", crate::views::robots::OVERTAKE_CHOICE),
        ("robots-crowd-at", crate::views::robots::CROWD_CHOICE),
        ("pair-run-at", crate::views::pairs::RUN_BUTTON),
    ] {
        let rect = crate::widgets::noted::take::<egui::Rect>(places.ctx, name);
        sink(key, &rect.map_or(String::new(), |r| places.at(r)));
    }
}

/// Tells how far the pair ensemble has got (trials done, asked and failed, in how many the
/// robots met, the crossing angle in degrees, the workers running it), and once every trial is
/// in, its records' fingerprint, which `scatter pair`'s `pair.json` gives for the same trials.
pub(super) fn report_pairs(sink: &mut impl FnMut(&str, &str), runs: &Runs) {
    let pairs = runs.pairs.as_ref();
    if pairs.is_some() {
        sink("workers", &runs.workers().unwrap_or(0).to_string());
    }
    let count =
        |f: &dyn Fn(&crate::live::pairs::LivePairs) -> String| pairs.map_or(String::new(), f);
    sink("pair-done", &count(&|p| p.done().to_string()));
    sink("pair-trials", &count(&|p| p.total().to_string()));
    sink("pair-failed", &count(&|p| p.failed().len().to_string()));
    sink(
        "pair-met",
        &count(&|p| {
            p.records()
                .iter()
                .filter(|r| r.contact > 0.0)
                .count()
                .to_string()
        }),
    );
    sink(
        "pair-beta",
        &count(&|p| format!("{:.1}", p.setup().beta.to_degrees())),
    );
    let finished = pairs.filter(|p| p.finished());
    sink(
        "pair-fingerprint",
        finished
            .and_then(|p| p.statistics())
            .map_or("", |s| s.fingerprint.as_str()),
    );
}

/// Tells how far the design search has got: its phase (`searching`, `picking`, `picked`,
/// `verifying`, `verified`, `stopped`), the workers its rounds run on, the generations scored,
/// the last one's best score, the kept layout's selection score, the verdict on fresh trials
/// (`beats` or `does not beat`, once verified), the design's fresh score, why it stopped, and
/// where the window's search and verify buttons and choice of goal are.
pub(super) fn report_design(sink: &mut impl FnMut(&str, &str), places: &Places<'_>, runs: &Runs) {
    let design = runs.design.as_ref();
    let phase = design.map(|d| d.phase());
    sink(
        "design-phase",
        match phase {
            None => "",
            Some(Phase::Searching(_)) => "searching",
            Some(Phase::Picking) => "picking",
            Some(Phase::Picked) => "picked",
            Some(Phase::Verifying) => "verifying",
            Some(Phase::Verified(_)) => "verified",
            Some(Phase::Stopped(_)) => "stopped",
        },
    );
    sink(
        "design-workers",
        &design.map_or(String::new(), |d| d.workers().to_string()),
    );
    sink(
        "design-generations",
        &design.map_or(String::new(), |d| d.history().len().to_string()),
    );
    sink(
        "design-best",
        &design
            .and_then(|d| d.history().last())
            .map_or(String::new(), |g| format!("{:.2}", g.best)),
    );
    sink(
        "design-picked",
        &design
            .and_then(|d| d.picked())
            .map_or(String::new(), |(_, score, _)| format!("{score:.2}")),
    );
    sink(
        "design-verdict",
        match phase {
            Some(Phase::Verified(true)) => "beats",
            Some(Phase::Verified(false)) => "does not beat",
            _ => "",
        },
    );
    sink(
        "design-fresh",
        &design
            .and_then(|d| d.verified_rows().first())
            .and_then(|v| v.estimate)
            .map_or(String::new(), |e| {
                format!("{:.2} [{:.2}, {:.2}]", e.value, e.low, e.high)
            }),
    );
    sink(
        "design-error",
        match phase {
            Some(Phase::Stopped(why)) => why,
            _ => "",
        },
    );
    for (key, name) in [
        ("design-search-at", crate::views::design::SEARCH_BUTTON),
        ("design-verify-at", crate::views::design::VERIFY_BUTTON),
        ("design-goal-at", crate::views::design::GOAL_CHOICE),
    ] {
        let rect = crate::widgets::noted::take::<egui::Rect>(places.ctx, name);
        sink(key, &rect.map_or(String::new(), |r| places.at(r)));
    }
}
