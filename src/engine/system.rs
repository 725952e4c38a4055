//! [`MultiAxleSystem`]: the equations of [`super`] as `q'' = f(t, q, q')`
//! over the state `[Φ_1 .. Φ_N, q_1 .. q_n]`, bridge modes first.

use super::deck::Deck;
use super::vehicle::CrossingVehicle;
use crate::Error;
use rkn::DampedSecondOrderSystem;
use vehicle::Vehicle;

/// One wheel as the bridge and the vehicle see it.
#[derive(Debug, Clone, PartialEq)]
pub struct WheelCoupling {
    /// Its index, front axle first.
    pub index: usize,
    /// The axle it belongs to.
    pub axle: usize,
    /// `d_w`: metres behind the front axle.
    pub behind: f64,
    /// `c_w / b`: its lane.
    pub lane: f64,
    /// `Y_j(c_w)` per mode.
    pub shape: Vec<f64>,
    /// `f_j(c_w) / (ρ a b K_j)` per mode: the modal acceleration per unit
    /// force and unit `sin k_j x_w`.
    pub load: Vec<f64>,
    /// `e_w` over the vehicle's coordinates.
    pub contact: Vec<f64>,
    /// `k_w`.
    pub stiffness: f64,
    /// `c_w`.
    pub damping: f64,
    /// `F_w,static`.
    pub static_load: f64,
    /// `(cos k d_w, sin k d_w)` per distinct harmonic `k`: the wheel's phase
    /// behind the front axle, so that `sin k x_w` follows from the front
    /// axle's `sin k x, cos k x` by the angle-difference formula instead of
    /// a `sin_cos` per wheel and harmonic.
    pub rotation: Vec<(f64, f64)>,
    /// The road track it reads: left (`+y` of the centre line), right, or
    /// their mean on the centre line.
    pub side: road::Side,
}

/// The coupled equations of one crossing.
#[derive(Debug, Clone)]
pub struct MultiAxleSystem {
    /// `p_j²`.
    pub p2: Vec<f64>,
    /// `2 ζ_j p_j`.
    pub two_zeta_p: Vec<f64>,
    /// `k_j`.
    pub wavenumber: Vec<f64>,
    /// Each mode's index into `harmonics`.
    pub(super) harmonic_of_mode: Vec<usize>,
    /// The distinct `k_j`, so that each `sin k x` is evaluated once per wheel.
    pub(super) harmonics: Vec<f64>,
    /// The wheels, front axle first.
    pub wheels: Vec<WheelCoupling>,
    /// The vehicle's `M⁻¹`, `C` and `K` (rigid road), row-major.
    pub(super) mass_inverse: Vec<f64>,
    pub(super) damping: Vec<f64>,
    pub(super) stiffness: Vec<f64>,
    /// The vehicle's number of coordinates.
    pub vehicle_dofs: usize,
    /// `v`, m/s.
    pub speed: f64,
    /// `x_0`: the front axle at `t = 0`, m.
    pub start: f64,
    /// `a`, m.
    pub span: f64,
    /// The vehicle's weight, N.
    pub weight: f64,
    /// The road under the wheels (`[road]`, level without one).
    pub surface: road::Surface,
    /// The vehicle's coordinates at `t = 0`: its static equilibrium on the
    /// road under its wheels, `K q₀ = −Σ_w e_w k_w h_w` (zero on a level
    /// road), plus [`Self::initial_offset`].
    pub initial: Vec<f64>,
    /// The vehicle's start away from that equilibrium (the paper's `z₀`).
    pub initial_offset: Vec<f64>,
    /// Whether the road is level everywhere.
    pub(super) flat: bool,
    /// How much further the deck under each wheel moves with the modes the
    /// truncation estimate adds ([`super::truncation`]); none in a run.
    pub shift: Option<std::sync::Arc<super::truncation::Probe>>,
    /// The vehicle's `K` on a rigid road, for its equilibrium on a road.
    assembled_stiffness: nalgebra::DMatrix<f64>,
}

