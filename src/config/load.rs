//! `[load]`: the paper's moving sprung mass, by its nondimensional
//! parameters (eqs. 7-8 of the seed) or physically, on a lane with a
//! square contact patch.

use super::BridgeModel;
use super::{
    ConfigError, DEFAULT_PATCH, EDGE_ROUNDING, LoadConfig, MAX_SPEED_PARAMETER, RawLoad,
    SMALLEST_PATCH, Vehicle, display_number, out_of_range,
};
use plate_modes::Plate;

/// `[load]`, every key range-checked against the plate (a beam has no
/// width, so on a beam the patch is not checked across it).
pub(super) fn validate_load(
    raw: RawLoad,
    plate: &Plate,
    model: BridgeModel,
) -> Result<LoadConfig, ConfigError> {
    let lane = raw.lane.unwrap_or(0.0);
    if !(lane.is_finite() && lane.abs() <= 0.5) {
        return Err(out_of_range(
            "load.lane",
            lane,
            "must be c/b with |c/b| <= 0.5",
        ));
    }
    let patch = raw.patch.unwrap_or(DEFAULT_PATCH);
    if !(patch.is_finite() && (SMALLEST_PATCH..0.5).contains(&patch)) {
        return Err(out_of_range(
            "load.patch",
            display_number(patch),
            "must be e/a with 1e-100 <= e/a < 0.5 (a square patch of side 2e shorter than \
             the span, and large enough to be resolved in floating point)",
        ));
    }
    let half_width = patch * plate.span() / plate.width();
    let reach = lane.abs() + half_width;
    if model == BridgeModel::Plate && reach > 0.5 * (1.0 + EDGE_ROUNDING) {
        return Err(out_of_range(
            "load.lane",
            lane,
            format!(
                "with load.patch = {patch} the patch reaches {reach} b from the centre line; \
                 |lane| + patch * span / width must not exceed 0.5"
            ),
        ));
    }
    let g = raw.g.unwrap_or(9.81);
    if !(g.is_finite() && g > 0.0) {
        return Err(out_of_range(
            "load.g",
            display_number(g),
            "must be a positive finite number",
        ));
    }
    let vehicle = validate_vehicle(&raw)?;
    Ok(LoadConfig {
        lane,
        patch,
        vehicle,
        g,
    })
}

