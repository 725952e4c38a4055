//! The bridge as the crossing sees it: its retained modes, eq. (3), and its
//! static influence lines at the output points, eqs. (11)-(12).
//!
//! For the plate, mode `j` is `Y_j(y) sin(k_j x)` from `plate-modes`. Its
//! load factor is `f_j = sinc(k_j e) (1/2e) ∫ Y_j dy` over the patch and its
//! norm `K_j = (1/2) ∫ Y_j² dη` (PHYSICS.md). For the beam, the modes are
//! `sin(k_j x)`, `j = 1..N`: the plate formulas with `Y ≡ 1`, `K = 1/2`,
//! `f = sinc(k e)`, which is an Euler-Bernoulli beam with `EI = D_x b` and
//! mass `ρ b` per length; its statics are closed form (the beam strip sums of
//! `quasistatic::asymptotic`), per unit width so that they compare with the
//! plate's.

use crate::Error;
use crate::config::{BridgeModel, Scenario};
use crate::statics::point_statics;
use plate_modes::modes;
use quasistatic::asymptotic::{beam_strip_sum, point_load_error};
use quasistatic::{Extreme, LinesTable, extreme_of};
use std::f64::consts::PI;

/// A mode `(m, n)`: harmonic `m` along the span, rank `n` within it by
/// frequency (always 1 for the beam).
pub type ModeId = (u32, u32);

/// The modes a crossing retains, or probes: `solver.n` per harmonic of
/// `solver.m` for the plate; for the beam the harmonics `1..=N`, with `N`
/// the count the plate would retain (`solver.m` times `solver.n`).
pub fn retained_modes(scenario: &Scenario) -> Vec<ModeId> {
    let solver = &scenario.solver;
    match scenario.model {
        BridgeModel::Plate => solver
            .harmonics
            .iter()
            .flat_map(|&m| (1..=solver.modes_per_harmonic).map(move |n| (m, n)))
            .collect(),
        BridgeModel::Beam => {
            let count = solver.harmonics.len() as u32 * solver.modes_per_harmonic;
            (1..=count).map(|m| (m, 1)).collect()
        }
    }
}

/// `p_11`, the fundamental circular frequency (`T = 2π / p_11`): of the
/// plate's first mode, or `(π/a)² sqrt(D_x/ρ)` for the beam.
pub fn fundamental(scenario: &Scenario) -> Result<f64, Error> {
    let plate = &scenario.plate;
    Ok(match scenario.model {
        BridgeModel::Plate => modes(plate, 1, 1)?[0].omega,
        BridgeModel::Beam => (PI / plate.span()).powi(2) * (plate.dx() / plate.rho()).sqrt(),
    })
}

/// A mode's patch averages `f_j` below this share of its RMS shape `√K_j`
/// on every lane are rounding: no wheel excites it ([`LaneModes::build_excited`];
/// the shipped tractor's antisymmetric modes average exactly 0 over its
/// centred patches; the margin is for rounding elsewhere).
pub const UNEXCITED: f64 = 1e-12;

/// Modes as the wheels of a vehicle and the output points see them, on
/// several lanes (`y/b`) at once: per mode `p_j`, `k_j = m π / a` and the
/// modal mass `ρ a b K_j`; per lane `Y_j(c)` (where a wheel reads the deck,
/// eq. 8) and `f_j = sinc(k_j e) (1/2e) ∫ Y_j dy` over its patch (where it
/// loads the deck, eq. 7, with `K_j = (1/2) ∫ Y_j² dη`); per midspan output
/// point `Y_j(y_i) sin(k_j a/2)` and the modal moment
/// `(D_x k_j² Y_j − D_1 Y_j''/b²) sin(k_j a/2)` (eq. 16). Ordered by
/// frequency. For the beam, `Y ≡ 1`, `K = 1/2` and `f = sinc(k e)`: an
/// Euler-Bernoulli beam with `EI = D_x b` and mass `ρ b` per length.
#[derive(Debug, Clone, PartialEq)]
pub struct LaneModes {
    /// `(m, n)` of each mode.
    pub ids: Vec<ModeId>,
    /// `p_j`.
    pub omega: Vec<f64>,
    /// `k_j = m π / a`.
    pub wavenumber: Vec<f64>,
    /// `ρ a b K_j`.
    pub modal_mass: Vec<f64>,
    /// `[lane][mode]`: `Y_j(c)`.
    pub shape: Vec<Vec<f64>>,
    /// `[lane][mode]`: `f_j`.
    pub load: Vec<Vec<f64>>,
    /// `[point][mode]`: `Y_j(y_i) sin(k_j a/2)`.
    pub deflection_shape: Vec<Vec<f64>>,
    /// `[point][mode]`: the moment `M_x` per unit modal coordinate.
    pub moment_shape: Vec<Vec<f64>>,
}

