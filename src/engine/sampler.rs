//! Sampling a multi-axle crossing's steps: every followed quantity at
//! evenly spaced instants of each step's dense output (and at the kinks of
//! the static lines), for the peaks and the recorded time histories; and,
//! at the same instants, each wheel's contact switch ([`super::contact`]),
//! located and handed back to the integration as a restart.

use super::contact::{Contacts, LOCATION, Restart, locate};
use super::crossing::Crossing;
use super::peaks::{Maxima, Steps, StoredStep};
use super::record::{Instant, VehicleRecorder};
use super::truncation::ForceHistory;
use super::{CrossingObserver, Span};
use rkn::{DampedSecondOrderSystem, Flow, Observer, Step};

/// Where the responses are not smooth: the spans' boundaries (a wheel
/// entering or leaving) and the static lines' kinks.
pub(super) struct Marks {
    pub boundaries: Vec<f64>,
    pub kinks: Vec<f64>,
}

/// Scratch for sampling the steps, and the wheels' contact.
pub(super) struct Sampler {
    /// The longest spacing of the samples, s.
    spacing: f64,
    /// Whether a step with no wheel on the deck is sampled at its ends
    /// only (the exponential step's, which resolve the interface).
    pub ends_off_deck: bool,
    pub recorder: Option<VehicleRecorder>,
    /// Every wheel's force at every sample, for the truncation estimate.
    pub history: Option<ForceHistory>,
    /// Whether the samples are offered to the peaks (not for a pass whose
    /// history alone matters).
    pub follow_peaks: bool,
    pub contacts: Contacts,
    /// The first time the linear force of a wheel went below zero.
    pub contact_lost: Option<f64>,
    /// Where the current integration began.
    span_start: f64,
    /// The switch that stopped the last step.
    restart: Option<Restart>,
    q: Vec<f64>,
    v: Vec<f64>,
    acc: Vec<f64>,
    forces: Vec<f64>,
    positions: Vec<f64>,
    values: Vec<f64>,
    /// Each wheel's gap now (0 on the ground), m.
    gaps: Vec<f64>,
    /// Kept across steps, so that sampling allocates nothing per step.
    on: Vec<bool>,
    flying: Vec<bool>,
    times: Vec<(f64, bool)>,
    /// A copy of the last step sampled, for the peaks' brackets.
    pub previous: Option<StoredStep>,
    /// The wheels off the ground over the step a switch cut short.
    restart_flying: Option<Vec<bool>>,
}

/// A sample's kind, for the peaks: at a kink of the responses (no parabola
/// through it), and whether it starts a new chain of neighbours.
#[derive(Clone, Copy)]
struct Kind {
    kink: bool,
    restart: bool,
}

impl Sampler {
    pub fn new(crossing: &Crossing, spacing: f64) -> Self {
        let system = &crossing.system;
        let n = system.dimension();
        let wheels = system.wheels.len();
        let each = system
            .wheels
            .iter()
            .map(|w| (w.stiffness, w.damping, w.static_load));
        Self {
            spacing,
            ends_off_deck: false,
            recorder: None,
            history: None,
            follow_peaks: true,
            contacts: Contacts::new(crossing.contact, each),
            contact_lost: None,
            span_start: 0.0,
            restart: None,
            q: vec![0.0; n],
            v: vec![0.0; n],
            acc: vec![0.0; n],
            forces: vec![0.0; wheels],
            positions: vec![0.0; wheels],
            values: vec![0.0; crossing.layout().count()],
            gaps: vec![0.0; wheels],
            on: Vec::with_capacity(wheels),
            flying: vec![false; wheels],
            times: Vec::new(),
            previous: None,
            restart_flying: None,
        }
    }