/// The vehicle in exactly one of its two forms.
fn validate_vehicle(raw: &RawLoad) -> Result<Option<Vehicle>, ConfigError> {
    let nondimensional = [
        ("load.speed_parameter", raw.speed_parameter),
        ("load.frequency_ratio", raw.frequency_ratio),
        ("load.mass_ratio", raw.mass_ratio),
        ("load.initial_oscillation", raw.initial_oscillation),
    ];
    let physical = [
        ("load.mass", raw.mass),
        ("load.stiffness", raw.stiffness),
        ("load.speed", raw.speed),
        ("load.initial_displacement", raw.initial_displacement),
    ];
    let first = |keys: &[(&'static str, Option<f64>)]| {
        keys.iter().find(|(_, v)| v.is_some()).map(|(k, _)| *k)
    };
    let finite = |key: &str, value: f64| {
        if value.is_finite() {
            Ok(value)
        } else {
            Err(out_of_range(
                key,
                display_number(value),
                "must be a finite number",
            ))
        }
    };
    let required = |key: &'static str, value: Option<f64>, meaning: &'static str| {
        value.ok_or(ConfigError::Missing { key, meaning })
    };
    match (first(&nondimensional), first(&physical)) {
        (None, None) => Ok(None),
        (Some(a), Some(b)) => Err(ConfigError::OutOfRange {
            key: b.to_string(),
            value: "(set)".into(),
            expected: format!(
                "give the vehicle either by the paper's parameters (speed_parameter, frequency_ratio, \
                 mass_ratio, initial_oscillation) or physically (mass, stiffness, speed, \
                 initial_displacement), not both: {a} is set too"
            ),
        }),
        (Some(_), None) => {
            let alpha = required(
                "load.speed_parameter",
                raw.speed_parameter,
                "the speed parameter alpha = vT/2a",
            )?;
            let delta1 = required(
                "load.frequency_ratio",
                raw.frequency_ratio,
                "the frequency ratio delta1 = omega/p11 (0 for a constant force)",
            )?;
            let delta2 = required(
                "load.mass_ratio",
                raw.mass_ratio,
                "the mass ratio delta2 = M/(rho a b)",
            )?;
            let delta3 = finite(
                "load.initial_oscillation",
                raw.initial_oscillation.unwrap_or(0.0),
            )?;
            if !(alpha.is_finite() && alpha > 0.0 && alpha <= MAX_SPEED_PARAMETER) {
                return Err(out_of_range(
                    "load.speed_parameter",
                    display_number(alpha),
                    format!("must lie in (0, {MAX_SPEED_PARAMETER}]"),
                ));
            }
            if !(delta1 == 0.0 || (1e-6..=1e3).contains(&delta1)) {
                return Err(out_of_range(
                    "load.frequency_ratio",
                    display_number(delta1),
                    "must be 0 (a constant force) or from 1e-6 to 1000 (times the bridge's \
                     fundamental frequency)",
                ));
            }
            if !(delta2 > 0.0 && delta2 <= 1e6) {
                return Err(out_of_range(
                    "load.mass_ratio",
                    display_number(delta2),
                    "must lie in (0, 1e6] (times the bridge's mass)",
                ));
            }
            if delta3.abs() > 1e3 {
                return Err(out_of_range(
                    "load.initial_oscillation",
                    display_number(delta3),
                    "must lie in [-1000, 1000] (times the static spring compression)",
                ));
            }
            if delta1 == 0.0 && delta3 != 0.0 {
                return Err(out_of_range(
                    "load.initial_oscillation",
                    display_number(delta3),
                    "must be 0 when load.frequency_ratio = 0 (a moving constant force has no spring)",
                ));
            }
            Ok(Some(Vehicle::Nondimensional {
                speed_parameter: alpha,
                frequency_ratio: delta1,
                mass_ratio: delta2,
                initial_oscillation: delta3,
            }))
        }
        (None, Some(_)) => {
            let mass = required("load.mass", raw.mass, "the sprung mass M")?;
            let stiffness = required(
                "load.stiffness",
                raw.stiffness,
                "the spring constant k (0 for a constant force)",
            )?;
            let speed = required("load.speed", raw.speed, "the speed v")?;
            let z0 = finite(
                "load.initial_displacement",
                raw.initial_displacement.unwrap_or(0.0),
            )?;
            for (key, value) in [("load.mass", mass), ("load.speed", speed)] {
                if !(value.is_finite() && value > 0.0) {
                    return Err(out_of_range(
                        key,
                        display_number(value),
                        "must be a positive finite number",
                    ));
                }
            }
            if !(stiffness.is_finite() && stiffness >= 0.0) {
                return Err(out_of_range(
                    "load.stiffness",
                    display_number(stiffness),
                    "must be a finite number >= 0",
                ));
            }
            let omega2 = stiffness / mass;
            if stiffness > 0.0 && !(1e-200..=1e200).contains(&omega2) {
                return Err(out_of_range(
                    "load.stiffness",
                    display_number(stiffness),
                    format!(
                        "with load.mass = {} gives k/M = {}: it must lie in [1e-200, 1e200]",
                        display_number(mass),
                        display_number(omega2)
                    ),
                ));
            }
            if z0.abs() > 1e100 {
                return Err(out_of_range(
                    "load.initial_displacement",
                    display_number(z0),
                    "must lie in [-1e100, 1e100]",
                ));
            }
            if stiffness == 0.0 && z0 != 0.0 {
                return Err(out_of_range(
                    "load.initial_displacement",
                    display_number(z0),
                    "must be 0 when load.stiffness = 0 (a moving constant force has no spring)",
                ));
            }
            Ok(Some(Vehicle::Physical {
                mass,
                stiffness,
                speed,
                initial_displacement: z0,
            }))
        }
    }
}
