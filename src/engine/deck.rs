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
    /// The retained modes no wheel excites, with their `p_j`: at rest
    /// throughout, so not integrated ([`LaneModes::build_excited`]).
    pub unexcited: Vec<(ModeId, f64)>,
    /// The probed modes no wheel excites, with their `p_j`.
    pub unexcited_probe: Vec<(ModeId, f64)>,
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
        let (modes, unexcited) = LaneModes::build_excited(scenario, lanes, patch, retained)?;
        let (probe, unexcited_probe) = LaneModes::build_excited(scenario, lanes, patch, probe)?;
        Ok(Self {
            modes,
            probe,
            unexcited,
            unexcited_probe,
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
        let (modes, unexcited) = LaneModes::build_excited(scenario, &self.lanes, patch, retained)?;
        let (probe, unexcited_probe) =
            LaneModes::build_excited(scenario, &self.lanes, patch, probe)?;
        Ok(Self {
            modes,
            probe,
            unexcited,
            unexcited_probe,
            ..self.clone()
        })
    }

    /// Every retained mode's id, the unexcited ones included.
    pub fn retained_ids(&self) -> Vec<ModeId> {
        let resting = self.unexcited.iter().map(|(id, _)| *id);
        self.modes.ids.iter().copied().chain(resting).collect()
    }

    /// Every retained mode's coordinate by frequency, from the integrated
    /// ones `q` (0 for the modes no wheel excites, which stay at rest).
    pub fn retained_coordinates(&self, q: &[f64]) -> Vec<f64> {
        let mut all = Vec::with_capacity(q.len() + self.unexcited.len());
        let (mut integrated, mut resting) = (
            q.iter().zip(&self.modes.omega).peekable(),
            self.unexcited.iter().peekable(),
        );
        loop {
            let take_integrated = match (integrated.peek(), resting.peek()) {
                (None, None) => return all,
                (Some(_), None) => true,
                (None, Some(_)) => false,
                (Some((_, omega)), Some((_, rest))) => **omega <= *rest,
            };
            if take_integrated {
                all.push(*integrated.next().expect("peeked").0);
            } else {
                resting.next();
                all.push(0.0);
            }
        }
    }

    /// Every retained mode's `p_j` (the unexcited ones last), as damping
    /// is fitted to them, and the same for the probed modes.
    pub fn fitted_frequencies(&self) -> (Vec<f64>, Vec<f64>) {
        let all = |modes: &LaneModes, resting: &[(ModeId, f64)]| -> Vec<f64> {
            let rest = resting.iter().map(|(_, omega)| *omega);
            modes.omega.iter().copied().chain(rest).collect()
        };
        (
            all(&self.modes, &self.unexcited),
            all(&self.probe, &self.unexcited_probe),
        )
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