    /// Samples one accepted step, stopping at the first contact switch in
    /// it, if any (then [`Self::restart`] holds it).
    fn observe_step(
        &mut self,
        crossing: &Crossing,
        step: &Step<'_>,
        marks: &Marks,
        maxima: &mut Maxima,
    ) -> Flow {
        let h = step.t1 - step.t0;
        maxima.next_step();
        let mut on = std::mem::take(&mut self.on);
        crossing
            .system
            .on_deck_into(0.5 * (step.t0 + step.t1), &mut on);
        let at_rest = crossing.system.bridge_at_rest(step.q0, step.v0);
        let samples = if self.reads_within(&on, at_rest) {
            (h / self.spacing).ceil().max(1.0) as usize
        } else {
            1
        };
        // An integration's first step is sampled from its start; later
        // steps from their first interior point (the last step sampled the
        // rest).
        let starts_span = step.t0 == self.span_start;
        let first = usize::from(!starts_span);
        let inside = marks
            .kinks
            .iter()
            .copied()
            .filter(|&t| t > step.t0 && t < step.t1);
        let mut times = std::mem::take(&mut self.times);
        times.clear();
        times.extend((first..=samples).map(|k| (step.t0 + h * k as f64 / samples as f64, false)));
        times.extend(inside.map(|t| (t, true)));
        times.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut before = step.t0;
        for &(t, kink) in &times {
            self.state_at(crossing, step, &on, t);
            if let Some((at, wheel)) = self.find_switch(crossing, step, &on, (before, t)) {
                // At the switch the wheel carries nothing: a lift-off is
                // where its force reaches zero (or, at a jump of the road,
                // leaves it at once), a landing where it takes up load.
                self.restart_flying = Some(self.flying.clone());
                let lifting = !self.flying[wheel];
                self.flying[wheel] = true;
                self.state_at(crossing, step, &on, at);
                self.sample(
                    crossing,
                    step,
                    &on,
                    at,
                    Kind {
                        kink: true,
                        restart: false,
                    },
                    maxima,
                );
                self.flying[wheel] = !lifting;
                self.switch_at(crossing, (&on, 0.5 * (step.t0 + step.t1)), wheel, at);
                break;
            }
            let at_boundary = marks.boundaries.contains(&t) || t == self.span_start;
            let kind = Kind {
                kink: kink || at_boundary,
                restart: at_boundary && t == step.t0,
            };
            self.sample(crossing, step, &on, t, kind, maxima);
            before = t;
        }
        let flying_over = self
            .restart_flying
            .take()
            .unwrap_or_else(|| self.flying.clone());
        let previous = self
            .previous
            .get_or_insert_with(|| StoredStep::new(step.q0.len()));
        previous.store(step, &on, &flying_over);
        self.on = on;
        self.times = times;
        if self.restart.is_some() {
            Flow::Stop
        } else {
            Flow::Continue
        }
    }

    /// The state, accelerations and applied contact forces at `t` of
    /// `step`, into the scratch.
    fn state_at(&mut self, crossing: &Crossing, step: &Step<'_>, on: &[bool], t: f64) {
        let system = &crossing.system;
        let wheels = &Span {
            on,
            flying: &self.flying,
            mid: 0.5 * (step.t0 + step.t1),
        };
        if t == step.t1 {
            self.q.copy_from_slice(step.q1);
            self.v.copy_from_slice(step.v1);
            self.acc.copy_from_slice(step.a1);
            system.contact_forces_with(wheels, t, &self.q, &self.v, &mut self.forces);
        } else {
            step.interpolate(t, &mut self.q, &mut self.v);
            let forces = Some(&mut self.forces[..]);
            system.accel_and_forces_with(wheels, t, &self.q, &self.v, &mut self.acc, forces);
        }
    }

    /// Every quantity at `t` from the scratch's state, offered to the peaks
    /// and the recorder.
    #[allow(clippy::too_many_arguments)]
    fn sample(
        &mut self,
        crossing: &Crossing,
        step: &Step<'_>,
        on: &[bool],
        t: f64,
        kind: Kind,
        maxima: &mut Maxima,
    ) {
        crossing.quantities(
            on,
            t,
            &self.v,
            &self.acc,
            &self.forces,
            &mut self.positions,
            &mut self.values,
        );
        self.record(crossing, step, t);
        if let Some(history) = &mut self.history {
            history.push(t, on, &self.forces, &self.values);
        }
        let steps = Steps {
            current: (step, on, &self.flying),
            previous: self.previous.as_ref(),
        };
        if self.follow_peaks {
            maxima.observe(t, &self.values, (kind.kink, kind.restart), &steps);
        }
    }

    /// Every quantity at `t` inside `stored`, into the scratch; quantity
    /// `k`'s value.
    pub fn evaluate(&mut self, crossing: &Crossing, k: usize, t: f64, stored: &StoredStep) -> f64 {
        let step = stored.step();
        step.interpolate(t, &mut self.q, &mut self.v);
        let span = Span {
            on: &stored.on,
            flying: &stored.flying,
            mid: 0.5 * (step.t0 + step.t1),
        };
        let forces = Some(&mut self.forces[..]);
        crossing
            .system
            .accel_and_forces_with(&span, t, &self.q, &self.v, &mut self.acc, forces);
        crossing.quantity(
            k,
            &stored.on,
            (t, &self.v, &self.acc),
            &self.forces,
            &mut self.positions,
            &mut self.values,
        )
    }

