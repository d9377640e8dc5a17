//! Deterministic planning: the stages stop by counts of work, the clock
//! only cancels. The same scene, seed and options give a bit-identical
//! plan idle and with every core busy, and a deadline either cancels the
//! plan (`PlanError::Timeout`) or changes nothing.
//!
//! `PLANAR_DEEP=1` adds the heavy scenes of `configs/scenes/` (the horns
//! beyond 10 joints, corridor-20) and a third seed.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::JoinHandle;
use std::time::Duration;

use planar_collision::Scene;
use planar_planner::{Plan, PlanError, Planner, PlannerOptions};

/// The scenes cheap enough for a debug build.
const FAST: [&str; 6] = [
    "paper",
    "u-trap",
    "narrow-passage",
    "cluttered",
    "goal-in-zone",
    "horn-10",
];

/// The rest of `configs/scenes/`.
const HEAVY: [&str; 5] = ["horn-15", "horn-20", "horn-25", "horn-30", "corridor-20"];

fn deep() -> bool {
    std::env::var_os("PLANAR_DEEP").is_some_and(|v| v != "0")
}

fn scene(name: &str) -> Scene {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("../../configs/scenes/{name}.toml"));
    Scene::load(path).unwrap()
}

/// Spin loops on every core while alive (one per available core), the
/// load a busy machine or a parallel test run puts on the planner.
struct Load {
    stop: Arc<AtomicBool>,
    threads: Vec<JoinHandle<u64>>,
}

impl Load {
    fn start() -> Load {
        let cores = std::thread::available_parallelism().map_or(2, |n| n.get());
        let stop = Arc::new(AtomicBool::new(false));
        let threads = (0..cores)
            .map(|i| {
                let stop = Arc::clone(&stop);
                std::thread::spawn(move || {
                    let mut x = i as u64 + 1;
                    while !stop.load(Ordering::Relaxed) {
                        for _ in 0..10_000 {
                            x = x.wrapping_mul(6364136223846793005).wrapping_add(1);
                        }
                        std::hint::black_box(x);
                    }
                    x
                })
            })
            .collect();
        Load { stop, threads }
    }
}

impl Drop for Load {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        for t in self.threads.drain(..) {
            let _ = t.join();
        }
    }
}

