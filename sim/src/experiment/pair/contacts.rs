//! What a pair trial's steps say of the contacts between its two robots: what touched
//! first, how long they touched, and each head's longest unbroken contact.

use crate::physics::Crowd;
use serde::{Deserialize, Serialize};

/// What touched first between the two robots: the segments of the closest contact of the
/// first step they touched in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FirstTouch {
    /// They never touched.
    None,
    /// Head segment on head segment.
    HeadOnHead,
    /// Robot 0's head segment on robot 1's body.
    HeadZeroOnBody,
    /// Robot 1's head segment on robot 0's body.
    HeadOneOnBody,
    /// Body on body, neither head.
    BodyOnBody,
}

impl FirstTouch {
    /// Its name, as the trials' CSV and JSON write it.
    pub fn name(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::HeadOnHead => "head_on_head",
            Self::HeadZeroOnBody => "head_zero_on_body",
            Self::HeadOneOnBody => "head_one_on_body",
            Self::BodyOnBody => "body_on_body",
        }
    }
}

/// What a trial's steps said of the contacts between the two robots.
#[derive(Default)]
pub(super) struct Contacts {
    pub(super) first: Option<FirstTouch>,
    pub(super) contact: f64,
    /// Per robot: its head's unbroken contact so far, and the longest.
    head_run: [f64; 2],
    pub(super) tau_max: [f64; 2],
    pub(super) late: bool,
}

impl Contacts {
    /// Takes in the step just taken (of `dt`), `late` if it is in the last gait period.
    pub(super) fn see(&mut self, crowd: &Crowd, dt: f64, late: bool) {
        let meetings = crowd.meetings();
        if meetings.is_empty() {
            self.head_run = [0.0; 2];
            return;
        }
        self.contact += dt;
        self.late |= late;
        let head = [
            meetings.iter().any(|m| m.segment_a == 0),
            meetings.iter().any(|m| m.segment_b == 0),
        ];
        // The first step's closest contact says who touched whom with what (by the
        // geometry, not by how the solve shares the impulse among contacts).
        let closest = meetings
            .iter()
            .min_by(|a, b| a.separation.total_cmp(&b.separation));
        if let Some(m) = closest {
            self.first
                .get_or_insert(match (m.segment_a == 0, m.segment_b == 0) {
                    (true, true) => FirstTouch::HeadOnHead,
                    (true, false) => FirstTouch::HeadZeroOnBody,
                    (false, true) => FirstTouch::HeadOneOnBody,
                    (false, false) => FirstTouch::BodyOnBody,
                });
        }
        for ((run, longest), touching) in self.head_run.iter_mut().zip(&mut self.tau_max).zip(head)
        {
            *run = if touching { *run + dt } else { 0.0 };
            *longest = longest.max(*run);
        }
    }
}
