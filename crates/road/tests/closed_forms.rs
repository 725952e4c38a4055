//! The road's parts against independent facts: SplitMix64's published
//! vector, the FFT against a direct sum, the ISO table and band variance,
//! the features and their exact moving averages, the envelope's `sinc`.

use road::envelope::gain;
use road::random::SplitMix64;
use road::{Class, Feature, FeatureKind, Psd, SampledTrack, Side, Surface, Track, fft};
use std::f64::consts::PI;

/// Rosetta Code's "Pseudo-random numbers/Splitmix64" and Vigna's
/// `splitmix64.c`: the first five outputs from seed 1234567.
#[test]
fn splitmix64_gives_its_published_vector() {
    let mut r = SplitMix64::new(1234567);
    let got: Vec<u64> = (0..5).map(|_| r.next_u64()).collect();
    assert_eq!(
        got,
        [
            6457827717110365317,
            3203168211198807973,
            9817491932198370423,
            4593380528125082431,
            16408922859458223821
        ]
    );
}

/// The radix-2 transform against the direct sum `Σ_k c_k e^{2πi jk/N}`.
#[test]
fn fft_matches_the_direct_sum() {
    let mut r = SplitMix64::new(7);
    for n in [1usize, 2, 8, 64, 512] {
        let c: Vec<(f64, f64)> = (0..n)
            .map(|_| (r.next_unit() - 0.5, r.next_unit() - 0.5))
            .collect();
        let mut fast = c.clone();
        fft::inverse_in_place(&mut fast);
        for (j, got) in fast.iter().enumerate() {
            let (mut re, mut im) = (0.0, 0.0);
            for (k, &(a, b)) in c.iter().enumerate() {
                let angle = 2.0 * PI * (j * k % n) as f64 / n as f64;
                re += a * angle.cos() - b * angle.sin();
                im += a * angle.sin() + b * angle.cos();
            }
            assert!((got.0 - re).abs() < 1e-12 * n as f64, "N {n}, j {j}");
            assert!((got.1 - im).abs() < 1e-12 * n as f64, "N {n}, j {j}");
        }
    }
}

/// ISO 8608's geometric means, 16·10⁻⁶ m³ for A and four times more per
/// class; a value is held by the class whose limits (half and twice its
/// mean) contain it.
#[test]
fn iso_classes_are_the_table() {
    let table = [
        16.0, 64.0, 256.0, 1024.0, 4096.0, 16384.0, 65536.0, 262144.0,
    ];
    for (class, mean) in Class::ALL.iter().zip(table) {
        assert!((class.gd_n0() - mean * 1e-6).abs() < 1e-18);
        assert_eq!(Class::holding(mean * 1e-6), *class);
        assert_eq!(Class::parse(class.letter()), Some(*class));
        assert_eq!(Class::parse(&class.letter().to_lowercase()), None);
    }
    assert_eq!(Class::holding(31.9e-6), Class::A);
    assert_eq!(Class::holding(32e-6), Class::B);
    assert_eq!(Class::holding(1.0), Class::H);
    assert_eq!(Class::parse("I"), None);
}

/// `∫ G_d dn` in closed form against the midpoint rule on 200,000 cells,
/// for `w = 2`, `1` and `2.5`.
#[test]
fn band_variance_is_the_integral_of_the_psd() {
    for w in [2.0, 1.0, 2.5] {
        let psd = Psd::new(64e-6, w).unwrap();
        let (a, b) = (0.01, 4.0);
        let cells = 200_000;
        // In log n, where the PSD is smooth.
        let (la, lb) = (f64::ln(a), f64::ln(b));
        let h = (lb - la) / cells as f64;
        let sum: f64 = (0..cells)
            .map(|k| {
                let n = (la + (k as f64 + 0.5) * h).exp();
                psd.at(n) * n * h
            })
            .sum();
        let exact = psd.band_variance(a, b);
        assert!((sum - exact).abs() < 1e-8 * exact, "w {w}: {sum} {exact}");
    }
}

/// A sine sampled every millimetre, through the exact moving average of
/// its interpolant: the gain is `sinc(πnℓ)` to the interpolation's error.
#[test]
fn the_envelope_of_a_sine_has_the_sinc_gain() {
    let dx = 0.001;
    let length = 0.24;
    for n in [0.1, 0.5, 1.0, 2.0, 4.0, 1.0 / 0.24] {
        let x: Vec<f64> = (0..20_000).map(|k| k as f64 * dx).collect();
        let z: Vec<f64> = x.iter().map(|x| (2.0 * PI * n * x).sin()).collect();
        let track = SampledTrack::new(x, z).unwrap();
        let expected = gain(n, length);
        for x in [5.0, 7.3, 11.111] {
            let got = track.enveloped(x, length);
            let want = expected * (2.0 * PI * n * x).sin();
            assert!((got - want).abs() < 1e-4, "n {n}, x {x}: {got} {want}");
        }
    }
    assert!(
        gain(1.0 / 0.24, 0.24).abs() < 1e-15,
        "a wavelength of ℓ is averaged away"
    );
}

