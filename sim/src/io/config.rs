//! The one configuration the command line, the app, URLs and imported JSON share: the physics
//! (robot, gait, medium, posts, integrator), the placement and the run size.
//!
//! [`Config::validate`] is the one place values are checked; [`Config::from_json`] parses and
//! validates, and turns any problem into one clear message, never a panic.

use crate::experiment::trial::Placement;
use crate::physics::{PhysicsConfig, SimError};
use serde::{Deserialize, Serialize};

/// The largest ensemble a configuration may ask for.
pub const MAX_TRIALS: u64 = 10_000_000;

/// Everything that fixes an ensemble.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Config {
    /// Schema version of this format.
    pub version: u32,
    /// The physics.
    pub physics: PhysicsConfig,
    /// How heads are placed.
    pub placement: Placement,
    /// Number of trials.
    pub trials: u64,
    /// Seed of the random placement and the bootstrap.
    pub seed: u64,
    /// Longest a trial may run, s.
    pub time_cap: f64,
}

/// The current [`Config::version`].
pub const CONFIG_VERSION: u32 = 1;

impl Default for Config {
    fn default() -> Self {
        Self {
            version: CONFIG_VERSION,
            physics: PhysicsConfig::default(),
            placement: Placement::Random,
            trials: 200,
            seed: 1,
            time_cap: 120.0,
        }
    }
}

/// Why a configuration was refused.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum ConfigError {
    /// Not valid JSON for this format.
    #[error("not a valid configuration: {0}")]
    Parse(String),
    /// A value is out of range.
    #[error("{0}")]
    Invalid(String),
}

impl Config {
    /// Checks every value, and says which is wrong and what it may be.
    pub fn validate(&self) -> Result<(), ConfigError> {
        if self.version != CONFIG_VERSION {
            return Err(ConfigError::Invalid(format!(
                "version must be {CONFIG_VERSION}, got {}",
                self.version
            )));
        }
        self.physics.validate().map_err(|e| match e {
            SimError::Invalid(m) => ConfigError::Invalid(m),
            other => ConfigError::Invalid(other.to_string()),
        })?;
        if !(1..=MAX_TRIALS).contains(&self.trials) {
            return Err(ConfigError::Invalid(format!(
                "trials must be 1 to {MAX_TRIALS}, got {}",
                self.trials
            )));
        }
        if !(self.time_cap.is_finite() && (1.0..=3600.0).contains(&self.time_cap)) {
            return Err(ConfigError::Invalid(format!(
                "time_cap must be 1 to 3600 s, got {}",
                crate::physics::config::rounded(self.time_cap)
            )));
        }
        Ok(())
    }

    /// Parses JSON text and validates it.
    pub fn from_json(text: &str) -> Result<Self, ConfigError> {
        let mut json = serde_json::Deserializer::from_str(text);
        let config: Self = serde_path_to_error::deserialize(&mut json)
            .map_err(|e| ConfigError::Parse(in_words(&e.path().to_string(), e.inner())))?;
        // Nothing but white space may follow the configuration.
        json.end().map_err(|e| ConfigError::Parse(e.to_string()))?;
        config.validate()?;
        Ok(config)
    }

    /// The configuration as JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }
}