impl MultiAxleSystem {
    /// The system of `vehicle` on `deck`, with damping ratio `zeta[j]` for
    /// each retained mode (by frequency), on the road `surface`.
    pub fn new(
        deck: &Deck,
        vehicle: &CrossingVehicle,
        zeta: &[f64],
        surface: road::Surface,
        (span, width): (f64, f64),
    ) -> Result<Self, Error> {
        let assembled = &vehicle.model;
        let n = assembled.dofs.len();
        if n > MAX_VEHICLE_DOFS {
            return Err(Error::Usage(format!(
                "the vehicle has {n} degrees of freedom; at most {MAX_VEHICLE_DOFS} are supported"
            )));
        }
        let modes = &deck.modes;
        let lane_index = deck.lane_of_wheels(&vehicle.wheel_lanes(width));
        let mut harmonics: Vec<f64> = modes.wavenumber.clone();
        harmonics.sort_by(f64::total_cmp);
        harmonics.dedup();
        let wheels = assembled
            .wheels
            .iter()
            .zip(&lane_index)
            .enumerate()
            .map(|(index, (wheel, &l))| WheelCoupling {
                index,
                axle: wheel.axle,
                behind: wheel.position,
                lane: deck.lanes[l],
                shape: modes.shape[l].clone(),
                load: modes.load[l]
                    .iter()
                    .zip(&modes.modal_mass)
                    .map(|(f, m)| f / m)
                    .collect(),
                contact: wheel.contact.iter().copied().collect(),
                stiffness: wheel.stiffness,
                damping: wheel.damping,
                static_load: wheel.static_load,
                rotation: harmonics
                    .iter()
                    .map(|k| {
                        let (s, c) = (k * wheel.position).sin_cos();
                        (c, s)
                    })
                    .collect(),
                side: match wheel.offset {
                    o if o > 0.0 => road::Side::Left,
                    o if o < 0.0 => road::Side::Right,
                    _ => road::Side::Mean,
                },
            })
            .collect::<Vec<WheelCoupling>>();
        let mut initial = initial_state(assembled, &wheels, &surface, vehicle.start);
        for (q, offset) in initial.iter_mut().zip(&vehicle.initial_offset) {
            *q += offset;
        }
        let mass_inverse = match n {
            0 => nalgebra::DMatrix::zeros(0, 0),
            _ => assembled
                .mass
                .clone()
                .try_inverse()
                .expect("a vehicle's mass matrix is positive definite"),
        };
        let row_major = |m: &nalgebra::DMatrix<f64>| m.transpose().iter().copied().collect();
        let harmonic_of_mode = modes
            .wavenumber
            .iter()
            .map(|k| harmonics.iter().position(|h| h == k).expect("listed"))
            .collect();
        Ok(Self {
            p2: modes.omega.iter().map(|p| p * p).collect(),
            two_zeta_p: zeta
                .iter()
                .zip(&modes.omega)
                .map(|(z, p)| 2.0 * z * p)
                .collect(),
            wavenumber: modes.wavenumber.clone(),
            harmonic_of_mode,
            harmonics,
            wheels,
            mass_inverse: row_major(&mass_inverse),
            damping: row_major(&assembled.damping),
            stiffness: row_major(&assembled.stiffness),
            vehicle_dofs: n,
            speed: vehicle.speed,
            start: vehicle.start,
            span,
            weight: assembled.weight,
            flat: surface.is_flat(),
            shift: None,
            surface,
            initial,
            initial_offset: vehicle.initial_offset.clone(),
            assembled_stiffness: assembled.stiffness.clone(),
        })
    }

    /// Puts the vehicle on the road `surface`: the static equilibrium on it
    /// that the crossing starts from (plus the vehicle's initial offset).
    pub fn set_road(&mut self, surface: road::Surface) {
        self.flat = surface.is_flat();
        self.surface = surface;
        self.initial = initial_state_of(
            &self.assembled_stiffness,
            &self.wheels,
            &self.surface,
            self.start,
        );
        for (q, offset) in self.initial.iter_mut().zip(&self.initial_offset) {
            *q += offset;
        }
    }

