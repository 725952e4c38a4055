//! Road surfaces under a vehicle's wheels: what each wheel track's
//! elevation is along the path, after the tyre's envelopment. It knows
//! nothing of bridges or vehicles.
//!
//! A surface is the sum of
//! - a random profile after ISO 8608 ([`iso`]): the one-sided displacement
//!   PSD `G_d(n) = G_d(n₀) (n/n₀)^(−w)`, `n₀ = 0.1` cycles/m, generated
//!   as a harmonic superposition with seeded random phases ([`generate`]),
//!   with the second track coherent with the first after Löhe and Zehelein
//!   ([`coherence`]); or a measured profile read from samples ([`sampled`]);
//! - discrete features, ramps, steps, bumps and joints ([`feature`]);
//!
//! seen through a uniform moving average over the tyre's contact length
//! ([`envelope`]). Elevations are in metres, positive upward; `x` is in
//! metres along the path.

pub mod coherence;
pub mod envelope;
mod error;
pub mod feature;
pub mod fft;
pub mod generate;
pub mod iso;
pub mod random;
pub mod sampled;
pub mod spectrum;
mod surface;

pub use error::RoadError;
pub use feature::{Feature, FeatureKind};
pub use generate::{Harmonic, MAX_REACH, RandomRoad, Tracks};
pub use iso::{Class, Psd};
pub use sampled::SampledTrack;
pub use surface::{Side, Surface, Track};
