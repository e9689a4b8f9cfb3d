//! The charts driven by label with egui_kittest: each chart of the results view saves its
//! numbers as CSV through the host, and the numbers are the ensemble's.

use egui_kittest::kittest::Queryable as _;
use std::cell::RefCell;
use std::rc::Rc;

mod common;

/// The files the host was asked to save: name, text and MIME type.
type Saved = Rc<RefCell<Vec<(String, String, String)>>>;

#[test]
fn every_results_chart_saves_its_numbers_as_csv() {
    let config = sim::Config {
        trials: 10,
        ..sim::Config::default()
    };
    let query = format!(
        "{}&view=results&run",
        app::host::link::to_query(&config, false)
    );
    let mut startup = app::host::link::from_query(&query);
    let saved: Saved = Rc::default();
    let files = Rc::clone(&saved);
    startup.save = Some(Box::new(move |name: &str, bytes: &[u8], mime: &str| {
        let text = String::from_utf8(bytes.to_vec()).map_err(|e| e.to_string())?;
        files
            .borrow_mut()
            .push((name.to_owned(), text, mime.to_owned()));
        Ok(format!("saved {name}"))
    }));
    let mut harness = common::lab(startup, None);
    for _ in 0..5_000 {
        if harness.query_by_label_contains("over 10 trials").is_some() {
            break;
        }
        harness.step();
    }
    harness.get_by_label_contains("(95 % bootstrap interval), over 10 trials");
    // The window settles its size over a few frames; clicks go where widgets are drawn.
    harness.run_steps(4);
    let buttons = harness
        .query_all_by_label_contains("numbers as CSV")
        .count();
    assert_eq!(buttons, 3, "theta, the turn against the contact, tau_max");
    for k in 0..buttons {
        harness
            .query_all_by_label_contains("numbers as CSV")
            .nth(k)
            .expect("the chart's CSV button")
            .click();
        harness.run_steps(3);
    }
    let saved = saved.borrow();
    let names: Vec<&str> = saved.iter().map(|f| f.0.as_str()).collect();
    assert_eq!(names, ["theta.csv", "turn_vs_contact.csv", "tau_max.csv"]);
    assert!(saved.iter().all(|f| f.2 == "text/csv"));
    // theta: a row per 2° bin from -60° to 60°, and the bins count every trial counted.
    let theta = &saved[0].1;
    let mut lines = theta.lines();
    assert_eq!(
        lines.next(),
        Some("theta_low_deg,theta_high_deg,all,head_left,head_right,body_only")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().expect("a number")).collect())
        .collect();
    assert_eq!(rows.len(), 60);
    assert!((rows[0][0] + 60.0).abs() < 1e-9 && (rows[59][1] - 60.0).abs() < 1e-9);
    let counted: f64 = rows.iter().map(|r| r[2]).sum();
    let sides: f64 = rows.iter().map(|r| r[3] + r[4] + r[5]).sum();
    let used = harness
        .state()
        .as_ref()
        .expect("the lab")
        .results_used()
        .expect("results shown");
    assert_eq!(counted, used as f64, "every counted trial is in a bin");
    assert!(
        sides <= counted,
        "the split counts only the trials that hit"
    );
    // The turn against the contact: one row per head trial, three columns.
    let turn = &saved[1].1;
    assert!(turn.starts_with("trial,omega_tau_max_rad,abs_theta_deg\n"));
    assert!(turn.lines().skip(1).all(|l| l.split(',').count() == 3));
}
