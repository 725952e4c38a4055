//! Modes against closed forms and physical identities.

use plate_modes::{ModeError, Parity, Plate, modes};
use std::f64::consts::PI;

/// With `D1 = 0`, `Y = 1` and `β = 0` solve every harmonic exactly, with the
/// beam value `λ = m⁴π⁴` (Appendix, case 2).
#[test]
fn rigid_mode_when_d1_is_zero() {
    let plate = Plate::new(20.0, 10.0, 6.25e8, 6.25e6, 2.5e7, 0.0, 90.0).unwrap();
    for m in 1..=10_u32 {
        let first = modes(&plate, m, 3).unwrap()[0];
        let beam = (f64::from(m) * PI).powi(4);
        assert_eq!(first.parity, Parity::Symmetric);
        assert_eq!(first.beta_squared, 0.0);
        assert!((first.lambda - beam).abs() <= 4.0 * f64::EPSILON * beam);
        for k in 0..=10 {
            let y = first.shape.eval(-0.5 + 0.1 * f64::from(k));
            assert!((y.value - 1.0).abs() <= 1e-15 && y.d1 == 0.0 && y.d2 == 0.0);
        }
        // Beam theory: p = (mπ/a)² sqrt(EI/m') with EI = Dx b and m' = ρ b.
        let beam_p = (f64::from(m) * PI / 20.0).powi(2) * (6.25e8_f64 / 90.0).sqrt();
        assert!((first.omega - beam_p).abs() <= 1e-13 * beam_p);
    }
}

/// As `H → 0` with `D1 = 0` the plate strip becomes a free-free beam across
/// the width: the elastic modes satisfy `cos β cosh β = 1`, whose roots are
/// tabulated (e.g. Blevins, *Formulas for Natural Frequency and Mode Shape*,
/// Table 8-1: 4.73004074, 7.85320462, 10.9956078, 14.1371655, 17.2787597), and
/// the rigid rotation `Y = 2η` joins the rigid translation at `λ = m⁴π⁴`.
#[test]
fn free_free_beam_limit() {
    let tabulated = [
        4.730_040_744_862_704,
        7.853_204_624_095_838,
        10.995_607_838_001_67,
        14.137_165_491_257_46,
        17.278_759_657_399_48,
    ];
    let plate = Plate::new(1.0, 1.0, 1.0, 1.0, 1e-14, 0.0, 1.0).unwrap();
    let list = modes(&plate, 1, 7).unwrap();
    let beam = PI.powi(4);
    assert_eq!(list[1].parity, Parity::Antisymmetric);
    assert!(
        (list[1].lambda - beam).abs() <= 1e-10 * beam,
        "rotation mode {:?}",
        list[1]
    );
    let rotation = list[1].shape.eval(0.25);
    assert!(
        (rotation.value - 0.5).abs() <= 1e-6,
        "Y(1/4) = {}",
        rotation.value
    );
    for (mode, beta) in list[2..].iter().zip(tabulated) {
        assert!(
            (mode.beta() - beta).abs() <= 1e-9 * beta,
            "{} vs {beta}",
            mode.beta()
        );
        // The beam's own check: cos β cosh β = 1.
        assert!((mode.beta().cos() * mode.beta().cosh() - 1.0).abs() <= 1e-6 * mode.beta().cosh());
    }
}

