//! An independent check of the modes: a Rayleigh-Ritz discretisation of the
//! y-eigenproblem, solved with faer.
//!
//! The strain and kinetic energies of `W = Y(η) sin(kx)`, per unit of
//! `a D_y / (4 b³)`, give the generalised eigenproblem `K c = Ω M c` with
//!
//! $$ K(u, v) = ∫ \Big[u''v'' - s (u v'' + u'' v) + 2(H - D_1)\tfrac{κ^2}{D_y} u'v'
//!              + \tfrac{D_x}{D_y} κ^4 u v\Big] dη, \qquad M(u, v) = ∫ u v \, dη, $$
//!
//! over `η ∈ [-1/2, 1/2]`, where `4 D_xy = 2 (H - D_1)`. The free edges are
//! natural boundary conditions, so the trial space is all polynomials up to a
//! degree: `1` or `η`, and functions whose second derivatives are orthonormal
//! Legendre polynomials, `ψ_j'' = sqrt(2j+1) P_j(2η)`. The `u''v''` block is
//! then the identity, which keeps `K` well conditioned. Parities are solved
//! separately. With the Cholesky factor `K = L Lᵀ`, the eigenvalues of
//! `L⁻¹ M L⁻ᵀ` are `1/Ω`; the largest give the lowest modes to a relative error
//! near `ε Ω_n / Ω_1`.
//!
//! This shares nothing with the root finder but [`Plate::harmonic`]'s
//! nondimensional coefficients.

use crate::{ModeError, Parity, Plate};
use faer::{Mat, Side};

/// A mode from the discretisation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RitzMode {
    /// Symmetry about the centre line.
    pub parity: Parity,
    /// `λ = ρ p² a⁴ / D_x`.
    pub lambda: f64,
}

/// Basis size used by [`ritz_modes`]: the polynomial degree must resolve the
/// edge layer `cosh(αη)` with `α² ≈ 2 (H/D_y) κ² + β²`, and the oscillation of
/// the `count`-th mode.
pub fn default_degree(plate: &Plate, m: u32, count: usize) -> usize {
    let harmonic = match plate.harmonic(m) {
        Ok(h) => h,
        Err(_) => return 0,
    };
    let beta = std::f64::consts::PI * (count as f64 + 1.0);
    let alpha = (harmonic.two_h_kappa2 + beta * beta).sqrt();
    ((1.2 * alpha).ceil().min(1e6) as usize + 2 * count + 40).min(MAX_DEGREE)
}

/// The largest polynomial degree [`default_degree`] proposes.
pub const MAX_DEGREE: usize = 1200;

/// Gauss-Legendre nodes and weights on `[-1, 1]` (Newton's method on `P_n`
/// from the Tricomi initial guesses).
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut nodes = vec![0.0; n];
    let mut weights = vec![0.0; n];
    let nf = n as f64;
    for i in 0..n.div_ceil(2) {
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (nf + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            let (p, d) = legendre_and_derivative(n, x);
            dp = d;
            let dx = p / d;
            x -= dx;
            if dx.abs() <= 1e-16 {
                let (_, d) = legendre_and_derivative(n, x);
                dp = d;
                break;
            }
        }
        let w = 2.0 / ((1.0 - x * x) * dp * dp);
        nodes[i] = -x;
        nodes[n - 1 - i] = x;
        weights[i] = w;
        weights[n - 1 - i] = w;
    }
    (nodes, weights)
}

fn legendre_and_derivative(n: usize, x: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, x);
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 1..n {
        let kf = k as f64;
        let p2 = ((2.0 * kf + 1.0) * x * p1 - kf * p0) / (kf + 1.0);
        p0 = p1;
        p1 = p2;
    }
    let d = n as f64 * (x * p1 - p0) / (x * x - 1.0);
    (p1, d)
}

/// `P_0 .. P_{len-1}` at `x`.
fn legendre_values(x: f64, len: usize) -> Vec<f64> {
    let mut p = vec![0.0; len];
    p[0] = 1.0;
    if len > 1 {
        p[1] = x;
    }
    for k in 1..len.saturating_sub(1) {
        let kf = k as f64;
        p[k + 1] = ((2.0 * kf + 1.0) * x * p[k] - kf * p[k - 1]) / (kf + 1.0);
    }
    p
}

/// Values `(ψ, ψ', ψ'')` in η of one trial function at one node.
type Trial = (f64, f64, f64);

