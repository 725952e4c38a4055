//! The orthotropic plate and the y-equation of one harmonic.
//!
//! A mode is `W = Y(η) sin(mπx/a)` with `η = y/b`. Substituted into the free
//! vibration form of eq. (1) of the seed paper it gives, per harmonic `m`,
//!
//! $$ Y'''' - 2 \frac{H}{D_y} \kappa^2 Y'' + \Big(\frac{D_x}{D_y}\kappa^4 - \Omega\Big) Y = 0,
//!    \qquad \kappa = \frac{m \pi b}{a}, \quad \Omega = \frac{\rho p^2 b^4}{D_y}, $$
//!
//! (primes are d/dη), with the free-edge conditions at `η = ±1/2`
//!
//! $$ Y'' - s Y = 0 \;(M_y = 0), \qquad Y''' - q Y' = 0 \;(V_y = 0),
//!    \qquad s = \frac{D_1}{D_y}\kappa^2, \quad q = \Big(\frac{2H}{D_y} - \frac{D_1}{D_y}\Big)\kappa^2 .$$
//!
//! The characteristic roots are `r² = α²` and `r² = -β²` with
//! `α² - β² = 2 (H/D_y) κ²` (the Appendix's second equation). This crate uses
//! `t = β²` as the one unknown: it may be negative (hyperbolic branch), and
//! `Ω(t) = t (t + 2 (H/D_y) κ²) + (D_x/D_y) κ⁴` grows monotonically with it over
//! the whole range where modes exist, so ordering by `t` orders by frequency.
//! The paper's frequency parameter is
//! `λ = ρ p² a⁴ / D_x = m⁴π⁴ + (D_y/D_x)(a/b)⁴ α²β²`.

use crate::ModeError;
use std::f64::consts::PI;

/// Smallest length, rigidity or density accepted (in any consistent units).
pub const MIN_VALUE: f64 = 1e-100;
/// Largest length, rigidity or density accepted.
pub const MAX_VALUE: f64 = 1e100;
/// Smallest `b/a` accepted (and `1/MIN_ASPECT` the largest).
pub const MIN_ASPECT: f64 = 1e-3;
/// Smallest `D_x/D_y` accepted (and the reciprocal the largest, also for
/// `H/D_y`).
pub const MIN_RATIO: f64 = 1e-8;
/// Smallest `H/D_y` accepted: a nearly torsion-free plate is representable.
pub const MIN_TORSION_RATIO: f64 = 1e-16;
/// Largest `H/sqrt(D_x D_y)` accepted (1 for an isotropic plate, 0.1 to 2 for
/// grillages): beyond it the static strip solutions lose digits to
/// cancellation (1e-8 relative at 1e5, measured against 450-digit arithmetic).
pub const MAX_TORSION_DOMINANCE: f64 = 100.0;

/// An orthotropic plate simply supported at `x = 0, a` and free at `y = ±b/2`.
///
/// Any consistent unit system works; only `D_x/ρ` and ratios enter the
/// frequencies. The seed paper uses kgf, m and s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plate {
    /// Span `a` between the simple supports.
    span: f64,
    /// Width `b` between the free edges.
    width: f64,
    /// Longitudinal flexural rigidity `D_x`.
    dx: f64,
    /// Transverse flexural rigidity `D_y`.
    dy: f64,
    /// Effective torsional rigidity `H = D_1 + 2 D_xy`.
    h: f64,
    /// Coupling rigidity `D_1` (the paper takes `ν D_y`).
    d1: f64,
    /// Mass per unit area `ρ`.
    rho: f64,
}

