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

/// Box targets per benchmark iteration.
const BOX: usize = 100;

/// Box targets (issue 21), the full solver beside itself without the
/// boundary-curve decision (`IkOptions::boundary_proofs` off: the search
/// and the fallback spend their budgets on the targets it proves out of
/// reach), on the robots whose box targets were often `failed`.
fn ik_box(c: &mut Criterion) {
    use planar_ik_projection::{IkOptions, Solver};
    for name in ["paper-5dof", "mixed-rprpr", "redundant-7r", "snake-12"] {
        let robot = planar_benches::robot(name);
        for pose in [true, false] {
            let mode = if pose { "pose" } else { "position" };
            let targets = planar_benches::box_targets::box_targets(&robot, pose, BOX, 21);
            let mut group = c.benchmark_group(format!("ik_box/{name}/{mode}"));
            group.throughput(Throughput::Elements(BOX as u64));
            group.sample_size(10);
            for (label, proofs) in [("ours", true), ("ours-without-curves", false)] {
                let solver = Solver::with_options(
                    &robot,
                    IkOptions {
                        boundary_proofs: proofs,
                        ..IkOptions::default()
                    },
                );
                solver.prepare_proofs();
                group.bench_with_input(BenchmarkId::new(label, BOX), &targets, |b, ts| {
                    b.iter(|| {
                        for t in ts {
                            black_box(solver.solve(black_box(t)));
                        }
                    });
                });
            }
            group.finish();
        }
    }
}

criterion_group!(benches, ik, ik_box);
criterion_main!(benches);
