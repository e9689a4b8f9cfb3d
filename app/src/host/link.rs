//! Set-ups in links: the page's query `?config=<JSON, percent-encoded>&run&view=states`
//! carries a whole [`sim::Config`], so a link reproduces a set-up; `run` starts its ensemble
//! and `view=states` opens the collision-state view (`view=remap` the remapping view); `learn=N` opens the Learn panel at step
//! `N` and sets that step up; `workers=N` sizes the pool of background workers (0: none, trials
//! run on the page's own thread); `replay=I` replays trial `I` of the ensemble over the arena,
//! with the particle model's path, once it has run; `view=sweep` opens the sweep view, and with
//! `run` runs the sweep (the config's trials per gap) at `gaps=4,9,20` (cm, the view's gaps);
//! `view=robots` opens the *Robots* window, `robots=pair:90` (a pair crossing at 90°) or
//! `robots=crowd:20:4` (20 robots on a periodic floor 4 m a side) sets it up, and with `run` a
//! pair's ensemble runs (the config's trials and seed) instead of the set-up's; `view=design`
//! opens the *Design* window, `design=steer,target:15,posts:3,generations:6` sets its search up
//! (`crate::views::design_settings`), and with `run` the search runs instead. Parsing never
//! panics: a bad link gives a message, and the lab starts with its remembered set-up instead.
//!
//! The [`Follower`] keeps a host's copy of the link (the page's address bar) up to date as the
//! set-up and the open views change.

use crate::host::startup::{LinkSink, Startup};
use crate::views::{View, Views};

/// The most background workers a link may ask for.
pub const MAX_WORKERS: usize = 16;

/// The query string (without `?`) that reproduces `config`; with `run`, it starts at once.
pub fn to_query(config: &sim::Config, run: bool) -> String {
    let json = serde_json::to_string(config).unwrap_or_default();
    let mut query = format!("config={}", encode(&json));
    if run {
        query.push_str("&run");
    }
    query
}

/// The query that reproduces `config` and the open `views` (it does not run on open), with
/// `kept` (link keys kept as they came, each with its leading `&`) at the end.
pub fn to_address(config: &sim::Config, views: Views, kept: &str) -> String {
    let mut query = to_query(config, false);
    for view in views.iter() {
        query.push_str("&view=");
        query.push_str(view.key());
    }
    query.push_str(kept);
    query
}

/// Reads the sweep's gaps from a link, `gaps=5.7,9` in cm: two or more of the sweep view's
/// gaps, returned in m.
fn parse_gaps(value: &str) -> Result<Vec<f64>, String> {
    let known = crate::views::sweep::GAPS_CM;
    let decoded = decode(value).unwrap_or_default();
    let mut gaps = Vec::new();
    for part in decoded.split(',') {
        match part.trim().parse::<f64>() {
            Ok(g) if known.iter().any(|k| (k - g).abs() < 1e-9) => gaps.push(g / 100.0),
            _ => {
                return Err(format!(
                    "the link's gap {part:?} is not one of the sweep's gaps {known:?} (cm)"
                ));
            }
        }
    }
    if gaps.len() < 2 {
        return Err("the link's sweep needs two gaps or more".into());
    }
    Ok(gaps)
}

/// The keys a link may have.
const KNOWN_KEYS: &str = "config, run, forces, projector, speak, learn, workers, replay, view, \
                          track, gaps, robots, design";

/// Reads a page query (with or without the leading `?`). Every part not understood is named in
/// `warning`; the rest still counts.
pub fn from_query(query: &str) -> Startup {
    let mut startup = Startup::default();
    for pair in query
        .trim_start_matches('?')
        .split('&')
        .filter(|p| !p.is_empty())
    {
        let (key, value) = pair.split_once('=').unwrap_or((pair, ""));
        if let Err(why) = read_pair(&mut startup, key, value) {
            startup.warn(why);
        }
    }
    startup
}

