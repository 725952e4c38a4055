//! Typed errors of the vehicle description.

/// Why a vehicle description cannot be assembled.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VehicleError {
    /// A value outside its valid range; `key` is the config key, such as
    /// `vehicle.axle.1.track`.
    #[error("{key} = {value}: {expected}")]
    OutOfRange {
        key: String,
        value: String,
        expected: String,
    },

    /// A vehicle without a body or without an axle.
    #[error("the vehicle needs at least one {what} (`[[vehicle.{what}]]`)")]
    Empty { what: &'static str },

    /// A body that no axle or hitch holds up, or a set of bodies free to move
    /// without straining a spring.
    #[error("the vehicle is a mechanism: {dof} strains no spring; {hint}")]
    Mechanism { dof: String, hint: &'static str },
}
