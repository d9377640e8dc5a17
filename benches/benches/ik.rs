//! Inverse kinematics, side by side in one run: the full projection solver,
//! the paper's method alone, the DLS baseline, CCD and the `k` crate's
//! Jacobian solver, on the same seeded targets for every robot in
//! `configs/robots/` and both modes. Before timing, every solver's answers
//! are checked with FK.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use planar_benches::{Peer, Prepared, all_robots, targets};

/// Targets per benchmark iteration.
const TARGETS: usize = 200;

fn ik(c: &mut Criterion) {
    for robot in all_robots() {
        for pose in [true, false] {
            let mode = if pose { "pose" } else { "position" };
            let targets = targets(&robot, pose, TARGETS);
            let mut group = c.benchmark_group(format!("ik/{}/{mode}", robot.name()));
            group.throughput(Throughput::Elements(TARGETS as u64));
            group.sample_size(10);
            for peer in Peer::ALL {
                let prepared = Prepared::new(&robot, peer);
                // Answers first: every solved target is re-checked by FK.
                for t in &targets {
                    if let Some(q) = prepared.solve(t) {
                        assert!(prepared.verify(t, &q), "{} is wrong", peer.name());
                    }
                }
                group.bench_with_input(
                    BenchmarkId::new(peer.name(), TARGETS),
                    &targets,
                    |b, ts| {
                        b.iter(|| {
                            for t in ts {
                                black_box(prepared.solve(black_box(t)));
                            }
                        });
                    },
                );
            }
            group.finish();
        }
    }
}

criterion_group!(benches, ik);
criterion_main!(benches);