/// A whole number `value` from `low` to `high`, or what is wrong with it, for `what`.
fn whole_number(what: &str, value: &str, (low, high): (u64, u64)) -> Result<u64, String> {
    value
        .parse::<u64>()
        .ok()
        .filter(|n| (low..=high).contains(n))
        .ok_or_else(|| {
            format!("{what} must be a whole number from {low} to {high}; the link has {value:?}")
        })
}

/// Reads one `key=value` of a link into `startup`.
fn read_pair(startup: &mut Startup, key: &str, value: &str) -> Result<(), String> {
    match key {
        "config" => {
            startup.config = Some(
                decode(value)
                    .ok_or_else(|| "the config in the link is not valid percent-encoding".into())
                    .and_then(|json| sim::Config::from_json(&json).map_err(|e| e.to_string())),
            );
        }
        "run" => startup.run = true,
        "forces" => startup.forces = true,
        "projector" => startup.projector = true,
        "speak" => startup.read_aloud = true,
        "learn" => {
            let steps = crate::learn::STEP_COUNT as u64;
            let step = whole_number("the Learn step", value, (1, steps))?;
            startup.learn = Some(step as usize);
        }
        "workers" => {
            let n = whole_number("workers", value, (0, MAX_WORKERS as u64))?;
            startup.workers = Some(n as usize);
        }
        "replay" => {
            let index = whole_number(
                "the replayed trial",
                value,
                (0, sim::io::config::MAX_TRIALS - 1),
            )?;
            startup.replay = Some(index);
        }
        "view" => match View::from_key(value) {
            Some(view) => startup.views.insert(view),
            None => {
                return Err(format!(
                    "the view {value:?} is unknown (known: {})",
                    View::known_keys()
                ));
            }
        },
        "track" if value == "peg" => {
            startup.track = true;
            startup.views.insert(View::Track);
        }
        "track" => {
            return Err(format!(
                "the tracked run {value:?} is unknown (known: \"peg\")"
            ));
        }
        "gaps" => startup.sweep_gaps = Some(parse_gaps(value)?),
        "robots" => {
            let value = decode(value).unwrap_or_default();
            startup.robots = Some(crate::views::robots::Settings::from_link(&value)?);
        }
        "design" => {
            let value = decode(value).unwrap_or_default();
            startup.design = Some(crate::views::design::Settings::from_link(&value)?);
        }
        _ => return Err(format!("the key {key:?} is unknown (known: {KNOWN_KEYS})")),
    }
    Ok(())
}

/// How long a changed link must hold before the host is told it.
const LINK_SETTLE: web_time::Duration = web_time::Duration::from_millis(400);

/// Tells a host the lab's link as the set-up and the open views change. A link is passed on
/// once it has held for `LINK_SETTLE` (0.4 s), so that dragging a slider does not rewrite the
/// address every frame (browsers throttle that).
pub struct Follower {
    /// The host's hook, if it has one.
    sink: Option<LinkSink>,
    /// Link keys the lab keeps as they came (the number of workers), each with its `&`.
    kept: String,
    /// The set-up, open views and windows' keys the link was last made for, and that link.
    made: Option<(sim::Config, Views, String, String)>,
    /// The query last given to the sink.
    told: Option<String>,
    /// A changed query waiting to settle, and since when.
    pending: Option<(String, web_time::Instant)>,
}

impl Follower {
    /// Follows the lab for `sink`; the link keeps `workers=N` if the host's link had it.
    pub fn new(sink: Option<LinkSink>, workers: Option<usize>) -> Self {
        Self {
            sink,
            kept: workers.map_or(String::new(), |n| format!("&workers={n}")),
            made: None,
            told: None,
            pending: None,
        }
    }

    /// The query that reproduces `config` and the open `views`, with the open windows' own
    /// keys `windows` (each with its leading `&`, such as the *Robots* window's `&robots=`)
    /// and the kept keys.
    pub fn address(&self, config: &sim::Config, views: Views, windows: &str) -> String {
        to_address(config, views, &format!("{windows}{}", self.kept))
    }

