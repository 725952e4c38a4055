//! The road under a crossing: `[road]` made into the `road` crate's
//! [`::road::Surface`] over the path the wheels travel, with the track width
//! the coherence needs and a measured profile read from its CSV.
//!
//! The path runs from the last axle's start, `x₀ − d_max`, to the front
//! axle's end, `a + d_max` (the run ends when the last axle leaves `x = a`),
//! widened by half the envelope either side; for the paper's `[load]` it is
//! `[0, a]`. A wheel on the `+y` side of the vehicle's centre line reads the
//! left track, one on the `−y` side the right, one on the centre line
//! (`track = 0`) their mean. The two tracks are the largest axle track
//! apart (0, identical tracks, for a planar vehicle).

use crate::Error;
use crate::config::{ConfigError, RoadBase, RoadConfig, Scenario, TrackMode, display_number};
use ::road::{RandomRoad, SampledTrack, Surface, Track, Tracks};
use std::path::Path;

/// The `x` range the wheels and their envelopes cover, m.
pub fn path(scenario: &Scenario) -> (f64, f64) {
    let half_envelope = scenario.road.as_ref().map_or(0.0, |r| 0.5 * r.envelope);
    let span = scenario.plate.span();
    let (from, to) = match &scenario.vehicle {
        Some(vehicle) => {
            let length = vehicle
                .description
                .axles
                .iter()
                .map(|a| a.position)
                .fold(0.0, f64::max);
            (vehicle.start - length, span + length)
        }
        None => (0.0, span),
    };
    (from - half_envelope, to + half_envelope)
}

/// The distance between the two wheel tracks: the largest axle track.
pub fn track_width(scenario: &Scenario) -> f64 {
    scenario.vehicle.as_ref().map_or(0.0, |v| {
        v.description
            .axles
            .iter()
            .map(|a| a.track)
            .fold(0.0, f64::max)
    })
}

/// The surface of `scenario`'s `[road]` (level without one).
pub fn build(scenario: &Scenario) -> Result<Surface, Error> {
    let Some(config) = &scenario.road else {
        return Ok(Surface::flat());
    };
    let (from, to) = path(scenario);
    let (left, right) = match &config.base {
        RoadBase::Flat => (Track::Flat, Track::Flat),
        RoadBase::Random { psd, class } => {
            let tracks = match config.tracks {
                TrackMode::Identical => Tracks::Identical,
                TrackMode::Independent => Tracks::Independent,
                TrackMode::Coherent => Tracks::Coherent {
                    track_width: track_width(scenario),
                    class: *class,
                },
            };
            let random = RandomRoad {
                psd: *psd,
                band: config.band,
                seed: config.seed,
                tracks,
                envelope: config.envelope,
            };
            check_reach(scenario, from, to)?;
            let reach = from.abs().max(to.abs());
            let (l, r) = random.generate(reach).map_err(road_error)?;
            (Track::Generated(l), Track::Generated(r))
        }
        RoadBase::Measured(file) => {
            let file = match &scenario.folder {
                Some(folder) if file.is_relative() => folder.join(file),
                _ => file.clone(),
            };
            let (l, r) = read_profile(&file)?;
            check_coverage(&file, &l, from, to)?;
            (Track::Measured(l), Track::Measured(r))
        }
    };
    Ok(Surface::new(
        left,
        right,
        config.features.clone(),
        config.envelope,
    ))
}

/// A random road's path `from..to` within [`::road::MAX_REACH`] of the
/// origin, or an error on the key that sets the end beyond it:
/// `vehicle.start` behind the bridge, `bridge.span` ahead.
fn check_reach(scenario: &Scenario, from: f64, to: f64) -> Result<(), Error> {
    let limit = ::road::MAX_REACH;
    let start = scenario.vehicle.as_ref().map_or(0.0, |v| v.start);
    let (key, value, needed) = if from < -limit {
        // The path begins `start - from` behind the front axle's start.
        let behind = start - from;
        let earliest = -limit + behind;
        (
            "vehicle.start",
            display_number(start),
            format!(
                "give vehicle.start = {} m or more (the vehicle and half the envelope lie behind \
                 it)",
                display_number((earliest * 100.0).ceil() / 100.0)
            ),
        )
    } else if to > limit {
        (
            "bridge.span",
            display_number(scenario.plate.span()),
            "a shorter span (the vehicle's length and half the envelope lie beyond it)".into(),
        )
    } else {
        return Ok(());
    };
    Err(Error::Config(ConfigError::OutOfRange {
        key: key.into(),
        value,
        expected: format!(
            "with a random road (road.class or road.psd), the wheels' path must lie within \
             ±{limit} m of the bridge's origin, and this one runs from {} to {} m: {needed}",
            display_number((from * 100.0).round() / 100.0),
            display_number((to * 100.0).round() / 100.0)
        ),
    }))
}

