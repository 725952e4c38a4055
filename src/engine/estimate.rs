//! The error estimate of a run's peaks, from a companion more accurate than
//! it, and the scale each error is judged on.
//!
//! **The estimate.** The run at the step `h` and its companion (RKN6(4)6FM
//! at `h`, or RKN4 at `h/2` when something is damped, or for the adaptive
//! pair a sixteenth of the tolerance; [`super::plan`]) each follow every
//! quantity's extremes, refined on their own dense output
//! ([`super::peaks`]). Each peak's estimate is `S |P_run − P_companion|`,
//! `S` = [`SAFETY`]: the difference is the run's error less the
//! companion's, and the companion's is at most a sixteenth of the run's in
//! RKN4's asymptotic range and still smaller outside it, so the multiple
//! covers the run's error while the companion's is well below it. To it
//! are added the static lines' error bounds; an
//! estimate is never below [`RESOLUTION`] of its scale, nor below an
//! adaptive pair's tolerance of it.
//!
//! **Over a window, for the exponential step.** Its steps are long beside
//! a random road's content, whose interpolation error adds up over the
//! crossing like a random walk: the run's error `e(t)` near a peak
//! oscillates with the bridge, and one instant of it can be small by
//! chance while the run and companion differ little there (over 300
//! random crossings, two peaks were off by 2.4 and 3.3 times their
//! estimates). So the difference is also taken as the largest
//! `|run(t) − companion(t)|` within half the lowest mode's period
//! ([`window`]) of the peak: the amplitude of `e`, not one phase of it.
//!
//! **The scale.** A force (the total over the weight, an axle's over its
//! static load) is judged against `max(|value|, 1)`: the static load. A
//! point's deflection or moment, and the amplification factor made from it,
//! against `max(|value|, |S_i|, 0.1 max_k |S_k|)`, with `S_i` that point's
//! static extreme of its kind and the largest over the points beside it, so
//! that a free-vibration extreme at an unloaded edge, tiny beside the
//! bridge's response, is not held to a precision no amplification factor
//! needs (`docs/model.md` §8). The run's `error_estimate` is the largest
//! estimate over its scale.

use super::contact::{Flight, compare};
use super::crossing::{Crossing, PassPeaks, SCALE_SHARE};
use super::side_name;

/// The finest relative error the step-halving comparison claims: where the
/// run and its companion agree closer than this, their errors need not
/// shrink in step with `h⁴` (two rival peaks, errors of both signs), so a
/// smaller difference is not evidence of a smaller error.
pub const RESOLUTION: f64 = 1e-6;
/// The estimate's multiple of the difference between the run and its
/// companion: 2 covers the run's error while the companion's is below half
/// of it; 3 leaves room for the companion's sampling and rival peaks (1000
/// random crossings at 2 fell short of the run's own error by up to 1.49).
pub const SAFETY: f64 = 3.0;

/// Half the lowest retained mode's period, s: the window of the
/// exponential step's difference ([module docs](self)).
pub fn window(crossing: &Crossing) -> f64 {
    let lowest = crossing
        .system
        .p2
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    if lowest.is_finite() && lowest > 0.0 {
        std::f64::consts::PI / lowest.sqrt()
    } else {
        0.0
    }
}

/// The largest `|run − companion|` of quantity `k` at the run's samples in
/// `[t0, t1]`, the companion's history linear between its own samples
/// (which hold the run's: its sub-steps halve them), after a jump where a
/// time is sampled twice; 0 without histories.
fn largest_difference(
    run: &PassPeaks,
    companion: &PassPeaks,
    k: usize,
    (t0, t1): (f64, f64),
) -> f64 {
    let (ours, theirs) = (&run.history, &companion.history);
    if ours.t.is_empty() || theirs.t.is_empty() {
        return 0.0;
    }
    let count = ours.values.len() / ours.t.len();
    let first = ours.t.partition_point(|&t| t < t0);
    let mut largest = 0.0_f64;
    for (s, &t) in ours.t.iter().enumerate().skip(first) {
        if t > t1 {
            break;
        }
        if ours.t.get(s + 1) == Some(&t) {
            // Before a jump: the companion's history reads the later of
            // its two samples there, so only the later one is compared.
            continue;
        }
        let value = ours.values[s * count + k];
        let other = theirs.value_at(k, count, t);
        let difference = (value - other).abs();
        if difference.is_finite() {
            largest = largest.max(difference);
        }
    }
    largest
}

