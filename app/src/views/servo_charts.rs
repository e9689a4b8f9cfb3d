//! The trial inspector's servo charts, for an engine whose joints can depart from the gait
//! (compliant or rapier servos): each joint's torque against time, and each joint's tracking
//! error (measured minus commanded angle) against time, one line a joint.

use crate::widgets::chart::{Chart, Export, Key, Table};
use egui_plot::Line;
use sim::Simulation;

/// Steps between two drawn points: the record keeps every step, the lines every few.
const DRAW_EVERY: usize = 3;

/// Every step's time, servo torques (mN m) and tracking errors (degrees, signed), joint 1 first.
#[derive(Default)]
pub struct ServoRecord {
    steps: Vec<(f64, Vec<f32>, Vec<f32>)>,
}

impl ServoRecord {
    /// Keeps `sim`'s torques and errors after a step; nothing for an ideal-servo robot.
    pub fn push(&mut self, sim: &Simulation) {
        let Some(errors) = sim.joint_errors() else {
            return;
        };
        let errors = errors.iter().map(|e| e.to_degrees() as f32).collect();
        // In mN m: the servos of the default robot give tens of them.
        let torques = sim
            .servo_torques()
            .iter()
            .map(|&t| (t * 1e3) as f32)
            .collect();
        self.steps.push((sim.time(), torques, errors));
    }

    /// A joint's line colour: hues round the wheel from the head's joint to the tail's.
    fn colour(k: usize, joints: usize) -> egui::Color32 {
        egui::ecolor::Hsva::new(0.75 * k as f32 / joints.max(1) as f32, 0.75, 0.8, 1.0).into()
    }

    /// One chart: `value` of each joint against time.
    fn chart(
        &self,
        ui: &mut egui::Ui,
        exports: &mut Vec<Export>,
        (name, y, unit): (&'static str, &str, &str),
        value: impl Fn(&(f64, Vec<f32>, Vec<f32>)) -> &[f32],
    ) {
        let joints = self.steps.first().map_or(0, |s| value(s).len());
        if joints == 0 {
            return;
        }
        let keys = (0..joints)
            .map(|k| Key::solid(format!("joint {}", k + 1), Self::colour(k, joints)))
            .collect();
        Chart::new(name, "time (s)", y)
            .height(280.0)
            .keys(keys)
            .show(
                ui,
                exports,
                || {
                    let mut columns = vec!["time_s".to_string()];
                    columns.extend((1..=joints).map(|k| format!("joint_{k}_{unit}")));
                    let names: Vec<&str> = columns.iter().map(String::as_str).collect();
                    let mut table = Table::new(&names);
                    for step in &self.steps {
                        let mut row = vec![step.0];
                        row.extend(value(step).iter().map(|&v| f64::from(v)));
                        table.row(&row);
                    }
                    table
                },
                |plot| plot.include_y(0.0),
                |plot| {
                    for k in 0..joints {
                        let points: Vec<[f64; 2]> = self
                            .steps
                            .iter()
                            .step_by(DRAW_EVERY)
                            .map(|s| [s.0, f64::from(value(s)[k])])
                            .collect();
                        plot.line(
                            Line::new(format!("joint {}", k + 1), points)
                                .color(Self::colour(k, joints))
                                .width(1.5),
                        );
                    }
                },
            );
    }

    /// The torque and tracking-error charts, or a line saying why there are none.
    pub fn ui(&self, ui: &mut egui::Ui, exports: &mut Vec<Export>) {
        if self.steps.is_empty() {
            ui.weak(
                "Ideal servos: the shape is the gait, so there are no servo torques or \
                 tracking errors to show. Pick soft springs or weak motors in the set-up.",
            );
            return;
        }
        self.chart(
            ui,
            exports,
            ("servo_torques", "servo torque (mN m)", "mNm"),
            |s| &s.1,
        );
        ui.weak(
            "Each servo's torque: positive turns the segment behind its joint anticlockwise. \
             A flat top is the torque limit.",
        );
        self.chart(
            ui,
            exports,
            ("tracking_errors", "tracking error (degrees)", "deg"),
            |s| &s.2,
        );
        ui.weak("Each joint's angle minus the gait's: where the body gave way.");
    }
}
