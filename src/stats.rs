//! Statistics of a sample of peaks, for Monte Carlo studies over road seeds:
//! count, mean, the sample standard deviation
//! `s = sqrt(Σ (x_i − x̄)² / (n − 1))`, extremes and the 5%, 50% and 95%
//! quantiles by linear interpolation between order statistics,
//! `Q(p) = x_(⌊h⌋) + (h − ⌊h⌋)(x_(⌊h⌋+1) − x_(⌊h⌋))` with `h = (n − 1)p`
//! on the sorted sample indexed from 0 (R. J. Hyndman and Y. Fan, "Sample
//! quantiles in statistical packages", *Am. Stat.* 50 (1996) 361-365,
//! definition 7: the default of R and NumPy, and Python's
//! `statistics.quantiles(method="inclusive")`).

use serde::Serialize;

/// The statistics' names, in column order.
pub const STATISTICS: [&str; 8] = ["count", "mean", "std", "min", "p05", "p50", "p95", "max"];

/// One sample's statistics; `None` where the sample is too small (`std`
/// needs two values, the rest one).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Statistics {
    /// `n`.
    pub count: usize,
    /// `x̄`.
    pub mean: Option<f64>,
    /// `s`, with `n − 1`.
    pub std: Option<f64>,
    /// The smallest.
    pub min: Option<f64>,
    /// `Q(0.05)`.
    pub p05: Option<f64>,
    /// `Q(0.5)`.
    pub p50: Option<f64>,
    /// `Q(0.95)`.
    pub p95: Option<f64>,
    /// The largest.
    pub max: Option<f64>,
}

impl Statistics {
    /// Of `values` (finite numbers).
    pub fn of(values: &[f64]) -> Self {
        let n = values.len();
        let mut sorted = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        let mean = (n > 0).then(|| values.iter().sum::<f64>() / n as f64);
        let std = mean.filter(|_| n > 1).map(|m| {
            let squares: f64 = values.iter().map(|x| (x - m) * (x - m)).sum();
            (squares / (n - 1) as f64).sqrt()
        });
        let quantile = |p: f64| (n > 0).then(|| quantile(&sorted, p));
        Self {
            count: n,
            mean,
            std,
            min: sorted.first().copied(),
            p05: quantile(0.05),
            p50: quantile(0.5),
            p95: quantile(0.95),
            max: sorted.last().copied(),
        }
    }

    /// The values in [`STATISTICS`] order (the count as a number).
    pub fn values(&self) -> [Option<f64>; 8] {
        [
            Some(self.count as f64),
            self.mean,
            self.std,
            self.min,
            self.p05,
            self.p50,
            self.p95,
            self.max,
        ]
    }
}

/// Definition 7 on a sorted, non-empty sample.
fn quantile(sorted: &[f64], p: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * p;
    let below = h.floor() as usize;
    let above = (below + 1).min(sorted.len() - 1);
    sorted[below] + (h - below as f64) * (sorted[above] - sorted[below])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 1..=5: mean 3, s = sqrt(2.5), Q(0.05) = 1 + 0.2 = 1.2, Q(0.95) = 4.8.
    #[test]
    fn hand_made_moments() {
        let s = Statistics::of(&[5.0, 1.0, 4.0, 2.0, 3.0]);
        assert_eq!(s.count, 5);
        assert_eq!(s.mean, Some(3.0));
        assert!((s.std.unwrap() - 2.5f64.sqrt()).abs() < 1e-15);
        assert!((s.p05.unwrap() - 1.2).abs() < 1e-15);
        assert_eq!(s.p50, Some(3.0));
        assert!((s.p95.unwrap() - 4.8).abs() < 1e-15);
        assert_eq!((s.min, s.max), (Some(1.0), Some(5.0)));
        let one = Statistics::of(&[7.0]);
        assert_eq!((one.mean, one.std, one.p95), (Some(7.0), None, Some(7.0)));
        assert_eq!(Statistics::of(&[]).mean, None);
    }
}
