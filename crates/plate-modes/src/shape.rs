//! Mode shapes across the width, from the Appendix of the seed paper.
//!
//! Both parities take one form. With `A = α²`, `B = β²` (signed) and
//! `s = (D_1/D_y) κ²`,
//!
//! $$ Y(η) = \frac{(B + s)\, e_α(η) + (A - s)\, e_β(η)}{A + B}, $$
//!
//! where each `e` is the Appendix's hyperbolic or trigonometric function
//! divided by its value at the edge `η = 1/2`:
//!
//! | parity        | `e_α`                  | `e_β`, `β² > 0`       | `β = 0` | `e_β`, `β² = -β'² < 0`    |
//! |---------------|------------------------|-----------------------|---------|---------------------------|
//! | symmetric     | `cosh αη / cosh(α/2)`  | `cos βη / cos(β/2)`   | `1`     | `cosh β'η / cosh(β'/2)`   |
//! | antisymmetric | `sinh αη / sinh(α/2)`  | `sin βη / sin(β/2)`   | `2η`    | `sinh β'η / sinh(β'/2)`   |
//!
//! This is the Appendix's `Y_mn` up to a constant factor: it is normalised so
//! that `Y(1/2) = 1` at the edge `y = +b/2`. The moment condition
//! `Y'' - sY = 0` holds identically; the shear condition is the characteristic
//! equation. Hyperbolic functions are evaluated as decaying exponentials
//! (`e^{x(|η| - 1/2)}`), so nothing overflows for large `m`.
//!
//! `K_mn = (1/2) ∫ Y² dη` over `[-1/2, 1/2]` (PHYSICS.md) and the patch average
//! `(1/2e) ∫ Y dy` over `[c - e, c + e]` are in closed form.

use crate::{ModeError, Parity};

/// The `β` part of a shape, by the sign of `β²`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BetaBranch {
    /// `β² > 0`: trigonometric, `β` given.
    Trigonometric(f64),
    /// `β = 0` (the rigid-in-y mode `Y = 1` when `D_1 = 0`).
    Zero,
    /// `β² = -β'² < 0`: hyperbolic, `β'` given.
    Hyperbolic(f64),
}

impl BetaBranch {
    /// The branch of `t = β²`.
    pub fn from_beta_squared(t: f64) -> Self {
        if t > 0.0 {
            Self::Trigonometric(t.sqrt())
        } else if t < 0.0 {
            Self::Hyperbolic((-t).sqrt())
        } else {
            Self::Zero
        }
    }

    /// `β²`, signed.
    pub fn beta_squared(self) -> f64 {
        match self {
            Self::Trigonometric(b) => b * b,
            Self::Zero => 0.0,
            Self::Hyperbolic(b) => -b * b,
        }
    }
}

/// A value of `Y` with its first three derivatives in `η = y/b`.
///
/// Derivatives in `y` are these divided by `b`, `b²` and `b³`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ShapeValue {
    /// `Y`.
    pub value: f64,
    /// `dY/dη`.
    pub d1: f64,
    /// `d²Y/dη²`.
    pub d2: f64,
    /// `d³Y/dη³`.
    pub d3: f64,
}

impl ShapeValue {
    fn scaled(self, c: f64) -> Self {
        Self {
            value: c * self.value,
            d1: c * self.d1,
            d2: c * self.d2,
            d3: c * self.d3,
        }
    }
    fn plus(self, o: Self) -> Self {
        Self {
            value: self.value + o.value,
            d1: self.d1 + o.d1,
            d2: self.d2 + o.d2,
            d3: self.d3 + o.d3,
        }
    }
}

/// One edge-normalised basis function `e(η)` with `e(1/2) = 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
enum EdgeFunction {
    /// `cosh xη / cosh(x/2)`, `x > 0`.
    Cosh(f64),
    /// `sinh xη / sinh(x/2)`, `x > 0`.
    Sinh(f64),
    /// `cos xη / cos(x/2)`.
    Cos(f64),
    /// `sin xη / sin(x/2)`.
    Sin(f64),
    /// `1`.
    One,
    /// `2η`.
    Linear,
}

