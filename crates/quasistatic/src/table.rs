//! Influence lines tabulated for the time loop, and their static extremes.
//!
//! A line is `δ(x₀) = Σ R_m sin(mπx₀/a) + A S_p(x₀)` ([`crate::influence`]).
//! Between its breakpoints (where an argument of the closed form `S_p` wraps
//! past a multiple of `2π`, e.g. `x₀ = x ± e`) the line is smooth, so each
//! piece is tabulated with the line's value and slope on a uniform grid of
//! step `h` and read back by cubic Hermite interpolation. The error is at most
//! `h⁴/384 · max|δ|`, with `max|δ|` bounded by `Σ |R_m| (mπ)⁴` plus the
//! closed form's own bound (zero for moments, whose closed form is piecewise
//! cubic); the grid is chosen so that this bound meets the tolerance.

use crate::influence::InfluenceLine;

/// The largest grid the table will use.
pub const MAX_INTERVALS: usize = 1 << 16;

/// A tabulated influence line.
#[derive(Debug, Clone, PartialEq)]
pub struct InfluenceTable {
    /// Start of each piece in `x₀/a`, ascending, with `1` appended.
    piece_starts: Vec<f64>,
    /// Per piece: its step and the index of its first node.
    pieces: Vec<(f64, usize)>,
    /// `(δ, dδ/d(x₀/a))` at every node, piece after piece.
    nodes: Vec<(f64, f64)>,
    interpolation_error: f64,
}

impl InfluenceTable {
    /// Tabulates `line` so that the interpolation error bound is at most
    /// `tolerance` (absolute, in the coefficient's units), within
    /// [`MAX_INTERVALS`] intervals in all.
    pub fn new(line: &InfluenceLine, tolerance: f64) -> Self {
        let bound = line.fourth_derivative_bound();
        let step = if bound > 0.0 && tolerance > 0.0 {
            (384.0 * tolerance / bound).powf(0.25)
        } else {
            1.0
        }
        .clamp(1.0 / MAX_INTERVALS as f64, 1.0 / 16.0);
        let mut edges = vec![0.0];
        edges.extend(line.breakpoints());
        edges.push(1.0);
        let mut piece_starts = Vec::with_capacity(edges.len());
        let mut pieces = Vec::with_capacity(edges.len());
        let mut nodes = Vec::new();
        let mut worst_step = 0.0_f64;
        for piece in edges.windows(2) {
            let (lo, hi) = (piece[0], piece[1]);
            let intervals = (((hi - lo) / step).ceil() as usize).max(1);
            let h = (hi - lo) / intervals as f64;
            worst_step = worst_step.max(h);
            piece_starts.push(lo);
            pieces.push((h, nodes.len()));
            nodes.extend((0..=intervals).map(|i| {
                let x = if i == intervals {
                    hi
                } else {
                    lo + h * i as f64
                };
                line.value_and_slope(x)
            }));
        }
        piece_starts.push(1.0);
        Self {
            piece_starts,
            pieces,
            nodes,
            interpolation_error: bound * worst_step.powi(4) / 384.0,
        }
    }

    /// The coefficient with the load at `x₀/a` (clamped to `[0, 1]`).
    pub fn eval(&self, x0_over_a: f64) -> f64 {
        let x = x0_over_a.clamp(0.0, 1.0);
        let mut piece = 0;
        while piece + 1 < self.pieces.len() && x >= self.piece_starts[piece + 1] {
            piece += 1;
        }
        let (h, first) = self.pieces[piece];
        let lo = self.piece_starts[piece];
        let last_node = if piece + 1 < self.pieces.len() {
            self.pieces[piece + 1].1 - 1
        } else {
            self.nodes.len() - 1
        };
        let i = (((x - lo) / h) as usize).min(last_node - first - 1);
        let t = (x - lo - i as f64 * h) / h;
        let (y0, s0) = self.nodes[first + i];
        let (y1, s1) = self.nodes[first + i + 1];
        let t2 = t * t;
        let t3 = t2 * t;
        (2.0 * t3 - 3.0 * t2 + 1.0) * y0
            + (t3 - 2.0 * t2 + t) * h * s0
            + (-2.0 * t3 + 3.0 * t2) * y1
            + (t3 - t2) * h * s1
    }

    /// The bound on `|eval - line.eval|`.
    pub fn interpolation_error(&self) -> f64 {
        self.interpolation_error
    }

    /// Grid intervals used, over all pieces.
    pub fn intervals(&self) -> usize {
        self.nodes.len() - self.pieces.len()
    }
}

/// The static value of largest magnitude along the lane, sign kept.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extreme {
    /// The coefficient at the extreme (negative where the largest magnitude
    /// is a negative value, as at an unloaded edge).
    pub value: f64,
    /// The load position `x₀/a` where it occurs.
    pub x0: f64,
}

/// The extreme of `line` over `x₀/a ∈ [0, 1]`: see [`extreme_of`].
pub fn static_extreme(line: &InfluenceLine) -> Extreme {
    extreme_of(|x| line.eval(x))
}

/// The value of largest magnitude of `f` over `x ∈ [0, 1]`, sign kept: the
/// best of 512 samples, refined by golden-section search on `|f|` to `1e-12`.
pub fn extreme_of(f: impl Fn(f64) -> f64) -> Extreme {
    const SAMPLES: usize = 512;
    let magnitude = |x: f64| f(x).abs();
    let (mut best, mut best_value) = (0.0, magnitude(0.0));
    for i in 1..=SAMPLES {
        let x = i as f64 / SAMPLES as f64;
        let v = magnitude(x);
        if v > best_value {
            best = x;
            best_value = v;
        }
    }
    let h = 1.0 / SAMPLES as f64;
    let (mut lo, mut hi) = ((best - h).max(0.0), (best + h).min(1.0));
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let mut c = hi - ratio * (hi - lo);
    let mut d = lo + ratio * (hi - lo);
    let (mut fc, mut fd) = (magnitude(c), magnitude(d));
    while hi - lo > 1e-12 {
        if fc > fd {
            hi = d;
            d = c;
            fd = fc;
            c = hi - ratio * (hi - lo);
            fc = magnitude(c);
        } else {
            lo = c;
            c = d;
            fc = fd;
            d = lo + ratio * (hi - lo);
            fd = magnitude(d);
        }
    }
    let refined = 0.5 * (lo + hi);
    let x0 = if magnitude(refined) >= best_value {
        refined
    } else {
        best
    };
    Extreme { value: f(x0), x0 }
}
