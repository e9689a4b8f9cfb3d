//! The *Robots* window's settings: what it runs (a pair, an overtaking or a crowd) and with
//! what, as a link carries them (`robots=pair:90`, `robots=pair:90:9` with robot 1 of nine
//! segments, `robots=overtake:0.3`, `robots=crowd:20:4`, `robots=crowd:20:4:9` with half the
//! crowd of nine segments).

/// What the window runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Mode {
    Pair,
    Overtake,
    Crowd,
}

/// The crossing angles the window offers, degrees.
pub(super) const BETA_DEG: (f64, f64) = (10.0, 180.0);
/// Robot 1's gait frequencies it offers when overtaking, Hz (robot 0 runs the lab's).
pub(super) const OTHER_HZ: (f64, f64) = (0.05, 1.0);
/// The crowds it offers, robots.
pub(super) const ROBOTS: (usize, usize) = (2, 40);
/// The periodic floors it offers, m a side.
pub(super) const SIDE_M: (f64, f64) = (3.5, 8.0);
/// The segments the window's sliders offer robot 1 of a pair and half a crowd, head and tail
/// included (robot 0 and the crowd's other half have the lab's body); they reach the lab's
/// own count and a link's too.
pub(super) const SEGMENTS: (usize, usize) = (5, 25);
/// The segments a link may give robot 1 or half a crowd: as many as a body may have.
pub(super) const LINK_SEGMENTS: (usize, usize) = (3, 65);

/// What the window runs and with what: the settings a link carries.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    pub(super) mode: Mode,
    /// The pair's crossing angle, degrees.
    pub(super) beta: f64,
    /// A pair's robot 1's own number of segments, if it has a body of its own: the lab's
    /// body with that many.
    pub(super) segments: Option<usize>,
    /// When overtaking, robot 1's gait frequency, Hz.
    pub(super) other_hz: f64,
    /// The crowd's robots, and its floor's side (m).
    pub(super) robots: usize,
    pub(super) side: f64,
    /// The number of segments of the crowd's second half (the last placed), if it has a body
    /// of its own: the lab's body with that many.
    pub(super) crowd_segments: Option<usize>,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            mode: Mode::Pair,
            beta: 90.0,
            segments: None,
            other_hz: 0.3,
            robots: 20,
            side: 4.0,
            crowd_segments: None,
        }
    }
}

impl Settings {
    /// The link's value: `pair:<beta in degrees>` (and `:<robot 1's segments>` if it has a
    /// body of its own), `overtake:<robot 1's frequency in Hz>` or `crowd:<robots>:<side in
    /// m>` (and `:<segments of half the crowd>` if they have a body of their own).
    pub fn to_link(self) -> String {
        // The slider's tenths, without its binary fractions' last digits.
        let side = (self.side * 10.0).round() / 10.0;
        match (self.mode, self.segments, self.crowd_segments) {
            (Mode::Pair, Some(n), _) => format!("pair:{}:{n}", self.beta),
            (Mode::Pair, None, _) => format!("pair:{}", self.beta),
            (Mode::Overtake, ..) => format!("overtake:{}", self.other_hz),
            (Mode::Crowd, _, Some(n)) => format!("crowd:{}:{side}:{n}", self.robots),
            (Mode::Crowd, _, None) => format!("crowd:{}:{side}", self.robots),
        }
    }

