//! One damped oscillator advanced exactly over a step on which its forcing
//! is linear in time (Nigam & Jennings, *Bull. Seism. Soc. Am.* 59 (1969)
//! 909–922; Chopra, *Dynamics of Structures*, §5.2), in the φ-function form
//! of exponential integrators (Hochbruck & Ostermann, *Acta Numerica* 19
//! (2010) 209–286):
//!
//! $$ x'' + 2ζp\,x' + p^2 x = f(t), \qquad y = x' − \bar λ x, \qquad y' = λ y + f, $$
//!
//! with `λ = −ζp + i ω_d`, `ω_d = p sqrt(1 − ζ²)`: since `λ + λ̄ = −2ζp` and
//! `λ λ̄ = p²`, the complex `y` obeys a first-order equation, whose solution
//! over a step of length `h` with `f(s) = f₀ + (f₁ − f₀) s/h` is
//!
//! $$ y_1 = e^{λh} y_0 + h\,[f_0 φ_1(λh) + (f_1 − f_0) φ_2(λh)], $$
//!
//! `φ_1(z) = (e^z − 1)/z`, `φ_2(z) = (e^z − 1 − z)/z²` (their Taylor series
//! near 0, where the closed forms cancel). Then `x = Im(y)/ω_d` and
//! `x' = Re(y) − ζp x`. No step is unstable or inaccurate for the
//! oscillator itself, whatever `h p`: the only error is the forcing's
//! departure from a straight line over the step.
//!
//! An overdamped oscillator (`ζ > 1`, as Rayleigh damping makes a high
//! mode) has two real roots `λ_{1,2} = −ζp ± p sqrt(ζ² − 1)`; then
//! `y_1 = x' − λ_2 x` and `y_2 = x' − λ_1 x` obey `y_k' = λ_k y_k + f` each,
//! and `x = (y_1 − y_2)/(λ_1 − λ_2)`, `x' = y_1 + λ_2 x`. A critically
//! damped one (`ζ = 1`, a double root) is taken a hair overdamped.

/// A complex number, as much of one as the step needs.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Complex {
    re: f64,
    im: f64,
}

impl Complex {
    fn mul(self, o: Self) -> Self {
        Self {
            re: self.re * o.re - self.im * o.im,
            im: self.re * o.im + self.im * o.re,
        }
    }
    fn scale(self, s: f64) -> Self {
        Self {
            re: self.re * s,
            im: self.im * s,
        }
    }
    fn add(self, o: Self) -> Self {
        Self {
            re: self.re + o.re,
            im: self.im + o.im,
        }
    }
    fn div(self, o: Self) -> Self {
        let d = o.re * o.re + o.im * o.im;
        Self {
            re: (self.re * o.re + self.im * o.im) / d,
            im: (self.im * o.re - self.re * o.im) / d,
        }
    }
    fn exp(self) -> Self {
        let m = self.re.exp();
        let (s, c) = self.im.sin_cos();
        Self {
            re: m * c,
            im: m * s,
        }
    }
    fn norm(self) -> f64 {
        self.re.hypot(self.im)
    }
}

/// `(e^z, φ_1(z), φ_2(z))`, by their series where `|z|` is small.
fn phi(z: Complex) -> (Complex, Complex, Complex) {
    let one = Complex { re: 1.0, im: 0.0 };
    let e = z.exp();
    if z.norm() > 0.5 {
        let phi1 = e.add(one.scale(-1.0)).div(z);
        let phi2 = phi1.add(one.scale(-1.0)).div(z);
        return (e, phi1, phi2);
    }
    // φ_k(z) = Σ_m z^m / (m + k)!; 20 terms reach rounding for |z| <= 0.5.
    let (mut phi1, mut phi2) = (Complex { re: 0.0, im: 0.0 }, Complex { re: 0.0, im: 0.0 });
    let mut power = one;
    let mut factorial = 1.0;
    for m in 0..20 {
        factorial *= (m + 1) as f64;
        phi1 = phi1.add(power.scale(1.0 / factorial));
        phi2 = phi2.add(power.scale(1.0 / (factorial * (m + 2) as f64)));
        power = power.mul(z);
    }
    (e, phi1, phi2)
}

