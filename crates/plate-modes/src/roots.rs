//! Bracketing and Brent's method.
//!
//! Brent's method follows R. P. Brent, *Algorithms for Minimization without
//! Derivatives* (1973), ch. 4, as argmin's `BrentRoot`
//! (`argmin/src/solver/brent/brentroot.rs`) implements it: inverse quadratic
//! interpolation guarded by bisection, on a bracket with a sign change.

/// Why a bracket did not yield a root.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum BracketError {
    /// `f(lo)` and `f(hi)` have the same sign.
    NoSignChange,
    /// The function returned a non-finite value.
    NotFinite,
}

/// The root of `f` in `[lo, hi]` to machine precision, given a sign change.
pub(crate) fn brent(
    f: &mut impl FnMut(f64) -> f64,
    lo: f64,
    hi: f64,
    f_lo: f64,
    f_hi: f64,
) -> Result<f64, BracketError> {
    let (mut a, mut b) = (lo, hi);
    let (mut fa, mut fb) = (f_lo, f_hi);
    if !(fa.is_finite() && fb.is_finite()) {
        return Err(BracketError::NotFinite);
    }
    if fa == 0.0 {
        return Ok(a);
    }
    if fb == 0.0 {
        return Ok(b);
    }
    if fa.signum() == fb.signum() {
        return Err(BracketError::NoSignChange);
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..200 {
        if fb.signum() == fc.signum() {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + f64::MIN_POSITIVE;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return Ok(b);
        }
        if e.abs() < tol || fa.abs() <= fb.abs() {
            d = m;
            e = m;
        } else {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qa = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qa * (qa - r) - (b - a) * (r - 1.0));
                q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b);
        if !fb.is_finite() {
            return Err(BracketError::NotFinite);
        }
    }
    Ok(b)
}

/// All roots of `f` in `[lo, hi)`, found by sampling `samples + 1` equally
/// spaced points and closing every sign change with [`brent`]. A sample at
/// which `f` is exactly zero counts as a root unless it is `hi` (which belongs
/// to the next interval). Where the sign of `f` at an end is known
/// (`end_signs`), it overrides the computed one.
pub(crate) fn roots_in(
    f: &mut impl FnMut(f64) -> f64,
    lo: f64,
    hi: f64,
    samples: usize,
    end_signs: (Option<f64>, Option<f64>),
) -> Result<Vec<f64>, (BracketError, f64, f64)> {
    let with_sign = |value: f64, sign: Option<f64>| match sign {
        Some(sign) => sign * value.abs().max(f64::MIN_POSITIVE),
        None => value,
    };
    let mut found = Vec::new();
    let step = (hi - lo) / samples as f64;
    let mut x0 = lo;
    let mut f0 = with_sign(f(x0), end_signs.0);
    for i in 1..=samples {
        let (x1, f1) = if i == samples {
            (hi, with_sign(f(hi), end_signs.1))
        } else {
            let x = lo + step * i as f64;
            (x, f(x))
        };
        if !(f0.is_finite() && f1.is_finite()) {
            return Err((BracketError::NotFinite, x0, x1));
        }
        if f0 == 0.0 {
            found.push(x0);
        } else if f1 != 0.0 && f0.signum() != f1.signum() {
            found.push(brent(f, x0, x1, f0, f1).map_err(|e| (e, x0, x1))?);
        }
        x0 = x1;
        f0 = f1;
    }
    Ok(found)
}