    /// This system as the perturbation a deck shifted by `probe` under the
    /// wheels causes: no static loads, no road, at rest at the start (the
    /// equations are linear in all three, so the perturbed response less the
    /// run's is this one's).
    pub fn perturbed_by(&mut self, probe: std::sync::Arc<super::truncation::Probe>) {
        for wheel in &mut self.wheels {
            wheel.static_load = 0.0;
        }
        self.set_road(road::Surface::flat());
        self.initial = vec![0.0; self.vehicle_dofs];
        self.initial_offset = self.initial.clone();
        self.shift = Some(probe);
    }

    /// The vehicle's `M⁻¹` and rigid-road `K`.
    pub fn vehicle_matrices(&self) -> (nalgebra::DMatrix<f64>, nalgebra::DMatrix<f64>) {
        let n = self.vehicle_dofs;
        (
            nalgebra::DMatrix::from_row_slice(n, n, &self.mass_inverse),
            nalgebra::DMatrix::from_row_slice(n, n, &self.stiffness),
        )
    }

    /// The vehicle's `C` on a rigid road (its contacts' dampers included).
    pub fn vehicle_damping(&self) -> nalgebra::DMatrix<f64> {
        let n = self.vehicle_dofs;
        nalgebra::DMatrix::from_row_slice(n, n, &self.damping)
    }

    /// Whether any damper acts: the bridge's, a suspension's or a tyre's.
    /// Undamped, the accelerations do not read the velocities, and the
    /// adaptive RKN6(4) pair applies.
    pub fn is_damped(&self) -> bool {
        self.two_zeta_p.iter().any(|&c| c != 0.0)
            || self.damping.iter().any(|&c| c != 0.0)
            || self.wheels.iter().any(|w| w.damping != 0.0)
    }

    /// The number of bridge modes; the vehicle's coordinates follow them.
    pub fn modes(&self) -> usize {
        self.p2.len()
    }

    /// The time at which the last axle leaves `x = a`.
    pub fn end_time(&self) -> f64 {
        let last = self.wheels.iter().map(|w| w.behind).fold(0.0, f64::max);
        (self.span + last - self.start) / self.speed
    }

    /// `x_w` of `wheel` at `t`.
    pub fn wheel_position(&self, wheel: &WheelCoupling, t: f64) -> f64 {
        self.start + self.speed * t - wheel.behind
    }

    /// `(r_w, r_w')` of `wheel` at `t`: the deck under it, or 0 off the deck.
    pub fn deck_under(&self, wheel: &WheelCoupling, t: f64, q: &[f64], v: &[f64]) -> (f64, f64) {
        let x = self.wheel_position(wheel, t);
        if x > 0.0 && x < self.span {
            self.deck_at(wheel, x, q, v)
        } else {
            (0.0, 0.0)
        }
    }

    /// `(r, r')` on `wheel`'s lane at `x`, from the modes.
    fn deck_at(&self, wheel: &WheelCoupling, x: f64, q: &[f64], v: &[f64]) -> (f64, f64) {
        let mut trig = Trig::empty();
        trig.set(&self.harmonics, x);
        self.deck_with(wheel, &trig, q, v)
    }

    /// The front axle's `(sin k x, cos k x)` at `t`, to be shifted to each
    /// wheel by [`Trig::set_behind`].
    pub(super) fn front_trig(&self, t: f64) -> Trig {
        let mut front = Trig::empty();
        front.set(&self.harmonics, self.start + self.speed * t);
        front
    }

    fn deck_with(&self, wheel: &WheelCoupling, trig: &Trig, q: &[f64], v: &[f64]) -> (f64, f64) {
        let n = self.modes();
        let (mut r, mut rate) = (0.0, 0.0);
        let modes = self.harmonic_of_mode.iter().zip(&self.wavenumber);
        for (((&h, &k), &y), (&q, &v)) in modes.zip(&wheel.shape).zip(q[..n].iter().zip(&v[..n])) {
            let (s, c) = trig.get(h, k);
            r += y * s * q;
            rate += y * (s * v + self.speed * k * c * q);
        }
        (r, rate)
    }

