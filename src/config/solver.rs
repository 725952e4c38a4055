//! `[solver]`: the modes retained, the static series' tolerance, the
//! integrator and the largest error a run may report.

use super::{
    ConfigError, Contact, DEFAULT_MAX_ERROR, DEFAULT_SERIES_TOLERANCE, Integration, Integrator,
    MAX_HARMONIC, MAX_MODES_PER_HARMONIC, OneOrMany, RawSolver, SolverConfig, display_number,
    out_of_range,
};

/// The smallest `solver.max_error`: ten times the finest relative error an
/// estimate claims ([`crate::engine::estimate::RESOLUTION`]).
pub const SMALLEST_MAX_ERROR: f64 = 1e-5;

/// `[solver]`, every key range-checked.
pub(super) fn validate_solver(solver: RawSolver) -> Result<SolverConfig, ConfigError> {
    let modes_given = solver.m.is_some() || solver.n.is_some();
    let listed = match solver.m {
        None => vec![1],
        Some(OneOrMany::One(m)) => vec![m],
        Some(OneOrMany::Many(ms)) => ms,
    };
    if listed.is_empty() {
        return Err(out_of_range(
            "solver.m",
            "[]",
            "must list at least one harmonic",
        ));
    }
    let mut harmonics = Vec::with_capacity(listed.len());
    for &m in &listed {
        if !(1..=MAX_HARMONIC).contains(&m) {
            return Err(out_of_range(
                "solver.m",
                m,
                format!("each harmonic must be an integer from 1 to {MAX_HARMONIC}"),
            ));
        }
        harmonics.push(m as u32);
    }
    harmonics.sort_unstable();
    if let Some(pair) = harmonics.windows(2).find(|w| w[0] == w[1]) {
        return Err(out_of_range(
            "solver.m",
            pair[0],
            "lists this harmonic twice",
        ));
    }
    let n = solver.n.unwrap_or(5);
    if !(1..=MAX_MODES_PER_HARMONIC).contains(&n) {
        return Err(out_of_range(
            "solver.n",
            n,
            format!("must be an integer from 1 to {MAX_MODES_PER_HARMONIC}"),
        ));
    }
    let series_tolerance = solver.series_tolerance.unwrap_or(DEFAULT_SERIES_TOLERANCE);
    if !(series_tolerance > 0.0 && series_tolerance <= 1e-3) {
        return Err(out_of_range(
            "solver.series_tolerance",
            series_tolerance,
            "must be a number in (0, 1e-3]",
        ));
    }
    let integration = match (solver.step, solver.tolerance) {
        (Some(_), Some(_)) => {
            return Err(out_of_range(
                "solver.tolerance",
                "(set)",
                "give solver.step (the paper's fixed RKN4) or solver.tolerance (the adaptive pair), not both",
            ));
        }
        (_, Some(tolerance)) => {
            if !(tolerance.is_finite() && (1e-14..=1e-2).contains(&tolerance)) {
                return Err(out_of_range(
                    "solver.tolerance",
                    display_number(tolerance),
                    "must lie in [1e-14, 1e-2]",
                ));
            }
            Integration::Adaptive { tolerance }
        }
        (None, None) => Integration::Auto,
        (Some(step), None) => {
            if !(step.is_finite() && step > 0.0 && step <= 1.0) {
                return Err(out_of_range(
                    "solver.step",
                    display_number(step),
                    "must be a fraction of the shortest retained period in (0, 1]",
                ));
            }
            Integration::Fixed { step }
        }
    };
    let integrator = validate_integrator(solver.integrator.as_deref(), integration)?;
    let max_error = solver.max_error.unwrap_or(DEFAULT_MAX_ERROR);
    if !(max_error.is_finite() && (SMALLEST_MAX_ERROR..=1.0).contains(&max_error)) {
        return Err(out_of_range(
            "solver.max_error",
            display_number(max_error),
            "must be a relative error in [1e-5, 1] (an estimate claims nothing below 1e-6 of \
             its scale)",
        ));
    }
    let contact = match solver.contact.as_deref() {
        None | Some("linear") => Contact::Linear,
        Some("unilateral") => Contact::Unilateral,
        Some(other) => {
            return Err(out_of_range(
                "solver.contact",
                format!("{other:?}"),
                "must be \"linear\" (the contact force may go negative, the default) or \
                 \"unilateral\" (a wheel leaves the deck at zero force and lands again)",
            ));
        }
    };
    Ok(SolverConfig {
        contact,
        harmonics,
        modes_per_harmonic: n as u32,
        modes_given,
        series_tolerance,
        integration,
        integrator,
        max_error,
    })
}

/// `solver.integrator`, against `step` and `tolerance`: without it a
/// tolerance selects the adaptive pair, a step RKN4, and neither the
/// exponential scheme.
fn validate_integrator(
    given: Option<&str>,
    integration: Integration,
) -> Result<Integrator, ConfigError> {
    let integrator = match given {
        None => {
            return Ok(match integration {
                Integration::Adaptive { .. } => Integrator::Adaptive,
                Integration::Fixed { .. } => Integrator::Rkn4,
                // The exponential step is opt-in until it is the faster
                // default (issue 24 stays open on it).
                Integration::Auto => Integrator::Rkn4,
            });
        }
        Some("exponential") => Integrator::Exponential,
        Some("rkn4") => Integrator::Rkn4,
        Some("adaptive") => Integrator::Adaptive,
        Some(other) => {
            return Err(out_of_range(
                "solver.integrator",
                format!("{other:?}"),
                "must be \"exponential\" (exact modes and vehicle, steps set by the vehicle and the road), \"rkn4\" (fixed steps bound by the \
                 highest mode, the default) or \"adaptive\" (the RKN6(4) pair under solver.tolerance)",
            ));
        }
    };
    match (integrator, integration) {
        (Integrator::Adaptive, Integration::Adaptive { .. })
        | (
            Integrator::Exponential | Integrator::Rkn4,
            Integration::Auto | Integration::Fixed { .. },
        ) => Ok(integrator),
        (Integrator::Adaptive, _) => Err(out_of_range(
            "solver.integrator",
            "\"adaptive\"",
            "needs solver.tolerance (e.g. --set solver.tolerance=1e-8), and no solver.step",
        )),
        (_, _) => Err(out_of_range(
            "solver.integrator",
            format!("{:?}", integrator.key()),
            "takes solver.step, not solver.tolerance (the tolerance is the adaptive pair's: \
             --set solver.integrator=\"adaptive\")",
        )),
    }
}
