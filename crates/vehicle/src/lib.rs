//! Vehicles for bridge crossings: rigid bodies that bounce, pitch and roll,
//! joined by hitches and carried on axles of one or two wheels, each with an
//! unsprung mass, a suspension and a tyre. This crate knows nothing of
//! bridges: it turns a [`Description`] into the equations of motion on the
//! surface under the wheels,
//!
//! ```text
//! M q'' + C q' + K q = Σ_w e_w (k_w r_w + c_w r_w'),
//! F_w = F_w,static + k_w (e_wᵀ q − r_w) + c_w (e_wᵀ q' − r_w'),
//! ```
//!
//! with `q` from static equilibrium, positive downward, and `F_w` each
//! wheel's contact force, compression positive (see [`model`]).
//!
//! ```
//! let truck = vehicle::presets::by_name("two-axle-truck").unwrap();
//! let truck = vehicle::Vehicle::new(&truck, 9.81)?;
//! let loads = truck.static_axle_loads();
//! // The body's centre of mass is midway: each axle carries half the body and its own mass.
//! assert!((loads[0] - (5.0e3 + 1.0e3) * 9.81).abs() < 1e-6);
//! # Ok::<(), vehicle::VehicleError>(())
//! ```

pub mod description;
mod error;
pub mod exact;
pub mod model;
pub mod presets;

pub use description::{Axle, Body, Description};
pub use error::VehicleError;
pub use exact::ExactStep;
pub use model::{Dof, Vehicle, Wheel};