    /// Each wheel's contact force at `t` over `span`: on the deck or on the
    /// rigid road, and 0 for a wheel off the ground.
    pub fn contact_forces_with(
        &self,
        span: &Span<'_>,
        t: f64,
        q: &[f64],
        v: &[f64],
        out: &mut [f64],
    ) {
        let n = self.modes();
        let front = self.front_trig(t);
        let mut trig = Trig::empty();
        for (w, (wheel, force)) in self.wheels.iter().zip(out.iter_mut()).enumerate() {
            if span.flies(w) {
                *force = 0.0;
                continue;
            }
            let x = self.wheel_position(wheel, t);
            let place = (x, self.wheel_position(wheel, span.mid));
            let (g, rate) =
                self.ground_under(wheel, place, span.on[w], (&front, &mut trig), (q, v));
            *force = self.contact_force(wheel, &q[n..], &v[n..], g, rate);
        }
    }

    /// Each wheel's contact force `F_w` at `t`, compression positive.
    pub fn contact_forces(&self, t: f64, q: &[f64], v: &[f64], out: &mut [f64]) {
        let n = self.modes();
        for (wheel, force) in self.wheels.iter().zip(out.iter_mut()) {
            let deck = self.deck_under(wheel, t, q, v);
            let x = self.wheel_position(wheel, t);
            let (g, rate) = self.ground(wheel, (x, x), deck);
            *force = self.contact_force(wheel, &q[n..], &v[n..], g, rate);
        }
    }

    /// `(g, g')` under `wheel` at `x`: the deck's `(r, r')` when it is `on`
    /// the deck (its `sin k x` shifted from the front axle's `trigs.0` into
    /// `trigs.1`), less the road ([`Self::ground`]).
    pub(super) fn ground_under(
        &self,
        wheel: &WheelCoupling,
        (x, x_mid): (f64, f64),
        on: bool,
        (front, trig): (&Trig, &mut Trig),
        (q, v): (&[f64], &[f64]),
    ) -> (f64, f64) {
        let deck = if on {
            trig.set_behind(front, wheel, x);
            self.deck_with(wheel, trig, q, v)
        } else {
            (0.0, 0.0)
        };
        self.ground(wheel, (x, x_mid), deck)
    }

    /// `(g, g')`: how far the ground under `wheel` at `x` has moved down,
    /// and how fast, from the deck's `(r, r')` less the road's elevation
    /// `h` (positive up) and its rate `v h'`.
    ///
    /// `x_mid` is the wheel's position inside the span being integrated:
    /// the road's jumps (steps, joints) are taken as they are there, so that
    /// a span's ends see the road's one-sided limits.
    fn ground(
        &self,
        wheel: &WheelCoupling,
        (x, x_mid): (f64, f64),
        (r, rate): (f64, f64),
    ) -> (f64, f64) {
        let (mut g, mut g_rate) = (r, rate);
        if !self.flat {
            let (h, slope) = self.surface.at_within(wheel.side, x, x_mid);
            g -= h;
            g_rate -= self.speed * slope;
        }
        if let Some(probe) = &self.shift {
            let t = (x + wheel.behind - self.start) / self.speed;
            let (d, rate) = probe.shift_at(wheel.index, t);
            g += d;
            g_rate += rate;
        }
        (g, g_rate)
    }

    fn contact_force(
        &self,
        wheel: &WheelCoupling,
        qv: &[f64],
        vv: &[f64],
        r: f64,
        rate: f64,
    ) -> f64 {
        let stretch = dot(&wheel.contact, qv) - r;
        let stretch_rate = dot(&wheel.contact, vv) - rate;
        wheel.static_load + wheel.stiffness * stretch + wheel.damping * stretch_rate
    }

    /// `out = −M_row · x` for each row of a row-major `n × n` matrix.
    fn subtract_product(matrix: &[f64], x: &[f64], out: &mut [f64]) {
        let n = x.len();
        if n == 0 {
            return;
        }
        for (row, o) in matrix.chunks_exact(n).zip(out.iter_mut()) {
            *o -= dot(row, x);
        }
    }
}

