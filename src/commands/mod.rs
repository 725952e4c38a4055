//! One module per verb.

pub mod modes;
pub mod statics;