/// One mode on the lanes and points, before [`LaneModes`] transposes them.
struct ModeRow {
    id: ModeId,
    omega: f64,
    wavenumber: f64,
    /// `K_j`.
    norm: f64,
    shape: Vec<f64>,
    load: Vec<f64>,
    deflection: Vec<f64>,
    moment: Vec<f64>,
}

impl LaneModes {
    /// The modes `ids` of `scenario`'s bridge (its model and plate) on
    /// `lanes`, with square patches of half-side `patch · a`, at the
    /// scenario's output points: those some lane loads, and apart the
    /// others with their `p_j`. A mode whose patch average `f_j` is below
    /// [`UNEXCITED`] of its RMS shape `√K_j` on every lane (an antisymmetric
    /// mode under loads on the centre line) is driven by no wheel, so from
    /// rest it stays at rest and is not integrated.
    pub fn build_excited(
        scenario: &Scenario,
        lanes: &[f64],
        patch: f64,
        ids: &[ModeId],
    ) -> Result<(Self, Vec<(ModeId, f64)>), Error> {
        let (excited, unexcited): (Vec<ModeRow>, Vec<ModeRow>) =
            Self::rows(scenario, lanes, patch, ids)?
                .into_iter()
                .partition(|row| {
                    let rms = row.norm.sqrt();
                    row.load.iter().any(|f| f.abs() > UNEXCITED * rms)
                });
        let resting = unexcited.iter().map(|row| (row.id, row.omega)).collect();
        Ok((Self::assemble(scenario, lanes, excited), resting))
    }

    /// The modes `ids` on `lanes` and the scenario's points, by frequency.
    fn rows(
        scenario: &Scenario,
        lanes: &[f64],
        patch: f64,
        ids: &[ModeId],
    ) -> Result<Vec<ModeRow>, Error> {
        let mut rows = match scenario.model {
            BridgeModel::Plate => plate_rows(scenario, lanes, patch, ids)?,
            BridgeModel::Beam => beam_rows(scenario, lanes, patch, ids),
        };
        rows.sort_by(|x, y| x.omega.total_cmp(&y.omega));
        Ok(rows)
    }

    /// Rows transposed into per-lane and per-point tables.
    fn assemble(scenario: &Scenario, lanes: &[f64], rows: Vec<ModeRow>) -> Self {
        let rho_ab = scenario.plate.rho() * scenario.plate.span() * scenario.plate.width();
        let transpose = |count: usize, pick: fn(&ModeRow) -> &Vec<f64>| {
            (0..count)
                .map(|l| rows.iter().map(|row| pick(row)[l]).collect())
                .collect()
        };
        let points = scenario.output.points.len();
        Self {
            ids: rows.iter().map(|r| r.id).collect(),
            omega: rows.iter().map(|r| r.omega).collect(),
            wavenumber: rows.iter().map(|r| r.wavenumber).collect(),
            modal_mass: rows.iter().map(|r| rho_ab * r.norm).collect(),
            shape: transpose(lanes.len(), |row| &row.shape),
            load: transpose(lanes.len(), |row| &row.load),
            deflection_shape: transpose(points, |row| &row.deflection),
            moment_shape: transpose(points, |row| &row.moment),
        }
    }

