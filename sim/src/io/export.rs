//! What the command line and the app export: one row per trial as CSV, the summary as JSON,
//! and the probability map as an RGB image (each caller encodes it as PNG). One place, so that
//! a file from the app and one from `scatter` read the same.

use crate::experiment::ensemble::{Ensemble, Summary};
use crate::experiment::matched::Study;
use crate::experiment::statistics::noisy_theta_histogram;
use crate::experiment::tracked::TrackedRun;
use crate::experiment::trial::Setup;
use crate::model::particle::{Cell, Drive, StateMap};
use crate::stats::Stream;
use std::fmt::Write as _;

/// One row per trial.
pub fn trials_csv(ensemble: &Ensemble) -> String {
    let mut out = String::from(
        "index,start_x_m,start_z_m,failure,interaction,side,attractive,theta_deg,tau_max_s,tau_second_s,head_contacts,tau_body_s,t_transit_s,phi_deg,eta_deg,unphysical,post,contact_start_s,contact_end_s,alpha_deg,gamma_deg\n",
    );
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{:.4}", v.to_degrees()));
    for t in &ensemble.trials {
        let Summary {
            index,
            start,
            failure,
            theta,
            interaction,
            side,
            attractive,
            tau_max,
            tau_second,
            head_contacts,
            tau_body,
            t_transit,
            phi,
            eta,
            unphysical,
            contact,
            post,
            alpha,
            gamma,
        } = t;
        let failure = failure.as_ref().map_or(String::new(), |f| format!("{f:?}"));
        let _ = writeln!(
            out,
            "{index},{:.5},{:.5},{failure},{interaction:?},{side},{attractive},{:.4},{tau_max:.4},{tau_second:.4},{head_contacts},{tau_body:.4},{t_transit:.4},{},{},{unphysical},{},{},{},{},{}",
            start.x,
            start.y,
            theta.to_degrees(),
            opt(*phi),
            opt(*eta),
            post.map_or(String::new(), |p| p.to_string()),
            contact.map_or(String::new(), |w| format!("{:.4}", w.start)),
            contact.map_or(String::new(), |w| format!("{:.4}", w.end)),
            opt(*alpha),
            opt(*gamma),
        );
    }
    out
}

/// The summary JSON (`"schema": "scatter.summary/1"`, documented in docs/cli.md) of an
/// ensemble: the set-up, the seed, the statistics with bootstrap intervals, the theta histogram
/// with the paper's placement noise over `noise_resamples` resamples, the map's colour-scale top
/// and the fingerprint.
pub fn summary_json(
    setup: &Setup,
    ensemble: &Ensemble,
    seed: u64,
    noise_resamples: usize,
) -> serde_json::Value {
    let omega = setup.physics.gait.omega();
    let statistics = ensemble.statistics(omega, seed);
    let used: Vec<f64> = ensemble.used().map(|t| t.theta).collect();
    let deg = std::f64::consts::PI / 180.0;
    let mut stream = Stream::new(seed ^ 0x5eed);
    let noisy = noisy_theta_histogram(
        &used,
        noise_resamples,
        &mut stream,
        -60.0 * deg,
        60.0 * deg,
        60,
    );
    serde_json::json!({
        "schema": "scatter.summary/1",
        "setup": setup,
        "seed": seed,
        "statistics": statistics,
        "theta_all_with_placement_noise": noisy,
        "map_colour_scale_top": ensemble.colour_scale(),
        "fingerprint": format!("{:016x}", ensemble.fingerprint()),
    })
}

/// The probability map as an RGB image, `z` up: the colour ramp over the pixels, posts in
/// grey, the placement box outlined, and a colour bar along the bottom from 0 (left) to the
/// map's colour-scale top (right). Returns `(width, height, rgb bytes)`; the CLI and the app
/// encode it as PNG.
pub fn map_rgb(ensemble: &Ensemble, setup: &Setup) -> (usize, usize, Vec<u8>) {
    let posts = setup.physics.posts.posts();
    map_rgb_of(
        ensemble.grid,
        &ensemble.probability(),
        &posts,
        setup.placement_box,
    )
}

/// [`map_rgb`] of any map: the probability per pixel of `g`, the posts and the start box.
pub fn map_rgb_of(
    g: crate::experiment::MapGrid,
    p: &[f64],
    posts: &[crate::world::Post],
    b: crate::experiment::PlacementBox,
) -> (usize, usize, Vec<u8>) {
    let scale = if g.nx * g.nz > 200_000 { 1 } else { 2 };
    let bar = 12;
    let (w, h) = (g.nx * scale, g.nz * scale + bar);
    let top = crate::experiment::ensemble::colour_scale_of(p);
    let mut image = vec![0u8; w * h * 3];
    let near = crate::world::PostGrid::new(posts, 0.05);
    let on_post = |world: glam::DVec2| {
        let mut hit = false;
        near.near(world, near.max_radius, |k| {
            hit |= posts[k].centre.distance(world) <= posts[k].radius;
        });
        hit
    };
    for py in 0..g.nz * scale {
        for px in 0..w {
            let (i, j) = (px / scale, g.nz - 1 - py / scale);
            let world = g.min
                + glam::DVec2::new(
                    (px as f64 + 0.5) / scale as f64,
                    (g.nz * scale - py) as f64 / scale as f64,
                ) * g.pixel;
            let mut rgb = crate::io::palette::ramp(p[j * g.nx + i] / top);
            if on_post(world) {
                rgb = [150, 150, 150];
            }
            let edge = g.pixel / scale as f64;
            let inside = world.cmpge(b.min).all() && world.cmple(b.min + b.size).all();
            let near = (world - b.min).abs().min_element() < edge
                || (world - b.min - b.size).abs().min_element() < edge;
            if inside && near {
                rgb = [80, 200, 255];
            }
            image[(py * w + px) * 3..][..3].copy_from_slice(&rgb);
        }
    }
    for py in g.nz * scale..h {
        for px in 0..w {
            let rgb = crate::io::palette::ramp(px as f64 / (w - 1) as f64);
            image[(py * w + px) * 3..][..3].copy_from_slice(&rgb);
        }
    }
    (w, h, image)
}

