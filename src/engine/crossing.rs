//! One crossing, set up: the coupled system of its vehicle on its deck, the
//! quasi-static references, and the responses at the midspan points by the
//! mode-acceleration split (eqs. 9-17 of the seed), with a damped bridge
//! and many wheels:
//!
//! $$ W_i = \frac{a^2}{D_x} \sum_{w \,\text{on the deck}} F_w\, δ_D^{(c_w)}(x_w/a)
//!        - \sum_j \frac{Φ_j'' + 2ζ_j p_j Φ_j'}{p_j^2}\, Y_j(y_i) \sin\frac{k_j a}{2}, $$
//!
//! and `M_i` likewise with `δ_M` and the modal moments. The static part is
//! the whole bridge's response to the current wheel forces; the sum holds
//! the retained modes' inertia and damping. [`Crossing::pass`] integrates
//! it once and follows every quantity's extremes; [`super::run`] runs and
//! refines it.

use super::CrossingObserver;
use super::contact::Flight;
use super::deck::Deck;
use super::drive::integrate_crossing;
use super::peaks::{Maxima, Maximum};
use super::plan::{Pass, Plan, Scheme};
use super::record::{VehicleRecorder, VehicleSample};
use super::sampler::{Marks, Sampler, StepSampler};
use super::statics::{StaticExtreme, WheelLines};
use super::system::MultiAxleSystem;
use super::truncation::{ForceHistory, Probe};
use super::vehicle::CrossingVehicle;
use crate::Error;
use crate::config::{Contact, Scenario};
use rkn::tableau::{DEP_RKN64, DOPRI54, RKN4};
use std::sync::Arc;

/// A point's static extreme below this fraction of the largest among the
/// output points and the vehicle's centre line is negligible: its
/// amplification factor is not a number.
pub const NEGLIGIBLE_STATIC: f64 = 1e-3;
/// Opposite signs of a mode's patch factor and lane value below this share
/// of the largest product are rounding, not a nodal line under the patch.
const RECIPROCITY_ROUNDING: f64 = 1e-9;
/// The most memory one run may hold, in bytes: its recorded samples, two
/// passes' worth ([`super::record::VehicleRecorder`] stops a pass beyond
/// half of it).
pub const MAX_RUN_MEMORY: usize = 1 << 30;
/// A point's error scale is at least this share of the largest static
/// extreme of its kind over the points (`docs/model.md` §8).
pub const SCALE_SHARE: f64 = 0.1;

/// A crossing, ready to run.
#[derive(Debug, Clone)]
pub struct Crossing {
    /// The bridge, shared with the other cases of a study.
    pub deck: Arc<Deck>,
    /// The coupled equations.
    pub system: MultiAxleSystem,
    /// The vehicle.
    pub vehicle: CrossingVehicle,
    /// Each wheel's lane, as an index of the deck's lanes.
    pub lane_of_wheel: Vec<usize>,
    /// The quasi-static extremes `(S_D, S_M)` per point.
    pub references: Vec<(StaticExtreme, StaticExtreme)>,
    /// `(|S_D|, |S_M|)` of the largest among the points and the vehicle's
    /// centre line, beside which a point's static extreme is negligible
    /// ([`NEGLIGIBLE_STATIC`]).
    pub largest_statics: (f64, f64),
    /// The static load of each axle.
    pub axle_loads: Vec<f64>,
    /// How it is integrated.
    pub plan: Plan,
    /// `solver.contact`.
    pub contact: Contact,
    /// `[point][mode]`: `Y_j(y_i) sin(k_j a/2) / p_j²`, the inertia part's
    /// weight on each mode's `Φ'' + 2ζpΦ'` (and the moment's likewise).
    inertia: (Vec<Vec<f64>>, Vec<Vec<f64>>),
    /// The damping ratios of the modes the truncation estimate adds.
    pub probe_damping: Vec<f64>,
    /// Their response on a run, added to the points' responses (the deck's
    /// shift is in the system); none in a run.
    pub probe: Option<Arc<Probe>>,
}

