#![allow(missing_docs, clippy::unwrap_used)]
//! The outside checkers' test, run on the configs robots and on random
//! robots: FK of uniform joint vectors, the intervals on exactly those rays,
//! a miss for every sample outside every interval, and every witness
//! re-checked by FK. Both methods, side by side:
//! `cargo run --release -p planar-workspace --example check [SAMPLES [RANDOM_ROBOTS]]`.

use planar_geometry::DVec2;
use planar_kinematics::{Robot, random_robot, seeded_rng};
use planar_workspace::{Interval, Workspace, WorkspaceMethod, WorkspaceOptions};

/// (misses, bad witnesses) of `samples` uniform joint vectors.
fn check(robot: &Robot, ws: &Workspace, samples: usize, seed: u64) -> (usize, usize) {
    let base = robot.base().translation;
    let (mut misses, mut bad) = (0, 0);
    for q in robot.sample_seeded(seed, samples) {
        let v = robot.fk(&q).translation - base;
        let (alpha, r) = (v.y.atan2(v.x), v.length());
        let intervals: Vec<Interval> = ws.ray(alpha);
        let u = DVec2::new(alpha.cos(), alpha.sin());
        for i in &intervals {
            for (ri, wq) in i.r.iter().zip(&i.witness) {
                let e = robot.fk(wq).translation;
                if !robot.within_limits(wq, 0.0) || e.distance(base + *ri * u) > 1e-6 {
                    bad += 1;
                }
            }
        }
        if !intervals
            .iter()
            .any(|i| r >= i.r[0] - 1e-6 && r <= i.r[1] + 1e-6)
        {
            misses += 1;
        }
    }
    (misses, bad)
}

fn main() {
    let samples: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(2000);
    let randoms: usize = std::env::args()
        .nth(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or(50);
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../configs/robots");
    let mut robots: Vec<Robot> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| Robot::load(e.unwrap().path()).unwrap())
        .collect();
    robots.sort_by(|a, b| a.name().cmp(b.name()));
    let mut rng = seeded_rng(4242);
    robots.extend((0..randoms).map(|_| random_robot(&mut rng, 2..=8).unwrap()));
    println!("robot | dof | exact? | misses exact | misses sampled | misses paper | bad witnesses");
    let mut totals = [0usize; 4];
    for (k, robot) in robots.iter().enumerate() {
        let exact = Workspace::new(robot, None, WorkspaceOptions::default());
        let sampled = Workspace::new(
            robot,
            None,
            WorkspaceOptions {
                method: WorkspaceMethod::Sampled,
                ..WorkspaceOptions::default()
            },
        );
        let paper = Workspace::new(
            robot,
            None,
            WorkspaceOptions {
                method: WorkspaceMethod::Paper,
                ..WorkspaceOptions::default()
            },
        );
        let (me, be) = check(robot, &exact, samples, 100 + k as u64);
        let (ms, bs) = check(robot, &sampled, samples, 100 + k as u64);
        let (mp, bp) = check(robot, &paper, samples, 100 + k as u64);
        totals[0] += me;
        totals[1] += ms;
        totals[2] += mp;
        totals[3] += be + bs + bp;
        if me + ms + be + bs + bp > 0 || k < 6 {
            println!(
                "{} #{k} | {} | {} | {me} | {ms} | {mp} | {}",
                robot.name(),
                robot.dof(),
                exact.is_exact(),
                be + bs + bp
            );
        }
    }
    println!(
        "total over {} robots x {samples} samples: misses exact {}, sampled {}, paper {}, bad witnesses {}",
        robots.len(),
        totals[0],
        totals[1],
        totals[2],
        totals[3]
    );
}
