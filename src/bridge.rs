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

/// One retained mode, reduced to what the crossing needs.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalTerm {
    /// Harmonic number along the span.
    pub m: u32,
    /// Rank within the harmonic.
    pub n: u32,
    /// Circular frequency `p_j`.
    pub omega: f64,
    /// `f_j / K_j`, so that the modal force per unit `R` is
    /// `(f_j / K_j) sin(k_j v t) / (ρ a b)` (eq. 7 with its `ρ`).
    pub load_over_norm: f64,
    /// `Y_j(c)`: the shape on the lane, for the spring's end, eq. (8).
    pub lane_shape: f64,
    /// `Y_j(y_i) sin(k_j a/2)` at each output point.
    pub deflection_shape: Vec<f64>,
    /// `(D_x k_j² Y_j - D_1 Y_j''/b²) sin(k_j a/2)` at each output point: the
    /// moment `M_x` per unit modal coordinate.
    pub moment_shape: Vec<f64>,
}

/// The retained modes and the fundamental of the bridge.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalBasis {
    /// Modes, ordered by frequency.
    pub terms: Vec<ModalTerm>,
    /// `p_11`, the fundamental circular frequency (`T = 2π / p_11`).
    pub fundamental: f64,
}

impl ModalBasis {
    /// The modes of the scenario: for the plate, `solver.n` per harmonic of
    /// `solver.m`; for the beam, harmonics `1..=N` with `N` the same count.
    pub fn build(scenario: &Scenario) -> Result<Self, Error> {
        let plate = &scenario.plate;
        let (a, b) = (plate.span(), plate.width());
        let e = scenario.load.patch * a;
        let lane = scenario.load.lane;
        let half_width = e / b;
        let points = &scenario.output.points;
        let sinc = |k: f64| {
            if k * e == 0.0 {
                1.0
            } else {
                (k * e).sin() / (k * e)
            }
        };
        let mut terms = Vec::new();
        match scenario.model {
            BridgeModel::Plate => {
                let count = scenario.solver.modes_per_harmonic as usize;
                for &m in &scenario.solver.harmonics {
                    let k = f64::from(m) * PI / a;
                    let midspan = (k * a / 2.0).sin();
                    for mode in modes(plate, m, count)? {
                        let shape = &mode.shape;
                        let f = sinc(k) * shape.patch_average(lane, half_width)?;
                        terms.push(ModalTerm {
                            m,
                            n: mode.n,
                            omega: mode.omega,
                            load_over_norm: f / shape.k(),
                            lane_shape: shape.eval(lane).value,
                            deflection_shape: points
                                .iter()
                                .map(|&y| shape.eval(y).value * midspan)
                                .collect(),
                            moment_shape: points
                                .iter()
                                .map(|&y| {
                                    let v = shape.eval(y);
                                    (plate.dx() * k * k * v.value - plate.d1() * v.d2 / (b * b))
                                        * midspan
                                })
                                .collect(),
                        });
                    }
                }
                terms.sort_by(|x, y| x.omega.total_cmp(&y.omega));
            }
            BridgeModel::Beam => {
                for (m, k, omega) in beam_modes(scenario) {
                    let midspan = (k * a / 2.0).sin();
                    terms.push(ModalTerm {
                        m,
                        n: 1,
                        omega,
                        load_over_norm: sinc(k) / 0.5,
                        lane_shape: 1.0,
                        deflection_shape: vec![midspan; points.len()],
                        moment_shape: vec![plate.dx() * k * k * midspan; points.len()],
                    });
                }
            }
        }
        let fundamental = match scenario.model {
            BridgeModel::Plate => modes(plate, 1, 1)?[0].omega,
            BridgeModel::Beam => (PI / a).powi(2) * (plate.dx() / plate.rho()).sqrt(),
        };
        Ok(Self { terms, fundamental })
    }
}

