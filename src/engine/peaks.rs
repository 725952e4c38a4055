//! The largest value of each followed quantity over a pass, on the
//! continuous solution.
//!
//! Every accepted step is sampled at its ends and wherever the responses
//! have a kink (a wheel passing a static line's breakpoint, a span's
//! boundary, a contact switch), so that between two samples each quantity
//! is smooth and every maximum is bracketed by a sample that is a local
//! maximum of the sampled sequence. Each bracket is ranked by the vertex of
//! the parabola through its three samples, within `O(Δt³)` of the maximum
//! (a raw sample is only within `O(Δt²)`, enough to misrank the nearly
//! equal maxima of an oscillating response). Each quantity keeps its
//! [`CANDIDATES`] best brackets with copies of the steps they span; when
//! the pass ends they are refined by Brent's method on the steps' dense
//! output (Brent, *Algorithms for Minimization without Derivatives*, 1973,
//! ch. 5), best first, until the next one's rank cannot reach the best
//! refined value. A bracket whose middle sample is a kink is refined on
//! each side of it. The memory held is bounded by the candidates, whatever
//! the number of steps.

use rkn::Step;

/// Brackets kept per quantity: the maximum and its nearest rivals.
pub const CANDIDATES: usize = 3;
/// Brent's tolerance on the peak's time, as a fraction of its bracket: the
/// value is then exact to about `10⁻¹²` of the quantity's variation over the
/// bracket, as it is flat at its maximum.
const TIME_TOLERANCE: f64 = 1e-6;
/// No stored step.
const NONE: usize = usize::MAX;

/// A quantity's maximum: its value and when.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Maximum {
    /// The value; `-∞` when the quantity was never sampled.
    pub value: f64,
    /// The time.
    pub t: f64,
}

/// A copy of one accepted step with what held over it, so that any
/// quantity can be evaluated inside it after the step is gone.
#[derive(Debug, Clone)]
pub struct StoredStep {
    /// `[t0, t1, q0, v0, a0, q1, v1, a1]`.
    data: Vec<f64>,
    dim: usize,
    /// The wheels on the deck over the step.
    pub on: Vec<bool>,
    /// The wheels off the ground over it.
    pub flying: Vec<bool>,
}

impl StoredStep {
    /// An empty copy for `dim` coordinates.
    pub fn new(dim: usize) -> Self {
        Self {
            data: vec![0.0; 2 + 6 * dim],
            dim,
            on: Vec::new(),
            flying: Vec::new(),
        }
    }

    /// Overwrites this copy with `step`, over which `on` and `flying` hold.
    pub fn store(&mut self, step: &Step<'_>, on: &[bool], flying: &[bool]) {
        let d = self.dim;
        self.data[0] = step.t0;
        self.data[1] = step.t1;
        for (k, part) in [step.q0, step.v0, step.a0, step.q1, step.v1, step.a1]
            .into_iter()
            .enumerate()
        {
            self.data[2 + k * d..2 + (k + 1) * d].copy_from_slice(part);
        }
        self.on.clear();
        self.on.extend_from_slice(on);
        self.flying.clear();
        self.flying.extend_from_slice(flying);
    }

    /// The step as the integrator gave it.
    pub fn step(&self) -> Step<'_> {
        let d = self.dim;
        let part = |k: usize| &self.data[2 + k * d..2 + (k + 1) * d];
        Step {
            t0: self.data[0],
            t1: self.data[1],
            q0: part(0),
            v0: part(1),
            a0: part(2),
            q1: part(3),
            v1: part(4),
            a1: part(5),
        }
    }

    fn t0(&self) -> f64 {
        self.data[0]
    }

    fn t1(&self) -> f64 {
        self.data[1]
    }
}

/// The steps a sample can see: the one being sampled and the one before
/// it in the same span, each with what held over it.
pub struct Steps<'a> {
    /// The step being sampled.
    pub current: (&'a Step<'a>, &'a [bool], &'a [bool]),
    /// The step before it in the same span, if any.
    pub previous: Option<&'a StoredStep>,
}

#[derive(Debug, Clone, Copy)]
struct Sample {
    t: f64,
    v: f64,
    kink: bool,
}

/// A bracketed maximum awaiting refinement.
#[derive(Debug, Clone, Copy)]
struct Candidate {
    /// The parabola's vertex value: the rank.
    rank: f64,
    sample: Sample,
    lo: f64,
    hi: f64,
    /// The samples at `lo` and `hi`, where there are any.
    ends: [Option<f64>; 2],
    /// The stored steps spanning the bracket, earlier first.
    slots: [usize; 2],
}

