//! Unilateral contact: a tyre pushes and never pulls (`solver.contact =
//! "unilateral"`).
//!
//! Each wheel meets the ground through a spring `k_w` and a damper `c_w` in
//! parallel (the tyre's, or the suspension's without an unsprung mass)
//! whose lower end carries no mass. Their compression is
//!
//! $$ δ_w = F_{w,\text{static}}/k_w + e_w^T q − g_w, $$
//!
//! with `g_w` how far the ground under the wheel has moved down (the deck's
//! deflection less the road's elevation, [`super::MultiAxleSystem`]).
//!
//! - **In contact** the end rests on the ground and the force is the linear
//!   model's, `F_w = k_w δ_w + c_w δ_w'`.
//! - **Lift-off** is where `F_w` reaches zero. From then on `F_w = 0`, and
//!   the massless end obeys `k s + c s' = 0`: its own compression relaxes
//!   from `s_0 = δ_w(t_0)` as `s(t) = s_0 e^{−k (t − t_0)/c}` (at once
//!   without a damper, where `s_0 = 0` since `F_w = k δ_w`).
//! - **The gap** between the end and the ground is `γ_w = s − δ_w ≥ 0`, and
//!   the wheel **lands** where it closes. There `γ' <= 0`, so `δ' >= s' =
//!   −k s/c`, and the force it lands with, `k s + c δ'`, is not negative:
//!   the model never pulls. With a damper that force may jump up from 0:
//!   the impact.
//!
//! This is the Kelvin–Voigt (spring and dashpot) contact element, whose
//! plain form pulls just before separation: a known flaw of linear
//! dissipative contact models (P. Flores and H. M. Lankarani, *Contact
//! Force Models for Multibody Dynamics*, Springer, 2016). Letting the
//! massless end leave at zero force, and relax, removes it; the relaxation
//! follows from the element's own equation, derived above.
//!
//! **Events.** Both switches are looked for at every sample of the run
//! (at least every twentieth of the shortest period), detected when the
//! switching function (`F_w` in contact, `γ_w` in flight) falls below
//! [`HYSTERESIS`] of its scale, and located on the step's dense output by
//! the Illinois method to [`LOCATION`] of the crossing's time. The
//! integration then restarts at the event in the new state, so no step
//! straddles a switch. A landing and a lift-off at one instant (a wheel
//! that touches the ground tangentially) cancel, so a grazing wheel
//! neither chatters nor stalls.

use crate::config::Contact;

/// The fraction of a wheel's static load (in contact) or static
/// compression (in flight) below zero at which a switch is detected: far
/// above the rounding of `F_w` (about 1e-16 of it) and far below anything
/// physical, so that a sample a hair below zero by rounding is not a
/// switch and a switch is not missed.
pub const HYSTERESIS: f64 = 1e-11;
/// How closely an event is located, as a fraction of the crossing's time.
pub const LOCATION: f64 = 1e-12;

/// One wheel's contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WheelContact {
    /// On the ground.
    Touching,
    /// Off it since `since`, when its compression was `relaxed`.
    Flying {
        /// Lift-off, s.
        since: f64,
        /// `s_0`, m.
        relaxed: f64,
    },
}

/// One flight of one wheel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flight {
    /// The wheel, front axle first.
    pub wheel: usize,
    /// Lift-off, s.
    pub start: f64,
    /// Landing, s; `None` if it has not landed when the run ends.
    pub end: Option<f64>,
    /// The largest gap at the samples, m.
    pub max_gap: f64,
}

/// A switch found within a step: the time, and the state there.
#[derive(Debug, Clone, PartialEq)]
pub struct Restart {
    /// When, s.
    pub t: f64,
    /// `q` there.
    pub q: Vec<f64>,
    /// `q'` there.
    pub v: Vec<f64>,
}

/// Every wheel's contact over one run.
#[derive(Debug, Clone)]
pub struct Contacts {
    /// `solver.contact`.
    pub model: Contact,
    /// Each wheel's state now.
    pub states: Vec<WheelContact>,
    /// The flights so far, in order of lift-off.
    pub flights: Vec<Flight>,
    /// `k_w / c_w` per wheel (infinite without a damper), 1/s.
    relaxation: Vec<f64>,
    /// `F_w,static` and `F_w,static / k_w` per wheel.
    scales: Vec<(f64, f64)>,
}

