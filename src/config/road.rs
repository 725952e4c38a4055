//! `[road]`: the surface under the wheels, an ISO 8608 class or PSD, a
//! measured profile, or neither, plus `[[road.feature]]`s; the surface
//! itself is built by `crates/road` once the vehicle's path is known.

use super::{ConfigError, display_number, out_of_range};
use road::{Class, Feature, FeatureKind, Psd};
use serde::Deserialize;
use std::path::PathBuf;

/// The default `road.band`, cycles/m (VBI-2D's).
pub const DEFAULT_BAND: [f64; 2] = [0.01, 4.0];

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawRoad {
    class: Option<String>,
    psd: Option<f64>,
    waviness: Option<f64>,
    band: Option<Vec<f64>>,
    seed: Option<i64>,
    tracks: Option<String>,
    envelope: Option<f64>,
    profile: Option<String>,
    feature: Option<Vec<RawFeature>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFeature {
    kind: Option<String>,
    position: Option<f64>,
    length: Option<f64>,
    height: Option<f64>,
}

/// Where the road's profile comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum RoadBase {
    /// Level, with features only.
    Flat,
    /// Random after ISO 8608: `road.class` or `road.psd`.
    Random {
        /// `G_d(n₀)` and `w`.
        psd: Psd,
        /// The class: named, or the one whose limits hold `road.psd` (for
        /// the coherence's parameters).
        class: Class,
    },
    /// `road.profile`: a CSV of `x,left[,right]`, relative to the config's
    /// folder.
    Measured(PathBuf),
}

/// How the two wheel tracks relate (`road.tracks`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrackMode {
    /// `"identical"`.
    Identical,
    /// `"independent"`.
    Independent,
    /// `"coherent"` (default): Löhe–Zehelein per class.
    Coherent,
}

/// A validated `[road]`.
#[derive(Debug, Clone, PartialEq)]
pub struct RoadConfig {
    /// The profile.
    pub base: RoadBase,
    /// `road.band`, cycles/m.
    pub band: (f64, f64),
    /// `road.seed`.
    pub seed: u64,
    /// `road.tracks`.
    pub tracks: TrackMode,
    /// `road.envelope`, m (default 0: none).
    pub envelope: f64,
    /// `[[road.feature]]`.
    pub features: Vec<Feature>,
}

impl RoadConfig {
    /// Whether the road is anything but level.
    pub fn is_rough(&self) -> bool {
        self.base != RoadBase::Flat || !self.features.is_empty()
    }
}

/// `[road]`, every key range-checked.
pub(super) fn validate_road(raw: RawRoad) -> Result<RoadConfig, ConfigError> {
    let waviness = raw.waviness.unwrap_or(2.0);
    let base = match (raw.class, raw.psd, raw.profile) {
        (None, None, None) => RoadBase::Flat,
        (Some(class), None, None) => {
            let class = Class::parse(&class).ok_or_else(|| {
                let capital = Class::parse(&class.trim().to_uppercase())
                    .map_or(String::new(), |c| format!(" (\"{}\"?)", c.letter()));
                out_of_range(
                    "road.class",
                    format!("\"{class}\""),
                    format!("an ISO 8608 class, a capital letter from \"A\" to \"H\"{capital}"),
                )
            })?;
            RoadBase::Random {
                psd: psd(class.gd_n0(), waviness)?,
                class,
            }
        }
        (None, Some(gd), None) => RoadBase::Random {
            psd: psd(gd, waviness)?,
            class: Class::holding(gd),
        },
        (None, None, Some(path)) => RoadBase::Measured(PathBuf::from(path)),
        _ => {
            return Err(out_of_range(
                "road",
                "(class, psd, profile)",
                "give one of road.class, road.psd and road.profile, or none for a level road",
            ));
        }
    };
    Ok(RoadConfig {
        base,
        band: band(raw.band)?,
        seed: seed(raw.seed)?,
        tracks: tracks(raw.tracks.as_deref())?,
        envelope: envelope(raw.envelope)?,
        features: features(raw.feature.unwrap_or_default())?,
    })
}

fn psd(gd: f64, waviness: f64) -> Result<Psd, ConfigError> {
    Psd::new(gd, waviness).map_err(|e| match e {
        road::RoadError::Parameter { key, value, reason } => out_of_range(key, value, reason),
        other => out_of_range("road", "", other.to_string()),
    })
}

fn band(raw: Option<Vec<f64>>) -> Result<(f64, f64), ConfigError> {
    let band = raw.unwrap_or_else(|| DEFAULT_BAND.to_vec());
    match band.as_slice() {
        [lo, hi] if lo.is_finite() && *lo > 0.0 && hi > lo && *hi <= 50.0 => Ok((*lo, *hi)),
        _ => Err(out_of_range(
            "road.band",
            format!("{band:?}"),
            "must be [n_min, n_max] in cycles/m with 0 < n_min < n_max <= 50 (the profile \
             is sampled every 0.01 m)",
        )),
    }
}

fn seed(raw: Option<i64>) -> Result<u64, ConfigError> {
    let seed = raw.unwrap_or(1);
    u64::try_from(seed)
        .map_err(|_| out_of_range("road.seed", seed, "must be an integer from 0 to 2^63 - 1"))
}

fn tracks(raw: Option<&str>) -> Result<TrackMode, ConfigError> {
    match raw.unwrap_or("coherent") {
        "identical" => Ok(TrackMode::Identical),
        "independent" => Ok(TrackMode::Independent),
        "coherent" => Ok(TrackMode::Coherent),
        other => Err(out_of_range(
            "road.tracks",
            format!("\"{other}\""),
            "must be \"identical\", \"independent\" or \"coherent\"",
        )),
    }
}

fn envelope(raw: Option<f64>) -> Result<f64, ConfigError> {
    let length = raw.unwrap_or(0.0);
    if length.is_finite() && (0.0..=2.0).contains(&length) {
        return Ok(length);
    }
    Err(out_of_range(
        "road.envelope",
        display_number(length),
        "must be a moving-average length in [0, 2] m (0.24 is VBI-2D's; 0 = none)",
    ))
}

fn features(raw: Vec<RawFeature>) -> Result<Vec<Feature>, ConfigError> {
    raw.into_iter()
        .enumerate()
        .map(|(k, f)| {
            let key = |name: &str| format!("road.feature.{k}.{name}");
            let kind_text = f.kind.ok_or_else(|| {
                out_of_range(
                    &key("kind"),
                    "(missing)",
                    "give \"ramp\", \"step\", \"cosine-bump\" or \"joint\"",
                )
            })?;
            let kind = FeatureKind::parse(&kind_text).ok_or_else(|| {
                out_of_range(
                    &key("kind"),
                    format!("\"{kind_text}\""),
                    "must be \"ramp\", \"step\", \"cosine-bump\" or \"joint\"",
                )
            })?;
            let position = f
                .position
                .ok_or_else(|| out_of_range(&key("position"), "(missing)", "give the start, m"))?;
            let height = f
                .height
                .ok_or_else(|| out_of_range(&key("height"), "(missing)", "give the height, m"))?;
            let length = f.length.unwrap_or(0.0);
            Feature::new(kind, position, length, height).map_err(|e| match e {
                road::RoadError::Parameter {
                    key: name,
                    value,
                    reason,
                } => out_of_range(&key(name), value, reason),
                other => out_of_range(&key("kind"), kind_text.clone(), other.to_string()),
            })
        })
        .collect()
}
