//! ISO 8608 road classes and the displacement PSD.
//!
//! $$ G_d(n) = G_d(n_0)\,(n/n_0)^{-w}, \qquad n_0 = 0.1 \text{ cycles/m}, $$
//!
//! one-sided, in m³ (m² per cycle/m), with `w` the waviness (2 in the
//! standard). Class A to H place `G_d(n₀)` at the geometric mean of limits
//! that double twice per class: 16, 64, 256, ... 262144 × 10⁻⁶ m³ (ISO
//! 8608:2016, Table 1; M. Agostinacchio, D. Ciampa and S. Olita, "The
//! vibrations induced by surface irregularities in road pavements - a
//! Matlab approach", *Eur. Transp. Res. Rev.* 6 (2014) 267-275, Table 1).
//! VBI-2D's `B21_ISO_Profile.m` uses the arithmetic midpoint instead (class
//! A at 2·10⁻⁵); bridgedyn uses the geometric mean.
//!
//! The variance over a band is `∫ G_d dn`:
//! `G_d(n₀) n₀^w (n₂^{1−w} − n₁^{1−w})/(1 − w)`, or `G_d(n₀) n₀ ln(n₂/n₁)`
//! at `w = 1`.

use crate::RoadError;

/// The reference spatial frequency `n₀`, cycles/m.
pub const N0: f64 = 0.1;

/// An ISO 8608 class.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Class {
    /// Very good.
    A,
    /// Good.
    B,
    /// Average.
    C,
    /// Poor.
    D,
    /// Very poor.
    E,
    /// F.
    F,
    /// G.
    G,
    /// H.
    H,
}

impl Class {
    /// Every class, best first.
    pub const ALL: [Class; 8] = [
        Class::A,
        Class::B,
        Class::C,
        Class::D,
        Class::E,
        Class::F,
        Class::G,
        Class::H,
    ];

    /// The class named by its capital letter, `A` to `H`, as ISO 8608
    /// names them (a lower-case letter is not a class).
    pub fn parse(text: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.letter() == text)
    }

    /// Its letter.
    pub fn letter(&self) -> &'static str {
        ["A", "B", "C", "D", "E", "F", "G", "H"][*self as usize]
    }

    /// `G_d(n₀)` at the geometric mean of the class's limits, m³:
    /// `16·10⁻⁶ × 4^k` for the k-th class from A.
    pub fn gd_n0(&self) -> f64 {
        16e-6 * 4f64.powi(*self as i32)
    }

    /// The class whose limits hold `gd_n0` (its lower limit included):
    /// below B's lower limit 32·10⁻⁶ it is A, above G's upper it is H.
    pub fn holding(gd_n0: f64) -> Self {
        let mut class = Class::A;
        for c in Class::ALL {
            if gd_n0 >= 0.5 * c.gd_n0() {
                class = c;
            }
        }
        class
    }
}

/// The displacement PSD.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Psd {
    /// `G_d(n₀)`, m³.
    pub gd_n0: f64,
    /// `w`.
    pub waviness: f64,
}

impl Psd {
    /// A checked PSD: `G_d(n₀) > 0` and `0 < w <= 5`.
    pub fn new(gd_n0: f64, waviness: f64) -> Result<Self, RoadError> {
        if !(gd_n0.is_finite() && gd_n0 > 0.0) {
            return Err(RoadError::Parameter {
                key: "road.psd",
                value: gd_n0.to_string(),
                reason: "G_d(n0) must be a positive number of m^3".into(),
            });
        }
        if !(waviness > 0.0 && waviness <= 5.0) {
            return Err(RoadError::Parameter {
                key: "road.waviness",
                value: waviness.to_string(),
                reason: "the waviness w must be in (0, 5]".into(),
            });
        }
        Ok(Self { gd_n0, waviness })
    }

    /// `G_d(n)`, m³.
    pub fn at(&self, n: f64) -> f64 {
        self.gd_n0 * (n / N0).powf(-self.waviness)
    }

    /// `∫_{n₁}^{n₂} G_d(n) dn`, m²: the profile's variance over the band.
    pub fn band_variance(&self, n1: f64, n2: f64) -> f64 {
        let w = self.waviness;
        if (w - 1.0).abs() < 1e-12 {
            return self.gd_n0 * N0 * (n2 / n1).ln();
        }
        self.gd_n0 * N0.powf(w) * (n2.powf(1.0 - w) - n1.powf(1.0 - w)) / (1.0 - w)
    }
}
