//! The blended geometric path: straight pieces and quadratic Bezier blends
//! over their own parameters, grouped into sections between stops, with
//! the path parameter s (joint-space length) where each piece starts; the
//! blends' certification by the collision checker.

use planar_collision::{CollisionChecker, MotionOptions};

/// One piece of the path, over its own parameter u in [0, 1].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub(super) enum Piece {
    /// The straight motion from `a` to `b`.
    Line { a: Vec<f64>, b: Vec<f64> },
    /// The quadratic Bezier curve from `p0` to `p1` with control point `c`.
    Blend {
        p0: Vec<f64>,
        c: Vec<f64>,
        p1: Vec<f64>,
    },
}

/// The Euclidean distance of two joint vectors, exact in scale: where
/// the squares underflow (differences below about 1e-154) it is computed
/// from the differences divided by the largest, so distinct vectors are
/// never at distance 0.
pub(super) fn distance(a: &[f64], b: &[f64]) -> f64 {
    let sum = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>();
    if sum.is_normal() {
        return sum.sqrt();
    }
    let largest = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    if largest == 0.0 || !largest.is_finite() {
        return largest;
    }
    let scaled = a
        .iter()
        .zip(b)
        .map(|(x, y)| ((x - y) / largest).powi(2))
        .sum::<f64>();
    largest * scaled.sqrt()
}

impl Piece {
    /// The length the global parameter s spends on the piece.
    pub(super) fn length(&self) -> f64 {
        match self {
            Piece::Line { a, b } => distance(a, b),
            Piece::Blend { p0, c, p1 } => distance(p0, c) + distance(c, p1),
        }
    }

    /// q, dq/du and d2q/du2 at u.
    pub(super) fn eval(&self, u: f64, q: &mut [f64], d1: &mut [f64], d2: &mut [f64]) {
        match self {
            Piece::Line { a, b } => {
                for i in 0..a.len() {
                    q[i] = a[i] + u * (b[i] - a[i]);
                    d1[i] = b[i] - a[i];
                    d2[i] = 0.0;
                }
            }
            Piece::Blend { p0, c, p1 } => {
                let w = 1.0 - u;
                for i in 0..p0.len() {
                    // A joint that stays still stays exactly still (the
                    // weights sum to 1 only up to rounding).
                    q[i] = if p0[i] == c[i] && c[i] == p1[i] {
                        c[i]
                    } else {
                        w * w * p0[i] + 2.0 * u * w * c[i] + u * u * p1[i]
                    };
                    d1[i] = 2.0 * w * (c[i] - p0[i]) + 2.0 * u * (p1[i] - c[i]);
                    d2[i] = 2.0 * (p0[i] - 2.0 * c[i] + p1[i]);
                }
            }
        }
    }
}

/// A section of the path between two stops: pieces joined with continuous
/// tangents, and where each starts in s.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(super) struct Section {
    pub(super) pieces: Vec<Piece>,
    /// s at the start of each piece, and the total at the end.
    pub(super) starts: Vec<f64>,
}

impl Section {
    pub(super) fn new(pieces: Vec<Piece>) -> Section {
        let mut starts = vec![0.0];
        for p in &pieces {
            let last = starts.last().copied().unwrap_or(0.0);
            starts.push(last + p.length());
        }
        Section { pieces, starts }
    }

    /// The section's first configuration, exactly.
    pub(super) fn start(&self) -> Option<&[f64]> {
        match self.pieces.first()? {
            Piece::Line { a, .. } => Some(a),
            Piece::Blend { p0, .. } => Some(p0),
        }
    }

    /// The section's last configuration, exactly.
    pub(super) fn end(&self) -> Option<&[f64]> {
        match self.pieces.last()? {
            Piece::Line { b, .. } => Some(b),
            Piece::Blend { p1, .. } => Some(p1),
        }
    }