/// `(e^{x(u - 1/2)}, e^{-2xu})` for `u = |η|`, the pieces of every scaled
/// hyperbolic function.
fn decaying(x: f64, u: f64) -> (f64, f64) {
    ((x * (u - 0.5)).exp(), (-2.0 * x * u).exp())
}

/// `x³/3! + σ x⁵/5! + σ² x⁷/7! + ...`: `sinh x - x` for `σ = 1`, `x - sin x`
/// for `σ = -1`. Used for `|x| < 1/2`, where ten terms reach machine precision
/// (each term is at most `1/80` of the last).
fn cubic_series(x: f64, sigma: f64) -> f64 {
    let x2 = x * x;
    let mut term = x * x2 / 6.0;
    let mut sum = 0.0_f64;
    for k in 2..12 {
        sum += term;
        let k = f64::from(k);
        term *= sigma * x2 / ((2.0 * k) * (2.0 * k + 1.0));
    }
    sum
}

/// `sinh x - x`, accurate for small `x`.
fn sinh_minus_x(x: f64) -> f64 {
    if x.abs() < 0.5 {
        cubic_series(x, 1.0)
    } else {
        x.sinh() - x
    }
}

/// `x - sin x`, accurate for small `x`.
fn x_minus_sin(x: f64) -> f64 {
    if x.abs() < 0.5 {
        cubic_series(x, -1.0)
    } else {
        x - x.sin()
    }
}

impl EdgeFunction {
    fn eval(self, eta: f64) -> ShapeValue {
        let sign = if eta < 0.0 { -1.0 } else { 1.0 };
        let u = eta.abs();
        match self {
            Self::Cosh(x) => {
                let (g, d) = decaying(x, u);
                let norm = 1.0 + (-x).exp();
                let c = g * (1.0 + d) / norm; // cosh xη / cosh(x/2)
                let s = sign * g * (-(-2.0 * x * u).exp_m1()) / norm; // sinh xη / cosh(x/2)
                ShapeValue {
                    value: c,
                    d1: x * s,
                    d2: x * x * c,
                    d3: x * x * x * s,
                }
            }
            Self::Sinh(x) => {
                let (g, d) = decaying(x, u);
                let den = -(-x).exp_m1();
                let s = sign * g * (-(-2.0 * x * u).exp_m1()) / den; // sinh xη / sinh(x/2)
                let xc = x * g * (1.0 + d) / den; // x cosh xη / sinh(x/2)
                ShapeValue {
                    value: s,
                    d1: xc,
                    d2: x * x * s,
                    d3: x * x * xc,
                }
            }
            Self::Cos(x) => {
                let inv = 1.0 / (0.5 * x).cos();
                let (sn, cs) = (x * eta).sin_cos();
                ShapeValue {
                    value: cs * inv,
                    d1: -x * sn * inv,
                    d2: -x * x * cs * inv,
                    d3: x * x * x * sn * inv,
                }
            }
            Self::Sin(x) => {
                let inv = 1.0 / (0.5 * x).sin();
                let (sn, cs) = (x * eta).sin_cos();
                let xc = x * cs * inv;
                ShapeValue {
                    value: sn * inv,
                    d1: xc,
                    d2: -x * x * sn * inv,
                    d3: -x * x * xc,
                }
            }
            Self::One => ShapeValue {
                value: 1.0,
                ..ShapeValue::default()
            },
            Self::Linear => ShapeValue {
                value: 2.0 * eta,
                d1: 2.0,
                ..ShapeValue::default()
            },
        }
    }

