//! Shared test helpers: plate strategies and an independent quadrature.
#![allow(dead_code)]

use plate_modes::{Plate, ritz::gauss_legendre};
use proptest::prelude::*;

/// An isotropic plate `Dx = Dy = H = D`, `D1 = ν D`, with `ν ∈ {0, 0.3}` and
/// span/width from 0.5 to 4.
pub fn isotropic_plate() -> impl Strategy<Value = Plate> {
    (prop_oneof![Just(0.0), Just(0.3)], 0.5_f64..4.0).prop_map(|(nu, aspect)| {
        Plate::new(aspect, 1.0, 1.0, 1.0, 1.0, nu, 1.0).expect("isotropic plate is valid")
    })
}

/// A strongly orthotropic plate: `Dx/Dy` from 0.01 to 1000 (log-uniform),
/// `H/sqrt(Dx Dy)` from 0.1 to 2, and `D1` from 0 to `0.3 Dy`, held below `H`
/// and `sqrt(Dx Dy)` (with a 5% margin) so that the plate is physical. Half of
/// the cases have `D1 = 0`.
pub fn orthotropic_plate() -> impl Strategy<Value = Plate> {
    (
        -2.0_f64..3.0,
        0.1_f64..2.0,
        prop_oneof![Just(0.0), 0.0_f64..1.0],
        0.5_f64..4.0,
    )
        .prop_map(|(log_ratio, h_ratio, d1_fraction, aspect)| {
            let dy = 1.0;
            let dx = 10f64.powf(log_ratio);
            let root = (dx * dy).sqrt();
            let h = h_ratio * root;
            let d1 = d1_fraction * (0.3 * dy).min(0.95 * h).min(0.95 * root);
            Plate::new(aspect, 1.0, dx, dy, h, d1, 1.0).expect("orthotropic plate is valid")
        })
}

/// Panels on `[-1/2, 1/2]`: 64 equal ones, with the two end panels split
/// geometrically toward the edges, where the `cosh(αη)` layers live.
fn panels() -> Vec<(f64, f64)> {
    let mut edges = Vec::new();
    let width = 1.0 / 64.0;
    // Distances from the edge, graded by halves down to 1e-7.
    let mut graded = vec![0.0];
    let mut d = 1e-7;
    while d < width {
        graded.push(d);
        d *= 2.0;
    }
    graded.push(width);
    for k in 1..63 {
        let lo = -0.5 + width * k as f64;
        edges.push((lo, lo + width));
    }
    for w in graded.windows(2) {
        edges.push((0.5 - w[1], 0.5 - w[0]));
        edges.push((-0.5 + w[0], -0.5 + w[1]));
    }
    edges
}

/// `∫ f dη` over `[-1/2, 1/2]` by composite 24-point Gauss-Legendre on graded
/// panels.
pub fn integrate(f: impl Fn(f64) -> f64) -> f64 {
    let (nodes, weights) = gauss_legendre(24);
    integrate_panels(&panels(), &nodes, &weights, f)
}

/// `∫ f` over `[lo, hi]` by composite 24-point Gauss-Legendre on 32 panels.
pub fn integrate_on(lo: f64, hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    let (nodes, weights) = gauss_legendre(24);
    let w = (hi - lo) / 32.0;
    let p: Vec<(f64, f64)> = (0..32)
        .map(|k| (lo + w * k as f64, lo + w * (k + 1) as f64))
        .collect();
    integrate_panels(&p, &nodes, &weights, f)
}

fn integrate_panels(
    panels: &[(f64, f64)],
    nodes: &[f64],
    weights: &[f64],
    f: impl Fn(f64) -> f64,
) -> f64 {
    let mut sum = 0.0;
    for &(lo, hi) in panels {
        let half = 0.5 * (hi - lo);
        let mid = 0.5 * (hi + lo);
        for (x, w) in nodes.iter().zip(weights) {
            sum += half * w * f(mid + half * x);
        }
    }
    sum
}
