//! Method coefficients, as cited data.
//!
//! A Nyström method for `q'' = f(t, q, q')` with step `h` evaluates stages
//!
//! $$ K_i = f\Big(t + c_i h,\; q + c_i h v + h^2 \sum_j \bar a_{ij} K_j,\;
//!         v + h \sum_j a_{ij} K_j\Big) $$
//!
//! and advances `q₁ = q + h v + h² Σ b̄_i K_i`, `v₁ = v + h Σ b_i K_i`. A
//! method for `q'' = f(t, q)` needs no `a_ij`.

/// An explicit Nyström tableau with `S` stages, optionally with an embedded
/// lower-order solution for error control.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tableau<const S: usize> {
    /// Name, for reports.
    pub name: &'static str,
    /// Order of the solution that advances the step.
    pub order: u32,
    /// Order of the embedded solution (0 when there is none).
    pub embedded_order: u32,
    /// Nodes `c_i`.
    pub c: [f64; S],
    /// Position coefficients `ā_ij` (strictly lower triangular).
    pub a_bar: [[f64; S]; S],
    /// Velocity coefficients `a_ij`, for velocity-dependent systems (`None`
    /// when the method is for `q'' = f(t, q)` only).
    pub a: Option<[[f64; S]; S]>,
    /// Position weights `b̄_i`.
    pub b_bar: [f64; S],
    /// Velocity weights `b_i`.
    pub b: [f64; S],
    /// Embedded position weights.
    pub b_bar_hat: [f64; S],
    /// Embedded velocity weights.
    pub b_hat: [f64; S],
    /// Whether the last stage is `f(t + h, q₁, v₁)` (first same as last), so
    /// that it is also the first stage of the next step.
    pub fsal: bool,
}

/// The classical fourth-order Runge-Kutta-Nyström method, the paper's scheme
/// (e.g. E. Kreyszig, *Advanced Engineering Mathematics*, §21.3; Hairer,
/// Nørsett & Wanner, *Solving ODEs I*, §II.14). It handles `q'' = f(t, q, q')`.
pub const RKN4: Tableau<4> = Tableau {
    name: "RKN4",
    order: 4,
    embedded_order: 0,
    c: [0.0, 0.5, 0.5, 1.0],
    a_bar: [
        [0.0, 0.0, 0.0, 0.0],
        [1.0 / 8.0, 0.0, 0.0, 0.0],
        [1.0 / 8.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 0.5, 0.0],
    ],
    a: Some([
        [0.0, 0.0, 0.0, 0.0],
        [0.5, 0.0, 0.0, 0.0],
        [0.0, 0.5, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
    ]),
    b_bar: [1.0 / 6.0, 1.0 / 6.0, 1.0 / 6.0, 0.0],
    b: [1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0],
    b_bar_hat: [0.0; 4],
    b_hat: [0.0; 4],
    fsal: false,
};

/// RKN6(4)6FM of J. R. Dormand, M. E. A. El-Mikkawy and P. J. Prince,
/// "Families of Runge-Kutta-Nyström formulae", *IMA J. Numer. Anal.* 7
/// (1987) 235-250: a sixth-order method for `q'' = f(t, q)` with an embedded
/// fourth-order solution, six stages, first same as last. The coefficients
/// are those of the paper as tabulated by OrdinaryDiffEq.jl's `DPRKN6FM`;
/// `tests/order_conditions.rs` checks every order condition they must meet.
pub const DEP_RKN64: Tableau<6> = Tableau {
    name: "RKN6(4)6FM",
    order: 6,
    embedded_order: 4,
    c: [0.0, 1.0 / 10.0, 3.0 / 10.0, 7.0 / 10.0, 17.0 / 25.0, 1.0],
    a_bar: [
        [0.0; 6],
        [1.0 / 200.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [-1.0 / 2200.0, 1.0 / 22.0, 0.0, 0.0, 0.0, 0.0],
        [637.0 / 6600.0, -7.0 / 110.0, 7.0 / 33.0, 0.0, 0.0, 0.0],
        [
            225437.0 / 1968750.0,
            -30073.0 / 281250.0,
            65569.0 / 281250.0,
            -9367.0 / 984375.0,
            0.0,
            0.0,
        ],
        [
            151.0 / 2142.0,
            5.0 / 116.0,
            385.0 / 1368.0,
            55.0 / 168.0,
            -6250.0 / 28101.0,
            0.0,
        ],
    ],
    a: None,
    b_bar: [
        151.0 / 2142.0,
        5.0 / 116.0,
        385.0 / 1368.0,
        55.0 / 168.0,
        -6250.0 / 28101.0,
        0.0,
    ],
    b: [
        151.0 / 2142.0,
        25.0 / 522.0,
        275.0 / 684.0,
        275.0 / 252.0,
        -78125.0 / 112404.0,
        1.0 / 12.0,
    ],
    b_bar_hat: [
        1349.0 / 157500.0,
        7873.0 / 50000.0,
        192199.0 / 900000.0,
        521683.0 / 2100000.0,
        -16.0 / 125.0,
        0.0,
    ],
    b_hat: [
        1349.0 / 157500.0,
        7873.0 / 45000.0,
        27457.0 / 90000.0,
        521683.0 / 630000.0,
        -2.0 / 5.0,
        1.0 / 12.0,
    ],
    fsal: true,
};
