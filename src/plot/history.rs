//! History curves from a `run` MCAP, as in Figs. 10–16.
//!
//! The upper panel is the interaction force R/(Mg) = 1 − z̈/g (the paper's
//! R = Mg(1 − z̈/g)) from `/vehicle`; the lower one AFM(t) = M(t)/δ_M and
//! AFD(t) = W(t)/δ_D (eqs. 18–19) at every midspan point from `/midspan`,
//! both against the load position x/a. AFD is dashed, in its point's colour.

use super::{Figure, Panel, PlotError, Series};
use serde::Deserialize;

#[derive(Deserialize)]
struct VehicleMessage {
    x: f64,
    interaction_force: f64,
}

#[derive(Deserialize)]
struct MidspanMessage {
    x: f64,
    points: Vec<PointMessage>,
}

#[derive(Deserialize)]
struct PointMessage {
    y: f64,
    afd: f64,
    afm: f64,
}

/// The time histories of one crossing, as far as the figures need them.
#[derive(Debug, Clone, Default)]
pub struct History {
    /// The config's `title`, from the MCAP metadata, if it had one.
    pub title: Option<String>,
    /// (x/a, R/(Mg)) per `/vehicle` message.
    pub interaction_force: Vec<(f64, f64)>,
    /// y/b of the midspan points.
    pub points: Vec<f64>,
    /// Per point, (x/a, AFD) per `/midspan` message.
    pub afd: Vec<Vec<(f64, f64)>>,
    /// Per point, (x/a, AFM) per `/midspan` message.
    pub afm: Vec<Vec<(f64, f64)>>,
}

impl History {
    /// Reads the MCAP `bytes`; `path` names it in errors.
    pub fn parse(bytes: &[u8], path: &str) -> Result<Self, PlotError> {
        let not_ours = |reason: String| PlotError::NotOurs {
            path: path.into(),
            kind: "run MCAP",
            reason,
        };
        let stream = mcap::MessageStream::new(bytes).map_err(|e| not_ours(e.to_string()))?;
        let mut history = History::default();
        let mut topics = std::collections::BTreeSet::new();
        for message in stream {
            let message = message.map_err(|e| not_ours(e.to_string()))?;
            let topic = message.channel.topic.as_str();
            topics.insert(topic.to_string());
            let decode_error = |e: serde_json::Error| {
                not_ours(format!(
                    "a {topic} message at log time {} ns: {e}",
                    message.log_time
                ))
            };
            match topic {
                "/vehicle" => {
                    let m: VehicleMessage =
                        serde_json::from_slice(&message.data).map_err(decode_error)?;
                    history.interaction_force.push((m.x, m.interaction_force));
                }
                "/midspan" => {
                    let m: MidspanMessage =
                        serde_json::from_slice(&message.data).map_err(decode_error)?;
                    if history.afd.is_empty() {
                        history.points = m.points.iter().map(|p| p.y).collect();
                        history.afd = vec![Vec::new(); m.points.len()];
                        history.afm = vec![Vec::new(); m.points.len()];
                    }
                    if m.points.len() != history.points.len() {
                        return Err(not_ours(format!(
                            "a /midspan message at log time {} ns has {} points, the first {}",
                            message.log_time,
                            m.points.len(),
                            history.points.len()
                        )));
                    }
                    for (k, p) in m.points.iter().enumerate() {
                        history.afd[k].push((m.x, p.afd));
                        history.afm[k].push((m.x, p.afm));
                    }
                }
                _ => {}
            }
        }
        if history.interaction_force.is_empty() || history.afd.is_empty() {
            let missing = if history.interaction_force.is_empty() {
                "/vehicle"
            } else {
                "/midspan"
            };
            return Err(if topics.is_empty() {
                PlotError::Empty {
                    path: path.into(),
                    reason: "the MCAP holds no messages".into(),
                }
            } else {
                let hint = if topics.contains("/spectrum") {
                    "; a sweep's /spectrum MCAP is plotted from the sweep's CSV"
                } else {
                    ""
                };
                not_ours(format!(
                    "no {missing} messages (topics: {}){hint}",
                    topics.iter().cloned().collect::<Vec<_>>().join(", ")
                ))
            });
        }
        if history.points.is_empty() {
            return Err(PlotError::Empty {
                path: path.into(),
                reason: "the run has no output points".into(),
            });
        }
        let finite =
            |series: &[(f64, f64)]| series.iter().all(|p| p.0.is_finite() && p.1.is_finite());
        if !finite(&history.interaction_force)
            || !history.afd.iter().chain(&history.afm).all(|s| finite(s))
        {
            return Err(PlotError::BadNumber {
                path: path.into(),
                location: "a /vehicle or /midspan message".into(),
                value: "non-finite".into(),
            });
        }
        history.title = title_of(bytes);
        Ok(history)
    }
}

/// The `title` in the `bridgedyn` metadata record, if any.
fn title_of(bytes: &[u8]) -> Option<String> {
    let summary = mcap::read::Summary::read(bytes).ok()??;
    summary
        .metadata_indexes
        .iter()
        .filter(|index| index.name == "bridgedyn")
        .find_map(|index| {
            mcap::read::metadata(bytes, index)
                .ok()?
                .metadata
                .remove("title")
        })
}

/// The history figure: R/(Mg) above, AFM and AFD per point below.
pub fn figure(history: &History, title: &str) -> Figure {
    let force = Panel {
        x_label: "load position x/a".into(),
        y_label: "R/(Mg)".into(),
        series: vec![Series {
            label: "interaction force R/(Mg)".into(),
            points: history.interaction_force.clone(),
            colour: 0,
            dashed: false,
        }],
        reference: Some(1.0),
    };
    let mut series = Vec::new();
    for (k, &y) in history.points.iter().enumerate() {
        let y = crate::config::display_number(y);
        series.push(Series {
            label: format!("AFM, y/b {y}"),
            points: history.afm[k].clone(),
            colour: k,
            dashed: false,
        });
        series.push(Series {
            label: format!("AFD, y/b {y}"),
            points: history.afd[k].clone(),
            colour: k,
            dashed: true,
        });
    }
    let amplification = Panel {
        x_label: "load position x/a".into(),
        y_label: "AF (midspan)".into(),
        series,
        reference: Some(1.0),
    };
    Figure {
        title: title.into(),
        panels: vec![force, amplification],
        columns: 1,
    }
}
