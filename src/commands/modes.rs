//! `bridgedyn modes`: the natural frequencies of the plate (Table 2 of the
//! seed paper), from the roots of the Appendix's characteristic equations.

use crate::Error;
use crate::cli::ModesArgs;
use crate::config::{self, Scenario};
use plate_modes::{Mode, Parity, modes, ritz};
use serde::Serialize;
use std::io::Write;

/// Largest relative difference of `λ` that `--verify` accepts.
pub const VERIFY_TOLERANCE: f64 = 1e-8;

/// One row of the output.
#[derive(Debug, Clone, Serialize)]
pub struct ModeRow {
    /// Harmonic along the span.
    pub m: u32,
    /// Rank within the harmonic, by frequency.
    pub n: u32,
    /// Symmetric about the centre line.
    pub symmetric: bool,
    /// `α_mn`.
    pub alpha: f64,
    /// `β_mn`, signed: `-|β|` when `β² < 0`.
    pub beta: f64,
    /// `β_mn²`, signed.
    pub beta_squared: f64,
    /// `λ_mn = ρ p² a⁴ / D_x`.
    pub lambda: f64,
    /// `p_mn`, rad per unit of time.
    pub omega: f64,
    /// `p_mn / 2π`.
    pub frequency_hz: f64,
    /// `λ` from the Rayleigh-Ritz check (`--verify` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ritz_lambda: Option<f64>,
    /// `|λ - λ_ritz| / λ_ritz` (`--verify` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ritz_relative_difference: Option<f64>,
}

impl ModeRow {
    fn new(mode: &Mode) -> Self {
        Self {
            m: mode.m,
            n: mode.n,
            symmetric: mode.parity == Parity::Symmetric,
            alpha: mode.alpha,
            beta: mode.beta(),
            beta_squared: mode.beta_squared,
            lambda: mode.lambda,
            omega: mode.omega,
            frequency_hz: mode.frequency_hz(),
            ritz_lambda: None,
            ritz_relative_difference: None,
        }
    }
}

#[derive(Serialize)]
struct ModesJson<'a> {
    modes: &'a [ModeRow],
}

/// The modes of every harmonic of the scenario, sorted by frequency; with
/// `verify`, each compared with the Rayleigh-Ritz discretisation.
pub fn compute(scenario: &Scenario, verify: bool) -> Result<Vec<ModeRow>, Error> {
    let count = scenario.solver.modes_per_harmonic as usize;
    let mut rows = Vec::new();
    for &m in &scenario.solver.harmonics {
        let exact = modes(&scenario.plate, m, count)?;
        let mut harmonic_rows: Vec<ModeRow> = exact.iter().map(ModeRow::new).collect();
        if verify {
            let degree = ritz::default_degree(&scenario.plate, m, count);
            let approx = ritz::ritz_modes(&scenario.plate, m, count, degree)?;
            for (row, ritz_mode) in harmonic_rows.iter_mut().zip(&approx) {
                let parity_matches = row.symmetric == (ritz_mode.parity == Parity::Symmetric);
                let difference = if parity_matches {
                    (row.lambda - ritz_mode.lambda).abs() / ritz_mode.lambda
                } else {
                    f64::INFINITY
                };
                row.ritz_lambda = Some(ritz_mode.lambda);
                row.ritz_relative_difference = Some(difference);
            }
        }
        rows.extend(harmonic_rows);
    }
    rows.sort_by(|a, b| {
        a.frequency_hz
            .total_cmp(&b.frequency_hz)
            .then(a.m.cmp(&b.m))
            .then(a.n.cmp(&b.n))
    });
    Ok(rows)
}

/// Runs `bridgedyn modes`.
pub fn run(args: &ModesArgs, out: &mut impl Write) -> Result<(), Error> {
    let scenario = config::load(&args.config.config, &args.config.overrides)?;
    let rows = compute(&scenario, args.verify)?;
    let write_error = |source| Error::Output {
        what: "standard output".into(),
        source,
    };
    if args.json {
        let text =
            serde_json::to_string_pretty(&ModesJson { modes: &rows }).expect("mode rows serialise");
        writeln!(out, "{text}").map_err(write_error)?;
    } else {
        write_table(
            &scenario,
            &args.config.config.display().to_string(),
            &rows,
            out,
        )
        .map_err(write_error)?;
    }
    if args.verify {
        check_verification(&rows)?;
    }
    Ok(())
}

fn check_verification(rows: &[ModeRow]) -> Result<(), Error> {
    let worst = rows
        .iter()
        .filter_map(|r| r.ritz_relative_difference.map(|d| (d, r)))
        .max_by(|a, b| a.0.total_cmp(&b.0));
    match worst {
        Some((difference, row)) if difference.is_nan() || difference > VERIFY_TOLERANCE => {
            Err(Error::VerificationFailed {
                m: row.m,
                n: row.n,
                worst: difference,
                tolerance: VERIFY_TOLERANCE,
            })
        }
        _ => Ok(()),
    }
}

fn write_table(
    scenario: &Scenario,
    origin: &str,
    rows: &[ModeRow],
    out: &mut impl Write,
) -> std::io::Result<()> {
    let b = &scenario.bridge;
    let title = scenario.title.as_deref().unwrap_or(origin);
    writeln!(out, "# {title}")?;
    writeln!(
        out,
        "# a = {}, b = {}, Dx = {}, Dy = {}, H = {}, D1 = {}, rho = {}",
        b.span, b.width, b.dx, b.dy, b.h, b.d1, b.rho
    )?;
    let verify = rows.iter().any(|r| r.ritz_lambda.is_some());
    write!(
        out,
        "{:>4} {:>4}  {:<13} {:>12} {:>12} {:>15} {:>14} {:>14}",
        "m", "n", "symmetry", "alpha", "beta", "lambda", "omega [rad/s]", "frequency [Hz]"
    )?;
    if verify {
        write!(out, " {:>15} {:>10}", "ritz lambda", "rel. diff")?;
    }
    writeln!(out)?;
    for r in rows {
        let symmetry = if r.symmetric {
            "symmetric"
        } else {
            "antisymmetric"
        };
        write!(
            out,
            "{:>4} {:>4}  {:<13} {:>12.6} {:>12.6} {:>15.8e} {:>14.6} {:>14.4}",
            r.m, r.n, symmetry, r.alpha, r.beta, r.lambda, r.omega, r.frequency_hz
        )?;
        if let (Some(l), Some(d)) = (r.ritz_lambda, r.ritz_relative_difference) {
            write!(out, " {l:>15.8e} {d:>10.1e}")?;
        }
        writeln!(out)?;
    }
    if verify {
        let worst = rows
            .iter()
            .filter_map(|r| r.ritz_relative_difference)
            .fold(0.0_f64, f64::max);
        let verdict = if worst <= VERIFY_TOLERANCE {
            "agrees"
        } else {
            "DISAGREES"
        };
        writeln!(
            out,
            "# Rayleigh-Ritz check {verdict}: largest relative difference in lambda {worst:.1e} (tolerance {VERIFY_TOLERANCE:.0e})"
        )?;
    }
    Ok(())
}
