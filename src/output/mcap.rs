//! Time histories of a crossing, and the spectra of a sweep, as MCAP for
//! Foxglove.
//!
//! Channels use the `jsonschema` schema encoding and `json` messages, which
//! Foxglove plots by path (`/vehicle.interaction_force`,
//! `/midspan.points[2].afm`); see the MCAP registry of well-known encodings
//! (mcap.dev/spec/registry). Every schema is strict: each property is
//! `required` and no other is allowed (`additionalProperties: false`), so a
//! reader can rely on every field. `log_time` and `publish_time` are the
//! simulated time in nanoseconds. Chunks are zstd-compressed on one thread,
//! with no clock or host in any record, so identical input gives identical
//! bytes.

use crate::crossing::RunResult;
use crate::response::record::Sample;
use crate::summary::Summary;
use serde::Serialize;
use serde_json::{Value, json};
use std::collections::BTreeMap;
use std::io::{Seek, Write};

/// A number.
fn number(description: &str) -> Value {
    json!({"type": "number", "description": description})
}

/// A number, or `null` where it is not defined.
fn nullable(description: &str) -> Value {
    json!({"type": ["number", "null"], "description": description})
}

/// A strict object: every property required, no other allowed.
fn object(title: Option<&str>, properties: Vec<(&str, Value)>) -> Value {
    let required: Vec<&str> = properties.iter().map(|(k, _)| *k).collect();
    let mut schema = json!({
        "type": "object",
        "properties": properties.into_iter().map(|(k, v)| (k.to_string(), v)).collect::<serde_json::Map<_, _>>(),
        "required": required,
        "additionalProperties": false,
    });
    if let Some(title) = title {
        schema["title"] = json!(title);
    }
    schema
}

fn array(items: Value, description: &str) -> Value {
    json!({"type": "array", "items": items, "description": description})
}

/// The schema of `/vehicle`.
pub fn vehicle_schema() -> Value {
    object(
        Some("bridgedyn.Vehicle"),
        vec![
            ("t", number("time")),
            ("x", number("load position / span")),
            (
                "z",
                number("sprung-mass displacement from equilibrium, positive down"),
            ),
            ("z_ddot", number("sprung-mass acceleration")),
            ("interaction_force", number("R/(Mg)")),
        ],
    )
}

/// The schema of `/midspan`.
pub fn midspan_schema() -> Value {
    let point = object(
        None,
        vec![
            ("y", number("y/b at x = a/2")),
            (
                "afd",
                nullable(
                    "deflection amplification factor; null where the static extreme is negligible",
                ),
            ),
            (
                "afm",
                nullable("moment amplification factor; null likewise"),
            ),
            ("deflection", number("W, mode-acceleration split")),
            ("moment", number("Mx per unit width")),
            (
                "deflection_modal",
                number("mode-displacement deflection, a convergence check"),
            ),
            (
                "static_deflection",
                number("the static extreme deflection under the weight Mg"),
            ),
            (
                "static_moment",
                number("the static extreme moment under the weight Mg"),
            ),
        ],
    );
    object(
        Some("bridgedyn.Midspan"),
        vec![
            ("t", number("time")),
            ("x", number("load position / span")),
            ("points", array(point, "one entry per output point")),
        ],
    )
}

/// The schema of `/modes`.
pub fn modes_schema() -> Value {
    object(
        Some("bridgedyn.Modes"),
        vec![
            ("t", number("time")),
            (
                "phi",
                array(
                    json!({"type": "number"}),
                    "modal coordinates, ordered by frequency",
                ),
            ),
        ],
    )
}