/// What one pass found.
#[derive(Debug, Clone)]
pub struct PassPeaks {
    /// Every quantity's maximum, in the order of [`Layout`].
    pub maxima: Vec<Maximum>,
    /// Accepted steps.
    pub steps: usize,
    /// The first time the linear contact force of a wheel went below 0.
    pub contact_lost: Option<f64>,
    /// The wheels' flights (none under linear contact).
    pub flights: Vec<Flight>,
    /// The recorded time histories (empty unless asked for).
    pub samples: Vec<VehicleSample>,
    /// Every wheel's force at every sample, for the truncation estimate.
    pub history: ForceHistory,
}

/// The order of the followed quantities: the total force `max, −min`;
/// each axle's `max, −min`; each point's `W, −W, M, −M`.
#[derive(Debug, Clone, Copy)]
pub struct Layout {
    /// Number of axles.
    pub axles: usize,
    /// Number of points.
    pub points: usize,
}

impl Layout {
    /// The total count.
    pub fn count(&self) -> usize {
        2 + 2 * self.axles + 4 * self.points
    }
    /// Index of axle `j`'s maximum.
    pub fn axle(&self, j: usize) -> usize {
        2 + 2 * j
    }
    /// Index of point `i`'s largest deflection.
    pub fn point(&self, i: usize) -> usize {
        2 + 2 * self.axles + 4 * i
    }

    /// A name for quantity `k`, for messages; `ys` are the points' `y/b`.
    pub fn describe(&self, k: usize, ys: &[f64]) -> String {
        let extreme = |odd: bool| if odd { "smallest" } else { "largest" };
        match k {
            0 | 1 => format!("the {} total contact force", extreme(k == 1)),
            k if k < 2 + 2 * self.axles => {
                let j = (k - 2) / 2;
                format!("the {} force of axle {j}", extreme(k % 2 == 1))
            }
            k => {
                let (i, which) = ((k - self.point(0)) / 4, (k - self.point(0)) % 4);
                let what = if which < 2 { "deflection" } else { "moment" };
                format!("the {} {what} at y/b = {}", extreme(which % 2 == 1), ys[i])
            }
        }
    }
}

impl Crossing {
    /// The crossing of `vehicle` on `deck` (built for its wheels' lanes)
    /// over the road `surface`, under `scenario`'s damping and `[solver]`.
    pub fn new(
        deck: Arc<Deck>,
        scenario: &Scenario,
        vehicle: CrossingVehicle,
        surface: road::Surface,
    ) -> Result<Self, Error> {
        let plate = &scenario.plate;
        let (retained_omega, probed_omega) = deck.fitted_frequencies();
        let zeta = scenario
            .damping
            .ratios_fitted(&deck.modes.omega, &retained_omega);
        let system = MultiAxleSystem::new(
            &deck,
            &vehicle,
            &zeta,
            surface,
            (plate.span(), plate.width()),
        )?;
        check_reciprocity(&system, &deck)?;
        check_reaches_the_deck(&system)?;
        let lane_of_wheel = deck.lane_of_wheels(&vehicle.wheel_lanes(plate.width()));
        let frequencies = vehicle.model.frequencies_hz();
        let plan = Plan::new(
            &system,
            (scenario.solver.integration, scenario.solver.integrator),
            &frequencies,
            vehicle.patch,
        );
        let over_p2 = |shapes: &[Vec<f64>]| -> Vec<Vec<f64>> {
            shapes
                .iter()
                .map(|row| row.iter().zip(&system.p2).map(|(s, p2)| s / p2).collect())
                .collect()
        };
        let inertia = (
            over_p2(&deck.modes.deflection_shape),
            over_p2(&deck.modes.moment_shape),
        );
        // As before the unexcited modes were set apart: fitted to the
        // retained and probed modes together.
        let fitted: Vec<f64> = retained_omega
            .iter()
            .chain(&probed_omega)
            .copied()
            .collect();
        let probe_damping = scenario.damping.ratios_fitted(&deck.probe.omega, &fitted);
        let mut crossing = Self {
            probe_damping,
            probe: None,
            inertia,
            axle_loads: vehicle.model.static_axle_loads(),
            deck,
            system,
            vehicle,
            lane_of_wheel,
            references: Vec::new(),
            largest_statics: (0.0, 0.0),
            plan,
            contact: scenario.solver.contact,
        };
        crossing.set_references();
        Ok(crossing)
    }

