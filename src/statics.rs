//! The static part of the response at the output points, eqs. (11)-(12) of
//! the seed: influence lines along the lane and their signed extremes.

use crate::Error;
use crate::config::Scenario;
use quasistatic::{
    Extreme, Patch, Point, PointLines, SeriesInfo, SeriesParams, influence_lines, static_extreme,
};

/// The largest number of harmonics the influence series may use.
pub const MAX_SERIES_TERMS: usize = 100_000;

/// Static results at one output point (midspan, `y/b`).
#[derive(Debug, Clone)]
pub struct PointStatics {
    /// `y/b`.
    pub y: f64,
    /// Extreme of `δ_D` along the lane.
    pub deflection: Extreme,
    /// Extreme of `δ_M`.
    pub moment_x: Extreme,
    /// Extreme of `M_y/P`.
    pub moment_y: Extreme,
    /// Series report of `δ_D`.
    pub deflection_series: SeriesInfo,
    /// Series report of `δ_M`.
    pub moment_series: SeriesInfo,
}

/// The influence lines of the scenario's output points for its lane and
/// patch, with their extremes.
pub fn point_statics(scenario: &Scenario) -> Result<(Vec<PointLines>, Vec<PointStatics>), Error> {
    let patch = Patch {
        lane: scenario.load.lane,
        half_side: scenario.load.patch,
    };
    let points: Vec<Point> = scenario
        .output
        .points
        .iter()
        .map(|&y| Point { x: 0.5, y })
        .collect();
    let params = SeriesParams {
        tolerance: scenario.solver.series_tolerance,
        max_terms: MAX_SERIES_TERMS,
    };
    let lines = influence_lines(&scenario.plate, &patch, &points, &params)?;
    let statics = lines
        .iter()
        .map(|l| PointStatics {
            y: l.point.y,
            deflection: static_extreme(&l.deflection),
            moment_x: static_extreme(&l.moment_x),
            moment_y: static_extreme(&l.moment_y),
            deflection_series: l.deflection.info(),
            moment_series: l.moment_x.info(),
        })
        .collect();
    Ok((lines, statics))
}
