//! The road as the wheels see it: each track's base profile (flat, random
//! or measured) plus the features, through the tyre's moving average. A
//! wheel on the vehicle's centre line (`track = 0`) reads the mean of the
//! two tracks.

use crate::{Feature, SampledTrack};

/// Which track a wheel reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// The track on the `+y` side of the vehicle's centre line.
    Left,
    /// The `−y` side.
    Right,
    /// Their mean, for a wheel on the centre line.
    Mean,
}

/// One track's base profile.
#[derive(Debug, Clone, PartialEq)]
pub enum Track {
    /// Level.
    Flat,
    /// Generated and already enveloped (in its spectrum).
    Generated(SampledTrack),
    /// Measured samples, enveloped when read.
    Measured(SampledTrack),
}

impl Track {
    fn at(&self, x: f64, envelope: f64) -> (f64, f64) {
        match self {
            Track::Flat => (0.0, 0.0),
            Track::Generated(t) => t.at_and_slope(x),
            Track::Measured(t) => (t.enveloped(x, envelope), t.enveloped_slope(x, envelope)),
        }
    }
}

/// The whole road.
#[derive(Debug, Clone, PartialEq)]
pub struct Surface {
    /// The `+y` track.
    pub left: Track,
    /// The `−y` track.
    pub right: Track,
    /// Added to both.
    pub features: Vec<Feature>,
    /// Whether the two tracks are one profile ([`Surface::new`] finds out).
    identical: bool,
    /// Their mean as one track, when two generated tracks share a grid, so
    /// that a wheel on the centre line reads one spline instead of two.
    mean: Option<SampledTrack>,
    /// `ℓ`, m.
    pub envelope: f64,
}

impl Surface {
    /// A level road.
    pub fn flat() -> Self {
        Self::new(Track::Flat, Track::Flat, Vec::new(), 0.0)
    }

    /// The road of two tracks with `features` on both, seen through a
    /// moving average of `envelope` m.
    pub fn new(left: Track, right: Track, features: Vec<Feature>, envelope: f64) -> Self {
        let identical = left == right;
        let mean = match (&left, &right) {
            (Track::Generated(l), Track::Generated(r)) if !identical => l.mean_spline(r),
            _ => None,
        };
        Self {
            mean,
            left,
            right,
            features,
            envelope,
            identical,
        }
    }

    /// Whether it is level everywhere.
    pub fn is_flat(&self) -> bool {
        self.left == Track::Flat && self.right == Track::Flat && self.features.is_empty()
    }

    /// Whether the road as the tyre sees it is level at zero everywhere
    /// before `x`: both tracks level, and every feature starting at or
    /// after `x` once widened by the envelope (whose average of a feature
    /// is zero until its window reaches it).
    pub fn level_before(&self, x: f64) -> bool {
        self.left == Track::Flat
            && self.right == Track::Flat
            && self
                .features
                .iter()
                .all(|f| f.kinks(self.envelope).iter().all(|&k| k >= x))
    }

    /// `(elevation, slope)` of `side` at `x`, as the tyre sees them.
    pub fn at(&self, side: Side, x: f64) -> (f64, f64) {
        let base = self.base(side, x);
        self.features.iter().fold(base, |(z, s), f| {
            (
                z + f.enveloped(x, self.envelope),
                s + f.enveloped_slope(x, self.envelope),
            )
        })
    }

    /// The tracks' `(elevation, slope)` of `side` at `x`, without features.
    fn base(&self, side: Side, x: f64) -> (f64, f64) {
        match side {
            Side::Left => self.left.at(x, self.envelope),
            Side::Right => self.right.at(x, self.envelope),
            // Identical tracks (a planar vehicle's, or `identical`) are read once.
            Side::Mean if self.identical => self.left.at(x, self.envelope),
            Side::Mean if self.mean.is_some() => {
                self.mean.as_ref().map_or((0.0, 0.0), |m| m.at_and_slope(x))
            }
            Side::Mean => {
                let (l, r) = (
                    self.left.at(x, self.envelope),
                    self.right.at(x, self.envelope),
                );
                (0.5 * (l.0 + r.0), 0.5 * (l.1 + r.1))
            }
        }
    }