impl Plate {
    /// Checks that the plate is physical: positive lengths, rigidities and
    /// density, a positive torsional rigidity `D_xy = (H - D_1)/2`, and
    /// `0 <= D_1 < sqrt(D_x D_y)`, so that the strain energy is positive
    /// definite and every frequency is real and positive. Values must also lie
    /// within `[MIN_VALUE, MAX_VALUE]`, `b/a` within `[1e-3, 1e3]`, `D_x/D_y`
    /// within `[1e-8, 1e8]`, `H/D_y` within `[1e-16, 1e8]` and
    /// `H/sqrt(D_x D_y)` at most 100, so that every harmonic up to `m = 500`
    /// stays representable and accurate.
    pub fn new(
        span: f64,
        width: f64,
        dx: f64,
        dy: f64,
        h: f64,
        d1: f64,
        rho: f64,
    ) -> Result<Self, ModeError> {
        for (name, value) in [
            ("span", span),
            ("width", width),
            ("dx", dx),
            ("dy", dy),
            ("h", h),
            ("rho", rho),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(ModeError::NotPositive { name, value });
            }
            if !(MIN_VALUE..=MAX_VALUE).contains(&value) {
                return Err(ModeError::OutOfScale {
                    name,
                    value,
                    min: MIN_VALUE,
                    max: MAX_VALUE,
                });
            }
        }
        for (name, value, min, max) in [
            ("width / span", width / span, MIN_ASPECT, 1.0 / MIN_ASPECT),
            ("dx / dy", dx / dy, MIN_RATIO, 1.0 / MIN_RATIO),
            ("h / dy", h / dy, MIN_TORSION_RATIO, 1.0 / MIN_RATIO),
            (
                "h / sqrt(dx*dy)",
                h / (dx.sqrt() * dy.sqrt()),
                0.0,
                MAX_TORSION_DOMINANCE,
            ),
        ] {
            if !(min..=max).contains(&value) {
                return Err(ModeError::OutOfScale {
                    name,
                    value,
                    min,
                    max,
                });
            }
        }
        if !(d1.is_finite() && d1 >= 0.0) {
            return Err(ModeError::NegativeD1 { value: d1 });
        }
        if h <= d1 {
            return Err(ModeError::NoTorsionalRigidity { h, d1 });
        }
        // sqrt of each factor, so that small rigidities do not underflow.
        let limit = dx.sqrt() * dy.sqrt();
        if d1 >= limit {
            return Err(ModeError::IndefiniteEnergy { d1, dx, dy, limit });
        }
        Ok(Self {
            span,
            width,
            dx,
            dy,
            h,
            d1,
            rho,
        })
    }

    /// Span `a`.
    pub fn span(&self) -> f64 {
        self.span
    }
    /// Width `b`.
    pub fn width(&self) -> f64 {
        self.width
    }
    /// `D_x`.
    pub fn dx(&self) -> f64 {
        self.dx
    }
    /// `D_y`.
    pub fn dy(&self) -> f64 {
        self.dy
    }
    /// `H`.
    pub fn h(&self) -> f64 {
        self.h
    }
    /// `D_1`.
    pub fn d1(&self) -> f64 {
        self.d1
    }
    /// `ρ`, mass per unit area.
    pub fn rho(&self) -> f64 {
        self.rho
    }

    /// The nondimensional y-equation of harmonic `m`.
    pub fn harmonic(&self, m: u32) -> Result<Harmonic, ModeError> {
        if m == 0 {
            return Err(ModeError::InvalidHarmonic { m });
        }
        let kappa = f64::from(m) * PI * self.width / self.span;
        let kappa2 = kappa * kappa;
        let h_ratio = self.h / self.dy;
        let d_ratio = self.dx / self.dy;
        let d1_ratio = self.d1 / self.dy;
        let aspect = self.span / self.width;
        Ok(Harmonic {
            m,
            kappa,
            two_h_kappa2: 2.0 * h_ratio * kappa2,
            dx_kappa4: d_ratio * kappa2 * kappa2,
            s: d1_ratio * kappa2,
            q: (2.0 * h_ratio - d1_ratio) * kappa2,
            // (h - d1)(h + d1) rather than h² - d1²: no cancellation as H → D1.
            t_min: -kappa2 * d1_ratio * d1_ratio
                / (h_ratio + ((h_ratio - d1_ratio) * (h_ratio + d1_ratio)).sqrt()),
            lambda_scale: aspect.powi(4) / d_ratio,
            beam_lambda: (f64::from(m) * PI).powi(4),
            omega_scale: (self.dx / self.rho).sqrt() / self.span / self.span,
        })
    }
}

/// The y-equation of one harmonic, in the nondimensional form of the module docs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Harmonic {
    /// Harmonic number `m`.
    pub m: u32,
    /// `κ = mπ b / a`.
    pub kappa: f64,
    /// `α² - β² = 2 (H/D_y) κ²`.
    pub two_h_kappa2: f64,
    /// `(D_x/D_y) κ⁴`, the value of `Ω` for the beam mode `Y = 1`.
    pub dx_kappa4: f64,
    /// `s = (D_1/D_y) κ²` of the moment condition `Y'' - s Y = 0`.
    pub s: f64,
    /// `q = (2H/D_y - D_1/D_y) κ²` of the shear condition `Y''' - q Y' = 0`.
    pub q: f64,
    /// Lowest `t = β²` at which a mode can exist. The Rayleigh quotient is
    /// bounded below by `(D_x - D_1²/D_y) k⁴ / ρ`, which is `Ω(t_min)`; it is
    /// zero when `D_1 = 0` and negative otherwise.
    pub t_min: f64,
    /// `(a/b)⁴ D_y/D_x`, so that `λ = m⁴π⁴ + lambda_scale · α²β²`.
    lambda_scale: f64,
    /// `m⁴π⁴`, the beam value of `λ`.
    beam_lambda: f64,
    /// `sqrt(D_x / (ρ a⁴))`, so that `p = omega_scale · sqrt(λ)`.
    omega_scale: f64,
}

impl Harmonic {
    /// `α² = t + 2 (H/D_y) κ²`.
    pub fn alpha_squared(&self, t: f64) -> f64 {
        t + self.two_h_kappa2
    }

    /// `Ω = ρ p² b⁴ / D_y` at `t = β²`.
    pub fn omega_nd(&self, t: f64) -> f64 {
        t * self.alpha_squared(t) + self.dx_kappa4
    }

    /// The paper's `λ = ρ p² a⁴ / D_x` at `t = β²`.
    pub fn lambda(&self, t: f64) -> f64 {
        self.beam_lambda + self.lambda_scale * self.alpha_squared(t) * t
    }

    /// `λ` from `Ω`, for the Rayleigh-Ritz check.
    pub fn lambda_from_omega_nd(&self, omega_nd: f64) -> f64 {
        self.lambda_scale * omega_nd
    }

    /// Circular frequency `p` (rad per unit of time) from `λ`.
    pub fn circular_frequency(&self, lambda: f64) -> f64 {
        self.omega_scale * lambda.sqrt()
    }
}