    /// This crossing on the road `surface`: everything else (modes, lines,
    /// statics, plan) is reused, so that a study over road seeds sets it up
    /// once.
    pub fn on_road(&self, surface: road::Surface) -> Self {
        let mut crossing = self.clone();
        crossing.system.set_road(surface);
        crossing
    }

    /// The output points' and the centre line's quasi-static extremes.
    fn set_references(&mut self) {
        let a = self.system.span;
        let behind: Vec<f64> = self.system.wheels.iter().map(|w| w.behind / a).collect();
        let forces: Vec<f64> = self.system.wheels.iter().map(|w| w.static_load).collect();
        let unit = self.deck.deflection_unit;
        let scale = |e: StaticExtreme| StaticExtreme {
            value: e.value * unit,
            x: e.x,
            error: e.error * unit,
        };
        let extremes = |lines: &[Vec<crate::bridge::PointStaticLines>], point: usize| {
            let view = WheelLines {
                lines,
                lane_of_wheel: &self.lane_of_wheel,
            };
            let (d, m) = view.extremes(point, &behind, &forces);
            (scale(d), m)
        };
        self.references = (0..self.deck.points.len())
            .map(|i| extremes(&self.deck.lines, i))
            .collect();
        let centre = extremes(&self.deck.centre_lines, 0);
        let largest = |pick: &dyn Fn(&(StaticExtreme, StaticExtreme)) -> f64| {
            let all = self.references.iter().chain([&centre]);
            all.map(|r| pick(r).abs()).fold(f64::MIN_POSITIVE, f64::max)
        };
        self.largest_statics = (largest(&|r| r.0.value), largest(&|r| r.1.value));
    }

