//! A track given by samples `(x_k, z_k)`, linearly interpolated, with its
//! exact moving average: the antiderivative of a piecewise-linear function
//! is piecewise quadratic, `I(x) = I_k + (x − x_k)(z_k + (x − x_k) s_k/2)`
//! with `s_k` the segment's slope, so `(I(x + ℓ/2) − I(x − ℓ/2))/ℓ` is the
//! envelope at `x` without quadrature error.
//!
//! A generated track is instead interpolated by the natural cubic spline
//! through its evenly spaced samples ([`SampledTrack::spline`]), so that its
//! slope, which a tyre damper reads, is continuous: on `[x_k, x_k + Δx]`
//! with `t = (x − x_k)/Δx`,
//! `z = (1−t) z_k + t z_{k+1} + Δx²/6 [((1−t)³ − (1−t)) M_k + (t³ − t) M_{k+1}]`,
//! where `M_{k−1} + 4M_k + M_{k+1} = 6(z_{k+1} − 2z_k + z_{k−1})/Δx²` and
//! `M = 0` at the ends (e.g. C. de Boor, *A Practical Guide to Splines*,
//! ch. IV). On 25 samples per wavelength it is within `(κΔx)⁴/384 ≈ 3·10⁻⁶`
//! of a harmonic's amplitude.

use crate::RoadError;

/// Samples of one track.
#[derive(Debug, Clone, PartialEq)]
pub struct SampledTrack {
    x: Vec<f64>,
    z: Vec<f64>,
    /// `∫_{x_0}^{x_k} z`.
    prefix: Vec<f64>,
    /// `(x_0, Δx)` when the samples are evenly spaced (an index, not a search).
    uniform: Option<(f64, f64)>,
    /// The spline's second derivatives `M_k`, when it is one.
    curvature: Option<Vec<f64>>,
}

impl SampledTrack {
    /// Samples at strictly increasing `x` (at least two, all finite).
    pub fn new(x: Vec<f64>, z: Vec<f64>) -> Result<Self, RoadError> {
        if x.len() != z.len() || x.len() < 2 {
            return Err(RoadError::Profile(format!(
                "a profile needs at least two samples of x and elevation (got {} x, {} z)",
                x.len(),
                z.len()
            )));
        }
        if let Some(k) = (0..x.len()).find(|&k| !x[k].is_finite() || !z[k].is_finite()) {
            return Err(RoadError::Profile(format!(
                "sample {}: x = {}, elevation = {} is not a finite number",
                k + 1,
                x[k],
                z[k]
            )));
        }
        if let Some(k) = (1..x.len()).find(|&k| x[k] <= x[k - 1]) {
            return Err(RoadError::Profile(format!(
                "sample {}: x = {} does not increase from the sample before ({})",
                k + 1,
                x[k],
                x[k - 1]
            )));
        }
        let mut prefix = vec![0.0; x.len()];
        for k in 1..x.len() {
            prefix[k] = prefix[k - 1] + 0.5 * (z[k] + z[k - 1]) * (x[k] - x[k - 1]);
        }
        Ok(Self {
            x,
            z,
            prefix,
            uniform: None,
            curvature: None,
        })
    }

    /// The natural cubic spline through `z` at `x_0 + k Δx` (at least three
    /// samples). Its moving average is not offered: a generated track is
    /// enveloped in its spectrum.
    pub fn spline(x0: f64, dx: f64, z: Vec<f64>) -> Result<Self, RoadError> {
        let mut track = Self::evenly(x0, dx, z)?;
        track.curvature = Some(natural_curvature(&track.z, dx));
        Ok(track)
    }

    /// Samples `z` at `x_0 + k Δx`.
    pub fn evenly(x0: f64, dx: f64, z: Vec<f64>) -> Result<Self, RoadError> {
        let x = (0..z.len()).map(|k| x0 + k as f64 * dx).collect();
        let mut track = Self::new(x, z)?;
        track.uniform = Some((x0, dx));
        Ok(track)
    }

    /// The first and last `x`.
    pub fn range(&self) -> (f64, f64) {
        (self.x[0], self.x[self.x.len() - 1])
    }

    /// The sample positions.
    pub fn positions(&self) -> &[f64] {
        &self.x
    }

    /// Sample `k`'s position: on an even grid computed as [`Self::evenly`]
    /// stored it (the same bits), so that a lookup reads only the
    /// elevations and curvatures.
    fn node(&self, k: usize) -> f64 {
        match self.uniform {
            Some((x0, dx)) => x0 + k as f64 * dx,
            None => self.x[k],
        }
    }

    /// The segment holding `x` (clamped to the first and last).
    fn segment(&self, x: f64) -> usize {
        let last = self.x.len() - 2;
        let k = match self.uniform {
            // `as` truncates toward zero and saturates, so a point left of
            // `x_0` lands in segment 0, as `floor` then `max(0)` would.
            Some((x0, dx)) => ((x - x0) / dx) as usize,
            None => self.x.partition_point(|&xk| xk <= x).saturating_sub(1),
        };
        k.min(last)
    }

