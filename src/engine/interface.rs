//! What the bridge and the vehicle exchange at one instant, with its rate:
//! the ground under each wheel for the vehicle, the modal loads for the
//! bridge ([`super`]'s equations, differentiated once more in time),
//!
//! $$ g_w = r_w - z(x_w), \quad g_w'' = \sum_j Y_j(c_w)\big(\sin k_j x_w\, Φ_j''
//!        + 2 v k_j \cos k_j x_w\, Φ_j' - v^2 k_j^2 \sin k_j x_w\, Φ_j\big) - v^2 z''(x_w), $$
//! $$ F_w' = k_w (e_w^T q' - g_w') + c_w (e_w^T q'' - g_w''), \qquad
//!    f_j' = \sum_{w \,\text{on the deck}} L_{jw}\big(v k_j \cos k_j x_w\, F_w + \sin k_j x_w\, F_w'\big), $$
//!
//! with `Φ''` and `q''` from the equations of motion at the same state, so
//! everything is explicit in it. A wheel in flight carries nothing and its
//! tyre follows the wheel, `g_w = e_wᵀq + F_w,static/k_w`, so that the
//! vehicle's rigid-road dynamics hold for it too. These are the end values
//! and slopes of the cubic-Hermite interface of the exponential step
//! ([`super::exponential`], `docs/model.md` §6).

use super::system::{MultiAxleSystem, Span, Trig, dot};

/// The interface at one instant.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Interface {
    /// `(g_w, g_w')` per wheel: the ground under it, positive down, m.
    pub ground: Vec<[f64; 2]>,
    /// `(F_w, F_w')` per wheel: its contact force, N.
    pub force: Vec<[f64; 2]>,
    /// `(f_j, f_j')` per mode: the modal load per unit modal mass.
    pub modal: Vec<[f64; 2]>,
    /// `g_w''` per wheel.
    curvature: Vec<f64>,
    /// `Φ_j''` per mode (scratch).
    modal_acceleration: Vec<f64>,
    /// Each wheel's `(sin, cos)` of each harmonic.
    trig: Vec<Trig>,
}

impl Interface {
    /// Storage for `system`.
    pub fn new(system: &MultiAxleSystem) -> Self {
        let wheels = system.wheels.len();
        Self {
            ground: vec![[0.0; 2]; wheels],
            force: vec![[0.0; 2]; wheels],
            modal: vec![[0.0; 2]; system.modes()],
            curvature: vec![0.0; wheels],
            modal_acceleration: vec![0.0; system.modes()],
            trig: (0..wheels).map(|_| Trig::empty()).collect(),
        }
    }

    /// The largest change from `other`, as a share of `scale` newtons: of
    /// each wheel's force, its rate times `h`, and its ground through the
    /// tyre (`k_w g_w`, `(k_w h + c_w) g_w'`).
    pub fn change_from(&self, other: &Self, system: &MultiAxleSystem, h: f64, scale: f64) -> f64 {
        let mut largest = 0.0_f64;
        for (w, wheel) in system.wheels.iter().enumerate() {
            let (f, g) = (self.force[w], self.ground[w]);
            let (fo, go) = (other.force[w], other.ground[w]);
            largest = largest
                .max((f[0] - fo[0]).abs())
                .max(h * (f[1] - fo[1]).abs())
                .max(wheel.stiffness * (g[0] - go[0]).abs())
                .max((wheel.stiffness * h + wheel.damping) * (g[1] - go[1]).abs());
        }
        largest / scale
    }
}

impl Interface {
    /// Each wheel's `(g, g', F, F')`, in wheel order.
    pub fn packed(&self) -> Vec<f64> {
        self.ground
            .iter()
            .zip(&self.force)
            .flat_map(|(g, f)| [g[0], g[1], f[0], f[1]])
            .collect()
    }

    /// Sets each wheel's `(g, g', F, F')` from `z` ([`Self::packed`]) and
    /// the modal loads from the forces, at the wheels' positions this
    /// interface was evaluated at.
    pub fn unpack(&mut self, z: &[f64], system: &MultiAxleSystem, span: &Span<'_>) {
        for (w, chunk) in z.chunks_exact(4).enumerate() {
            self.ground[w] = [chunk[0], chunk[1]];
            self.force[w] = [chunk[2], chunk[3]];
        }
        for m in &mut self.modal {
            *m = [0.0; 2];
        }
        for (w, wheel) in system.wheels.iter().enumerate() {
            if span.flies(w) || !span.on[w] {
                continue;
            }
            let [force, rate] = self.force[w];
            for (j, m) in self.modal.iter_mut().enumerate() {
                let k = system.wavenumber[j];
                let (s, c) = self.trig[w].get(system.harmonic_of_mode[j], k);
                m[0] += wheel.load[j] * s * force;
                m[1] += wheel.load[j] * (system.speed * k * c * force + s * rate);
            }
        }
    }
}

impl MultiAxleSystem {
    /// The interface at `t` over `span` from the state `(q, v)`, into `out`.
    pub fn interface(
        &self,
        span: &Span<'_>,
        t: f64,
        (q, v): (&[f64], &[f64]),
        out: &mut Interface,
    ) {
        let n = self.modes();
        self.ground_and_forces(span, t, (q, v), out);
        let mut phi2 = std::mem::take(&mut out.modal_acceleration);
        phi2.resize(n, 0.0);
        for (j, a) in phi2.iter_mut().enumerate() {
            *a = out.modal[j][0] - self.p2[j] * q[j] - self.two_zeta_p[j] * v[j];
        }
        let mut vehicle_acceleration = [0.0; super::MAX_VEHICLE_DOFS];
        let qv2 = &mut vehicle_acceleration[..self.vehicle_dofs];
        self.vehicle_acceleration(&q[n..], &v[n..], &out.ground, qv2);
        self.ground_curvatures(span, t, (q, v, &phi2), qv2, out);
        self.force_rates(span, &v[n..], qv2, out);
        out.modal_acceleration = phi2;
    }

