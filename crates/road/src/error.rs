//! Errors of road construction.

/// Why a road cannot be built; each names what to change.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RoadError {
    /// A profile's samples are unusable.
    #[error("{0}")]
    Profile(String),
    /// A parameter is out of its range.
    #[error("{key} = {value}: {reason}")]
    Parameter {
        /// The parameter's name.
        key: &'static str,
        /// Its value.
        value: String,
        /// What is allowed.
        reason: String,
    },
}
