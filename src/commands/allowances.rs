//! `bridgedyn allowances`: the bridge's span and first flexural frequency,
//! and each confirmed design code's allowance `1 + IM` for them
//! ([`crate::allowances`]).

use crate::Error;
use crate::allowances::{Allowance, LEFT_OUT, allowances};
use crate::cli::AllowancesArgs;
use crate::config;
use serde::Serialize;
use std::io::Write;

/// What `--json` prints.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// The span, in the config's length unit (m for the SI configs).
    pub span: f64,
    /// `p_11 / 2π`, Hz.
    pub first_flexural_frequency_hz: f64,
    /// Each confirmed allowance.
    pub allowances: Vec<Allowance>,
    /// The codes left out, and why.
    pub left_out: Vec<&'static str>,
    /// The caveat.
    pub note: &'static str,
}

const NOTE: &str = "each allowance belongs to its code's own static load model (its design \
                    truck, tandem or lane load); set beside a crossing's amplification factor it is \
                    indicative, not a design check";

/// Runs `bridgedyn allowances`.
pub fn run(args: &AllowancesArgs, out: &mut impl Write) -> Result<(), Error> {
    let scenario = config::load(&args.config.config, &args.config.overrides)?;
    let span = scenario.plate.span();
    let frequency = crate::bridge::fundamental(&scenario)? / (2.0 * std::f64::consts::PI);
    let report = Report {
        span,
        first_flexural_frequency_hz: frequency,
        allowances: allowances(span, frequency),
        left_out: LEFT_OUT.to_vec(),
        note: NOTE,
    };
    let write_error = |source| Error::Output {
        what: "standard output".into(),
        source,
    };
    if args.json {
        let text = serde_json::to_string_pretty(&report).expect("the report serialises");
        return writeln!(out, "{text}").map_err(write_error);
    }
    write_table(&report, out).map_err(write_error)
}

fn write_table(r: &Report, out: &mut impl Write) -> std::io::Result<()> {
    writeln!(
        out,
        "span {} m, first flexural frequency {:.4} Hz",
        r.span, r.first_flexural_frequency_hz
    )?;
    writeln!(out, "{:>7}  {:<45} applies to", "1 + IM", "code")?;
    for a in &r.allowances {
        writeln!(out, "{:>7.4}  {:<45} {}", a.factor, a.code, a.applies_to)?;
    }
    writeln!(out, "# {}", r.note)?;
    for left in &r.left_out {
        writeln!(out, "# left out: {left}")?;
    }
    Ok(())
}
