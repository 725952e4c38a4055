//! Design codes' dynamic allowances, `1 + IM`, beside which a computed
//! amplification factor can be set. Each belongs to its code's own static
//! load model, so a comparison with a crossing's AF is indicative only.
//! Only the formulas confirmed from a source are here:
//!
//! - **AASHTO LRFD Bridge Design Specifications, art. 3.6.2.1 (Table
//!   3.6.2.1-1):** `IM = 0.33` for the design truck or tandem (not the lane
//!   load), `0.15` at the fatigue and fracture limit state, `0.75` for deck
//!   joints. Confirmed in AASHTO's text quoted by public design tools
//!   (e.g. "Table 3.6.2.1-1: IM = 33% for all limit states", fatigue 15%)
//!   and in FHWA/NCHRP material.
//! - **AASHTO Standard Specifications for Highway Bridges, art. 3.8.2.1:**
//!   `I = 50/(L + 125) <= 0.30` with `L` the loaded length in feet, i.e.
//!   `15.24/(L + 38.1)` with `L` in metres; for the truck loading. Confirmed
//!   in public implementations citing "SSHB 3.8.2.1".
//! - **China JTG D60-2004 (and -2015), §4.3.2:** `μ = 0.05` for
//!   `f < 1.5 Hz`, `0.1767 ln f − 0.0157` for `1.5 <= f <= 14 Hz`, `0.45`
//!   above, with `f` the first natural (vertical bending) frequency; for
//!   vehicle load effects. Confirmed in several worked examples quoting the
//!   clause (`f = 4.5 Hz` gives 0.250, `f = 5.48 Hz` gives 0.285).
//!
//! Left out, because their formulas could not be confirmed here: the
//! Ontario OHBDC (1983) frequency curve, CSA S6 / OHBDC 1991's per-axle
//! allowances, and EN 1991-2 (whose dynamic factors are built into its load
//! models LM1 and LM2).

use serde::Serialize;

/// One code's allowance.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Allowance {
    /// The code and clause.
    pub code: &'static str,
    /// What it applies to.
    pub applies_to: &'static str,
    /// `1 + IM`.
    pub factor: f64,
}

/// The allowances for a simply supported span of `span` metres whose first
/// flexural frequency is `frequency_hz`.
pub fn allowances(span: f64, frequency_hz: f64) -> Vec<Allowance> {
    vec![
        Allowance {
            code: "AASHTO LRFD art. 3.6.2.1",
            applies_to: "the design truck or tandem (not the lane load), all limit states but \
                         fatigue",
            factor: 1.33,
        },
        Allowance {
            code: "AASHTO LRFD art. 3.6.2.1",
            applies_to: "the fatigue and fracture limit state",
            factor: 1.15,
        },
        Allowance {
            code: "AASHTO LRFD art. 3.6.2.1",
            applies_to: "deck joints, all limit states",
            factor: 1.75,
        },
        Allowance {
            code: "AASHTO Standard Specifications art. 3.8.2.1",
            applies_to: "the truck loading, L = the span",
            factor: 1.0 + aashto_standard(span),
        },
        Allowance {
            code: "JTG D60-2004 §4.3.2",
            applies_to: "vehicle load effects, f = the first flexural frequency",
            factor: 1.0 + jtg_d60(frequency_hz),
        },
    ]
}

/// `I = 15.24/(L + 38.1) <= 0.30`, `L` in metres (`50/(L + 125)` in feet).
pub fn aashto_standard(span: f64) -> f64 {
    (15.24 / (span + 38.1)).min(0.30)
}

/// `μ(f)` of JTG D60 §4.3.2.
pub fn jtg_d60(frequency_hz: f64) -> f64 {
    if frequency_hz < 1.5 {
        0.05
    } else if frequency_hz <= 14.0 {
        0.1767 * frequency_hz.ln() - 0.0157
    } else {
        0.45
    }
}

/// The codes left out, and why.
pub const LEFT_OUT: [&str; 3] = [
    "Ontario OHBDC (1983): its frequency curve could not be confirmed from a source",
    "CSA S6 / OHBDC (1991): its per-axle allowances could not be confirmed from a source",
    "EN 1991-2: dynamic amplification is built into the load models LM1 and LM2",
];