    /// Called once a frame with the lab as it is (its set-up, open views and the open
    /// windows' own keys): tells the host its link once a change has settled, and asks `ctx`
    /// for the frame that will tell it.
    pub fn follow(
        &mut self,
        ctx: &egui::Context,
        config: &sim::Config,
        (views, windows): (Views, &str),
    ) {
        if self.sink.is_none() {
            return;
        }
        // The link is made again only when the set-up or the views change, not every frame.
        let same = |(made, open, keys, _): &(sim::Config, Views, String, String)| {
            made == config && *open == views && keys == windows
        };
        if !self.made.as_ref().is_some_and(same) {
            let query = self.address(config, views, windows);
            self.made = Some((config.clone(), views, windows.to_owned(), query));
        }
        let Some((_, _, _, query)) = &self.made else {
            return;
        };
        if self.told.as_deref() == Some(query.as_str()) {
            self.pending = None;
            return;
        }
        let query = query.clone();
        match &self.pending {
            Some((pending, since)) if *pending == query && since.elapsed() >= LINK_SETTLE => {
                if let Some(sink) = &mut self.sink {
                    sink(&query);
                }
                self.told = Some(query);
                self.pending = None;
            }
            Some((pending, _)) if *pending == query => ctx.request_repaint_after(LINK_SETTLE),
            _ => {
                self.pending = Some((query, web_time::Instant::now()));
                ctx.request_repaint_after(LINK_SETTLE);
            }
        }
    }
}

/// Percent-encodes everything but unreserved characters.
fn encode(text: &str) -> String {
    let mut out = String::with_capacity(text.len() * 3);
    for byte in text.bytes() {
        if byte.is_ascii_alphanumeric() || b"-_.~".contains(&byte) {
            out.push(byte as char);
        } else {
            out.push_str(&format!("%{byte:02X}"));
        }
    }
    out
}