impl Contacts {
    /// All wheels on the ground, under `model`; `wheels` gives each one's
    /// `(k_w, c_w, F_w,static)`.
    pub fn new(model: Contact, wheels: impl Iterator<Item = (f64, f64, f64)>) -> Self {
        let (mut relaxation, mut scales) = (Vec::new(), Vec::new());
        for (k, c, load) in wheels {
            relaxation.push(if c > 0.0 { k / c } else { f64::INFINITY });
            scales.push((load, load / k));
        }
        Self {
            model,
            states: vec![WheelContact::Touching; relaxation.len()],
            flights: Vec::new(),
            relaxation,
            scales,
        }
    }

    /// Whether wheels may leave the ground.
    pub fn unilateral(&self) -> bool {
        self.model == Contact::Unilateral
    }

    /// Which wheels are off the ground now.
    pub fn flying(&self) -> Vec<bool> {
        self.states
            .iter()
            .map(|s| matches!(s, WheelContact::Flying { .. }))
            .collect()
    }

    /// Wheel `w`'s switching function at `t` from its linear force and
    /// compression `(F_w, δ_w)`: `F_w` on the ground, the gap `γ_w` off it.
    pub fn switching(&self, w: usize, t: f64, (force, compression): (f64, f64)) -> f64 {
        match self.states[w] {
            WheelContact::Touching => force,
            WheelContact::Flying { .. } => self.gap(w, t, compression),
        }
    }

    /// Whether `value` of wheel `w`'s switching function means a switch.
    pub fn switches(&self, w: usize, value: f64) -> bool {
        let scale = match self.states[w] {
            WheelContact::Touching => self.scales[w].0,
            WheelContact::Flying { .. } => self.scales[w].1,
        };
        value < -HYSTERESIS * scale
    }

    /// Whether `force` on wheel `w` pulls on the ground by more than
    /// [`HYSTERESIS`] of its static load.
    pub fn pulls(&self, w: usize, force: f64) -> bool {
        force < -HYSTERESIS * self.scales[w].0
    }

    /// `γ_w = s(t) − δ_w` of a flying wheel (0 on the ground).
    pub fn gap(&self, w: usize, t: f64, compression: f64) -> f64 {
        match self.states[w] {
            WheelContact::Touching => 0.0,
            WheelContact::Flying { since, relaxed } => {
                let decay = self.relaxation[w] * (t - since);
                let s = if decay.is_finite() {
                    relaxed * (-decay).exp()
                } else {
                    0.0
                };
                s - compression
            }
        }
    }

    /// Wheel `w` switches at `t`, where its compression is `compression`:
    /// lifts off or lands. A lift-off at the instant of its own landing
    /// resumes that flight instead.
    pub fn switch(&mut self, w: usize, t: f64, compression: f64, tolerance: f64) {
        match self.states[w] {
            WheelContact::Touching => {
                let last = self.flights.iter_mut().rev().find(|f| f.wheel == w);
                if let Some(flight) = last
                    && let Some(end) = flight.end
                    && (t - end).abs() <= tolerance
                {
                    // At the landing `s = δ`, so relaxing from here is
                    // the same flight going on.
                    flight.end = None;
                    self.states[w] = WheelContact::Flying {
                        since: end,
                        relaxed: compression.max(0.0),
                    };
                    return;
                }
                self.states[w] = WheelContact::Flying {
                    since: t,
                    relaxed: compression.max(0.0),
                };
                self.flights.push(Flight {
                    wheel: w,
                    start: t,
                    end: None,
                    max_gap: 0.0,
                });
            }
            WheelContact::Flying { .. } => {
                if let Some(flight) = self.flights.iter_mut().rev().find(|f| f.wheel == w) {
                    flight.end = Some(t);
                }
                self.states[w] = WheelContact::Touching;
            }
        }
    }