    /// `∫ e² dη` over `[-1/2, 1/2]`.
    fn square_integral(self) -> f64 {
        match self {
            // sech²(x/2)/2 + tanh(x/2)/x
            Self::Cosh(x) => {
                let sech = 1.0 / (0.5 * x).cosh();
                0.5 * sech * sech + (0.5 * x).tanh() / x
            }
            // (sinh x - x) / (2x sinh²(x/2))
            Self::Sinh(x) => {
                if x < 2.0 {
                    let sh = (0.5 * x).sinh();
                    sinh_minus_x(x) / (2.0 * x * sh * sh)
                } else {
                    let csch = 1.0 / (0.5 * x).sinh();
                    1.0 / ((0.5 * x).tanh() * x) - 0.5 * csch * csch
                }
            }
            // sec²(x/2)/2 + tan(x/2)/x
            Self::Cos(x) => {
                let (sn, cs) = (0.5 * x).sin_cos();
                0.5 / (cs * cs) + sn / (cs * x)
            }
            // (x - sin x) / (2x sin²(x/2))
            Self::Sin(x) => {
                let sn = (0.5 * x).sin();
                x_minus_sin(x) / (2.0 * x * sn * sn)
            }
            Self::One => 1.0,
            Self::Linear => 1.0 / 3.0,
        }
    }

    /// The mean of `e` over `[c - w, c + w]` (requires `|c| + w <= 1/2`).
    fn patch_average(self, c: f64, w: f64) -> f64 {
        if w == 0.0 {
            return self.eval(c).value;
        }
        match self {
            Self::Cosh(x) | Self::Sinh(x) => {
                let xw = x * w;
                if xw < 1.0 {
                    // e(c) · sinh(xw)/(xw): no cancellation, no overflow.
                    self.eval(c).value * sinh_minus_x(xw).mul_add(1.0 / xw, 1.0)
                } else {
                    // Difference of the antiderivative e'/x² at the ends; e' is bounded.
                    let hi = self.eval(c + w).d1;
                    let lo = self.eval(c - w).d1;
                    (hi - lo) / (x * x * 2.0 * w)
                }
            }
            Self::Cos(x) | Self::Sin(x) => {
                let xw = x * w;
                let sinc = if xw.abs() < 1e-4 {
                    1.0 - xw * xw / 6.0
                } else {
                    xw.sin() / xw
                };
                self.eval(c).value * sinc
            }
            Self::One => 1.0,
            Self::Linear => 2.0 * c,
        }
    }
}

/// The transverse shape `Y(η)` of one mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shape {
    parity: Parity,
    e_alpha: EdgeFunction,
    e_beta: EdgeFunction,
    /// `(B + s)/(A + B)`.
    c_alpha: f64,
    /// `(A - s)/(A + B)`.
    c_beta: f64,
    /// `A + B`, for the cross integral.
    a_plus_b: f64,
    /// `s` of the moment condition.
    s: f64,
    /// `q` of the shear condition.
    q: f64,
}

impl Shape {
    /// The shape for `α`, the branch of `β`, and the edge parameters `s`, `q`
    /// of [`crate::Harmonic`].
    pub fn new(parity: Parity, alpha: f64, beta: BetaBranch, s: f64, q: f64) -> Self {
        let a = alpha * alpha;
        let b = beta.beta_squared();
        let (e_alpha, e_beta) = match parity {
            Parity::Symmetric => (
                EdgeFunction::Cosh(alpha),
                match beta {
                    BetaBranch::Trigonometric(x) => EdgeFunction::Cos(x),
                    BetaBranch::Zero => EdgeFunction::One,
                    BetaBranch::Hyperbolic(x) => EdgeFunction::Cosh(x),
                },
            ),
            Parity::Antisymmetric => (
                EdgeFunction::Sinh(alpha),
                match beta {
                    BetaBranch::Trigonometric(x) => EdgeFunction::Sin(x),
                    BetaBranch::Zero => EdgeFunction::Linear,
                    BetaBranch::Hyperbolic(x) => EdgeFunction::Sinh(x),
                },
            ),
        };
        let a_plus_b = a + b;
        Self {
            parity,
            e_alpha,
            e_beta,
            c_alpha: (b + s) / a_plus_b,
            c_beta: (a - s) / a_plus_b,
            a_plus_b,
            s,
            q,
        }
    }

