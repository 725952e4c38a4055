//! Welch's estimate of a one-sided PSD from evenly spaced samples, so that
//! users can set a profile's spectrum beside its target: Hann windows of
//! `W` samples overlapping by half, each transformed by [`crate::fft`],
//!
//! $$ \hat G(n_k) = \frac{2 Δx}{\sum_j w_j^2}\,
//!    \Big|\sum_j w_j r_j e^{-2πi jk/W}\Big|^2, \qquad n_k = \frac{k}{W Δx}, $$
//!
//! averaged over the windows (P. D. Welch, *IEEE Trans. Audio
//! Electroacoust.* 15 (1967) 70-73).

use crate::fft;
use std::f64::consts::PI;

/// `(n_k, Ĝ(n_k))` for `k = 1 .. W/2 − 1`, with `W` the largest power of two
/// at most a quarter of the samples (at least 16, at most all of them).
pub fn welch(samples: &[f64], dx: f64) -> Vec<(f64, f64)> {
    let count = samples.len();
    if count < 16 {
        return Vec::new();
    }
    let mut window = 16usize;
    while window * 2 <= count / 4 {
        window *= 2;
    }
    let hann: Vec<f64> = (0..window)
        .map(|j| 0.5 - 0.5 * (2.0 * PI * j as f64 / window as f64).cos())
        .collect();
    let power: f64 = hann.iter().map(|w| w * w).sum();
    let mut sums = vec![0.0; window / 2];
    let mut windows = 0.0;
    let mut start = 0;
    while start + window <= count {
        // The forward transform of a real sequence is the conjugate of the
        // inverse one.
        let mut data: Vec<(f64, f64)> = samples[start..start + window]
            .iter()
            .zip(&hann)
            .map(|(r, w)| (r * w, 0.0))
            .collect();
        fft::inverse_in_place(&mut data);
        for (sum, (re, im)) in sums.iter_mut().zip(&data) {
            *sum += re * re + im * im;
        }
        windows += 1.0;
        start += window / 2;
    }
    let scale = 2.0 * dx / (power * windows);
    (1..window / 2)
        .map(|k| (k as f64 / (window as f64 * dx), scale * sums[k]))
        .collect()
}