    /// `(g, g')` and `F` of every wheel, its harmonics' `(sin, cos)`, and
    /// the modal loads `f_j`.
    fn ground_and_forces(
        &self,
        span: &Span<'_>,
        t: f64,
        (q, v): (&[f64], &[f64]),
        out: &mut Interface,
    ) {
        let n = self.modes();
        let (qv, vv) = (&q[n..], &v[n..]);
        let front = self.front_trig(t);
        for m in &mut out.modal {
            *m = [0.0; 2];
        }
        for (w, wheel) in self.wheels.iter().enumerate() {
            if span.flies(w) {
                let follows = if wheel.stiffness > 0.0 {
                    dot(&wheel.contact, qv) + wheel.static_load / wheel.stiffness
                } else {
                    0.0
                };
                out.ground[w] = [follows, dot(&wheel.contact, vv)];
                out.force[w] = [0.0, 0.0];
                continue;
            }
            let x = self.wheel_position(wheel, t);
            let place = (x, self.wheel_position(wheel, span.mid));
            let trig = &mut out.trig[w];
            let (g, rate) = self.ground_under(wheel, place, span.on[w], (&front, trig), (q, v));
            out.ground[w] = [g, rate];
            let force = wheel.static_load
                + wheel.stiffness * (dot(&wheel.contact, qv) - g)
                + wheel.damping * (dot(&wheel.contact, vv) - rate);
            out.force[w][0] = force;
            if span.on[w] {
                for (j, m) in out.modal.iter_mut().enumerate() {
                    let (s, _) = trig.get(self.harmonic_of_mode[j], self.wavenumber[j]);
                    m[0] += wheel.load[j] * s * force;
                }
            }
        }
    }

    /// `q'' = M⁻¹(−C q' − K q + Σ_w e_w (k_w g_w + c_w g_w'))` on the given
    /// grounds, into `out`.
    pub(super) fn vehicle_acceleration(
        &self,
        qv: &[f64],
        vv: &[f64],
        ground: &[[f64; 2]],
        out: &mut [f64],
    ) {
        let nv = self.vehicle_dofs;
        let mut force = [0.0; super::MAX_VEHICLE_DOFS];
        let force = &mut force[..nv];
        for (i, f) in force.iter_mut().enumerate() {
            let row = i * nv..(i + 1) * nv;
            *f = -dot(&self.damping[row.clone()], vv) - dot(&self.stiffness[row], qv);
        }
        for (wheel, g) in self.wheels.iter().zip(ground) {
            let pull = wheel.stiffness * g[0] + wheel.damping * g[1];
            for (f, e) in force.iter_mut().zip(&wheel.contact) {
                *f += e * pull;
            }
        }
        for (i, o) in out.iter_mut().enumerate() {
            *o = dot(&self.mass_inverse[i * nv..(i + 1) * nv], force);
        }
    }

    /// `g_w''` of every wheel: the deck's acceleration under it less the
    /// road's curvature at speed (and the probe's shift, in a truncation
    /// pass); a flying wheel's follows it.
    fn ground_curvatures(
        &self,
        span: &Span<'_>,
        t: f64,
        (q, v, phi2): (&[f64], &[f64], &[f64]),
        qv2: &[f64],
        out: &mut Interface,
    ) {
        let speed = self.speed;
        for (w, wheel) in self.wheels.iter().enumerate() {
            if span.flies(w) {
                out.curvature[w] = dot(&wheel.contact, qv2);
                continue;
            }
            let mut curvature = 0.0;
            if span.on[w] {
                let trig = &out.trig[w];
                for (j, &y) in wheel.shape.iter().enumerate() {
                    let k = self.wavenumber[j];
                    let (s, c) = trig.get(self.harmonic_of_mode[j], k);
                    curvature += y
                        * (s * phi2[j] + 2.0 * speed * k * c * v[j]
                            - speed * speed * k * k * s * q[j]);
                }
            }
            let x = self.wheel_position(wheel, t);
            if !self.flat {
                let x_mid = self.wheel_position(wheel, span.mid);
                curvature -= speed * speed * self.surface.curvature_within(wheel.side, x, x_mid);
            }
            if let Some(probe) = &self.shift {
                curvature += probe.shift_acceleration(wheel.index, t);
            }
            out.curvature[w] = curvature;
        }
    }

    /// `F_w'` of every wheel and the modal loads' rates `f_j'`.
    fn force_rates(&self, span: &Span<'_>, vv: &[f64], qv2: &[f64], out: &mut Interface) {
        let speed = self.speed;
        for (w, wheel) in self.wheels.iter().enumerate() {
            if span.flies(w) {
                continue;
            }
            let g = out.ground[w];
            let rate = wheel.stiffness * (dot(&wheel.contact, vv) - g[1])
                + wheel.damping * (dot(&wheel.contact, qv2) - out.curvature[w]);
            out.force[w][1] = rate;
            if !span.on[w] {
                continue;
            }
            let force = out.force[w][0];
            let trig = &out.trig[w];
            for (j, m) in out.modal.iter_mut().enumerate() {
                let k = self.wavenumber[j];
                let (s, c) = trig.get(self.harmonic_of_mode[j], k);
                m[1] += wheel.load[j] * (speed * k * c * force + s * rate);
            }
        }
    }
}
