//! `scatter`: batch runs of undulatory active collisions from the command line.
//!
//! Every subcommand writes JSON to stdout (or to `--out DIR`). A bad argument or configuration
//! prints one line to stderr and exits with code 2.
//!
//! With `--out DIR`, `ensemble`, `sweep` and `bodies` also keep every finished trial in a journal there,
//! from which `--resume` continues a killed run to the files an uninterrupted one writes (see
//! [`journal`]).
//!
//! Each subcommand lives in its own module under [`cmd`], with its options; the pieces they
//! share are the modules beside it. No module names this crate root's items.

mod checks;
mod cmd;
mod design_journal;
mod figures;
mod journal;
mod obstacle_args;
mod output;
mod physics_args;
mod progress;
mod results;
mod search;
mod trials;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Batch runs of undulatory active collisions (Rieser et al., PRE 2019).
#[derive(Parser)]
#[command(name = "scatter", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The gait figures of an unobstructed run: speed, period, advance, amplitude, slip.
    Free(cmd::free::Args),
    /// One trial: its measurements and the head's path.
    Trial(cmd::trial::Args),
    /// An ensemble of trials: summary JSON, a CSV of trials, and the probability map as PNG
    /// and CSV.
    Ensemble(cmd::ensemble::Args),
    /// Long runs through fields of posts (square, triangular or random) at several area
    /// fractions: the heading's spread per metre against the dilute-limit prediction from a
    /// single post, the collision rate, the fraction trapped and the speed through the field.
    Field(cmd::field::Args),
    /// Sweeps of the row: theta_70 against the gap for each amplitude and frequency, with the
    /// fit theta_70 = (180/pi) D/d and its 95 % prediction band, D against 2 l sin(zeta_max),
    /// and the collapse of theta_70/zeta_max against omega tau_max,70.
    Sweep(cmd::sweep::Args),
    /// The study of bodies: a base body varied in length, waves and amplitude, each at a
    /// single post and behind a row on each ground, with theta_70, the classes, the
    /// correlations of |theta| with tau_max, tau_body and t_transit, and the collapse across
    /// bodies.
    Bodies(cmd::bodies::Args),
    /// The particle model of the head-post collision: its map of omega tau over the
    /// collision states (eta, phi) of one post, with the forbidden region, as JSON, CSV and
    /// SVG.
    Model(cmd::model::Args),
    /// The particle model against the simulation, head trial by head trial: t0, t_f, omega
    /// tau, the longest contact per phi, and alpha against gamma as the head leaves.
    Compare(cmd::compare::Args),
    /// Remapping: which single-post collisions a row's neighbouring posts replace, from a
    /// row's head collisions against a single post's (the `ensemble.json` of each, same
    /// gait).
    Remap(cmd::remap::Args),
    /// A tracked run of the real robot beside its start-matched simulation: the measures of
    /// both, the start fit, the sensitivity to the start, and plots of the head paths, the
    /// heading and the post force.
    Track(cmd::track::Args),
    /// Two robots meeting at crossing angles beta on an open floor (no posts): per angle,
    /// each robot's theta, what touched first and the contact times, trial by trial; theta_70
    /// per robot, whether the meeting repels or attracts, and the correlation of |theta|
    /// with tau_max.
    Pair(cmd::pair::Args),
    /// Crowds of robots in a periodic or walled arena against density: collisions per robot per metre,
    /// the mean free path, the heading's turn per metre (beside the dilute limit from a pair
    /// ensemble) and autocorrelation, the polar order and jams.
    Crowd(cmd::crowd::Args),
    /// Designed terrain: a search (CMA-ES) for the layout of a few posts in a region that
    /// steers a beam of robots to a target heading, or sorts two gaits apart; verified on
    /// fresh trials beside no posts, one post, a row and a lattice.
    Design(cmd::design::Args),
    /// Merges shards: the `ensemble.json` files of an ensemble's shards into one ensemble,
    /// written like `ensemble`; or the `sweep.json` files of a sweep's shards into one sweep;
    /// or the `bodies.json` files of a study's shards into one study.
    Merge(cmd::merge::Args),
}

fn run(command: Command) -> anyhow::Result<()> {
    match command {
        Command::Free(args) => cmd::free::run(&args),
        Command::Trial(args) => cmd::trial::run(&args),
        Command::Ensemble(args) => cmd::ensemble::run(&args),
        Command::Field(args) => cmd::field::run(&args),
        Command::Sweep(args) => cmd::sweep::run(&args),
        Command::Bodies(args) => cmd::bodies::run(&args),
        Command::Model(args) => cmd::model::run(&args),
        Command::Compare(args) => cmd::compare::run(&args),
        Command::Remap(args) => cmd::remap::run(&args),
        Command::Track(args) => cmd::track::run(&args),
        Command::Pair(args) => cmd::pair::run(&args),
        Command::Crowd(args) => cmd::crowd::run(&args),
        Command::Design(args) => cmd::design::run(&args),
        Command::Merge(args) => cmd::merge::run(&args),
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(err) if !err.use_stderr() => {
            // --help and --version.
            let _ = err.print();
            return ExitCode::SUCCESS;
        }
        Err(err) => {
            // clap's first paragraph, on one line: "error: the following required arguments
            // were not provided: --diffuser <DIFFUSER>".
            let text = err.to_string();
            let words: Vec<&str> = text
                .lines()
                .take_while(|l| !l.trim().is_empty())
                .map(str::trim)
                .collect();
            let line = if words.is_empty() {
                "error: bad arguments".to_string()
            } else {
                words.join(" ")
            };
            eprintln!("{line}");
            return ExitCode::from(2);
        }
    };
    match run(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            // The whole chain of context on one line: "error: reading x.json: No such file".
            let line = format!("{err:#}").replace('\n', " ");
            eprintln!("error: {line}");
            ExitCode::from(2)
        }
    }
}
