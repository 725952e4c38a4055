//! Influence coefficients as sine series in the load position, eqs. (11)-(12)
//! of the seed.
//!
//! For a unit load `P` spread over the square patch of half-side `e` centred on
//! `(x₀, c)`, with `k = mπ/a`, `κ = kb` and `u_m` the strip solution of
//! [`crate::levy`] (unit resultant across the width),
//!
//! $$ δ_D = \frac{W D_x}{P a^2} = \sum_m \sin kx_0 \,\sin kx\, \mathrm{sinc}\,ke\;
//!          2\frac{D_x}{D_y}\Big(\frac{b}{a}\Big)^3 u_m(η), $$
//! $$ δ_M = \frac{M_x}{P} = \sum_m \sin kx_0 \,\sin kx\, \mathrm{sinc}\,ke\;
//!          \frac{2b}{a}\Big(\frac{D_x}{D_y}κ^2 u_m - \frac{D_1}{D_y} u_m''\Big), $$
//!
//! from `M_x = -(D_x W_xx + D_1 W_yy)` (eq. (16)), and
//! `δ_{My} = M_y/P` with `(2b/a)(-u_m'' + (D_1/D_y)κ² u_m)`.
//!
//! Each y-factor is the sum of exponential corrections `e^{-rκ d}` over the
//! distances `d` from `η` to the patch edges (directly, and reflected at a
//! free edge), plus, inside the patch, the beam strip's `c/m^p` (`p = 4` for
//! deflection, `2` for moments). The slowly decaying part is summed in closed
//! form: the beam strip by [`crate::asymptotic`], the edges and reflections
//! near `η` by `nearfield`; the explicit series keeps the rest,
//! which decays at the rate of the marks left in it, so a point near a patch
//! edge or a free edge converges as fast as its neighbours.
//!
//! The sum stops when the estimated tail of the envelope
//! `E_m = |sinc(ke)|_env |y-factor - closed form|` (see `tail_estimate`) is
//! below the tolerance times the line's scale. The estimate bounds the error
//! for every load position at once, because `|sin kx₀| <= 1`.

use crate::QuasistaticError;
use crate::asymptotic::{beam_strip_sum, point_load_error};
use crate::levy::{Ratios, StripOperator};
use crate::nearfield::{self, NearField, Plan};
use plate_modes::Plate;
use std::f64::consts::PI;

/// The square load patch: its lane and its size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Patch {
    /// `c/b`: the lane's distance from the centre line, in widths.
    pub lane: f64,
    /// `e/a`: half the side of the square patch, in spans (`0` for a point load).
    pub half_side: f64,
}

/// A response point on the plate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    /// `x/a`.
    pub x: f64,
    /// `y/b`.
    pub y: f64,
}

/// A static response.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Quantity {
    /// `δ_D = W D_x / (P a²)`.
    Deflection,
    /// `δ_M = M_x / P`.
    MomentX,
    /// `M_y / P`.
    MomentY,
}

impl Quantity {
    /// All three, in a fixed order.
    pub const ALL: [Quantity; 3] = [Self::Deflection, Self::MomentX, Self::MomentY];

    /// `p` of the `1/m^p` asymptote of the y-factor.
    fn power(self) -> u32 {
        match self {
            Self::Deflection => 4,
            Self::MomentX | Self::MomentY => 2,
        }
    }
}

/// How far to sum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeriesParams {
    /// Target for the tail estimate, relative to the line's scale.
    pub tolerance: f64,
    /// Harmonics allowed at most.
    pub max_terms: usize,
}

impl Default for SeriesParams {
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            max_terms: 20_000,
        }
    }
}

/// What the summation reached.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeriesInfo {
    /// Harmonics summed explicitly.
    pub terms: usize,
    /// Estimated bound on the truncation error, in the units of the
    /// coefficient, valid for every load position.
    pub error: f64,
    /// The line's scale that the tolerance is relative to: the largest
    /// closed-form part plus the sum of the remainder's envelope.
    pub scale: f64,
}