    /// The piece holding s (the last one at the very end) and its u.
    pub(super) fn locate(&self, s: f64) -> (usize, f64) {
        let k = self
            .starts
            .partition_point(|&x| x <= s)
            .saturating_sub(1)
            .min(self.pieces.len() - 1);
        let len = self.starts[k + 1] - self.starts[k];
        let u = if len > 0.0 {
            ((s - self.starts[k]) / len).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (k, u)
    }

    /// q(s), q'(s), q''(s) of piece `k` at its parameter `u`.
    pub(super) fn eval_at(&self, k: usize, u: f64, q: &mut [f64], d1: &mut [f64], d2: &mut [f64]) {
        self.pieces[k].eval(u, q, d1, d2);
        let len = self.starts[k + 1] - self.starts[k];
        if len > 0.0 {
            d1.iter_mut().for_each(|x| *x /= len);
            let len2 = len * len;
            if len2.is_normal() {
                d2.iter_mut().for_each(|x| *x /= len2);
            } else {
                // A piece shorter than about 1e-154: its square underflows.
                d2.iter_mut().for_each(|x| *x = *x / len / len);
            }
        }
    }
}

/// The blended path of `vertices` with blend sizes `d` (one per interior
/// vertex, 0 for a corner), as sections between the corners, each with the
/// interior vertex (0-based) of each of its blends.
pub(super) fn sections_of(vertices: &[Vec<f64>], d: &[f64]) -> Vec<(Section, Vec<Option<usize>>)> {
    let mut sections = Vec::new();
    let mut pieces: Vec<Piece> = Vec::new();
    let mut owners: Vec<Option<usize>> = Vec::new();
    let mut from = vertices[0].clone();
    for k in 1..vertices.len() {
        let v = &vertices[k];
        if k + 1 == vertices.len() {
            if distance(&from, v) > 0.0 {
                pieces.push(Piece::Line {
                    a: from.clone(),
                    b: v.clone(),
                });
                owners.push(None);
            }
            break;
        }
        let prev = &vertices[k - 1];
        let next = &vertices[k + 1];
        let dk = d[k - 1];
        if dk <= 0.0 {
            if distance(&from, v) > 0.0 {
                pieces.push(Piece::Line {
                    a: from.clone(),
                    b: v.clone(),
                });
                owners.push(None);
            }
            if !pieces.is_empty() {
                sections.push((
                    Section::new(std::mem::take(&mut pieces)),
                    std::mem::take(&mut owners),
                ));
            }
            from = v.clone();
            continue;
        }
        let (li, lo) = (distance(prev, v), distance(v, next));
        let p0: Vec<f64> = v
            .iter()
            .zip(prev)
            .map(|(a, b)| a + (b - a) * dk / li)
            .collect();
        let p1: Vec<f64> = v
            .iter()
            .zip(next)
            .map(|(a, b)| a + (b - a) * dk / lo)
            .collect();
        if distance(&from, &p0) > 0.0 {
            pieces.push(Piece::Line {
                a: from.clone(),
                b: p0.clone(),
            });
            owners.push(None);
        }
        pieces.push(Piece::Blend {
            p0,
            c: v.clone(),
            p1: p1.clone(),
        });
        owners.push(Some(k - 1));
        from = p1;
    }
    if !pieces.is_empty() {
        sections.push((Section::new(pieces), owners));
    }
    sections
}

/// Whether the blend at an interior vertex is certified free.
pub(super) fn blend_free(checker: &CollisionChecker, p0: &[f64], c: &[f64], p1: &[f64]) -> bool {
    let speed: Vec<f64> = (0..c.len())
        .map(|i| 2.0 * (c[i] - p0[i]).abs().max((p1[i] - c[i]).abs()))
        .collect();
    let largest: Vec<f64> = (0..c.len())
        .map(|i| p0[i].abs().max(c[i].abs()).max(p1[i].abs()))
        .collect();
    let piece = Piece::Blend {
        p0: p0.to_vec(),
        c: c.to_vec(),
        p1: p1.to_vec(),
    };
    let n = c.len();
    let at = |u: f64, q: &mut [f64]| {
        let (mut d1, mut d2) = (vec![0.0; n], vec![0.0; n]);
        piece.eval(u, q, &mut d1, &mut d2);
    };
    checker
        .check_curve(&at, &speed, &largest, &MotionOptions::default())
        .is_free()
}

/// The blend point of vertex k (interior, 1-based index into vertices)
/// with size `dk`: (p0, p1).
pub(super) fn blend_ends(vertices: &[Vec<f64>], k: usize, dk: f64) -> (Vec<f64>, Vec<f64>) {
    let (prev, v, next) = (&vertices[k - 1], &vertices[k], &vertices[k + 1]);
    let (li, lo) = (distance(prev, v), distance(v, next));
    let p0 = v
        .iter()
        .zip(prev)
        .map(|(a, b)| a + (b - a) * dk / li)
        .collect();
    let p1 = v
        .iter()
        .zip(next)
        .map(|(a, b)| a + (b - a) * dk / lo)
        .collect();
    (p0, p1)
}