    /// [`Self::at`] on a stretch of the path that holds `x_mid` and no
    /// kink or jump of the road inside it: at the stretch's ends `x` sees
    /// the road's one-sided limits from inside the stretch. A feature that
    /// jumps (a step or a joint seen without an envelope) is constant
    /// there, so it is read at `x_mid`; a slope that jumps (a ramp's end, a
    /// measured profile's sample) is read a nanometre inside, so that a
    /// stretch's end taken a rounding error past the kink still sees its
    /// own side.
    pub fn at_within(&self, side: Side, x: f64, x_mid: f64) -> (f64, f64) {
        let inside = nudged(x, x_mid);
        let base = self.base(side, inside);
        if self.features.iter().all(|f| !f.jumps(self.envelope)) {
            return self.features.iter().fold(base, |(z, s), f| {
                (
                    z + f.enveloped(inside, self.envelope),
                    s + f.enveloped_slope(inside, self.envelope),
                )
            });
        }
        self.features.iter().fold(base, |(z, s), f| {
            if f.jumps(self.envelope) {
                (z + f.at(x_mid), s)
            } else {
                (
                    z + f.enveloped(inside, self.envelope),
                    s + f.enveloped_slope(inside, self.envelope),
                )
            }
        })
    }

    /// The curvature `d²z/dx²` of `side` at `x` as the tyre sees it, on the
    /// stretch that holds `x_mid` (as [`Self::at_within`]): the three-point
    /// one-sided difference of its slope towards `x_mid`,
    /// `(−3 s(x) + 4 s(x + δ) − s(x + 2δ)) / 2δ`, second order in `δ` (at
    /// most 10 µm, and a quarter of the way to `x_mid`), so that it never
    /// reads across a kink. A generated track is a cubic spline, so its
    /// slope is smooth between the samples and the difference is exact to
    /// `O(δ²)`; a measured one is linear between kinks, curvature 0.
    pub fn curvature_within(&self, side: Side, x: f64, x_mid: f64) -> f64 {
        if self.is_flat() {
            return 0.0;
        }
        const LONGEST: f64 = 1e-5;
        let room = 0.25 * (x_mid - x).abs();
        if room == 0.0 {
            return 0.0;
        }
        let delta = LONGEST.min(room) * (x_mid - x).signum();
        let slope = |x: f64| self.at_within(side, x, x_mid).1;
        (-3.0 * slope(x) + 4.0 * slope(x + delta) - slope(x + 2.0 * delta)) / (2.0 * delta)
    }

    /// Where the road as the tyre sees it has kinks, ascending: the
    /// features' ends, and a measured track's samples (its elevation is
    /// linear between them), each shifted by half the envelope either way
    /// when there is one. A generated track is a smooth spline: none.
    pub fn kinks(&self) -> Vec<f64> {
        let half = 0.5 * self.envelope;
        let mut all: Vec<f64> = self
            .features
            .iter()
            .flat_map(|f| f.kinks(self.envelope))
            .collect();
        for track in [&self.left, &self.right] {
            if let Track::Measured(samples) = track {
                for &x in samples.positions() {
                    if half == 0.0 {
                        all.push(x);
                    } else {
                        all.extend([x - half, x + half]);
                    }
                }
            }
        }
        all.sort_by(f64::total_cmp);
        all.dedup();
        all
    }

    /// The range of `x` a measured track covers, if any (the path must lie
    /// inside it).
    pub fn measured_range(&self) -> Option<(f64, f64)> {
        let ranges: Vec<(f64, f64)> = [&self.left, &self.right]
            .into_iter()
            .filter_map(|t| match t {
                Track::Measured(s) => Some(s.range()),
                _ => None,
            })
            .collect();
        ranges
            .into_iter()
            .reduce(|a, b| (a.0.max(b.0), a.1.min(b.1)))
    }
}

/// `x` moved a nanometre (at most half the way) towards `x_mid`: inside the
/// stretch that holds `x_mid`. The elevation moves by the slope times a
/// nanometre; a slope that jumps at `x` is read from `x_mid`'s side.
fn nudged(x: f64, x_mid: f64) -> f64 {
    const NANOMETRE: f64 = 1e-9;
    let room = 0.5 * (x_mid - x).abs();
    let shift = NANOMETRE.min(room);
    if x_mid > x {
        x + shift
    } else if x_mid < x {
        x - shift
    } else {
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::feature::FeatureKind;

    /// The road is level before a feature's enveloped start, and the
    /// enveloped bump is indeed zero there and not just after it.
    #[test]
    fn level_before_ends_where_the_envelope_first_reaches_a_feature() {
        let bump = Feature::new(FeatureKind::Ramp, 5.0, 1.0, 0.02).unwrap();
        let road = Surface::new(Track::Flat, Track::Flat, vec![bump], 0.24);
        assert!(road.level_before(4.88));
        assert!(!road.level_before(4.89));
        assert_eq!(road.at(Side::Left, 4.88), (0.0, 0.0));
        assert!(road.at(Side::Left, 4.89).0 > 0.0);
        assert!(Surface::flat().level_before(1e9));
    }
}
