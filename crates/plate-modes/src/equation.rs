//! The characteristic equations of the Appendix, without the poles of `tan`.
//!
//! The Appendix writes the frequency equations as
//! `tan(β/2) = -(α/β) [(B+s)/(A-s)]² tanh(α/2)` (symmetric) and
//! `tan(β/2) = (β/α) [(A-s)/(B+s)]² tanh(α/2)` (antisymmetric), with
//! `A = α²`, `B = β²` and `s = (D_1/D_y) κ²`. Multiplying through by the
//! denominators gives functions with the same roots and no poles:
//!
//! $$ F_s = α (B+s)^2 \tanh\tfrac{α}{2}\, \tilde C + B (A-s)^2 \tilde S, \qquad
//!    F_a = α (B+s)^2 \tilde S - (A-s)^2 \tanh\tfrac{α}{2}\, \tilde C, $$
//!
//! with `S̃ = sin(β/2)/β`, `C̃ = cos(β/2)` for `B > 0`, `S̃ = 1/2`, `C̃ = 1` at
//! `B = 0`, and, for `B = -β'² < 0`, both divided by `cosh(β'/2)`:
//! `S̃ = tanh(β'/2)/β'`, `C̃ = 1`. Each is smooth in `B` through zero.
//!
//! For `B > 0`, `F_s = R sin(β/2 + θ)` and `F_a = (R'/β) sin(β/2 - θ')` with
//! `θ, θ' ∈ [0, π/2]`, so the symmetric roots lie in `β ∈ [(2k-1)π, 2kπ]` and
//! the antisymmetric ones in `β ∈ [2kπ, (2k+1)π]`: the intervals `[jπ, (j+1)π]`
//! alternate between the two parities, and each one for `j >= 1` holds an odd
//! number of roots with a strict sign change across it.

use crate::{Harmonic, Parity, shape::BetaBranch};

/// The pole-free characteristic function of `parity` at `β` (by branch).
pub fn characteristic(harmonic: &Harmonic, parity: Parity, beta: BetaBranch) -> f64 {
    let b = beta.beta_squared();
    let a = harmonic.alpha_squared(b);
    let alpha = a.sqrt();
    let s = harmonic.s;
    let tanh_half = (0.5 * alpha).tanh();
    let (s_tilde, c_tilde) = match beta {
        BetaBranch::Trigonometric(x) => {
            let (sn, cs) = (0.5 * x).sin_cos();
            (sn / x, cs)
        }
        BetaBranch::Zero => (0.5, 1.0),
        BetaBranch::Hyperbolic(x) => {
            if x < 1e-8 {
                (0.5, 1.0)
            } else {
                ((0.5 * x).tanh() / x, 1.0)
            }
        }
    };
    let bs2 = (b + s) * (b + s);
    let as2 = (a - s) * (a - s);
    match parity {
        Parity::Symmetric => alpha * bs2 * tanh_half * c_tilde + b * as2 * s_tilde,
        Parity::Antisymmetric => alpha * bs2 * s_tilde - as2 * tanh_half * c_tilde,
    }
}

/// The signs of the characteristic function of interval `j` (`β ∈ [jπ, (j+1)π]`)
/// at its two ends, known from the phase form in the module docs. Evaluated in
/// floating point, `sin` and `cos` at `jπ/2` are not exactly zero, and for very
/// large `α` that rounding times `(A - s)²` can flip the sign at an end; the
/// bracketing uses these signs instead. The lower end of `j = 0` (`β = 0`) has
/// no fixed sign.
pub fn endpoint_signs(j: u32) -> (Option<f64>, Option<f64>) {
    let k = j.div_ceil(2);
    let alternating = if k.is_multiple_of(2) { 1.0 } else { -1.0 }; // (-1)^k
    if !j.is_multiple_of(2) {
        // Symmetric, β ∈ [(2k-1)π, 2kπ]: signs (-1)^(k+1) and (-1)^k.
        (Some(-alternating), Some(alternating))
    } else if k == 0 {
        (None, Some(1.0))
    } else {
        // Antisymmetric, β ∈ [2kπ, (2k+1)π]: signs -(-1)^k and (-1)^k.
        (Some(-alternating), Some(alternating))
    }
}
