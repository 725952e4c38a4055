//! Time histories of a crossing, for the MCAP: the state and the responses
//! at step ends, thinned evenly in time to at most `output.max_samples`
//! ([`Thinning`]), so that the memory held does not grow with the step
//! count. The peaks of the summary are refined between these samples, so
//! no sample exceeds them.

use super::crossing::Crossing;

/// Thins instants evenly in time: an instant is kept when it is the first
/// to enter a new cell of the grid `t_end / max_samples`, so a run of fewer
/// steps keeps them all, and the memory held never exceeds the cap.
#[derive(Debug, Clone)]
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

/// One wheel at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelSample {
    /// The axle it belongs to, front first.
    pub axle: usize,
    /// Its position over `a` (negative on the approach, above 1 past the
    /// end).
    pub x: f64,
    /// Its lane, `y/b`.
    pub y: f64,
    /// Its contact force, compression positive, in the config's force units.
    pub force: f64,
    /// Whether it is on the ground (always, under `solver.contact = "linear"`).
    pub in_contact: bool,
    /// Its gap above the ground, m (0 in contact).
    pub gap: f64,
}

/// One output point at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointValues {
    /// `W` by the mode-acceleration split.
    pub deflection: f64,
    /// `M_x` per unit width.
    pub moment: f64,
    /// `Σ Φ_j Y_j sin(k_j a/2)`: the mode-displacement deflection.
    pub deflection_modal: f64,
}

/// The crossing at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleSample {
    /// Time, s.
    pub t: f64,
    /// The front axle's position over `a`.
    pub x: f64,
    /// The vehicle's coordinates from its static equilibrium, positive down,
    /// in the order of its DOF names.
    pub dofs: Vec<f64>,
    /// Their velocities.
    pub dof_velocities: Vec<f64>,
    /// Their accelerations.
    pub dof_accelerations: Vec<f64>,
    /// The total contact force over the vehicle's weight.
    pub interaction_force: f64,
    /// Each wheel.
    pub wheels: Vec<WheelSample>,
    /// Each output point.
    pub points: Vec<PointValues>,
    /// The modal coordinates `Φ_j`, by frequency.
    pub phi: Vec<f64>,
}

/// The state of one instant, as the sampler holds it.
pub(super) struct Instant<'a> {
    pub t: f64,
    pub q: &'a [f64],
    pub v: &'a [f64],
    pub acc: &'a [f64],
    pub forces: &'a [f64],
    pub positions: &'a [f64],
    /// The followed quantities, in [`super::Layout`] order.
    pub values: &'a [f64],
    /// Each wheel's gap, m.
    pub gaps: &'a [f64],
    /// Each wheel off the ground.
    pub flying: &'a [bool],
}

/// Collects the samples of one run.
pub struct VehicleRecorder {
    thinning: Thinning,
    samples: Vec<VehicleSample>,
    peaks: Vec<VehicleSample>,
    /// Bytes held so far, and whether recording stopped at the limit.
    bytes: usize,
    overflowed: bool,
}

impl VehicleRecorder {
    /// At most `max_samples` (and the start) over `[0, t_end]`.
    pub fn new(t_end: f64, max_samples: usize) -> Self {
        Self {
            thinning: Thinning::new(t_end, max_samples),
            samples: Vec::new(),
            peaks: Vec::new(),
            bytes: 0,
            overflowed: false,
        }
    }

    /// Whether nothing is recorded yet.
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// Records `now` if it opens a new cell of time, and is not within a
    /// nanosecond of the last sample (MCAP log times increase strictly).
    pub(super) fn offer(&mut self, crossing: &Crossing, now: &Instant<'_>) {
        let nanosecond = |t: f64| (t * 1e9).round();
        if let Some(last) = self.samples.last()
            && nanosecond(last.t) >= nanosecond(now.t)
        {
            return;
        }
        if self.overflowed || !self.thinning.admits(now.t) {
            return;
        }
        let sample = sample(crossing, now);
        self.bytes += bytes(&sample);
        if self.bytes > super::crossing::MAX_RUN_MEMORY / 2 {
            self.overflowed = true;
            self.samples.clear();
            return;
        }
        self.samples.push(sample);
    }

    /// Whether recording stopped at half of
    /// [`super::crossing::MAX_RUN_MEMORY`].
    pub fn overflowed(&self) -> bool {
        self.overflowed
    }

    /// Adds `now`, a peak's instant, whatever the thinning: the recorded
    /// histories then reach every reported peak.
    pub(super) fn add_peak(&mut self, crossing: &Crossing, now: &Instant<'_>) {
        self.peaks.push(sample(crossing, now));
    }

    /// The samples and the peaks', in time order, one per nanosecond (MCAP
    /// log times increase strictly).
    /// A peak is kept over a step's sample in the same nanosecond.
    pub fn finish(self) -> Vec<VehicleSample> {
        let nanosecond = |t: f64| (t * 1e9).round();
        let mut all: Vec<(bool, VehicleSample)> = self
            .samples
            .into_iter()
            .map(|s| (false, s))
            .chain(self.peaks.into_iter().map(|s| (true, s)))
            .collect();
        all.sort_by(|a, b| a.1.t.total_cmp(&b.1.t));
        let mut out: Vec<(bool, VehicleSample)> = Vec::with_capacity(all.len());
        for (peak, sample) in all {
            match out.last_mut() {
                Some(last) if nanosecond(last.1.t) == nanosecond(sample.t) => {
                    if peak && !last.0 {
                        *last = (peak, sample);
                    }
                }
                _ => out.push((peak, sample)),
            }
        }
        out.into_iter().map(|(_, s)| s).collect()
    }
}

/// The heap and inline bytes of one sample.
fn bytes(s: &VehicleSample) -> usize {
    std::mem::size_of::<VehicleSample>()
        + 8 * (s.dofs.len() + s.dof_velocities.len() + s.dof_accelerations.len() + s.phi.len())
        + s.wheels.len() * std::mem::size_of::<WheelSample>()
        + s.points.len() * std::mem::size_of::<PointValues>()
}

fn sample(crossing: &Crossing, now: &Instant<'_>) -> VehicleSample {
    let system = &crossing.system;
    let n = system.modes();
    let layout = crossing.layout();
    let wheels = system
        .wheels
        .iter()
        .zip(now.forces.iter().zip(now.positions))
        .zip(now.gaps.iter().zip(now.flying))
        .map(|((wheel, (&force, &x)), (&gap, &flying))| WheelSample {
            axle: wheel.axle,
            x,
            y: wheel.lane,
            force,
            in_contact: !flying,
            gap,
        })
        .collect();
    let points = (0..layout.points)
        .map(|i| {
            let k = layout.point(i);
            PointValues {
                deflection: now.values[k],
                moment: now.values[k + 2],
                deflection_modal: crossing.modal_deflection(i, &now.q[..n]),
            }
        })
        .collect();
    VehicleSample {
        t: now.t,
        x: (system.start + system.speed * now.t) / system.span,
        dofs: now.q[n..].to_vec(),
        dof_velocities: now.v[n..].to_vec(),
        dof_accelerations: now.acc[n..].to_vec(),
        interaction_force: now.values[0],
        wheels,
        points,
        phi: crossing.deck.retained_coordinates(&now.q[..n]),
    }
}