/// The influence line of one quantity at one point: its value for any load
/// position `x₀` along the lane.
#[derive(Debug, Clone, PartialEq)]
pub struct InfluenceLine {
    /// `R_m = sin(mθ) sinc(mε) (y-factor - A/m^p - near field)`, from `m = 1`.
    remainder: Vec<f64>,
    /// `A`, the coefficient of the beam-strip closed form.
    asymptote: f64,
    power: u32,
    /// The near field in closed form.
    near: NearField,
    /// `x/a` of the point, and `θ = πx/a`.
    x: f64,
    theta: f64,
    epsilon: f64,
    info: SeriesInfo,
}

impl InfluenceLine {
    /// The coefficient with the load centred at `x₀ = x0_over_a · a`.
    pub fn eval(&self, x0_over_a: f64) -> f64 {
        let theta0 = PI * x0_over_a;
        let mut v = sine_series(&self.remainder, theta0)
            + self.asymptote * beam_strip_sum(self.power, theta0, self.theta, self.epsilon);
        if !self.near.is_empty() {
            v += self.near.value(x0_over_a, self.x, self.epsilon);
        }
        v
    }

    /// Whether part of the line is summed in closed form by polylogarithms
    /// (a patch edge near the point), which makes it sharp near the load
    /// positions [`Self::breakpoints`] lists.
    pub(crate) fn has_near_field(&self) -> bool {
        !self.near.is_empty()
    }

    /// The remainder (explicit series) and its slope in `x₀/a`.
    pub(crate) fn remainder_and_slope(&self, x0_over_a: f64) -> (f64, f64) {
        let theta0 = PI * x0_over_a;
        (
            sine_series(&self.remainder, theta0),
            PI * cosine_series_weighted(&self.remainder, theta0),
        )
    }

    /// A bound on the fourth derivative in `x₀/a` of the line for load
    /// positions in `[lo, hi]`, which must lie between two consecutive
    /// breakpoints: `Σ |R_m| (mπ)⁴` for the remainder, `|A| π⁴` times the
    /// beam strip's bound, and `π⁴` times the near field's bound over the
    /// interval (from bounds on `|Li_{n-4}|`, [`crate::polylog`]).
    pub(crate) fn fourth_derivative_bound(&self, lo: f64, hi: f64) -> f64 {
        let remainder: f64 = self
            .remainder
            .iter()
            .zip(1..)
            .map(|(r, m)| r.abs() * (f64::from(m) * PI).powi(4))
            .sum();
        let mut bound = remainder
            + self.asymptote.abs()
                * PI.powi(4)
                * crate::asymptotic::beam_strip_fourth_derivative_bound(self.power, self.epsilon);
        if !self.near.is_empty() {
            let (mid, half) = (0.5 * (lo + hi), PI * 0.5 * (hi - lo));
            bound += PI.powi(4)
                * self
                    .near
                    .fourth_derivative_bound(mid, half, self.x, self.epsilon);
        }
        bound
    }

    /// The line and its slope in `x₀/a`.
    pub(crate) fn value_and_slope(&self, x0_over_a: f64) -> (f64, f64) {
        let (r, dr) = self.remainder_and_slope(x0_over_a);
        let theta0 = PI * x0_over_a;
        let closed = self.asymptote * beam_strip_sum(self.power, theta0, self.theta, self.epsilon);
        let slope = self.asymptote
            * PI
            * crate::asymptotic::beam_strip_slope(self.power, theta0, self.theta, self.epsilon);
        let (mut v, mut s) = (r + closed, dr + slope);
        if !self.near.is_empty() {
            v += self.near.value(x0_over_a, self.x, self.epsilon);
            s += PI * self.near.slope(x0_over_a, self.x, self.epsilon);
        }
        (v, s)
    }

    /// The load positions `x₀/a` where the beam strip's closed form changes
    /// polynomial, and where the near field is sharp (a corner of the patch
    /// passing the point).
    pub(crate) fn breakpoints(&self) -> Vec<f64> {
        let mut out: Vec<f64> = crate::asymptotic::beam_strip_breakpoints(self.theta, self.epsilon)
            .into_iter()
            .map(|t| t / PI)
            .collect();
        if !self.near.is_empty() {
            out.extend(
                self.near
                    .sharp_points(self.theta, self.epsilon)
                    .into_iter()
                    .map(|t| t / PI),
            );
        }
        out.sort_by(f64::total_cmp);
        out.dedup_by(|a, b| (*a - *b).abs() < 1e-15);
        out
    }

    /// Terms used and the error reached.
    pub fn info(&self) -> SeriesInfo {
        self.info
    }
}

