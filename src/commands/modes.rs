//! `bridgedyn modes`: the natural frequencies of the plate (Table 2 of the
//! seed paper), from the roots of the Appendix's characteristic equations.

use crate::Error;
use crate::cli::ModesArgs;
use crate::config::{self, Scenario, display_number};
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
    /// `|λ - λ_ritz| / λ_ritz` (`--verify` only, and only where the
    /// discretisation resolves the mode).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ritz_relative_difference: Option<f64>,
    /// The discretisation's own relative uncertainty (`--verify` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ritz_uncertainty: Option<f64>,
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
            ritz_uncertainty: None,
        }
    }
}

#[derive(Serialize)]
struct ModesJson<'a> {
    modes: &'a [ModeRow],
}

/// Relative uncertainty of a Rayleigh-Ritz value above which the
/// discretisation is taken not to resolve the mode, and the mode is reported
/// as unverified rather than compared.
pub const RITZ_UNRESOLVED: f64 = 1e-6;

/// The modes of every harmonic of the scenario, sorted by frequency; with
/// `verify`, each compared with the Rayleigh-Ritz discretisation of the same
/// parity (see [`verify_harmonic`]).
pub fn compute(scenario: &Scenario, verify: bool) -> Result<Vec<ModeRow>, Error> {
    let count = scenario.solver.modes_per_harmonic as usize;
    let mut rows = Vec::new();
    for &m in &scenario.solver.harmonics {
        let exact = modes(&scenario.plate, m, count)?;
        let mut harmonic_rows: Vec<ModeRow> = exact.iter().map(ModeRow::new).collect();
        if verify {
            verify_harmonic(scenario, m, &mut harmonic_rows);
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

/// Fills the Ritz columns of one harmonic's rows. Modes are matched parity by
/// parity, in order, because nearly degenerate symmetric and antisymmetric
/// edge modes may swap places between the two methods. The discretisation is
/// solved at two degrees; their difference is its own uncertainty, and a mode
/// passes when the exact `λ` is within `max(1e-8, 4 × uncertainty)`. Where the
/// uncertainty exceeds [`RITZ_UNRESOLVED`] (or the discretisation fails) the
/// mode is left unverified.
pub fn verify_harmonic(scenario: &Scenario, m: u32, rows: &mut [ModeRow]) {
    let count = rows.len();
    let degree = ritz::default_degree(&scenario.plate, m, count);
    let finer = (degree + (degree / 4).max(16)).min(ritz::MAX_DEGREE);
    let coarser = if finer == degree {
        degree * 4 / 5
    } else {
        degree
    };
    for parity in [Parity::Symmetric, Parity::Antisymmetric] {
        let symmetric = parity == Parity::Symmetric;
        let wanted = rows.iter().filter(|r| r.symmetric == symmetric).count();
        if wanted == 0 {
            continue;
        }
        let spectra = (
            ritz::ritz_spectrum(&scenario.plate, m, parity, wanted, coarser),
            ritz::ritz_spectrum(&scenario.plate, m, parity, wanted, finer),
        );
        let (Ok(coarse), Ok(fine)) = spectra else {
            continue;
        };
        let same_parity = rows.iter_mut().filter(|r| r.symmetric == symmetric);
        for ((row, &c), &f) in same_parity.zip(&coarse).zip(&fine) {
            let uncertainty = (c - f).abs() / f;
            row.ritz_lambda = Some(f);
            row.ritz_uncertainty = Some(uncertainty);
            if uncertainty <= RITZ_UNRESOLVED {
                row.ritz_relative_difference = Some((row.lambda - f).abs() / f);
            }
        }
    }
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

/// The tolerance a mode's Ritz difference is held to.
fn verify_tolerance(row: &ModeRow) -> f64 {
    VERIFY_TOLERANCE.max(4.0 * row.ritz_uncertainty.unwrap_or(0.0))
}

fn check_verification(rows: &[ModeRow]) -> Result<(), Error> {
    let failed = rows.iter().find(|r| {
        r.ritz_relative_difference
            .is_some_and(|d| d.is_nan() || d > verify_tolerance(r))
    });
    match failed {
        Some(row) => Err(Error::VerificationFailed {
            m: row.m,
            n: row.n,
            worst: row.ritz_relative_difference.unwrap_or(f64::NAN),
            tolerance: verify_tolerance(row),
        }),
        None => Ok(()),
    }
}

/// Fixed decimals for ordinary magnitudes, exponent form otherwise, so that
/// columns stay readable for any unit system.
fn fixed_or_exponent(value: f64, decimals: usize) -> String {
    if value == 0.0 || (1e-3..1e7).contains(&value.abs()) {
        format!("{value:.decimals$}")
    } else {
        format!("{value:.decimals$e}")
    }
}

fn write_table(
    scenario: &Scenario,
    origin: &str,
    rows: &[ModeRow],
    out: &mut impl Write,
) -> std::io::Result<()> {
    let b = &scenario.plate;
    let title = scenario.title.as_deref().unwrap_or(origin);
    writeln!(out, "# {title}")?;
    writeln!(
        out,
        "# a = {}, b = {}, Dx = {}, Dy = {}, H = {}, D1 = {}, rho = {}",
        display_number(b.span()),
        display_number(b.width()),
        display_number(b.dx()),
        display_number(b.dy()),
        display_number(b.h()),
        display_number(b.d1()),
        display_number(b.rho())
    )?;
    let verify = rows
        .iter()
        .any(|r| r.ritz_uncertainty.is_some() || r.ritz_lambda.is_some());
    write!(
        out,
        "{:>4} {:>4}  {:<13} {:>12} {:>12} {:>15} {:>14} {:>14}",
        "m", "n", "symmetry", "alpha", "beta", "lambda", "omega [rad/s]", "frequency [Hz]"
    )?;
    if verify {
        write!(
            out,
            " {:>15} {:>10} {:>11}",
            "ritz lambda", "rel. diff", "ritz uncert."
        )?;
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
            "{:>4} {:>4}  {:<13} {:>12} {:>12} {:>15.8e} {:>14} {:>14}",
            r.m,
            r.n,
            symmetry,
            fixed_or_exponent(r.alpha, 6),
            fixed_or_exponent(r.beta, 6),
            r.lambda,
            fixed_or_exponent(r.omega, 6),
            fixed_or_exponent(r.frequency_hz, 4)
        )?;
        if verify {
            match (r.ritz_lambda, r.ritz_uncertainty) {
                (Some(l), Some(u)) => {
                    let d = r
                        .ritz_relative_difference
                        .map_or("unresolved".to_string(), |d| format!("{d:.1e}"));
                    write!(out, " {l:>15.8e} {d:>10} {u:>11.1e}")?;
                }
                _ => write!(out, " {:>15} {:>10} {:>11}", "-", "unresolved", "-")?,
            }
        }
        writeln!(out)?;
    }
    if verify {
        let compared: Vec<&ModeRow> = rows
            .iter()
            .filter(|r| r.ritz_relative_difference.is_some())
            .collect();
        let worst = compared
            .iter()
            .filter_map(|r| r.ritz_relative_difference)
            .fold(0.0_f64, f64::max);
        let failed = compared
            .iter()
            .filter(|r| {
                r.ritz_relative_difference
                    .is_some_and(|d| d.is_nan() || d > verify_tolerance(r))
            })
            .count();
        let unresolved = rows.len() - compared.len();
        let verdict = if failed == 0 { "agrees" } else { "DISAGREES" };
        writeln!(
            out,
            "# Rayleigh-Ritz check {verdict}: {} of {} modes compared, largest relative difference in lambda {worst:.1e} \
             (tolerance max({VERIFY_TOLERANCE:.0e}, 4 x Ritz uncertainty)); {failed} disagree",
            compared.len(),
            rows.len()
        )?;
        if unresolved > 0 {
            writeln!(
                out,
                "# {unresolved} modes not verified: the discretisation does not resolve them (uncertainty above {RITZ_UNRESOLVED:.0e})"
            )?;
        }
    }
    Ok(())
}