/// Frequencies scale as `sqrt(Dx/ρ)/a²` when every ratio is kept: multiplying
/// all rigidities by 9 triples them, and quadrupling `ρ` halves them.
#[test]
fn frequencies_scale_with_rigidity_and_mass() {
    let base = Plate::new(5.0, 5.0, 2.0, 1.0, 1.2, 0.3, 3.0).unwrap();
    let stiff = Plate::new(5.0, 5.0, 18.0, 9.0, 10.8, 2.7, 3.0).unwrap();
    let heavy = Plate::new(5.0, 5.0, 2.0, 1.0, 1.2, 0.3, 12.0).unwrap();
    let larger = Plate::new(10.0, 10.0, 2.0, 1.0, 1.2, 0.3, 3.0).unwrap();
    for m in 1..=3 {
        let b = modes(&base, m, 6).unwrap();
        for ((s, h), l) in modes(&stiff, m, 6)
            .unwrap()
            .iter()
            .zip(modes(&heavy, m, 6).unwrap())
            .zip(modes(&larger, m, 6).unwrap())
        {
            let n = s.n as usize - 1;
            assert!((s.omega - 3.0 * b[n].omega).abs() <= 1e-12 * s.omega);
            assert!((h.omega - 0.5 * b[n].omega).abs() <= 1e-12 * h.omega);
            assert!((l.omega - 0.25 * b[n].omega).abs() <= 1e-12 * l.omega);
            assert!((s.lambda - b[n].lambda).abs() <= 1e-12 * s.lambda);
        }
    }
}

/// Symmetric and antisymmetric modes alternate in `β` (see `equation`), and
/// within one harmonic the numbering is by frequency.
#[test]
fn modes_are_numbered_by_frequency() {
    let plate = Plate::new(5.0, 5.0, 1.0, 1.0, 1.0, 0.3, 1.0).unwrap();
    let list = modes(&plate, 2, 12).unwrap();
    for (k, mode) in list.iter().enumerate() {
        assert_eq!(mode.n as usize, k + 1);
        assert_eq!(mode.m, 2);
    }
    for pair in list.windows(2) {
        assert!(pair[0].omega < pair[1].omega);
    }
    assert!(
        list.iter()
            .skip(2)
            .zip(list.iter().skip(3))
            .all(|(a, b)| a.parity != b.parity)
    );
}

/// The patch integral accepts a patch touching the edge (the paper's lane
/// 0.45 b with e = 0.05 b) and rejects one that leaves the deck.
#[test]
fn patch_must_stay_on_the_deck() {
    let plate = Plate::new(20.0, 10.0, 6.25e8, 6.25e6, 2.5e7, 0.0, 90.0).unwrap();
    let mode = modes(&plate, 1, 2).unwrap()[1];
    let touching = mode.shape.patch_average(0.45, 0.05).unwrap();
    assert!(touching.is_finite() && touching > 0.0);
    // 0.45 + 0.05 rounds above 0.5 in f64 arithmetic for some spellings.
    assert!(mode.shape.patch_average(0.45 + 1e-15, 0.05).is_ok());
    assert!(matches!(
        mode.shape.patch_average(0.46, 0.05),
        Err(ModeError::PatchOffDeck { .. })
    ));
    assert!(matches!(
        mode.shape.patch_average(0.0, -0.01),
        Err(ModeError::PatchOffDeck { .. })
    ));
    assert!(matches!(
        mode.shape.patch_average(f64::NAN, 0.01),
        Err(ModeError::PatchOffDeck { .. })
    ));
}

/// Unphysical plates are typed errors, not NaN frequencies.
#[test]
fn unphysical_plates_are_typed_errors() {
    let ok = |span, dx, h, d1, rho| Plate::new(span, 1.0, dx, 1.0, h, d1, rho);
    assert!(matches!(
        ok(0.0, 1.0, 1.0, 0.0, 1.0),
        Err(ModeError::NotPositive { name: "span", .. })
    ));
    assert!(matches!(
        ok(1.0, f64::NAN, 1.0, 0.0, 1.0),
        Err(ModeError::NotPositive { name: "dx", .. })
    ));
    assert!(matches!(
        ok(1.0, 1.0, 1.0, 0.0, -1.0),
        Err(ModeError::NotPositive { name: "rho", .. })
    ));
    assert!(matches!(
        ok(1.0, 1.0, 1.0, -0.1, 1.0),
        Err(ModeError::NegativeD1 { .. })
    ));
    assert!(matches!(
        ok(1.0, 1.0, 0.3, 0.3, 1.0),
        Err(ModeError::NoTorsionalRigidity { .. })
    ));
    assert!(matches!(
        ok(1.0, 0.01, 2.0, 0.2, 1.0),
        Err(ModeError::IndefiniteEnergy { .. })
    ));
    let plate = ok(1.0, 1.0, 1.0, 0.0, 1.0).unwrap();
    assert!(matches!(
        modes(&plate, 0, 3),
        Err(ModeError::InvalidHarmonic { m: 0 })
    ));
}

