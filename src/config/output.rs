//! `[output]`: the midspan points and the MCAP's sample budget.

use super::{
    ConfigError, DEFAULT_MAX_SAMPLES, DEFAULT_POINTS, MAX_OUTPUT_POINTS, MAX_SAMPLES, OutputConfig,
    RawOutput, out_of_range,
};

/// `[output]`, every key range-checked.
pub(super) fn validate_output(raw: RawOutput) -> Result<OutputConfig, ConfigError> {
    let points = raw.points.unwrap_or_else(|| DEFAULT_POINTS.to_vec());
    if points.is_empty() {
        return Err(out_of_range(
            "output.points",
            "[]",
            "must list at least one y/b",
        ));
    }
    if points.len() > MAX_OUTPUT_POINTS {
        return Err(out_of_range(
            "output.points",
            format!("({} values)", points.len()),
            format!("may list at most {MAX_OUTPUT_POINTS} points"),
        ));
    }
    for &y in &points {
        if !(y.is_finite() && y.abs() <= 0.5) {
            return Err(out_of_range(
                "output.points",
                y,
                "each y/b must lie in [-0.5, 0.5]",
            ));
        }
    }
    let max_samples = raw.max_samples.unwrap_or(DEFAULT_MAX_SAMPLES as i64);
    if !(1..=MAX_SAMPLES).contains(&max_samples) {
        return Err(out_of_range(
            "output.max_samples",
            max_samples,
            format!("must be an integer from 1 to {MAX_SAMPLES}"),
        ));
    }
    Ok(OutputConfig {
        points,
        max_samples: max_samples as usize,
    })
}