/// The retained modes as the wheels of a vehicle see them, on several lanes
/// (`y/b`) at once: per mode `p_j`, `k_j = m π / a` and the modal mass
/// `ρ a b K_j`, and per lane `Y_j(c)` (where a wheel reads the deck, eq. 8)
/// and `f_j = sinc(k_j e) (1/2e) ∫ Y_j dy` over its patch (where it loads
/// the deck, eq. 7). Ordered by frequency, as [`ModalBasis`].
#[derive(Debug, Clone, PartialEq)]
pub struct LaneModes {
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
}

/// The beam's modes `(m, k_m, p_m)`: harmonics `1..=N`, with `N` the count
/// the plate would retain (`solver.m` times `solver.n`), `k = mπ/a` and
/// `p = k² sqrt(D_x/ρ)` (an Euler-Bernoulli beam with `EI = D_x b`).
fn beam_modes(scenario: &Scenario) -> impl Iterator<Item = (u32, f64, f64)> {
    let plate = &scenario.plate;
    let count = scenario.solver.harmonics.len() * scenario.solver.modes_per_harmonic as usize;
    let speed_of_bending = (plate.dx() / plate.rho()).sqrt();
    let a = plate.span();
    (1..=count as u32).map(move |m| {
        let k = f64::from(m) * PI / a;
        (m, k, k * k * speed_of_bending)
    })
}

/// One mode on the lanes, before [`LaneModes`] transposes them.
struct LaneMode {
    omega: f64,
    wavenumber: f64,
    /// `K_j`.
    norm: f64,
    shape: Vec<f64>,
    load: Vec<f64>,
}

impl LaneModes {
    /// The modes of `scenario` (its model, `solver.m` and `solver.n`) on
    /// `lanes`, with square patches of half-side `patch · a`.
    pub fn build(scenario: &Scenario, lanes: &[f64], patch: f64) -> Result<Self, Error> {
        let plate = &scenario.plate;
        let (a, b) = (plate.span(), plate.width());
        let e = patch * a;
        let sinc = |k: f64| {
            if k * e == 0.0 {
                1.0
            } else {
                (k * e).sin() / (k * e)
            }
        };
        let rho_ab = plate.rho() * a * b;
        let mut rows: Vec<LaneMode> = Vec::new();
        match scenario.model {
            BridgeModel::Plate => {
                let count = scenario.solver.modes_per_harmonic as usize;
                for &m in &scenario.solver.harmonics {
                    let k = f64::from(m) * PI / a;
                    for mode in modes(plate, m, count)? {
                        let shape = &mode.shape;
                        let averages = lanes
                            .iter()
                            .map(|&c| shape.patch_average(c, e / b).map(|f| f * sinc(k)))
                            .collect::<Result<_, _>>()?;
                        rows.push(LaneMode {
                            omega: mode.omega,
                            wavenumber: k,
                            norm: shape.k(),
                            shape: lanes.iter().map(|&c| shape.eval(c).value).collect(),
                            load: averages,
                        });
                    }
                }
                rows.sort_by(|x, y| x.omega.total_cmp(&y.omega));
            }
            BridgeModel::Beam => {
                for (_, k, omega) in beam_modes(scenario) {
                    rows.push(LaneMode {
                        omega,
                        wavenumber: k,
                        norm: 0.5,
                        shape: vec![1.0; lanes.len()],
                        load: vec![sinc(k); lanes.len()],
                    });
                }
            }
        }
        let per_lane = |pick: fn(&LaneMode) -> &Vec<f64>| {
            (0..lanes.len())
                .map(|l| rows.iter().map(|row| pick(row)[l]).collect())
                .collect()
        };
        Ok(Self {
            omega: rows.iter().map(|r| r.omega).collect(),
            wavenumber: rows.iter().map(|r| r.wavenumber).collect(),
            modal_mass: rows.iter().map(|r| rho_ab * r.norm).collect(),
            shape: per_lane(|row| &row.shape),
            load: per_lane(|row| &row.load),
        })
    }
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
