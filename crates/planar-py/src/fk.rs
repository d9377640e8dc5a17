//! Forward kinematics of a batch of joint vectors, several rows at a time.
//!
//! `Robot::fk` of one row costs one `sin_cos` per joint, a call into the C
//! library that the compiler cannot vectorise. Here blocks of [`LANES`]
//! rows go through the chain together, with sine and cosine from the
//! fdlibm kernels (their minimax polynomials on [-pi/4, pi/4], after a
//! Cody-Waite reduction by pi/2 in two parts), straight-line code over the
//! block that the compiler vectorises. The results agree with
//! `Robot::fk` to a few units in the last place (tests/test_planar.py holds every
//! row of a batch to the one-row `Robot::fk` to 1e-12 of the reach). Angles beyond [`FAST_LIMIT`] radians (or not
//! finite) take the library's `sin_cos`, as does the whole block they are
//! in.

// The kernels' coefficients as fdlibm publishes them (more digits than a
// double holds; each rounds to the intended double).
#![allow(clippy::excessive_precision)]

use planar_kinematics::{JointKind, Robot};

/// Rows per block.
const LANES: usize = 8;

/// The largest |angle| (radians) the fast reduction takes: n * pi/2 with
/// n < 2^17 keeps n times the first part of pi/2 exact.
const FAST_LIMIT: f64 = 1.0e5;

// pi/2 in two parts (fdlibm's pio2_1, 33 bits, and pio2_1t, the rest).
const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
const PIO2_1: f64 = 1.570_796_326_734_125_61e0;
const PIO2_1T: f64 = 6.077_100_506_506_192_25e-11;
/// 1.5 * 2^52: adding and subtracting it rounds to an integer, whose low
/// bits the sum's mantissa holds.
const ROUNDER: f64 = 6_755_399_441_055_744.0;

const S1: f64 = -1.666_666_666_666_663_243_48e-1;
const S2: f64 = 8.333_333_333_322_489_461_24e-3;
const S3: f64 = -1.984_126_982_985_794_931_34e-4;
const S4: f64 = 2.755_731_370_707_006_767_89e-6;
const S5: f64 = -2.505_076_025_340_686_341_95e-8;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;
const C1: f64 = 4.166_666_666_666_660_190_37e-2;
const C2: f64 = -1.388_888_888_874_111_299_61e-3;
const C3: f64 = 2.480_158_728_947_672_941_78e-5;
const C4: f64 = -2.755_731_435_139_066_330_35e-7;
const C5: f64 = 2.087_572_321_298_174_827_90e-9;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

/// (sin x, cos x) for |x| <= FAST_LIMIT, branch-free.
#[inline(always)]
fn sin_cos_reduced(x: f64) -> (f64, f64) {
    // No mul_add: without FMA hardware (the baseline x86-64 of a wheel) it
    // is a call.
    let t = x * INV_PIO2 + ROUNDER;
    let quadrant = t.to_bits() & 3;
    let k = t - ROUNDER;
    let r = (x - k * PIO2_1) - k * PIO2_1T;
    let z = r * r;
    let v = z * r;
    let sr = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
    let s = r + v * (S1 + z * sr);
    let cr = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    let c = w + (((1.0 - w) - hz) + z * cr);
    // The quadrant's swap and signs as bit operations (SSE2 has them for
    // 64-bit lanes, not the comparisons a branch or select would need).
    let swap = 0u64.wrapping_sub(quadrant & 1);
    let (sb, cb) = (s.to_bits(), c.to_bits());
    let sin = (sb & !swap) | (cb & swap);
    let cos = (cb & !swap) | (sb & swap);
    let sin_sign = (quadrant & 2) << 62;
    let cos_sign = ((quadrant + 1) & 2) << 62;
    (
        f64::from_bits(sin ^ sin_sign),
        f64::from_bits(cos ^ cos_sign),
    )
}

/// One joint's part of the transform: theta from q (revolute) or fixed
/// (prismatic), h fixed (the link) or from q.
#[derive(Clone, Copy)]
enum Part {
    Revolute { link: f64 },
    Prismatic { angle: f64 },
}

/// The end poses [x, y, phi] (phi not wrapped) of the rows of `q` (row
/// major, `robot.dof()` values each), appended to `out`.
pub(crate) fn fk_rows(robot: &Robot, q: &[f64], out: &mut Vec<f64>) {
    let n = robot.dof();
    let parts: Vec<Part> = robot
        .joints()
        .iter()
        .map(|j| match j.kind() {
            JointKind::Revolute { link } => Part::Revolute { link },
            JointKind::Prismatic { angle } => Part::Prismatic { angle },
        })
        .collect();
    let base = robot.base();
    let mut blocks = q.chunks_exact(n * LANES);
    for block in blocks.by_ref() {
        let mut c = [base.angle; LANES];
        let mut x = [base.translation.x; LANES];
        let mut y = [base.translation.y; LANES];
        for (j, part) in parts.iter().enumerate() {
            let mut h = [0.0; LANES];
            for k in 0..LANES {
                let v = block[k * n + j];
                match *part {
                    Part::Revolute { link } => {
                        c[k] += v;
                        h[k] = link;
                    }
                    Part::Prismatic { angle } => {
                        c[k] += angle;
                        h[k] = v;
                    }
                }
            }
            let fast = c.iter().all(|a| a.abs() <= FAST_LIMIT);
            if fast {
                for k in 0..LANES {
                    let (s, co) = sin_cos_reduced(c[k]);
                    x[k] += h[k] * co;
                    y[k] += h[k] * s;
                }
            } else {
                for k in 0..LANES {
                    let (s, co) = c[k].sin_cos();
                    x[k] += h[k] * co;
                    y[k] += h[k] * s;
                }
            }
        }
        for k in 0..LANES {
            out.extend_from_slice(&[x[k], y[k], c[k]]);
        }
    }
    for row in blocks.remainder().chunks_exact(n) {
        let t = robot.fk(row);
        out.extend_from_slice(&[t.translation.x, t.translation.y, t.angle]);
    }
}
