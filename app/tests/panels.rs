//! The share-and-export panel driven by label with egui_kittest, as a user would: a good
//! import is loaded and validated, a bad one is a message, not a panic, and loads nothing.

use app::host::share::Share;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;

/// The panel alone, with what it loaded.
struct Panel {
    share: Share,
    config: sim::Config,
    loaded: Option<sim::Config>,
}

fn panel() -> Harness<'static, Panel> {
    let state = Panel {
        share: Share::default(),
        config: sim::Config::default(),
        loaded: None,
    };
    Harness::builder()
        // The lab's own fonts, as it installs them at start-up.
        .with_context_setup(|ctx| ctx.set_fonts(app::fonts()))
        .build_ui_state(
            |ui, panel: &mut Panel| {
                if let Some(c) = panel
                    .share
                    .ui(ui, &panel.config, Some("http://lab/"), None, None)
                {
                    panel.loaded = Some(c);
                }
            },
            state,
        )
}

fn import(harness: &mut Harness<'static, Panel>, json: &str) {
    harness
        .get_by_role(egui::accesskit::Role::MultilineTextInput)
        .focus();
    harness.run();
    harness
        .get_by_role(egui::accesskit::Role::MultilineTextInput)
        .type_text(json);
    harness.run();
    harness.get_by_label("Load set-up").click();
    harness.run();
}

#[test]
fn a_good_import_is_loaded() {
    let mut harness = panel();
    harness.run();
    import(&mut harness, r#"{"trials": 10, "seed": 4}"#);
    assert!(harness.query_by_label_contains("Set-up loaded").is_some());
    let loaded = harness.state().loaded.clone().expect("a set-up was loaded");
    assert_eq!((loaded.trials, loaded.seed), (10, 4));
}

#[test]
fn a_bad_import_shows_a_message_and_loads_nothing() {
    let mut harness = panel();
    harness.run();
    import(&mut harness, r#"{"trials": 0}"#);
    assert!(
        harness
            .query_by_label_contains("Not loaded: trials must be")
            .is_some(),
        "the message names the field"
    );
    assert!(harness.state().loaded.is_none());
    // Nothing to export yet: the result buttons are there but disabled, and nothing panics.
    harness.get_by_label("Trials CSV");
}
