//! The largest value of each followed quantity over a crossing, from
//! samples of the continuous solution: every step is sampled at evenly
//! spaced points of its dense output and wherever a static line has a kink.
//! A smooth maximum is refined by the parabola through its sample and the
//! two either side; the refinement's own size bounds its error. A maximum at
//! a kink is the sample itself.

/// One quantity's best sample and its neighbours.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Extremum {
    best: (f64, f64),
    before: Option<(f64, f64)>,
    after: Option<(f64, f64)>,
    kink: bool,
    last: Option<(f64, f64)>,
    seen: bool,
}

/// A quantity's maximum: its value, where (time), and the sampling's error
/// bound.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Maximum {
    /// The value; `-∞` when the quantity was never sampled.
    pub value: f64,
    /// The time.
    pub t: f64,
    /// `|parabola vertex − best sample|`.
    pub sampling_error: f64,
}

/// Follows many quantities' maxima at once.
#[derive(Debug, Clone)]
pub struct Maxima {
    items: Vec<Extremum>,
}

impl Maxima {
    /// For `count` quantities.
    pub fn new(count: usize) -> Self {
        let empty = Extremum {
            best: (f64::NAN, f64::NEG_INFINITY),
            before: None,
            after: None,
            kink: false,
            last: None,
            seen: false,
        };
        Self {
            items: vec![empty; count],
        }
    }

    /// One sample at `t` of every quantity (`NaN` where a quantity is not
    /// defined now, which also breaks its neighbour chain); `kink` when `t`
    /// is at a kink of the responses (no parabola through it).
    /// `restart` when `t` starts a new span: the chain of neighbours begins
    /// again there.
    pub fn observe(&mut self, t: f64, values: &[f64], kink: bool, restart: bool) {
        for (item, &v) in self.items.iter_mut().zip(values) {
            if v.is_nan() {
                item.last = None;
                continue;
            }
            if restart {
                item.last = None;
                if item.best.0 == t {
                    item.after = None;
                }
            }
            if item.seen && item.after.is_none() && item.last == Some(item.best) {
                item.after = Some((t, v));
            }
            if v > item.best.1 {
                item.best = (t, v);
                item.before = item.last;
                item.after = None;
                item.kink = kink;
            }
            item.last = Some((t, v));
            item.seen = true;
        }
    }

    /// The maxima, refined.
    pub fn finish(&self) -> Vec<Maximum> {
        self.items.iter().map(refine).collect()
    }
}

fn refine(item: &Extremum) -> Maximum {
    let (t, v) = item.best;
    let plain = Maximum {
        value: v,
        t,
        sampling_error: 0.0,
    };
    let (Some((t0, v0)), Some((t2, v2)), false) = (item.before, item.after, item.kink) else {
        return plain;
    };
    // The vertex of the parabola through (t0, v0), (t, v), (t2, v2).
    let (d0, d2) = (t0 - t, t2 - t);
    let (s0, s2) = ((v0 - v) / d0, (v2 - v) / d2);
    let curvature = (s2 - s0) / (d2 - d0);
    if curvature.is_nan() || curvature >= 0.0 {
        return plain;
    }
    let slope = s0 - curvature * d0;
    let offset = (-slope / (2.0 * curvature)).clamp(d0, d2);
    let vertex = v + slope * offset + curvature * offset * offset;
    if !(vertex.is_finite() && vertex >= v) {
        return plain;
    }
    Maximum {
        value: vertex,
        t: t + offset,
        sampling_error: vertex - v,
    }
}
