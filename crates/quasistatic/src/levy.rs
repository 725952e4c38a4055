//! One harmonic of the Lévy series, solved exactly across the width.
//!
//! With `W = Σ w_m(y) sin(kx)`, `k = mπ/a`, eq. (10) of the seed splits into
//! one ordinary differential equation per harmonic. In `η = y/b`, with
//! `κ = kb`, `h = H/D_y`, `d = D_x/D_y` and a load of unit resultant in `η`,
//!
//! $$ u'''' - 2hκ^2 u'' + dκ^4 u = φ(η), \qquad
//!    φ = \frac{χ_{[c-w,\,c+w]}}{2w} \;\text{or}\; δ(η - c), $$
//!
//! with the free-edge conditions `u'' - s u = 0`, `u''' - q u' = 0` at
//! `η = ±1/2` (`s = (D_1/D_y)κ²`, `q = (2h - D_1/D_y)κ²`; see PHYSICS.md).
//!
//! The characteristic roots `r² = κ²(h ± sqrt(h² - d))` are written through
//!
//! $$ μ = κ\sqrt{(h + \sqrt d)/2}, \qquad ν^2 = κ^2 (h - \sqrt d)/2,
//!    \qquad r = μ ± ν, \qquad μ^2 - ν^2 = κ^2\sqrt d, $$
//!
//! so that distinct real roots (`ν² > 0`, `H² > D_x D_y`), repeated roots
//! (`ν = 0`) and complex roots (`ν² < 0`) are one formula, with
//! `C_ν(x) = cosh νx`, `1` or `cos |ν|x` and `S_ν(x) = sinh(νx)/ν`, `x` or
//! `sin(|ν|x)/|ν|`. Every function used is a combination of
//! `F(x) = e^{-μx} C_ν(x)` and `H(x) = e^{-μx} S_ν(x)` for `x >= 0`, which
//! decay away from where they are anchored and never overflow:
//!
//! - the infinite-strip Green's function
//!   `G(x) = (F + μH)(|x|) / (4μ · κ²√d)`, whose third derivative jumps by 1;
//! - the patch response `u_p = (1/2w) ∫ G(η - ξ) dξ` in closed form;
//! - four homogeneous solutions anchored at the two free edges,
//!   `F(1/2 - η)`, `H(1/2 - η)`, `F(η + 1/2)`, `H(η + 1/2)`, whose amplitudes
//!   a 4×4 system fixes from the edge conditions.
//!
//! Since `F' = -μF + ν²H` and `H' = F - μH`, derivatives and antiderivatives
//! are linear maps on the coefficient pair `(a, b)` of `aF + bH`.

use plate_modes::Plate;

/// A value and its first three derivatives in `η`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Derivatives {
    /// `u`.
    pub value: f64,
    /// `du/dη`.
    pub d1: f64,
    /// `d²u/dη²`.
    pub d2: f64,
    /// `d³u/dη³`.
    pub d3: f64,
}

impl Derivatives {
    fn add_scaled(&mut self, c: f64, o: [f64; 4]) {
        self.value += c * o[0];
        self.d1 += c * o[1];
        self.d2 += c * o[2];
        self.d3 += c * o[3];
    }
}

/// The rigidity ratios that enter the y-equation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ratios {
    /// `H/D_y`.
    pub h: f64,
    /// `D_x/D_y`.
    pub d: f64,
    /// `D_1/D_y`.
    pub d1: f64,
}

impl Ratios {
    /// The ratios of a plate.
    pub fn of(plate: &Plate) -> Self {
        Self {
            h: plate.h() / plate.dy(),
            d: plate.dx() / plate.dy(),
            d1: plate.d1() / plate.dy(),
        }
    }

    /// `μ/κ` and `ν²/κ²`.
    fn root_parameters(&self) -> (f64, f64) {
        let root_d = self.d.sqrt();
        (((self.h + root_d) / 2.0).sqrt(), (self.h - root_d) / 2.0)
    }

