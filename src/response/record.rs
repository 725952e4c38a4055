//! Time histories for the MCAP: the responses at step ends, thinned evenly in
//! time to at most `output.max_samples`, plus every quantity's peak.
//!
//! A step end is kept when it is the first to enter a new cell of the grid
//! `t_end / max_samples`, so a run of fewer steps keeps them all, and the
//! memory held never exceeds the cap, whatever the step count.

use super::Responses;
use rkn::Step;

/// One output point at one instant, in the config's units.
#[derive(Debug, Clone, PartialEq)]
pub struct PointSample {
    /// `AFD`, or `None` where the point's static extreme is negligible.
    pub afd: Option<f64>,
    /// `AFM`, likewise.
    pub afm: Option<f64>,
    /// `W`, mode-acceleration split.
    pub deflection: f64,
    /// `M_x` per unit width.
    pub moment: f64,
    /// `Σ Φ_j Y_j sin(k_j a/2)`: the mode-displacement deflection, a
    /// convergence check.
    pub deflection_modal: f64,
}

/// The responses at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Time.
    pub t: f64,
    /// Load position `x/a`.
    pub x: f64,
    /// `z`.
    pub z: f64,
    /// `z''`.
    pub z_ddot: f64,
    /// `R/(Mg)`.
    pub interaction_force: f64,
    /// Per output point.
    pub points: Vec<PointSample>,
    /// Modal coordinates `Φ_j`, by frequency.
    pub phi: Vec<f64>,
}

impl Sample {
    /// Bytes one sample holds with `points` output points and `modes` modes.
    pub fn bytes(points: usize, modes: usize) -> usize {
        std::mem::size_of::<Self>()
            + points * std::mem::size_of::<PointSample>()
            + modes * std::mem::size_of::<f64>()
    }

    /// The sample of state `(q, a)` at `t`.
    pub fn of(responses: &Responses<'_>, t: f64, q: &[f64], a: &[f64]) -> Self {
        let crossing = responses.crossing();
        let system = responses.system();
        let n = system.modes();
        let (deflection_unit, moment_unit) = crossing.physical_units(responses.weight());
        let points = (0..responses.points())
            .map(|i| {
                let (w, m) = responses.point(i, t, a);
                let reference = &crossing.references[i];
                let modal: f64 = system
                    .order
                    .iter()
                    .enumerate()
                    .map(|(slot, &term)| q[slot] * crossing.basis.terms[term].deflection_shape[i])
                    .sum();
                PointSample {
                    afd: reference.deflection.map(|r| w / r),
                    afm: reference.moment.map(|r| m / r),
                    deflection: w * deflection_unit,
                    moment: m * moment_unit,
                    deflection_modal: modal,
                }
            })
            .collect();
        let mut phi = vec![0.0; n];
        for (slot, &term) in system.order.iter().enumerate() {
            phi[term] = q[slot];
        }
        Self {
            t,
            x: responses.position(t),
            z: q[n],
            z_ddot: a[n],
            interaction_force: responses.force(a),
            points,
            phi,
        }
    }
}

/// Which step ends a recording keeps: the first to enter each cell of the
/// grid `t_end / max_samples`, so that at most `max_samples + 1` are kept.
#[derive(Debug, Clone, Copy)]
pub struct Thinning {
    cell: f64,
    last_cell: f64,
}

impl Thinning {
    /// At most `max_samples` cells over `[0, t_end]`.
    pub fn new(t_end: f64, max_samples: usize) -> Self {
        Self {
            cell: t_end / max_samples as f64,
            last_cell: f64::NEG_INFINITY,
        }
    }

    /// Whether `t` opens a new cell; if so, it is taken.
    pub fn admits(&mut self, t: f64) -> bool {
        let cell = (t / self.cell).floor();
        if cell > self.last_cell {
            self.last_cell = cell;
            return true;
        }
        false
    }
}

/// Collects samples during a run.
pub struct Recorder {
    thinning: Thinning,
    samples: Vec<Sample>,
    peaks: Vec<Sample>,
}

impl Recorder {
    /// A recorder of at most `max_samples` step samples over `[0, t_end]`.
    pub fn new(t_end: f64, max_samples: usize) -> Self {
        Self {
            thinning: Thinning::new(t_end, max_samples),
            samples: Vec::new(),
            peaks: Vec::new(),
        }
    }

    /// Records the step's end if it opens a new cell (and the start of the
    /// first step).
    pub fn observe(&mut self, responses: &Responses<'_>, step: &Step<'_>) {
        if self.samples.is_empty() && self.thinning.admits(step.t0) {
            self.samples
                .push(Sample::of(responses, step.t0, step.q0, step.a0));
        }
        if self.thinning.admits(step.t1) {
            self.samples
                .push(Sample::of(responses, step.t1, step.q1, step.a1));
        }
    }

    /// Records a peak's state.
    pub fn add_peak(&mut self, responses: &Responses<'_>, t: f64, q: &[f64], a: &[f64]) {
        self.peaks.push(Sample::of(responses, t, q, a));
    }

    /// Every sample in time order. Peaks sort after step samples at equal
    /// times, and a sample whose nanosecond coincides with an earlier one is
    /// dropped (a peak replaces a step sample), so MCAP log times stay
    /// strictly increasing.
    pub fn finish(self) -> Vec<Sample> {
        let mut all: Vec<(Sample, bool)> = self
            .samples
            .into_iter()
            .map(|s| (s, false))
            .chain(self.peaks.into_iter().map(|s| (s, true)))
            .collect();
        all.sort_by(|a, b| a.0.t.total_cmp(&b.0.t).then(a.1.cmp(&b.1)));
        let mut kept: Vec<(Sample, bool)> = Vec::with_capacity(all.len());
        for item in all {
            match kept.last_mut() {
                Some(previous) if nanoseconds(previous.0.t) == nanoseconds(item.0.t) => {
                    if item.1 {
                        *previous = item;
                    }
                }
                _ => kept.push(item),
            }
        }
        kept.into_iter().map(|(s, _)| s).collect()
    }
}

fn nanoseconds(t: f64) -> f64 {
    (t * 1e9).round()
}
