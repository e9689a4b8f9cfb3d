//! What a screen reader is told (egui's AccessKit tree, which kittest reads): every control
//! has a name, and every slider and number box says its quantity's unit beside its value.

use egui::accesskit::Role;
use egui_kittest::kittest::{NodeT as _, Queryable as _};

mod common;

/// Each control's role and name, for the lab as first opened with `views` open.
fn controls(query: &str) -> Vec<(Role, String, Option<f64>)> {
    let harness = common::lab(app::host::link::from_query(query), None);
    let roles = [
        Role::Slider,
        Role::SpinButton,
        Role::Button,
        Role::CheckBox,
        Role::ComboBox,
    ];
    let mut out = Vec::new();
    for role in roles {
        for node in harness.query_all_by_role(role) {
            let node = node.accesskit_node();
            let name = node.label().unwrap_or_default();
            out.push((role, name, node.numeric_value()));
        }
    }
    out
}

#[test]
fn every_control_has_a_name_and_every_number_its_unit() {
    let all = controls("view=results&view=sweep");
    let nameless: Vec<_> = all.iter().filter(|c| c.1.trim().is_empty()).collect();
    assert!(nameless.is_empty(), "controls without a name: {nameless:?}");
    // The numbers, by name: each physical quantity's unit is in its name.
    let numbers: Vec<&str> = all
        .iter()
        .filter(|c| matches!(c.0, Role::Slider | Role::SpinButton))
        .map(|c| c.1.as_str())
        .collect();
    for name in [
        "playback speed (× real time)",
        "post radius (cm)",
        "f (Hz)",
        "trials",
        "trials per gap",
        "seed",
        "segments (70 cm long)",
        "waves on the body (k)",
    ] {
        assert!(numbers.contains(&name), "{name:?} not among {numbers:?}");
    }
    assert!(
        numbers.iter().any(|n| n.starts_with("zeta_max (deg)")),
        "{numbers:?}"
    );
    // Both halves of a slider (the track and its number box) carry its value.
    for c in all.iter().filter(|c| c.0 == Role::Slider) {
        assert!(c.2.is_some(), "{:?} has no value", c.1);
    }
    // The charts' buttons say which chart they save.
    assert!(
        all.iter()
            .any(|c| c.1 == "Save the theta 70 vs gap chart as PNG")
    );
}

#[test]
fn the_body_s_sliders_read_a_link_s_body() {
    // Twenty segments (1.05 m with the paper's 5.1 cm segments, its head and tail) carrying
    // two waves.
    let query = "config=%7B%22physics%22%3A%7B%22robot%22%3A%7B%22joints%22%3A19%7D%2C%22gait%22%3A%7B%22waves%22%3A2.0%7D%7D%7D";
    let all = controls(query);
    let value = |name: &str| {
        all.iter()
            .find(|c| c.0 == Role::Slider && c.1 == name)
            .and_then(|c| c.2)
    };
    assert_eq!(value("segments (105 cm long)"), Some(20.0), "{all:?}");
    assert_eq!(value("waves on the body (k)"), Some(2.0));
    // Three segments carrying four waves: both outside the sliders' ranges (5 to 40, 0.5 to
    // 3), and kept as the link gives them.
    let query = "config=%7B%22physics%22%3A%7B%22robot%22%3A%7B%22joints%22%3A2%7D%2C%22gait%22%3A%7B%22waves%22%3A4.0%7D%7D%7D";
    let all = controls(query);
    let value = |name: &str| {
        all.iter()
            .find(|c| c.0 == Role::Slider && c.1 == name)
            .and_then(|c| c.2)
    };
    assert_eq!(value("segments (19 cm long)"), Some(3.0), "{all:?}");
    assert_eq!(value("waves on the body (k)"), Some(4.0));
}

#[test]
fn no_control_reports_a_change_on_a_frame_without_input() {
    // A control that rounds its value and reports the change on every frame would be read
    // out over and over, drowning what the focus reaches.
    let mut harness = common::lab(app::Startup::default(), None);
    for _ in 0..3 {
        harness.step();
        let changed: Vec<String> = harness
            .output()
            .platform_output
            .events
            .iter()
            .filter_map(|e| match e {
                egui::output::OutputEvent::ValueChanged(info) => Some(info.description()),
                _ => None,
            })
            .collect();
        assert!(changed.is_empty(), "changed without input: {changed:?}");
    }
}
