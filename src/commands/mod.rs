//! One module per verb.

pub mod modes;
