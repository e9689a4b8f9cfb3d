//! `scatter trial --out DIR` on an engine whose joints can depart from the gait: each servo's
//! torque and each joint's tracking error against time, as `servos.csv` and the plots
//! `servo_torques.svg` and `tracking_errors.svg` (one line a joint).

use crate::figures::plot::{Layer, Plot};
use crate::output::write;
use anyhow::Result;
use sim::Simulation;
use std::fmt::Write as _;
use std::path::Path;

/// A colour per joint, head to tail (cycled past twelve).
const JOINT_COLOURS: [&str; 12] = [
    "#440154", "#482878", "#3e4989", "#31688e", "#26828e", "#1f9e89", "#35b779", "#6ece58",
    "#b5de2b", "#fde725", "#e69f00", "#d55e00",
];

/// One step's time, servo torques (N m) and tracking errors (degrees), joint 1 first.
type Step = (f64, Vec<f64>, Vec<f64>);

/// Every step of a trial.
#[derive(Default)]
pub struct ServoTrace {
    steps: Vec<Step>,
}

impl ServoTrace {
    /// Keeps `sim`'s torques and errors after a step; nothing when the shape is the gait.
    pub fn push(&mut self, sim: &Simulation) {
        let Some(errors) = sim.joint_errors() else {
            return;
        };
        let errors = errors.iter().map(|e| e.to_degrees()).collect();
        self.steps
            .push((sim.time(), sim.servo_torques().to_vec(), errors));
    }

    /// Writes the CSV and the plots into `dir`; nothing for an ideal-servo trial.
    pub fn write(&self, dir: &Path) -> Result<()> {
        let Some(first) = self.steps.first() else {
            return Ok(());
        };
        let (torques, joints) = (first.1.len(), first.2.len());
        let mut csv = String::from("time_s");
        for k in 1..=torques {
            let _ = write!(csv, ",joint_{k}_torque_nm");
        }
        for k in 1..=joints {
            let _ = write!(csv, ",joint_{k}_error_deg");
        }
        csv.push('\n');
        for (t, tau, err) in &self.steps {
            let cells: Vec<String> = std::iter::once(*t)
                .chain(tau.iter().copied())
                .chain(err.iter().copied())
                .map(|v| v.to_string())
                .collect();
            csv += &cells.join(",");
            csv.push('\n');
        }
        write(dir, "servos.csv", csv)?;
        let lines = |value: &dyn Fn(&Step) -> &[f64], count: usize| {
            (0..count)
                .map(|k| Layer::Line {
                    points: self
                        .steps
                        .iter()
                        .step_by(2)
                        .map(|s| (s.0, value(s)[k]))
                        .collect(),
                    colour: JOINT_COLOURS[k % JOINT_COLOURS.len()],
                    dashed: false,
                    label: format!("joint {}", k + 1),
                })
                .collect::<Vec<_>>()
        };
        if torques > 0 {
            let plot = Plot {
                title: "Servo torque over the trial".into(),
                x_label: "time (s)".into(),
                y_label: "servo torque (N m)".into(),
                layers: lines(&|s| &s.1, torques),
            };
            write(dir, "servo_torques.svg", plot.svg())?;
        }
        let plot = Plot {
            title: "Joint tracking error over the trial".into(),
            x_label: "time (s)".into(),
            y_label: "measured - commanded angle (degrees)".into(),
            layers: lines(&|s| &s.2, joints),
        };
        write(dir, "tracking_errors.svg", plot.svg())
    }
}
