//! Typed errors of the integrators.

/// Why an integration stopped short.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RknError {
    /// The adaptive step fell below what the time can resolve.
    #[error("step size underflow at t = {t}: the error control asked for h = {h:e}")]
    StepTooSmall { t: f64, h: f64 },

    /// The system returned a non-finite acceleration.
    #[error("the accelerations became non-finite at t = {t}")]
    NonFinite { t: f64 },

    /// More steps than allowed.
    #[error("more than {max_steps} steps before t = {t}")]
    TooManySteps { t: f64, max_steps: usize },

    /// More restarts than allowed: a caller that restarts the integration
    /// at events (a wheel's contact switches) met too many of them.
    #[error(
        "more than {restarts} restarts at events before t = {t}: an event recurs at once \
         each time (a wheel that lands and lifts off again chatters)"
    )]
    TooManyRestarts { t: f64, restarts: usize },

    /// An implicit step's corrections did not contract, even at its
    /// shortest length.
    #[error("the exponential step's interface corrections did not converge at t = {t} s")]
    NotConverged { t: f64 },

    /// Inputs that cannot be integrated.
    #[error("invalid integration input: {reason}")]
    InvalidInput { reason: &'static str },
}
