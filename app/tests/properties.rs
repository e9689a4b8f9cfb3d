//! Property tests of what the lab reads from outside: whole links through
//! [`app::host::link::from_query`], and worker messages through [`FromWorker::from_json`] (the page
//! reading its workers) and [`ToWorker::from_json`] (a worker reading the page). Each runs
//! 10,000 generated cases from a seeded stream ([`sim::stats::Stream`]): random keys and
//! values, mutated real links and messages, garbage, and percent-encoding edge cases. Every
//! one must give a valid set-up or message, or an error that says why; none may panic.

use app::host::link::{MAX_WORKERS, from_query, to_query};
use app::pool::{Finished, FromWorker, Job, ToWorker, Trial, Work};
use serde_json::Value;
use sim::stats::Stream;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::OnceLock;

/// Cases per property.
const CASES: u64 = 10_000;

/// A number below `n` (n > 0).
fn below(s: &mut Stream, n: usize) -> usize {
    (s.next_u64() % n as u64) as usize
}

fn pick<'a, T>(s: &mut Stream, from: &'a [T]) -> &'a T {
    &from[below(s, from.len())]
}

/// Bits of text that break parsers: percent-escapes good, bad and cut short, bytes that are
/// not UTF-8 once decoded, separators, and characters of every width.
const TOKENS: &[&str] = &[
    "%",
    "%2",
    "%ZZ",
    "%41",
    "%7B",
    "%7D",
    "%22",
    "%3A",
    "%2C",
    "%C3",
    "%A9",
    "%C3%A9",
    "%E2%28",
    "%ED%A0%80",
    "%C0%AF",
    "%F0%9F%98",
    "%00",
    "%FF",
    "%25",
    "+",
    "&",
    "=",
    "?",
    "#",
    ",",
    "a",
    "0",
    "-1",
    "1e999",
    "é",
    "中",
    "😀",
    "\u{0}",
    "\u{7f}",
    " ",
    "{",
    "}",
    "\"",
    ":",
    "[",
    "]",
];

/// A config as JSON, perhaps damaged: a field set to an extreme or a wrong type, a field
/// dropped or added.
fn config_json(s: &mut Stream) -> String {
    let mut config = sim::Config {
        trials: 1 + s.next_u64() % 500,
        seed: s.next_u64(),
        ..sim::Config::default()
    };
    if s.next_u64().is_multiple_of(2) {
        config.physics.posts = sim::PostLayout::row_of_five(0.04 + s.uniform() * 0.1);
    }
    let mut value = serde_json::to_value(&config).unwrap_or(Value::Null);
    for _ in 0..below(s, 6).saturating_sub(2) {
        mutate_value(s, &mut value, 0);
    }
    value.to_string()
}

/// Replaces, drops or adds one thing somewhere in `value`.
fn mutate_value(s: &mut Stream, value: &mut Value, depth: usize) {
    let leaf = |s: &mut Stream| -> Value {
        match below(s, 9) {
            0 => Value::Null,
            1 => Value::Bool(s.next_u64().is_multiple_of(2)),
            2 => serde_json::json!(pick(s, &[0.0, -1.0, 1e308, -1e308, 1e-320, 0.5, 1e9])),
            3 => serde_json::json!(pick(s, &[0u64, 1, 7, 1 << 40, u64::MAX])),
            4 => serde_json::json!(pick(s, &[-1i64, i64::MIN, 3])),
            5 => Value::String(pick(s, &["", "single", "row", "custom", "é", "NaN"]).to_string()),
            6 => serde_json::json!([]),
            7 => serde_json::json!({ "kind": "row", "count": 1_000_000_000u64 }),
            _ => serde_json::json!({}),
        }
    };
    match value {
        Value::Object(map) if !map.is_empty() && depth < 6 => {
            let keys: Vec<String> = map.keys().cloned().collect();
            let key = pick(s, &keys).clone();
            match below(s, 6) {
                0 => {
                    map.remove(&key);
                }
                1 => {
                    map.insert(format!("x{}", below(s, 9)), leaf(s));
                }
                2 => {
                    map.insert(key, leaf(s));
                }
                _ => {
                    if let Some(inner) = map.get_mut(&key) {
                        mutate_value(s, inner, depth + 1);
                    }
                }
            }
        }
        Value::Array(items) if !items.is_empty() && depth < 6 => {
            let at = below(s, items.len());
            if s.next_u64().is_multiple_of(3) {
                items.remove(at);
            } else {
                mutate_value(s, &mut items[at], depth + 1);
            }
        }
        other => *other = leaf(s),
    }
}