    /// `|Im ν|/κ`: the wavenumber per unit of `κ` of the oscillating
    /// (complex-root) solutions; zero when the roots are real.
    pub fn oscillation(&self) -> f64 {
        let (_, nu2) = self.root_parameters();
        if nu2 < 0.0 { (-nu2).sqrt() } else { 0.0 }
    }

    /// `(μ - Re ν)/κ`: the slowest decay rate of the homogeneous solutions per
    /// unit of `κ`. For real `ν` it is written without cancellation.
    pub fn slowest_decay(&self) -> f64 {
        let (mu, nu2) = self.root_parameters();
        if nu2 > 0.0 {
            // μ - ν = (μ² - ν²)/(μ + ν) = √d / (μ + ν)
            self.d.sqrt() / (mu + nu2.sqrt())
        } else {
            mu
        }
    }
}

/// The y-operator of one harmonic (or of any `κ`, for limits).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StripOperator {
    /// `κ = kb`.
    pub kappa: f64,
    mu: f64,
    nu2: f64,
    /// `μ² - ν² = κ²√d = r₁r₂`.
    rho2: f64,
    /// `s` of the moment condition.
    s: f64,
    /// `q` of the shear condition.
    q: f64,
}

/// `(F, H)` at `x >= 0`.
fn fh(op: &StripOperator, x: f64) -> (f64, f64) {
    let StripOperator { mu, nu2, .. } = *op;
    if nu2 > 0.0 {
        let nu = nu2.sqrt();
        let lead = (-(op.rho2 / (mu + nu)) * x).exp(); // e^{-(μ-ν)x}
        let fast = (-2.0 * nu * x).exp();
        let f = 0.5 * lead * (1.0 + fast);
        let h = if nu * x < 1e-300 {
            lead * x
        } else {
            0.5 * lead * (-(-2.0 * nu * x).exp_m1()) / nu
        };
        (f, h)
    } else if nu2 < 0.0 {
        let nu = (-nu2).sqrt();
        let e = (-mu * x).exp();
        let (sn, cs) = (nu * x).sin_cos();
        (e * cs, e * sn / nu)
    } else {
        let e = (-mu * x).exp();
        (e, e * x)
    }
}

/// Derivative map on the coefficients of `aF + bH`.
fn derive(op: &StripOperator, (a, b): (f64, f64)) -> (f64, f64) {
    (-op.mu * a + b, op.nu2 * a - op.mu * b)
}

/// Antiderivative map (the inverse of [`derive`]).
fn integrate(op: &StripOperator, (a, b): (f64, f64)) -> (f64, f64) {
    (
        (-op.mu * a - b) / op.rho2,
        (-op.nu2 * a - op.mu * b) / op.rho2,
    )
}

/// The coefficient pairs of a combination and of its first three derivatives.
fn ladder(op: &StripOperator, c0: (f64, f64)) -> [(f64, f64); 4] {
    let c1 = derive(op, c0);
    let c2 = derive(op, c1);
    let c3 = derive(op, c2);
    [c0, c1, c2, c3]
}

impl StripOperator {
    /// The operator of harmonic `m` of `plate`.
    pub fn harmonic(plate: &Plate, m: u32) -> Self {
        let kappa = f64::from(m) * std::f64::consts::PI * plate.width() / plate.span();
        Self::with_kappa(Ratios::of(plate), kappa)
    }

    /// The operator at any `κ > 0`.
    pub fn with_kappa(ratios: Ratios, kappa: f64) -> Self {
        let (mu_hat, nu2_hat) = ratios.root_parameters();
        let k2 = kappa * kappa;
        Self {
            kappa,
            mu: mu_hat * kappa,
            nu2: nu2_hat * k2,
            rho2: ratios.d.sqrt() * k2,
            s: ratios.d1 * k2,
            q: (2.0 * ratios.h - ratios.d1) * k2,
        }
    }

