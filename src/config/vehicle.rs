//! `[vehicle]`: a multi-axle vehicle (`[[vehicle.body]]`, `[[vehicle.axle]]`,
//! or a built-in `preset` whose keys the file and `--set` override), its
//! speed, lane, start and contact patch. The model behind the keys is
//! `crates/vehicle` (`docs/model.md`, section "Vehicles").
//!
//! A preset is expanded on the TOML table before validation: its bodies and
//! axles become arrays of tables, and the user's entries, given as arrays
//! or by index (`--set vehicle.axle.1.track=1.8`), override them key by key.

use super::BridgeModel;
use super::{
    ConfigError, DEFAULT_PATCH, LoadConfig, MAX_SPEED_PARAMETER, display_number, out_of_range,
};
use plate_modes::Plate;
use serde::Deserialize;
use vehicle::{Axle, Body, Description, presets};

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawVehicle {
    preset: Option<String>,
    speed: Option<f64>,
    speed_parameter: Option<f64>,
    lane: Option<f64>,
    start: Option<f64>,
    patch: Option<f64>,
    g: Option<f64>,
    body: Option<Vec<RawBody>>,
    axle: Option<Vec<RawAxle>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBody {
    mass: Option<f64>,
    pitch_inertia: Option<f64>,
    roll_inertia: Option<f64>,
    centre: Option<f64>,
    hitch: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAxle {
    position: Option<f64>,
    body: Option<i64>,
    track: Option<f64>,
    unsprung_mass: Option<f64>,
    suspension_stiffness: Option<f64>,
    suspension_damping: Option<f64>,
    tyre_stiffness: Option<f64>,
    tyre_damping: Option<f64>,
    anti_roll_stiffness: Option<f64>,
}

/// How fast the vehicle crosses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum VehicleSpeed {
    /// `speed`, m/s (the config's length and time units).
    Physical(f64),
    /// `speed_parameter` α = vT/2a, with T the bridge's fundamental period.
    Parameter(f64),
}

/// The validated `[vehicle]`.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleConfig {
    /// `preset`, if one was named.
    pub preset: Option<String>,
    /// The bodies and axles, the preset's overridden by the user's keys.
    pub description: Description,
    /// `speed` or `speed_parameter`; absent for `bridgedyn vehicle`, which
    /// needs none.
    pub speed: Option<VehicleSpeed>,
    /// `lane`: `c/b` of the vehicle's centre line (default 0).
    pub lane: f64,
    /// `start`: `x` of the front axle at `t = 0`, m (default 0; negative is
    /// on the approach road).
    pub start: f64,
    /// `patch`: `e/a`, half the side of each wheel's square contact patch
    /// (default 0.025).
    pub patch: f64,
    /// `g`, m/s² (default 9.81).
    pub g: f64,
}

/// Expands `vehicle.preset` in place: the preset's bodies and axles as
/// arrays of tables, with the user's entries merged over them by index.
pub(super) fn expand_preset(table: &mut toml::Table) -> Result<(), ConfigError> {
    let Some(toml::Value::Table(section)) = table.get_mut("vehicle") else {
        return Ok(());
    };
    let preset = match section.get("preset") {
        None => None,
        Some(toml::Value::String(name)) => Some(preset_named(name)?),
        Some(other) => {
            return Err(out_of_range("vehicle.preset", other, preset_list()));
        }
    };
    for (name, entries) in [("body", "bodies"), ("axle", "axles")] {
        let base = preset.as_ref().map(|d| preset_entries(d, name));
        let merged = merge_entries(name, entries, base, section.remove(name))?;
        if let Some(merged) = merged {
            section.insert(name.to_string(), merged);
        }
    }
    Ok(())
}

fn preset_list() -> String {
    format!(
        "must be one of {}",
        presets::NAMES.map(|n| format!("\"{n}\"")).join(", ")
    )
}

fn preset_named(name: &str) -> Result<Description, ConfigError> {
    presets::by_name(name)
        .ok_or_else(|| out_of_range("vehicle.preset", format!("{name:?}"), preset_list()))
}

/// A preset's bodies or axles as an array of TOML tables.
fn preset_entries(description: &Description, name: &str) -> toml::Value {
    let float = |v: f64| toml::Value::Float(v);
    let tables: Vec<toml::Table> = if name == "body" {
        description
            .bodies
            .iter()
            .map(|b| body_table(b, float))
            .collect()
    } else {
        description
            .axles
            .iter()
            .map(|a| axle_table(a, float))
            .collect()
    };
    toml::Value::Array(tables.into_iter().map(toml::Value::Table).collect())
}

fn body_table(body: &Body, float: impl Fn(f64) -> toml::Value) -> toml::Table {
    let mut t = toml::Table::new();
    t.insert("mass".into(), float(body.mass));
    t.insert("pitch_inertia".into(), float(body.pitch_inertia));
    t.insert("roll_inertia".into(), float(body.roll_inertia));
    t.insert("centre".into(), float(body.centre));
    if let Some(h) = body.hitch {
        t.insert("hitch".into(), float(h));
    }
    t
}