    /// Every quantity at `t` inside `stored`, into the scratch (for a
    /// recorded peak).
    pub fn evaluate_all(&mut self, crossing: &Crossing, t: f64, stored: &StoredStep) {
        self.evaluate(crossing, 0, t, stored);
        crossing.quantities(
            &stored.on,
            t,
            &self.v,
            &self.acc,
            &self.forces,
            &mut self.positions,
            &mut self.values,
        );
    }

    /// The earliest switch in `(lo, hi]`, `(time, wheel)`, from the state
    /// at `hi` in the scratch: a wheel on the ground whose force has gone
    /// below zero, or a flying one whose gap has closed. Notes the gaps of
    /// flying wheels, and when the linear force is first lost.
    fn find_switch(
        &mut self,
        crossing: &Crossing,
        step: &Step<'_>,
        on: &[bool],
        (lo, hi): (f64, f64),
    ) -> Option<(f64, usize)> {
        let system = &crossing.system;
        let mut earliest: Option<(f64, usize)> = None;
        let flying = std::mem::take(&mut self.flying);
        let span = Span {
            on,
            flying: &flying,
            mid: 0.5 * (step.t0 + step.t1),
        };
        for (w, &flies) in flying.iter().enumerate() {
            let value = if flies {
                let reading = system.wheel_reading(w, &span, hi, &self.q, &self.v);
                let gap = self.contacts.gap(w, hi, reading.1);
                self.gaps[w] = gap.max(0.0);
                self.contacts.observe_gap(w, self.gaps[w]);
                gap
            } else {
                self.forces[w]
            };
            let switches = if self.contacts.unilateral() {
                self.contacts.switches(w, value)
            } else {
                self.contact_lost.is_none() && value < 0.0
            };
            if !switches || earliest.is_some_and(|(t, _)| t <= lo) {
                continue;
            }
            let at = self.locate_switch(crossing, step, &span, w, (lo, hi));
            if flies && self.lands_pulling(crossing, step, &span, w, at) {
                continue;
            }
            if earliest.is_none_or(|(t, _)| at < t) {
                earliest = Some((at, w));
            }
        }
        self.flying = flying;
        let (at, wheel) = earliest?;
        if self.contact_lost.is_none() && !self.flying[wheel] {
            self.contact_lost = Some(at);
        }
        // The linear model only notes the loss; it does not switch.
        self.contacts.unilateral().then_some((at, wheel))
    }

    /// Where wheel `w`'s switching function crosses zero in `[lo, hi]`, on
    /// the step's dense output; `lo` if it is already below zero there.
    fn locate_switch(
        &self,
        crossing: &Crossing,
        step: &Step<'_>,
        span: &Span<'_>,
        w: usize,
        bracket: (f64, f64),
    ) -> f64 {
        let system = &crossing.system;
        let (mut q, mut v) = (self.q.clone(), self.v.clone());
        let mut value = |t: f64| {
            step.interpolate(t, &mut q, &mut v);
            let reading = system.wheel_reading(w, span, t, &q, &v);
            self.contacts.switching(w, t, reading)
        };
        if value(bracket.0) < 0.0 {
            return bracket.0;
        }
        locate(value, bracket, LOCATION * system.end_time())
    }

    /// Whether flying wheel `w`, landing at `t`, would pull on the ground
    /// at once. Then the gap's closing (read from the dense output's
    /// positions) and the force (from its velocities) disagree by their
    /// interpolation error at a graze, where both are nearly zero: landing
    /// there would lift off again at the same instant, and again, without
    /// end. The wheel flies on, a hair into the ground, until it lands
    /// with a force that does not pull (a later sample), an error within
    /// that of the dense output.
    fn lands_pulling(
        &self,
        crossing: &Crossing,
        step: &Step<'_>,
        span: &Span<'_>,
        w: usize,
        t: f64,
    ) -> bool {
        let (mut q, mut v) = (self.q.clone(), self.v.clone());
        step.interpolate(t, &mut q, &mut v);
        let (force, _) = crossing.system.wheel_reading(w, span, t, &q, &v);
        self.contacts.pulls(w, force)
    }

    /// Wheel `w` switches at `t`, with the scratch's state there: the
    /// integration restarts from it.
    fn switch_at(&mut self, crossing: &Crossing, span_mid: (&[bool], f64), w: usize, t: f64) {
        let system = &crossing.system;
        let span = Span {
            on: span_mid.0,
            flying: &self.flying,
            mid: span_mid.1,
        };
        let (_, compression) = system.wheel_reading(w, &span, t, &self.q, &self.v);
        let tolerance = LOCATION * system.end_time();
        self.contacts.switch(w, t, compression, tolerance);
        self.flying = self.contacts.flying();
        self.gaps[w] = 0.0;
        self.restart = Some(Restart {
            t,
            q: self.q.clone(),
            v: self.v.clone(),
        });
    }