    /// `Σ_k c_k` of `(a, b)` at `x >= 0`, for each of the four derivative
    /// orders of [`ladder`].
    fn eval_ladder(&self, ladder: &[(f64, f64); 4], x: f64) -> [f64; 4] {
        let (f, h) = fh(self, x);
        ladder.map(|(a, b)| a * f + b * h)
    }

    /// The infinite-strip Green's function and its derivatives at `x`
    /// (any sign).
    fn green(&self, x: f64) -> [f64; 4] {
        let g0 = (1.0 / (4.0 * self.mu * self.rho2), 1.0 / (4.0 * self.rho2));
        let v = self.eval_ladder(&ladder(self, g0), x.abs());
        let sign = if x < 0.0 { -1.0 } else { 1.0 };
        [v[0], sign * v[1], v[2], sign * v[3]]
    }

    /// `∫_0^x G` (odd in `x`).
    fn green_integral(&self, x: f64) -> f64 {
        let g0 = (1.0 / (4.0 * self.mu * self.rho2), 1.0 / (4.0 * self.rho2));
        let (a, b) = integrate(self, g0);
        let (f, h) = fh(self, x.abs());
        let value = a * (f - 1.0) + b * h;
        if x < 0.0 { -value } else { value }
    }

    /// The infinite-strip response to the load `φ` centred on `c` with
    /// half-width `w` (`w = 0`: a line load `δ(η - c)`), at `η`.
    fn particular(&self, center: f64, half_width: f64, eta: f64) -> [f64; 4] {
        let x = eta - center;
        if half_width == 0.0 {
            return self.green(x);
        }
        let inv = 1.0 / (2.0 * half_width);
        let (hi, lo) = (x + half_width, x - half_width);
        let (g_hi, g_lo) = (self.green(hi), self.green(lo));
        [
            (self.green_integral(hi) - self.green_integral(lo)) * inv,
            (g_hi[0] - g_lo[0]) * inv,
            (g_hi[1] - g_lo[1]) * inv,
            (g_hi[2] - g_lo[2]) * inv,
        ]
    }

    /// The four homogeneous solutions and their derivatives in `η` at `η`.
    fn homogeneous(&self, eta: f64) -> [[f64; 4]; 4] {
        let ladders = [ladder(self, (1.0, 0.0)), ladder(self, (0.0, 1.0))];
        let right = 0.5 - eta; // d/dη = -d/dx
        let left = eta + 0.5; // d/dη = d/dx
        let r0 = self.eval_ladder(&ladders[0], right);
        let r1 = self.eval_ladder(&ladders[1], right);
        let flip = |v: [f64; 4]| [v[0], -v[1], v[2], -v[3]];
        [
            flip(r0),
            flip(r1),
            self.eval_ladder(&ladders[0], left),
            self.eval_ladder(&ladders[1], left),
        ]
    }

    /// Solves the strip for a load of unit resultant in `η` centred on
    /// `center` with half-width `half_width`, both in units of `b`.
    pub fn solve(&self, center: f64, half_width: f64) -> StripSolution {
        // Rows: moment and shear conditions at η = +1/2, then at η = -1/2.
        let mut matrix = [[0.0; 4]; 4];
        let mut rhs = [0.0; 4];
        for (edge_index, eta) in [0.5, -0.5].into_iter().enumerate() {
            let basis = self.homogeneous(eta);
            let load = self.particular(center, half_width, eta);
            let moment = |v: &[f64; 4]| v[2] - self.s * v[0];
            let shear = |v: &[f64; 4]| v[3] - self.q * v[1];
            for (j, b) in basis.iter().enumerate() {
                matrix[2 * edge_index][j] = moment(b);
                matrix[2 * edge_index + 1][j] = shear(b);
            }
            rhs[2 * edge_index] = -moment(&load);
            rhs[2 * edge_index + 1] = -shear(&load);
        }
        StripSolution {
            operator: *self,
            center,
            half_width,
            amplitudes: solve4(matrix, rhs),
        }
    }
}

