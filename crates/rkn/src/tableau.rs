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

/// The Runge-Kutta method `(A, b, c)` with embedded weights `b̂`, written as
/// a Nyström method for `q'' = f(t, q, q')`: applied to `q' = v, v' = f`, its
/// stages are `V_i = v + h Σ_j a_ij K_j` and `Q_i = q + h Σ_j a_ij V_j =
/// q + c_i h v + h² Σ_k (A²)_ik K_k`, so `ā = A²`, `a = A`, `b̄ = bA`,
/// `b = b` (Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.14, eq. 14.2).
/// The method keeps the order of the Runge-Kutta method it comes from.
#[allow(clippy::too_many_arguments)]
const fn nystrom_of_runge_kutta<const S: usize>(
    name: &'static str,
    order: u32,
    embedded_order: u32,
    c: [f64; S],
    a: [[f64; S]; S],
    b: [f64; S],
    b_hat: [f64; S],
    fsal: bool,
) -> Tableau<S> {
    let mut a_bar = [[0.0; S]; S];
    let mut i = 0;
    while i < S {
        a_bar[i] = times(&a[i], &a);
        i += 1;
    }
    Tableau {
        name,
        order,
        embedded_order,
        c,
        a_bar,
        a: Some(a),
        b_bar: times(&b, &a),
        b,
        b_bar_hat: times(&b_hat, &a),
        b_hat,
        fsal,
    }
}

/// The row vector `w A`.
const fn times<const S: usize>(w: &[f64; S], a: &[[f64; S]; S]) -> [f64; S] {
    let mut out = [0.0; S];
    let mut k = 0;
    while k < S {
        let mut sum = 0.0;
        let mut j = 0;
        while j < S {
            sum += w[j] * a[j][k];
            j += 1;
        }
        out[k] = sum;
        k += 1;
    }
    out
}

/// Dormand-Prince's fifth-order weights, also the last row of its `A`.
const DOPRI_B: [f64; 7] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
];

/// The Dormand-Prince pair RK5(4)7M (J. R. Dormand and P. J. Prince, "A
/// family of embedded Runge-Kutta formulae", *J. Comput. Appl. Math.* 6
/// (1980) 19-26; the coefficients as in Hairer, Nørsett & Wanner, *Solving
/// ODEs I*, Table II.5.2) in Nyström form ([`nystrom_of_runge_kutta`]): a
/// fifth-order method with an embedded fourth-order solution for damped
/// systems `q'' = f(t, q, q')`, which [`DEP_RKN64`] does not handle. Its last
/// stage is `f(t + h, q₁, v₁)`, positions and velocities both, so it is
/// first same as last for damped systems too.
pub const DOPRI54: Tableau<7> = nystrom_of_runge_kutta(
    "DOPRI5(4) as RKN",
    5,
    4,
    [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0],
    [
        [0.0; 7],
        [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0, 0.0],
        [
            19372.0 / 6561.0,
            -25360.0 / 2187.0,
            64448.0 / 6561.0,
            -212.0 / 729.0,
            0.0,
            0.0,
            0.0,
        ],
        [
            9017.0 / 3168.0,
            -355.0 / 33.0,
            46732.0 / 5247.0,
            49.0 / 176.0,
            -5103.0 / 18656.0,
            0.0,
            0.0,
        ],
        DOPRI_B,
    ],
    DOPRI_B,
    [
        5179.0 / 57600.0,
        0.0,
        7571.0 / 16695.0,
        393.0 / 640.0,
        -92097.0 / 339200.0,
        187.0 / 2100.0,
        1.0 / 40.0,
    ],
    true,
);