/// `text`, percent-encoded as the lab encodes links.
fn encode(text: &str) -> String {
    text.bytes()
        .map(|b| {
            if b.is_ascii_alphanumeric() || b"-_.~".contains(&b) {
                (b as char).to_string()
            } else {
                format!("%{b:02X}")
            }
        })
        .collect()
}

/// `text` with a few random edits: a token put in, characters dropped, a piece repeated, the
/// end cut off.
fn mutate_text(s: &mut Stream, text: &str) -> String {
    let mut chars: Vec<char> = text.chars().collect();
    for _ in 0..1 + below(s, 4) {
        let at = if chars.is_empty() {
            0
        } else {
            below(s, chars.len() + 1)
        };
        match below(s, 5) {
            0 => {
                let token: Vec<char> = pick(s, TOKENS).chars().collect();
                chars.splice(at..at, token);
            }
            1 if at < chars.len() => {
                let end = (at + 1 + below(s, 8)).min(chars.len());
                chars.drain(at..end);
            }
            2 if at < chars.len() => {
                let end = (at + 1 + below(s, 12)).min(chars.len());
                let piece: Vec<char> = chars[at..end].to_vec();
                chars.splice(at..at, piece);
            }
            3 => chars.truncate(at),
            _ if at < chars.len() => chars[at] = *pick(s, &['%', '&', '=', '+', '0', 'F', 'é']),
            _ => {}
        }
    }
    chars.into_iter().collect()
}

/// Random text of tokens and characters.
fn garbage(s: &mut Stream) -> String {
    (0..below(s, 40))
        .map(|_| match below(s, 3) {
            0 => pick(s, TOKENS).to_string(),
            1 => char::from_u32(below(s, 0x11_0000) as u32)
                .unwrap_or('?')
                .to_string(),
            _ => char::from(b' ' + below(s, 95) as u8).to_string(),
        })
        .collect()
}

/// A link of random keys and values.
fn random_link(s: &mut Stream) -> String {
    const KEYS: &[&str] = &[
        "config", "run", "learn", "workers", "replay", "view", "gaps", "lang", "", "CONFIG",
        "config ", "é", "run=",
    ];
    let values = |s: &mut Stream| -> String {
        match below(s, 6) {
            0 => pick(
                s,
                &[
                    "0",
                    "1",
                    "-1",
                    "4",
                    "16",
                    "17",
                    "99",
                    "18446744073709551615",
                    "18446744073709551616",
                    "1e3",
                    "NaN",
                    "+5",
                    " 3",
                    "0x10",
                    "٣",
                    "",
                ],
            )
            .to_string(),
            1 => pick(
                s,
                &[
                    "states",
                    "remap",
                    "results",
                    "sweep",
                    "plots",
                    "STATES",
                    "states%20",
                ],
            )
            .to_string(),
            2 => {
                let gaps: Vec<String> = (0..below(s, 5))
                    .map(|_| {
                        pick(
                            s,
                            &[
                                "4", "5.7", "6.9", "9", "12", "16", "20", "8", "-4", "1e9", "x",
                            ],
                        )
                        .to_string()
                    })
                    .collect();
                gaps.join(*pick(s, &[",", "%2C", ",,", " , "]))
            }
            3 => encode(&config_json(s)),
            4 => {
                let encoded = encode(&config_json(s));
                mutate_text(s, &encoded)
            }
            _ => garbage(s),
        }
    };
    let pairs: Vec<String> = (0..below(s, 6))
        .map(|_| {
            let key = pick(s, KEYS);
            match below(s, 4) {
                0 => key.to_string(),
                _ => format!("{key}={}", values(s)),
            }
        })
        .collect();
    let query = pairs.join(*pick(s, &["&", "&&", "&amp;"]));
    if s.next_u64().is_multiple_of(2) {
        format!("?{query}")
    } else {
        query
    }
}