    /// The elevation and the slope at `x`, from one segment lookup: what
    /// [`Self::at`] and [`Self::slope`] give, bit for bit.
    pub fn at_and_slope(&self, x: f64) -> (f64, f64) {
        let (lo, hi) = self.range();
        if x < lo || x > hi {
            return (self.at(x), 0.0);
        }
        let k = self.segment(x);
        let chord = self.slope_of(k);
        let linear = self.z[k] + (x - self.node(k)) * chord;
        match &self.curvature {
            None => (linear, chord),
            Some(m) => {
                let h = self.node(k + 1) - self.node(k);
                let t = (x - self.node(k)) / h;
                let u = 1.0 - t;
                (
                    linear + h * h / 6.0 * ((u * u * u - u) * m[k] + (t * t * t - t) * m[k + 1]),
                    chord
                        + h / 6.0 * (-(3.0 * u * u - 1.0) * m[k] + (3.0 * t * t - 1.0) * m[k + 1]),
                )
            }
        }
    }

    /// The spline of the mean of two splines on the same grid: the natural
    /// spline is linear in its samples, so it is their mean everywhere.
    pub fn mean_spline(&self, other: &Self) -> Option<Self> {
        let (Some(grid), Some(m1), Some(m2)) = (self.uniform, &self.curvature, &other.curvature)
        else {
            return None;
        };
        if other.uniform != Some(grid) || other.z.len() != self.z.len() {
            return None;
        }
        let mean = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(a, b)| 0.5 * (a + b)).collect();
        let mut track = Self::evenly(grid.0, grid.1, mean(&self.z, &other.z)).ok()?;
        track.curvature = Some(mean(m1, m2));
        Some(track)
    }

    /// The elevation at `x` (the end values beyond the samples).
    pub fn at(&self, x: f64) -> f64 {
        let (lo, hi) = self.range();
        let x = x.clamp(lo, hi);
        let k = self.segment(x);
        let linear = self.z[k] + (x - self.node(k)) * self.slope_of(k);
        match &self.curvature {
            None => linear,
            Some(m) => {
                let h = self.node(k + 1) - self.node(k);
                let t = (x - self.node(k)) / h;
                let u = 1.0 - t;
                linear + h * h / 6.0 * ((u * u * u - u) * m[k] + (t * t * t - t) * m[k + 1])
            }
        }
    }

    /// The slope at `x`, from the right at a sample.
    pub fn slope(&self, x: f64) -> f64 {
        let (lo, hi) = self.range();
        if x < lo || x > hi {
            return 0.0;
        }
        let k = self.segment(x);
        match &self.curvature {
            None => self.slope_of(k),
            Some(m) => {
                let h = self.node(k + 1) - self.node(k);
                let t = (x - self.node(k)) / h;
                let u = 1.0 - t;
                self.slope_of(k)
                    + h / 6.0 * (-(3.0 * u * u - 1.0) * m[k] + (3.0 * t * t - 1.0) * m[k + 1])
            }
        }
    }

    fn slope_of(&self, k: usize) -> f64 {
        (self.z[k + 1] - self.z[k]) / (self.node(k + 1) - self.node(k))
    }

    /// `∫_{x_0}^{x} z`, the track held at its end values beyond the samples.
    pub fn integral(&self, x: f64) -> f64 {
        let (lo, hi) = self.range();
        if x < lo {
            return (x - lo) * self.z[0];
        }
        if x > hi {
            return self.prefix[self.x.len() - 1] + (x - hi) * self.z[self.z.len() - 1];
        }
        let k = self.segment(x);
        let d = x - self.node(k);
        self.prefix[k] + d * (self.z[k] + 0.5 * d * self.slope_of(k))
    }

    /// The elevation through a moving average of `length`.
    pub fn enveloped(&self, x: f64, length: f64) -> f64 {
        crate::envelope::average(x, length, |x| self.at(x), |x| self.integral(x))
    }

    /// Its slope.
    pub fn enveloped_slope(&self, x: f64, length: f64) -> f64 {
        crate::envelope::average_slope(x, length, |x| self.at(x), |x| self.slope(x))
    }
}

/// The natural spline's `M_k` on an even grid, by the Thomas algorithm on
/// `M_{k−1} + 4M_k + M_{k+1} = 6 Δ²z_k/Δx²`, `M_0 = M_{n−1} = 0`.
fn natural_curvature(z: &[f64], dx: f64) -> Vec<f64> {
    let n = z.len();
    let mut m = vec![0.0; n];
    if n < 3 {
        return m;
    }
    let inner = n - 2;
    let rhs: Vec<f64> = (1..n - 1)
        .map(|k| 6.0 * (z[k + 1] - 2.0 * z[k] + z[k - 1]) / (dx * dx))
        .collect();
    let (mut c, mut d) = (vec![0.0; inner], vec![0.0; inner]);
    for k in 0..inner {
        let previous = if k == 0 { 0.0 } else { c[k - 1] };
        let pivot = 4.0 - previous;
        c[k] = 1.0 / pivot;
        d[k] = (rhs[k] - if k == 0 { 0.0 } else { d[k - 1] }) / pivot;
    }
    for k in (0..inner).rev() {
        let next = if k + 1 < inner { m[k + 2] } else { 0.0 };
        m[k + 1] = d[k] - c[k] * next;
    }
    m
}
