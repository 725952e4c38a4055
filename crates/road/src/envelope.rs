//! Tyre envelopment: the uniform moving average over the contact length
//! `ℓ`, centred on the wheel,
//!
//! $$ \bar r(x) = \frac{1}{ℓ} \int_{x-ℓ/2}^{x+ℓ/2} r(s)\, ds, $$
//!
//! as VBI-2D's `B20_MovAvg.m` (after S. Harris, E. J. OBrien and A.
//! González, *J. Sound Vib.* 302 (2007) 471-485; 0.24 m there). On a
//! harmonic `cos(2πnx + φ)` it is the gain `sinc(πnℓ) = sin(πnℓ)/(πnℓ)`,
//! with no phase shift; its slope is `(r(x + ℓ/2) − r(x − ℓ/2))/ℓ`.

/// `sin(πnℓ)/(πnℓ)`, the moving average's gain at `n` cycles/m.
pub fn gain(n: f64, length: f64) -> f64 {
    let u = std::f64::consts::PI * n * length;
    if u.abs() < 1e-8 {
        1.0 - u * u / 6.0
    } else {
        libm::sin(u) / u
    }
}

/// The moving average at `x` of a track whose elevation is `z` and whose
/// antiderivative is `integral`: `(I(x + ℓ/2) − I(x − ℓ/2))/ℓ`, or `z(x)`
/// at `ℓ = 0`.
pub fn average(x: f64, length: f64, z: impl Fn(f64) -> f64, integral: impl Fn(f64) -> f64) -> f64 {
    if length == 0.0 {
        return z(x);
    }
    (integral(x + 0.5 * length) - integral(x - 0.5 * length)) / length
}

/// Its slope: `(z(x + ℓ/2) − z(x − ℓ/2))/ℓ`, or `slope(x)` at `ℓ = 0`.
pub fn average_slope(
    x: f64,
    length: f64,
    z: impl Fn(f64) -> f64,
    slope: impl Fn(f64) -> f64,
) -> f64 {
    if length == 0.0 {
        return slope(x);
    }
    (z(x + 0.5 * length) - z(x - 0.5 * length)) / length
}