/// One quantity's chain of samples and its best brackets.
#[derive(Debug, Clone, Default)]
struct Track {
    before: Option<Sample>,
    last: Option<Sample>,
    candidates: Vec<Candidate>,
}

/// Stored steps shared by candidates, with reference counts; the step
/// being sampled is stored at most once.
#[derive(Debug, Default)]
struct Pool {
    steps: Vec<StoredStep>,
    references: Vec<u32>,
    free: Vec<usize>,
    /// The slots holding the current and the previous step, once stored.
    current: Option<usize>,
    previous: Option<usize>,
}

impl Pool {
    fn slot(&mut self, dim: usize) -> usize {
        self.free.pop().unwrap_or_else(|| {
            self.steps.push(StoredStep::new(dim));
            self.references.push(0);
            self.steps.len() - 1
        })
    }

    /// The slots of the steps that hold `[lo, hi]`.
    fn slots_for(&mut self, steps: &Steps<'_>, (lo, _hi): (f64, f64)) -> [usize; 2] {
        let (step, on, flying) = steps.current;
        let current = match self.current {
            Some(slot) => slot,
            None => {
                let slot = self.slot(step.q0.len());
                self.steps[slot].store(step, on, flying);
                self.current = Some(slot);
                slot
            }
        };
        let previous = match (steps.previous, lo < step.t0) {
            (Some(stored), true) => match self.previous {
                Some(slot) => slot,
                None => {
                    let slot = self.slot(step.q0.len());
                    self.steps[slot].clone_from(stored);
                    self.previous = Some(slot);
                    slot
                }
            },
            _ => NONE,
        };
        [previous, current]
    }

    fn retain(&mut self, slots: [usize; 2]) {
        for slot in slots.into_iter().filter(|&s| s != NONE) {
            self.references[slot] += 1;
        }
    }

    fn release(&mut self, slots: [usize; 2]) {
        for slot in slots.into_iter().filter(|&s| s != NONE) {
            self.references[slot] -= 1;
            if self.references[slot] == 0 {
                self.free.push(slot);
            }
        }
    }

    /// A new step begins: what was stored for the last one and nobody
    /// holds is freed.
    fn next_step(&mut self) {
        for slot in [self.current.take(), self.previous.take()]
            .into_iter()
            .flatten()
        {
            if self.references[slot] == 0 {
                self.free.push(slot);
            }
        }
    }
}

/// Follows many quantities' maxima at once.
#[derive(Debug)]
pub struct Maxima {
    tracks: Vec<Track>,
    pool: Pool,
}

impl Maxima {
    /// For `count` quantities.
    pub fn new(count: usize) -> Self {
        Self {
            tracks: vec![Track::default(); count],
            pool: Pool::default(),
        }
    }

    /// A new step is being sampled.
    pub fn next_step(&mut self) {
        self.pool.next_step();
    }

    /// One sample at `t` of every quantity (`NaN` where a quantity is not
    /// defined now, which ends its chain); `kink` when `t` is at a kink of
    /// the responses, `restart` when it starts a new span (the chain of
    /// neighbours begins again there).
    pub fn observe(
        &mut self,
        t: f64,
        values: &[f64],
        (kink, restart): (bool, bool),
        steps: &Steps<'_>,
    ) {
        for k in 0..self.tracks.len() {
            let v = values[k];
            if v.is_nan() || restart {
                self.end_chain(k, steps);
            }
            if v.is_nan() {
                continue;
            }
            let now = Sample { t, v, kink };
            let track = &self.tracks[k];
            if let Some(last) = track.last
                && last.v >= v
                && track.before.is_none_or(|b| last.v >= b.v)
            {
                let lo = track.before.map_or(last.t, |b| b.t);
                let rank = vertex(track.before, last, Some(now));
                let ends = [track.before.map(|b| b.v), Some(v)];
                self.offer(k, (rank, ends), last, (lo, t), steps);
            }
            let track = &mut self.tracks[k];
            track.before = track.last;
            track.last = Some(now);
        }
    }

