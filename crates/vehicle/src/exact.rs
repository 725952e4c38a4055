//! The vehicle's linear dynamics advanced exactly over a step whose input
//! is a polynomial in time (Van Loan, *IEEE Trans. Autom. Control* 23
//! (1978) 395–404), for an exponential integrator of a crossing.
//!
//! With the state `x = (q, q')` and the input `u = (r, r')` (every wheel's
//! surface displacement, then its rate), the equations of [`crate::model`]
//! are `x' = A x + B u`,
//!
//! ```text
//! A = [0, I; −M⁻¹K, −M⁻¹C],   B = [0, 0; M⁻¹E diag(k_w), M⁻¹E diag(c_w)],
//! ```
//!
//! `E = [e_1 … e_W]`. If over a step `u(s) = Σ_{j≤3} u⁽ʲ⁾(0) sʲ/j!`, then
//! `x(h) = e^{Ah} x(0) + Σ_j G_j u⁽ʲ⁾(0)`, `G_j = ∫₀ʰ e^{A(h−s)} B sʲ/j! ds`,
//! and all of them are blocks of one exponential: for
//!
//! ```text
//! Z = [A, B, 0, 0, 0; 0, 0, I, 0, 0; 0, 0, 0, I, 0; 0, 0, 0, 0, I; 0, 0, 0, 0, 0],
//! ```
//!
//! the first block row of `e^{Zh}` is `[e^{Ah}, G_0, G_1, G_2, G_3]` (the
//! augmented state `(x, u, u', u'', u''')` obeys `w' = Z w`).
//!
//! That row is `G_j = h^{j+1} φ_{j+1}(Ah) B` with `φ_k(X) = Σ_m X^m/(m+k)!`
//! (Hochbruck & Ostermann, *Acta Numerica* 19 (2010) 209, §2.1), so it is
//! made without the `(2n + 4W)`-square exponential: by scaling and squaring
//! on the φ-functions (Higham, *Functions of Matrices*, SIAM 2008, §10.3),
//! `φ_4` summed by Horner's rule at `τ = h/2^s` with `‖Aτ‖₁ ≤ 1/2`, the
//! lower ones by `φ_k(X) = I/k! + X φ_{k+1}(X)`, then `s` doublings of the
//! step by the flow's composition ([`ExactStep::then`]). Made once per step
//! length and reused for every step of that length.

use crate::Vehicle;
use nalgebra::{DMatrix, DVector};

/// The input's derivatives the step takes: value, slope, and two more.
pub const INPUT_ORDER: usize = 4;

/// The scaled step's `‖Aτ‖₁` at most.
const SCALED_NORM: f64 = 0.5;

/// The series of `φ_4` stops once the first term left out,
/// `‖X‖^{m+1}/(m+5)!`, is below this (`φ_4 ≥ 1/4!`: under 1e-17 of it);
/// at `‖X‖₁ = 1/2` that is after 12 terms.
const SERIES_TAIL: f64 = 4e-19;

/// `k!` as a float.
fn factorial(k: usize) -> f64 {
    (1..=k).map(|i| i as f64).product()
}

/// One step length's exact propagator of a vehicle's linear dynamics.
#[derive(Debug, Clone)]
pub struct ExactStep {
    h: f64,
    /// `e^{Ah}`, `2n × 2n`.
    transition: DMatrix<f64>,
    /// `G_j`, `2n × 2W` each.
    inputs: [DMatrix<f64>; INPUT_ORDER],
}

impl Vehicle {
    /// `(A, B)` of `x' = A x + B u`, `x = (q, q')`, `u = (r, r')`.
    pub fn state_space(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.dofs.len();
        let wheels = self.wheels.len();
        let inverse = self
            .mass
            .clone()
            .cholesky()
            .expect("an assembled vehicle's mass matrix is positive definite")
            .inverse();
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        a.view_mut((0, n), (n, n)).fill_with_identity();
        a.view_mut((n, 0), (n, n))
            .copy_from(&(-&inverse * &self.stiffness));
        a.view_mut((n, n), (n, n))
            .copy_from(&(-&inverse * &self.damping));
        let mut b = DMatrix::zeros(2 * n, 2 * wheels);
        for (w, wheel) in self.wheels.iter().enumerate() {
            let pull = &inverse * &wheel.contact;
            b.view_mut((n, w), (n, 1))
                .copy_from(&(&pull * wheel.stiffness));
            b.view_mut((n, wheels + w), (n, 1))
                .copy_from(&(&pull * wheel.damping));
        }
        (a, b)
    }

    /// The exact propagator over steps of length `h > 0`.
    pub fn exact_step(&self, h: f64) -> ExactStep {
        let (a, b) = self.state_space();
        ExactStep::new(&a, &b, h)
    }
}