    /// Notes a gap of `gap` m for flying wheel `w`.
    pub fn observe_gap(&mut self, w: usize, gap: f64) {
        if let Some(flight) = self.flights.iter_mut().rev().find(|f| f.wheel == w) {
            flight.max_gap = flight.max_gap.max(gap);
        }
    }
}

/// How `run`'s flights compare with `companion`'s, wheel by wheel.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightComparison {
    /// Each of `run`'s flights: its difference from the companion's same
    /// flight, the larger of its lift-off's and landing's, s; for a graze
    /// the other pass does not have, its duration.
    pub errors: Vec<f64>,
    /// The longest graze only the companion has, s (0 if none).
    pub missed: f64,
    /// A wheel whose flights differ in number, with both counts.
    pub counts_differ: Option<(usize, usize, usize)>,
}

/// `run`'s flights against `companion`'s. Where a wheel's counts agree its
/// k-th flights pair; where they differ, flights pair by overlapping in
/// time and the rest are grazes one pass resolved and the other did not:
/// a graze's presence is uncertain by its duration, which the caller
/// judges as a time error (`docs/model.md` §12.2).
pub fn compare(run: &[Flight], companion: &[Flight], wheels: usize) -> FlightComparison {
    let mut errors = vec![0.0; run.len()];
    let (mut missed, mut counts_differ) = (0.0f64, None);
    for w in 0..wheels {
        let index = |flights: &[Flight]| -> Vec<usize> {
            (0..flights.len())
                .filter(|&i| flights[i].wheel == w)
                .collect()
        };
        let (a, b) = (index(run), index(companion));
        if a.len() != b.len() && counts_differ.is_none() {
            counts_differ = Some((w, a.len(), b.len()));
        }
        let (mut i, mut j) = (0, 0);
        while i < a.len() || j < b.len() {
            match (a.get(i).map(|&k| run[k]), b.get(j).map(|&k| companion[k])) {
                (Some(f), Some(g)) if a.len() == b.len() || overlap(&f, &g) => {
                    errors[a[i]] = difference(&f, &g);
                    (i, j) = (i + 1, j + 1);
                }
                (Some(f), Some(g)) if ends(&f) < ends(&g) => {
                    errors[a[i]] = duration(&f);
                    i += 1;
                }
                (Some(f), None) => {
                    errors[a[i]] = duration(&f);
                    i += 1;
                }
                (_, Some(g)) => {
                    missed = missed.max(duration(&g));
                    j += 1;
                }
                (None, None) => unreachable!("the loop runs while either has flights"),
            }
        }
    }
    FlightComparison {
        errors,
        missed,
        counts_differ,
    }
}

fn ends(f: &Flight) -> f64 {
    f.end.unwrap_or(f64::INFINITY)
}

fn duration(f: &Flight) -> f64 {
    ends(f) - f.start
}

fn overlap(f: &Flight, g: &Flight) -> bool {
    f.start <= ends(g) && g.start <= ends(f)
}

fn difference(f: &Flight, g: &Flight) -> f64 {
    let end = match (f.end, g.end) {
        (Some(a), Some(b)) => (a - b).abs(),
        (None, None) => 0.0,
        _ => f64::INFINITY,
    };
    (f.start - g.start).abs().max(end)
}