/// A real link the lab makes, with views, workers and the rest.
fn real_link(s: &mut Stream) -> String {
    let config = sim::Config {
        trials: 1 + s.next_u64() % 1000,
        seed: s.next_u64() % 100,
        ..sim::Config::default()
    };
    let mut query = to_query(&config, s.next_u64().is_multiple_of(2));
    for extra in [
        "&view=states",
        "&view=sweep",
        "&gaps=4,20",
        "&workers=2",
        "&replay=3",
        "&learn=2",
    ] {
        if s.next_u64().is_multiple_of(3) {
            query.push_str(extra);
        }
    }
    query
}

/// Percent-encoding's corners, inside a config value.
fn percent_edge(s: &mut Stream) -> String {
    let json = encode(&config_json(s));
    let at = below(s, json.len() + 1);
    let cut = json.get(..at).unwrap_or(&json);
    match below(s, 4) {
        0 => format!("config={cut}"),
        1 => format!(
            "config={cut}{}{}",
            pick(s, TOKENS),
            json.get(at..).unwrap_or("")
        ),
        2 => format!("config={}", {
            let quote = *pick(s, &["%2", "\"", "%C0%A2", "+"]);
            json.replace("%22", quote)
        }),
        _ => format!("config={}&config={}", json, pick(s, TOKENS)),
    }
}

#[test]
fn any_link_gives_a_valid_set_up_or_a_message_never_a_panic() {
    let mut s = Stream::new(2024);
    let (mut valid, mut refused) = (0, 0);
    for case in 0..CASES {
        let query = match case % 5 {
            0 => random_link(&mut s),
            1 => {
                let real = real_link(&mut s);
                mutate_text(&mut s, &real)
            }
            2 => garbage(&mut s),
            3 => percent_edge(&mut s),
            _ => real_link(&mut s),
        };
        let Ok(startup) = catch_unwind(|| from_query(&query)) else {
            panic!("case {case}: the link {query:?} panicked");
        };
        match &startup.config {
            Some(Ok(config)) => {
                valid += 1;
                assert!(config.validate().is_ok(), "case {case}: {query:?}");
                // A set-up read from a link makes the same link again.
                let again = from_query(&to_query(config, startup.run)).config;
                assert_eq!(again.as_ref(), Some(&Ok(config.clone())), "case {case}");
            }
            Some(Err(why)) => {
                refused += 1;
                assert!(!why.trim().is_empty(), "case {case}: {query:?}");
            }
            None => {}
        }
        assert!(
            startup
                .warning
                .as_ref()
                .is_none_or(|w| !w.trim().is_empty()),
            "case {case}"
        );
        assert!(
            startup.workers.is_none_or(|n| n <= MAX_WORKERS),
            "case {case}"
        );
        assert!(
            startup.sweep_gaps.as_ref().is_none_or(|g| g.len() >= 2),
            "case {case}"
        );
    }
    println!("{CASES} links: {valid} valid set-ups, {refused} refused with a message");
    assert!(valid > 500 && refused > 500, "both kinds were generated");
}

/// A calibrated plan for real tasks (calibrating takes a while, so once).
fn job() -> &'static Job {
    static JOB: OnceLock<Job> = OnceLock::new();
    JOB.get_or_init(|| {
        let config = sim::Config::default();
        let setup = sim::Setup::new(config.physics, config.time_cap).expect("it calibrates");
        Job::new(
            7,
            sim::Plan::new(setup, sim::Placement::Random, 3, config.trials),
        )
    })
}

/// A random JSON value of the messages' words.
fn random_value(s: &mut Stream, depth: usize) -> Value {
    const WORDS: &[&str] = &[
        "ready",
        "finished",
        "error",
        "run",
        "job",
        "summary",
        "pixels",
        "path",
        "millis",
        "index",
        "start",
        "plan",
        "setup",
        "theta",
        "failure",
        "interaction",
        "",
        "Ready",
    ];
    match below(s, if depth > 3 { 5 } else { 8 }) {
        0 => Value::Null,
        1 => Value::Bool(s.next_u64().is_multiple_of(2)),
        2 => serde_json::json!(pick(s, &[0.0, -1.0, 1e308, 2.5, -0.0])),
        3 => serde_json::json!(pick(s, &[0u64, 3, u64::MAX])),
        4 => Value::String(pick(s, WORDS).to_string()),
        5 => Value::Array(
            (0..below(s, 4))
                .map(|_| random_value(s, depth + 1))
                .collect(),
        ),
        _ => Value::Object(
            (0..below(s, 4))
                .map(|_| (pick(s, WORDS).to_string(), random_value(s, depth + 1)))
                .collect(),
        ),
    }
}

