//! Dense output: quintic Hermite interpolation across one step.
//!
//! From `q`, `q'` and `q''` at both ends of a step `[t₀, t₀ + h]`, with
//! `θ = (t - t₀)/h`,
//!
//! $$ q(θ) = H_0 q_0 + H_1 h q'_0 + H_2 h^2 q''_0 + H_3 q_1 + H_4 h q'_1 + H_5 h^2 q''_1, $$
//!
//! with the quintic Hermite basis `H_0 = 1 - 10θ³ + 15θ⁴ - 6θ⁵`,
//! `H_1 = θ - 6θ³ + 8θ⁴ - 3θ⁵`, `H_2 = (θ² - 3θ³ + 3θ⁴ - θ⁵)/2`,
//! `H_3 = 1 - H_0`, `H_4 = -4θ³ + 7θ⁴ - 3θ⁵`, `H_5 = (θ³ - 2θ⁴ + θ⁵)/2`.
//! The interpolation error is `O(h⁶)`, so the method's own order sets the
//! accuracy between steps (up to order 6).

/// The six basis values and their `θ`-derivatives at `θ`.
pub fn hermite_basis(theta: f64) -> ([f64; 6], [f64; 6]) {
    let t = theta;
    let t2 = t * t;
    let t3 = t2 * t;
    let t4 = t3 * t;
    let t5 = t4 * t;
    let h0 = 1.0 - 10.0 * t3 + 15.0 * t4 - 6.0 * t5;
    let h1 = t - 6.0 * t3 + 8.0 * t4 - 3.0 * t5;
    let h2 = 0.5 * (t2 - 3.0 * t3 + 3.0 * t4 - t5);
    let h4 = -4.0 * t3 + 7.0 * t4 - 3.0 * t5;
    let h5 = 0.5 * (t3 - 2.0 * t4 + t5);
    let d0 = -30.0 * t2 + 60.0 * t3 - 30.0 * t4;
    let d1 = 1.0 - 18.0 * t2 + 32.0 * t3 - 15.0 * t4;
    let d2 = 0.5 * (2.0 * t - 9.0 * t2 + 12.0 * t3 - 5.0 * t4);
    let d4 = -12.0 * t2 + 28.0 * t3 - 15.0 * t4;
    let d5 = 0.5 * (3.0 * t2 - 8.0 * t3 + 5.0 * t4);
    ([h0, h1, h2, 1.0 - h0, h4, h5], [d0, d1, d2, -d0, d4, d5])
}

/// One accepted step, as an observer sees it.
#[derive(Debug, Clone, Copy)]
pub struct Step<'a> {
    /// Start of the step.
    pub t0: f64,
    /// End of the step.
    pub t1: f64,
    /// `q` at `t0`.
    pub q0: &'a [f64],
    /// `q'` at `t0`.
    pub v0: &'a [f64],
    /// `q''` at `t0`.
    pub a0: &'a [f64],
    /// `q` at `t1`.
    pub q1: &'a [f64],
    /// `q'` at `t1`.
    pub v1: &'a [f64],
    /// `q''` at `t1`.
    pub a1: &'a [f64],
}

impl Step<'_> {
    /// The step size.
    pub fn h(&self) -> f64 {
        self.t1 - self.t0
    }

    /// `(q_i(t), q_i'(t))` of component `i` for `t` in the step.
    pub fn component(&self, i: usize, t: f64) -> (f64, f64) {
        let h = self.h();
        let (w, dw) = hermite_basis((t - self.t0) / h);
        let data = [
            self.q0[i],
            h * self.v0[i],
            h * h * self.a0[i],
            self.q1[i],
            h * self.v1[i],
            h * h * self.a1[i],
        ];
        let mut q = 0.0;
        let mut dq = 0.0;
        for k in 0..6 {
            q += w[k] * data[k];
            dq += dw[k] * data[k];
        }
        (q, dq / h)
    }

    /// `q(t)` of every component, for `t` in the step (cheaper than
    /// [`Self::interpolate`] when the velocities are not needed).
    pub fn interpolate_position(&self, t: f64, q: &mut [f64]) {
        let h = self.h();
        let (w, _) = hermite_basis((t - self.t0) / h);
        let (w1, w2, w4, w5) = (w[1] * h, w[2] * h * h, w[4] * h, w[5] * h * h);
        for (i, qi) in q.iter_mut().enumerate().take(self.q0.len()) {
            *qi = w[0] * self.q0[i]
                + w1 * self.v0[i]
                + w2 * self.a0[i]
                + w[3] * self.q1[i]
                + w4 * self.v1[i]
                + w5 * self.a1[i];
        }
    }

    /// `q(t)` and `q'(t)` of every component, for `t` in the step.
    pub fn interpolate(&self, t: f64, q: &mut [f64], v: &mut [f64]) {
        let h = self.h();
        let (w, dw) = hermite_basis((t - self.t0) / h);
        let (h1, h2) = (h, h * h);
        for i in 0..self.q0.len() {
            let data = [
                self.q0[i],
                h1 * self.v0[i],
                h2 * self.a0[i],
                self.q1[i],
                h1 * self.v1[i],
                h2 * self.a1[i],
            ];
            let (mut qi, mut dqi) = (0.0, 0.0);
            for k in 0..6 {
                qi += w[k] * data[k];
                dqi += dw[k] * data[k];
            }
            q[i] = qi;
            v[i] = dqi / h;
        }
    }
}
