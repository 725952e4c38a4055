//! A random profile on two wheel tracks by harmonic superposition,
//!
//! $$ r(x) = \sum_i A_i \cos(2π n_i x + φ_i), \qquad
//!    A_i = \sqrt{2 G_d(n_i) Δn}, $$
//!
//! over the band's `n_i`, evaluated on a grid by one inverse FFT. The
//! algorithm is part of the contract: a seed must give the same road on
//! every machine and in later releases.
//!
//! 1. The grid: `x_j = (j − N/2) Δx`, `Δx = 0.01 m` ([`SPACING`]), with `N`
//!    the smallest power of two, at least `2^15` ([`MIN_POINTS`]), for which
//!    the grid reaches the farthest `|x|` the path needs. So every path
//!    within ±163.84 m of the origin sees the same road for a seed, whatever
//!    its vehicle or start.
//! 2. The harmonics: `n_i = i/(N Δx)`, `0 < i < N/2`, each standing for
//!    the cell `n_i ± Δn/2`, for every cell that meets the band; `A_i²/2`
//!    is `∫ G_d dn` over the cell's part in the band (rather than
//!    `G_d(n_i) Δn`, which misses 7% of the variance of a `w = 2` PSD from
//!    0.01 cycles/m at `Δn = 0.003`).
//! 3. The phases: [`crate::random::SplitMix64`] seeded with the seed draws
//!    `φ_i = 2π u` (`u` its 53-bit unit) for the first track, every `i` in
//!    ascending order, then as many for an independent track.
//! 4. The tracks: the left is `Z_L,i = A_i e^{iφ_i}`. The right is the left
//!    (`identical`), the independent one (`independent`), or
//!    `γ_i Z_L,i + sqrt(1 − γ_i²) Z_I,i` (`coherent`, [`crate::coherence`]).
//! 5. Envelopment, exactly: each harmonic times the moving average's gain
//!    `sinc(π n_i ℓ)` ([`crate::envelope`]).
//! 6. `r_j = Re Σ_i Z_i e^{2πi n_i x_j}`, by [`crate::fft`] on
//!    `c_i = Z_i (−1)^i` (the grid's origin at `j = N/2`), read between the
//!    samples by their natural cubic spline ([`SampledTrack::spline`]).
//!
//! Over the whole grid the harmonics are orthogonal, so the mean square of
//! each track's `r_j` is `Σ A_i²/2 = ∫ G_d dn` over the band (Parseval),
//! for every seed; the coherent right track's has that expectation.

use crate::random::SplitMix64;
use crate::{Class, Psd, RoadError, SampledTrack, coherence, envelope, fft};
use std::f64::consts::PI;

/// The grid spacing, m.
pub const SPACING: f64 = 0.01;
/// The fewest grid points.
pub const MIN_POINTS: usize = 1 << 15;
/// The most grid points: `±1.3 km`.
pub const MAX_POINTS: usize = 1 << 18;
/// The farthest a random road's path may reach from the origin, m: the
/// grid of [`MAX_POINTS`] less the two points either end needs
/// (1310.71 m).
pub const MAX_REACH: f64 = (MAX_POINTS - 2) as f64 * SPACING / 2.0;

/// How the second track relates to the first.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Tracks {
    /// Both tracks the same.
    Identical,
    /// Independent draws.
    Independent,
    /// Löhe–Zehelein's coherence for tracks `track_width` apart on `class`.
    Coherent {
        /// `B`, m.
        track_width: f64,
        /// The class whose coherence parameters apply.
        class: Class,
    },
}

/// One harmonic of the two tracks: `n_i` and the complex amplitudes `Z_i`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Harmonic {
    /// `n_i`, cycles/m.
    pub n: f64,
    /// `Z_L,i`, `(re, im)`, m.
    pub left: (f64, f64),
    /// `Z_R,i`.
    pub right: (f64, f64),
}

/// A random road's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RandomRoad {
    /// The PSD.
    pub psd: Psd,
    /// `[n_min, n_max]`, cycles/m.
    pub band: (f64, f64),
    /// The seed.
    pub seed: u64,
    /// The second track.
    pub tracks: Tracks,
    /// The envelope's length `ℓ`, m (0: none).
    pub envelope: f64,
}

