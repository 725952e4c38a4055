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
//! [`HermiteStep`] takes the forcing as the cubic Hermite interpolant of its
//! values and slopes at the step's ends, `f(s) = f₀ + f₀' s + c₂ s² + c₃ s³`
//! (`c₂ = (3Δ/h − 2f₀' − f₁')/h`, `c₃ = (f₀' + f₁' − 2Δ/h)/h²`, `Δ = f₁ −
//! f₀`), and since `∫₀ʰ e^{λ(h−s)} s^k ds = k! h^{k+1} φ_{k+1}(λh)`,
//!
//! $$ y_1 = e^{λh} y_0 + hφ_1 f_0 + h(6φ_3 − 12φ_4)Δ + h^2(φ_2 − 4φ_3 + 6φ_4) f_0' + h^2(6φ_4 − 2φ_3) f_1', $$
//!
//! `φ_{k+1}(z) = (φ_k(z) − 1/k!)/z`: exact for a cubic forcing, fourth
//! order for a smooth one (the exponential-Hermite step of the design note
//! for exponential integration of a crossing; Nigam & Jennings is its
//! linear case).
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

/// `[φ_1(z), φ_2(z), φ_3(z), φ_4(z)]`, by their series `Σ_m z^m/(m + k)!`
/// where `|z| <= 1` (the recurrence's divisions by `z` would lose digits
/// there), else by the recurrence from `e^z`.
fn phi4(z: Complex) -> [Complex; 4] {
    let one = Complex { re: 1.0, im: 0.0 };
    if z.norm() > 1.0 {
        let mut phis = [one; 4];
        let (mut previous, mut factorial) = (z.exp(), 1.0);
        for (k, phi) in phis.iter_mut().enumerate() {
            *phi = previous.add(one.scale(-1.0 / factorial)).div(z);
            previous = *phi;
            factorial *= (k + 1) as f64;
        }
        return phis;
    }
    // 25 terms: |z|^25/25! is below 1e-25.
    let mut phis = [Complex { re: 0.0, im: 0.0 }; 4];
    let mut power = one;
    let mut factorial = 1.0; // m!
    for m in 0..25 {
        let mut denominator = factorial;
        for (k, phi) in phis.iter_mut().enumerate() {
            denominator *= (m + k + 1) as f64;
            *phi = phi.add(power.scale(1.0 / denominator));
        }
        factorial *= (m + 1) as f64;
        power = power.mul(z);
    }
    phis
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

/// The roots of `λ² + 2ζpλ + p² = 0`.
enum Eigenvalues {
    /// `ζ < 1`: `λ = −decay ± i ω_d`.
    Pair { decay: f64, omega_d: f64 },
    /// `ζ >= 1`: two real roots (`ζ = 1` taken a hair overdamped).
    Real(f64, f64),
}

impl Eigenvalues {
    /// `λ h` for the pair's `λ = −decay + i ω_d`.
    fn scaled(decay: f64, omega_d: f64, h: f64) -> Complex {
        Complex {
            re: -decay * h,
            im: omega_d * h,
        }
    }
}

impl Oscillator {
    fn eigenvalues(&self) -> Eigenvalues {
        let p = self.frequency;
        if self.damping >= 1.0 {
            let zeta = self.damping.max(1.0 + 1e-7);
            let root = p * (zeta * zeta - 1.0).sqrt();
            return Eigenvalues::Real(-zeta * p + root, -zeta * p - root);
        }
        Eigenvalues::Pair {
            decay: self.damping * p,
            omega_d: p * (1.0 - self.damping * self.damping).sqrt(),
        }
    }

    /// The propagator over steps of length `h > 0`.
    pub fn step(&self, h: f64) -> LinearStep {
        let roots = match self.eigenvalues() {
            Eigenvalues::Real(l1, l2) => {
                let each = |lambda: f64| {
                    let (e, phi1, phi2) = phi(Complex {
                        re: lambda * h,
                        im: 0.0,
                    });
                    (lambda, e.re, h * phi1.re, h * phi2.re)
                };
                Roots::Real([each(l1), each(l2)])
            }
            Eigenvalues::Pair { decay, omega_d } => {
                let (e, phi1, phi2) = phi(Eigenvalues::scaled(decay, omega_d, h));
                Roots::Complex {
                    decay,
                    omega_d,
                    lambda_bar: Complex {
                        re: -decay,
                        im: -omega_d,
                    },
                    e,
                    h_phi1: phi1.scale(h),
                    h_phi2: phi2.scale(h),
                }
            }
        };
        LinearStep { h, roots }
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

/// The oscillator's propagator over one step length for a forcing known by
/// its values and slopes at the step's ends ([`HermiteStep::advance`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HermiteStep {
    h: f64,
    roots: HermiteRoots,
}

/// The weights of `(y₀, f₀, Δ, f₀', f₁')` in `y₁`, per first-order root.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Weights<T> {
    e: T,
    f0: T,
    delta: T,
    slope0: T,
    slope1: T,
}

impl Weights<Complex> {
    /// The weights for `z = λh`.
    fn of(z: Complex, h: f64) -> Self {
        let [p1, p2, p3, p4] = phi4(z);
        Self {
            e: z.exp(),
            f0: p1.scale(h),
            delta: p3.scale(6.0 * h).add(p4.scale(-12.0 * h)),
            slope0: p2.add(p3.scale(-4.0)).add(p4.scale(6.0)).scale(h * h),
            slope1: p4.scale(6.0).add(p3.scale(-2.0)).scale(h * h),
        }
    }

    fn apply(&self, y: Complex, (f0, s0): (f64, f64), (f1, s1): (f64, f64)) -> Complex {
        self.e
            .mul(y)
            .add(self.f0.scale(f0))
            .add(self.delta.scale(f1 - f0))
            .add(self.slope0.scale(s0))
            .add(self.slope1.scale(s1))
    }
}

/// As [`Roots`], with the Hermite weights.
#[derive(Debug, Clone, Copy, PartialEq)]
enum HermiteRoots {
    Complex {
        decay: f64,
        omega_d: f64,
        lambda_bar: Complex,
        weights: Weights<Complex>,
    },
    /// `ζ >= 1`: per real root `λ`, its weights (real parts).
    Real([(f64, Weights<Complex>); 2]),
}

impl Oscillator {
    /// The propagator over steps of length `h > 0` for a forcing given by
    /// its ends' values and slopes ([`HermiteStep`]).
    pub fn hermite_step(&self, h: f64) -> HermiteStep {
        let roots = match self.eigenvalues() {
            Eigenvalues::Real(l1, l2) => {
                let each = |lambda: f64| {
                    let z = Complex {
                        re: lambda * h,
                        im: 0.0,
                    };
                    (lambda, Weights::of(z, h))
                };
                HermiteRoots::Real([each(l1), each(l2)])
            }
            Eigenvalues::Pair { decay, omega_d } => HermiteRoots::Complex {
                decay,
                omega_d,
                lambda_bar: Complex {
                    re: -decay,
                    im: -omega_d,
                },
                weights: Weights::of(Eigenvalues::scaled(decay, omega_d, h), h),
            },
        };
        HermiteStep { h, roots }
    }
}

impl HermiteStep {
    /// The step's length.
    pub fn length(&self) -> f64 {
        self.h
    }

    /// `(x, x')` after the step from `(x, x')`, the forcing the cubic with
    /// value and slope `(f₀, f₀')` at the start and `(f₁, f₁')` at the end.
    pub fn advance(&self, (x, v): (f64, f64), start: (f64, f64), end: (f64, f64)) -> (f64, f64) {
        match &self.roots {
            HermiteRoots::Complex {
                decay,
                omega_d,
                lambda_bar,
                weights,
            } => {
                let y = Complex { re: v, im: 0.0 }.add(lambda_bar.scale(-x));
                let y1 = weights.apply(y, start, end);
                let x1 = y1.im / omega_d;
                (x1, y1.re - decay * x1)
            }
            HermiteRoots::Real([(l1, w1), (l2, w2)]) => {
                let real = |l: f64| Complex { re: l, im: 0.0 };
                let y1 = w1.apply(real(v - l2 * x), start, end).re;
                let y2 = w2.apply(real(v - l1 * x), start, end).re;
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

    /// The exact motion under `f(t) = Σ a_k t^k` (k ≤ 3) from `(x₀, v₀)`:
    /// the cubic particular solution by undetermined coefficients
    /// (`p² b₃ = a₃`, `p² b₂ + 6ζp b₃ = a₂`, `p² b₁ + 4ζp b₂ + 6 b₃ = a₁`,
    /// `p² b₀ + 2ζp b₁ + 2 b₂ = a₀`) plus the free vibration that meets the
    /// start (`free_vibration_decays_as_the_closed_form`'s formula, or the
    /// two real exponentials when overdamped).
    fn cubic_response(o: &Oscillator, a: [f64; 4], (x0, v0): (f64, f64), t: f64) -> (f64, f64) {
        let (p, z) = (o.frequency, o.damping);
        let p2 = p * p;
        let b3 = a[3] / p2;
        let b2 = (a[2] - 6.0 * z * p * b3) / p2;
        let b1 = (a[1] - 4.0 * z * p * b2 - 6.0 * b3) / p2;
        let b0 = (a[0] - 2.0 * z * p * b1 - 2.0 * b2) / p2;
        let xp = b0 + t * (b1 + t * (b2 + t * b3));
        let vp = b1 + t * (2.0 * b2 + t * 3.0 * b3);
        let (hx, hv) = (x0 - b0, v0 - b1);
        let (fx, fv) = if z < 1.0 {
            let wd = p * (1.0 - z * z).sqrt();
            let (s, c) = (wd * t).sin_cos();
            let e = (-z * p * t).exp();
            let b = (hv + z * p * hx) / wd;
            let x = e * (hx * c + b * s);
            let v = e * (-z * p * (hx * c + b * s) + wd * (b * c - hx * s));
            (x, v)
        } else {
            let root = p * (z * z - 1.0).sqrt();
            let (l1, l2) = (-z * p + root, -z * p - root);
            let c1 = (hv - l2 * hx) / (l1 - l2);
            let c2 = hx - c1;
            let (e1, e2) = ((l1 * t).exp(), (l2 * t).exp());
            (c1 * e1 + c2 * e2, c1 * l1 * e1 + c2 * l2 * e2)
        };
        (xp + fx, vp + fv)
    }

    fn cubic(a: [f64; 4], t: f64) -> (f64, f64) {
        (
            a[0] + t * (a[1] + t * (a[2] + t * a[3])),
            a[1] + t * (2.0 * a[2] + t * 3.0 * a[3]),
        )
    }

    /// A cubic forcing is followed exactly, from a moving start, in one step
    /// or many, whatever `h p`: steps in the series branch (`h p < 1`), far
    /// beyond the period, and at resonant lengths `h ω_d = π, 2π`, for
    /// undamped, damped and overdamped oscillators.
    #[test]
    fn a_cubic_forcing_is_exact_at_any_step() {
        let a = [0.7, -2.0, 3.5, -1.25];
        let start = (0.02, -0.3);
        for (frequency, damping) in [(40.0, 0.0), (40.0, 0.05), (9.0, 0.6), (5.0, 2.5)] {
            let o = Oscillator { frequency, damping };
            let wd = frequency * (1.0 - damping.min(0.99) * damping.min(0.99)).sqrt();
            let lengths = [
                1e-4,
                0.01,
                0.37,
                std::f64::consts::PI / wd,
                2.0 * std::f64::consts::PI / wd,
            ];
            for h in lengths {
                for steps in [1usize, 4] {
                    let step = o.hermite_step(h);
                    let (mut state, mut t) = (start, 0.0);
                    for _ in 0..steps {
                        state = step.advance(state, cubic(a, t), cubic(a, t + h));
                        t += h;
                    }
                    let (x, v) = cubic_response(&o, a, start, t);
                    let scale = x.abs().max(1e-3);
                    assert!(
                        (state.0 - x).abs() <= 1e-11 * scale,
                        "p {frequency} ζ {damping} h {h} × {steps}: x {} against {x}",
                        state.0
                    );
                    assert!(
                        (state.1 - v).abs() <= 1e-10 * v.abs().max(frequency * scale),
                        "p {frequency} ζ {damping} h {h} × {steps}: v {} against {v}",
                        state.1
                    );
                }
            }
        }
    }

    /// With slopes equal to the chord's, the Hermite cubic is the straight
    /// line, and the step is Nigam & Jennings' ([`LinearStep`]).
    #[test]
    fn chord_slopes_give_the_linear_step() {
        for damping in [0.0, 0.1, 1.7] {
            let o = Oscillator {
                frequency: 13.0,
                damping,
            };
            for h in [0.003, 0.2, 1.1] {
                let (f0, f1) = (1.3, -0.4);
                let slope = (f1 - f0) / h;
                let hermite = o
                    .hermite_step(h)
                    .advance((0.1, 0.5), (f0, slope), (f1, slope));
                let linear = o.step(h).advance((0.1, 0.5), (f0, f1));
                assert!((hermite.0 - linear.0).abs() <= 1e-14 * linear.0.abs().max(1e-3));
                assert!((hermite.1 - linear.1).abs() <= 1e-13 * linear.1.abs().max(1e-2));
            }
        }
    }

    /// Under `f = sin(ωt)`, not a cubic, the error falls as `h⁴`: halving
    /// the step divides it by 16 (between 14 and 18 here), against the
    /// closed form `x = X sin(ωt − θ)` plus the free vibration that meets
    /// the start from rest.
    #[test]
    fn a_smooth_forcing_converges_at_fourth_order() {
        let o = Oscillator {
            frequency: 30.0,
            damping: 0.02,
        };
        let (p, z, w, t) = (30.0f64, 0.02f64, 11.0f64, 1.0f64);
        // Steady state x_s = A sin ωt + B cos ωt.
        let d = (p * p - w * w).powi(2) + (2.0 * z * p * w).powi(2);
        let (a, b) = ((p * p - w * w) / d, -2.0 * z * p * w / d);
        let wd = p * (1.0 - z * z).sqrt();
        let (hx, hv) = (-b, -a * w);
        let free =
            (-z * p * t).exp() * (hx * (wd * t).cos() + (hv + z * p * hx) / wd * (wd * t).sin());
        let exact = a * (w * t).sin() + b * (w * t).cos() + free;
        let error = |steps: usize| {
            let h = t / steps as f64;
            let step = o.hermite_step(h);
            let f = |s: f64| ((w * s).sin(), w * (w * s).cos());
            let mut state = (0.0, 0.0);
            for n in 0..steps {
                let s = n as f64 * h;
                state = step.advance(state, f(s), f(s + h));
            }
            (state.0 - exact).abs()
        };
        let errors: Vec<f64> = [40, 80, 160].map(error).to_vec();
        for pair in errors.windows(2) {
            let ratio = pair[0] / pair[1];
            assert!((14.0..18.0).contains(&ratio), "{errors:?}: ratio {ratio}");
        }
    }

    /// `φ_k(z) = ∫₀¹ e^{(1−θ)z} θ^{k−1} dθ / (k−1)!` by Simpson's rule on
    /// 4000 panels, against both branches of [`phi4`], at small, moderate
    /// and resonant arguments.
    #[test]
    fn the_phi_functions_are_their_integrals() {
        let points = [
            (1e-3, 0.0),
            (-0.02, 0.3),
            (0.0, 0.99),
            (0.0, 1.01),
            (-0.3, 1.9),
            (0.0, std::f64::consts::PI),
        ];
        for (re, im) in points {
            let z = Complex { re, im };
            let phis = phi4(z);
            let panels = 4000;
            for (k, phi) in phis.iter().enumerate() {
                let factorial: f64 = (1..=k).map(|i| i as f64).product();
                let integrand = |theta: f64| {
                    z.scale(1.0 - theta)
                        .exp()
                        .scale(theta.powi(k as i32) / factorial)
                };
                let dt = 1.0 / panels as f64;
                let mut sum = integrand(0.0).add(integrand(1.0));
                for i in 1..panels {
                    let weight = if i % 2 == 1 { 4.0 } else { 2.0 };
                    sum = sum.add(integrand(i as f64 * dt).scale(weight));
                }
                let quadrature = sum.scale(dt / 3.0);
                let error = phi.add(quadrature.scale(-1.0)).norm() / quadrature.norm();
                assert!(
                    error < 1e-13,
                    "φ_{} at {z:?}: {phi:?} against {quadrature:?}",
                    k + 1
                );
            }
        }
    }
}
