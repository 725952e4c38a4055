//! Closed-form sums that carry the slowly converging part of the Lévy series.
//!
//! Far from every edge the strip response of harmonic `m` tends to that of a
//! beam strip, `u_m → c / (d κ_m⁴)` (and likewise for moments, `∝ 1/κ_m²`),
//! with the corrections decaying like `e^{-γ κ_m}`. Subtracting `c/m^p` times
//! the load's x-factor from every term and adding back its sum in closed form
//! leaves an exponentially convergent series (Kummer's transformation). With
//! `θ₀ = πx₀/a`, `θ = πx/a`, `ε = πe/a`,
//!
//! $$ \sum_m \frac{\sin mθ_0 \sin mθ\, \mathrm{sinc}\, mε}{m^p} =
//!    \frac{1}{4ε}\big[S_{p+1}(ε + θ_0 - θ) + S_{p+1}(ε - θ_0 + θ)
//!    - S_{p+1}(ε + θ_0 + θ) - S_{p+1}(ε - θ_0 - θ)\big], $$
//!
//! with the Clausen-type sums `S_3(φ) = Σ sin mφ / m³` and
//! `S_5(φ) = Σ sin mφ / m⁵`, polynomials on `[0, 2π]` (Bernoulli polynomials;
//! Abramowitz & Stegun 23.1.18, or Gradshteyn & Ryzhik 1.443). For a point
//! load (`ε = 0`) the sum is `½[C_p(θ₀ - θ) - C_p(θ₀ + θ)]` with
//! `C_p(φ) = Σ cos mφ / m^p`.

use std::f64::consts::PI;

/// `φ` reduced to `[0, 2π)`. The arguments used here lie within a few
/// periods, so a loop of additions is cheaper than a floating-point remainder.
fn reduce(phi: f64) -> f64 {
    const TAU: f64 = 2.0 * PI;
    if !phi.is_finite() {
        return f64::NAN;
    }
    if (0.0..TAU).contains(&phi) {
        return phi;
    }
    if phi.abs() > 64.0 * TAU {
        return phi.rem_euclid(TAU);
    }
    let mut t = phi;
    while t < 0.0 {
        t += TAU;
    }
    while t >= TAU {
        t -= TAU;
    }
    t
}

/// `Σ_{m>=1} sin(mφ)/m³ = π²φ/6 - πφ²/4 + φ³/12` on `[0, 2π]`.
pub fn sine_sum_3(phi: f64) -> f64 {
    let t = reduce(phi);
    t * (PI * PI / 6.0 + t * (-PI / 4.0 + t / 12.0))
}

/// `Σ_{m>=1} sin(mφ)/m⁵ = π⁴φ/90 - π²φ³/36 + πφ⁴/48 - φ⁵/240` on `[0, 2π]`.
pub fn sine_sum_5(phi: f64) -> f64 {
    let t = reduce(phi);
    let t2 = t * t;
    t * (PI.powi(4) / 90.0 + t2 * (-PI * PI / 36.0 + t * (PI / 48.0 - t / 240.0)))
}

/// `Σ_{m>=1} cos(mφ)/m² = π²/6 - πφ/2 + φ²/4` on `[0, 2π]`.
pub fn cosine_sum_2(phi: f64) -> f64 {
    let t = reduce(phi);
    PI * PI / 6.0 + t * (-PI / 2.0 + t / 4.0)
}

/// `Σ_{m>=1} cos(mφ)/m⁴ = π⁴/90 - π²φ²/12 + πφ³/12 - φ⁴/48` on `[0, 2π]`.
pub fn cosine_sum_4(phi: f64) -> f64 {
    let t = reduce(phi);
    PI.powi(4) / 90.0 + t * t * (-PI * PI / 12.0 + t * (PI / 12.0 - t / 48.0))
}

/// Below this `ε` the patch is summed as a point load; the relative error is
/// `O(ε²)`, under `1e-12`.
const POINT_LOAD_EPSILON: f64 = 1e-6;

/// `Σ_m sin(mθ₀) sin(mθ) sinc(mε) / m^p` for `p = 2` or `4`.
pub fn beam_strip_sum(p: u32, theta0: f64, theta: f64, epsilon: f64) -> f64 {
    if epsilon < POINT_LOAD_EPSILON {
        let c = if p == 2 { cosine_sum_2 } else { cosine_sum_4 };
        return 0.5 * (c(theta0 - theta) - c(theta0 + theta));
    }
    let s = if p == 2 { sine_sum_3 } else { sine_sum_5 };
    (s(epsilon + theta0 - theta) + s(epsilon - theta0 + theta)
        - s(epsilon + theta0 + theta)
        - s(epsilon - theta0 - theta))
        / (4.0 * epsilon)
}

/// `Σ_{m>=1} sin(mφ)/m = (π - φ)/2` on `(0, 2π)`, and 0 at `φ = 0`.
pub fn sine_sum_1(phi: f64) -> f64 {
    let t = reduce(phi);
    if t == 0.0 { 0.0 } else { 0.5 * (PI - t) }
}

/// `d/dθ₀` of [`beam_strip_sum`].
pub fn beam_strip_slope(p: u32, theta0: f64, theta: f64, epsilon: f64) -> f64 {
    if epsilon < POINT_LOAD_EPSILON {
        // d/dφ C₂ = -S₁ and d/dφ C₄ = -S₃.
        let s = if p == 2 { sine_sum_1 } else { sine_sum_3 };
        return 0.5 * (-s(theta0 - theta) + s(theta0 + theta));
    }
    // d/dφ S₃ = C₂ and d/dφ S₅ = C₄.
    let c = if p == 2 { cosine_sum_2 } else { cosine_sum_4 };
    (c(epsilon + theta0 - theta) - c(epsilon - theta0 + theta) - c(epsilon + theta0 + theta)
        + c(epsilon - theta0 - theta))
        / (4.0 * epsilon)
}

/// The load positions `θ₀ ∈ (0, π)` where an argument of [`beam_strip_sum`]
/// crosses a multiple of `2π`: between them the sum is a polynomial in `θ₀`
/// (of degree `p + 1`, or `p` for a point load).
pub fn beam_strip_breakpoints(theta: f64, epsilon: f64) -> Vec<f64> {
    let e = if epsilon < POINT_LOAD_EPSILON {
        0.0
    } else {
        epsilon
    };
    let mut out = Vec::new();
    for n in -2..=2 {
        let turn = 2.0 * PI * f64::from(n);
        for candidate in [
            turn - e + theta,
            e + theta - turn,
            turn - e - theta,
            e - theta - turn,
        ] {
            if candidate > 0.0 && candidate < PI {
                out.push(candidate);
            }
        }
    }
    out.sort_by(f64::total_cmp);
    out.dedup_by(|a, b| (*a - *b).abs() < 1e-14);
    out
}

/// A bound on `|d⁴/dθ₀⁴|` of [`beam_strip_sum`] between its breakpoints.
pub fn beam_strip_fourth_derivative_bound(p: u32, epsilon: f64) -> f64 {
    match (p, epsilon < POINT_LOAD_EPSILON) {
        // Piecewise cubic (S₃) or quadratic (C₂): exact under cubic Hermite.
        (2, _) => 0.0,
        // d⁴/dφ⁴ C₄ = -1/2 for each of two terms, halved.
        (_, true) => 0.5,
        // d⁴/dφ⁴ S₅ = S₁, |S₁| <= π/2, four terms over 4ε.
        (_, false) => PI / (2.0 * epsilon),
    }
}