/// The summary JSON of the particle model's map (`"schema": "scatter.model/1"`, documented in
/// docs/cli.md): the set-up, the disc's and the post's radii, the map's size, the allowed and
/// pinned states, the largest `omega tau` over all and per impact location `phi`, and the
/// `seconds` the map took.
pub fn model_json(
    setup: &Setup,
    drive: &Drive,
    post_radius: f64,
    map: &StateMap,
    seconds: f64,
) -> serde_json::Value {
    let pinned = map.cells.iter().filter(|c| **c == Cell::Pinned).count();
    let longest = map.max_per_phi();
    serde_json::json!({
        "schema": "scatter.model/1",
        "setup": setup,
        "disc_radius_m": drive.radius(),
        "post_radius_m": post_radius,
        "eta_bins": map.eta_bins,
        "phi_bins": map.phi_bins,
        "states": map.eta_bins * map.phi_bins,
        "allowed_fraction": map.allowed_fraction(),
        "pinned_states": pinned,
        "omega_tau_max_rad": map.top(),
        "seconds": seconds,
        "max_omega_tau_per_phi": (0..map.phi_bins)
            .map(|r| serde_json::json!({"phi_deg": map.phi(r).to_degrees(), "omega_tau": longest[r]}))
            .collect::<Vec<_>>(),
    })
}

/// The JSON of a tracked run's study (`"schema": "scatter.track/1"`, documented in docs/cli.md):
/// the posts, the simulation's physics, the fitted start, the robot's and the simulation's
/// measures, and the sensitivity study.
pub fn track_json(study: &Study, tracked: &TrackedRun) -> serde_json::Value {
    serde_json::json!({
        "schema": "scatter.track/1",
        "posts": tracked.posts,
        "config": study.matched.config,
        "start": study.start,
        "robot": study.robot,
        "simulation": study.matched.measures.as_ref().map_err(ToString::to_string),
        "sensitivity": study.sensitivity,
    })
}

/// The JSON of a pair study (`"schema": "scatter.pair/1"`, `scatter pair`'s `pair.json`): the
/// configuration, and per crossing angle its set-up (the phases' starts, the free advance and
/// swing, how long a trial runs, and robot 1's own gait, body if it has one of its own, and
/// figures as `robot_1` if it has them) and its statistics.
pub fn pair_json(
    config: &crate::io::config::Config,
    angles: &[(
        &crate::experiment::pair::PairSetup,
        &crate::experiment::pair_stats::PairStatistics,
    )],
) -> serde_json::Value {
    let setup_json = |setup: &crate::experiment::pair::PairSetup| {
        let mut json = serde_json::json!({
            "phases": setup.phases,
            "advance_m": setup.advance,
            "lateral_m": setup.lateral,
            "duration_s": setup.duration,
        });
        if let Some(other) = &setup.other {
            json["robot_1"] = serde_json::json!({
                "gait": other.gait,
                "phases": other.phases,
                "advance_m": other.advance,
                "lateral_m": other.lateral,
            });
            if let Some(robot) = &other.robot {
                json["robot_1"]["robot"] = serde_json::json!(robot);
            }
        }
        json
    };
    serde_json::json!({
        "schema": "scatter.pair/1",
        "config": config,
        "angles": angles.iter().map(|(setup, statistics)| serde_json::json!({
            "beta_deg": setup.beta.to_degrees(),
            "setup": setup_json(setup),
            "statistics": statistics,
        })).collect::<Vec<_>>(),
    })
}

/// The JSON of a crowd study (`"schema": "scatter.crowd/1"`, `scatter crowd`'s `crowd.json`):
/// the configuration, the arena's side (m), edges and run length (s), what the dilute limit
/// was built from (the pair ensemble's mean theta squared per crossing angle, in degrees and
/// rad^2; among posts, `single_post`), and each crowd's figures.
pub fn crowd_json(
    config: &crate::io::config::Config,
    arena: (f64, crate::experiment::arena::Edges, f64),
    dilute: &crate::experiment::crowd_stats::Dilute,
    crowds: &[crate::experiment::crowd_stats::CrowdStatistics],
) -> serde_json::Value {
    let (side, edges, duration) = arena;
    let mut json = serde_json::json!({
        "schema": "scatter.crowd/1",
        "config": config,
        "side_m": side,
        "edges": edges,
        "duration_s": duration,
        "pair_mean_square_theta": dilute.pairs.iter().map(|&(b, m)| serde_json::json!({
            "beta_deg": b.to_degrees(), "rad2": m,
        })).collect::<Vec<_>>(),
        "densities": crowds,
    });
    if let Some(post) = dilute.post {
        json["single_post"] = serde_json::json!(post);
    }
    json
}
