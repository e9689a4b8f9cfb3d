//! A field of posts in the lab (issue 14), driven by label with egui_kittest: a link to a
//! random field runs the single-post reference and then the field's trials, the Field window
//! shows the heading's spread beside the dilute prediction, and its chart saves both as CSV.

use egui_kittest::kittest::Queryable as _;
use sim::world::{Density, RandomField};
use std::cell::RefCell;
use std::collections::HashMap;
use std::rc::Rc;

mod common;

#[test]
fn a_field_link_runs_the_reference_then_the_field_and_saves_the_spread() {
    let mut config = sim::Config {
        trials: 4,
        ..sim::Config::default()
    };
    config.physics.posts = sim::PostLayout::Random(RandomField {
        density: Density::AreaFraction(0.03),
        radius_min: 0.0225,
        radius_max: 0.0225,
        min_gap: 0.0,
        width: 1.5,
        depth: 0.6,
        seed: 2,
    });
    let query = format!("{}&run", app::host::link::to_query(&config, false));
    let mut startup = app::host::link::from_query(&query);
    let saved: Rc<RefCell<Vec<(String, String)>>> = Rc::default();
    let files = Rc::clone(&saved);
    startup.save = Some(Box::new(move |name: &str, bytes: &[u8], _mime: &str| {
        let text = String::from_utf8(bytes.to_vec()).map_err(|e| e.to_string())?;
        files.borrow_mut().push((name.to_owned(), text));
        Ok(format!("saved {name}"))
    }));
    let status: Rc<RefCell<HashMap<String, String>>> = Rc::default();
    let told = Rc::clone(&status);
    let sink: app::StatusSink = Box::new(move |key: &str, value: &str| {
        told.borrow_mut().insert(key.to_owned(), value.to_owned());
    });
    let mut harness = common::lab(startup, Some(sink));
    let read = |key: &str| status.borrow().get(key).cloned().unwrap_or_default();
    for _ in 0..20_000 {
        if read("trials") == "4" {
            break;
        }
        harness.step();
    }
    assert_eq!(read("trials"), "4", "the field's four trials finished");
    assert_eq!(
        read("field-reference"),
        app_reference_trials(),
        "the reference ran first"
    );
    let outcomes: Vec<usize> = read("field-outcomes")
        .split(',')
        .map(|n| n.parse().expect("a count"))
        .collect();
    assert_eq!(outcomes.iter().sum::<usize>(), 4, "{outcomes:?}");
    let predicted: f64 = read("field-prediction").parse().expect("a prediction");
    assert!(predicted > 0.0, "n w <theta^2> is positive: {predicted}");
    assert!(read("map-lit").parse::<usize>().expect("a count") > 1000);
    harness.run_steps(4);
    harness.get_by_label_contains("trials of 4");
    harness
        .get_by_label_contains("Save the heading spread chart's numbers as CSV")
        .click();
    harness.run_steps(3);
    let saved = saved.borrow();
    let (name, text) = saved.first().expect("a file saved");
    assert_eq!(name, "heading_spread.csv");
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("s_m,mean_theta_squared_rad2,predicted_rad2")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().expect("a number")).collect())
        .collect();
    assert!(rows.len() >= 10, "a reading every 5 cm: {}", rows.len());
    for (k, row) in rows.iter().enumerate() {
        assert!((row[0] - 0.05 * (k + 1) as f64).abs() < 1e-9, "{row:?}");
        assert!(row[1] >= 0.0 && row[2] >= 0.0, "{row:?}");
    }
}

/// The single-post trials the lab runs before a field, as the status hook writes them.
fn app_reference_trials() -> String {
    "40".into()
}