    /// The number of modes.
    pub fn len(&self) -> usize {
        self.omega.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.omega.is_empty()
    }
}

/// `sinc(k e)`, the patch's average of `sin k x` over its length.
fn sinc(k: f64, e: f64) -> f64 {
    if k * e == 0.0 {
        1.0
    } else {
        (k * e).sin() / (k * e)
    }
}

/// The plate's modes `ids`, each harmonic's solved once for its highest rank.
fn plate_rows(
    scenario: &Scenario,
    lanes: &[f64],
    patch: f64,
    ids: &[ModeId],
) -> Result<Vec<ModeRow>, Error> {
    let plate = &scenario.plate;
    let (a, b) = (plate.span(), plate.width());
    let e = patch * a;
    let mut harmonics: Vec<u32> = ids.iter().map(|id| id.0).collect();
    harmonics.sort_unstable();
    harmonics.dedup();
    let mut rows = Vec::with_capacity(ids.len());
    for m in harmonics {
        let highest = ids.iter().filter(|id| id.0 == m).map(|id| id.1).max();
        let count = highest.unwrap_or(0) as usize;
        let k = f64::from(m) * PI / a;
        let midspan = (k * a / 2.0).sin();
        for mode in modes(plate, m, count)? {
            if !ids.contains(&(m, mode.n)) {
                continue;
            }
            let shape = &mode.shape;
            let load = lanes
                .iter()
                .map(|&c| shape.patch_average(c, e / b).map(|f| f * sinc(k, e)))
                .collect::<Result<_, _>>()?;
            let points = &scenario.output.points;
            rows.push(ModeRow {
                id: (m, mode.n),
                omega: mode.omega,
                wavenumber: k,
                norm: shape.k(),
                shape: lanes.iter().map(|&c| shape.eval(c).value).collect(),
                load,
                deflection: points
                    .iter()
                    .map(|&y| shape.eval(y).value * midspan)
                    .collect(),
                moment: points
                    .iter()
                    .map(|&y| {
                        let v = shape.eval(y);
                        (plate.dx() * k * k * v.value - plate.d1() * v.d2 / (b * b)) * midspan
                    })
                    .collect(),
            });
        }
    }
    Ok(rows)
}

/// The beam's modes `(m, 1)` of `ids`: `k = mπ/a`, `p = k² sqrt(D_x/ρ)`.
fn beam_rows(scenario: &Scenario, lanes: &[f64], patch: f64, ids: &[ModeId]) -> Vec<ModeRow> {
    let plate = &scenario.plate;
    let a = plate.span();
    let speed_of_bending = (plate.dx() / plate.rho()).sqrt();
    let points = scenario.output.points.len();
    ids.iter()
        .map(|&(m, n)| {
            let k = f64::from(m) * PI / a;
            let midspan = (k * a / 2.0).sin();
            ModeRow {
                id: (m, n),
                omega: k * k * speed_of_bending,
                wavenumber: k,
                norm: 0.5,
                shape: vec![1.0; lanes.len()],
                load: vec![sinc(k, patch * a); lanes.len()],
                deflection: vec![midspan; points],
                moment: vec![plate.dx() * k * k * midspan; points],
            }
        })
        .collect()
}

/// The static influence lines of one point along the lane,
/// `x₀/a ↦ (δ_D, δ_M)`.
#[derive(Debug, Clone)]
pub enum StaticLines {
    /// The plate's Lévy series, both lines tabulated on one grid.
    Plate(LinesTable<2>),
    /// The beam's closed forms `(2a/(π⁴ b)) S₄` and `(2a/(π² b)) S₂`, with
    /// `S_p = Σ sin mθ₀ sin mθ sinc mε / m^p` at midspan.
    Beam { a_over_b: f64, epsilon: f64 },
}

