//! `[bridge]`: the orthotropic plate (`span`, `width`, `dx`, `dy`, `h`, `d1`,
//! `rho`) and `model`, the theory applied to it.

use super::{
    BridgeDamping, BridgeModel, ConfigError, DampingModel, RawBridge, display_number, out_of_range,
    positive,
};
use plate_modes::{ModeError, Plate};

/// `bridge.damping` (a ratio of critical in `[0, 1)`, default 0) and
/// `bridge.damping_model` (`"modal"`, default, or `"rayleigh"`).
pub(super) fn validate_damping(bridge: &RawBridge) -> Result<BridgeDamping, ConfigError> {
    let ratio = bridge.damping.unwrap_or(0.0);
    if !(0.0..1.0).contains(&ratio) {
        return Err(out_of_range(
            "bridge.damping",
            display_number(ratio),
            "must be a damping ratio in [0, 1) (e.g. 0.02 for 2% of critical)",
        ));
    }
    let model = match bridge.damping_model.as_deref() {
        None | Some("modal") => DampingModel::Modal,
        Some("rayleigh") => DampingModel::Rayleigh,
        Some(other) => {
            return Err(out_of_range(
                "bridge.damping_model",
                format!("{other:?}"),
                "must be \"modal\" (the same ratio for every mode) or \"rayleigh\" (C = αM + βK \
                 matched at the two lowest frequencies)",
            ));
        }
    };
    Ok(BridgeDamping { ratio, model })
}

/// `[bridge]`: the plate and the theory applied to it.
pub(super) fn validate_bridge(bridge: RawBridge) -> Result<(Plate, BridgeModel), ConfigError> {
    let span = positive(
        "bridge.span",
        "the span a between the supports",
        bridge.span,
    )?;
    let width = positive(
        "bridge.width",
        "the width b between the free edges",
        bridge.width,
    )?;
    let dx = positive(
        "bridge.dx",
        "the longitudinal flexural rigidity Dx",
        bridge.dx,
    )?;
    let dy = positive(
        "bridge.dy",
        "the transverse flexural rigidity Dy",
        bridge.dy,
    )?;
    let h = positive(
        "bridge.h",
        "the torsional rigidity H = D1 + 2 Dxy",
        bridge.h,
    )?;
    let rho = positive("bridge.rho", "the mass per unit area rho", bridge.rho)?;
    let d1 = bridge.d1.unwrap_or(0.0);
    let plate =
        Plate::new(span, width, dx, dy, h, d1, rho).map_err(|e| plate_error(e, span, width))?;

    let model = match bridge.model.as_deref() {
        None | Some("plate") => BridgeModel::Plate,
        Some("beam") => BridgeModel::Beam,
        Some(other) => {
            return Err(out_of_range(
                "bridge.model",
                format!("{other:?}"),
                "must be \"plate\" or \"beam\"",
            ));
        }
    };
    Ok((plate, model))
}

/// The plate's own checks, named by their config keys.
fn plate_error(error: ModeError, span: f64, width: f64) -> ConfigError {
    let key = |name: &str| {
        if name == "h / sqrt(dx*dy)" {
            return "bridge.h / sqrt(bridge.dx * bridge.dy)".to_string();
        }
        name.split(" / ")
            .map(|part| format!("bridge.{part}"))
            .collect::<Vec<_>>()
            .join(" / ")
    };
    match error {
        ModeError::NotPositive { name, value } => out_of_range(
            &key(name),
            display_number(value),
            "must be a positive finite number",
        ),
        ModeError::OutOfScale {
            name,
            value,
            min,
            max,
        } => out_of_range(
            &key(name),
            display_number(value),
            if min == 0.0 {
                format!("must not exceed {}", display_number(max))
            } else {
                format!("must lie between {min:e} and {max:e}")
            },
        ),
        ModeError::NegativeD1 { value } => out_of_range(
            "bridge.d1",
            display_number(value),
            "must be a finite number >= 0",
        ),
        ModeError::NoTorsionalRigidity { d1, h } => out_of_range(
            "bridge.d1",
            display_number(d1),
            format!(
                "must be below bridge.h = {}, so that the torsional rigidity Dxy = (h - d1)/2 is positive",
                display_number(h)
            ),
        ),
        ModeError::IndefiniteEnergy { d1, limit, .. } => out_of_range(
            "bridge.d1",
            display_number(d1),
            format!(
                "must be below sqrt(dx*dy) = {}, for a positive definite strain energy",
                display_number(limit)
            ),
        ),
        other => out_of_range(
            "bridge",
            format!(
                "(span {}, width {})",
                display_number(span),
                display_number(width)
            ),
            other.to_string(),
        ),
    }
}