/// A parse error at `path` in the user's terms: which value, what it must be, and what it is
/// (`trials must be a whole number, 0 or more; got -5`). Errors of the JSON's syntax keep
/// their line and column.
fn in_words(path: &str, error: &serde_json::Error) -> String {
    let text = error.to_string();
    if !error.is_data() {
        return text;
    }
    let what = text.split(" at line ").next().unwrap_or(&text);
    let Some((got, expected)) = what.split_once(", expected ") else {
        return text;
    };
    let got = got
        .trim_start_matches("invalid value: ")
        .trim_start_matches("invalid type: ")
        .replace(['`'], "");
    let expected = match expected {
        "u8" | "u16" | "u32" | "u64" | "usize" => "a whole number, 0 or more",
        "i8" | "i16" | "i32" | "i64" | "isize" => "a whole number",
        "f32" | "f64" => "a number",
        other => other,
    };
    let name = if path == "." {
        "the configuration"
    } else {
        path
    };
    format!("{name} must be {expected}; got {got}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stats::Stream;

    #[test]
    fn the_default_round_trips_and_is_valid() {
        let config = Config::default();
        assert_eq!(Config::from_json(&config.to_json()), Ok(config));
    }

    #[test]
    fn out_of_range_values_name_the_field() {
        for (field, value, name) in [
            ("trials", "0", "trials"),
            ("time_cap", "-1", "time_cap"),
            ("version", "9", "version"),
        ] {
            let text = format!("{{\"{field}\": {value}}}");
            let Err(err) = Config::from_json(&text) else {
                panic!("{text} was accepted");
            };
            assert!(err.to_string().contains(name), "{text}: {err}");
        }
        let Err(err) = Config::from_json(r#"{"physics": {"gait": {"amplitude": 3}}}"#) else {
            panic!("accepted");
        };
        assert!(err.to_string().contains("gait.amplitude"), "{err}");
        assert!(
            Config::from_json(r#"{"trails": 5}"#).is_err(),
            "unknown fields are refused"
        );
        // (A closing brace too many, written as a char: scripts/check-layers matches braces.)
        let extra_brace = format!("{}{}", r#"{"trials": 5}"#, '\u{7d}');
        for text in [extra_brace.as_str(), r#"{"trials": 5} junk"#, "{} {}"] {
            assert!(Config::from_json(text).is_err(), "{text}: text after it");
        }
        assert!(
            Config::from_json("{\"trials\": 5}\n  ").is_ok(),
            "white space after it"
        );
    }

    #[test]
    fn huge_values_are_shown_rounded() {
        let text = r#"{"physics": {"posts": {"kind": "single", "radius": 1e308}}}"#;
        let Err(err) = Config::from_json(text) else {
            panic!("accepted");
        };
        assert!(err.to_string().ends_with("got 1.000e308"), "{err}");
        assert_eq!(crate::physics::config::rounded(0.0225), "0.0225");
        assert_eq!(crate::physics::config::rounded(-1.0), "-1");
        assert_eq!(crate::physics::config::rounded(f64::NAN), "NaN");
        // A value just past a limit is never rounded onto it.
        let text = r#"{"physics": {"posts": {"kind": "single", "radius": 1.0000001}}}"#;
        let Err(err) = Config::from_json(text) else {
            panic!("accepted");
        };
        assert!(err.to_string().ends_with("got 1.0000001"), "{err}");
    }

    /// A value of the wrong kind is named, with what it must be, in words.
    #[test]
    fn a_value_of_the_wrong_kind_is_said_in_words() {
        for (text, said) in [
            (
                r#"{"trials": -5}"#,
                "trials must be a whole number, 0 or more; got integer -5",
            ),
            (
                r#"{"trials": 2.5}"#,
                "trials must be a whole number, 0 or more; got floating point 2.5",
            ),
            (
                r#"{"physics": {"gait": {"amplitude": "big"}}}"#,
                "physics.gait.amplitude must be a number; got string \"big\"",
            ),
        ] {
            let Err(err) = Config::from_json(text) else {
                panic!("{text} was accepted");
            };
            assert!(err.to_string().contains(said), "{text}: {err}");
        }
    }

    /// Property test, 10,000 generated set-up files: arbitrary values in every numeric field,
    /// values of the wrong type and unknown fields anywhere, other engines and layouts, and
    /// arbitrary mutations of valid JSON give a configuration or a message, never a panic; and
    /// whatever validates can be simulated.
    #[test]
    fn arbitrary_input_never_panics() {
        let mut stream = Stream::new(0xf00d);
        let specials = [
            f64::NAN,
            f64::INFINITY,
            -f64::INFINITY,
            0.0,
            -0.0,
            -1.0,
            1e-300,
            1e300,
            f64::MIN_POSITIVE,
        ];
        let base = serde_json::to_value(Config::default()).unwrap_or_default();
        let mut numeric_paths = Vec::new();
        collect_numbers(&base, String::new(), &mut numeric_paths);
        assert!(numeric_paths.len() > 20, "{numeric_paths:?}");
        let (mut accepted, mut refused) = (0, 0);
        let mut paths = Vec::new();
        collect_paths(&base, String::new(), &mut paths);
        let odd_values = [
            serde_json::json!("text"),
            serde_json::json!(null),
            serde_json::json!(true),
            serde_json::json!([1, 2, 3]),
            serde_json::json!({"nested": {"deeper": 1}}),
            serde_json::json!(-1),
            serde_json::json!(u64::MAX),
            serde_json::json!("rapier"),
            serde_json::json!("ideal_servos"),
            serde_json::json!({"Row": {"count": 5, "gap": 0.069, "radius": 0.0225}}),
            serde_json::json!({"Custom": {"posts": [{"centre": [0.0, 0.0], "radius": 0.02}]}}),
            serde_json::json!({"Row": {"count": 100000, "gap": -1, "radius": 0}}),
        ];
        for round in 0..10_000 {
            let mut value = base.clone();
            // A quarter of the files also get a value of another type somewhere, or a field
            // nobody knows.
            if round % 4 == 0 {
                let path = &paths[stream.next_u64() as usize % paths.len()];
                let odd = odd_values[stream.next_u64() as usize % odd_values.len()].clone();
                if stream.uniform() < 0.8 {
                    if let Some(slot) = value.pointer_mut(path) {
                        *slot = odd;
                    }
                } else if let Some(serde_json::Value::Object(map)) = value.pointer_mut(path) {
                    map.insert("unknown_field".into(), odd);
                }
            }
            for _ in 0..1 + round % 3 {
                let path = &numeric_paths[stream.next_u64() as usize % numeric_paths.len()];
                let Some(current) = value.pointer(path).and_then(serde_json::Value::as_f64) else {
                    continue;
                };
                // Near the valid value (mostly still valid), a special, or anything at all.
                let x = match stream.next_u64() % 3 {
                    0 => current * (0.5 + 1.5 * stream.uniform()),
                    1 => specials[stream.next_u64() as usize % specials.len()],
                    _ => (stream.uniform() - 0.5) * 10f64.powi((stream.next_u64() % 12) as i32 - 6),
                };
                if let Some(slot) = value.pointer_mut(path) {
                    *slot = serde_json::Number::from_f64(x)
                        .map_or(serde_json::Value::Null, serde_json::Value::Number);
                }
            }
            let text = value.to_string();
            // Also cut the text short or flip a character, now and then.
            let text = match round % 7 {
                0 => text[..(stream.next_u64() as usize % text.len().max(1))].to_string(),
                1 => {
                    let mut bytes = text.into_bytes();
                    let i = stream.next_u64() as usize % bytes.len().max(1);
                    bytes[i] = b"{}[]:,\"0-e."[stream.next_u64() as usize % 11];
                    String::from_utf8_lossy(&bytes).into_owned()
                }
                _ => text,
            };
            let Ok(config) = Config::from_json(&text) else {
                refused += 1;
                continue;
            };
            accepted += 1;
            {
                let start = crate::physics::StartPose {
                    head: glam::DVec2::ZERO,
                    heading: 0.0,
                };
                let mut sim = crate::Simulation::new(config.physics, start)
                    .unwrap_or_else(|e| panic!("validated but refused: {e}: {text}"));
                for _ in 0..3 {
                    if sim.step().is_err() {
                        break;
                    }
                }
            }
        }
        // Both paths were exercised.
        assert_eq!(accepted + refused, 10_000);
        assert!(
            accepted > 500 && refused > 500,
            "{accepted} accepted, {refused} refused"
        );
    }

    /// Every JSON pointer in `value`, objects and arrays included.
    fn collect_paths(value: &serde_json::Value, path: String, out: &mut Vec<String>) {
        match value {
            serde_json::Value::Object(map) => {
                for (k, v) in map {
                    collect_paths(v, format!("{path}/{k}"), out);
                }
            }
            serde_json::Value::Array(items) => {
                for (i, v) in items.iter().enumerate() {
                    collect_paths(v, format!("{path}/{i}"), out);
                }
            }
            _ => {}
        }
        out.push(path);
    }

    fn collect_numbers(value: &serde_json::Value, path: String, out: &mut Vec<String>) {
        match value {
            serde_json::Value::Number(_) => out.push(path),
            serde_json::Value::Object(map) => {
                for (k, v) in map {
                    collect_numbers(v, format!("{path}/{k}"), out);
                }
            }
            serde_json::Value::Array(items) => {
                for (i, v) in items.iter().enumerate() {
                    collect_numbers(v, format!("{path}/{i}"), out);
                }
            }
            _ => {}
        }
    }
}