/// Decodes percent-encoding (and `+` as a space); `None` if malformed or not UTF-8.
fn decode(text: &str) -> Option<String> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'%' => {
                let hex = bytes.get(i + 1..i + 3)?;
                let hex = std::str::from_utf8(hex).ok()?;
                out.push(u8::from_str_radix(hex, 16).ok()?);
                i += 3;
            }
            b'+' => {
                out.push(b' ');
                i += 1;
            }
            b => {
                out.push(b);
                i += 1;
            }
        }
    }
    String::from_utf8(out).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_link_round_trips_the_whole_set_up() {
        let mut config = sim::Config {
            trials: 20,
            seed: 7,
            ..Default::default()
        };
        config.physics.gait.amplitude = 0.5;
        config.physics.posts = sim::PostLayout::row_of_five(0.069);
        let startup = from_query(&format!("?{}", to_query(&config, true)));
        assert!(startup.run);
        assert_eq!(startup.config, Some(Ok(config)));
    }

    #[test]
    fn a_set_up_too_slow_for_the_page_is_refused_with_a_message() {
        let mut config = sim::Config::default();
        config.physics.integrator.dt = 1e-5;
        let startup = from_query(&to_query(&config, true));
        assert!(
            matches!(startup.config, Some(Ok(_))),
            "the link itself is valid"
        );
        let Err(why) = crate::setup::limits::affordable(&config) else {
            panic!("a 1e-5 s step was allowed in the page");
        };
        assert!(why.contains("steps to calibrate"), "{why}");
    }

    #[test]
    fn a_bad_link_is_a_message_not_a_panic() {
        for query in [
            "config=%7B%22trials%22%3A0%7D",
            "config=%ZZ",
            "config={",
            "config=%E2%28",
        ] {
            let startup = from_query(query);
            let Some(Err(message)) = startup.config else {
                panic!("{query} was accepted");
            };
            assert!(!message.is_empty());
        }
        // An empty query says nothing; an unknown key is named.
        assert!(from_query("?&&").warning.is_none());
        let startup = from_query("?lang=en&&");
        assert!(startup.config.is_none() && !startup.run);
        assert!(
            startup
                .warning
                .is_some_and(|w| w.contains("\"lang\" is unknown"))
        );
        // Every refused part is named, in the user's terms.
        let all = from_query("workers=99999&learn=-3&view=nope&replay=abc")
            .warning
            .unwrap_or_default();
        for part in [
            "workers must be a whole number from 0 to 16; the link has \"99999\"",
            "the Learn step must be a whole number from 1 to 11; the link has \"-3\"",
            "the view \"nope\" is unknown",
            "the replayed trial must be a whole number",
        ] {
            assert!(all.contains(part), "{part:?} is not in {all:?}");
        }
        // An unknown view is named in a warning; the rest of the link still counts.
        let startup = from_query("?run&view=plots");
        assert!(startup.run && startup.views.is_empty());
        assert!(startup.warning.is_some_and(|w| w.contains("plots")
            && w.contains(
                r#"(known: "states", "remap", "results", "sweep", "track", "robots", "design")"#
            )));
        // The bundled peg trial opens its view; another name is a warning.
        let peg = from_query("track=peg");
        assert!(peg.track && peg.views.contains(View::Track) && peg.warning.is_none());
        let other = from_query("track=mine");
        assert!(!other.track && other.warning.is_some_and(|w| w.contains("mine")));
        assert!(from_query("view=states").views.contains(View::States));
        let both = from_query("view=states&view=remap");
        assert!(both.views.contains(View::States) && both.views.contains(View::Remap));
        assert!(from_query("view=results").views.contains(View::Results));
        assert_eq!(from_query("learn=4").learn, Some(4));
        assert_eq!(from_query("workers=0").workers, Some(0));
        assert!(from_query("workers=99").warning.is_some());
        assert_eq!(from_query("replay=7").replay, Some(7));
        assert!(from_query("learn=four").warning.is_some());
    }

    #[test]
    fn an_address_names_the_open_views_in_order_and_reads_back() {
        let config = sim::Config::default();
        let views: Views = [View::Sweep, View::States].into_iter().collect();
        let address = to_address(&config, views, "&workers=2");
        let query = to_query(&config, false);
        assert_eq!(address, format!("{query}&view=states&view=sweep&workers=2"));
        let startup = from_query(&address);
        assert_eq!(startup.views, views);
        assert_eq!(startup.workers, Some(2));
        assert!(!startup.run && startup.warning.is_none());
    }

    #[test]
    fn a_design_link_sets_up_the_window_and_a_bad_one_says_why() {
        let startup = from_query("?view=design&run&design=gate%2Ctarget:20%2Cposts:2");
        assert!(startup.views.contains(View::Design) && startup.run);
        assert!(startup.warning.is_none(), "{:?}", startup.warning);
        let settings = startup.design.expect("settings were read");
        assert_eq!(settings.goal, crate::views::design::Goal::Gate);
        assert_eq!((settings.target, settings.posts), (20.0, 2));
        let bad = from_query("design=steer,posts:99");
        assert!(bad.design.is_none());
        assert!(
            bad.warning
                .is_some_and(|w| w.contains("posts must be a whole number"))
        );
    }

    #[test]
    fn a_sweep_link_names_known_gaps() {
        let startup = from_query("?view=sweep&run&gaps=5.7,9%2C20");
        assert!(startup.views.contains(View::Sweep) && startup.run && startup.warning.is_none());
        let gaps = startup.sweep_gaps.expect("gaps were read");
        assert_eq!(gaps.len(), 3);
        assert!((gaps[0] - 0.057).abs() < 1e-12 && (gaps[2] - 0.20).abs() < 1e-12);
        for bad in ["gaps=5.7", "gaps=5.7,8", "gaps=", "gaps=x,y"] {
            let startup = from_query(bad);
            assert!(startup.sweep_gaps.is_none(), "{bad} was accepted");
            assert!(startup.warning.is_some_and(|w| w.contains("gap")), "{bad}");
        }
    }
}