impl StaticLines {
    /// The load positions `x₀/a` where the lines change polynomial: the
    /// patch edges passing the point, `1/2 ± e/a` for the beam.
    pub fn breakpoints(&self) -> Vec<f64> {
        match self {
            Self::Plate(table) => table.breakpoints().to_vec(),
            Self::Beam { epsilon, .. } => {
                let half = epsilon / PI;
                vec![0.5 - half, 0.5 + half]
            }
        }
    }

    /// `(δ_D, δ_M)` with the load at `x₀/a` (midspan output points).
    pub fn eval(&self, x0_over_a: f64) -> (f64, f64) {
        match self {
            Self::Plate(table) => {
                let [d, m] = table.eval(x0_over_a);
                (d, m)
            }
            Self::Beam { a_over_b, epsilon } => {
                let theta0 = PI * x0_over_a;
                (
                    2.0 * a_over_b / PI.powi(4) * beam_strip_sum(4, theta0, PI / 2.0, *epsilon),
                    2.0 * a_over_b / (PI * PI) * beam_strip_sum(2, theta0, PI / 2.0, *epsilon),
                )
            }
        }
    }
}

/// The static lines and extremes of one output point.
#[derive(Debug, Clone)]
pub struct PointStaticLines {
    /// `y/b`.
    pub y: f64,
    /// `(δ_D, δ_M)(x₀)`, the moment per unit width.
    pub lines: StaticLines,
    /// Signed extreme of `δ_D`.
    pub deflection_extreme: Extreme,
    /// Signed extreme of `δ_M`.
    pub moment_extreme: Extreme,
    /// A bound on the error of `δ_D` as evaluated: the series' truncation
    /// plus the table's interpolation.
    pub deflection_error: f64,
    /// Likewise for `δ_M`.
    pub moment_error: f64,
}

/// The static lines of every output point. Plate tables are accurate to the
/// series tolerance of each line's extreme.
pub fn static_lines(scenario: &Scenario) -> Result<Vec<PointStaticLines>, Error> {
    let plate = &scenario.plate;
    let tolerance = scenario.solver.series_tolerance;
    match scenario.model {
        BridgeModel::Plate => {
            let (lines, extremes) = point_statics(scenario)?;
            Ok(lines
                .iter()
                .zip(extremes)
                .map(|(l, e)| {
                    let table = LinesTable::new(
                        [&l.deflection, &l.moment_x],
                        [
                            tolerance * e.deflection.value.abs(),
                            tolerance * e.moment_x.value.abs(),
                        ],
                    );
                    let [interpolation_d, interpolation_m] = table.interpolation_errors();
                    PointStaticLines {
                        y: l.point.y,
                        lines: StaticLines::Plate(table),
                        deflection_extreme: e.deflection,
                        moment_extreme: e.moment_x,
                        deflection_error: e.deflection_series.error + interpolation_d,
                        moment_error: e.moment_series.error + interpolation_m,
                    }
                })
                .collect())
        }
        BridgeModel::Beam => {
            // W Dx/(P a²) = (2a/(π⁴ b)) S₄ and M/(P b) = (2a/(π² b)) S₂.
            let (a_over_b, epsilon) = (plate.span() / plate.width(), PI * scenario.load.patch);
            let lines = StaticLines::Beam { a_over_b, epsilon };
            let (dx, mx) = (
                extreme_of(|x| lines.eval(x).0),
                extreme_of(|x| lines.eval(x).1),
            );
            Ok(scenario
                .output
                .points
                .iter()
                .map(|&y| PointStaticLines {
                    y,
                    lines: lines.clone(),
                    deflection_extreme: dx,
                    moment_extreme: mx,
                    // Closed forms, exact to rounding but for a patch too
                    // small to average exactly.
                    deflection_error: 2.0 * a_over_b / PI.powi(4) * point_load_error(4, epsilon),
                    moment_error: 2.0 * a_over_b / (PI * PI) * point_load_error(2, epsilon),
                })
                .collect())
        }
    }
}