/// The root of `f` in `[lo, hi]`, where `f(lo) >= 0 > f(hi)`, to within
/// `tolerance`, by the Illinois variant of regula falsi (M. Dowell and
/// P. Jarratt, *BIT* 11 (1971) 168-174), bisecting every fourth step so
/// that the bracket always shrinks. Returns the bracket's upper end: the
/// first time known to be past the switch.
pub fn locate(mut f: impl FnMut(f64) -> f64, (mut lo, mut hi): (f64, f64), tolerance: f64) -> f64 {
    let (mut f_lo, mut f_hi) = (f(lo), f(hi));
    let mut kept = 0i8;
    for iteration in 0..200 {
        if hi - lo <= tolerance {
            break;
        }
        let secant = hi - f_hi * (hi - lo) / (f_hi - f_lo);
        let t = if iteration % 4 == 3 || !(secant > lo && secant < hi) {
            0.5 * (lo + hi)
        } else {
            secant
        };
        let value = f(t);
        if value >= 0.0 {
            lo = t;
            f_lo = value;
            if kept == 1 {
                f_hi *= 0.5;
            }
            kept = 1;
        } else {
            hi = t;
            f_hi = value;
            if kept == -1 {
                f_lo *= 0.5;
            }
            kept = -1;
        }
    }
    hi
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flight(wheel: usize, start: f64, end: f64) -> Flight {
        Flight {
            wheel,
            start,
            end: Some(end),
            max_gap: 0.0,
        }
    }

    #[test]
    fn flights_pair_by_order_or_by_overlap_and_grazes_count_their_duration() {
        // Equal counts: the k-th flights pair.
        let run = [flight(0, 1.0, 2.0), flight(1, 3.0, 3.5)];
        let companion = [flight(0, 1.1, 1.9), flight(1, 3.0, 3.75)];
        let c = compare(&run, &companion, 2);
        assert_eq!(c.errors, vec![0.10000000000000009, 0.25]);
        assert_eq!((c.missed, c.counts_differ), (0.0, None));
        // Counts that differ: the run has a graze of 1 ms the companion
        // lacks, the companion two (2 ms and 0.5 ms) the run lacks.
        let run = [
            flight(0, 1.0, 2.0),
            flight(0, 2.5, 2.501),
            flight(0, 4.0, 5.0),
        ];
        let companion = [
            flight(0, 1.0, 2.0),
            flight(0, 4.0, 5.5),
            flight(0, 6.0, 6.002),
            flight(0, 7.0, 7.0005),
        ];
        let c = compare(&run, &companion, 1);
        assert_eq!(c.errors[0], 0.0);
        assert!((c.errors[1] - 0.001).abs() < 1e-12, "{:?}", c.errors);
        assert_eq!(c.errors[2], 0.5);
        assert!((c.missed - 0.002).abs() < 1e-12, "{}", c.missed);
        assert_eq!(c.counts_differ, Some((0, 3, 4)));
        // Equal counts pair by order, however far apart.
        let c = compare(&run, &companion[..3], 1);
        assert!((c.errors[1] - 2.999).abs() < 1e-12, "{:?}", c.errors);
        assert_eq!(c.missed, 0.0);
    }

    #[test]
    fn locate_finds_a_root_to_its_tolerance() {
        // cos has its root at π/2; a flat-then-steep cubic tests the
        // Illinois step against a one-sided regula falsi.
        let root = locate(|t: f64| t.cos(), (0.0, 3.0), 1e-14);
        assert!((root - std::f64::consts::FRAC_PI_2).abs() <= 2e-14);
        let cubic = |t: f64| 1e-3 - (t - 0.1).powi(3);
        let root = locate(cubic, (0.0, 1.0), 1e-13);
        assert!((root - 0.2).abs() <= 2e-13, "{root}");
    }

    #[test]
    fn a_landing_and_a_lift_off_at_one_instant_cancel() {
        let mut contacts = Contacts::new(Contact::Unilateral, [(1e6, 0.0, 1e4)].into_iter());
        contacts.switch(0, 1.0, 0.0, 1e-12);
        contacts.switch(0, 1.5, 0.0, 1e-12);
        assert_eq!(contacts.states[0], WheelContact::Touching);
        contacts.switch(0, 1.5 + 1e-13, 0.0, 1e-12);
        assert_eq!(contacts.flights.len(), 1);
        assert_eq!(contacts.flights[0].end, None);
        contacts.switch(0, 2.0, 0.0, 1e-12);
        assert_eq!(contacts.flights[0].end, Some(2.0));
    }

    #[test]
    fn the_gap_of_a_damped_tyre_relaxes_with_its_time_constant() {
        let (k, c) = (1e6, 1e4);
        let mut contacts = Contacts::new(Contact::Unilateral, [(k, c, 1e4)].into_iter());
        contacts.switch(0, 1.0, 2e-3, 1e-12);
        let t = 1.0 + c / k;
        let gap = contacts.gap(0, t, 0.0);
        assert!((gap - 2e-3 / std::f64::consts::E).abs() < 1e-15);
    }
}
