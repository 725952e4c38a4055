//! The bridge as one crossing's wheels and output points see it, built once
//! and shared by every case of a study that has the same bridge, lanes,
//! patch, points and modes: the retained modes on the wheels' lanes
//! ([`LaneModes`], eqs. 3 and 7-8 of the seed), the modes the truncation
//! estimate probes beyond them ([`super::truncation`]), and the static
//! influence lines of every output point for a patch on each lane (eqs.
//! 11-12), with those of the vehicle's centre line, against which a
//! point's static extreme may be negligible.

use crate::Error;
use crate::bridge::{LaneModes, ModeId, PointStaticLines, fundamental, static_lines};
use crate::config::{BridgeModel, Scenario};
use std::sync::Arc;

/// What a crossing needs of its bridge.
#[derive(Debug, Clone)]
pub struct Deck {
    /// The retained modes on [`Self::lanes`].
    pub modes: LaneModes,
    /// Modes beyond the retained ones, for the truncation estimate.
    pub probe: LaneModes,
    /// The distinct wheel lanes, `y/b`.
    pub lanes: Vec<f64>,
    /// `[lane][point]`: the output points' static lines under a patch on
    /// each lane (shared by decks that differ in their modes only).
    pub lines: Arc<Vec<Vec<PointStaticLines>>>,
    /// `[lane][0]`: the lines at midspan on the vehicle's centre line.
    pub centre_lines: Arc<Vec<Vec<PointStaticLines>>>,
    /// `y/b` of the output points.
    pub points: Vec<f64>,
    /// `p_11`.
    pub fundamental: f64,
    /// `a² / D_x`: a deflection per unit force and unit `δ_D`.
    pub deflection_unit: f64,
    /// `"plate"` or `"beam"`.
    pub model: &'static str,
}

impl Deck {
    /// The deck of `scenario` for wheels on `lanes` (distinct, `y/b`) with
    /// patches of half-side `patch · a`, the vehicle's centre line at
    /// `centre`, retaining the modes `retained` and probing `probe`.
    pub fn new(
        scenario: &Scenario,
        (lanes, centre): (&[f64], f64),
        patch: f64,
        retained: &[ModeId],
        probe: &[ModeId],
    ) -> Result<Self, Error> {
        let lines_on = |lane: f64, points: Option<Vec<f64>>| {
            let mut on_lane = scenario.clone();
            on_lane.load.lane = lane;
            on_lane.load.patch = patch;
            if let Some(points) = points {
                on_lane.output.points = points;
            }
            static_lines(&on_lane)
        };
        let lines = lanes
            .iter()
            .map(|&lane| lines_on(lane, None))
            .collect::<Result<_, _>>()?;
        let centre_lines = lanes
            .iter()
            .map(|&lane| lines_on(lane, Some(vec![centre])))
            .collect::<Result<_, _>>()?;
        let (lines, centre_lines) = (Arc::new(lines), Arc::new(centre_lines));
        let plate = &scenario.plate;
        Ok(Self {
            modes: LaneModes::build(scenario, lanes, patch, retained)?,
            probe: LaneModes::build(scenario, lanes, patch, probe)?,
            lanes: lanes.to_vec(),
            lines,
            centre_lines,
            points: scenario.output.points.clone(),
            fundamental: fundamental(scenario)?,
            deflection_unit: plate.span() * plate.span() / plate.dx(),
            model: match scenario.model {
                BridgeModel::Plate => "plate",
                BridgeModel::Beam => "beam",
            },
        })
    }

    /// This deck with the modes `retained`, probing `probe`: the static
    /// lines are shared, only the modes are solved.
    pub fn with_modes(
        &self,
        scenario: &Scenario,
        patch: f64,
        retained: &[ModeId],
        probe: &[ModeId],
    ) -> Result<Self, Error> {
        Ok(Self {
            modes: LaneModes::build(scenario, &self.lanes, patch, retained)?,
            probe: LaneModes::build(scenario, &self.lanes, patch, probe)?,
            ..self.clone()
        })
    }

    /// The index in [`Self::lanes`] of each of `wheel_lanes`.
    pub fn lane_of_wheels(&self, wheel_lanes: &[f64]) -> Vec<usize> {
        wheel_lanes
            .iter()
            .map(|l| {
                self.lanes
                    .iter()
                    .position(|d| d == l)
                    .expect("the deck holds every wheel's lane")
            })
            .collect()
    }
}

/// The distinct values of `lanes`, in their first order.
pub fn distinct(lanes: &[f64]) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::new();
    for &l in lanes {
        if !out.contains(&l) {
            out.push(l);
        }
    }
    out
}