/// A real answer of a worker, with random contents.
fn real_answer(s: &mut Stream) -> FromWorker {
    match below(s, 3) {
        0 => FromWorker::Ready,
        1 => FromWorker::Error(garbage(s)),
        _ => {
            let index = s.next_u64() % 200;
            let mut summary = sim::Summary::of(&sim::TrialRecord {
                index,
                start: sim::glam::DVec2::new(s.uniform() - 0.5, s.uniform()),
                outcome: Err(sim::experiment::trial::Failure::Escaped),
                path: Vec::new(),
                duration: s.uniform() * 60.0,
            });
            summary.theta = s.normal();
            summary.phi = (s.next_u64().is_multiple_of(2)).then(|| s.uniform());
            FromWorker::Finished(Box::new(Finished {
                job: s.next_u64() % 9,
                index,
                trial: Trial::Ensemble {
                    summary,
                    pixels: (0..below(s, 50)).map(|_| s.next_u64() as u32).collect(),
                },
                millis: s.uniform() * 1e4,
            }))
        }
    }
}

/// A message from one of three sources: random JSON, a mutated real one, or garbage.
fn message_text(s: &mut Stream, case: u64, real: &str) -> String {
    match case % 4 {
        0 => random_value(s, 0).to_string(),
        1 => mutate_text(s, real),
        2 => {
            let mut value: Value = serde_json::from_str(real).unwrap_or(Value::Null);
            for _ in 0..1 + below(s, 3) {
                mutate_value(s, &mut value, 0);
            }
            value.to_string()
        }
        _ => garbage(s),
    }
}

#[test]
fn any_worker_answer_is_read_or_refused_never_a_panic() {
    let mut s = Stream::new(77);
    let mut read = 0;
    for case in 0..CASES {
        let real = real_answer(&mut s).to_json();
        let text = message_text(&mut s, case, &real);
        let Ok(answer) = catch_unwind(|| FromWorker::from_json(&text)) else {
            panic!("case {case}: {text:?} panicked");
        };
        match answer {
            Ok(message) => {
                read += 1;
                assert_eq!(
                    FromWorker::from_json(&message.to_json()),
                    Ok(message),
                    "case {case}: {text:?}"
                );
            }
            Err(why) => assert!(
                why.starts_with("a worker sent something unreadable:"),
                "case {case}: {why}"
            ),
        }
    }
    println!("{CASES} worker answers: {read} read, the rest refused with a message");
    assert!(read > 100, "some were read");
}

#[test]
fn any_task_is_read_or_refused_by_the_worker_never_a_panic() {
    let job = job();
    let Work::Ensemble(plan) = &job.work else {
        panic!("the test's job is an ensemble's");
    };
    let mut s = Stream::new(5);
    let mut read = 0;
    for case in 0..CASES {
        let index = s.next_u64() % (plan.trials + 2);
        let message = if case % 2 == 0 {
            ToWorker::Job {
                job: job.id,
                work: Box::new(job.work.clone()),
            }
        } else {
            ToWorker::Run {
                job: job.id,
                indices: vec![index, index + 1],
            }
        };
        let real = serde_json::to_string(&message).expect("written");
        let text = match case % 5 {
            4 => real,
            _ => message_text(&mut s, case, &real),
        };
        let Ok(told) = catch_unwind(AssertUnwindSafe(|| ToWorker::from_json(&text))) else {
            panic!("case {case}: {text:?} panicked");
        };
        match told {
            Ok(message) => {
                read += 1;
                match &message {
                    ToWorker::Job { work, .. } => {
                        assert!(work.check().is_ok(), "case {case}");
                    }
                    ToWorker::Run { indices, .. } => {
                        assert!(!indices.is_empty() && indices.len() <= app::pool::MAX_BATCH);
                    }
                }
                let again = message.to_json().expect("written");
                assert_eq!(ToWorker::from_json(&again), Ok(message));
            }
            Err(why) => assert!(
                why.starts_with("a task the worker cannot read:")
                    || why.starts_with("a task the worker cannot run:"),
                "case {case}: {why}"
            ),
        }
    }
    println!("{CASES} tasks: {read} read, the rest refused with a message");
    assert!(read > 1_000, "the real tasks were read");
}