/// The schema of one output point of a summary.
fn summary_point_schema() -> Value {
    let mut properties = vec![("y", number("y/b"))];
    for (key, meaning) in [
        (
            "afd_max",
            "largest AFD; null where the static extreme is negligible",
        ),
        ("afm_max", "largest AFM; null likewise"),
        ("x_at_afd_max", "load position of afd_max"),
        ("x_at_afm_max", "load position of afm_max"),
    ] {
        properties.push((key, nullable(meaning)));
    }
    for (key, meaning) in [
        ("static_delta_d", "static extreme of delta_D"),
        ("static_delta_m", "static extreme of delta_M"),
        ("static_deflection", "static extreme deflection under Mg"),
        ("static_moment", "static extreme moment under Mg"),
        ("deflection_max", "largest dynamic deflection"),
        ("deflection_min", "smallest dynamic deflection"),
        ("moment_max", "largest dynamic moment"),
        ("moment_min", "smallest dynamic moment"),
        ("x_at_deflection_max", "load position of deflection_max"),
        ("x_at_deflection_min", "load position of deflection_min"),
        ("x_at_moment_max", "load position of moment_max"),
        ("x_at_moment_min", "load position of moment_min"),
    ] {
        properties.push((key, number(meaning)));
    }
    for (key, meaning) in [
        ("afd_max_error", "estimated error of afd_max"),
        ("afm_max_error", "estimated error of afm_max"),
    ] {
        properties.push((key, nullable(meaning)));
    }
    for (key, meaning) in [
        ("deflection_max_error", "estimated error of deflection_max"),
        ("deflection_min_error", "estimated error of deflection_min"),
        ("moment_max_error", "estimated error of moment_max"),
        ("moment_min_error", "estimated error of moment_min"),
    ] {
        properties.push((key, number(meaning)));
    }
    object(None, properties)
}

/// The schema of a run's summary, as `--summary` writes it.
pub fn summary_schema() -> Value {
    let force = object(
        None,
        vec![
            ("max", number("largest R/(Mg)")),
            ("min", number("smallest R/(Mg)")),
            ("x_at_max", number("load position of max")),
            ("x_at_min", number("load position of min")),
            ("max_error", number("estimated error of max")),
            ("min_error", number("estimated error of min")),
        ],
    );
    object(
        Some("bridgedyn.Summary"),
        vec![
            ("interaction_force", force),
            (
                "points",
                array(summary_point_schema(), "one entry per output point"),
            ),
            (
                "contact_lost",
                json!({"type": "boolean", "description": "R < 0 somewhere"}),
            ),
            (
                "x_at_contact_lost",
                nullable("first load position with R < 0"),
            ),
            (
                "error_estimate",
                number("largest relative error estimate of any peak"),
            ),
            ("error_bound", number("solver.max_error")),
            (
                "model",
                json!({"type": "string", "enum": ["plate", "beam"]}),
            ),
            ("modes", json!({"type": "integer", "minimum": 1})),
            ("steps", json!({"type": "integer", "minimum": 1})),
            ("axles", array(axle_schema(), "each axle, front first")),
            ("vehicle", summary_vehicle_schema()),
        ],
    )
}

/// One axle of the summary: forces over its static load, on the deck.
fn axle_schema() -> Value {
    object(
        None,
        vec![
            ("position", number("metres behind the front axle")),
            ("static_load", number("the axle's static load")),
            ("force_max", number("largest force over the static load")),
            ("force_min", number("smallest force over the static load")),
            (
                "x_at_force_max",
                number("front axle position / a of force_max"),
            ),
            (
                "x_at_force_min",
                number("front axle position / a of force_min"),
            ),
            ("force_max_error", number("estimated error of force_max")),
            ("force_min_error", number("estimated error of force_min")),
        ],
    )
}

/// The vehicle of the summary.
fn summary_vehicle_schema() -> Value {
    object(
        None,
        vec![
            (
                "preset",
                json!({"type": ["string", "null"], "description": "vehicle.preset"}),
            ),
            ("weight", number("the vehicle's weight")),
            (
                "dofs",
                array(json!({"type": "string"}), "degrees of freedom"),
            ),
            (
                "frequencies_hz",
                array(number("undamped, on a rigid road"), "ascending"),
            ),
        ],
    )
}

#[derive(Serialize)]
struct VehicleMessage {
    t: f64,
    x: f64,
    z: f64,
    z_ddot: f64,
    interaction_force: f64,
}

#[derive(Serialize)]
struct PointMessage {
    y: f64,
    afd: Option<f64>,
    afm: Option<f64>,
    deflection: f64,
    moment: f64,
    deflection_modal: f64,
    static_deflection: f64,
    static_moment: f64,
}

#[derive(Serialize)]
struct MidspanMessage {
    t: f64,
    x: f64,
    points: Vec<PointMessage>,
}