fn axle_table(axle: &Axle, float: impl Fn(f64) -> toml::Value) -> toml::Table {
    let mut t = toml::Table::new();
    t.insert("position".into(), float(axle.position));
    t.insert("body".into(), toml::Value::Integer(axle.body as i64));
    for (key, value) in [
        ("track", axle.track),
        ("unsprung_mass", axle.unsprung_mass),
        ("suspension_stiffness", axle.suspension_stiffness),
        ("suspension_damping", axle.suspension_damping),
        ("tyre_stiffness", axle.tyre_stiffness),
        ("tyre_damping", axle.tyre_damping),
        ("anti_roll_stiffness", axle.anti_roll_stiffness),
    ] {
        t.insert(key.into(), float(value));
    }
    t
}

/// The user's entries (`given`: an array, or a table keyed by index from
/// `--set`) merged key by key over the preset's (`base`).
fn merge_entries(
    name: &str,
    entries: &str,
    base: Option<toml::Value>,
    given: Option<toml::Value>,
) -> Result<Option<toml::Value>, ConfigError> {
    let key = format!("vehicle.{name}");
    let mut merged = match base {
        Some(toml::Value::Array(items)) => items,
        _ => Vec::new(),
    };
    let overrides: Vec<(usize, toml::Value)> = match given {
        None => return Ok((!merged.is_empty()).then_some(toml::Value::Array(merged))),
        Some(toml::Value::Array(items)) => items.into_iter().enumerate().collect(),
        Some(toml::Value::Table(by_index)) => indexed(&key, entries, by_index, merged.len())?,
        Some(other) => {
            return Err(out_of_range(
                &key,
                other,
                format!("must be an array of tables, [[{key}]]"),
            ));
        }
    };
    for (index, entry) in overrides {
        if index >= merged.len() {
            merged.push(entry);
            continue;
        }
        match (&mut merged[index], entry) {
            (toml::Value::Table(old), toml::Value::Table(new)) => old.extend(new),
            (slot, entry) => *slot = entry,
        }
    }
    Ok(Some(toml::Value::Array(merged)))
}

/// `{"1" = {track = 1.8}}` from `--set vehicle.axle.1.track=1.8`.
fn indexed(
    key: &str,
    entries: &str,
    by_index: toml::Table,
    count: usize,
) -> Result<Vec<(usize, toml::Value)>, ConfigError> {
    by_index
        .into_iter()
        .map(|(index, entry)| match index.parse::<usize>() {
            Ok(i) if i < count => Ok((i, entry)),
            _ if count == 0 => Err(out_of_range(
                &format!("{key}.{index}"),
                "(set)",
                format!(
                    "there are no {entries} to override: give vehicle.preset or [[{key}]] entries"
                ),
            )),
            _ => Err(out_of_range(
                &format!("{key}.{index}"),
                "(set)",
                format!(
                    "the vehicle has {count} {entries}: an index from 0 to {}",
                    count - 1
                ),
            )),
        })
        .collect()
}

/// `[vehicle]`, every key range-checked; the lane against the bridge is
/// checked by the caller, which knows the width.
pub(super) fn validate_vehicle(raw: RawVehicle) -> Result<VehicleConfig, ConfigError> {
    let description = Description {
        bodies: raw
            .body
            .unwrap_or_default()
            .into_iter()
            .enumerate()
            .map(validate_body)
            .collect::<Result<_, _>>()?,
        axles: raw
            .axle
            .unwrap_or_default()
            .into_iter()
            .enumerate()
            .map(validate_axle)
            .collect::<Result<_, _>>()?,
    };
    description.validate().map_err(vehicle_error)?;
    let speed = match (raw.speed, raw.speed_parameter) {
        (Some(_), Some(_)) => {
            return Err(out_of_range(
                "vehicle.speed_parameter",
                "(set)",
                "give vehicle.speed (m/s) or vehicle.speed_parameter (α = vT/2a), not both",
            ));
        }
        (Some(v), None) => Some(VehicleSpeed::Physical(in_range(
            "vehicle.speed",
            v,
            1e-6,
            1e4,
            "a speed in m/s from 1e-6 to 1e4",
        )?)),
        (None, Some(alpha)) => Some(VehicleSpeed::Parameter(in_range(
            "vehicle.speed_parameter",
            alpha,
            1e-9,
            MAX_SPEED_PARAMETER,
            "α = vT/2a in (0, 10]",
        )?)),
        (None, None) => None,
    };
    Ok(VehicleConfig {
        preset: raw.preset,
        description,
        speed,
        lane: in_range(
            "vehicle.lane",
            raw.lane.unwrap_or(0.0),
            -0.5,
            0.5,
            "c/b with |c/b| <= 0.5",
        )?,
        start: in_range(
            "vehicle.start",
            raw.start.unwrap_or(0.0),
            -1e4,
            1e4,
            "a position in m within ±1e4",
        )?,
        patch: in_range(
            "vehicle.patch",
            raw.patch.unwrap_or(DEFAULT_PATCH),
            1e-6,
            0.5,
            "e/a from 1e-6 to 0.5",
        )?,
        g: in_range(
            "vehicle.g",
            raw.g.unwrap_or(9.81),
            1e-6,
            1e6,
            "a positive acceleration up to 1e6",
        )?,
    })
}

