//! The coherence of the two wheel tracks, after Löhe and Zehelein as
//! Project Chrono's `RandomSurfaceTerrain` uses it:
//!
//! $$ γ(Ω) = \big[1 + (Ω B^a / Ω_p)^w\big]^{-p}, $$
//!
//! with `Ω = 2πn` in rad/m, `B` the track width in m, `w` the PSD's
//! waviness and `(Ω_p, p, a)` per class: A (8.5, 3.5, 1), B (5.3, 2.2, 1),
//! C (3.0, 1.3, 1), D (1.6, 0.8, 1), E (0.8, 0.5, 1); from F on the tracks
//! are uncorrelated (K. Löhe and G. Zehelein, "Modellierung von
//! Fahrbahnunebenheiten", 2005, as in Chrono's
//! `src/chrono_vehicle/terrain/RandomSurfaceTerrain.cpp`, commit 0495c2e).
//!
//! `γ` is the coherency, the correlation of the two tracks' harmonics at
//! `Ω`: the right track is `Z_R = γ Z_L + sqrt(1 − γ²) Z_I` with `Z_I`
//! independent of `Z_L`, which keeps its PSD equal to the left's. (Chrono
//! blends the phases instead, which does not give that correlation.)

use crate::Class;

/// `(Ω_p, p, a)` of `class`, or `None` where its tracks are uncorrelated.
pub fn parameters(class: Class) -> Option<(f64, f64, f64)> {
    match class {
        Class::A => Some((8.5, 3.5, 1.0)),
        Class::B => Some((5.3, 2.2, 1.0)),
        Class::C => Some((3.0, 1.3, 1.0)),
        Class::D => Some((1.6, 0.8, 1.0)),
        Class::E => Some((0.8, 0.5, 1.0)),
        _ => None,
    }
}

/// `γ` at `n` cycles/m for tracks `track_width` apart on a road of
/// `class` and waviness `w`.
pub fn coherency(class: Class, waviness: f64, track_width: f64, n: f64) -> f64 {
    let Some((omega_p, p, a)) = parameters(class) else {
        return 0.0;
    };
    let omega = 2.0 * std::f64::consts::PI * n;
    (1.0 + (omega * track_width.powf(a) / omega_p).powf(waviness)).powf(-p)
}