#[derive(Serialize)]
struct ModesMessage<'a> {
    t: f64,
    phi: &'a [f64],
}

/// What the MCAP records beside the samples.
pub struct McapContext<'a> {
    /// The configuration after overrides, as TOML.
    pub resolved_config: &'a str,
    /// The run's summary, published once on `/summary` at the end.
    pub summary: &'a Summary,
    /// Free-form metadata, e.g. the model and the integrator.
    pub metadata: BTreeMap<String, String>,
}

fn io(e: mcap::McapError) -> std::io::Error {
    std::io::Error::other(e.to_string())
}

/// An MCAP writer whose bytes depend on the messages only: zstd on the
/// calling thread, no profile, no clock.
fn deterministic_writer<W: Write + Seek>(w: W) -> std::io::Result<mcap::Writer<W>> {
    mcap::WriteOptions::new()
        .compression(Some(mcap::Compression::Zstd))
        .compression_threads(0)
        .profile("")
        .create(w)
        .map_err(io)
}

/// A JSON channel with its strict schema.
fn channel<W: Write + Seek>(
    writer: &mut mcap::Writer<W>,
    topic: &str,
    schema: &Value,
) -> std::io::Result<u16> {
    let name = schema["title"].as_str().unwrap_or(topic);
    let text = serde_json::to_vec(schema).expect("schemas serialise");
    let schema_id = writer.add_schema(name, "jsonschema", &text).map_err(io)?;
    writer
        .add_channel(schema_id, topic, "json", &BTreeMap::new())
        .map_err(io)
}

/// Writes the samples of `result` as MCAP to `w`.
pub fn write_mcap<W: Write + Seek>(
    w: W,
    result: &RunResult,
    context: &McapContext<'_>,
) -> std::io::Result<()> {
    let mut writer = deterministic_writer(w)?;
    let vehicle = channel(&mut writer, "/vehicle", &vehicle_schema())?;
    let midspan = channel(&mut writer, "/midspan", &midspan_schema())?;
    let modes = channel(&mut writer, "/modes", &modes_schema())?;
    let summary = channel(&mut writer, "/summary", &summary_schema())?;
    let mut sequence = 0u32;
    let mut put = |writer: &mut mcap::Writer<W>, channel_id: u16, time: u64, bytes: Vec<u8>| {
        sequence += 1;
        let header = mcap::records::MessageHeader {
            channel_id,
            sequence,
            log_time: time,
            publish_time: time,
        };
        writer.write_to_known_channel(&header, &bytes).map_err(io)
    };
    for sample in &result.samples {
        let time = nanoseconds(sample.t);
        put(
            &mut writer,
            vehicle,
            time,
            json_bytes(&vehicle_message(sample)),
        )?;
        let message = midspan_message(sample, context.summary);
        put(&mut writer, midspan, time, json_bytes(&message))?;
        let phi = ModesMessage {
            t: sample.t,
            phi: &sample.phi,
        };
        put(&mut writer, modes, time, json_bytes(&phi))?;
    }
    let end = result.samples.last().map_or(0, |s| nanoseconds(s.t));
    put(&mut writer, summary, end, json_bytes(context.summary))?;
    let mut metadata = context.metadata.clone();
    metadata.insert("bridgedyn_version".into(), env!("CARGO_PKG_VERSION").into());
    metadata.insert("config".into(), context.resolved_config.into());
    writer
        .write_metadata(&mcap::records::Metadata {
            name: "bridgedyn".into(),
            metadata,
        })
        .map_err(io)?;
    writer
        .attach(&mcap::Attachment {
            log_time: 0,
            create_time: 0,
            name: "config.toml".into(),
            media_type: "application/toml".into(),
            data: std::borrow::Cow::Borrowed(context.resolved_config.as_bytes()),
        })
        .map_err(io)?;
    writer.finish().map_err(io)?;
    Ok(())
}

fn nanoseconds(t: f64) -> u64 {
    (t * 1e9).round() as u64
}

fn json_bytes(value: &impl Serialize) -> Vec<u8> {
    serde_json::to_vec(value).expect("messages serialise")
}

fn vehicle_message(s: &Sample) -> VehicleMessage {
    VehicleMessage {
        t: s.t,
        x: s.x,
        z: s.z,
        z_ddot: s.z_ddot,
        interaction_force: s.interaction_force,
    }
}

