//! The one crossing engine: a vehicle (a `[vehicle]`, or the seed paper's
//! `[load]` as a one-axle vehicle) crossing a damped bridge on its retained
//! modes `w = Σ_j Φ_j Y_j(y) sin(k_j x)`,
//!
//! $$ Φ_j'' + 2 ζ_j p_j Φ_j' + p_j^2 Φ_j = \frac{1}{ρ a b K_j}
//!        \sum_{w \,\text{on the deck}} F_w f_j(c_w) \sin k_j x_w, $$
//! $$ M q'' + C q' + K q = \sum_w e_w (k_w r_w + c_w r_w'), \qquad
//!    F_w = F_{w,\text{static}} + k_w (e_w^T q - r_w) + c_w (e_w^T q' - r_w'), $$
//!
//! where wheel `w` is at `x_w = x_0 + v t - d_w` (`d_w` behind the front
//! axle) on the lane `c_w`, reads the deck at its centre,
//! `r_w = Σ_j Y_j(c_w) sin(k_j x_w) Φ_j` (eq. 8 of the seed), with the
//! total rate `r_w' = Σ_j Y_j(c_w) (sin(k_j x_w) Φ_j' + v k_j cos(k_j x_w) Φ_j)`
//! (the convective `v ∂w/∂x` included, as VBI-2D's `B50_ContactForce.m`),
//! less the road under it, and spreads its force over its patch, `f_j`
//! (eq. 7 with the `ρ` it omits). Off the deck a wheel runs on a rigid
//! road. The vehicle (`crates/vehicle`) is measured from its static
//! equilibrium, positive down; the bridge starts at rest. For the paper's
//! spring and mass, `F = M g + k (z − W)`, this is eqs. (7)-(8) exactly.
//!
//! Where each part lives, in the order data flows: the vehicle,
//! [`vehicle`]; the bridge as the wheels see it, [`deck`]; the equations,
//! [`system`]; the quasi-static crossing, [`statics`]; the step, its
//! stability, cost and refinement, [`plan`]; integrating span by span with
//! contact switches as restarts, [`drive`] and [`contact`]; sampling the
//! steps, [`sampler`], into peaks, [`peaks`], and time histories,
//! [`record`]; one crossing set up, [`crossing`]; the error estimate and
//! its scales, [`estimate`]; the run and its refinement, [`run`].

pub mod contact;
pub mod crossing;
pub mod deck;
mod drive;
pub mod estimate;
pub mod exponential;
pub mod interface;
mod peaks;
pub mod plan;
mod record;
pub mod run;
mod sampler;
pub mod select;
pub mod setup;
pub mod statics;
pub mod system;
pub mod truncation;
pub mod vehicle;

pub use crossing::{Crossing, Layout, NEGLIGIBLE_STATIC, PassPeaks};
pub use deck::Deck;
pub use drive::{CrossingEnd, CrossingObserver, MAX_SWITCHES, integrate_crossing};
pub use peaks::{Maxima, Maximum};
pub use record::{PointValues, Thinning, VehicleRecorder, VehicleSample, WheelSample};
pub use run::{CrossingRun, Discretisation};
pub use system::{MAX_VEHICLE_DOFS, MultiAxleSystem, Segment, Span, WheelCoupling};
pub use vehicle::CrossingVehicle;

/// A wheel's side, for reports.
pub fn side_name(side: road::Side) -> &'static str {
    match side {
        road::Side::Left => "left",
        road::Side::Right => "right",
        road::Side::Mean => "centre",
    }
}
