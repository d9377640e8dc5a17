//! Forward kinematics and Jacobian of the 5-joint paper robot and the
//! 12-joint snake, on a fixed seeded set of joint vectors.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use planar_benches::robot;

fn fk(c: &mut Criterion) {
    let mut group = c.benchmark_group("fk");
    for name in ["paper-5dof", "snake-12"] {
        let robot = robot(name);
        let qs = robot.sample_seeded(7, 1024);
        group.throughput(Throughput::Elements(qs.len() as u64));
        group.bench_with_input(BenchmarkId::new("end_pose", name), &qs, |b, qs| {
            b.iter(|| {
                for q in qs {
                    black_box(robot.fk(black_box(q)));
                }
            });
        });
        let mut centres = Vec::with_capacity(robot.dof() + 1);
        group.bench_with_input(BenchmarkId::new("joint_centres", name), &qs, |b, qs| {
            b.iter(|| {
                for q in qs {
                    robot.joint_centres_into(black_box(q), &mut centres);
                    black_box(&centres);
                }
            });
        });
        group.bench_with_input(BenchmarkId::new("jacobian", name), &qs, |b, qs| {
            b.iter(|| {
                for q in qs {
                    black_box(robot.jacobian(black_box(q)));
                }
            });
        });
    }
    group.finish();
}

criterion_group!(benches, fk);
criterion_main!(benches);
