use super::{LiveDesign, Phase, Size};
use sim::PhysicsConfig;
use sim::experiment::design::{DesignSetup, Family, Region, Space, generation_seed};
use sim::experiment::design_score::Objective;
use sim::glam::DVec2;

fn design() -> DesignSetup {
    let space = Space {
        family: Family::Free,
        region: Region {
            min: DVec2::new(-0.2, 0.0),
            max: DVec2::new(0.2, 0.3),
        },
        posts: 2,
        radius: sim::POST_RADIUS,
        gap: 0.03,
    };
    DesignSetup::new(&PhysicsConfig::default(), None, space, 0.3, 120.0).expect("a design")
}

const STEER: Objective = Objective::Steer { target: 0.3 };

fn size() -> Size {
    Size {
        generations: 2,
        population: 4,
        trials: 3,
        fresh: 4,
        seed: 7,
    }
}

/// Runs `live` on the UI thread until it waits (picked, verified or stopped).
fn run_here(live: &mut LiveDesign) {
    while live.running() {
        live.advance();
    }
}

#[test]
fn a_generation_scores_each_candidate_as_its_trials_run_directly() {
    let mut live = LiveDesign::new(design(), STEER, 0.25, size());
    assert_eq!(live.phase(), &Phase::Searching(0));
    while live.history().is_empty() {
        live.advance();
    }
    // Generation 0's last candidate is its mean, the start.
    let direct = design();
    let posts = direct.space.candidate(&direct.space.start(STEER.side()));
    let trials = direct.run(&posts, generation_seed(7, 0), 3);
    let expected = STEER.penalised(STEER.score(&trials), direct.space.shortfall(&posts));
    assert_eq!(live.history()[0].mean, expected);
    assert!(live.history()[0].best <= live.history()[0].median);
}

#[test]
fn a_small_search_picks_a_mean_and_verifies_it_against_every_baseline() {
    let mut live = LiveDesign::new(design(), STEER, 0.25, size());
    run_here(&mut live);
    assert_eq!(live.phase(), &Phase::Picked);
    assert_eq!(live.history().len(), 2);
    let (k, score, posts) = live.picked().expect("picked");
    assert!(k <= 2 && score.is_finite() && posts.len() == 2);
    live.verify();
    assert_eq!(live.phase(), &Phase::Verifying);
    run_here(&mut live);
    assert!(
        matches!(live.phase(), Phase::Verified(_)),
        "{:?}",
        live.phase()
    );
    let names: Vec<&str> = live
        .verified_rows()
        .iter()
        .map(|v| v.name.as_str())
        .collect();
    assert_eq!(
        names,
        ["design", "no posts", "one post", "a row", "a lattice"]
    );
    let (map, trials) = live.map();
    assert_eq!(trials, 4);
    assert!(map.iter().any(|&c| c > 0));
}

#[test]
fn a_halted_search_keeps_what_it_found() {
    let mut live = LiveDesign::new(design(), STEER, 0.25, size());
    live.advance();
    live.halt();
    assert!(!live.running());
    assert!(matches!(live.phase(), Phase::Stopped(why) if why.contains("before it picked")));
    let mut live = LiveDesign::new(design(), STEER, 0.25, size());
    run_here(&mut live);
    let picked = live.picked().expect("picked");
    live.verify();
    live.advance();
    live.halt();
    assert_eq!(
        live.phase(),
        &Phase::Picked,
        "a stopped verification leaves the layout kept"
    );
    assert_eq!(live.picked(), Some(picked));
    assert_eq!(live.history().len(), 2);
    live.verify();
    run_here(&mut live);
    assert!(matches!(live.phase(), Phase::Verified(_)));
}

#[cfg(not(target_arch = "wasm32"))]
#[test]
fn a_round_on_the_thread_pool_gives_what_it_gives_here() {
    use crate::pool::{ThreadPool, TrialPool};

    let mut here = LiveDesign::new(design(), STEER, 0.25, size());
    while here.history().is_empty() {
        here.advance();
    }
    let mut pooled = LiveDesign::new(design(), STEER, 0.25, size());
    let mut pool = ThreadPool::new(2);
    pooled.run_on(&mut pool, 1);
    while pooled.history().is_empty() {
        pooled.take(pool.drain());
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    assert_eq!(pooled.history(), here.history());
    // The next round is the next generation's, for the caller to hand out.
    assert!(pooled.wants_job());
    assert_eq!(pooled.phase(), &Phase::Searching(1));
}

/// The small search `tests/e2e/design.test.mjs` runs from a link: the page's workers must give
/// what it gives here (the test there asserts the same figures).
#[test]
fn the_browser_tests_small_search_gives_these_figures_natively() {
    let link =
        "gate,target:30,window:20,posts:2,generations:3,population:4,trials:4,fresh:20,seed:1";
    let settings = crate::views::design::Settings::from_link(link).expect("a good link");
    let design = settings
        .design(&PhysicsConfig::default(), sim::Config::default().time_cap)
        .expect("a design");
    let mut live = LiveDesign::new(
        design,
        settings.objective(),
        settings.sigma(),
        settings.size(),
    );
    run_here(&mut live);
    let (_, picked, _) = live.picked().expect("picked");
    live.verify();
    run_here(&mut live);
    let fresh = live.verified_rows()[0]
        .estimate
        .expect("robots got through");
    let said = format!("{:.2} [{:.2}, {:.2}]", fresh.value, fresh.low, fresh.high);
    assert_eq!(
        (format!("{picked:.2}"), said.as_str()),
        ("0.00".into(), "-5.00 [-15.00, 0.00]")
    );
}
