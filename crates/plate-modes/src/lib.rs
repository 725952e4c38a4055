//! Free-vibration modes of an orthotropic plate simply supported at `x = 0, a`
//! and free at `y = ±b/2`: the Appendix of the seed paper, solved exactly per
//! harmonic.
//!
//! A mode is `W = Y_mn(y) sin(mπx/a)` with circular frequency `p_mn`. For each
//! harmonic `m` the crate finds the roots of the Appendix's characteristic
//! equations (rewritten without poles, see [`equation`]), ordered by
//! frequency, and returns `α_mn`, `β_mn`, `λ_mn = ρ p² a⁴ / D_x`, `p_mn`, and
//! the shape with three derivatives, `K_mn` and the patch integral in closed
//! form. Every branch is covered: `D_1 = 0` with its rigid-in-y mode `Y = 1`
//! (`β = 0`, `λ = m⁴π⁴`); `D_1 > 0`, where the lowest modes lie below the beam
//! frequency and `β² < 0`; and any `H²` against `D_x D_y`.
//!
//! [`ritz`] is an independent Rayleigh-Ritz discretisation of the same
//! y-eigenproblem, solved with faer, for checking.
//!
//! ```
//! use plate_modes::{Plate, modes};
//! // The paper's slab bridge (Table 1, kgf-m-s units).
//! let plate = Plate::new(5.0, 5.0, 6.25e6, 6.25e6, 6.25e6, 0.0, 60.0)?;
//! let first = &modes(&plate, 1, 4)?;
//! let hz: Vec<f64> = first.iter().map(|mode| mode.frequency_hz()).collect();
//! assert!((hz[0] - 20.27).abs() < 0.05); // Table 2: 20.27 Hz
//! # Ok::<(), plate_modes::ModeError>(())
//! ```

pub mod equation;
mod error;
mod plate;
pub mod ritz;
mod roots;
pub mod shape;

pub use error::ModeError;
pub use plate::{Harmonic, Plate};
pub use shape::{BetaBranch, Shape, ShapeValue};

use roots::roots_in;
use std::f64::consts::PI;

/// Symmetry of a mode shape about the centre line `y = 0`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Parity {
    /// `Y(-η) = Y(η)` (the Appendix's odd `n` when the parities alternate).
    Symmetric,
    /// `Y(-η) = -Y(η)`.
    Antisymmetric,
}

impl std::fmt::Display for Parity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Symmetric => "symmetric",
            Self::Antisymmetric => "antisymmetric",
        })
    }
}

/// One free-vibration mode `Y_mn(y) sin(mπx/a)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mode {
    /// Harmonic number along the span.
    pub m: u32,
    /// Rank of the mode within its harmonic, by frequency, from 1.
    pub n: u32,
    /// Symmetry about the centre line.
    pub parity: Parity,
    /// `α_mn`, always real and positive.
    pub alpha: f64,
    /// `β_mn²`; negative on the hyperbolic branch (`D_1 > 0`, below the beam
    /// frequency), where `β = i|β|`.
    pub beta_squared: f64,
    /// `λ_mn = ρ p_mn² a⁴ / D_x`.
    pub lambda: f64,
    /// Circular frequency `p_mn` in radians per unit of time.
    pub omega: f64,
    /// The shape `Y_mn` across the width, normalised to `Y(b/2) = 1`.
    pub shape: Shape,
}

impl Mode {
    /// `β_mn` as a signed number: `+|β|` when `β² >= 0`, `-|β|` on the
    /// hyperbolic branch where `β² < 0`.
    pub fn beta(&self) -> f64 {
        self.beta_squared.abs().sqrt().copysign(self.beta_squared)
    }

    /// Frequency `p_mn / 2π` in cycles per unit of time (Hz for seconds).
    pub fn frequency_hz(&self) -> f64 {
        self.omega / (2.0 * PI)
    }
}