/// Regression: for very large `α` the rounding of `sin`, `cos` at `jπ/2`
/// times `(A - s)² ≈ 1e22` flipped the sign of the characteristic function at
/// a bracket end, and the first antisymmetric mode was dropped. Every interval
/// `β ∈ [(n-1)π, nπ]` holds exactly one root, parities alternate, and every
/// shape meets its edge conditions.
#[test]
fn huge_alpha_keeps_every_mode() {
    let plates = [
        Plate::new(0.05, 1.0, 1e4, 1.0, 500.0, 0.0, 1.0).unwrap(),
        Plate::new(0.005, 5.0, 6.25e6, 6.25e6, 6.25e6, 0.0, 60.0).unwrap(),
        Plate::new(0.1, 1.0, 1e4, 1.0, 2000.0, 0.0, 1.0).unwrap(),
    ];
    for plate in &plates {
        let list = modes(plate, 500, 6).unwrap();
        assert!(list[1].alpha > 8e5, "α = {}", list[1].alpha);
        for (k, mode) in list.iter().enumerate() {
            let expected = if k % 2 == 0 {
                Parity::Symmetric
            } else {
                Parity::Antisymmetric
            };
            assert_eq!(mode.parity, expected, "n = {}", mode.n);
            let beta = mode.beta();
            assert!(
                beta >= (k as f64 - 1.0) * PI - 1e-9 && beta <= k as f64 * PI + 1e-9,
                "n = {}: β = {beta}",
                mode.n
            );
            let (moment, shear) = mode.shape.edge_residuals();
            assert!(
                moment <= 1e-9 && shear <= 1e-9,
                "n = {}: {moment:e}, {shear:e}",
                mode.n
            );
        }
    }
}

/// Proportions beyond what floating point represents are typed errors, never
/// NaN or infinite frequencies; tiny but consistent rigidities are fine.
#[test]
fn extreme_scales_are_errors_or_exact() {
    assert!(matches!(
        Plate::new(1e308, 1.0, 1.0, 1.0, 1.0, 0.0, 1.0),
        Err(ModeError::OutOfScale { .. })
    ));
    assert!(matches!(
        Plate::new(1.0, 1e-300, 1.0, 1.0, 1.0, 0.0, 1.0),
        Err(ModeError::OutOfScale { .. })
    ));
    assert!(matches!(
        Plate::new(1.0, 1.0, 5e-324, 1.0, 1.0, 0.0, 1.0),
        Err(ModeError::OutOfScale { .. })
    ));
    assert!(matches!(
        Plate::new(1.0, 1e4, 1.0, 1.0, 1.0, 0.0, 1.0),
        Err(ModeError::OutOfScale { .. })
    ));
    // Rigidities of 1e-90 with ρ = 1e-90 have the frequencies of 1 and 1.
    let tiny = Plate::new(1.0, 1.0, 1e-90, 1e-90, 1e-90, 0.0, 1e-90).unwrap();
    let unit = Plate::new(1.0, 1.0, 1.0, 1.0, 1.0, 0.0, 1.0).unwrap();
    for (a, b) in modes(&tiny, 1, 4)
        .unwrap()
        .iter()
        .zip(modes(&unit, 1, 4).unwrap())
    {
        assert!((a.omega - b.omega).abs() <= 1e-12 * b.omega);
    }
}
