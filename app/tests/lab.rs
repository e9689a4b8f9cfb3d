//! The whole lab driven by label with egui_kittest, as a user would: change a parameter, press
//! run, and results appear; the set-up survives a link; a bad link or a bad import is a
//! message and the lab keeps working. Trials run on the UI thread here (no worker pool), a few
//! milliseconds each frame, as in a browser without workers.

use app::{LabApp, Startup};
use egui_kittest::kittest::Queryable as _;

/// The most frames a test waits for an ensemble of ten trials (each frame steps 8 ms).
const MAX_FRAMES: usize = 5_000;

mod common;
use common::Lab;

/// The lab on the harness's own context, as a host starts it.
fn lab(startup: Startup) -> Lab {
    common::lab(startup, None)
}

/// A click lands on the next frame, and what it shows on the one after.
fn click(harness: &mut Lab, label: &str) {
    harness.get_by_label(label).click();
    harness.run_steps(3);
}

fn app(harness: &Lab) -> &LabApp {
    harness.state().as_ref().expect("the lab was started")
}

/// A lab whose next ensemble has `trials` trials, as if a link had said so.
fn lab_with_trials(trials: u64) -> Lab {
    let config = sim::Config {
        trials,
        ..sim::Config::default()
    };
    lab(Startup {
        config: Some(Ok(config)),
        ..Default::default()
    })
}

/// Steps frames until `done` holds; returns the frames it took. `what` names it for the panic.
fn step_until(harness: &mut Lab, what: &str, done: impl Fn(&Lab) -> bool) -> usize {
    for frame in 0..MAX_FRAMES {
        if done(harness) {
            return frame;
        }
        harness.step();
    }
    panic!("{what}: not after {MAX_FRAMES} frames");
}

#[test]
fn change_a_parameter_press_run_and_results_appear() {
    let mut harness = lab_with_trials(10);
    harness.step();
    click(&mut harness, "Row of five");
    click(&mut harness, "6.9 cm");
    match app(&harness).config().physics.posts {
        sim::PostLayout::Row { count, gap, .. } => {
            assert_eq!(count, 5);
            assert!((gap - 0.069).abs() < 1e-9, "gap {gap}");
        }
        ref other => panic!("the set-up did not change to a row: {other:?}"),
    }
    assert!(harness.query_by_label_contains("theta_70 =").is_none());
    // The run button asks for a prediction first; the guess is shown beside the result.
    click(&mut harness, "Run ensemble");
    harness.get_by_label("Before you run: where will the heads go?");
    assert!(
        harness.query_by_label("Stop").is_none(),
        "nothing runs before the guess"
    );
    click(&mut harness, "Mostly straight on, behind the post");
    harness
        .get_by_label("Results: distributions and fits")
        .click();
    // The run has ended when its Stop button is gone.
    let frames = step_until(&mut harness, "the run ends", |h| {
        h.query_by_label("Stop").is_none()
    });
    assert!(frames > 0, "the run cannot finish before any frame");
    harness.step();
    harness.get_by_label_contains("(95 % bootstrap interval), over");
    // The quick figures beside the controls and the full ones in the results window.
    assert_eq!(
        harness.query_all_by_label_contains("theta_70 =").count(),
        2,
        "theta_70 beside the controls and in the results window"
    );
    harness.get_by_label_contains("no contact");
    assert!(
        harness.query_by_label("Stop").is_none(),
        "the run has finished"
    );
    harness.get_by_label_contains("You guessed: Mostly straight on, behind the post.");
    harness.get_by_label_contains("The trials say:");
}

#[test]
fn a_set_up_survives_its_link() {
    let mut harness = lab_with_trials(10);
    harness.step();
    click(&mut harness, "Row of five");
    click(&mut harness, "9 cm");
    click(&mut harness, "Results: distributions and fits");
    let query = app(&harness).query();
    // The address the page shows also names the open views.
    let address = app(&harness).address();
    assert!(
        address.starts_with(&query) && address.contains("view=results"),
        "{address}"
    );
    let mut reopened = lab(app::host::link::from_query(&address));
    reopened.step();
    assert_eq!(app(&reopened).config(), app(&harness).config());
    reopened.get_by_label_contains("Run an ensemble: its distributions build up here");
    assert!(
        reopened.query_by_label_contains("was not used").is_none(),
        "a good link gives no message"
    );
    // And the link is the same when made again from the reopened lab.
    assert_eq!(app(&reopened).query(), query);
}

