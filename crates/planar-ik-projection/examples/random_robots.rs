#![allow(missing_docs, clippy::unwrap_used)]
//! Success rates on random robots (2 to 12 joints, revolute and prismatic,
//! tight and asymmetric limits, zero-length links, offset bases), the way
//! outside checkers test: FK of uniform within-limit joint vectors, every
//! answer re-checked by FK:
//! `cargo run --release -p planar-ik-projection --example random_robots [ROBOTS [TARGETS]]`.

use planar_geometry::wrap_angle;
use planar_ik_projection::{Outcome, Solver, Target};
use planar_kinematics::{random_robot, seeded_rng};

fn main() {
    let robots: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(200);
    let count: usize = std::env::args()
        .nth(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1000);
    let mut rng = seeded_rng(2026);
    for pose in [true, false] {
        let (mut total, mut ok, mut failed, mut unreachable) = (0usize, 0usize, 0usize, 0usize);
        let mut worst = (1.0f64, String::new());
        for r in 0..robots {
            let robot = random_robot(&mut rng, 2..=12).unwrap();
            let solver = Solver::new(&robot);
            let mut robot_ok = 0;
            for q in robot.sample_seeded(r as u64, count) {
                let end = robot.fk(&q);
                let target = if pose {
                    Target::Pose {
                        position: end.translation,
                        phi: end.angle,
                    }
                } else {
                    Target::Position(end.translation)
                };
                total += 1;
                match solver.solve(&target) {
                    Outcome::Solved(s) => {
                        let got = robot.fk(&s.q);
                        assert!(robot.within_limits(&s.q, 0.0));
                        assert!(got.translation.distance(end.translation) <= 1e-6);
                        if pose {
                            assert!(wrap_angle(got.angle - end.angle).abs() <= 1e-8);
                        }
                        ok += 1;
                        robot_ok += 1;
                    }
                    Outcome::Unreachable(why) => {
                        unreachable += 1;
                        eprintln!("WRONG unreachable ({why}) robot {robot:?} q {q:?}");
                    }
                    Outcome::Failed => {
                        failed += 1;
                        if std::env::var_os("SHOW_FAILED").is_some() {
                            let kinds: String = robot
                                .joints()
                                .iter()
                                .map(|j| match (j.is_revolute(), j.max_h() == 0.0) {
                                    (true, true) => '0',
                                    (true, false) => 'R',
                                    (false, _) => 'P',
                                })
                                .collect();
                            eprintln!(
                                "failed: robot {r} {kinds} widths {:?}",
                                robot
                                    .joints()
                                    .iter()
                                    .map(|j| (j.file_limits()[1] - j.file_limits()[0]).round())
                                    .collect::<Vec<_>>()
                            );
                        }
                    }
                }
            }
            let rate = robot_ok as f64 / count as f64;
            if rate < worst.0 {
                worst = (
                    rate,
                    format!(
                        "robot {r}: {} joints {:?}",
                        robot.dof(),
                        robot
                            .joints()
                            .iter()
                            .map(|j| (j.is_revolute(), j.max_h(), j.file_limits()))
                            .collect::<Vec<_>>()
                    ),
                );
            }
        }
        println!(
            "{}: {robots} robots x {count} targets: ok {:.4}%  failed {failed}  unreachable {unreachable}  worst {:.2}% ({})",
            if pose { "pose" } else { "position" },
            100.0 * ok as f64 / total as f64,
            100.0 * worst.0,
            worst.1
        );
    }
}
