//! Tracked runs (`sim::experiment::tracked`, `matched`): a tracked run made from a simulated
//! trial's own markers and post force gives back that trial's measures, and the real peg
//! trial in `data/robot/` imports and measures as `docs/measurements.md` says.

use sim::experiment::matched::{self, Study};
use sim::experiment::tracked::{self, ContactSource, TrackedRun};
use sim::experiment::{Interaction, Measures};
use sim::physics::StartPose;
use sim::{PhysicsConfig, Placement, Setup};

/// The first trials of the default single-post ensemble whose head touched the post.
fn head_trials(setup: &Setup, count: usize) -> Vec<(sim::glam::DVec2, Measures, f64)> {
    let mut out = Vec::new();
    for index in 0..200 {
        let start = setup.place(Placement::Random, 7, index, 200);
        let record = setup.run(index, start);
        if let Ok(m) = record.outcome
            && m.interaction == Interaction::Head
        {
            out.push((start, m, record.duration));
            if out.len() == count {
                break;
            }
        }
    }
    out
}

#[test]
fn a_simulated_trial_tracked_gives_back_its_measures() {
    let setup = Setup::new(PhysicsConfig::default(), 120.0).expect("setup");
    let trials = head_trials(&setup, 4);
    assert_eq!(trials.len(), 4, "four head trials in the first 200");
    let posts = setup.physics.posts.posts();
    for (start, exact, duration) in trials {
        let pose = StartPose {
            head: start,
            heading: setup.heading,
        };
        let mut run = matched::record(&setup.physics, &posts, pose, 0.0, duration).expect("run");
        // Turned 8 degrees clockwise about the post, as if the robot had set off that way.
        let turn = 8f64.to_radians();
        let pivot = posts[0].centre;
        let (s, c) = turn.sin_cos();
        for marker in &mut run.tracks.markers {
            for p in marker.iter_mut() {
                let d = *p - pivot;
                *p = pivot + sim::glam::DVec2::new(c * d.x + s * d.y, -s * d.x + c * d.y);
            }
        }
        if let Some(force) = &mut run.force {
            for f in &mut force.force {
                *f = sim::glam::DVec2::new(c * f.x + s * f.y, -s * f.x + c * f.y);
            }
        }
        run.heading = Some(setup.free_heading + turn);
        let got = tracked::measure(&run, &setup.physics.robot).expect("measurable");
        assert!(
            (got.final_heading - (setup.free_heading + turn + exact.theta)).abs()
                < 0.2f64.to_radians(),
            "the final heading in the lab's frame: {}",
            got.final_heading
        );
        assert_eq!(got.contact_source, ContactSource::Force);
        let m = &got.measures;
        let dt = setup.physics.integrator.dt;
        let context = format!("start {start}: exact {exact:?}\ntracked {m:?}");
        assert!(
            (m.theta - exact.theta).abs() < 0.2f64.to_radians(),
            "theta: {context}"
        );
        assert_eq!(m.interaction, Interaction::Head, "{context}");
        assert_eq!(m.head_windows.len(), exact.head_windows.len(), "{context}");
        assert!(
            (m.tau_max - exact.tau_max).abs() <= 2.0 * dt + 1e-9,
            "tau_max: {context}"
        );
        assert!(
            (m.tau_body - exact.tau_body).abs() <= 0.05 * exact.tau_body + 4.0 * dt,
            "tau_body: {context}"
        );
        assert!(
            (m.t_transit - exact.t_transit).abs() <= 2.0 * dt + 1e-9,
            "t_transit: {context}"
        );
        assert_eq!(m.side, exact.side, "{context}");
        let (phi, exact_phi) = (m.phi.expect("phi"), exact.phi.expect("phi"));
        assert!(
            (phi - exact_phi).abs() < 5f64.to_radians(),
            "phi: {context}"
        );
    }
}