/// `Σ c_m sin(mθ)` by Clenshaw's recurrence.
fn sine_series(c: &[f64], theta: f64) -> f64 {
    let two_cos = 2.0 * theta.cos();
    let (mut b1, mut b2) = (0.0, 0.0);
    for &ck in c.iter().rev() {
        let b0 = ck + two_cos * b1 - b2;
        b2 = b1;
        b1 = b0;
    }
    b1 * theta.sin()
}

/// `Σ m c_m cos(mθ)` by Clenshaw's recurrence on `T`-like terms.
fn cosine_series_weighted(c: &[f64], theta: f64) -> f64 {
    let two_cos = 2.0 * theta.cos();
    let (mut b1, mut b2) = (0.0, 0.0);
    for (k, &ck) in c.iter().enumerate().rev() {
        let b0 = (k as f64 + 1.0) * ck + two_cos * b1 - b2;
        b2 = b1;
        b1 = b0;
    }
    // Σ a_m cos(mθ) = b1 cos θ - b2 for a recurrence started at m = 1.
    b1 * theta.cos() - b2
}

/// The three influence lines of one point.
#[derive(Debug, Clone, PartialEq)]
pub struct PointLines {
    /// The point.
    pub point: Point,
    /// `δ_D`.
    pub deflection: InfluenceLine,
    /// `δ_M`.
    pub moment_x: InfluenceLine,
    /// `M_y / P`.
    pub moment_y: InfluenceLine,
}

impl PointLines {
    /// The line of `quantity`.
    pub fn line(&self, quantity: Quantity) -> &InfluenceLine {
        match quantity {
            Quantity::Deflection => &self.deflection,
            Quantity::MomentX => &self.moment_x,
            Quantity::MomentY => &self.moment_y,
        }
    }
}

/// The smallest patch half-side `e/a` (other than 0): the near field is
/// exact down to about `1e-160` (squares of the patch's size in units of the
/// decay length stay normal floats), and this keeps a wide margin.
pub const MIN_HALF_SIDE: f64 = 1e-100;

/// Checks the patch and returns `e/b`.
pub(crate) fn patch_half_width(plate: &Plate, patch: &Patch) -> Result<f64, QuasistaticError> {
    let Patch { lane, half_side } = *patch;
    if !(half_side.is_finite() && (0.0..0.5).contains(&half_side)) {
        return Err(QuasistaticError::PatchSize { half_side });
    }
    if half_side > 0.0 && half_side < MIN_HALF_SIDE {
        return Err(QuasistaticError::PatchTooSmall { half_side });
    }
    let w = half_side * plate.span() / plate.width();
    if !(lane.is_finite() && lane.abs() + w <= 0.5 * (1.0 + 1e-9)) {
        return Err(QuasistaticError::PatchOffDeck {
            lane,
            half_side_over_width: w,
        });
    }
    // A patch touching the edge within rounding is clamped onto the deck.
    Ok(w.min(0.5 - lane.abs()).max(0.0))
}

/// The y-factors of the three quantities from `u` and `u''` of harmonic `kappa`.
fn y_factors(ratios: &Ratios, b_over_a: f64, kappa: f64, u: f64, u2: f64) -> [f64; 3] {
    let k2 = kappa * kappa;
    [
        2.0 * ratios.d * b_over_a.powi(3) * u,
        2.0 * b_over_a * (ratios.d * k2 * u - ratios.d1 * u2),
        2.0 * b_over_a * (-u2 + ratios.d1 * k2 * u),
    ]
}

/// What the explicit series of one point must sum: its y-factors less the
/// beam strip and the near field.
struct Split {
    plan: Plan,
    /// `A` of `A/m^p` for each quantity: the beam strip inside the patch.
    asymptote: [f64; 3],
}

impl Split {
    /// The closed-form part of the y-factor of quantity `q` at harmonic `m`
    /// (any real `m > 0`).
    fn closed(&self, q: usize, m: f64) -> f64 {
        let power = Quantity::ALL[q].power() as i32;
        let mut v = self.asymptote[q] / m.powi(power);
        if !self.plan.near[q].is_empty() {
            v += self.plan.near[q].per_harmonic(m);
        }
        v
    }
}