    /// Reads a link's value (see [`Settings::to_link`]), or says what is wrong with it.
    pub fn from_link(value: &str) -> Result<Self, String> {
        let parts: Vec<&str> = value.split(':').collect();
        let number = |text: &str, (low, high): (f64, f64), what: &str| {
            text.parse::<f64>()
                .ok()
                .filter(|v| (low..=high).contains(v))
                .ok_or_else(|| {
                    format!(
                        "the robots' {what} must be from {low} to {high}; the link has {text:?}"
                    )
                })
        };
        let defaults = Self::default();
        match parts.as_slice() {
            ["pair", beta] => Ok(Self {
                mode: Mode::Pair,
                beta: number(beta, BETA_DEG, "crossing angle (degrees)")?,
                ..defaults
            }),
            ["pair", beta, segments] => Ok(Self {
                mode: Mode::Pair,
                beta: number(beta, BETA_DEG, "crossing angle (degrees)")?,
                segments: Some(whole(segments, LINK_SEGMENTS, "segments of robot 1")?),
                ..defaults
            }),
            ["overtake", hz] => Ok(Self {
                mode: Mode::Overtake,
                other_hz: hundredths(number(hz, OTHER_HZ, "overtaking robot's frequency (Hz)")?),
                ..defaults
            }),
            ["crowd", robots, side] => Ok(Self {
                mode: Mode::Crowd,
                robots: whole(robots, ROBOTS, "robots in a crowd")?,
                side: number(side, SIDE_M, "floor's side (m)")?,
                ..defaults
            }),
            ["crowd", robots, side, segments] => Ok(Self {
                mode: Mode::Crowd,
                robots: whole(robots, ROBOTS, "robots in a crowd")?,
                side: number(side, SIDE_M, "floor's side (m)")?,
                crowd_segments: Some(whole(
                    segments,
                    LINK_SEGMENTS,
                    "segments of half the crowd",
                )?),
                ..defaults
            }),
            _ => Err(format!(
                "the robots {value:?} are not \"pair:<beta in degrees>\", \
                 \"pair:<beta in degrees>:<robot 1's segments>\", \
                 \"overtake:<robot 1's frequency in Hz>\", \
                 \"crowd:<robots>:<floor's side in m>\" or \
                 \"crowd:<robots>:<floor's side in m>:<half the crowd's segments>\""
            )),
        }
    }
}

/// A link's whole number `text` within `low..=high`, or what is wrong with it.
fn whole(text: &str, (low, high): (usize, usize), what: &str) -> Result<usize, String> {
    text.parse::<usize>()
        .ok()
        .filter(|n| (low..=high).contains(n))
        .ok_or_else(|| {
            format!("the {what} must be a whole number from {low} to {high}; the link has {text:?}")
        })
}

impl Settings {
    /// The pair the settings run: its crossing angle (rad; 0 when overtaking), robot 1's
    /// own gait frequency (Hz) if it has one, and its own segments if it has them.
    pub(super) fn pair(&self) -> (f64, Option<f64>, Option<usize>) {
        match self.mode {
            Mode::Overtake => (0.0, Some(self.other_hz), None),
            _ => (self.beta.to_radians(), None, self.segments),
        }
    }
}

/// `hz` to the nearest hundredth: the number a link's two decimals read back as.
pub(super) fn hundredths(hz: f64) -> f64 {
    (hz * 100.0).round() / 100.0
}

#[cfg(test)]
mod tests {
    use super::{Mode, Settings};

    #[test]
    fn settings_round_trip_through_a_link_and_bad_ones_are_named() {
        for link in [
            "pair:90",
            "pair:12.5",
            "pair:90:9",
            "overtake:0.3",
            "crowd:20:4",
            "crowd:2:7.5",
            "crowd:20:4:9",
        ] {
            let settings = Settings::from_link(link).expect("a valid link");
            assert_eq!(settings.to_link(), link);
        }
        let crowd = Settings::from_link("crowd:33:5").expect("a crowd");
        assert_eq!(
            (crowd.mode, crowd.robots, crowd.side),
            (Mode::Crowd, 33, 5.0)
        );
        for (bad, says) in [
            ("pair:5", "crossing angle"),
            ("pair:NaN", "crossing angle"),
            ("pair:90:2", "segments of robot 1"),
            ("pair:90:x", "segments of robot 1"),
            ("crowd:41:4", "whole number from 2 to 40"),
            ("crowd:20:100", "floor's side"),
            ("crowd:20", "are not"),
            ("crowd:20:4:1", "segments of half the crowd"),
            ("crowd:20:4:9:1", "are not"),
            ("overtake:0", "overtaking robot's frequency"),
            ("overtake:fast", "overtaking robot's frequency"),
            ("trio:3", "are not"),
        ] {
            let why = Settings::from_link(bad).expect_err(bad);
            assert!(why.contains(says), "{bad}: {why}");
        }
    }
}
