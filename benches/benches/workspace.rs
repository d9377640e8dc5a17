//! The polar workspace: 360 rays per robot in configs/robots by the exact
//! method, and for the paper robot the sampled search and the paper's
//! method alone in the same group, beside the Monte Carlo baseline given
//! as many samples as the exact method's time allows (see
//! `docs/benchmarks.md` for the errors).

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use planar_benches::workspace::{monte_carlo_bounds, rays, workspace};
use planar_workspace::WorkspaceMethod;

fn rays_360(c: &mut Criterion) {
    let mut group = c.benchmark_group("workspace_360_rays");
    group.sample_size(10);
    for robot in planar_benches::all_robots() {
        let ws = workspace(&robot, WorkspaceMethod::Exact);
        group.bench_function(BenchmarkId::new("exact", robot.name()), |b| {
            b.iter(|| black_box(rays(&ws)));
        });
        if robot.name() == "paper-5dof" {
            for method in [WorkspaceMethod::Sampled, WorkspaceMethod::Paper] {
                let ws = workspace(&robot, method);
                group.bench_function(
                    BenchmarkId::new(format!("{method:?}").to_lowercase(), robot.name()),
                    |b| b.iter(|| black_box(rays(&ws))),
                );
            }
            group.bench_function(BenchmarkId::new("monte_carlo_100k", robot.name()), |b| {
                b.iter(|| black_box(monte_carlo_bounds(&robot, 100_000)));
            });
        }
    }
    group.finish();
}

criterion_group!(benches, rays_360);
criterion_main!(benches);