/// The trial functions of one parity at `x = 2η`, for `j` up to `degree - 2`.
fn trial_functions(parity: Parity, x: f64, p: &[f64], p0: &[f64], degree: usize) -> Vec<Trial> {
    // G_j(x) = ∫_0^x P_j.
    let g = |j: usize| -> f64 {
        if j == 0 {
            x
        } else {
            (p[j + 1] - p[j - 1] - (p0[j + 1] - p0[j - 1])) / (2 * j + 1) as f64
        }
    };
    let mut out = Vec::with_capacity(degree / 2 + 2);
    match parity {
        Parity::Symmetric => out.push((1.0, 0.0, 0.0)),
        Parity::Antisymmetric => out.push((0.5 * x, 1.0, 0.0)),
    }
    let first = match parity {
        Parity::Symmetric => 0,
        Parity::Antisymmetric => 1,
    };
    for j in (first..=degree - 2).step_by(2) {
        let norm = ((2 * j + 1) as f64).sqrt();
        // ∫_0^x G_j.
        let gg = if j == 0 {
            0.5 * x * x
        } else {
            let c = (p0[j + 1] - p0[j - 1]) / (2 * j + 1) as f64;
            (g(j + 1) - g(j - 1)) / (2 * j + 1) as f64 - x * c
        };
        out.push((0.25 * norm * gg, 0.5 * norm * g(j), norm * p[j]));
    }
    out
}

/// The lowest `count` modes of harmonic `m` by Rayleigh-Ritz with polynomials
/// up to `degree` (see [`default_degree`]), ordered by frequency.
pub fn ritz_modes(
    plate: &Plate,
    m: u32,
    count: usize,
    degree: usize,
) -> Result<Vec<RitzMode>, ModeError> {
    let mut all = Vec::with_capacity(2 * count);
    for parity in [Parity::Symmetric, Parity::Antisymmetric] {
        all.extend(
            ritz_spectrum(plate, m, parity, count, degree)?
                .into_iter()
                .map(|lambda| RitzMode { parity, lambda }),
        );
    }
    all.sort_by(|a, b| a.lambda.total_cmp(&b.lambda));
    all.truncate(count);
    Ok(all)
}

/// The lowest `count` values of `λ` of one parity of harmonic `m`, ascending.
pub fn ritz_spectrum(
    plate: &Plate,
    m: u32,
    parity: Parity,
    count: usize,
    degree: usize,
) -> Result<Vec<f64>, ModeError> {
    let harmonic = plate.harmonic(m)?;
    let degree = degree.max(4);
    let nodes_count = degree + 4;
    let (nodes, weights) = gauss_legendre(nodes_count);
    let p0 = legendre_values(0.0, degree + 2);
    let twist = harmonic.two_h_kappa2 - 2.0 * harmonic.s;
    let table: Vec<Vec<Trial>> = nodes
        .iter()
        .map(|&x| trial_functions(parity, x, &legendre_values(x, degree + 2), &p0, degree))
        .collect();
    let size = table[0].len();
    let mut stiffness = Mat::<f64>::zeros(size, size);
    let mut mass = Mat::<f64>::zeros(size, size);
    for (row, &w) in table.iter().zip(&weights) {
        let w = 0.5 * w; // dη = dx/2
        for a in 0..size {
            let (ua, da, sa) = row[a];
            for b in 0..=a {
                let (ub, db, sb) = row[b];
                let k = sa * sb - harmonic.s * (ua * sb + sa * ub)
                    + twist * da * db
                    + harmonic.dx_kappa4 * ua * ub;
                stiffness[(a, b)] += w * k;
                mass[(a, b)] += w * ua * ub;
            }
        }
    }
    for a in 0..size {
        for b in 0..a {
            stiffness[(b, a)] = stiffness[(a, b)];
            mass[(b, a)] = mass[(a, b)];
        }
    }
    let llt = stiffness
        .llt(Side::Lower)
        .map_err(|_| ModeError::RitzFailed {
            m,
            reason: "stiffness matrix is not positive definite",
        })?;
    let l = llt.L();
    // X = L⁻¹ M, then C = L⁻¹ Xᵀ = L⁻¹ M L⁻ᵀ.
    let forward = |rhs: &Mat<f64>| -> Mat<f64> {
        let mut x = rhs.clone();
        for col in 0..size {
            for i in 0..size {
                let mut v = x[(i, col)];
                for k in 0..i {
                    v -= l[(i, k)] * x[(k, col)];
                }
                x[(i, col)] = v / l[(i, i)];
            }
        }
        x
    };
    let x = forward(&mass);
    let xt = x.transpose().to_owned();
    let mut c = forward(&xt);
    for a in 0..size {
        for b in 0..a {
            let avg = 0.5 * (c[(a, b)] + c[(b, a)]);
            c[(a, b)] = avg;
            c[(b, a)] = avg;
        }
    }
    let mu = c
        .self_adjoint_eigenvalues(Side::Lower)
        .map_err(|_| ModeError::RitzFailed {
            m,
            reason: "eigenvalue iteration did not converge",
        })?;
    Ok(mu
        .iter()
        .rev()
        .take(count)
        .map(|&mu| harmonic.lambda_from_omega_nd(1.0 / mu))
        .collect())
}