#[test]
fn a_bad_link_is_a_message_and_the_lab_still_runs() {
    let mut harness = lab(app::host::link::from_query(
        "?config=%7B%22trials%22%3A0%7D&run",
    ));
    harness.step();
    harness.get_by_label_contains("The link's set-up was not used: trials must be");
    // The refused set-up did not run, and the remembered one is there instead.
    let fresh = lab(Startup::default());
    assert_eq!(app(&harness).config(), app(&fresh).config());
    assert!(harness.query_by_label("Stop").is_none());
    harness.get_by_label("Run ensemble");
}

/// Past 58° of joint amplitude the ideal-servo body passes through itself: the set-up panel
/// says so, and switching to the rapier solver (which has self-contact) removes the warning.
#[test]
fn a_large_amplitude_warns_that_the_ideal_body_passes_through_itself() {
    let warning = "the body curls into itself";
    let mut calm = lab(app::host::link::from_query(
        "?config=%7B%22physics%22%3A%7B%22gait%22%3A%7B%22amplitude%22%3A0.9%7D%7D%7D",
    ));
    calm.step();
    assert!(
        calm.query_by_label_contains(warning).is_none(),
        "52° is fine"
    );
    let mut curled = lab(app::host::link::from_query(
        "?config=%7B%22physics%22%3A%7B%22gait%22%3A%7B%22amplitude%22%3A1.1%7D%7D%7D",
    ));
    curled.step();
    curled.get_by_label_contains(warning);
    click(&mut curled, "solver");
    click(&mut curled, "rapier2d servos");
    assert_eq!(
        app(&curled).config().physics.integrator.engine,
        sim::physics::Engine::Rapier
    );
    assert!(curled.query_by_label_contains(warning).is_none());
}