/// The run's errors, judged.
#[derive(Debug, Clone)]
pub struct Estimate {
    /// Each quantity's estimated error, in its own units.
    pub errors: Vec<f64>,
    /// Each quantity's scale ([module docs](self)).
    pub scales: Vec<f64>,
    /// The run's flights, each with the estimated error of its times, s.
    pub flights: Vec<(Flight, f64)>,
    /// The longest graze the companion resolved and the run did not, s,
    /// times [`SAFETY`]: the run's flights are uncertain by it.
    pub missed_graze: f64,
    /// A wheel whose flights differ in number between the run and its
    /// companion: the wheel, and both counts.
    pub flights_differ: Option<(usize, usize, usize)>,
    /// The largest estimate over its scale (flights' positions included,
    /// over the span).
    pub relative: f64,
    /// Which peak has it.
    pub worst: String,
}

impl Estimate {
    /// The estimate of `run` against its `companion`, never below `floor`
    /// of a scale (at least [`RESOLUTION`]; an adaptive pair's tolerance,
    /// below which its global error no longer falls steadily with the
    /// tolerance, so that a companion's difference is no measure of it).
    pub fn new(crossing: &Crossing, run: &PassPeaks, companion: &PassPeaks, floor: f64) -> Self {
        let floor = floor.max(RESOLUTION);
        let scales = scales(crossing, &run.maxima);
        let statics = statics_errors(crossing, &run.maxima);
        let windowed = crossing.plan.integrator == crate::config::Integrator::Exponential;
        let half_width = window(crossing);
        let errors: Vec<f64> = (0..scales.len())
            .map(|k| {
                let (c, f) = (&run.maxima[k], &companion.maxima[k]);
                let mut difference = (c.value - f.value).abs();
                if windowed && difference.is_finite() {
                    let around = (c.t - half_width, c.t + half_width);
                    difference = difference.max(largest_difference(run, companion, k, around));
                }
                if !difference.is_finite() && c.value == f.value {
                    // Never sampled in either (an axle that never reaches the deck).
                    return 0.0;
                }
                if difference.is_finite() {
                    (SAFETY * difference).max(floor * scales[k]) + statics[k]
                } else {
                    f64::INFINITY
                }
            })
            .collect();
        let wheels = crossing.system.wheels.len();
        let comparison = compare(&run.flights, &companion.flights, wheels);
        let flights = run
            .flights
            .iter()
            .copied()
            .zip(comparison.errors.iter().map(|e| SAFETY * e))
            .collect();
        let mut estimate = Self {
            errors,
            scales,
            flights,
            missed_graze: SAFETY * comparison.missed,
            flights_differ: comparison.counts_differ,
            relative: 0.0,
            worst: String::new(),
        };
        estimate.judge(crossing, &run.maxima);
        estimate
    }

    /// The largest relative estimate and its peak.
    fn judge(&mut self, crossing: &Crossing, maxima: &[super::peaks::Maximum]) {
        let layout = crossing.layout();
        let (mut worst, mut largest) = (0, 0.0);
        for (k, ((e, m), s)) in self.errors.iter().zip(maxima).zip(&self.scales).enumerate() {
            let relative = e / s;
            // A peak or estimate that is not a finite number has no finite
            // relative estimate: the run is refined or exits 3.
            let sampled = m.value.is_finite() || *e == 0.0;
            let relative = if sampled && relative.is_finite() {
                relative
            } else {
                f64::INFINITY
            };
            if relative > largest {
                (worst, largest) = (k, relative);
            }
        }
        self.worst = layout.describe(worst, &crossing.deck.points);
        let per_span = crossing.system.speed / crossing.system.span;
        for (i, (flight, error)) in self.flights.iter().enumerate() {
            let x_error = error * per_span;
            if x_error > largest || x_error.is_nan() {
                largest = x_error;
                let wheel = &crossing.system.wheels[flight.wheel];
                self.worst = format!(
                    "where flight {i} (the {} wheel of axle {}) starts or ends (x/a)",
                    side_name(wheel.side),
                    wheel.axle
                );
            }
        }
        let missed = self.missed_graze * per_span;
        if missed > largest {
            largest = missed;
            self.worst = "a graze of a wheel only the companion resolved (x/a)".into();
        }
        self.relative = if largest.is_nan() {
            f64::INFINITY
        } else {
            largest
        };
    }

    /// Whether the run is within `max_error`, its flights resolved.
    pub fn holds(&self, max_error: f64) -> bool {
        self.relative <= max_error
    }
}