/// The first `count` modes of harmonic `m`, symmetric and antisymmetric,
/// ordered by frequency.
///
/// Each root is refined by Brent's method to machine precision in `β` (or in
/// `|β|` on the hyperbolic branch).
///
/// When `D_1 > 0` and `m` is large, the lowest symmetric and antisymmetric
/// modes are edge modes whose frequencies agree to rounding; their order, and
/// so their `n`, is then arbitrary. Identify such modes by `parity` as well.
pub fn modes(plate: &Plate, m: u32, count: usize) -> Result<Vec<Mode>, ModeError> {
    let harmonic = plate.harmonic(m)?;
    let mut found: Vec<(f64, Parity)> = Vec::with_capacity(count + 2);
    if count == 0 {
        return Ok(Vec::new());
    }
    if harmonic.s == 0.0 {
        // D1 = 0: the rigid-in-y mode Y = 1, β = 0 (Appendix, case 2).
        found.push((0.0, Parity::Symmetric));
    }
    if harmonic.t_min < 0.0 {
        // Hyperbolic branch, β² = -β'² in (t_min, 0); β' = 0 belongs to the
        // trigonometric scan below.
        let beta_max = (-harmonic.t_min).sqrt();
        for parity in [Parity::Symmetric, Parity::Antisymmetric] {
            let mut f =
                |x: f64| equation::characteristic(&harmonic, parity, BetaBranch::Hyperbolic(x));
            let roots = roots_in(&mut f, 0.0, beta_max, 256, (None, None))
                .map_err(|(_, lo, hi)| no_root(m, parity, -lo * lo, -hi * hi))?;
            found.extend(
                roots
                    .into_iter()
                    .filter(|&x| x > 0.0)
                    .map(|x| (-x * x, parity)),
            );
        }
    }
    // Trigonometric branch: interval j of β is [jπ, (j+1)π); even j holds the
    // antisymmetric roots, odd j the symmetric ones (see `equation`).
    let mut j = 0_u32;
    while found.len() < count {
        let parity = if j.is_multiple_of(2) {
            Parity::Antisymmetric
        } else {
            Parity::Symmetric
        };
        let lo = f64::from(j) * PI;
        let hi = lo + PI;
        let mut f = |x: f64| {
            let branch = if x == 0.0 {
                BetaBranch::Zero
            } else {
                BetaBranch::Trigonometric(x)
            };
            equation::characteristic(&harmonic, parity, branch)
        };
        let samples = if j == 0 { 128 } else { 16 };
        let roots = roots_in(&mut f, lo, hi, samples, equation::endpoint_signs(j))
            .map_err(|(_, a, b)| no_root(m, parity, a * a, b * b))?;
        if j >= 1 && roots.is_empty() {
            // Guaranteed by the sign change across the interval; reaching this
            // means the function was not evaluated as designed.
            return Err(no_root(m, parity, lo * lo, hi * hi));
        }
        found.extend(roots.into_iter().map(|x| (x * x, parity)));
        j += 1;
    }
    found.sort_by(|a, b| a.0.total_cmp(&b.0));
    found.truncate(count);
    found
        .into_iter()
        .zip(1..)
        .map(|((t, parity), n)| build_mode(&harmonic, n, t, parity))
        .collect()
}

fn no_root(m: u32, parity: Parity, lo: f64, hi: f64) -> ModeError {
    ModeError::NoRootInBracket { m, parity, lo, hi }
}

fn build_mode(harmonic: &Harmonic, n: u32, t: f64, parity: Parity) -> Result<Mode, ModeError> {
    let alpha = harmonic.alpha_squared(t).sqrt();
    let lambda = harmonic.lambda(t);
    let omega = harmonic.circular_frequency(lambda);
    let branch = BetaBranch::from_beta_squared(t);
    let shape = Shape::new(parity, alpha, branch, harmonic.s, harmonic.q);
    let k = shape.k();
    if !([alpha, lambda, omega, k]
        .iter()
        .all(|v| v.is_finite() && *v > 0.0)
        && t.is_finite())
    {
        return Err(ModeError::NotRepresentable { m: harmonic.m, n });
    }
    Ok(Mode {
        m: harmonic.m,
        n,
        parity,
        alpha,
        beta_squared: t,
        lambda,
        omega,
        shape,
    })
}