    /// The wheels' static lines.
    pub fn lines(&self) -> WheelLines<'_> {
        WheelLines {
            lines: &self.deck.lines,
            lane_of_wheel: &self.lane_of_wheel,
        }
    }

    /// The followed quantities' layout.
    pub fn layout(&self) -> Layout {
        Layout {
            axles: self.axle_loads.len(),
            points: self.deck.points.len(),
        }
    }

    /// `Σ Φ_j Y_j(y_i) sin(k_j a/2)` at point `i`.
    pub fn modal_deflection(&self, i: usize, phi: &[f64]) -> f64 {
        self.deck.modes.deflection_shape[i]
            .iter()
            .zip(phi)
            .map(|(shape, phi)| shape * phi)
            .sum()
    }

    /// Integrates the crossing as `pass` says and follows every quantity,
    /// recording at most `record` samples of it.
    pub fn pass(&self, pass: Pass, record: Option<usize>) -> Result<PassPeaks, Error> {
        self.pass_refined(pass, record, true)
    }

    /// [`Self::pass`], its peaks refined or left as sampled (`refine`:
    /// false when only the history matters).
    pub(super) fn pass_refined(
        &self,
        pass: Pass,
        record: Option<usize>,
        refine: bool,
    ) -> Result<PassPeaks, Error> {
        let layout = self.layout();
        let mut maxima = Maxima::new(layout.count());
        let mut sampler = Sampler::new(self, pass.spacing);
        sampler.ends_off_deck = pass.scheme == Scheme::Exponential;
        sampler.follow_peaks = refine;
        sampler.recorder = record.map(|cap| VehicleRecorder::new(self.system.end_time(), cap));
        // The truncation probe drives its modes by a run's history; the
        // exponential step's estimate compares run and companion over it.
        let windowed = self.plan.integrator == crate::config::Integrator::Exponential;
        sampler.history = ((!self.deck.probe.is_empty() || windowed) && self.probe.is_none())
            .then(ForceHistory::default);
        let mut boundaries: Vec<f64> = self.system.segments().iter().map(|s| s.0).collect();
        boundaries.push(self.system.end_time());
        let marks = Marks {
            boundaries,
            kinks: self.kink_times(),
        };
        let mut observer = StepSampler {
            crossing: self,
            sampler: &mut sampler,
            marks: &marks,
            maxima: &mut maxima,
        };
        let end = self
            .integrate(pass, &mut observer)
            .map_err(Error::Integration)?;
        let last = sampler.previous.take().expect("a pass takes a step");
        let step = last.step();
        let steps = super::peaks::Steps {
            current: (&step, &last.on, &last.flying),
            previous: None,
        };
        if let Some(recorder) = &sampler.recorder
            && recorder.overflowed()
        {
            return Err(Error::Usage(format!(
                "output.max_samples = {}: the run would hold more than {} MB of samples ({} \
                 output points, {} modes, {} wheels): lower output.max_samples",
                record.unwrap_or(0),
                MAX_RUN_MEMORY >> 20,
                self.deck.points.len(),
                self.system.modes(),
                self.system.wheels.len(),
            )));
        }
        let (maxima, peaks) = if refine {
            maxima.finish(&steps, &mut |k, t, stored| {
                sampler.evaluate(self, k, t, stored)
            })
        } else {
            (Vec::new(), Vec::new())
        };
        if sampler.recorder.is_some() {
            for (t, stored) in &peaks {
                sampler.evaluate_all(self, *t, stored);
                sampler.record_peak(self, *t, stored);
            }
        }
        Ok(PassPeaks {
            maxima,
            steps: end.accepted,
            contact_lost: sampler.contact_lost,
            flights: sampler.contacts.flights,
            samples: sampler
                .recorder
                .map_or_else(Vec::new, VehicleRecorder::finish),
            history: sampler.history.unwrap_or_default(),
        })
    }

    /// Integrates the crossing by `pass`'s scheme.
    fn integrate(
        &self,
        pass: Pass,
        observer: &mut impl CrossingObserver,
    ) -> Result<super::CrossingEnd, rkn::RknError> {
        let (system, control) = (&self.system, pass.control);
        match pass.scheme {
            Scheme::Rkn4 => integrate_crossing(system, &RKN4, control, observer),
            Scheme::Rkn64 => integrate_crossing(system, &DEP_RKN64, control, observer),
            Scheme::Dopri54 => integrate_crossing(system, &DOPRI54, control, observer),
            Scheme::Exponential => {
                let step = pass.step().expect("the exponential step is fixed");
                let substep = self.plan.substep(step);
                super::exponential::integrate(system, step, substep, observer)
            }
        }
    }

    /// When a wheel passes a kink of its static lines (the midspan, for the
    /// moment under a patch).
    fn kink_times(&self) -> Vec<f64> {
        let a = self.system.span;
        let mut times = Vec::new();
        for (w, wheel) in self.system.wheels.iter().enumerate() {
            let lane = self.lane_of_wheel[w];
            for point in &self.deck.lines[lane] {
                for b in point.lines.breakpoints() {
                    times.push((b * a + wheel.behind - self.system.start) / self.system.speed);
                }
            }
        }
        times.sort_by(f64::total_cmp);
        times.dedup();
        times
    }

    /// Every quantity at one instant, into `out`, from the state and the
    /// wheels' contact `forces`; `positions` is scratch.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn quantities(
        &self,
        on: &[bool],
        t: f64,
        v: &[f64],
        acc: &[f64],
        forces: &[f64],
        positions: &mut [f64],
        out: &mut [f64],
    ) {
        self.force_quantities(on, forces, out);
        let layout = self.layout();
        self.wheel_positions(t, positions);
        for i in 0..layout.points {
            let (w, m) = self.point_quantities(i, on, (t, v, acc), forces, positions);
            let k = layout.point(i);
            out[k..k + 4].copy_from_slice(&[w, -w, m, -m]);
        }
    }

    /// Quantity `k` alone at one instant, as [`Self::quantities`] would give
    /// it (for refining a peak).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn quantity(
        &self,
        k: usize,
        on: &[bool],
        (t, v, acc): (f64, &[f64], &[f64]),
        forces: &[f64],
        positions: &mut [f64],
        out: &mut [f64],
    ) -> f64 {
        let layout = self.layout();
        if k < layout.point(0) {
            self.force_quantities(on, forces, out);
            return out[k];
        }
        let (i, which) = ((k - layout.point(0)) / 4, (k - layout.point(0)) % 4);
        self.wheel_positions(t, positions);
        let (w, m) = self.point_quantities(i, on, (t, v, acc), forces, positions);
        [w, -w, m, -m][which]
    }

    /// The total force over the weight and each axle's over its load, with
    /// their negatives, into `out`.
    fn force_quantities(&self, on: &[bool], forces: &[f64], out: &mut [f64]) {
        let system = &self.system;
        let layout = self.layout();
        let total: f64 = forces.iter().sum::<f64>() / system.weight;
        out[0] = total;
        out[1] = -total;
        for (j, &load) in self.axle_loads.iter().enumerate() {
            let of_axle = || {
                system
                    .wheels
                    .iter()
                    .zip(forces.iter())
                    .zip(on)
                    .filter(|((w, _), _)| w.axle == j)
            };
            let on = of_axle().any(|(_, &on)| on);
            let force: f64 = of_axle().map(|((_, f), _)| f).sum();
            let k = layout.axle(j);
            out[k] = if on { force / load } else { f64::NAN };
            out[k + 1] = if on { -force / load } else { f64::NAN };
        }
    }

    /// Each wheel's `x_w / a` at `t`, into `positions`.
    fn wheel_positions(&self, t: f64, positions: &mut [f64]) {
        let system = &self.system;
        for (p, wheel) in positions.iter_mut().zip(&system.wheels) {
            *p = system.wheel_position(wheel, t) / system.span;
        }
    }

    /// `(W, M)` at point `i`: the static lines under the wheels' forces, less
    /// the retained modes' inertia and damping (and plus the probed modes'
    /// direct part in a truncation pass).
    fn point_quantities(
        &self,
        i: usize,
        on: &[bool],
        (t, v, acc): (f64, &[f64], &[f64]),
        forces: &[f64],
        positions: &[f64],
    ) -> (f64, f64) {
        let system = &self.system;
        let n = system.modes();
        let driven = |shape: &[f64]| -> f64 {
            shape
                .iter()
                .zip(acc[..n].iter().zip(&v[..n]))
                .zip(&system.two_zeta_p)
                .map(|((s, (a, v)), c)| s * (a + c * v))
                .sum()
        };
        let (sd, sm) = self.lines().response_with(on, i, positions, forces);
        let (dw, dm) = self
            .probe
            .as_ref()
            .map_or((0.0, 0.0), |p| p.direct_at(i, t));
        let w = self.deck.deflection_unit * sd - driven(&self.inertia.0[i]) + dw;
        let m = sm - driven(&self.inertia.1[i]) + dm;
        (w, m)
    }
}

