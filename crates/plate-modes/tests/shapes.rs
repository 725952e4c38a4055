//! Shapes: free-edge conditions, orthogonality, the y-equation, derivatives,
//! and the closed forms of `K_mn` and the patch average against quadrature.

mod common;

use common::{integrate, integrate_on, orthotropic_plate};
use plate_modes::{Mode, Plate, modes};
use proptest::prelude::*;

/// Largest `|∫ Y_i Y_j| / sqrt(∫ Y_i² ∫ Y_j²)` over distinct modes of one harmonic.
fn worst_overlap(list: &[Mode]) -> f64 {
    let norms: Vec<f64> = list
        .iter()
        .map(|mode| integrate(|y| mode.shape.eval(y).value.powi(2)))
        .collect();
    let mut worst = 0.0_f64;
    for i in 0..list.len() {
        for j in 0..i {
            let overlap = integrate(|y| list[i].shape.eval(y).value * list[j].shape.eval(y).value);
            worst = worst.max(overlap.abs() / (norms[i] * norms[j]).sqrt());
        }
    }
    worst
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn free_edge_conditions_hold(plate in orthotropic_plate(), m in 1_u32..=40) {
        for mode in modes(&plate, m, 10).unwrap() {
            let (moment, shear) = mode.shape.edge_residuals();
            prop_assert!(moment <= 1e-9 && shear <= 1e-9, "m = {m}: {mode:?} residuals {moment:e}, {shear:e}");
            // The edge at -b/2 mirrors +b/2 by parity, which the formula must honour.
            let (lo, hi) = (mode.shape.eval(-0.5), mode.shape.eval(0.5));
            let sign = if mode.parity == plate_modes::Parity::Symmetric { 1.0 } else { -1.0 };
            prop_assert!((lo.value - sign * hi.value).abs() <= 1e-12 * hi.value.abs());
            prop_assert!((lo.d3 + sign * hi.d3).abs() <= 1e-9 * (hi.d3.abs() + 1.0));
        }
    }

    #[test]
    fn shapes_of_one_harmonic_are_orthogonal(plate in orthotropic_plate(), m in 1_u32..=4) {
        let list = modes(&plate, m, 8).unwrap();
        let worst = worst_overlap(&list);
        prop_assert!(worst <= 1e-9, "worst normalised overlap {worst:e}");
    }

    #[test]
    fn k_and_patch_average_match_quadrature(
        plate in orthotropic_plate(),
        m in 1_u32..=4,
        center in -0.45_f64..0.45,
        half_width in 0.001_f64..0.05,
    ) {
        for mode in modes(&plate, m, 8).unwrap() {
            let k = 0.5 * integrate(|y| mode.shape.eval(y).value.powi(2));
            prop_assert!((mode.shape.k() - k).abs() <= 1e-11 * k, "K {} vs quadrature {k}", mode.shape.k());
            let (lo, hi) = (center - half_width, center + half_width);
            let average = integrate_on(lo, hi, |y| mode.shape.eval(y).value) / (hi - lo);
            let closed = mode.shape.patch_average(center, half_width).unwrap();
            let scale = integrate_on(lo, hi, |y| mode.shape.eval(y).value.abs()) / (hi - lo);
            prop_assert!((closed - average).abs() <= 1e-11 * scale, "patch {closed} vs quadrature {average}");
        }
    }
}

/// The three returned derivatives against central differences of the one
/// below them, and `Y''''` (by differencing `Y'''`) against the y-equation
/// `Y'''' = 2(H/Dy)κ² Y'' - ((Dx/Dy)κ⁴ - Ω) Y`.
#[test]
fn derivatives_and_y_equation_hold() {
    let plates = [
        Plate::new(1.0, 1.0, 1.0, 1.0, 1.0, 0.3, 1.0).unwrap(),
        Plate::new(20.0, 10.0, 6.25e8, 6.25e6, 2.5e7, 0.0, 90.0).unwrap(),
        Plate::new(1.0, 2.0, 0.01, 1.0, 0.01, 0.009, 1.0).unwrap(),
    ];
    let step = 1e-5;
    for plate in &plates {
        for m in [1, 3] {
            let harmonic = plate.harmonic(m).unwrap();
            for mode in modes(plate, m, 6).unwrap() {
                let omega_nd = harmonic.omega_nd(mode.beta_squared);
                for k in 0..=20 {
                    let eta = -0.45 + 0.045 * f64::from(k);
                    let at = |y: f64| mode.shape.eval(y);
                    let (p, c, q) = (at(eta + step), at(eta), at(eta - step));
                    let scale = 1.0 + c.value.abs() + c.d1.abs() + c.d2.abs() + c.d3.abs();
                    let fd1 = (p.value - q.value) / (2.0 * step);
                    let fd2 = (p.d1 - q.d1) / (2.0 * step);
                    let fd3 = (p.d2 - q.d2) / (2.0 * step);
                    let fd4 = (p.d3 - q.d3) / (2.0 * step);
                    let d4 =
                        harmonic.two_h_kappa2 * c.d2 - (harmonic.dx_kappa4 - omega_nd) * c.value;
                    let d4_scale =
                        scale + harmonic.two_h_kappa2 * c.d2.abs() + omega_nd * c.value.abs();
                    for (fd, exact, s) in [
                        (fd1, c.d1, scale),
                        (fd2, c.d2, scale),
                        (fd3, c.d3, scale),
                        (fd4, d4, d4_scale),
                    ] {
                        assert!(
                            (fd - exact).abs() <= 1e-6 * s,
                            "m = {m}, n = {}, η = {eta}: {fd} vs {exact}",
                            mode.n
                        );
                    }
                }
            }
        }
    }
}

/// Large harmonics and many modes: finite, ordered, on their edge conditions,
/// orthogonal, with the closed-form `K` equal to quadrature. Unscaled
/// `cosh(α/2)` would overflow here (α reaches about 1.8e4).
#[test]
fn large_harmonics_stay_finite_and_accurate() {
    let dx = 1000.0_f64;
    let plate = Plate::new(1.0, 2.0, dx, 1.0, 2.0 * dx.sqrt(), 0.3, 1.0).unwrap();
    let list = modes(&plate, 200, 50).unwrap();
    assert_eq!(list.len(), 50);
    assert!(list[0].alpha > 1e4, "α = {}", list[0].alpha);
    for pair in list.windows(2) {
        assert!(pair[0].lambda < pair[1].lambda);
    }
    for mode in &list {
        assert!(mode.lambda.is_finite() && mode.omega.is_finite() && mode.shape.k().is_finite());
        let (moment, shear) = mode.shape.edge_residuals();
        assert!(
            moment <= 1e-9 && shear <= 1e-9,
            "{mode:?}: {moment:e}, {shear:e}"
        );
        let k = 0.5 * integrate(|y| mode.shape.eval(y).value.powi(2));
        assert!(
            (mode.shape.k() - k).abs() <= 1e-10 * k,
            "n = {}: K {} vs {k}",
            mode.n,
            mode.shape.k()
        );
    }
    assert!(worst_overlap(&list[..12]) <= 1e-9);
}