    /// Symmetric or antisymmetric in `y`.
    pub fn parity(&self) -> Parity {
        self.parity
    }

    /// `Y` and its derivatives in `η` at `η = y/b`, for `|η| <= 1/2`.
    pub fn eval(&self, eta: f64) -> ShapeValue {
        self.e_alpha
            .eval(eta)
            .scaled(self.c_alpha)
            .plus(self.e_beta.eval(eta).scaled(self.c_beta))
    }

    /// `∫ Y² dη` over the width, in closed form.
    ///
    /// The cross term uses `(A + B) ∫ e_α e_β = [e_α' e_β - e_α e_β']`, which
    /// follows from `e_α'' = A e_α` and `e_β'' = -B e_β`.
    pub fn square_integral(&self) -> f64 {
        let edge_alpha = self.e_alpha.eval(0.5).d1;
        let edge_beta = self.e_beta.eval(0.5).d1;
        let cross = 2.0 * (edge_alpha - edge_beta) / self.a_plus_b;
        self.c_alpha * self.c_alpha * self.e_alpha.square_integral()
            + 2.0 * self.c_alpha * self.c_beta * cross
            + self.c_beta * self.c_beta * self.e_beta.square_integral()
    }

    /// `K_mn = (1/ab) ∫∫ Y² sin²(mπx/a) dx dy = (1/2) ∫ Y² dη`.
    pub fn k(&self) -> f64 {
        0.5 * self.square_integral()
    }

    /// The patch average `(1/2e) ∫ Y dy` over `[c - e, c + e]`, with the centre
    /// and half-width given in units of the width: `center = c/b`,
    /// `half_width = e/b`. The patch must lie on the deck, `|c| + e <= b/2`
    /// (to a rounding tolerance of `1e-12`).
    ///
    /// The paper's `f_mn` is this times `sin(mπe/a)/(mπe/a)`.
    pub fn patch_average(&self, center: f64, half_width: f64) -> Result<f64, ModeError> {
        let reach = center.abs() + half_width;
        if !(center.is_finite() && half_width >= 0.0 && reach <= 0.5 + 1e-12) {
            return Err(ModeError::PatchOffDeck { center, half_width });
        }
        // Clamp a patch that touches the edge within rounding onto the deck.
        let w = if reach > 0.5 {
            (0.5 - center.abs()).max(0.0)
        } else {
            half_width
        };
        Ok(self.c_alpha * self.e_alpha.patch_average(center, w)
            + self.c_beta * self.e_beta.patch_average(center, w))
    }

    /// Residuals of the free-edge conditions at `η = +1/2`, each divided by the
    /// sum of the magnitudes of the four terms it is made of (the `α` and `β`
    /// parts of `Y''` and `sY`, or of `Y'''` and `qY'`), plus `|Y|` so that the
    /// rigid mode `Y = 1`, where every term vanishes, is well defined. The edge
    /// at `-1/2` mirrors it by parity.
    pub fn edge_residuals(&self) -> (f64, f64) {
        let a = self.e_alpha.eval(0.5).scaled(self.c_alpha);
        let b = self.e_beta.eval(0.5).scaled(self.c_beta);
        let y = a.plus(b);
        let moment_terms =
            a.d2.abs() + b.d2.abs() + self.s * (a.value.abs() + b.value.abs()) + y.value.abs();
        let shear_terms =
            a.d3.abs() + b.d3.abs() + self.q.abs() * (a.d1.abs() + b.d1.abs()) + y.value.abs();
        (
            (y.d2 - self.s * y.value).abs() / moment_terms,
            (y.d3 - self.q * y.d1).abs() / shear_terms,
        )
    }
}