/// Gaussian elimination with partial pivoting on a 4×4 system.
#[allow(clippy::needless_range_loop)] // row and column indices read as the algebra
fn solve4(mut a: [[f64; 4]; 4], mut b: [f64; 4]) -> [f64; 4] {
    for col in 0..4 {
        let pivot = (col..4)
            .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
            .unwrap_or(col);
        a.swap(col, pivot);
        b.swap(col, pivot);
        for row in col + 1..4 {
            let factor = a[row][col] / a[col][col];
            for k in col..4 {
                a[row][k] -= factor * a[col][k];
            }
            b[row] -= factor * b[col];
        }
    }
    let mut x = [0.0; 4];
    for row in (0..4).rev() {
        let mut v = b[row];
        for k in row + 1..4 {
            v -= a[row][k] * x[k];
        }
        x[row] = v / a[row][row];
    }
    x
}

/// The solution `u(η)` of one harmonic for one load position across the width.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StripSolution {
    operator: StripOperator,
    center: f64,
    half_width: f64,
    amplitudes: [f64; 4],
}

impl StripSolution {
    /// `u` and its derivatives at `η`, `|η| <= 1/2`.
    pub fn eval(&self, eta: f64) -> Derivatives {
        let mut out = Derivatives::default();
        out.add_scaled(
            1.0,
            self.operator.particular(self.center, self.half_width, eta),
        );
        for (c, b) in self.amplitudes.iter().zip(self.operator.homogeneous(eta)) {
            out.add_scaled(*c, b);
        }
        out
    }

    /// The operator this solves.
    pub fn operator(&self) -> &StripOperator {
        &self.operator
    }

    /// `s` and `q` of the edge conditions, for residual checks.
    pub fn edge_parameters(&self) -> (f64, f64) {
        (self.operator.s, self.operator.q)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// For any κ, however large: the line-load solution is finite, meets both
    /// free-edge conditions, and its third derivative jumps by the unit load
    /// across the load line (the defining property of the Green's function).
    #[test]
    fn strip_solution_holds_for_any_kappa() {
        let plates = [
            Plate::new(20.0, 10.0, 6.25e8, 6.25e6, 2.5e7, 0.0, 90.0).unwrap(),
            Plate::new(1.0, 1.0, 1.0, 1.0, 1.0, 0.3, 1.0).unwrap(),
            Plate::new(1.0, 1.5, 2.0, 1.0, 3.0, 0.2, 1.0).unwrap(),
        ];
        for plate in &plates {
            let ratios = Ratios::of(plate);
            for kappa in [0.3, 3.0, 300.0, 3e4, 3e6] {
                let op = StripOperator::with_kappa(ratios, kappa);
                let solution = op.solve(0.3, 0.0);
                let (s, q) = solution.edge_parameters();
                for eta in [0.5, -0.5] {
                    let u = solution.eval(eta);
                    assert!(u.value.is_finite() && u.d3.is_finite());
                    // Scale: the magnitudes of the particular and homogeneous
                    // parts whose sum the conditions cancel.
                    let mut parts = vec![op.particular(0.3, 0.0, eta)];
                    for (c, b) in solution.amplitudes.iter().zip(op.homogeneous(eta)) {
                        parts.push(b.map(|v| c * v));
                    }
                    let moment: f64 = parts.iter().map(|p| p[2].abs() + s * p[0].abs()).sum();
                    let shear: f64 = parts.iter().map(|p| p[3].abs() + q * p[1].abs()).sum();
                    assert!((u.d2 - s * u.value).abs() <= 1e-13 * moment, "κ = {kappa}");
                    assert!((u.d3 - q * u.d1).abs() <= 1e-13 * shear, "κ = {kappa}");
                }
                // Offsets well inside the layer of width 1/μ around the load.
                let delta = 1e-9 / kappa;
                let (above, below) = (solution.eval(0.3 + delta), solution.eval(0.3 - delta));
                assert!(
                    (above.d3 - below.d3 - 1.0).abs() <= 1e-6,
                    "κ = {kappa}: jump {}",
                    above.d3 - below.d3
                );
            }
        }
    }
}