fn road_error(e: ::road::RoadError) -> Error {
    Error::Config(ConfigError::OutOfRange {
        key: "road".into(),
        value: String::new(),
        expected: e.to_string(),
    })
}

/// A profile CSV: a header `x,left,right` or `x,left`, then one row of
/// numbers (m) per sample, `x` increasing.
pub fn read_profile(file: &Path) -> Result<(SampledTrack, SampledTrack), Error> {
    let shown = file.display().to_string();
    let bad = |message: String| {
        Error::Config(ConfigError::OutOfRange {
            key: "road.profile".into(),
            value: format!("\"{shown}\""),
            expected: message,
        })
    };
    let text = std::fs::read_to_string(file).map_err(|e| bad(format!("cannot be read: {e}")))?;
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let header: Vec<String> = lines
        .next()
        .map(|(_, l)| l.split(',').map(|c| c.trim().to_lowercase()).collect())
        .unwrap_or_default();
    let columns = match header
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>()
        .as_slice()
    {
        ["x", "left", "right"] => 3,
        ["x", "left"] => 2,
        _ => {
            return Err(bad(format!(
                "its header is {header:?}: it must be `x,left,right` or `x,left` (m)"
            )));
        }
    };
    let mut rows: [Vec<f64>; 3] = Default::default();
    for (number, line) in lines {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != columns {
            return Err(bad(format!(
                "line {}: {} cells where the header has {columns}",
                number + 1,
                cells.len()
            )));
        }
        for (column, cell) in rows.iter_mut().zip(&cells) {
            let value = cell
                .parse::<f64>()
                .map_err(|_| bad(format!("line {}: `{cell}` is not a number", number + 1)))?;
            column.push(value);
        }
    }
    let [x, left, right] = rows;
    let right = if columns == 3 { right } else { left.clone() };
    let track = |z: Vec<f64>| SampledTrack::new(x.clone(), z).map_err(|e| bad(e.to_string()));
    Ok((track(left)?, track(right)?))
}

fn check_coverage(file: &Path, track: &SampledTrack, from: f64, to: f64) -> Result<(), Error> {
    let (lo, hi) = track.range();
    if lo <= from && hi >= to {
        return Ok(());
    }
    Err(Error::Config(ConfigError::OutOfRange {
        key: "road.profile".into(),
        value: format!("\"{}\"", file.display()),
        expected: format!(
            "covers x from {lo} to {hi} m, but the wheels travel from {from:.3} to {to:.3} m \
             (the last axle's start to the front axle's end, with half the envelope): \
             extend the profile or move vehicle.start"
        ),
    }))
}

/// A short description of the road, for reports.
pub fn describe(config: &RoadConfig, width: f64) -> String {
    let base = match &config.base {
        RoadBase::Flat => "level".to_string(),
        RoadBase::Random { psd, class } => {
            let tracks = match config.tracks {
                TrackMode::Identical => "identical tracks".to_string(),
                TrackMode::Independent => "independent tracks".to_string(),
                TrackMode::Coherent => {
                    format!(
                        "tracks {width} m apart, coherent as class {}",
                        class.letter()
                    )
                }
            };
            format!(
                "ISO 8608 Gd(n0) = {:e} m^3, w = {}, band {}-{} cycles/m, seed {}, {tracks}",
                psd.gd_n0, psd.waviness, config.band.0, config.band.1, config.seed
            )
        }
        RoadBase::Measured(file) => format!("measured profile {}", file.display()),
    };
    format!(
        "{base}; {} feature(s); envelope {} m",
        config.features.len(),
        config.envelope
    )
}