#[test]
fn a_bad_import_is_a_message_and_nothing_is_lost() {
    let mut harness = lab_with_trials(10);
    harness.step();
    click(&mut harness, "Row of five");
    let before = app(&harness).config().clone();
    click(&mut harness, "Share and export");
    harness
        .get_by_role(egui::accesskit::Role::MultilineTextInput)
        .focus();
    harness.step();
    harness
        .get_by_role(egui::accesskit::Role::MultilineTextInput)
        .type_text(r#"{"physics": {"gait": {"frequency": -1}}}"#);
    harness.step();
    click(&mut harness, "Load set-up");
    harness.step();
    harness.get_by_label_contains("Not loaded:");
    assert_eq!(app(&harness).config(), &before, "the set-up is unchanged");
}

#[test]
fn a_sweep_link_runs_two_gaps_and_fits_them() {
    let config = sim::Config {
        trials: 10,
        ..sim::Config::default()
    };
    let query = format!(
        "{}&view=sweep&run&gaps=4,20",
        app::host::link::to_query(&config, false)
    );
    let mut harness = lab(app::host::link::from_query(&query));
    step_until(&mut harness, "the sweep's fit", |h| {
        h.query_by_label_contains("from 2 gaps").is_some()
    });
    harness.get_by_label_contains("d = 4.0 cm: theta_70 =");
    harness.get_by_label_contains("d = 20.0 cm: theta_70 =");
    // The sweep ran rows of five and has ended, leaving the last gap's set-up.
    match app(&harness).config().physics.posts {
        sim::PostLayout::Row { count: 5, gap, .. } => assert!((gap - 0.20).abs() < 1e-12),
        ref other => panic!("{other:?}"),
    }
    harness.get_by_label("Run sweep");
    // Each point is the statistics of the same trials run directly with `sim`.
    let points = app(&harness).sweep_points();
    assert_eq!(points.len(), 2);
    for (gap, theta_70) in points {
        let mut physics = config.physics.clone();
        physics.posts = sim::PostLayout::row_of_five(gap);
        let setup = sim::Setup::new(physics, config.time_cap).expect("a set-up");
        let plan = sim::Plan::new(setup, config.placement, config.seed, config.trials);
        let mut ensemble = sim::Ensemble::new(sim::MapGrid::default());
        for k in plan.indices() {
            ensemble.add(&plan.run(k));
        }
        let direct = ensemble.statistics(plan.setup.physics.gait.omega(), config.seed);
        assert_eq!(Some(theta_70), direct.theta_70, "d = {gap}");
        // The gap's line says how many trials count, and why the others do not.
        let counted = if direct.used == 10 {
            "10 trials".to_owned()
        } else {
            format!("{} of 10 trials ({})", direct.used, ensemble.not_counted())
        };
        let said = format!(
            "d = {:.1} cm: theta_70 = {:.1}° [{:.1}, {:.1}], {counted}",
            gap * 100.0,
            theta_70.value.to_degrees(),
            theta_70.low.to_degrees(),
            theta_70.high.to_degrees(),
        );
        eprintln!("{said}");
        harness.get_by_label(&said);
    }
}

#[test]
fn the_host_is_told_the_link_once_it_settles() {
    use std::cell::RefCell;
    use std::rc::Rc;
    let told: Rc<RefCell<Vec<String>>> = Rc::default();
    let sink = Rc::clone(&told);
    let mut harness = lab(Startup {
        on_link: Some(Box::new(move |q: &str| {
            sink.borrow_mut().push(q.to_owned())
        })),
        ..Default::default()
    });
    let settle = || std::thread::sleep(std::time::Duration::from_millis(500));
    settle();
    harness.run_steps(2);
    assert_eq!(told.borrow().len(), 1, "the first address, once");
    // Two quick changes, then a pause: the host hears only the end result.
    click(&mut harness, "Row of five");
    click(&mut harness, "9 cm");
    settle();
    harness.run_steps(2);
    let told = told.borrow();
    // (Without the settling there would be three: each click changes the link.)
    assert_eq!(told.len(), 2, "{told:?}");
    let last = told.last().expect("told");
    assert_eq!(last, &app(&harness).address());
    let reopened = app::host::link::from_query(last);
    assert_eq!(reopened.config, Some(Ok(app(&harness).config().clone())));
}

/// The live run's time as the controls show it, s.
fn shown_time(harness: &Lab) -> f64 {
    let node = harness.get_by_label_contains("t = ");
    let text = format!("{node:?}");
    let at = text.find("t = ").expect("a time") + 4;
    let number: String = text[at..]
        .chars()
        .take_while(|c| c.is_ascii_digit() || *c == '.')
        .collect();
    number.parse().expect("a number")
}

#[test]
fn pause_then_step_advances_one_physics_step_at_a_time() {
    let mut harness = lab(Startup::default());
    click(&mut harness, "Pause");
    let before = shown_time(&harness);
    harness.run_steps(5);
    assert_eq!(shown_time(&harness), before, "paused, time stands still");
    for _ in 0..3 {
        click(&mut harness, "Step");
    }
    let dt = app(&harness).config().physics.integrator.dt;
    let stepped = shown_time(&harness) - before;
    assert!(
        (stepped - 3.0 * dt).abs() < 0.0011,
        "three steps of {dt} s moved the time by {stepped} s"
    );
    click(&mut harness, "Play");
    harness.get_by_label("Pause");
}

/// Tab through the controls from the first until `label` has the focus; returns the presses,
/// or `None` if 80 did not reach it.
fn tab_to(harness: &mut Lab, label: &str) -> Option<usize> {
    for press in 1..=80 {
        harness.key_press(egui::Key::Tab);
        harness.run_steps(2);
        if harness.get_by_label(label).is_focused() {
            return Some(press);
        }
    }
    None
}

/// Tab goes through the controls in order while the live run plays (a label that comes and
/// goes, such as the slow-motion note during a contact, once took the focus away), and the
/// set-up is unchanged after it. (In the browser, leaving a slider's number box once wrote
/// back its rounded value; that path needs the page's text agent, so the end-to-end keyboard
/// test checks it, through the link.)
#[test]
fn the_keyboard_reaches_run_ensemble_and_tabbing_changes_nothing() {
    let mut harness = lab_with_trials(10);
    let before = app(&harness).config().clone();
    let presses = tab_to(&mut harness, "Run ensemble").expect("Tab reaches Run ensemble");
    eprintln!("Run ensemble after {presses} presses of Tab");
    // Passing through the number boxes wrote nothing back: the set-up is as it was.
    assert_eq!(
        app(&harness).config(),
        &before,
        "tabbing changed the set-up"
    );
    harness.key_press(egui::Key::Enter);
    harness.run_steps(3);
    // The prediction prompt opens with its first choice focused: Enter picks it and runs.
    assert!(
        harness
            .get_by_label("Mostly straight on, behind the post")
            .is_focused()
    );
    harness.key_press(egui::Key::Enter);
    harness.run_steps(3);
    assert!(
        harness.query_by_label("Stop").is_some(),
        "Enter on Run ensemble starts the ensemble"
    );
}
