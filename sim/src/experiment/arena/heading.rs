//! A crowd's headings, period by period (`super::ArenaRecord`): each robot's course is its
//! head's advance over its own last gait period, read once each of the crowd's periods (a
//! robot of the crowd's gait: its advance since the last reading), and the courses give the
//! turn per metre, the heading's autocorrelation and the polar order.

use crate::experiment::measure::wrap;
use crate::world::vector::length;
use glam::DVec2;

/// The lag of the turn per metre, gait periods.
pub const TURN_LAG: usize = 4;
/// A period whose advance is under this fraction of the free advance is stalled.
pub const STALLED: f64 = 0.25;
/// The longest lag of the heading's autocorrelation, gait periods.
pub const LAGS: usize = 8;

/// A run's robots' readings, one a period of the crowd's gait.
pub(super) struct Readings<'a> {
    /// Per period and robot, the head's advance since the last reading, m.
    pub steps: &'a [Vec<DVec2>],
    /// Per period and robot, its course: its head's advance over its own last gait period
    /// (`steps` for a robot of the crowd's gait), or `None` before it has run one.
    pub courses: &'a [Vec<Option<DVec2>>],
}

/// The squared turns and the distances they were turned over.
pub(super) struct Turns {
    /// Every robot's squared turns, summed, rad^2, and the distance travelled over them, m.
    pub all: (f64, f64),
    /// The same per robot.
    pub own: (Vec<f64>, Vec<f64>),
}

/// A course's heading, rad from `+z` toward `+x`.
fn angle(v: DVec2) -> f64 {
    libm::atan2(v.x, v.y)
}

impl Readings<'_> {
    /// Each robot's squared change of course over [`TURN_LAG`] periods at a time, so that a
    /// meeting's turn spread over two periods counts whole, and the distance it travelled
    /// over them; leaving out windows with a period `excluded(j, r)` (at a wall), a course
    /// unknown, or one stalled (under [`STALLED`] of robot `r`'s `free_advance(r)`), whose
    /// heading says nothing.
    pub fn turns(
        &self,
        excluded: impl Fn(usize, usize) -> bool,
        free_advance: impl Fn(usize) -> f64,
    ) -> Turns {
        let n = self.steps.first().map_or(0, Vec::len);
        let moving = |j: usize, r: usize| {
            self.courses[j][r].is_some_and(|v| length(v) >= STALLED * free_advance(r))
        };
        let (mut turn, mut turned_over) = (0.0, 0.0);
        let (mut own_turn, mut own_over) = (vec![0.0; n], vec![0.0; n]);
        for k in TURN_LAG..self.steps.len() {
            for r in 0..n {
                let window = k - TURN_LAG..=k;
                if window.clone().any(|j| excluded(j, r) || !moving(j, r)) {
                    continue;
                }
                // Known, as every course of the window is.
                let (Some(now), Some(then)) = (self.courses[k][r], self.courses[k - TURN_LAG][r])
                else {
                    continue;
                };
                let turned = wrap(angle(now) - angle(then)).powi(2);
                let over = (k - TURN_LAG + 1..=k)
                    .map(|j| length(self.steps[j][r]))
                    .sum::<f64>();
                turn += turned;
                turned_over += over;
                own_turn[r] += turned;
                own_over[r] += over;
            }
        }
        Turns {
            all: (turn, turned_over),
            own: (own_turn, own_over),
        }
    }

    /// The heading's autocorrelation, `<cos(psi(t + k T) - psi(t))>` for lags k = 1 to
    /// [`LAGS`] periods (as many as the run is long less one), over every robot and start
    /// whose courses are known (up to the first lag with none).
    pub fn autocorrelation(&self) -> Vec<f64> {
        let periods = self.courses.len();
        (1..=LAGS.min(periods.saturating_sub(1)))
            .map_while(|lag| {
                let cosines: Vec<f64> = (lag..periods)
                    .flat_map(|k| self.courses[k].iter().zip(&self.courses[k - lag]))
                    .filter_map(|(now, then)| Some(libm::cos(angle((*now)?) - angle((*then)?))))
                    .collect();
                (!cosines.is_empty()).then(|| cosines.iter().sum::<f64>() / cosines.len() as f64)
            })
            .collect()
    }

    /// The polar order, `|<unit heading>|` over the robots whose courses are known, averaged
    /// over the run's second half.
    pub fn polar_order(&self) -> f64 {
        let second_half = &self.courses[self.courses.len() / 2..];
        second_half
            .iter()
            .map(|period| {
                let sum: DVec2 = period
                    .iter()
                    .flatten()
                    .filter(|v| length(**v) > 0.0)
                    .map(|v| *v / length(*v))
                    .sum();
                let known = period.iter().flatten().count();
                length(sum) / known.max(1) as f64
            })
            .sum::<f64>()
            / second_half.len().max(1) as f64
    }
}