impl MultiAxleSystem {
    /// Which wheels are on the deck at `t` (`0 < x_w < a`).
    pub fn on_deck(&self, t: f64) -> Vec<bool> {
        let mut on = Vec::with_capacity(self.wheels.len());
        self.on_deck_into(t, &mut on);
        on
    }

    /// [`Self::on_deck`] into `on`, reusing its storage.
    pub fn on_deck_into(&self, t: f64, on: &mut Vec<bool>) {
        on.clear();
        on.extend(self.wheels.iter().map(|w| {
            let x = self.wheel_position(w, t);
            x > 0.0 && x < self.span
        }));
    }

    /// The spans of `[0, end_time]` between wheels entering or leaving the
    /// deck, each with the wheels on it: within a span the equations are
    /// smooth, so an integration restarts at each boundary and no step
    /// straddles one.
    pub fn segments(&self) -> Vec<(f64, f64, Vec<bool>)> {
        let end = self.end_time();
        let mut times = vec![0.0, end];
        // The road's kinks too: its features' ends, through the envelope.
        let kinks = self.surface.kinks();
        for wheel in &self.wheels {
            for &x in [0.0, self.span].iter().chain(&kinks) {
                let t = (x + wheel.behind - self.start) / self.speed;
                if t > 0.0 && t < end {
                    times.push(t);
                }
            }
        }
        times.sort_by(f64::total_cmp);
        times.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * end);
        times
            .windows(2)
            .map(|w| (w[0], w[1], self.on_deck(0.5 * (w[0] + w[1]))))
            .collect()
    }

    /// Whether the vehicle rests in its static equilibrium from the start
    /// until `t1`, so that integrating it there changes nothing: no wheel
    /// on the deck over the span ending at `t1` (`on`), the road level at
    /// zero behind the front wheel's position at `t1`, and no initial
    /// offset. It then holds from `t = 0`, as the wheels only move forward.
    pub fn rests_until(&self, t1: f64, on: &[bool]) -> bool {
        let front = self
            .wheels
            .iter()
            .map(|w| self.wheel_position(w, t1))
            .fold(f64::NEG_INFINITY, f64::max);
        // `t1` is a wheel's entry, where `front` is 0 up to rounding.
        !on.iter().any(|&o| o)
            && front <= 1e-9 * self.span
            && self.initial_offset.iter().all(|&x| x == 0.0)
            && self.surface.level_before(front)
    }

    /// Whether the bridge is at rest in the state `(q, v)`: every modal
    /// coordinate and rate exactly 0, as before the first wheel reaches the
    /// deck (and not in a gap between axles longer than the span, where it
    /// vibrates freely).
    pub fn bridge_at_rest(&self, q: &[f64], v: &[f64]) -> bool {
        let n = self.modes();
        q[..n].iter().chain(&v[..n]).all(|&x| x == 0.0)
    }

    /// The accelerations over `span`: its wheels on the deck, and those off
    /// the ground.
    pub fn accel_with(&self, span: &Span<'_>, t: f64, q: &[f64], v: &[f64], out: &mut [f64]) {
        self.accel_and_forces_with(span, t, q, v, out, None);
    }

    /// `(F_w, δ_w)` of wheel `w` at `t` over `span`: its linear
    /// contact force (what it would carry in contact) and its compression
    /// `δ_w = F_w,static/k_w + e_wᵀq − g_w` ([`super::contact`]).
    pub fn wheel_reading(
        &self,
        w: usize,
        span: &Span<'_>,
        t: f64,
        q: &[f64],
        v: &[f64],
    ) -> (f64, f64) {
        let wheel = &self.wheels[w];
        let n = self.modes();
        let x = self.wheel_position(wheel, t);
        let deck = if span.on[w] {
            self.deck_at(wheel, x, q, v)
        } else {
            (0.0, 0.0)
        };
        let x_mid = self.wheel_position(wheel, span.mid);
        let (g, rate) = self.ground(wheel, (x, x_mid), deck);
        let force = self.contact_force(wheel, &q[n..], &v[n..], g, rate);
        let compression = wheel.static_load / wheel.stiffness + dot(&wheel.contact, &q[n..]) - g;
        (force, compression)
    }

    /// [`Self::accel_with`], and each wheel's contact force into `forces`
    /// when given (as [`Self::contact_forces_with`], without reading the
    /// deck twice).
    pub fn accel_and_forces_with(
        &self,
        span: &Span<'_>,
        t: f64,
        q: &[f64],
        v: &[f64],
        out: &mut [f64],
        mut forces: Option<&mut [f64]>,
    ) {
        let n = self.modes();
        let nv = self.vehicle_dofs;
        let (qv, vv) = (&q[n..], &v[n..]);
        let free = out[..n].iter_mut().zip(&self.p2).zip(&self.two_zeta_p);
        for (((o, p2), c), (q, v)) in free.zip(q.iter().zip(v)) {
            *o = -p2 * q - c * v;
        }
        let (mut small, mut large) = ([0.0; 16], Vec::new());
        let force: &mut [f64] = if nv <= small.len() {
            &mut small[..nv]
        } else {
            large.resize(nv, 0.0);
            &mut large
        };
        Self::subtract_product(&self.damping, vv, force);
        Self::subtract_product(&self.stiffness, qv, force);
        let front = self.front_trig(t);
        let mut trig = Trig::empty();
        let flat = self.flat;
        for (w, wheel) in self.wheels.iter().enumerate() {
            let on = span.on[w];
            if span.flies(w) {
                // No contact force: the vehicle carries its share of the
                // weight unsupported, and the bridge feels nothing.
                let lift = wheel.static_load
                    + wheel.stiffness * dot(&wheel.contact, qv)
                    + wheel.damping * dot(&wheel.contact, vv);
                for (f, e) in force.iter_mut().zip(&wheel.contact) {
                    *f += e * lift;
                }
                if let Some(forces) = forces.as_deref_mut() {
                    forces[w] = 0.0;
                }
                continue;
            }
            let x = self.wheel_position(wheel, t);
            if !on && flat {
                if let Some(forces) = forces.as_deref_mut() {
                    forces[w] = self.contact_force(wheel, qv, vv, 0.0, 0.0);
                }
                continue;
            }
            let place = (x, self.wheel_position(wheel, span.mid));
            let (g, rate) = self.ground_under(wheel, place, on, (&front, &mut trig), (q, v));
            for (f, e) in force.iter_mut().zip(&wheel.contact) {
                *f += e * (wheel.stiffness * g + wheel.damping * rate);
            }
            let contact = self.contact_force(wheel, qv, vv, g, rate);
            if let Some(forces) = forces.as_deref_mut() {
                forces[w] = contact;
            }
            if !on {
                continue;
            }
            let modes = out[..n]
                .iter_mut()
                .zip(&wheel.load)
                .zip(&self.harmonic_of_mode);
            for (((o, load), &h), &k) in modes.zip(&self.wavenumber) {
                *o += contact * load * trig.get(h, k).0;
            }
        }
        for (i, o) in out[n..].iter_mut().enumerate() {
            *o = dot(&self.mass_inverse[i * nv..(i + 1) * nv], force);
        }
    }
}

