//! Influence lines tabulated for the time loop, and their static extremes.
//!
//! A line is `δ(x₀) = Σ R_m sin(mπx₀/a) + A S_p(x₀)` ([`crate::influence`]).
//! The closed form `S_p` is a few polynomials and is evaluated exactly; the
//! smooth remainder is tabulated with its slope on a uniform grid of step `h`
//! (in `x₀/a`) and read back by cubic Hermite interpolation, whose error is at
//! most `h⁴/384 · max|R''''|` with `max|R''''| <= Σ |R_m| (mπ)⁴`. The grid is
//! chosen so that this bound meets the series tolerance.

use crate::influence::InfluenceLine;

/// The largest grid the table will use.
pub const MAX_INTERVALS: usize = 1 << 16;

/// A tabulated influence line.
#[derive(Debug, Clone, PartialEq)]
pub struct InfluenceTable {
    line: InfluenceLine,
    /// `(R, dR/d(x₀/a))` at `x₀/a = i h`.
    nodes: Vec<(f64, f64)>,
    step: f64,
    interpolation_error: f64,
}

impl InfluenceTable {
    /// Tabulates `line` so that the interpolation error bound is at most
    /// `tolerance` (absolute, in the coefficient's units), within
    /// [`MAX_INTERVALS`].
    pub fn new(line: &InfluenceLine, tolerance: f64) -> Self {
        let bound = line.fourth_derivative_bound();
        let wanted = if bound > 0.0 && tolerance > 0.0 {
            (bound / (384.0 * tolerance)).powf(0.25).ceil()
        } else {
            1.0
        };
        let intervals = (wanted as usize).clamp(16, MAX_INTERVALS);
        let step = 1.0 / intervals as f64;
        let nodes = (0..=intervals)
            .map(|i| line.remainder_and_slope(i as f64 * step))
            .collect();
        Self {
            line: line.clone(),
            nodes,
            step,
            interpolation_error: bound * step.powi(4) / 384.0,
        }
    }

    /// The coefficient with the load at `x₀/a` (clamped to `[0, 1]`).
    pub fn eval(&self, x0_over_a: f64) -> f64 {
        let x = x0_over_a.clamp(0.0, 1.0);
        let last = self.nodes.len() - 2;
        let i = ((x / self.step) as usize).min(last);
        let t = (x - i as f64 * self.step) / self.step;
        let (y0, s0) = self.nodes[i];
        let (y1, s1) = self.nodes[i + 1];
        let h = self.step;
        let t2 = t * t;
        let t3 = t2 * t;
        let remainder = (2.0 * t3 - 3.0 * t2 + 1.0) * y0
            + (t3 - 2.0 * t2 + t) * h * s0
            + (-2.0 * t3 + 3.0 * t2) * y1
            + (t3 - t2) * h * s1;
        remainder + self.line.closed_form(x)
    }

    /// The bound on `|eval - line.eval|`.
    pub fn interpolation_error(&self) -> f64 {
        self.interpolation_error
    }

    /// Grid intervals used.
    pub fn intervals(&self) -> usize {
        self.nodes.len() - 1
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
