//! One module per verb.

pub mod modes;
pub mod run;
pub mod statics;