/// The grid's harmonics: index `i` and `n_i`, each standing for the cell
/// `n_i ± Δn/2`, for every cell that meets the band.
fn harmonics(points: usize, band: (f64, f64)) -> Vec<(usize, f64)> {
    let dn = 1.0 / (points as f64 * SPACING);
    (1..points / 2)
        .map(|i| (i, i as f64 * dn))
        .filter(|&(_, n)| n + 0.5 * dn > band.0 && n - 0.5 * dn < band.1)
        .collect()
}

impl RandomRoad {
    /// The number of grid points for a path within `reach` m of the origin.
    pub fn points(reach: f64) -> Result<usize, RoadError> {
        if reach.is_nan() || reach.abs() > MAX_REACH {
            return Err(RoadError::Parameter {
                key: "road",
                value: format!("a path reaching {reach} m"),
                reason: format!(
                    "a random road covers at most ±{MAX_REACH} m of the bridge's origin"
                ),
            });
        }
        let needed = (2.0 * reach.abs() / SPACING).ceil() as usize + 2;
        Ok(needed.next_power_of_two().max(MIN_POINTS))
    }

    /// `A_i²/2`: the PSD's integral over the harmonic's cell within the
    /// band, so that the harmonics' variances add up to `∫ G_d dn` over
    /// the band exactly, however steep the PSD at its low end.
    fn cell_variance(&self, n: f64, dn: f64) -> f64 {
        let lo = (n - 0.5 * dn).max(self.band.0);
        let hi = (n + 0.5 * dn).min(self.band.1);
        self.psd.band_variance(lo, hi)
    }

    /// Each harmonic, before envelopment, on a grid of `points`.
    pub fn amplitudes(&self, points: usize) -> Vec<Harmonic> {
        let list = harmonics(points, self.band);
        let dn = 1.0 / (points as f64 * SPACING);
        let mut random = SplitMix64::new(self.seed);
        let mut phases = |count: usize| -> Vec<f64> {
            (0..count).map(|_| 2.0 * PI * random.next_unit()).collect()
        };
        let left = phases(list.len());
        let independent = phases(list.len());
        list.iter()
            .zip(left.iter().zip(&independent))
            .map(|(&(_, n), (&phi_l, &phi_i))| {
                let a = (2.0 * self.cell_variance(n, dn)).sqrt();
                let zl = (a * libm::cos(phi_l), a * libm::sin(phi_l));
                let zi = (a * libm::cos(phi_i), a * libm::sin(phi_i));
                let zr = match self.tracks {
                    Tracks::Identical => zl,
                    Tracks::Independent => zi,
                    Tracks::Coherent { track_width, class } => {
                        let g = coherence::coherency(class, self.psd.waviness, track_width, n);
                        let h = (1.0 - g * g).max(0.0).sqrt();
                        (g * zl.0 + h * zi.0, g * zl.1 + h * zi.1)
                    }
                };
                Harmonic {
                    n,
                    left: zl,
                    right: zr,
                }
            })
            .collect()
    }

    /// The two tracks, enveloped, on the grid reaching `reach` m.
    pub fn generate(&self, reach: f64) -> Result<(SampledTrack, SampledTrack), RoadError> {
        let points = Self::points(reach)?;
        let amplitudes = self.amplitudes(points);
        let indices = harmonics(points, self.band);
        let mut left = vec![(0.0, 0.0); points];
        let mut right = vec![(0.0, 0.0); points];
        for (&(i, _), h) in indices.iter().zip(&amplitudes) {
            // (−1)^i moves the grid's origin to j = N/2.
            let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
            let g = sign * envelope::gain(h.n, self.envelope);
            left[i] = (g * h.left.0, g * h.left.1);
            right[i] = (g * h.right.0, g * h.right.1);
        }
        let plan = fft::Plan::new(points);
        plan.inverse_in_place(&mut left);
        plan.inverse_in_place(&mut right);
        let x0 = -((points / 2) as f64) * SPACING;
        let real = |v: Vec<(f64, f64)>| v.into_iter().map(|c| c.0).collect();
        Ok((
            SampledTrack::spline(x0, SPACING, real(left))?,
            SampledTrack::spline(x0, SPACING, real(right))?,
        ))
    }
}
