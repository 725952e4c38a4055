//! The JSON summary of a crossing's peaks: the fields scripts and CI gates
//! rely on.
//!
//! `{"interaction_force": {"max", "min", "x_at_max"}, "points": [{"y",
//! "afd_max", "afm_max", "x_at_afd_max", "x_at_afm_max"}], "contact_lost"}`,
//! where `x` is the load position / `a`, `y` is `y/b` and forces are `R/(Mg)`;
//! a few more fields say how the numbers were made.

use crate::crossing::{Crossing, RunResult};
use serde::{Deserialize, Serialize};

/// Peaks of the interaction force `R/(Mg)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ForceSummary {
    /// Largest `R/(Mg)`.
    pub max: f64,
    /// Smallest `R/(Mg)`.
    pub min: f64,
    /// Load position `x/a` of the largest.
    pub x_at_max: f64,
    /// Load position `x/a` of the smallest.
    pub x_at_min: f64,
}

/// Peaks of one midspan output point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointSummary {
    /// `y/b`.
    pub y: f64,
    /// Largest deflection amplification factor.
    pub afd_max: f64,
    /// Largest moment amplification factor.
    pub afm_max: f64,
    /// Load position `x/a` of `afd_max`.
    pub x_at_afd_max: f64,
    /// Load position `x/a` of `afm_max`.
    pub x_at_afm_max: f64,
    /// The static extreme `δ_D` that normalises AFD.
    pub static_delta_d: f64,
    /// The static extreme `δ_M` that normalises AFM.
    pub static_delta_m: f64,
}

/// The summary of one crossing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// `R/(Mg)` peaks.
    pub interaction_force: ForceSummary,
    /// Per output point.
    pub points: Vec<PointSummary>,
    /// Whether `R < 0` somewhere: the wheel would leave the deck, which the
    /// linear model ignores.
    pub contact_lost: bool,
    /// The first load position `x/a` with `R < 0`, if any.
    pub x_at_contact_lost: Option<f64>,
    /// `"plate"` or `"beam"`.
    pub model: String,
    /// Retained modes.
    pub modes: usize,
    /// Accepted integration steps.
    pub steps: usize,
}

impl Summary {
    /// The summary of `result`.
    pub fn new(crossing: &Crossing, result: &RunResult) -> Self {
        Self {
            interaction_force: ForceSummary {
                max: result.force_max.value,
                min: result.force_min.value,
                x_at_max: result.force_max.x,
                x_at_min: result.force_min.x,
            },
            points: result
                .points
                .iter()
                .zip(&crossing.statics)
                .map(|(p, s)| PointSummary {
                    y: p.y,
                    afd_max: p.afd.value,
                    afm_max: p.afm.value,
                    x_at_afd_max: p.afd.x,
                    x_at_afm_max: p.afm.x,
                    static_delta_d: s.deflection_extreme.value,
                    static_delta_m: s.moment_extreme.value,
                })
                .collect(),
            contact_lost: result.contact_lost_at.is_some(),
            x_at_contact_lost: result.contact_lost_at,
            model: crossing.model_name().into(),
            modes: crossing.basis.terms.len(),
            steps: result.steps,
        }
    }
}
