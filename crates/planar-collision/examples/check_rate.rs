//! Time per check on the self-collision horns, without criterion:
//! sampled configuration checks (`is_free`), sampled motions
//! (`first_blocked_sample`, per configuration judged) and certified
//! motions (`check_motion`), on free configurations of a random walk from
//! each scene's start.
//!
//! `cargo run --release -p planar-collision --example check_rate [SCENE...]`
//! (scene names under configs/scenes, default horn-20-self and
//! horn-30-self). `CHECK_RATE_ONLY=free|walls|mixed|sampled|motion` runs
//! only that measurement. Times are CPU time of the thread where Linux
//! gives it, so that other work on the machine inflates them little.

use std::hint::black_box;
use std::path::PathBuf;
use std::time::Instant;

use planar_collision::{CollisionChecker, Scene};

/// splitmix64, uniform in [0, 1).
struct Rng(u64);

impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        (z ^ (z >> 31)) as f64 / (u64::MAX as f64 + 1.0)
    }

    fn near(&mut self, q: &[f64], spread: f64) -> Vec<f64> {
        q.iter()
            .map(|&v| v + spread * (2.0 * self.uniform() - 1.0))
            .collect()
    }
}

/// `count` free configurations of a random walk from `start` (steps of
/// up to `spread` per joint, a step kept when free and in limits).
fn walk(checker: &CollisionChecker, start: &[f64], count: usize, rng: &mut Rng) -> Vec<Vec<f64>> {
    let robot = checker.robot();
    let mut q = start.to_vec();
    let mut out = Vec::with_capacity(count);
    while out.len() < count {
        let next = rng.near(&q, 0.15);
        let in_limits = robot
            .joints()
            .iter()
            .zip(&next)
            .all(|(j, &v)| j.within_limits(v, 0.0));
        if in_limits && checker.is_free(&next) {
            q = next;
            out.push(q.clone());
        }
    }
    out
}

/// This thread's time on the CPU (ns), from Linux's
/// `/proc/thread-self/schedstat`: unlike the wall clock, not inflated by
/// other work on the machine. `None` elsewhere.
fn cpu_ns() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    text.split_whitespace().next()?.parse().ok()
}

/// Nanoseconds per item of `f`, which returns how many items it did: CPU
/// time where [`cpu_ns`] is available (else wall time), the best of 9
/// rounds of at least 30 ms each.
fn rate(mut f: impl FnMut() -> u64) -> f64 {
    let clock = || cpu_ns().unwrap_or_else(|| EPOCH.elapsed().as_nanos() as u64);
    (0..9)
        .map(|_| {
            let start = clock();
            let mut items = 0u64;
            while clock() - start < 30_000_000 {
                items += f();
            }
            (clock() - start) as f64 / items as f64
        })
        .fold(f64::INFINITY, f64::min)
}

static EPOCH: std::sync::LazyLock<Instant> = std::sync::LazyLock::new(Instant::now);

fn main() {
    let names: Vec<String> = std::env::args().skip(1).collect();
    let names = if names.is_empty() {
        vec!["horn-20-self".to_string(), "horn-30-self".to_string()]
    } else {
        names
    };
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../configs/scenes");
    println!(
        "| scene | is_free, free configs (ns) | of which walls (ns) | is_free, walk proposals (ns) | sampled motion (ns per sample; samples per motion) | check_motion, walk steps (ns) |"
    );
    println!("|---|---|---|---|---|---|");
    for name in names {
        let scene = Scene::load(dir.join(format!("{name}.toml"))).expect("scene");
        let checker = scene.checker();
        let robot = checker.robot();
        let mut rng = Rng(7);
        let configs = walk(checker, scene.start(), 2000, &mut rng);
        // Proposals of the walk: free and not.
        let proposals: Vec<Vec<f64>> = configs.iter().map(|q| rng.near(q, 0.15)).collect();
        planar_collision::take_box_tests();
        planar_collision::take_pair_evaluations();
        for q in &configs {
            black_box(checker.is_free(black_box(q)));
        }
        let boxes = planar_collision::take_box_tests() as f64 / configs.len() as f64;
        let pairs = planar_collision::take_pair_evaluations() as f64 / configs.len() as f64;
        eprintln!("{name}: per free is_free: {boxes:.1} box tests, {pairs:.1} pair distances");
        let only = std::env::var("CHECK_RATE_ONLY").unwrap_or_default();
        let run = |phase: &str| only.is_empty() || only == phase;
        let free = rate(|| {
            if !run("free") {
                return 1;
            }
            for q in &configs {
                black_box(checker.is_free(black_box(q)));
            }
            configs.len() as u64
        });
        let walls = CollisionChecker::new(
            robot.clone().without_self_collision(),
            checker.obstacles().to_vec(),
            checker.safety_distance(),
        )
        .expect("checker");
        let walls_only = rate(|| {
            if !run("walls") {
                return 1;
            }
            for q in &configs {
                black_box(walls.is_free(black_box(q)));
            }
            configs.len() as u64
        });
        let mixed = rate(|| {
            if !run("mixed") {
                return 1;
            }
            for q in &proposals {
                black_box(checker.is_free(black_box(q)));
            }
            proposals.len() as u64
        });
        // Sampled motions as the planner judges them: towards a target
        // up to 0.3 rad away per joint, configurations 0.1 x the reach
        // apart for the tip.
        let resolution = 0.1 * robot.max_reach();
        let motions: Vec<(Vec<f64>, Vec<f64>, usize)> = configs
            .iter()
            .map(|q| {
                let b = rng.near(q, 0.3);
                let sweep = checker.motion_bounds(q, &b).last().copied().unwrap_or(0.0);
                let count = (sweep / resolution).ceil().clamp(1.0, 1e6) as usize;
                (q.clone(), b, count)
            })
            .collect();
        let judged: u64 = motions
            .iter()
            .map(|(a, b, count)| {
                checker.first_blocked_sample(a, b, *count).unwrap_or(*count) as u64
            })
            .sum();
        let sampled = rate(|| {
            if !run("sampled") {
                return 1;
            }
            for (a, b, count) in &motions {
                black_box(checker.first_blocked_sample(a, b, *count));
            }
            judged
        });
        planar_collision::take_box_tests();
        planar_collision::take_pair_evaluations();
        let mut steps = 0usize;
        let mut free_motions = 0usize;
        for w in configs.windows(2) {
            match checker.check_motion(&w[0], &w[1]) {
                planar_collision::MotionCheck::Free { steps: s } => {
                    steps += s;
                    free_motions += 1;
                }
                planar_collision::MotionCheck::Blocked { steps: s, .. } => steps += s,
            }
        }
        let m = (configs.len() - 1) as f64;
        eprintln!(
            "{name}: per check_motion: {:.1} steps, {:.1} box tests, {:.1} pair distances, {free_motions} of {m} free",
            steps as f64 / m,
            planar_collision::take_box_tests() as f64 / m,
            planar_collision::take_pair_evaluations() as f64 / m
        );
        let certified = rate(|| {
            if !run("motion") {
                return 1;
            }
            for w in configs.windows(2) {
                black_box(checker.check_motion(&w[0], &w[1]));
            }
            (configs.len() - 1) as u64
        });
        println!(
            "| {name} | {free:.0} | {walls_only:.0} | {mixed:.0} | {sampled:.0} ({:.1}) | {certified:.0} |",
            judged as f64 / motions.len() as f64
        );
    }
}