/// A damped oscillator `x'' + 2ζp x' + p² x = f`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Oscillator {
    /// `p`, rad per unit time (> 0).
    pub frequency: f64,
    /// `ζ`, in `[0, 1)`.
    pub damping: f64,
}

/// The oscillator's propagator over one step length: every coefficient of
/// [`LinearStep::advance`] that depends on `h` alone, so that many steps of
/// one length cost a few multiplications each.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearStep {
    h: f64,
    roots: Roots,
}

/// The propagators of the two first-order equations the oscillator splits
/// into.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Roots {
    /// `ζ < 1`: one complex `y` and its conjugate.
    Complex {
        decay: f64,
        omega_d: f64,
        lambda_bar: Complex,
        e: Complex,
        h_phi1: Complex,
        h_phi2: Complex,
    },
    /// `ζ >= 1`: two real roots, each with `(λ, e^{λh}, hφ_1, hφ_2)`.
    Real([(f64, f64, f64, f64); 2]),
}

impl Oscillator {
    /// The propagator over steps of length `h > 0`.
    pub fn step(&self, h: f64) -> LinearStep {
        let p = self.frequency;
        if self.damping >= 1.0 {
            let zeta = self.damping.max(1.0 + 1e-7);
            let root = p * (zeta * zeta - 1.0).sqrt();
            let each = |lambda: f64| {
                let (e, phi1, phi2) = phi(Complex {
                    re: lambda * h,
                    im: 0.0,
                });
                (lambda, e.re, h * phi1.re, h * phi2.re)
            };
            return LinearStep {
                h,
                roots: Roots::Real([each(-zeta * p + root), each(-zeta * p - root)]),
            };
        }
        let decay = self.damping * p;
        let omega_d = p * (1.0 - self.damping * self.damping).sqrt();
        let z = Complex {
            re: -decay * h,
            im: omega_d * h,
        };
        let (e, phi1, phi2) = phi(z);
        LinearStep {
            h,
            roots: Roots::Complex {
                decay,
                omega_d,
                lambda_bar: Complex {
                    re: -decay,
                    im: -omega_d,
                },
                e,
                h_phi1: phi1.scale(h),
                h_phi2: phi2.scale(h),
            },
        }
    }
}

impl LinearStep {
    /// The step's length.
    pub fn length(&self) -> f64 {
        self.h
    }

