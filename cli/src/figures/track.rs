//! The files `scatter track` writes beside `track.json`: the table of measures (`track.md`)
//! and the head paths, heading and post force of the robot beside its start-matched
//! simulation.

use crate::figures::plot::{Layer, Plot};
use crate::output::write;
use anyhow::Result;
use sim::experiment::matched::Study;
use sim::experiment::tracked::{TrackedMeasures, TrackedRun};
use std::path::Path;

/// Writes the table and the figures of a tracked run's study into `dir`.
pub fn write_all(dir: &Path, study: &Study, tracked: &TrackedRun) -> Result<()> {
    let sim = study.matched.measures.as_ref().ok();
    let body = study
        .matched
        .config
        .body()
        .map_or("the configuration's own".to_string(), |b| {
            b.describe().to_string()
        });
    let table = format!("{}Body: {body}.\n", table(&study.robot, sim));
    write(dir, "track.md", table)?;
    write(dir, "track_paths.svg", paths_plot(study, tracked).svg())?;
    write(
        dir,
        "track_heading.svg",
        heading_plot(&study.robot, sim).svg(),
    )?;
    if let Some(force) = &tracked.force {
        let simulated = study.matched.run.force.as_ref();
        write(dir, "track_force.svg", force_plot(force, simulated).svg())?;
    }
    Ok(())
}

/// The measures of the robot and the simulation, as a Markdown table.
fn table(robot: &TrackedMeasures, sim: Option<&TrackedMeasures>) -> String {
    let reading = |v: Option<f64>| v.map_or("–".to_string(), |v| format!("{v:.2}"));
    let simulated = sim.map(TrackedMeasures::readings);
    let mut out =
        String::from("| measure | robot | simulation | unit |\n| --- | --- | --- | --- |\n");
    for (k, (name, unit, value)) in robot.readings().into_iter().enumerate() {
        let sim = simulated.map_or("–".to_string(), |s| reading(s[k].2));
        out.push_str(&format!(
            "| {name} | {} | {sim} | {unit} |\n",
            reading(value)
        ));
    }
    let simulated = sim.map_or("not simulated", |s| s.contact_source.describe());
    out.push_str(&format!(
        "\nContacts from: robot, {}; simulation, {simulated}.\n",
        robot.contact_source.describe()
    ));
    out
}

/// The robot's and the simulation's head paths from the start of motion, with the posts.
fn paths_plot(study: &Study, tracked: &TrackedRun) -> Plot {
    let head = |run: &TrackedRun| -> Vec<(f64, f64)> {
        run.tracks.markers[0]
            .iter()
            .zip(&run.tracks.times)
            .filter(|(p, t)| p.is_finite() && **t >= study.start.time)
            // 20 samples a second are plenty for the figure.
            .step_by(6)
            .map(|(p, _)| (p.y, p.x))
            .collect()
    };
    let mut layers = vec![
        Layer::Line {
            points: head(tracked),
            colour: "#1f77b4",
            dashed: false,
            label: "robot's head".into(),
        },
        Layer::Line {
            points: head(&study.matched.run),
            colour: "#d62728",
            dashed: true,
            label: "simulated head".into(),
        },
    ];
    for post in &tracked.posts {
        layers.push(Layer::Line {
            points: (0..=48)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / 48.0;
                    (
                        post.centre.y + post.radius * a.sin(),
                        post.centre.x + post.radius * a.cos(),
                    )
                })
                .collect(),
            colour: "#333333",
            dashed: false,
            label: String::new(),
        });
    }
    Plot {
        title: "Head paths from the start of motion".into(),
        x_label: "z along the floor (m)".into(),
        y_label: "x lateral (m)".into(),
        layers,
    }
}

/// The heading of travel against time, robot and simulation.
fn heading_plot(robot: &TrackedMeasures, sim: Option<&TrackedMeasures>) -> Plot {
    let series = |m: &TrackedMeasures| {
        m.heading
            .iter()
            .map(|&(t, h)| (t, h.to_degrees()))
            .collect()
    };
    let mut layers = vec![Layer::Line {
        points: series(robot),
        colour: "#1f77b4",
        dashed: false,
        label: "robot".into(),
    }];
    if let Some(sim) = sim {
        layers.push(Layer::Line {
            points: series(sim),
            colour: "#d62728",
            dashed: true,
            label: "simulation".into(),
        });
    }
    Plot {
        title: "Heading of travel (over one period)".into(),
        x_label: "t (s, 0 at the force record's first contact)".into(),
        y_label: "heading (deg from +z toward +x)".into(),
        layers,
    }
}

/// The force on the post against time, measured and simulated.
fn force_plot(
    measured: &sim::experiment::tracked::ForceRecord,
    simulated: Option<&sim::experiment::tracked::ForceRecord>,
) -> Plot {
    let series = |f: &sim::experiment::tracked::ForceRecord, every: usize| {
        f.times
            .iter()
            .zip(&f.force)
            .step_by(every)
            .map(|(&t, v)| (t, v.length()))
            .collect()
    };
    let mut layers = vec![Layer::Line {
        points: series(measured, 2),
        colour: "#1f77b4",
        dashed: false,
        label: "measured".into(),
    }];
    if let Some(sim) = simulated {
        layers.push(Layer::Line {
            points: series(sim, 2),
            colour: "#d62728",
            dashed: false,
            label: "simulated".into(),
        });
    }
    Plot {
        title: "Force on the post".into(),
        x_label: "t (s)".into(),
        y_label: "|F| (N)".into(),
        layers,
    }
}
