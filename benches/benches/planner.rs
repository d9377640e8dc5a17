//! Planning times: the paper's method, the full planner and grid A* on the
//! scenes of `configs/scenes/` where they succeed (one seed per
//! iteration, cycling), and beside them openrr's `rrt` crate (dual
//! RRT-Connect) given the same collision checker and goal configuration.
//! `docs/benchmarks.md` has the success rates, percentiles and path
//! lengths over 20 seeds. `timing/*` times what smoothing and timing add to
//! a plan: the rest-to-rest law of before beside the certified blends and
//! TOPP-RA, along the same path (the plan's, seed 1).

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use planar_benches::planner::{
    ASTAR_MAX_JOINTS, options, peer_goal, peer_plan, scene, scene_paths,
};
use planar_planner::{Method, Planner, Timing, TrajectoryOptions, timing, trajectory};

fn planner(c: &mut Criterion) {
    for path in scene_paths() {
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let scene = std::sync::Arc::new(scene(&path));
        let mut group = c.benchmark_group(format!("plan/{name}"));
        group.sample_size(10);
        for method in [Method::Paper, Method::Full, Method::AStar] {
            if method == Method::AStar && scene.robot().dof() > ASTAR_MAX_JOINTS {
                continue;
            }
            // Only what succeeds on seed 0 is timed.
            if Planner::new(std::sync::Arc::clone(&scene), options(method, 0))
                .plan()
                .is_err()
            {
                continue;
            }
            let mut seed = 0u64;
            group.bench_function(BenchmarkId::new(method.name(), &name), |b| {
                b.iter(|| {
                    seed = (seed + 1) % 20;
                    black_box(
                        Planner::new(std::sync::Arc::clone(&scene), options(method, seed))
                            .plan()
                            .is_ok(),
                    )
                });
            });
        }
        if let Some(goal) = peer_goal(&scene)
            && peer_plan(&scene, &goal, 0).is_some()
        {
            let mut seed = 0u64;
            group.bench_function(BenchmarkId::new("rrt-crate", &name), |b| {
                b.iter(|| {
                    seed = (seed + 1) % 20;
                    black_box(peer_plan(&scene, &goal, seed).is_some())
                });
            });
        }
        group.finish();
    }
}

fn smoothing(c: &mut Criterion) {
    for path in scene_paths() {
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let scene = scene(&path);
        let Ok(plan) = Planner::new(scene.clone(), options(Method::Full, 1)).plan() else {
            continue;
        };
        let mut group = c.benchmark_group(format!("timing/{name}"));
        group.sample_size(20);
        let robot = scene.robot();
        group.bench_function(BenchmarkId::new("rest-to-rest", &name), |b| {
            b.iter(|| {
                black_box(timing::parameterise(robot, &plan.path, &Timing::default()).is_ok())
            });
        });
        group.bench_function(BenchmarkId::new("smooth+topp-ra", &name), |b| {
            b.iter(|| {
                black_box(
                    trajectory::smooth_trajectory(
                        scene.checker(),
                        robot,
                        &plan.path,
                        &Timing::default(),
                        &TrajectoryOptions::default(),
                    )
                    .is_ok(),
                )
            });
        });
        group.finish();
    }
}

criterion_group!(benches, planner, smoothing);
criterion_main!(benches);
