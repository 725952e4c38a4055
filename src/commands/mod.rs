//! One module per verb.

pub mod allowances;
pub mod check;
pub mod merge;
pub mod modes;
pub mod plot;
pub mod road;
pub mod run;
pub mod statics;
pub mod stats;
pub mod sweep;
pub mod vehicle;