/// Builds the influence lines of every quantity at each point, for loads on
/// `patch`'s lane, summed to `params`.
///
/// All points share one strip solution per harmonic.
#[allow(clippy::needless_range_loop)] // q indexes the three parallel quantity arrays
pub fn influence_lines(
    plate: &Plate,
    patch: &Patch,
    points: &[Point],
    params: &SeriesParams,
) -> Result<Vec<PointLines>, QuasistaticError> {
    if !(params.tolerance > 0.0 && params.tolerance < 1.0) {
        return Err(QuasistaticError::InvalidTolerance {
            tolerance: params.tolerance,
        });
    }
    let w = patch_half_width(plate, patch)?;
    for p in points {
        if !(p.x.is_finite() && p.y.is_finite() && (0.0..=1.0).contains(&p.x) && p.y.abs() <= 0.5) {
            return Err(QuasistaticError::PointOffPlate { x: p.x, y: p.y });
        }
        if w == 0.0 && (p.y - patch.lane).abs() <= 1e-12 {
            return Err(QuasistaticError::UnboundedMoment { y: p.y });
        }
    }
    let ratios = Ratios::of(plate);
    let b_over_a = plate.width() / plate.span();
    let epsilon = PI * patch.half_side;
    let kappa_1 = PI * b_over_a;

    struct Builder {
        theta: f64,
        eta: f64,
        split: Split,
        remainder: [Vec<f64>; 3],
        envelope_sum: [f64; 3],
        recent: [Vec<f64>; 3],
        done: [Option<SeriesInfo>; 3],
        closed_scale: [f64; 3],
        window: usize,
    }
    const MIN_WINDOW: usize = 12;
    let mut builders = Vec::with_capacity(points.len());
    for p in points {
        let mut plan = nearfield::plan(&ratios, b_over_a, patch.lane, w, p.y);
        for near in &mut plan.near {
            near.prepare(epsilon);
        }
        // plan.beam is the A of A/m^p with κ = mκ₁ already folded in.
        let split = Split {
            asymptote: plan.beam,
            plan,
        };
        let theta = PI * p.x;
        let closed_scale = [0, 1, 2].map(|q| {
            let power = Quantity::ALL[q].power();
            (split.asymptote[q] * beam_strip_sum(power, theta, theta, epsilon)).abs()
                + if split.plan.near[q].is_empty() {
                    0.0
                } else {
                    split.plan.near[q].value(p.x, p.x, epsilon).abs()
                }
        });
        // The explicit series decays like e^{-rate·m}. With complex roots it
        // oscillates in m with period 2π / (|ν|/κ · κ₁ · d) for the governing
        // distance d = rate/(γκ₁); the tail estimate's windows must span it.
        // Over more terms than it takes the slowest correction to decay by
        // e^{-10} the oscillation no longer matters (|ν| ≪ μ, near-repeated
        // roots), so that caps the window.
        let rate = split.plan.rate;
        let distance = rate / (ratios.slowest_decay() * kappa_1);
        let oscillation = ratios.oscillation() * kappa_1 * distance;
        let period = if oscillation > 0.0 {
            2.0 * PI / oscillation
        } else {
            0.0
        };
        let decay_terms = 10.0 / rate;
        let window =
            (period.min(decay_terms).ceil() as usize).clamp(MIN_WINDOW, params.max_terms / 4 + 1);
        builders.push(Builder {
            window,
            theta,
            eta: p.y,
            split,
            remainder: Default::default(),
            envelope_sum: [0.0; 3],
            recent: Default::default(),
            done: [None; 3],
            closed_scale,
        });
    }

    for m in 1..=params.max_terms {
        if builders.iter().all(|b| b.done.iter().all(Option::is_some)) {
            break;
        }
        let mf = m as f64;
        let kappa = mf * kappa_1;
        let operator = StripOperator::with_kappa(ratios, kappa);
        let solution = operator.solve(patch.lane, w);
        let ke = mf * epsilon;
        let (sinc, sinc_envelope) = if ke == 0.0 {
            (1.0, 1.0)
        } else {
            (ke.sin() / ke, (1.0 / ke).min(1.0))
        };
        for b in builders.iter_mut() {
            let u = solution.eval(b.eta);
            let factors = y_factors(&ratios, b_over_a, kappa, u.value, u.d2);
            let sin_theta = (mf * b.theta).sin();
            for q in 0..3 {
                if b.done[q].is_some() {
                    continue;
                }
                let residual = factors[q] - b.split.closed(q, mf);
                b.remainder[q].push(sin_theta * sinc * residual);
                let envelope = sinc_envelope * residual.abs();
                b.envelope_sum[q] += envelope;
                b.recent[q].push(envelope);
                if b.recent[q].len() > 2 * b.window {
                    b.recent[q].remove(0);
                }
                if m < 2 * b.window {
                    continue;
                }
                let scale = line_scale(&b.closed_scale, &b.envelope_sum, q);
                let tail = tail_estimate(&b.recent[q]);
                if tail <= params.tolerance * scale || scale == 0.0 {
                    b.done[q] = Some(SeriesInfo {
                        terms: m,
                        error: tail,
                        scale,
                    });
                }
            }
        }
    }
    let mut out = Vec::with_capacity(points.len());
    for (b, p) in builders.into_iter().zip(points) {
        let mut lines = Vec::with_capacity(3);
        let Builder {
            remainder,
            split,
            done,
            closed_scale,
            envelope_sum,
            recent,
            theta,
            ..
        } = b;
        let Split { plan, asymptote } = split;
        for ((q, remainder), near) in remainder.into_iter().enumerate().zip(plan.near) {
            // Nothing non-finite is reported as converged (README: numerical
            // failures are errors, never NaN in an output).
            let finite = remainder.iter().all(|r| r.is_finite())
                && asymptote[q].is_finite()
                && (near.is_empty() || near.value(p.x, p.x, epsilon).is_finite())
                && done[q].is_none_or(|i| i.error.is_finite() && i.scale.is_finite());
            let info = match done[q].filter(|_| finite) {
                Some(info) => SeriesInfo {
                    // A patch below the point-load threshold is averaged
                    // without its kink (crate::asymptotic).
                    error: info.error
                        + asymptote[q].abs() * point_load_error(Quantity::ALL[q].power(), epsilon),
                    ..info
                },
                None => {
                    let scale = line_scale(&closed_scale, &envelope_sum, q);
                    return Err(QuasistaticError::NotConverged {
                        y: p.y,
                        terms: remainder.len(),
                        error: tail_estimate(&recent[q]),
                        target: params.tolerance * scale,
                    });
                }
            };
            lines.push(InfluenceLine {
                remainder,
                asymptote: asymptote[q],
                power: Quantity::ALL[q].power(),
                near,
                x: p.x,
                theta,
                epsilon,
                info,
            });
        }
        let moment_y = lines.pop().expect("three lines");
        let moment_x = lines.pop().expect("three lines");
        let deflection = lines.pop().expect("three lines");
        out.push(PointLines {
            point: *p,
            deflection,
            moment_x,
            moment_y,
        });
    }
    Ok(out)
}