/// Refuses a sprung wheel whose coupling feeds energy into the crossing.
///
/// A wheel's spring follows the deck at its lane's centre, `Y_j(c)` (eq. 8),
/// while its force is spread over the patch, `f_j` (eq. 7). The two agree in
/// sign unless the patch straddles a nodal line of a mode; where they
/// disagree the coupling is not reciprocal, its frozen eigenvalues can be
/// complex, and the crossing can grow without bound (seen: `R/(Mg) =
/// 1.1e19` at `δ1 = 4`, `α = 0.05` with a patch of 0.2 on the centre line of
/// Fig. 11's bridge, under which mode (1, 5) changes sign). A constant force
/// (`k = 0`) has no such coupling.
fn check_reciprocity(system: &MultiAxleSystem, deck: &Deck) -> Result<(), Error> {
    for wheel in system.wheels.iter().filter(|w| w.stiffness > 0.0) {
        let weight = |j: usize| wheel.load[j] * wheel.shape[j];
        let largest = (0..system.modes())
            .map(|j| weight(j).abs())
            .fold(0.0, f64::max);
        if let Some(j) = (0..system.modes()).find(|&j| weight(j) < -RECIPROCITY_ROUNDING * largest)
        {
            let (m, n) = deck.modes.ids[j];
            return Err(Error::NonReciprocal {
                m,
                n,
                patch_factor: wheel.load[j] * deck.modes.modal_mass[j],
                lane_value: wheel.shape[j],
            });
        }
    }
    Ok(())
}

/// Refuses a crossing that never reaches the deck.
fn check_reaches_the_deck(system: &MultiAxleSystem) -> Result<(), Error> {
    let end = system.end_time();
    if end.is_nan() || end <= 0.0 || system.start >= system.span {
        return Err(Error::Usage(format!(
            "vehicle.start = {}: the front axle must start before the end of the span \
             ({} m), so that the vehicle crosses the deck",
            crate::config::display_number(system.start),
            crate::config::display_number(system.span)
        )));
    }
    Ok(())
}