impl ExactStep {
    /// The exact step of length `h > 0` of any `x' = A x + B u` whose input
    /// is a cubic over the step: the first block row of `e^{Zh}` ([module
    /// docs](self)). [`Vehicle::exact_step`] takes every wheel's `(r, r')`
    /// as `u`; the crossing's exponential step takes the generalised force
    /// `B = [0; M⁻¹]`.
    pub fn new(a: &DMatrix<f64>, b: &DMatrix<f64>, h: f64) -> Self {
        let norm = (a * h)
            .column_iter()
            .map(|c| c.lp_norm(1))
            .fold(0.0, f64::max);
        let doublings = if norm > SCALED_NORM {
            (norm / SCALED_NORM).log2().ceil() as i32
        } else {
            0
        };
        let mut step = Self::by_series(a, b, h / 2f64.powi(doublings));
        for _ in 0..doublings {
            step = step.then(&step);
        }
        step.h = h;
        step
    }

    /// The step of a length `τ` short enough that `‖Aτ‖₁ ≤` [`SCALED_NORM`]:
    /// `φ_1 … φ_4` by their series, summed until the rest is below
    /// [`SERIES_TAIL`].
    fn by_series(a: &DMatrix<f64>, b: &DMatrix<f64>, tau: f64) -> Self {
        let states = a.nrows();
        let x = a * tau;
        let norm = x.column_iter().map(|c| c.lp_norm(1)).fold(0.0, f64::max);
        let terms = (1..64)
            .find(|&m| norm.powi(m as i32 + 1) / factorial(m + 5) <= SERIES_TAIL)
            .unwrap_or(64);
        let identity = DMatrix::<f64>::identity(states, states);
        // φ_4(X) = Σ_{m≤terms} X^m/(m+4)!, by Horner's rule from the last.
        let mut phi = &identity / factorial(terms + 4);
        for m in (0..terms).rev() {
            phi = &x * phi + &identity / factorial(m + 4);
        }
        let mut phis = vec![phi];
        for k in (0..INPUT_ORDER).rev() {
            let lower = &x * phis.last().expect("φ_4 is first") + &identity / factorial(k);
            phis.push(lower);
        }
        // phis = [φ_4, φ_3, φ_2, φ_1, φ_0 = e^X].
        let transition = phis.pop().expect("e^X is last");
        let inputs =
            std::array::from_fn(|j| &phis[INPUT_ORDER - 1 - j] * b * tau.powi(j as i32 + 1));
        ExactStep {
            h: tau,
            transition,
            inputs,
        }
    }

    /// This step followed by `next`: `e^{A(h₁+h₂)} = e^{Ah₂} e^{Ah₁}` and,
    /// since the input's derivatives at the join are
    /// `u⁽ʲ⁾(h₁) = Σ_{i≥j} u⁽ⁱ⁾(0) h₁^{i−j}/(i−j)!`,
    /// `G_i = e^{Ah₂} G_i(h₁) + Σ_{j≤i} G_j(h₂) h₁^{i−j}/(i−j)!`.
    fn then(&self, next: &Self) -> Self {
        let transition = &next.transition * &self.transition;
        let inputs = std::array::from_fn(|i| {
            let mut g = &next.transition * &self.inputs[i];
            for j in 0..=i {
                let weight = self.h.powi((i - j) as i32) / factorial(i - j);
                g += &next.inputs[j] * weight;
            }
            g
        });
        ExactStep {
            h: self.h + next.h,
            transition,
            inputs,
        }
    }

    /// `e^{Ah}`.
    pub fn transition(&self) -> &DMatrix<f64> {
        &self.transition
    }

    /// `G_j`, the weight of the input's `j`-th derivative at the step's
    /// start.
    pub fn input(&self, j: usize) -> &DMatrix<f64> {
        &self.inputs[j]
    }

    /// The step's length.
    pub fn length(&self) -> f64 {
        self.h
    }