/// The features' values, and their moving averages at the kinks from the
/// definitions: a ramp's start averages `hℓ/(8L)`, a step is a ramp over
/// `ℓ`, and averaging keeps each feature's area (the bump's `hL/2`, the
/// joint's `−hL`), checked by quadrature of the enveloped elevation.
#[test]
fn features_and_their_envelopes_match_their_definitions() {
    let (p, l, h, e) = (8.33, 4.17, 0.01, 0.24);
    let ramp = Feature::new(FeatureKind::Ramp, p, l, h).unwrap();
    assert_eq!(ramp.at(p - 1.0), 0.0);
    assert!((ramp.at(p + l / 2.0) - h / 2.0).abs() < 1e-15);
    assert_eq!(ramp.at(p + 2.0 * l), h);
    assert!((ramp.enveloped(p, e) - h * e / (8.0 * l)).abs() < 1e-15);
    assert!((ramp.enveloped(p + 1.0, e) - ramp.at(p + 1.0)).abs() < 1e-15);
    assert!((ramp.enveloped_slope(p + 1.0, e) - h / l).abs() < 1e-12);
    let step = Feature::new(FeatureKind::Step, p, 0.0, -h).unwrap();
    assert!((step.enveloped(p, e) + h / 2.0).abs() < 1e-15);
    assert!((step.enveloped(p + e / 4.0, e) + 0.75 * h).abs() < 1e-15);
    assert!((step.enveloped_slope(p, e) + h / e).abs() < 1e-12);
    for (kind, area) in [
        (FeatureKind::CosineBump, h * l / 2.0),
        (FeatureKind::Joint, -h * l),
    ] {
        let f = Feature::new(kind, p, l, h).unwrap();
        let cells = 100_000;
        let (a, b) = (p - 1.0, p + l + 1.0);
        let dx = (b - a) / cells as f64;
        let sum: f64 = (0..cells)
            .map(|k| f.enveloped(a + (k as f64 + 0.5) * dx, e) * dx)
            .sum();
        assert!(
            (sum - area).abs() < 1e-6 * area.abs(),
            "{kind:?}: {sum} {area}"
        );
    }
    let bump = Feature::new(FeatureKind::CosineBump, p, l, h).unwrap();
    assert!((bump.at(p + l / 2.0) - h).abs() < 1e-15);
    assert!(Feature::new(FeatureKind::Ramp, p, 0.0, h).is_err());
    assert!(Feature::new(FeatureKind::Joint, p, 1.0, f64::NAN).is_err());
}

/// The natural spline through a sine's 1 cm samples, between the samples
/// and away from the ends: its value within `(κΔx)⁴/384`-order of the sine
/// and its slope continuous and close to the sine's.
#[test]
fn the_spline_of_a_sampled_sine_is_the_sine() {
    let dx = 0.01;
    for n in [0.5, 2.0, 4.0] {
        let kappa = 2.0 * PI * n;
        let z: Vec<f64> = (0..4000).map(|k| (kappa * k as f64 * dx).sin()).collect();
        let track = SampledTrack::spline(0.0, dx, z).unwrap();
        let (mut worst, mut worst_slope) = (0.0f64, 0.0f64);
        for k in 500..3500 {
            let x = (k as f64 + 0.37) * dx;
            worst = worst.max((track.at(x) - (kappa * x).sin()).abs());
            worst_slope =
                worst_slope.max((track.slope(x) - kappa * (kappa * x).cos()).abs() / kappa);
            // Continuous slope across a sample.
            let at = k as f64 * dx;
            let jump = track.slope(at + 1e-9) - track.slope(at - 1e-9);
            assert!(
                jump.abs() < 1e-5 * kappa,
                "n {n}: slope jumps {jump} at {at}"
            );
        }
        let bound = (kappa * dx).powi(4) / 384.0 * 5.0;
        assert!(worst < bound, "n {n}: {worst} against {bound}");
        assert!(
            worst_slope < 10.0 * bound / (kappa * dx),
            "n {n}: slope {worst_slope}"
        );
    }
}

/// The curvature the tyre sees, `Surface::curvature_within`, against the
/// closed forms of a cosine bump `z = h/2 (1 − cos k(x − p))`: bare,
/// `z'' = h k²/2 · cos k(x − p)`; under an envelope `L`, the moving
/// average's `z'' = (z'(x + L/2) − z'(x − L/2)) / L`; and at the bump's
/// start, each side's limit (`h k²/2` inside, 0 before it).
#[test]
fn the_curvature_is_the_bumps_second_derivative() {
    let (p, l, h) = (3.0, 0.5, 0.01);
    let k = 2.0 * PI / l;
    let bump = Feature::new(FeatureKind::CosineBump, p, l, h).unwrap();
    let slope = |x: f64| {
        if x > p && x < p + l {
            0.5 * h * k * (k * (x - p)).sin()
        } else {
            0.0
        }
    };
    let bare = Surface::new(Track::Flat, Track::Flat, vec![bump.clone()], 0.0);
    let envelope = 0.24;
    let enveloped = Surface::new(Track::Flat, Track::Flat, vec![bump], envelope);
    let scale = 0.5 * h * k * k;
    for x in [3.05, 3.13, 3.25, 3.31, 3.44] {
        let exact = 0.5 * h * k * k * (k * (x - p)).cos();
        for x_mid in [x + 0.01, x - 0.01] {
            let got = bare.curvature_within(Side::Left, x, x_mid);
            assert!(
                (got - exact).abs() < 1e-6 * scale,
                "bare at {x}: {got} against {exact}"
            );
        }
    }
    for x in [2.95, 3.1, 3.2, 3.3, 3.45, 3.55] {
        let exact = (slope(x + 0.5 * envelope) - slope(x - 0.5 * envelope)) / envelope;
        let got = enveloped.curvature_within(Side::Left, x, x + 0.001);
        assert!(
            (got - exact).abs() < 1e-6 * scale,
            "enveloped at {x}: {got} against {exact}"
        );
    }
    let inside = bare.curvature_within(Side::Left, p, p + 0.1);
    let before = bare.curvature_within(Side::Left, p, p - 0.1);
    assert!(
        (inside - scale).abs() < 1e-6 * scale,
        "{inside} against {scale}"
    );
    assert!(before.abs() < 1e-9 * scale, "{before}");
}
