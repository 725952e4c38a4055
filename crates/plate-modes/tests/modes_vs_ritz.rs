//! The exact roots against the independent Rayleigh-Ritz discretisation.

mod common;

use common::{isotropic_plate, orthotropic_plate};
use plate_modes::{Plate, modes, ritz};
use proptest::prelude::*;

const TOLERANCE: f64 = 1e-8;

/// Asserts that the first 8 modes of `m = 1..4` agree in `λ` and parity.
fn assert_agrees_with_ritz(plate: &Plate) -> Result<(), TestCaseError> {
    for m in 1..=4 {
        let exact = modes(plate, m, 8).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let degree = ritz::default_degree(plate, m, 8);
        let approx = ritz::ritz_modes(plate, m, 8, degree)
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!(exact.len(), 8);
        for (e, r) in exact.iter().zip(&approx) {
            let rel = (e.lambda - r.lambda).abs() / r.lambda;
            prop_assert!(
                rel <= TOLERANCE && e.parity == r.parity,
                "m = {}, n = {}: exact λ = {:.12e} ({:?}), Ritz λ = {:.12e} ({:?}), rel = {:.2e}, plate {:?}",
                m,
                e.n,
                e.lambda,
                e.parity,
                r.lambda,
                r.parity,
                rel,
                plate
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn isotropic_roots_match_ritz(plate in isotropic_plate()) {
        assert_agrees_with_ritz(&plate)?;
    }

    #[test]
    fn orthotropic_roots_match_ritz(plate in orthotropic_plate()) {
        assert_agrees_with_ritz(&plate)?;
    }
}

/// `H²` above, equal to and below `Dx Dy`, each with `D1 = 0` and `D1 > 0`.
/// With `D1 > 0` the lowest mode must lie on the hyperbolic branch (`β² < 0`),
/// below the beam frequency `λ = m⁴π⁴`.
#[test]
fn every_branch_matches_ritz() {
    let dx = 4.0_f64;
    let dy = 1.0_f64;
    for h_ratio in [2.0, 1.0, 0.1] {
        let h = h_ratio * (dx * dy).sqrt();
        for d1 in [0.0, 0.3 * dy.min(h)] {
            let plate = Plate::new(1.0, 1.0, dx, dy, h, d1, 1.0).unwrap();
            assert_agrees_with_ritz(&plate).unwrap();
            let first = modes(&plate, 1, 1).unwrap()[0];
            let beam = std::f64::consts::PI.powi(4);
            if d1 > 0.0 {
                assert!(
                    first.beta_squared < 0.0,
                    "H/sqrt(DxDy) = {h_ratio}: {first:?}"
                );
                assert!(first.lambda < beam);
            } else {
                assert_eq!(first.beta_squared, 0.0);
                assert!((first.lambda - beam).abs() <= 1e-14 * beam);
            }
        }
    }
}