    /// The state `(q, q')` after the step from `state`, the input `(r, r')`
    /// having the derivatives `derivatives[j] = u⁽ʲ⁾(0)` at its start and
    /// being that cubic over the step.
    pub fn advance(
        &self,
        state: &DVector<f64>,
        derivatives: &[DVector<f64>; INPUT_ORDER],
    ) -> DVector<f64> {
        let mut next = &self.transition * state;
        for (g, d) in self.inputs.iter().zip(derivatives) {
            next.gemv(1.0, g, d, 1.0);
        }
        next
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets;

    /// The input `(r, r')` of a cubic `r(s) = Σ a_k s^k` per wheel, and its
    /// derivatives at `t`: `u⁽ʲ⁾ = (r⁽ʲ⁾, r⁽ʲ⁺¹⁾)`.
    fn cubic_input(a: &[[f64; 4]], t: f64) -> [DVector<f64>; INPUT_ORDER] {
        let derivative = |c: &[f64; 4], order: usize| -> f64 {
            // d^order/dt^order of Σ c_k t^k.
            (order..4)
                .map(|k| {
                    let falling: f64 = (k - order + 1..=k).map(|i| i as f64).product();
                    c[k] * falling * t.powi((k - order) as i32)
                })
                .sum()
        };
        std::array::from_fn(|j| {
            let wheels = a.len();
            DVector::from_fn(2 * wheels, |i, _| {
                let w = i % wheels;
                derivative(&a[w], j + i / wheels)
            })
        })
    }

    /// One DOF on a spring and a damper: `m q'' + c q' + k q = k r + c r'`.
    /// Its exact step agrees with a second method, the φ-function
    /// oscillator step of `rkn::oscillator` (which is exact for the cubic
    /// forcing `(k r + c r')/m` a cubic `r` makes), in one and in many steps.
    #[test]
    fn one_dof_agrees_with_the_phi_function_oscillator() {
        let (m, k, c) = (1200.0, 3.0e5, 4.0e3);
        let mut car = Vehicle::point_load(m, k, 9.81);
        car.damping[(0, 0)] = c;
        car.wheels[0].damping = c;
        let p = (k / m).sqrt();
        let oscillator = rkn::oscillator::Oscillator {
            frequency: p,
            damping: c / (2.0 * (k * m).sqrt()),
        };
        let a = [[0.01, -0.2, 0.5, -0.3]];
        let forcing = |t: f64| {
            let u = cubic_input(&a, t);
            let (r, r1, r2) = (u[0][0], u[1][0], u[2][0]);
            // f = (k r + c r')/m, f' = (k r' + c r'')/m.
            ((k * r + c * r1) / m, (k * r1 + c * r2) / m)
        };
        for (h, steps) in [(0.004, 1), (0.004, 50), (0.3, 3)] {
            let exact = car.exact_step(h);
            let hermite = oscillator.hermite_step(h);
            let mut state = DVector::from_vec(vec![0.002, -0.05]);
            let mut other = (0.002, -0.05);
            for n in 0..steps {
                let t = n as f64 * h;
                state = exact.advance(&state, &cubic_input(&a, t));
                other = hermite.advance(other, forcing(t), forcing(t + h));
            }
            assert!(
                (state[0] - other.0).abs() <= 1e-12 * other.0.abs().max(1e-4),
                "h {h} × {steps}: {} against {}",
                state[0],
                other.0
            );
            assert!(
                (state[1] - other.1).abs() <= 1e-10 * other.1.abs().max(p * 1e-4),
                "h {h} × {steps}: {} against {}",
                state[1],
                other.1
            );
        }
    }

    /// The tractor-semitrailer (its many coupled DOFs) on a cubic input that
    /// differs per wheel: one exact step of `h` equals two of `h/2` (the
    /// flow's semigroup property, exact for an exact method), and both
    /// equal RK4 at a step of 1e-5 s, a method of another kind.
    #[test]
    fn a_truck_steps_as_its_own_flow_and_as_fine_rk4() {
        let truck = Vehicle::new(&presets::by_name("tractor-semitrailer").unwrap(), 9.81).unwrap();
        let n = truck.dofs.len();
        let wheels = truck.wheels.len();
        let a: Vec<[f64; 4]> = (0..wheels)
            .map(|w| {
                let s = w as f64 + 1.0;
                [1e-3 * s, -0.01 * s, 0.05 / s, -0.02 * s.sqrt()]
            })
            .collect();
        let h = 0.05;
        let start = DVector::from_fn(2 * n, |i, _| 1e-3 * ((i as f64) * 0.7).sin());
        let whole = truck.exact_step(h).advance(&start, &cubic_input(&a, 0.0));
        let half = truck.exact_step(h / 2.0);
        let mid = half.advance(&start, &cubic_input(&a, 0.0));
        let halves = half.advance(&mid, &cubic_input(&a, h / 2.0));
        let scale = whole.amax();
        assert!(
            (&whole - &halves).amax() <= 1e-12 * scale,
            "{whole} against {halves}"
        );
        let (system, input) = truck.state_space();
        let rate = |t: f64, x: &DVector<f64>| &system * x + &input * &cubic_input(&a, t)[0];
        let steps = 5000;
        let dt = h / steps as f64;
        let mut x = start.clone();
        for i in 0..steps {
            let t = i as f64 * dt;
            let k1 = rate(t, &x);
            let k2 = rate(t + dt / 2.0, &(&x + &k1 * (dt / 2.0)));
            let k3 = rate(t + dt / 2.0, &(&x + &k2 * (dt / 2.0)));
            let k4 = rate(t + dt, &(&x + &k3 * dt));
            x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
        }
        assert!((&whole - &x).amax() <= 1e-9 * scale, "{whole} against {x}");
    }

    /// The first block row of the augmented `e^{Zh}` ([module docs](self)),
    /// by nalgebra's Padé scaling and squaring (Al-Mohy & Higham, *SIAM J.
    /// Matrix Anal. Appl.* 31 (2009) 970): a second method for the
    /// φ-functions.
    fn by_augmented_exponential(a: &DMatrix<f64>, b: &DMatrix<f64>, h: f64) -> ExactStep {
        let (states, inputs) = (a.nrows(), b.ncols());
        let size = states + INPUT_ORDER * inputs;
        let mut z = DMatrix::zeros(size, size);
        z.view_mut((0, 0), (states, states)).copy_from(&(a * h));
        z.view_mut((0, states), (states, inputs))
            .copy_from(&(b * h));
        for j in 0..INPUT_ORDER - 1 {
            let (row, column) = (states + j * inputs, states + (j + 1) * inputs);
            for i in 0..inputs {
                z[(row + i, column + i)] = h;
            }
        }
        let e = z.exp();
        let block = |j: usize| {
            e.view((0, states + j * inputs), (states, inputs))
                .into_owned()
        };
        ExactStep {
            h,
            transition: e.view((0, 0), (states, states)).into_owned(),
            inputs: [block(0), block(1), block(2), block(3)],
        }
    }

    /// On every preset, from a step that needs no doubling to one that
    /// needs a dozen: the series-and-doubling step equals the augmented
    /// exponential within 1e-10 of each block's largest entry (seen: at
    /// most 3e-11, on `G_3` of the sprung mass at 0.77 ms, a block 1e-14
    /// of the transition's size: the Padé's rounding is relative to the
    /// whole augmented matrix).
    #[test]
    fn the_phi_functions_equal_the_augmented_exponential() {
        for name in presets::NAMES {
            let vehicle = Vehicle::new(&presets::by_name(name).unwrap(), 9.81).unwrap();
            let (a, b) = vehicle.state_space();
            for h in [1e-5, 7.7e-4, 4.1e-3, 0.05, 0.3] {
                let (ours, theirs) = (
                    ExactStep::new(&a, &b, h),
                    by_augmented_exponential(&a, &b, h),
                );
                let pairs = std::iter::once((ours.transition(), theirs.transition()))
                    .chain((0..INPUT_ORDER).map(|j| (ours.input(j), theirs.input(j))));
                for (block, (x, y)) in pairs.enumerate() {
                    let gap = (x - y).amax();
                    assert!(
                        gap <= 1e-10 * y.amax(),
                        "{name}, h {h}, block {block}: {gap:e} of {:e}",
                        y.amax()
                    );
                }
            }
        }
    }

    /// `(A, B)` restate the equations of motion: for any state and input,
    /// `M q'' + C q' + K q = Σ_w e_w (k_w r_w + c_w r_w')` with `q''` the
    /// lower half of `A x + B u`, on every shipped preset.
    #[test]
    fn the_state_space_is_the_equations_of_motion() {
        for name in presets::NAMES {
            let vehicle = Vehicle::new(&presets::by_name(name).unwrap(), 9.81).unwrap();
            let (n, wheels) = (vehicle.dofs.len(), vehicle.wheels.len());
            let (a, b) = vehicle.state_space();
            let x = DVector::from_fn(2 * n, |i, _| ((i as f64) * 1.3).cos() * 1e-2);
            let u = DVector::from_fn(2 * wheels, |i, _| ((i as f64) * 0.9).sin() * 1e-2);
            let rate = &a * &x + &b * &u;
            let (q, v) = (x.rows(0, n), x.rows(n, n));
            assert_eq!(rate.rows(0, n), v, "{name}: q' is the state's velocity");
            let terms = [
                &vehicle.mass * rate.rows(n, n),
                &vehicle.damping * v,
                &vehicle.stiffness * q,
            ];
            let left = &terms[0] + &terms[1] + &terms[2];
            let mut right = DVector::zeros(n);
            for (w, wheel) in vehicle.wheels.iter().enumerate() {
                right += &wheel.contact * (wheel.stiffness * u[w] + wheel.damping * u[wheels + w]);
            }
            let scale = terms.iter().map(|t| t.amax()).fold(right.amax(), f64::max);
            assert!(
                (&left - &right).amax() <= 1e-9 * scale,
                "{name}: {left} against {right}"
            );
        }
    }
}