/// Checks that every wheel's patch lies on the plate's deck: `|c ±
/// track/2| + e` within `b/2`, with `e = patch · a`. Beam theory has no
/// width: on a beam nothing is checked.
pub(super) fn on_the_deck(
    config: VehicleConfig,
    plate: &Plate,
    model: BridgeModel,
) -> Result<VehicleConfig, ConfigError> {
    if model == BridgeModel::Beam {
        return Ok(config);
    }
    let (a, b) = (plate.span(), plate.width());
    let centre = config.lane * b;
    let half_side = config.patch * a;
    for (j, axle) in config.description.axles.iter().enumerate() {
        let reach = centre.abs() + axle.track / 2.0 + half_side;
        if reach > 0.5 * b * (1.0 + 1e-9) {
            return Err(out_of_range(
                "vehicle.lane",
                display_number(config.lane),
                format!(
                    "puts a wheel of axle {j} (track {} m, patch half-side {} m) {} m from the \
                     centre of a deck {} m wide: every patch must lie on the deck",
                    display_number(axle.track),
                    display_number(half_side),
                    display_number(reach),
                    display_number(b)
                ),
            ));
        }
    }
    Ok(config)
}

/// The lane and patch of a `[vehicle]` as `[load]`'s, for the commands
/// that read the load's lane (statics, the surface); no paper vehicle.
pub(super) fn as_load(config: &VehicleConfig) -> LoadConfig {
    LoadConfig {
        lane: config.lane,
        patch: config.patch,
        vehicle: None,
        g: config.g,
    }
}

fn in_range(key: &str, value: f64, lo: f64, hi: f64, expected: &str) -> Result<f64, ConfigError> {
    if (lo..=hi).contains(&value) {
        Ok(value)
    } else {
        Err(out_of_range(
            key,
            display_number(value),
            format!("must be {expected}"),
        ))
    }
}

fn required(key: String, value: Option<f64>) -> Result<f64, ConfigError> {
    value.ok_or_else(|| ConfigError::OutOfRange {
        key,
        value: "(missing)".into(),
        expected: "is required".into(),
    })
}

fn validate_body((i, raw): (usize, RawBody)) -> Result<Body, ConfigError> {
    let key = |name: &str| format!("vehicle.body.{i}.{name}");
    Ok(Body {
        mass: required(key("mass"), raw.mass)?,
        pitch_inertia: raw.pitch_inertia.unwrap_or(0.0),
        roll_inertia: raw.roll_inertia.unwrap_or(0.0),
        centre: required(key("centre"), raw.centre)?,
        hitch: raw.hitch,
    })
}

fn validate_axle((j, raw): (usize, RawAxle)) -> Result<Axle, ConfigError> {
    let key = |name: &str| format!("vehicle.axle.{j}.{name}");
    let body = raw.body.unwrap_or(0);
    let body = usize::try_from(body).map_err(|_| {
        out_of_range(
            &key("body"),
            body,
            "must be an index of [[vehicle.body]], from 0",
        )
    })?;
    let unsprung_mass = raw.unsprung_mass.unwrap_or(0.0);
    let tyre_stiffness = if unsprung_mass > 0.0 {
        required(key("tyre_stiffness"), raw.tyre_stiffness)?
    } else {
        raw.tyre_stiffness.unwrap_or(0.0)
    };
    Ok(Axle {
        position: required(key("position"), raw.position)?,
        body,
        track: raw.track.unwrap_or(0.0),
        unsprung_mass,
        suspension_stiffness: required(key("suspension_stiffness"), raw.suspension_stiffness)?,
        suspension_damping: raw.suspension_damping.unwrap_or(0.0),
        tyre_stiffness,
        tyre_damping: raw.tyre_damping.unwrap_or(0.0),
        anti_roll_stiffness: raw.anti_roll_stiffness.unwrap_or(0.0),
    })
}

fn vehicle_error(error: vehicle::VehicleError) -> ConfigError {
    match error {
        vehicle::VehicleError::OutOfRange {
            key,
            value,
            expected,
        } => ConfigError::OutOfRange {
            key,
            value,
            expected,
        },
        other => ConfigError::Vehicle(other),
    }
}