/// `(sin k x, cos k x)` of each distinct harmonic at one wheel, cached for
/// the first [`Trig::CACHED`] harmonics (the rest are evaluated on demand,
/// a `sin_cos` per mode per wheel: at 8 cached, a 45-mode, nine-harmonic
/// evaluation cost 1.8 times as much).
/// Small, so that making one per evaluation costs next to nothing.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Trig {
    x: f64,
    values: [(f64, f64); Trig::CACHED],
}

impl Trig {
    const CACHED: usize = 16;

    pub(super) fn empty() -> Self {
        Self {
            x: 0.0,
            values: [(0.0, 0.0); Self::CACHED],
        }
    }

    fn set(&mut self, harmonics: &[f64], x: f64) {
        self.x = x;
        for (v, k) in self.values.iter_mut().zip(harmonics) {
            *v = (k * x).sin_cos();
        }
    }

    /// The values at `wheel`, at `x`, from the front axle's: shifted back by
    /// its `rotation`, `sin(a − b) = sin a cos b − cos a sin b`, and likewise.
    pub(super) fn set_behind(&mut self, front: &Trig, wheel: &WheelCoupling, x: f64) {
        self.x = x;
        let shifted = self
            .values
            .iter_mut()
            .zip(&front.values)
            .zip(&wheel.rotation);
        for ((v, &(s, c)), &(cd, sd)) in shifted {
            *v = (s * cd - c * sd, c * cd + s * sd);
        }
    }