/// What a plan is, bit for bit (its `elapsed` left out): the stage, the
/// path's vertices, every waypoint's t, q and qd; or the reason there is
/// none.
#[derive(Debug, PartialEq, Eq)]
enum Answer {
    Plan {
        stage: &'static str,
        path: Vec<Vec<u64>>,
        waypoints: Vec<(u64, Vec<u64>, Vec<u64>)>,
    },
    PlanError(String),
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn answer(result: &Result<Plan, PlanError>) -> Answer {
    match result {
        Ok(plan) => Answer::Plan {
            stage: plan.stage.name(),
            path: plan.path.iter().map(|q| bits(q)).collect(),
            waypoints: plan
                .waypoints
                .iter()
                .map(|w| (w.t.to_bits(), bits(&w.q), bits(&w.qd)))
                .collect(),
        },
        Err(e) => Answer::PlanError(e.to_string()),
    }
}

fn options(seed: u64, timeout_ms: u64) -> PlannerOptions {
    PlannerOptions {
        seed,
        timeout: Duration::from_millis(timeout_ms),
        ..PlannerOptions::default()
    }
}

/// Every configs scene (the fast ones; all with `PLANAR_DEEP`), 2 seeds
/// (3 deep): the plan with every core busy is the plan of an idle run,
/// bit for bit. The budget is generous (a debug build under load), so
/// neither run is cancelled.
#[test]
fn plans_are_the_same_idle_and_under_load() {
    let mut names: Vec<&str> = FAST.to_vec();
    let mut seeds = vec![1, 2];
    if deep() {
        names.extend(HEAVY);
        seeds.push(3);
    }
    for name in names {
        let scene = Arc::new(scene(name));
        for &seed in &seeds {
            let planner = Planner::new(scene.clone(), options(seed, 120_000));
            let idle = answer(&planner.plan());
            let loaded = {
                let _load = Load::start();
                answer(&planner.plan())
            };
            assert!(
                !matches!(&idle, Answer::PlanError(r) if r.contains("no path found within")),
                "{name} seed {seed}: the generous budget ran out: {idle:?}"
            );
            assert_eq!(idle, loaded, "{name} seed {seed}: idle vs. loaded");
        }
    }
}

/// The deadline only cancels: planned with budgets from 1 ms up (so that
/// any stage split by the clock would be split somewhere), idle and under
/// load, each answer is `PlanError::Timeout` or exactly the plan of an
/// unhurried run. The scenes are those whose paper stage fails part way
/// (its prefix seeds RRT-Connect) and whose goal is sampled: the stages
/// a clock used to split. Before the budgets were counts of work, the
/// paper stage got half the time left (at most 1 s) and stopped there (a
/// plan found from the shorter prefix was a different plan), and
/// shortcutting never looked at the clock: horn-10 with a 20 ms budget
/// came back with a plan after 160 ms. A plan is now complete within its
/// budget or not returned.
#[test]
fn a_deadline_cancels_and_changes_nothing() {
    let names: &[&str] = if deep() {
        &[
            "u-trap",
            "narrow-passage",
            "cluttered",
            "horn-10",
            "corridor-20",
        ]
    } else {
        &["u-trap", "narrow-passage", "cluttered", "horn-10"]
    };
    for &name in names {
        let scene = Arc::new(scene(name));
        let reference = answer(&Planner::new(scene.clone(), options(1, 120_000)).plan());
        assert!(
            matches!(reference, Answer::Plan { .. }),
            "{name}: {reference:?}"
        );
        let mut timeouts = 0;
        for ms in [1, 3, 10, 30, 100, 300, 1000] {
            for loaded in [false, true] {
                let _load = loaded.then(Load::start);
                let result = Planner::new(scene.clone(), options(1, ms)).plan();
                match result {
                    Err(PlanError::Timeout { ms: m }) => {
                        assert_eq!(m, u128::from(ms));
                        timeouts += 1;
                    }
                    other => {
                        assert_eq!(
                            answer(&other),
                            reference,
                            "{name}, {ms} ms, loaded: {loaded}: not the unhurried plan"
                        );
                        // Complete within the deadline, or not returned.
                        let elapsed = other.as_ref().map_or(Duration::ZERO, |p| p.elapsed);
                        assert!(
                            elapsed <= Duration::from_millis(ms),
                            "{name}: a plan returned {elapsed:?} into a {ms} ms budget"
                        );
                    }
                }
            }
        }
        // The tight budgets did cancel.
        assert!(timeouts > 0, "{name}: no budget was tight enough");
    }
}

/// A cancelled plan is `PlanError::Timeout` for every method, on scenes that
/// take far longer than the budget (horn-30, and u-trap for A*, which
/// refuses more than 12 joints at once), and it comes back soon after the
/// deadline.
#[test]
fn a_cancelled_plan_is_a_timeout() {
    let horn = Arc::new(scene("horn-30"));
    let trap = Arc::new(scene("u-trap"));
    for method in planar_planner::Method::ALL {
        let options = PlannerOptions {
            method,
            ..options(1, 1)
        };
        let scene = if method == planar_planner::Method::AStar {
            &trap
        } else {
            &horn
        };
        let planner = Planner::new(scene.clone(), options);
        let started = std::time::Instant::now();
        let result = planner.plan();
        let elapsed = started.elapsed();
        assert!(
            matches!(result, Err(PlanError::Timeout { ms: 1 })),
            "{}: {result:?}",
            method.name()
        );
        assert!(
            elapsed < Duration::from_secs(2),
            "{}: {elapsed:?}",
            method.name()
        );
    }
}

/// Issue 22: `Plan: PartialEq` leaves the wall-clock `elapsed` out, so two
/// plans of the same scene, seed and options compare equal, and another
/// seed's plan does not.
#[test]
fn same_seed_plans_compare_equal() {
    let scene = scene("u-trap");
    let plan = |seed| {
        Planner::new(scene.clone(), options(seed, 600_000))
            .plan()
            .unwrap()
    };
    let (a, mut b) = (plan(3), plan(3));
    b.elapsed += Duration::from_secs(1);
    assert_eq!(a, b);
    assert_ne!(a, plan(4));
}
