//! Runge-Kutta-Nyström integration of second-order systems
//! `q'' = f(t, q)` and `q'' = f(t, q, q')`.
//!
//! The seed paper integrates its coupled equations (7)-(8) "by the
//! Runge-Kutta-Nyström method"; once the accelerations are substituted they
//! are exactly `q'' = F(t, q)`. This crate knows nothing of bridges:
//!
//! - [`tableau::RKN4`], the classical fourth-order method, with velocity
//!   stages for damped systems: the paper's fixed-step scheme;
//! - [`tableau::DEP_RKN64`], the embedded RKN6(4)6FM pair of Dormand,
//!   El-Mikkawy and Prince (1987), for error control;
//! - [`tableau::DOPRI54`], the Dormand-Prince pair RK5(4) in Nyström form,
//!   for error control on damped systems;
//! - [`oscillator`], one damped oscillator advanced exactly over a step of
//!   linear forcing (Nigam-Jennings in φ-function form), or of the cubic
//!   Hermite forcing its ends' values and slopes give (exponential-Hermite);
//! - [`integrate`], one loop for fixed and adaptive steps, which lands exactly
//!   on the stop time, never allocates, and calls an [`Observer`] with every
//!   accepted step and its quintic Hermite dense output ([`dense`]).
//!
//! ```
//! use rkn::{SecondOrderSystem, Undamped, StepControl, Workspace, integrate, Ignore, tableau::RKN4};
//! struct Oscillator;
//! impl SecondOrderSystem for Oscillator {
//!     fn dimension(&self) -> usize { 1 }
//!     fn accel(&self, _t: f64, q: &[f64], out: &mut [f64]) { out[0] = -q[0]; }
//! }
//! let mut ws = Workspace::new(1, 4);
//! let control = StepControl::fraction_of_period(0.01, 2.0 * std::f64::consts::PI);
//! let end = integrate(&Undamped(&Oscillator), &RKN4, control, 0.0, 1.0, &[1.0], &[0.0], &mut ws, &mut Ignore)?;
//! assert_eq!(end.t, 1.0);
//! assert!((ws.q()[0] - 1f64.cos()).abs() < 1e-7); // RKN4 with h = 0.063
//! # Ok::<(), rkn::RknError>(())
//! ```

pub mod dense;
mod error;
mod integrate;
pub mod oscillator;
pub mod stability;
mod system;
pub mod tableau;

pub use dense::Step;
pub use error::RknError;
pub use integrate::{
    Flow, Ignore, Observer, Outcome, Stats, StepControl, Workspace, integrate, resume,
};
pub use system::{DampedSecondOrderSystem, SecondOrderSystem, Undamped};
