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