    /// Ends quantity `k`'s chain: its last sample is a candidate if it is
    /// above the one before.
    fn end_chain(&mut self, k: usize, steps: &Steps<'_>) {
        let track = &mut self.tracks[k];
        let (before, last) = (track.before.take(), track.last.take());
        if let Some(last) = last
            && before.is_none_or(|b| last.v >= b.v)
        {
            let lo = before.map_or(last.t, |b| b.t);
            let rank = vertex(before, last, None);
            self.offer(
                k,
                (rank, [before.map(|b| b.v), None]),
                last,
                (lo, last.t),
                steps,
            );
        }
    }

    /// Offers a bracket `[lo, hi]` about `sample`, ranked `rank`, to
    /// quantity `k`'s list.
    fn offer(
        &mut self,
        k: usize,
        (rank, ends): (f64, [Option<f64>; 2]),
        sample: Sample,
        (lo, hi): (f64, f64),
        steps: &Steps<'_>,
    ) {
        // Of equal ranks a kink's bracket is the stronger: its unexplored
        // side can hold more than its sample (a moment's short dip just
        // after a wheel enters, ranked with the zeros before it).
        let strength = |c: &Candidate| (c.rank, c.sample.kink);
        let list = &self.tracks[k].candidates;
        let weakest = (0..list.len()).min_by(|&a, &b| {
            let (x, y) = (strength(&list[a]), strength(&list[b]));
            x.0.total_cmp(&y.0).then(x.1.cmp(&y.1))
        });
        if list.len() >= CANDIDATES
            && weakest.is_some_and(|w| {
                let (weakest_rank, weakest_kink) = strength(&list[w]);
                weakest_rank > rank || (weakest_rank == rank && (weakest_kink || !sample.kink))
            })
        {
            return;
        }
        let slots = self.pool.slots_for(steps, (lo, hi));
        self.pool.retain(slots);
        let candidate = Candidate {
            rank,
            sample,
            lo,
            hi,
            ends,
            slots,
        };
        let list = &mut self.tracks[k].candidates;
        match weakest {
            Some(w) if list.len() >= CANDIDATES => {
                let evicted = std::mem::replace(&mut list[w], candidate);
                self.pool.release(evicted.slots);
            }
            _ => list.push(candidate),
        }
    }

    /// Ends every chain (the pass is over) and refines the candidates,
    /// `evaluate(k, t, step)` giving quantity `k` at `t` inside a stored
    /// step.
    pub fn finish(
        mut self,
        steps: &Steps<'_>,
        evaluate: &mut dyn FnMut(usize, f64, &StoredStep) -> f64,
    ) -> (Vec<Maximum>, Vec<(f64, StoredStep)>) {
        for k in 0..self.tracks.len() {
            self.end_chain(k, steps);
        }
        let refined: Vec<(Maximum, usize)> = (0..self.tracks.len())
            .map(|k| self.refine_track(k, evaluate))
            .collect();
        let at = refined
            .iter()
            .filter(|(_, slot)| *slot != NONE)
            .map(|(m, slot)| (m.t, self.pool.steps[*slot].clone()))
            .collect();
        (refined.into_iter().map(|(m, _)| m).collect(), at)
    }

    /// Quantity `k`'s maximum: its candidates refined, best rank first,
    /// skipping those whose rank falls short of the best refined value by
    /// more than twice the largest rank error seen (but never a kink's).
    fn refine_track(
        &self,
        k: usize,
        evaluate: &mut dyn FnMut(usize, f64, &StoredStep) -> f64,
    ) -> (Maximum, usize) {
        let mut list = self.tracks[k].candidates.clone();
        list.sort_by(|a, b| {
            b.rank
                .total_cmp(&a.rank)
                .then(a.sample.t.total_cmp(&b.sample.t))
        });
        let mut best = Maximum {
            value: f64::NEG_INFINITY,
            t: f64::NAN,
        };
        let (mut rank_error, mut slot): (f64, usize) = (0.0, NONE);
        for (i, c) in list.iter().enumerate() {
            // A kink's rank is its sample, a lower bound of its sides.
            if i > 0 && !c.sample.kink && c.rank + 2.0 * rank_error < best.value {
                continue;
            }
            let refined = self.refine(k, c, evaluate);
            rank_error = rank_error.max((refined.value - c.rank).abs());
            if refined.value > best.value {
                best = refined;
                slot = self.slot_at(c, refined.t);
            }
        }
        (best, slot)
    }