    /// `(x, x')` after the step from `(x, x')`, the forcing going linearly
    /// from `f0` to `f1`.
    pub fn advance(&self, (x, v): (f64, f64), (f0, f1): (f64, f64)) -> (f64, f64) {
        match self.roots {
            Roots::Complex {
                decay,
                omega_d,
                lambda_bar,
                e,
                h_phi1,
                h_phi2,
            } => {
                let y = Complex { re: v, im: 0.0 }.add(lambda_bar.scale(-x));
                let y1 = e.mul(y).add(h_phi1.scale(f0)).add(h_phi2.scale(f1 - f0));
                let x1 = y1.im / omega_d;
                (x1, y1.re - decay * x1)
            }
            Roots::Real([(l1, e1, a1, b1), (l2, e2, a2, b2)]) => {
                // y_1 = x' − λ_2 x grows with λ_1, y_2 = x' − λ_1 x with λ_2.
                let y1 = e1 * (v - l2 * x) + a1 * f0 + b1 * (f1 - f0);
                let y2 = e2 * (v - l1 * x) + a2 * f0 + b2 * (f1 - f0);
                let x1 = (y1 - y2) / (l1 - l2);
                (x1, y1 + l2 * x1)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Under a constant force from rest, `x = (f/p²)(1 − e^{−ζpt}(cos ω_d t
    /// + ζp/ω_d sin ω_d t))` (Chopra, eq. 4.3.3), in one step or many.
    #[test]
    fn a_step_load_gives_the_closed_form_in_any_number_of_steps() {
        let o = Oscillator {
            frequency: 7.0,
            damping: 0.05,
        };
        let f = 3.0;
        let t = 2.3;
        let (p, z) = (o.frequency, o.damping);
        let wd = p * (1.0 - z * z).sqrt();
        let exact = f / (p * p)
            * (1.0 - (-z * p * t).exp() * ((wd * t).cos() + z * p / wd * (wd * t).sin()));
        for steps in [1, 3, 100, 10_000] {
            let h = t / steps as f64;
            let step = o.step(h);
            let mut state = (0.0, 0.0);
            for _ in 0..steps {
                state = step.advance(state, (f, f));
            }
            assert!(
                (state.0 - exact).abs() <= 1e-12 * exact.abs(),
                "{steps}: {state:?} {exact}"
            );
        }
    }

    /// An undamped oscillator under `f = t` from rest: `x = (t − sin(pt)/p)/p²`,
    /// exact for a linear forcing even at steps far beyond the period, and
    /// with the series branch (`h p < 0.5`) as with the closed one.
    #[test]
    fn a_ramp_is_exact_at_any_step() {
        let o = Oscillator {
            frequency: 40.0,
            damping: 0.0,
        };
        let p: f64 = 40.0;
        for h in [1e-4, 5e-3, 0.05, 0.37] {
            let step = o.step(h);
            let (mut state, mut t) = ((0.0, 0.0), 0.0);
            for _ in 0..20 {
                state = step.advance(state, (t, t + h));
                t += h;
            }
            let x = (t - (p * t).sin() / p) / (p * p);
            let v = (1.0 - (p * t).cos()) / (p * p);
            assert!(
                (state.0 - x).abs() <= 1e-13 * x.abs().max(1e-6),
                "h {h}: {state:?} {x}"
            );
            assert!(
                (state.1 - v).abs() <= 1e-12 * v.abs().max(1e-6),
                "h {h}: {state:?} {v}"
            );
        }
    }

    /// Overdamped, under a constant force from rest, the oscillator creeps
    /// to the static deflection without overshoot: `x = (f/p²)(1 −
    /// (λ₁ e^{λ₂t} − λ₂ e^{λ₁t})/(λ₁ − λ₂))`, and the same in many steps.
    #[test]
    fn an_overdamped_oscillator_creeps_as_its_closed_form() {
        let o = Oscillator {
            frequency: 5.0,
            damping: 2.5,
        };
        let (p, z, f, t) = (5.0f64, 2.5f64, 2.0, 1.7);
        let root = p * (z * z - 1.0).sqrt();
        let (l1, l2) = (-z * p + root, -z * p - root);
        let exact = f / (p * p) * (1.0 - (l1 * (l2 * t).exp() - l2 * (l1 * t).exp()) / (l1 - l2));
        for steps in [1, 7, 300] {
            let step = o.step(t / steps as f64);
            let mut state = (0.0, 0.0);
            for _ in 0..steps {
                state = step.advance(state, (f, f));
            }
            assert!(
                (state.0 - exact).abs() <= 1e-12 * exact,
                "{steps}: {state:?} {exact}"
            );
        }
    }

    /// Free vibration: the step is the damped oscillator's transition,
    /// `x(t) = e^{−ζpt}(x₀ cos ω_d t + (v₀ + ζp x₀)/ω_d sin ω_d t)`.
    #[test]
    fn free_vibration_decays_as_the_closed_form() {
        let o = Oscillator {
            frequency: 12.0,
            damping: 0.3,
        };
        let (p, z) = (o.frequency, o.damping);
        let wd = p * (1.0 - z * z).sqrt();
        let (x0, v0, t) = (0.4, -1.5, 0.8);
        let exact =
            (-z * p * t).exp() * (x0 * (wd * t).cos() + (v0 + z * p * x0) / wd * (wd * t).sin());
        let (x, _) = o.step(t).advance((x0, v0), (0.0, 0.0));
        assert!((x - exact).abs() <= 1e-14, "{x} {exact}");
    }
}
