//! Typed errors of the mode solver.

use crate::Parity;

/// Why the modes of a plate could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModeError {
    /// A length, rigidity or density that must be positive is not.
    #[error("{name} = {value}: must be a positive finite number")]
    NotPositive { name: &'static str, value: f64 },

    /// `D1` must be finite and non-negative.
    #[error("d1 = {value}: must be a finite number >= 0")]
    NegativeD1 { value: f64 },

    /// The torsional rigidity `Dxy = (H - D1)/2` must be positive.
    #[error(
        "h = {h} with d1 = {d1}: h must exceed d1, because the torsional rigidity \
         Dxy = (h - d1)/2 must be positive"
    )]
    NoTorsionalRigidity { h: f64, d1: f64 },

    /// The bending strain energy is positive definite only when `D1^2 < Dx Dy`.
    #[error(
        "d1 = {d1} with dx = {dx}, dy = {dy}: d1 must be below sqrt(dx*dy) = {limit} \
         for the strain energy to be positive definite"
    )]
    IndefiniteEnergy {
        d1: f64,
        dx: f64,
        dy: f64,
        limit: f64,
    },

    /// A length, rigidity or density outside the range the solver represents.
    #[error("{name} = {value:e}: must lie between {min:e} and {max:e}")]
    OutOfScale {
        name: &'static str,
        value: f64,
        min: f64,
        max: f64,
    },

    /// A frequency or shape that overflows or underflows floating point.
    #[error(
        "mode m = {m}, n = {n} is not representable in floating point (overflow or \
         underflow): the plate's proportions are too extreme for this harmonic"
    )]
    NotRepresentable { m: u32, n: u32 },

    /// Harmonics are numbered from 1.
    #[error("m = {m}: the harmonic number must be at least 1")]
    InvalidHarmonic { m: u32 },

    /// Bracketing found a sign change that Brent's method could not close.
    #[error(
        "no root of the {parity} characteristic function for m = {m} in the bracket \
         [{lo}, {hi}]"
    )]
    NoRootInBracket {
        m: u32,
        parity: Parity,
        lo: f64,
        hi: f64,
    },

    /// A patch `[c - e, c + e]` that does not lie on the deck `[-1/2, 1/2]`.
    #[error(
        "patch centred at y/b = {center} with half-width {half_width} (in units of b) \
         leaves the deck [-0.5, 0.5]"
    )]
    PatchOffDeck { center: f64, half_width: f64 },

    /// The Rayleigh-Ritz matrices could not be factored or diagonalised.
    #[error("Rayleigh-Ritz check failed for m = {m}: {reason}")]
    RitzFailed { m: u32, reason: &'static str },
}