    /// The time candidate `c`'s stored steps cover.
    fn covered(&self, c: &Candidate) -> (f64, f64) {
        let [earlier, later] = c.slots;
        let later = &self.pool.steps[later];
        let start = if earlier == NONE {
            later.t0()
        } else {
            self.pool.steps[earlier].t0()
        };
        (start, later.t1())
    }

    /// The stored step of candidate `c` that holds `t`.
    fn slot_at(&self, c: &Candidate, t: f64) -> usize {
        match c.slots {
            [earlier, later] if earlier != NONE && t < self.pool.steps[later].t0() => earlier,
            [_, later] => later,
        }
    }

    /// The maximum in one candidate's bracket, on each side of a kink.
    fn refine(
        &self,
        k: usize,
        c: &Candidate,
        evaluate: &mut dyn FnMut(usize, f64, &StoredStep) -> f64,
    ) -> Maximum {
        // Never outside the stored steps: a dense output extrapolated past
        // its step is no value of the solution.
        let covered = self.covered(c);
        let mut f = |t: f64| {
            let step = &self.pool.steps[self.slot_at(c, t)];
            evaluate(k, t.clamp(step.t0(), step.t1()), step)
        };
        let (t, v) = (c.sample.t, c.sample.v);
        let (lo, hi) = (c.lo.max(covered.0), c.hi.min(covered.1));
        let sides: &[(f64, f64)] = if c.sample.kink {
            &[(lo, t), (t, hi)]
        } else {
            &[(lo, hi)]
        };
        let mut best = Maximum { value: v, t };
        for (side, &(lo, hi)) in sides.iter().enumerate() {
            let (start, start_value, ends) = if c.sample.kink {
                // The kink's own sample and the bracket's end are known: a
                // midpoint makes three for a parabolic start.
                let start = 0.5 * (lo + hi);
                let ends = if side == 0 {
                    [c.ends[0], Some(v)]
                } else {
                    [Some(v), c.ends[1]]
                };
                (start, f(start), ends)
            } else {
                (t, v, c.ends)
            };
            let known = [
                ends[0].map(|f_lo| (lo, f_lo)),
                ends[1].map(|f_hi| (hi, f_hi)),
            ];
            if c.sample.kink
                && rises_to(known, (start, start_value), if side == 0 { hi } else { lo })
            {
                // Smooth between samples and rising all the way to the
                // kink: the kink's own sample is the side's maximum.
                continue;
            }
            let (at, value) = brent_max(&mut f, (lo, hi), (start, start_value), known);
            if value > best.value {
                best = Maximum { value, t: at };
            }
        }
        best
    }
}

/// Whether the parabola through the two `known` ends and `mid` rises
/// monotonically to the end at `kink` (its vertex, if a maximum, lies at or
/// beyond it).
fn rises_to(known: [Option<(f64, f64)>; 2], (tm, fm): (f64, f64), kink: f64) -> bool {
    let [Some((t0, f0)), Some((t2, f2))] = known else {
        return false;
    };
    let d01 = (fm - f0) / (tm - t0);
    let d12 = (f2 - fm) / (t2 - tm);
    let curvature = (d12 - d01) / (t2 - t0);
    // f(t) = fm + s (t − tm) + c (t − tm)², with the slope s at tm.
    let slope = d01 + curvature * (tm - t0);
    let slope_at = |t: f64| slope + 2.0 * curvature * (t - tm);
    let toward = if kink >= t2 { 1.0 } else { -1.0 };
    let (from, to) = if toward > 0.0 { (t0, t2) } else { (t2, t0) };
    toward * slope_at(from) >= 0.0 && toward * slope_at(to) >= 0.0
}

/// The value at the vertex of the parabola through three samples, when the
/// middle one is a strict interior maximum of a smooth stretch; else the
/// middle sample.
fn vertex(left: Option<Sample>, middle: Sample, right: Option<Sample>) -> f64 {
    let (Some(l), Some(r), false) = (left, right, middle.kink) else {
        return middle.v;
    };
    let (t0, f0, t1, f1, t2, f2) = (l.t, l.v, middle.t, middle.v, r.t, r.v);
    if !(t0 < t1 && t1 < t2) {
        return f1;
    }
    let d01 = (f1 - f0) / (t1 - t0);
    let d12 = (f2 - f1) / (t2 - t1);
    let curvature = (d12 - d01) / (t2 - t0);
    if curvature.partial_cmp(&0.0) != Some(std::cmp::Ordering::Less) {
        return f1;
    }
    let slope = d01 + curvature * (t1 - t0);
    f1 - slope * slope / (4.0 * curvature)
}