    pub(super) fn get(&self, harmonic: usize, k: f64) -> (f64, f64) {
        match self.values.get(harmonic) {
            Some(v) => *v,
            None => (k * self.x).sin_cos(),
        }
    }
}

/// The vehicle's static equilibrium on the road under its wheels at the
/// start (a rigid road there: each wheel's ground is `g = −h`), solving
/// `K q = Σ_w e_w k_w g_w` with the rigid-road `K`.
fn initial_state(
    assembled: &Vehicle,
    wheels: &[WheelCoupling],
    surface: &road::Surface,
    start: f64,
) -> Vec<f64> {
    initial_state_of(&assembled.stiffness, wheels, surface, start)
}

fn initial_state_of(
    stiffness: &nalgebra::DMatrix<f64>,
    wheels: &[WheelCoupling],
    surface: &road::Surface,
    start: f64,
) -> Vec<f64> {
    let n = stiffness.nrows();
    if surface.is_flat() || n == 0 {
        return vec![0.0; n];
    }
    let mut load = nalgebra::DVector::zeros(n);
    for wheel in wheels {
        let (h, _) = surface.at(wheel.side, start - wheel.behind);
        for (l, e) in load.iter_mut().zip(&wheel.contact) {
            *l -= e * wheel.stiffness * h;
        }
    }
    let solved = stiffness
        .clone()
        .lu()
        .solve(&load)
        .expect("a vehicle that is not a mechanism has a regular stiffness");
    solved.iter().copied().collect()
}

/// The largest number of vehicle coordinates the equations accept.
pub const MAX_VEHICLE_DOFS: usize = 64;

impl DampedSecondOrderSystem for MultiAxleSystem {
    fn dimension(&self) -> usize {
        self.modes() + self.vehicle_dofs
    }

    fn accel(&self, t: f64, q: &[f64], v: &[f64], out: &mut [f64]) {
        let on = self.on_deck(t);
        self.accel_with(&Span::grounded(&on, t), t, q, v, out);
    }

    fn velocity_dependent(&self) -> bool {
        self.is_damped()
    }
}

/// What holds over a span of the integration: the wheels on the deck, those
/// off the ground, and a time inside it (where the road's jumps are read).
#[derive(Debug, Clone, Copy)]
pub struct Span<'a> {
    /// The wheels on the deck.
    pub on: &'a [bool],
    /// The wheels off the ground (empty: none).
    pub flying: &'a [bool],
    /// A time inside the span, s.
    pub mid: f64,
}

impl<'a> Span<'a> {
    /// Every wheel on the ground, the span around `mid`.
    pub fn grounded(on: &'a [bool], mid: f64) -> Self {
        Self {
            on,
            flying: &[],
            mid,
        }
    }

    /// Whether wheel `w` is off the ground.
    pub fn flies(&self, w: usize) -> bool {
        self.flying.get(w) == Some(&true)
    }
}

/// The system over one of its [`MultiAxleSystem::segments`], or the part
/// of one between contact events: the wheels on the deck and those in
/// flight fixed, so that the equations are smooth up to both ends.
#[derive(Debug, Clone, Copy)]
pub struct Segment<'a> {
    /// The crossing.
    pub system: &'a MultiAxleSystem,
    /// What holds over it.
    pub span: Span<'a>,
}

impl DampedSecondOrderSystem for Segment<'_> {
    fn dimension(&self) -> usize {
        self.system.dimension()
    }

    fn accel(&self, t: f64, q: &[f64], v: &[f64], out: &mut [f64]) {
        self.system.accel_with(&self.span, t, q, v, out);
    }

    fn velocity_dependent(&self) -> bool {
        self.system.is_damped()
    }
}

pub(super) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
