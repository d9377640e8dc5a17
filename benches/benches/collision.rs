//! Collision checks of the paper robot and the 12-joint snake against
//! scenes of 1, 10 and 100 obstacles (up to 1,000 edges): configuration
//! checks and certified motion checks, the bounding-volume broad phase
//! beside brute force in the same group (after checking they agree).
//!
//! The scenes are those of `planar_benches::collision` (the paper scene, and
//! generated star polygons); `docs/benchmarks.md` has the same comparison
//! as a table.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use planar_benches::collision::{COUNTS, checker, samples};
use planar_collision::BroadPhase;

fn configuration(c: &mut Criterion) {
    for name in ["paper-5dof", "snake-12"] {
        let mut group = c.benchmark_group(format!("collision_config/{name}"));
        for count in COUNTS {
            let bvh = checker(name, count);
            let brute = bvh.clone().with_broad_phase(BroadPhase::BruteForce);
            let (qs, _) = samples(&bvh);
            for q in &qs {
                assert_eq!(bvh.check(q), brute.check(q), "the broad phase agrees");
            }
            group.throughput(Throughput::Elements(qs.len() as u64));
            let edges = bvh.edge_count();
            for (label, ch) in [("bvh", &bvh), ("brute_force", &brute)] {
                group.bench_with_input(
                    BenchmarkId::new(label, format!("{count}x{edges}")),
                    &qs,
                    |b, qs| {
                        b.iter(|| {
                            for q in qs {
                                black_box(ch.is_free(black_box(q)));
                            }
                        });
                    },
                );
            }
        }
        group.finish();
    }
}

fn motion(c: &mut Criterion) {
    for name in ["paper-5dof", "snake-12"] {
        let mut group = c.benchmark_group(format!("collision_motion/{name}"));
        for count in COUNTS {
            let bvh = checker(name, count);
            let brute = bvh.clone().with_broad_phase(BroadPhase::BruteForce);
            let (_, pairs) = samples(&bvh);
            for (qa, qb) in &pairs {
                assert_eq!(
                    bvh.check_motion(qa, qb),
                    brute.check_motion(qa, qb),
                    "the broad phase agrees"
                );
            }
            group.throughput(Throughput::Elements(pairs.len() as u64));
            let edges = bvh.edge_count();
            for (label, ch) in [("bvh", &bvh), ("brute_force", &brute)] {
                group.bench_with_input(
                    BenchmarkId::new(label, format!("{count}x{edges}")),
                    &pairs,
                    |b, pairs| {
                        b.iter(|| {
                            for (qa, qb) in pairs {
                                black_box(ch.check_motion(black_box(qa), black_box(qb)));
                            }
                        });
                    },
                );
            }
        }
        group.finish();
    }
}

criterion_group!(benches, configuration, motion);
criterion_main!(benches);
