//! The quasi-static crossing of a vehicle: its static wheel loads moved
//! along their lanes, for the responses' static part and the amplification
//! factors' references,
//!
//! $$ S(X) = \frac{a^2}{D_x} \sum_{w:\, 0 < X - d_w < a} F_{w,\text{static}}\,
//!           δ_{D}^{(c_w)}\Big(\frac{X - d_w}{a}\Big) $$
//!
//! at each output point (and `Σ F δ_M` for the moment), over every front-axle
//! position `X` with a wheel on the deck. Each lane's lines are the point's
//! influence lines of eqs. (11)-(12) for a patch on that lane
//! ([`crate::bridge::static_lines`]). For one wheel the extreme is the
//! line's own, found where the lines are built; for several it is searched.

use crate::bridge::PointStaticLines;

/// The static lines of every output point on each lane, and which lane
/// each wheel runs on.
#[derive(Debug, Clone, Copy)]
pub struct WheelLines<'a> {
    /// `[lane][point]`.
    pub lines: &'a [Vec<PointStaticLines>],
    /// The lane of each wheel, as an index of `lines`.
    pub lane_of_wheel: &'a [usize],
}

/// A signed extreme of the quasi-static crossing and a bound on its error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticExtreme {
    /// The value of largest magnitude, sign kept.
    pub value: f64,
    /// The front axle's position there, over `a`.
    pub x: f64,
    /// A bound on its error: the lines' own and the search's.
    pub error: f64,
}

/// Front-axle positions sampled for a several-wheel static extreme.
const STATIC_SAMPLES: usize = 4000;

impl WheelLines<'_> {
    /// `(Σ F δ_D, Σ F δ_M)` at `point` with the wheels at `positions` (over
    /// `a`; those off the deck carry nothing) carrying `forces`.
    pub fn response(&self, point: usize, positions: &[f64], forces: &[f64]) -> (f64, f64) {
        let on: Vec<bool> = positions.iter().map(|&x| x > 0.0 && x < 1.0).collect();
        self.response_with(&on, point, positions, forces)
    }

    /// As [`Self::response`], with the wheels `on` the deck given.
    pub fn response_with(
        &self,
        on: &[bool],
        point: usize,
        positions: &[f64],
        forces: &[f64],
    ) -> (f64, f64) {
        let (mut d, mut m) = (0.0, 0.0);
        for (((&x, &f), &lane), &on) in positions.iter().zip(forces).zip(self.lane_of_wheel).zip(on)
        {
            if on {
                let x = x.clamp(0.0, 1.0);
                let (dd, dm) = self.lines[lane][point].lines.eval(x);
                d += f * dd;
                m += f * dm;
            }
        }
        (d, m)
    }

    /// `Σ |F| × (the lines' error bounds)` at `point`.
    pub fn response_error(&self, point: usize, forces: &[f64]) -> (f64, f64) {
        let (mut d, mut m) = (0.0, 0.0);
        for (&f, &lane) in forces.iter().zip(self.lane_of_wheel) {
            let lines = &self.lines[lane][point];
            d += f.abs() * lines.deflection_error;
            m += f.abs() * lines.moment_error;
        }
        (d, m)
    }

    /// The signed extremes `(S_D, S_M)` at `point` of the static loads
    /// `forces` at `behind` (over `a`) moved with the front axle. One wheel
    /// takes its line's extreme; several are sampled at [`STATIC_SAMPLES`]
    /// positions and at every wheel's breakpoints, then refined by
    /// golden-section search either side of the best sample.
    pub fn extremes(
        &self,
        point: usize,
        behind: &[f64],
        forces: &[f64],
    ) -> (StaticExtreme, StaticExtreme) {
        if let ([d], [f]) = (behind, forces) {
            let lines = &self.lines[self.lane_of_wheel[0]][point];
            let scaled = |e: &quasistatic::Extreme, error: f64| StaticExtreme {
                value: f * e.value,
                x: e.x0 + d,
                error: f.abs() * error,
            };
            return (
                scaled(&lines.deflection_extreme, lines.deflection_error),
                scaled(&lines.moment_extreme, lines.moment_error),
            );
        }
        let last = behind.iter().copied().fold(0.0, f64::max);
        let mut positions: Vec<f64> = (0..=STATIC_SAMPLES)
            .map(|k| (1.0 + last) * k as f64 / STATIC_SAMPLES as f64)
            .collect();
        for (&d, &lane) in behind.iter().zip(self.lane_of_wheel) {
            for b in self.lines[lane][point].lines.breakpoints() {
                positions.push(b + d);
            }
        }
        positions.sort_by(f64::total_cmp);
        let at = |x: f64, pick: usize| {
            let wheels: Vec<f64> = behind.iter().map(|d| x - d).collect();
            let (sd, sm) = self.response(point, &wheels, forces);
            if pick == 0 { sd } else { sm }
        };
        let (error_d, error_m) = self.response_error(point, forces);
        let search = |pick: usize, error: f64| {
            let values: Vec<f64> = positions.iter().map(|&x| at(x, pick)).collect();
            let best = (0..values.len())
                .max_by(|&i, &j| values[i].abs().total_cmp(&values[j].abs()))
                .expect("samples");
            let lo = positions[best.saturating_sub(1)];
            let hi = positions[(best + 1).min(positions.len() - 1)];
            let (x, _) = golden_section(|x| at(x, pick).abs(), lo, hi, positions[best]);
            let value = at(x, pick);
            let refined = if value.abs() >= values[best].abs() {
                (x, value)
            } else {
                (positions[best], values[best])
            };
            StaticExtreme {
                value: refined.1,
                x: refined.0,
                error: error + (refined.1.abs() - values[best].abs()).abs(),
            }
        };
        (search(0, error_d), search(1, error_m))
    }
}

/// The maximum of `f` on `[lo, hi]` by golden-section search from `start`.
fn golden_section(f: impl Fn(f64) -> f64, lo: f64, hi: f64, start: f64) -> (f64, f64) {
    const RATIO: f64 = 0.618_033_988_749_894_9;
    let (mut a, mut b) = (lo, hi);
    let mut best = (start, f(start));
    for _ in 0..80 {
        let c = b - RATIO * (b - a);
        let d = a + RATIO * (b - a);
        let (fc, fd) = (f(c), f(d));
        for (x, v) in [(c, fc), (d, fd)] {
            if v > best.1 {
                best = (x, v);
            }
        }
        if fc > fd {
            b = d
        } else {
            a = c
        }
        if b - a <= 1e-14 * (1.0 + b.abs()) {
            break;
        }
    }
    best
}