/// The maximum of `f` on `[lo, hi]`, starting from `mid` with `f(mid) =
/// f_mid`: Brent's method (parabolic interpolation with golden-section
/// safeguards) on `−f`, to [`TIME_TOLERANCE`] of the bracket. Values `known`
/// at the bracket's ends start it with a parabolic step through the three
/// samples, as a sampled bracket has them. The sampled `f_mid` is kept when
/// nothing better is found.
pub fn brent_max(
    f: &mut impl FnMut(f64) -> f64,
    (lo, hi): (f64, f64),
    (mid, f_mid): (f64, f64),
    known: [Option<(f64, f64)>; 2],
) -> (f64, f64) {
    const GOLDEN: f64 = 0.381_966_011_250_105;
    let (mut a, mut b) = (lo, hi);
    if b.partial_cmp(&a) != Some(std::cmp::Ordering::Greater) {
        return (mid, f_mid);
    }
    let tol = TIME_TOLERANCE * (b - a);
    let (mut x, mut w, mut v) = (mid, mid, mid);
    let (mut fx, mut fw, mut fv) = (-f_mid, -f_mid, -f_mid);
    let (mut d, mut e) = (0.0_f64, 0.0_f64);
    if let [Some((t0, f0)), Some((t2, f2))] = known
        && t0 < mid
        && mid < t2
    {
        // The better end is the second-best point, the other the third.
        let ((tw, gw), (tv, gv)) = if f0 >= f2 {
            ((t0, f0), (t2, f2))
        } else {
            ((t2, f2), (t0, f0))
        };
        (w, fw, v, fv) = (tw, -gw, tv, -gv);
        e = b - a;
    }
    for _ in 0..100 {
        let m = 0.5 * (a + b);
        if (x - m).abs() <= 2.0 * tol - 0.5 * (b - a) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol {
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            } else {
                q = -q;
            }
            if p.abs() < (0.5 * q * e).abs() && p > q * (a - x) && p < q * (b - x) {
                e = d;
                d = p / q;
                let u = x + d;
                if u - a < 2.0 * tol || b - u < 2.0 * tol {
                    d = if x < m { tol } else { -tol };
                }
                golden = false;
            }
        }
        if golden {
            e = if x < m { b - x } else { a - x };
            d = GOLDEN * e;
        }
        let u = if d.abs() >= tol {
            x + d
        } else {
            x + tol.copysign(d)
        };
        let fu = -f(u);
        if fu <= fx {
            if u < x {
                b = x;
            } else {
                a = x;
            }
            (v, fv) = (w, fw);
            (w, fw) = (x, fx);
            (x, fx) = (u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                (v, fv) = (w, fw);
                (w, fw) = (u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    (x, -fx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brent_finds_the_maximum_of_a_smooth_bracket() {
        let mut f = |t: f64| (3.0 * t).sin();
        let peak = std::f64::consts::PI / 6.0;
        let (t, v) = brent_max(
            &mut f,
            (0.3, 0.7),
            (0.45, (3.0f64 * 0.45).sin()),
            [None, None],
        );
        assert!((t - peak).abs() < 1e-3 * 0.4, "{t}");
        assert!((v - 1.0).abs() < 1e-8, "{v}");
    }

    /// Started with the bracket's samples, the parabola takes it at once.
    #[test]
    fn brent_from_three_samples_starts_with_their_parabola() {
        let mut calls = 0;
        let mut f = |t: f64| {
            calls += 1;
            1.0 - (t - 0.41).powi(2)
        };
        let g = |t: f64| 1.0 - (t - 0.41f64).powi(2);
        let (t, v) = brent_max(
            &mut f,
            (0.3, 0.7),
            (0.5, g(0.5)),
            [Some((0.3, g(0.3))), Some((0.7, g(0.7)))],
        );
        assert!(
            (t - 0.41).abs() < 1e-6 && (v - 1.0).abs() < 1e-12,
            "{t} {v}"
        );
        assert!(calls <= 6, "{calls} evaluations");
    }

    #[test]
    fn a_maximum_at_the_bracket_end_is_approached() {
        let mut f = |t: f64| t;
        let (t, v) = brent_max(&mut f, (0.0, 1.0), (0.5, 0.5), [None, None]);
        assert!(t > 1.0 - 3e-4 && v > 1.0 - 3e-4, "{t} {v}");
    }
}