fn midspan_message(s: &Sample, summary: &Summary) -> MidspanMessage {
    MidspanMessage {
        t: s.t,
        x: s.x,
        points: s
            .points
            .iter()
            .zip(&summary.points)
            .map(|(p, statics)| PointMessage {
                y: statics.y,
                afd: p.afd,
                afm: p.afm,
                deflection: p.deflection,
                moment: p.moment,
                deflection_modal: p.deflection_modal,
                static_deflection: statics.static_deflection,
                static_moment: statics.static_moment,
            })
            .collect(),
    }
}

/// The schema of `/spectrum` for a study over `keys`: the grid object holds
/// exactly the swept keys (dots as underscores).
pub fn spectrum_schema(keys: &[String]) -> Value {
    let names: Vec<String> = keys.iter().map(|k| k.replace('.', "_")).collect();
    let value =
        json!({"type": ["number", "string", "boolean", "array"], "description": "the swept value"});
    let grid = object(
        None,
        names.iter().map(|k| (k.as_str(), value.clone())).collect(),
    );
    object(
        Some("bridgedyn.Spectrum"),
        vec![
            (
                "case",
                json!({"type": "integer", "minimum": 0, "description": "case index, also the log time in ns"}),
            ),
            ("grid", grid),
            ("status", json!({"type": "string", "enum": ["ok", "error"]})),
            (
                "error",
                json!({"type": ["string", "null"], "description": "why the case failed"}),
            ),
            (
                "summary",
                json!({"anyOf": [summary_schema(), {"type": "null"}], "description": "the case's run summary; null when it failed"}),
            ),
        ],
    )
}

/// The `/spectrum` channel of a sweep, written case by case: Foxglove plots
/// `/spectrum.summary.points[2].afm_max` against
/// `/spectrum.grid.load_speed_parameter`. A failed case has `status` `error`,
/// its message, and a `null` summary.
pub struct SpectrumWriter<W: Write + Seek> {
    writer: mcap::Writer<W>,
    channel: u16,
    keys: Vec<String>,
}

impl<W: Write + Seek> SpectrumWriter<W> {
    /// A writer for a study over `keys`.
    pub fn new(w: W, keys: &[String]) -> std::io::Result<Self> {
        let mut writer = deterministic_writer(w)?;
        let channel = channel(&mut writer, "/spectrum", &spectrum_schema(keys))?;
        Ok(Self {
            writer,
            channel,
            keys: keys.to_vec(),
        })
    }

    /// Writes case `case` (also its log time, in ns) with its grid values.
    pub fn write(
        &mut self,
        case: usize,
        values: &[String],
        outcome: Result<&Summary, &str>,
    ) -> std::io::Result<()> {
        let grid: serde_json::Map<String, Value> = self
            .keys
            .iter()
            .zip(values)
            .map(|(k, v)| (k.replace('.', "_"), grid_value(v)))
            .collect();
        let (status, error, summary) = match outcome {
            Ok(summary) => (
                "ok",
                Value::Null,
                serde_json::to_value(summary).expect("summaries serialise"),
            ),
            Err(why) => ("error", json!(why), Value::Null),
        };
        let message = json!({
            "case": case,
            "grid": grid,
            "status": status,
            "error": error,
            "summary": summary,
        });
        let header = mcap::records::MessageHeader {
            channel_id: self.channel,
            sequence: case as u32 + 1,
            log_time: case as u64,
            publish_time: case as u64,
        };
        self.writer
            .write_to_known_channel(&header, &json_bytes(&message))
            .map_err(io)
    }

    /// Writes the summary section and the footer.
    pub fn finish(mut self) -> std::io::Result<()> {
        self.writer.finish().map_err(io)?;
        Ok(())
    }
}

/// A swept value as JSON: the TOML value it is, a bare word as a string.
fn grid_value(text: &str) -> Value {
    let parsed: Result<toml::Table, _> = toml::from_str(&format!("v = {text}"));
    match parsed.ok().and_then(|mut t| t.remove("v")) {
        Some(value) => serde_json::to_value(value).unwrap_or_else(|_| json!(text)),
        None => json!(text),
    }
}