/// The scale a line's tolerance is relative to: its closed-form part plus the
/// sum of its remainder's envelope. The two moments share the larger of their
/// scales, so that `M_y` at a free edge, identically zero and summed from
/// rounding alone, is held to the accuracy of `M_x` there.
fn line_scale(closed: &[f64; 3], envelope: &[f64; 3], q: usize) -> f64 {
    let own = |k: usize| closed[k] + envelope[k];
    match q {
        0 => own(0),
        _ => own(1).max(own(2)),
    }
}

/// The tail `Σ_{m>M} E_m` estimated from the envelope's last `2W` terms: with
/// `P₁`, `P₂` the largest envelope in the older and the newer window, the
/// decay per term is `ρ = (P₂/P₁)^{1/W}` and the tail `P₂ ρ/(1 - ρ)`.
/// Taking window maxima makes the estimate hold for envelopes that oscillate
/// (complex roots) and, with `ρ ≈ 1 - p/M`, for algebraic decay too.
/// Infinite while the envelope is not decaying.
fn tail_estimate(recent: &[f64]) -> f64 {
    let w = recent.len() / 2;
    if w == 0 {
        return f64::INFINITY;
    }
    let older = recent[..w].iter().cloned().fold(0.0, f64::max);
    let newer = recent[w..].iter().cloned().fold(0.0, f64::max);
    if newer == 0.0 {
        return 0.0;
    }
    if older == 0.0 || newer >= older {
        return f64::INFINITY;
    }
    let rho = (newer / older).powf(1.0 / w as f64);
    newer * rho / (1.0 - rho)
}