/// Each quantity's scale ([module docs](self)).
pub fn scales(crossing: &Crossing, maxima: &[super::peaks::Maximum]) -> Vec<f64> {
    let layout = crossing.layout();
    let mut scales: Vec<f64> = maxima
        .iter()
        .map(|m| {
            if m.value.is_finite() {
                m.value.abs().max(1.0)
            } else {
                1.0
            }
        })
        .collect();
    let largest =
        |pick: fn(&(super::statics::StaticExtreme, super::statics::StaticExtreme)) -> f64| {
            crossing
                .references
                .iter()
                .map(|r| pick(r).abs())
                .fold(0.0, f64::max)
        };
    let (largest_d, largest_m) = (largest(|r| r.0.value), largest(|r| r.1.value));
    for (i, (d, m)) in crossing.references.iter().enumerate() {
        let k = layout.point(i);
        let floor = |value: f64, largest: f64| {
            value
                .abs()
                .max(SCALE_SHARE * largest)
                .max(f64::MIN_POSITIVE)
        };
        for (offset, base) in [
            (0, floor(d.value, largest_d)),
            (1, floor(d.value, largest_d)),
            (2, floor(m.value, largest_m)),
            (3, floor(m.value, largest_m)),
        ] {
            let value = maxima[k + offset].value;
            let value = if value.is_finite() { value.abs() } else { 0.0 };
            scales[k + offset] = base.max(value);
        }
    }
    scales
}

/// The static lines' error bound under the largest total force seen.
fn statics_errors(crossing: &Crossing, maxima: &[super::peaks::Maximum]) -> Vec<f64> {
    let layout = crossing.layout();
    let mut errors = vec![0.0; layout.count()];
    let peak_ratio = maxima[0].value.abs().max(maxima[1].value.abs()).max(1.0);
    let forces: Vec<f64> = crossing
        .system
        .wheels
        .iter()
        .map(|w| peak_ratio * w.static_load)
        .collect();
    let unit = crossing.deck.deflection_unit;
    for i in 0..layout.points {
        let (d, m) = crossing.lines().response_error(i, &forces);
        let k = layout.point(i);
        errors[k..k + 4].copy_from_slice(&[unit * d, unit * d, m, m]);
    }
    errors
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::truncation::ForceHistory;

    /// A pass whose one quantity has `values` at `t` (a time listed twice
    /// is a jump: before, then after).
    fn pass(t: &[f64], values: &[f64]) -> PassPeaks {
        let mut history = ForceHistory::default();
        for (&t, &v) in t.iter().zip(values) {
            history.push(t, &[], &[], &[v]);
        }
        PassPeaks {
            maxima: Vec::new(),
            steps: t.len(),
            contact_lost: None,
            flights: Vec::new(),
            samples: Vec::new(),
            history,
        }
    }

    /// The companion (twice as many samples) differs from the run by
    /// `0.1 sin`, and both jump by 5 at `t = 1`: the window's largest
    /// difference is the sine's amplitude within it, with the run's
    /// pre-jump sample compared with nothing after the jump; outside the
    /// window nothing counts.
    #[test]
    fn the_window_takes_the_largest_difference_and_skips_a_jump() {
        let gap = |t: f64| 0.1 * (std::f64::consts::PI * t).sin();
        // Samples `Δ` apart with `t = 1` listed twice, and the jump by 5
        // there: 0 before it, 5 after, plus `offset`.
        let sampled = |delta: f64, offset: &dyn Fn(f64) -> f64| {
            let mut times: Vec<f64> = (0..=(2.0 / delta) as usize)
                .map(|i| i as f64 * delta)
                .collect();
            times.insert((1.0 / delta) as usize, 1.0);
            let values: Vec<f64> = (0..times.len())
                .map(|s| {
                    let (t, before) = (times[s], times.get(s + 1) == Some(&times[s]));
                    (if before || t < 1.0 { 0.0 } else { 5.0 }) + offset(t)
                })
                .collect();
            (times, values)
        };
        let (run_t, run_v) = sampled(0.25, &gap);
        let (companion_t, companion_v) = sampled(0.125, &|_| 0.0);
        let (run, companion) = (pass(&run_t, &run_v), pass(&companion_t, &companion_v));
        let around = largest_difference(&run, &companion, 0, (0.0, 2.0));
        assert!((around - 0.1).abs() < 1e-12, "{around}");
        let late = largest_difference(&run, &companion, 0, (1.6, 1.9));
        assert!((late - gap(1.75).abs()).abs() < 1e-12, "{late}");
        assert_eq!(largest_difference(&run, &companion, 0, (3.0, 4.0)), 0.0);
    }
}