#[test]
fn a_start_matched_simulation_of_a_simulated_run_finds_its_start() {
    // A run from a known pose and phase, tracked from 2 s of standing still.
    let mut config = PhysicsConfig::default();
    config.gait.phase = 2.0;
    let pose = StartPose {
        head: sim::glam::DVec2::new(0.03, -0.45),
        heading: 0.3,
    };
    let posts = config.posts.posts();
    let run = matched::record(&config, &posts, pose, 0.0, 40.0).expect("run");
    let still = run.tracks.markers.iter().map(|m| m[0]).collect::<Vec<_>>();
    let mut tracks = run.tracks.clone();
    for (k, marker) in tracks.markers.iter_mut().enumerate() {
        let mut before = vec![still[k]; 240];
        before.extend_from_slice(marker);
        *marker = before;
    }
    tracks.times = (0..tracks.markers[0].len())
        .map(|i| i as f64 / 120.0 - 2.0)
        .collect();
    let start = matched::match_start(&tracks, 0.0, config.robot.joints);
    assert!((start.phase - 2.0).abs() < 1e-6, "phase {}", start.phase);
    assert!(
        (start.amplitude - 0.605).abs() < 1e-6,
        "{}",
        start.amplitude
    );
    assert!(start.residual < 1e-9, "{}", start.residual);
    assert!(
        start.mirrored,
        "phase 2 is more than pi/2 from the start shape"
    );
    assert!((start.head - pose.head).length() < 1e-9);
    let mirror = matched::match_start(
        &{
            let mut t = tracks.clone();
            for m in &mut t.markers {
                for p in m.iter_mut() {
                    p.x = -p.x;
                }
            }
            t
        },
        0.0,
        config.robot.joints,
    );
    // The mirror image is the same wave half a period on.
    let shift = sim::experiment::measure::wrap(mirror.phase - start.phase).abs();
    assert!(
        (shift - std::f64::consts::PI).abs() < 1e-6,
        "mirrored phase {}",
        mirror.phase
    );
}

fn peg_trial() -> TrackedRun {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../data/robot/");
    let read = |name: &str| {
        std::fs::read_to_string(format!("{dir}{name}")).unwrap_or_else(|e| {
            panic!("{dir}{name}: {e}. The real robot's data is in data/robot/.")
        })
    };
    TrackedRun {
        tracks: sim::io::markers::parse(&read("peg_trial_markers.csv")).expect("markers"),
        posts: vec![sim::world::Post {
            centre: sim::glam::DVec2::new(0.008605, 0.497101),
            radius: 0.022225,
        }],
        force: Some(
            sim::io::markers::parse_force(&read("peg_trial_post_force.csv")).expect("force"),
        ),
        heading: None,
    }
}

#[test]
fn the_peg_trial_reads_as_documented() {
    let run = peg_trial();
    let study = Study::run(&PhysicsConfig::default(), &run, false).expect("studied");
    let robot = &study.robot;
    // docs/measurements.md, "The peg trial".
    assert_eq!(robot.contact_source, ContactSource::Force);
    assert!((robot.onset + 5.63).abs() < 0.05, "onset {}", robot.onset);
    assert!(
        (robot.gait.period - 6.80).abs() < 0.05,
        "{}",
        robot.gait.period
    );
    let m = &robot.measures;
    assert_eq!(m.interaction, Interaction::Head);
    // The head's contact starts at t = 0, the force record's first contact by the data's
    // definition, and lasts 1.37 s; a brief second touch follows as the neck's joint passes.
    assert!(m.head_windows[0].start.abs() < 0.02, "{:?}", m.head_windows);
    assert!((m.tau_max - 1.37).abs() < 0.05, "tau_max {}", m.tau_max);
    assert!(
        (m.head_windows[0].duration() - m.tau_max).abs() < 1e-9,
        "{:?}",
        m.head_windows
    );
    assert!(
        (m.theta.to_degrees() - 18.75).abs() < 1.0,
        "theta {}",
        m.theta
    );
    // The start: the S is the gait's start shape mirrored, at about the commanded 40 degrees.
    assert!(study.start.mirrored);
    assert!((study.start.amplitude.to_degrees() - 39.5).abs() < 1.0);
    // The start-matched simulation turns the same way.
    let sim = study
        .matched
        .measures
        .as_ref()
        .expect("the simulation measures");
    assert_eq!(sim.measures.interaction, Interaction::Head);
    assert!(sim.measures.theta > 0.0, "{}", sim.measures.theta);
}
