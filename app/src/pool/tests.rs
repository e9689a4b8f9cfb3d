use super::*;
use sim::experiment::ensemble::{Ensemble, Summary};
use sim::{MapGrid, PhysicsConfig, Placement, Plan, PostLayout, Setup, Shard};

/// An ensemble trial's summary and pixels (a test's jobs are ensembles).
fn parts(f: Finished) -> (Summary, Vec<u32>) {
    match f.trial {
        Trial::Ensemble { summary, pixels } => (summary, pixels),
        other => panic!("an ensemble's job gave {other:?}"),
    }
}

/// An ensemble job's plan.
fn plan_of(job: &Job) -> &Plan {
    match &job.work {
        Work::Ensemble(plan) => plan,
        other => panic!("job {} is not an ensemble's: {other:?}", job.id),
    }
}

fn plan(posts: PostLayout, seed: u64, trials: u64) -> Plan {
    let physics = PhysicsConfig {
        posts,
        ..Default::default()
    };
    let setup = Setup::new(physics, 120.0).expect("the set-up runs");
    Plan::new(setup, Placement::Random, seed, trials)
}

#[test]
fn a_restarted_pool_hands_back_only_the_new_jobs_trials() {
    let old = Job::new(1, plan(PostLayout::Single { radius: 0.0225 }, 5, 6));
    let new = Job::new(2, plan(PostLayout::row_of_five(0.069), 9, 4));
    let mut pool = ThreadPool::new(2);
    pool.start(old);
    // Let the old job get going, then replace it mid-run.
    std::thread::sleep(std::time::Duration::from_millis(150));
    let early = pool.drain();
    pool.start(new.clone());
    let mut got = Vec::new();
    let began = std::time::Instant::now();
    while got.len() < 4 && began.elapsed().as_secs() < 120 {
        got.extend(pool.drain());
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    assert!(early.iter().all(|f| f.job == 1));
    assert_eq!(got.len(), 4, "the new job's trials arrive");
    assert!(
        got.iter().all(|f| f.job == 2),
        "no stale result reaches the new job"
    );
    // And they are exactly what running the new job's plan here gives.
    let mut pooled = Ensemble::new(MapGrid::default());
    for f in got {
        let (summary, pixels) = parts(f);
        pooled.add_parts(summary, &pixels);
    }
    let mut here = Ensemble::new(MapGrid::default());
    for input in plan_of(&new).inputs() {
        here.add(&plan_of(&new).run(input.index));
    }
    assert_eq!(pooled.fingerprint(), here.fingerprint());
    assert!(pool.drain().is_empty(), "nothing more once the job is done");
}

#[test]
fn a_feed_hands_out_its_plans_trials_in_order_once() {
    let whole = plan(PostLayout::Single { radius: 0.0225 }, 3, 7);
    let shard = Shard::new(1, 3).expect("a shard");
    for plan in [whole.clone(), whole.sharded(shard)] {
        let mut feed = Feed::new(Job::new(4, plan.clone()));
        let mut indices = Vec::new();
        while let Some(task) = feed.peek() {
            assert_eq!(
                feed.peek().map(|t| t.index),
                Some(task.index),
                "peek takes none"
            );
            assert_eq!((task.job, &task.work), (4, &Work::Ensemble(plan.clone())));
            indices.push(task.index);
            feed.pop();
        }
        assert_eq!(indices, plan.indices().collect::<Vec<_>>());
    }
}

#[test]
fn worker_messages_round_trip_and_garbage_is_an_error() {
    let job = Job::new(7, plan(PostLayout::Single { radius: 0.0225 }, 3, 20));
    let task = job.task(2);
    for message in [
        ToWorker::Job {
            job: 7,
            work: Box::new(job.work.clone()),
        },
        ToWorker::Run {
            job: 7,
            indices: vec![2, 3, 5],
        },
    ] {
        let text = message.to_json().expect("a task is written");
        assert_eq!(ToWorker::from_json(&text), Ok(message));
    }
    for indices in [Vec::new(), vec![0; MAX_BATCH + 1]] {
        let text = ToWorker::Run { job: 7, indices }
            .to_json()
            .expect("written");
        let read = ToWorker::from_json(&text);
        assert!(
            read.as_ref()
                .is_err_and(|why| why.starts_with("a task the worker cannot run: a batch of")),
            "{read:?}"
        );
    }
    let finished = run(&task, || 12.5);
    assert_eq!(finished.job, 7);
    for message in [
        FromWorker::Ready,
        FromWorker::Finished(Box::new(finished)),
        FromWorker::Error("a task the worker cannot read".into()),
    ] {
        assert_eq!(FromWorker::from_json(&message.to_json()), Ok(message));
    }
    for garbage in [
        "",
        "{",
        "null",
        "42",
        r#"{"finished": 3}"#,
        r#"{"run": {}}"#,
        "\"done\"",
    ] {
        let from = FromWorker::from_json(garbage);
        assert!(
            from.as_ref()
                .is_err_and(|why| why.starts_with("a worker sent something unreadable")),
            "{garbage:?} gave {from:?}"
        );
        let to = ToWorker::from_json(garbage);
        assert!(
            to.as_ref()
                .is_err_and(|why| why.starts_with("a task the worker cannot read")),
            "{garbage:?} gave {to:?}"
        );
    }
}

#[test]
fn a_feed_leaves_out_trials_done_and_hands_back_lost_ones_first() {
    let mut job = Job::new(5, plan(PostLayout::Single { radius: 0.0225 }, 3, 8));
    job.done = [0, 2, 3].into_iter().collect();
    let mut feed = Feed::new(job);
    assert_eq!(feed.left(), 5);
    let take = |feed: &mut Feed| {
        let index = feed.peek().map(|t| t.index);
        feed.pop();
        index
    };
    assert_eq!(take(&mut feed), Some(1));
    assert_eq!(take(&mut feed), Some(4));
    // A worker holding 1 and 4 died: they go first, in the order they were given.
    feed.give_back(&[1, 4]);
    feed.give_back(&[4]);
    let rest: Vec<_> = std::iter::from_fn(|| take(&mut feed)).collect();
    assert_eq!(rest, vec![1, 4, 5, 6, 7]);
}

#[test]
fn a_worker_keeps_the_jobs_plan_and_answers_each_trial_of_a_batch() {
    let job = Job::new(3, plan(PostLayout::Single { radius: 0.0225 }, 4, 5));
    let mut worker = WorkerState::default();
    let mut heard = Vec::new();
    let text = |m: ToWorker| m.to_json().expect("written");
    // Trials of a job it was not sent are refused, with the reason.
    worker.handle(
        &text(ToWorker::Run {
            job: 3,
            indices: vec![0],
        }),
        || 0.0,
        |a| heard.push(a),
    );
    assert!(
        matches!(&heard[..], [FromWorker::Error(why)] if why.contains("job 3 was not set up")),
        "{heard:?}"
    );
    heard.clear();
    worker.handle(
        &text(ToWorker::Job {
            job: 3,
            work: Box::new(job.work.clone()),
        }),
        || 0.0,
        |a| heard.push(a),
    );
    assert!(heard.is_empty(), "a plan is kept without a word");
    // A batch: each trial answered, in order, as the same trial run here; one not of the plan
    // is an error and the rest still run.
    worker.handle(
        &text(ToWorker::Run {
            job: 3,
            indices: vec![4, 9, 1],
        }),
        || 0.0,
        |a| heard.push(a),
    );
    assert_eq!(heard.len(), 3);
    for (answer, index) in [(&heard[0], 4), (&heard[2], 1)] {
        let FromWorker::Finished(f) = answer else {
            panic!("{answer:?}");
        };
        let mut here = run(&job.task(index), || 0.0);
        here.millis = f.millis;
        assert_eq!(**f, here, "trial {index}");
    }
    assert!(
        matches!(&heard[1], FromWorker::Error(why) if why.contains("trial 9 is not one of")),
        "{:?}",
        heard[1]
    );
}

#[test]
fn a_feed_takes_a_batch_in_order() {
    let mut feed = Feed::new(Job::new(
        1,
        plan(PostLayout::Single { radius: 0.0225 }, 3, 6),
    ));
    assert_eq!(feed.take(4), vec![0, 1, 2, 3]);
    feed.give_back(&[2]);
    assert_eq!(feed.take(10), vec![2, 4, 5]);
    assert!(feed.take(3).is_empty());
}

/// A trial whose thread panics is reported with its index and seed and run again; one that
/// panics every time is handed back as failed; the ensemble ends either way, and the other
/// trials are exactly what running the plan here gives.
#[test]
fn a_panicking_trial_is_reported_retried_and_the_ensemble_ends() {
    use std::sync::Arc;
    use std::sync::atomic::{AtomicBool, Ordering};
    let job = Job::new(3, plan(PostLayout::Single { radius: 0.0225 }, 11, 6));
    let once = Arc::new(AtomicBool::new(false));
    let runner: Runner = {
        let once = Arc::clone(&once);
        Arc::new(move |task: &Task| {
            // Trial 1 panics the first time only; trial 4 every time.
            assert!(
                task.index != 1 || once.swap(true, Ordering::SeqCst),
                "made to panic once"
            );
            assert!(task.index != 4, "made to panic always");
            run(task, || 0.0)
        })
    };
    let mut pool = ThreadPool::with_runner(2, runner);
    pool.start(job.clone());
    let (mut got, mut notices) = (Vec::new(), Vec::new());
    let began = std::time::Instant::now();
    while got.len() < 6 && began.elapsed().as_secs() < 120 {
        got.extend(pool.drain());
        notices.extend(pool.notice());
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    assert_eq!(got.len(), 6, "every trial comes back, the failed one too");
    let summaries: Vec<Summary> = got.into_iter().map(|f| parts(f).0).collect();
    let failed: Vec<_> = summaries.iter().filter(|s| s.failure.is_some()).collect();
    assert_eq!(failed.len(), 1, "only the trial that always panics fails");
    assert_eq!(failed[0].index, 4);
    assert!(matches!(
        &failed[0].failure,
        Some(sim::experiment::trial::Failure::Panicked(why)) if why == "made to panic always"
    ));
    let said = notices.join(" | ");
    assert!(
        said.contains("Trial 1 (seed 11)") && said.contains("run again"),
        "{said}"
    );
    assert!(
        said.contains("Trial 4 (seed 11)") && said.contains("twice"),
        "{said}"
    );
    for s in summaries.iter().filter(|s| s.failure.is_none()) {
        let here = Summary::of(&plan_of(&job).run(s.index));
        assert_eq!(*s, here, "trial {} as run here", s.index);
    }
    assert!(pool.drain().is_empty(), "nothing more once the job is done");
}

/// A field of a few posts half a metre deep, three trials of it.
fn field_work() -> FieldWork {
    use sim::world::{Density, RandomField};
    let physics = PhysicsConfig {
        posts: PostLayout::Random(RandomField {
            density: Density::AreaFraction(0.03),
            radius_min: 0.0225,
            radius_max: 0.0225,
            min_gap: 0.0,
            width: 0.8,
            depth: 0.5,
            seed: 4,
        }),
        ..Default::default()
    };
    let setup = sim::experiment::FieldSetup::new(physics, 60.0, 3).expect("the field runs");
    FieldWork {
        setup,
        seed: 2,
        trials: 3,
    }
}

#[test]
fn a_field_runs_in_the_pool_and_in_a_worker_as_it_runs_here() {
    let work = field_work();
    let here: Vec<_> = (0..3).map(|k| work.run(k)).collect();
    let mut pool = ThreadPool::new(2);
    pool.start(Job::of(5, Work::Field(work.clone())));
    let mut got = Vec::new();
    let began = std::time::Instant::now();
    while got.len() < 3 && began.elapsed().as_secs() < 120 {
        got.extend(pool.drain());
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    got.sort_by_key(|f| f.index);
    let records: Vec<_> = got
        .into_iter()
        .map(|f| match f.trial {
            Trial::Field(record) => *record,
            other => panic!("a field's job gave {other:?}"),
        })
        .collect();
    assert_eq!(
        records, here,
        "the pool's field trials are the ones run here"
    );
    // A Web Worker's handling of the same job, trial 1.
    let mut worker = WorkerState::default();
    let mut heard = Vec::new();
    let text = |m: ToWorker| m.to_json().expect("written");
    let job = ToWorker::Job {
        job: 5,
        work: Box::new(Work::Field(work)),
    };
    worker.handle(&text(job), || 0.0, |a| heard.push(a));
    let run = ToWorker::Run {
        job: 5,
        indices: vec![1, 3],
    };
    worker.handle(&text(run), || 0.0, |a| heard.push(a));
    match &heard[..] {
        [FromWorker::Finished(f), FromWorker::Error(why)] => {
            assert_eq!(f.trial, Trial::Field(Box::new(here[1].clone())));
            assert!(why.contains("trial 3 is not one of its field's 3"), "{why}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_pair_ensemble_runs_in_the_pool_and_in_a_worker_as_it_runs_here() {
    let setup = sim::experiment::pair::PairSetup::new(
        PhysicsConfig::default(),
        std::f64::consts::FRAC_PI_2,
    )
    .expect("a valid pair");
    let work = PairWork {
        setup: std::sync::Arc::new(setup.clone()),
        seed: 3,
        trials: 2,
    };
    assert!(work.check().is_ok());
    let here: Vec<_> = (0..2).map(|k| setup.run(3, k).expect("finite")).collect();
    let mut pool = ThreadPool::new(2);
    pool.start(Job::of(6, Work::Pair(work.clone())));
    let mut got = Vec::new();
    let began = std::time::Instant::now();
    while got.len() < 2 && began.elapsed().as_secs() < 120 {
        got.extend(pool.drain());
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    got.sort_by_key(|f| f.index);
    let pixels_and_records = |f: &Finished| match &f.trial {
        Trial::Pair {
            record: Ok(record),
            pixels,
        } => {
            let mut record = (**record).clone();
            record.pixels = pixels.clone();
            record
        }
        other => panic!("a pair's job gave {other:?}"),
    };
    let records: Vec<_> = got.iter().map(pixels_and_records).collect();
    assert_eq!(
        records, here,
        "the pool's pair trials, pixels and all, are the ones run here"
    );
    // A Web Worker's handling of the same job, through its messages' JSON.
    let mut worker = WorkerState::default();
    let mut heard = Vec::new();
    let text = |m: ToWorker| m.to_json().expect("written");
    let job = ToWorker::Job {
        job: 6,
        work: Box::new(Work::Pair(work)),
    };
    worker.handle(&text(job), || 0.0, |a| heard.push(a));
    let run = ToWorker::Run {
        job: 6,
        indices: vec![1, 2],
    };
    worker.handle(&text(run), || 0.0, |a| heard.push(a));
    match &heard[..] {
        [FromWorker::Finished(f), FromWorker::Error(why)] => {
            assert_eq!(pixels_and_records(f), here[1]);
            assert!(
                why.contains("trial 2 is not one of its pair ensemble's 2"),
                "{why}"
            );
        }
        other => panic!("{other:?}"),
    }
    // A pair with a crossing angle out of range is refused with the reason.
    let mut bad = PairWork {
        setup: std::sync::Arc::new(setup),
        seed: 3,
        trials: 2,
    };
    std::sync::Arc::make_mut(&mut bad.setup).beta = 0.0;
    assert!(
        Work::Pair(bad)
            .check()
            .is_err_and(|why| why.contains("crossing angle"))
    );
}