    /// Records the peak at `t` inside `stored`, whose state and quantities
    /// [`Self::evaluate`] has just left in the scratch.
    pub fn record_peak(&mut self, crossing: &Crossing, t: f64, stored: &StoredStep) {
        let Some(recorder) = &mut self.recorder else {
            return;
        };
        let gaps = vec![0.0; stored.flying.len()];
        let now = Instant {
            t,
            q: &self.q,
            v: &self.v,
            acc: &self.acc,
            forces: &self.forces,
            positions: &self.positions,
            values: &self.values,
            gaps: &gaps,
            flying: &stored.flying,
        };
        recorder.add_peak(crossing, &now);
    }

    /// Whether the samples between a step's ends matter, with the wheels
    /// `on` the deck and the bridge at rest or not. With no wheel on a
    /// deck at rest the points' responses are 0 and the axles' forces
    /// undefined; what is left, the total contact force and a linear
    /// wheel's loss of contact, is then read at the exponential step's ends
    /// ([`Self::ends_off_deck`]), which resolve the interface by
    /// construction (its companion's twice as densely, so the estimate
    /// sees what they miss; an adaptive pair's long steps need not resolve
    /// it). A unilateral wheel's switches need the interior. The recorder
    /// records what the steps give, so that `-o` changes no number.
    fn reads_within(&self, on: &[bool], bridge_at_rest: bool) -> bool {
        !self.ends_off_deck
            || on.iter().any(|&o| o)
            || !bridge_at_rest
            || self.contacts.unilateral()
    }

    /// Offers the recorder, if any, the instants at the pass's spacing over
    /// `(t0, t1]` (from `t0` on at the start) of a span the vehicle rests
    /// over in `state`, which is not integrated (a level approach, where
    /// nothing is followed).
    fn record_rest(&mut self, crossing: &Crossing, (t0, t1): (f64, f64), state: (&[f64], &[f64])) {
        if self.recorder.is_none() {
            return;
        }
        let count = ((t1 - t0) / self.spacing).ceil().max(1.0) as usize;
        let on = vec![false; crossing.system.wheels.len()];
        let at_rest = vec![0.0; state.0.len()];
        let first = usize::from(t0 > 0.0);
        for k in first..=count {
            let t = if k == count {
                t1
            } else {
                t0 + (t1 - t0) * k as f64 / count as f64
            };
            let instant = Step {
                t0: t,
                t1: t,
                q0: state.0,
                v0: state.1,
                a0: &at_rest,
                q1: state.0,
                v1: state.1,
                a1: &at_rest,
            };
            self.state_at(crossing, &instant, &on, t);
            crossing.quantities(
                &on,
                t,
                &self.v,
                &self.acc,
                &self.forces,
                &mut self.positions,
                &mut self.values,
            );
            self.record(crossing, &instant, t);
        }
    }

    /// Offers the instant `t` just computed to the recorder, if any: the
    /// step's end, its start if nothing is recorded yet, or a switch.
    fn record(&mut self, crossing: &Crossing, step: &Step<'_>, t: f64) {
        let Some(recorder) = &mut self.recorder else {
            return;
        };
        if t == step.t1 || (t == step.t0 && recorder.is_empty()) {
            let now = Instant {
                t,
                q: &self.q,
                v: &self.v,
                acc: &self.acc,
                forces: &self.forces,
                positions: &self.positions,
                values: &self.values,
                gaps: &self.gaps,
                flying: &self.flying,
            };
            recorder.offer(crossing, &now);
        }
    }
}

/// A [`Sampler`] over one pass, as the integration's observer.
pub(super) struct StepSampler<'a> {
    pub crossing: &'a Crossing,
    pub sampler: &'a mut Sampler,
    pub marks: &'a Marks,
    pub maxima: &'a mut Maxima,
}

impl Observer for StepSampler<'_> {
    fn observe(&mut self, step: &Step<'_>) -> Flow {
        self.sampler
            .observe_step(self.crossing, step, self.marks, self.maxima)
    }
}

impl CrossingObserver for StepSampler<'_> {
    fn begins(&mut self, t0: f64) {
        self.sampler.span_start = t0;
    }

    fn flying(&self) -> Vec<bool> {
        self.sampler.flying.clone()
    }

    fn take_restart(&mut self) -> Option<Restart> {
        self.sampler.restart.take()
    }

    fn rests(&mut self, interval: (f64, f64), state: (&[f64], &[f64])) {
        self.sampler.record_rest(self.crossing, interval, state);
    }

    fn reads_within(&self, on: &[bool], bridge_at_rest: bool) -> bool {
        self.sampler.reads_within(on, bridge_at_rest)
    }
}
