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

use crate::engine::VehicleSample;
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
    let wheel = object(
        None,
        vec![
            (
                "axle",
                json!({"type": "integer", "minimum": 0, "description": "its axle, front first"}),
            ),
            (
                "x",
                number("the wheel's position / span; below 0 on the approach"),
            ),
            ("y", number("its lane, y/b")),
            (
                "force",
                number("its contact force, compression positive, in the config's force units"),
            ),
            (
                "in_contact",
                json!({"type": "boolean", "description": "on the ground (always, under linear contact)"}),
            ),
            ("gap", number("its gap above the ground, m; 0 in contact")),
        ],
    );
    object(
        Some("bridgedyn.Vehicle"),
        vec![
            ("t", number("time")),
            ("x", number("the front axle's position / span")),
            (
                "z",
                number("the first DOF (the front body's bounce) from equilibrium, positive down"),
            ),
            ("z_ddot", number("its acceleration")),
            (
                "interaction_force",
                number("the total contact force over the weight, R/(Mg)"),
            ),
            ("wheels", array(wheel, "each wheel, front axle first")),
            (
                "dofs",
                array(
                    json!({"type": "number"}),
                    "every DOF from equilibrium, positive down, named as the summary's vehicle.dofs",
                ),
            ),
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
                    "every retained mode's coordinate, ordered by frequency (0 for those no wheel excites)",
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

/// The schema of a run's summary, as `--summary` writes it
/// ([`crate::summary::Summary`]).
pub fn summary_schema() -> Value {
    let force = object(
        None,
        vec![
            (
                "max",
                number("largest total contact force over the weight, R/(Mg)"),
            ),
            ("min", number("smallest")),
            (
                "x_at_max",
                number("the front axle's position / span at max"),
            ),
            ("x_at_min", number("at min")),
            ("max_error", number("estimated error of max")),
            ("min_error", number("estimated error of min")),
        ],
    );
    let count = |what: &str| json!({"type": "integer", "minimum": 0, "description": what});
    object(
        Some("bridgedyn.Summary"),
        vec![
            (
                "title",
                json!({"type": ["string", "null"], "description": "the config's title"}),
            ),
            (
                "model",
                json!({"type": "string", "enum": ["plate", "beam"]}),
            ),
            ("modes", json!({"type": "integer", "minimum": 1})),
            (
                "unexcited_modes",
                count("of the retained modes, those no wheel excites: at rest, not integrated"),
            ),
            (
                "harmonics",
                array(
                    json!({"type": "integer", "minimum": 1}),
                    "the retained harmonics m",
                ),
            ),
            (
                "modes_per_harmonic",
                count("the most modes retained of one harmonic"),
            ),
            (
                "integrator",
                json!({"type": "string", "description": "RKN4 at a fixed step, or the adaptive pair"}),
            ),
            (
                "step",
                nullable("the fixed step over the shortest period; null for the adaptive pair"),
            ),
            (
                "step_s",
                nullable("the fixed step in the config's time unit"),
            ),
            (
                "tolerance",
                nullable("solver.tolerance of the adaptive pair; null at a fixed step"),
            ),
            ("refinements", count("times the engine halved the step")),
            ("steps", count("accepted steps of the run")),
            ("companion_steps", count("accepted steps of its companion")),
            (
                "error_estimate",
                number("largest estimated integration error of any peak over its scale"),
            ),
            ("error_bound", number("solver.max_error")),
            (
                "truncation_estimate",
                number("largest estimated change of any peak over its scale with more modes"),
            ),
            ("interaction_force", force),
            (
                "points",
                array(summary_point_schema(), "one entry per output point"),
            ),
            ("axles", array(axle_schema(), "each axle, front first")),
            ("vehicle", summary_vehicle_schema()),
            (
                "contact",
                json!({"type": "string", "enum": ["linear", "unilateral"], "description": "solver.contact"}),
            ),
            (
                "contact_lost",
                json!({"type": "boolean", "description": "a wheel's linear contact force went below 0"}),
            ),
            (
                "x_at_contact_lost",
                nullable("the front axle's position / span where first"),
            ),
            ("flights", count("times a wheel left the ground")),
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
            (
                "flights",
                array(flight_schema(), "its wheels' flights, approach included"),
            ),
        ],
    )
}

/// One flight of a wheel.
fn flight_schema() -> Value {
    object(
        None,
        vec![
            (
                "x_start",
                number("the front axle's position / span at lift-off"),
            ),
            (
                "x_end",
                nullable("at landing; null if still off the ground at the end"),
            ),
            ("max_gap", number("the largest gap above the ground, m")),
            (
                "wheel",
                json!({"type": "string", "enum": ["left", "right", "centre"]}),
            ),
            (
                "x_error",
                number("estimated error of x_start and x_end, over the span"),
            ),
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

/// One wheel of a `/vehicle` message.
#[derive(Debug, Clone, Serialize)]
pub struct WheelMessage {
    /// Its axle, front first.
    pub axle: usize,
    /// Its position over the span.
    pub x: f64,
    /// Its lane, `y/b`.
    pub y: f64,
    /// Its contact force.
    pub force: f64,
    /// On the ground.
    pub in_contact: bool,
    /// Its gap above the ground, m.
    pub gap: f64,
}

/// A `/vehicle` message.
#[derive(Debug, Clone, Serialize)]
pub struct VehicleMessage {
    /// Time.
    pub t: f64,
    /// The front axle's position over the span.
    pub x: f64,
    /// The first DOF.
    pub z: f64,
    /// Its acceleration.
    pub z_ddot: f64,
    /// The total contact force over the weight.
    pub interaction_force: f64,
    /// Each wheel.
    pub wheels: Vec<WheelMessage>,
    /// Every DOF.
    pub dofs: Vec<f64>,
}

/// One point of a `/midspan` message.
#[derive(Debug, Clone, Serialize)]
pub struct PointMessage {
    /// `y/b`.
    pub y: f64,
    /// `W / S_D`, or null.
    pub afd: Option<f64>,
    /// `M / S_M`, or null.
    pub afm: Option<f64>,
    /// `W`.
    pub deflection: f64,
    /// `M_x`.
    pub moment: f64,
    /// The mode-displacement deflection.
    pub deflection_modal: f64,
    /// `S_D`.
    pub static_deflection: f64,
    /// `S_M`.
    pub static_moment: f64,
}

/// A `/midspan` message.
#[derive(Debug, Clone, Serialize)]
pub struct MidspanMessage {
    /// Time.
    pub t: f64,
    /// The front axle's position over the span.
    pub x: f64,
    /// Each output point.
    pub points: Vec<PointMessage>,
}

#[derive(Serialize)]
struct ModesMessage<'a> {
    t: f64,
    phi: &'a [f64],
}

/// The messages of one instant.
#[derive(Debug, Clone)]
pub struct Frame {
    /// On `/vehicle`; its `t` is the frame's time.
    pub vehicle: VehicleMessage,
    /// On `/midspan`.
    pub midspan: MidspanMessage,
    /// On `/modes`: the modal coordinates.
    pub phi: Vec<f64>,
}

/// What the MCAP records beside the samples.
pub struct McapContext<'a, S: Serialize> {
    /// The configuration after overrides, as TOML.
    pub resolved_config: &'a str,
    /// The run's summary, published once on `/summary` at the end, as the
    /// `--summary` file holds it.
    pub summary: &'a S,
    /// The strict schema of the summary.
    pub summary_schema: Value,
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

/// Writes `frames`, in time order, then the summary, as MCAP to `w`.
pub fn write_frames<W: Write + Seek, S: Serialize>(
    w: W,
    frames: impl IntoIterator<Item = Frame>,
    context: &McapContext<'_, S>,
) -> std::io::Result<()> {
    let mut writer = deterministic_writer(w)?;
    let vehicle = channel(&mut writer, "/vehicle", &vehicle_schema())?;
    let midspan = channel(&mut writer, "/midspan", &midspan_schema())?;
    let modes = channel(&mut writer, "/modes", &modes_schema())?;
    let summary = channel(&mut writer, "/summary", &context.summary_schema)?;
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
    let mut end = 0;
    for frame in frames {
        let time = nanoseconds(frame.vehicle.t);
        put(&mut writer, vehicle, time, json_bytes(&frame.vehicle))?;
        put(&mut writer, midspan, time, json_bytes(&frame.midspan))?;
        let phi = ModesMessage {
            t: frame.vehicle.t,
            phi: &frame.phi,
        };
        put(&mut writer, modes, time, json_bytes(&phi))?;
        end = time;
    }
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

/// Writes a run's recorded `samples` and its `summary` as MCAP to `w`, with
/// the resolved config and `metadata`.
pub fn write_run<W: Write + Seek>(
    w: W,
    resolved_config: &str,
    summary: &Summary,
    samples: &[VehicleSample],
    metadata: BTreeMap<String, String>,
) -> std::io::Result<()> {
    let frames = samples.iter().map(|s| frame(s, summary));
    let context = McapContext {
        resolved_config,
        summary,
        summary_schema: summary_schema(),
        metadata,
    };
    write_frames(w, frames, &context)
}

/// One sample's messages.
fn frame(s: &VehicleSample, summary: &Summary) -> Frame {
    let wheels = s
        .wheels
        .iter()
        .map(|w| WheelMessage {
            axle: w.axle,
            x: w.x,
            y: w.y,
            force: w.force,
            in_contact: w.in_contact,
            gap: w.gap,
        })
        .collect();
    let vehicle = VehicleMessage {
        t: s.t,
        x: s.x,
        z: s.dofs.first().copied().unwrap_or(0.0),
        z_ddot: s.dof_accelerations.first().copied().unwrap_or(0.0),
        interaction_force: s.interaction_force,
        wheels,
        dofs: s.dofs.clone(),
    };
    let factor = |value: f64, reference: Option<f64>| reference.map(|_| value);
    let points = s
        .points
        .iter()
        .zip(&summary.points)
        .map(|(p, point)| {
            let (sd, sm) = (point.static_deflection, point.static_moment);
            PointMessage {
                y: point.y,
                afd: factor(p.deflection / sd, point.afd_max),
                afm: factor(p.moment / sm, point.afm_max),
                deflection: p.deflection,
                moment: p.moment,
                deflection_modal: p.deflection_modal,
                static_deflection: sd,
                static_moment: sm,
            }
        })
        .collect();
    Frame {
        vehicle,
        midspan: MidspanMessage {
            t: s.t,
            x: s.x,
            points,
        },
        phi: s.phi.clone(),
    }
}
