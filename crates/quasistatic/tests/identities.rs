//! The influence series against physical identities, closed forms and the
//! independent double modal series of `plate-modes`.

use plate_modes::{Plate, modes, ritz::gauss_legendre};
use quasistatic::levy::{Ratios, StripOperator};
use quasistatic::{
    InfluenceTable, Patch, Point, PointLines, Quantity, SeriesParams, asymptotic, influence_lines,
    static_extreme,
};
use std::f64::consts::PI;

mod common;
use common::lines;

/// Plates covering the three root regimes of the y-equation (`H²` above,
/// equal to and below `Dx Dy`), with and without `D1`.
fn plates() -> Vec<(&'static str, Plate)> {
    vec![
        common::beam_and_slab(),
        common::isotropic(),
        (
            "slab nu = 0 (repeated roots)",
            Plate::new(5.0, 5.0, 6.25e6, 6.25e6, 6.25e6, 0.0, 60.0).unwrap(),
        ),
        common::torsion_stiff(),
        (
            "soft-x orthotropic (distinct real roots)",
            Plate::new(1.0, 2.0, 0.01, 1.0, 0.05, 0.009, 1.0).unwrap(),
        ),
    ]
}

/// Maxwell-Betti: the deflection at A under a point load at B equals the
/// deflection at B under the same load at A.
#[test]
fn maxwell_betti_reciprocity() {
    let pairs = [
        ((0.3, 0.2), (0.62, -0.35)),
        ((0.5, 0.45), (0.2, -0.1)),
        ((0.15, -0.4), (0.8, 0.37)),
    ];
    for (name, plate) in plates() {
        for ((xa, ya), (xb, yb)) in pairs {
            let params = SeriesParams::default();
            let at_a = lines(&plate, yb, 0.0, &[Point { x: xa, y: ya }], &params)[0]
                .deflection
                .eval(xb);
            let at_b = lines(&plate, ya, 0.0, &[Point { x: xb, y: yb }], &params)[0]
                .deflection
                .eval(xa);
            let rel = (at_a - at_b).abs() / at_a.abs();
            assert!(
                rel <= 1e-10,
                "{name}: δ(A; B) = {at_a:e}, δ(B; A) = {at_b:e}, rel {rel:e}"
            );
        }
    }
}

/// Composite Gauss-Legendre nodes and weights over `[-1/2, 1/2]`, with panel
/// ends at the patch edges, where the integrand's fourth derivative jumps.
fn width_quadrature(lane: f64, w: f64, panels: usize) -> (Vec<f64>, Vec<f64>) {
    let (x, wt) = gauss_legendre(10);
    let mut breaks = vec![-0.5, lane - w, lane + w, 0.5];
    breaks.dedup_by(|a, b| (*a - *b).abs() < 1e-14);
    let (mut nodes, mut weights) = (Vec::new(), Vec::new());
    for seg in breaks.windows(2) {
        for p in 0..panels {
            let lo = seg[0] + (seg[1] - seg[0]) * p as f64 / panels as f64;
            let hi = seg[0] + (seg[1] - seg[0]) * (p + 1) as f64 / panels as f64;
            for (xi, wi) in x.iter().zip(&wt) {
                nodes.push(0.5 * (lo + hi) + 0.5 * (hi - lo) * xi);
                weights.push(0.5 * (hi - lo) * wi);
            }
        }
    }
    (nodes, weights)
}

/// Equilibrium of the midspan section: `∫ M_x(a/2, y) dy = P (a - e)/4`, the
/// beam moment under the patch, whatever the plate.
#[test]
fn moment_integral_equals_beam_moment() {
    let params = SeriesParams {
        tolerance: 1e-9,
        max_terms: 200_000,
    };
    for (name, plate) in plates() {
        let a_over_b = plate.span() / plate.width();
        for lane in [0.0, 0.3] {
            let e = 0.025;
            let w = e * a_over_b;
            if lane + w > 0.5 {
                continue;
            }
            let (etas, weights) = width_quadrature(lane, w, 6);
            let points: Vec<Point> = etas.iter().map(|&y| Point { x: 0.5, y }).collect();
            let all = lines(&plate, lane, e, &points, &params);
            // ∫ δ_M dy / a = (b/a) ∫ δ_M dη, against (1 - e/a)/4.
            let integral: f64 = all
                .iter()
                .zip(&weights)
                .map(|(l, wt)| wt * l.moment_x.eval(0.5))
                .sum::<f64>()
                / a_over_b;
            let beam = (1.0 - e) / 4.0;
            assert!(
                (integral - beam).abs() <= 1e-6 * beam,
                "{name}, lane {lane}: {integral} vs {beam}"
            );
        }
    }
}

/// Per harmonic, integrating the strip equation across the width with free
/// edges gives `∫ (dκ² u - (D1/Dy) u'') dη = 1/κ²` exactly; this checks both
/// edge conditions and the D1 term.
#[test]
fn each_harmonic_carries_the_beam_moment() {
    for (name, plate) in plates() {
        let ratios = Ratios::of(&plate);
        for m in [1, 2, 7, 30] {
            let op = StripOperator::harmonic(&plate, m);
            for (lane, w) in [(0.0, 0.05), (0.4, 0.1), (-0.2, 0.0)] {
                let solution = op.solve(lane, w);
                // Panels fine enough for the edge layers e^{-μ|η - edge|}, μ ≈ 125 at m = 30.
                let (etas, weights) = width_quadrature(lane, w, 60);
                let k2 = op.kappa * op.kappa;
                let integral: f64 = etas
                    .iter()
                    .zip(&weights)
                    .map(|(&y, wt)| {
                        let u = solution.eval(y);
                        wt * (ratios.d * k2 * u.value - ratios.d1 * u.d2)
                    })
                    .sum();
                assert!(
                    (integral * k2 - 1.0).abs() <= 1e-9,
                    "{name}, m = {m}, lane {lane}: κ² ∫ = {}",
                    integral * k2
                );
            }
        }
    }
}

/// `δ_D = (a/b) Σ_mn f_mn Y_mn(y) sin kx₀ sin kx / (K_mn λ_mn)`, the static
/// limit of the paper's eqs. (3)-(7), from `plate-modes` alone.
fn modal_deflection(
    plate: &Plate,
    lane: f64,
    e: f64,
    point: Point,
    x0: f64,
    harmonics: u32,
    per_harmonic: usize,
) -> f64 {
    let w = e * plate.span() / plate.width();
    let mut sum = 0.0;
    for m in 1..=harmonics {
        let k = f64::from(m) * PI;
        let ke = k * e;
        let sinc = if ke == 0.0 { 1.0 } else { ke.sin() / ke };
        for mode in modes(plate, m, per_harmonic).unwrap() {
            let f = sinc * mode.shape.patch_average(lane, w).unwrap();
            sum += f * mode.shape.eval(point.y).value * (k * x0).sin() * (k * point.x).sin()
                / (mode.shape.k() * mode.lambda);
        }
    }
    sum * plate.span() / plate.width()
}

#[test]
fn deflection_matches_double_modal_series() {
    let cases = [
        (0.45, Point { x: 0.5, y: 0.45 }, 0.5),
        (0.45, Point { x: 0.5, y: -0.45 }, 0.37),
        (0.0, Point { x: 0.3, y: 0.2 }, 0.6),
    ];
    for (name, plate) in plates() {
        for (lane, point, x0) in cases {
            let e = 0.02;
            if lane + e * plate.span() / plate.width() > 0.5 {
                continue;
            }
            let levy = lines(&plate, lane, e, &[point], &SeriesParams::default())[0]
                .deflection
                .eval(x0);
            let modal = modal_deflection(&plate, lane, e, point, x0, 400, 200);
            let rel = (levy - modal).abs() / levy.abs();
            assert!(
                rel <= 1e-6,
                "{name}, lane {lane}, {point:?}, x0 {x0}: Lévy {levy:e}, modal {modal:e}, rel {rel:e}"
            );
        }
    }
}

/// A load on the centre line gives responses symmetric in y, and a lane at
/// `+c` mirrors a lane at `-c`.
#[test]
fn symmetry_in_y() {
    let ys = [0.5, 0.45, 0.3, 0.1, 0.02];
    for (name, plate) in plates() {
        let params = SeriesParams::default();
        let sym: Vec<Point> = ys
            .iter()
            .flat_map(|&y| [Point { x: 0.5, y }, Point { x: 0.5, y: -y }])
            .collect();
        let central = lines(&plate, 0.0, 0.02, &sym, &params);
        let plus = lines(&plate, 0.25, 0.02, &sym, &params);
        let minus = lines(&plate, -0.25, 0.02, &sym, &params);
        for q in Quantity::ALL {
            // M_y vanishes at the free edges, so compare against the line's scale.
            let scale = |l: &[PointLines]| {
                l.iter()
                    .map(|p| static_extreme(p.line(q)).value.abs())
                    .fold(0.0, f64::max)
            };
            let (central_scale, plus_scale) = (scale(&central), scale(&plus));
            for i in 0..ys.len() {
                for x0 in [0.5, 0.31] {
                    let pair = |l: &[PointLines]| {
                        (l[2 * i].line(q).eval(x0), l[2 * i + 1].line(q).eval(x0))
                    };
                    let (a, b) = pair(&central);
                    assert!(
                        (a - b).abs() <= 1e-12 * central_scale,
                        "{name} {q:?} y = ±{}: {a} vs {b}",
                        ys[i]
                    );
                    let (p, _) = pair(&plus);
                    let (_, m) = pair(&minus);
                    assert!(
                        (p - m).abs() <= 1e-12 * plus_scale,
                        "{name} {q:?} mirror: {p} vs {m}"
                    );
                }
            }
        }
    }
}

/// Tightening the tolerance tenfold moves the result by less than the error
/// reported for the looser request.
#[test]
fn convergence_report_is_honest() {
    for (name, plate) in plates() {
        let points = [
            Point { x: 0.5, y: 0.3 },
            Point { x: 0.5, y: 0.0 },
            Point { x: 0.4, y: -0.45 },
            Point { x: 0.5, y: 0.31 },
        ];
        for tolerance in [1e-5, 1e-7, 1e-9] {
            let loose = lines(
                &plate,
                0.3,
                0.02,
                &points,
                &SeriesParams {
                    tolerance,
                    max_terms: 200_000,
                },
            );
            let tight = lines(
                &plate,
                0.3,
                0.02,
                &points,
                &SeriesParams {
                    tolerance: tolerance / 10.0,
                    max_terms: 200_000,
                },
            );
            for (l, t) in loose.iter().zip(&tight) {
                for q in Quantity::ALL {
                    let (ll, tl) = (l.line(q), t.line(q));
                    for x0 in [0.5, 0.45, 0.2] {
                        let change = (ll.eval(x0) - tl.eval(x0)).abs();
                        let reported = ll.info().error;
                        assert!(
                            change <= reported * 1.000_001 + 1e-15 * tl.eval(x0).abs(),
                            "{name} {q:?} at {:?}, tol {tolerance:e}: change {change:e} > reported {reported:e} ({} terms)",
                            l.point,
                            ll.info().terms
                        );
                    }
                }
            }
        }
    }
}

/// The closed forms of `asymptotic` against direct summation where that
/// converges fast (a patch, `ε >= 0.05`, or `p = 4`), and against simply
/// supported beam statics (influence lines of a point load of unit size on a
/// beam of unit `EI`, span `a = 1`):
/// `M(x; ξ) = x (1 - ξ)` and `w(x; ξ) = x (1 - ξ)(1 - (1 - ξ)² - x²)/6` for
/// `x <= ξ`, which are `(2/π²) Σ sin mπξ sin mπx / m²` and
/// `(2/π⁴) Σ sin mπξ sin mπx / m⁴`; and the midspan moment `(a - e)/4` under a
/// centred patch.
#[test]
fn closed_form_sums_match_direct_summation() {
    let direct = |p: i32, theta0: f64, theta: f64, eps: f64| -> f64 {
        (1..=400_000)
            .map(|m| {
                let m = f64::from(m);
                let sinc = if eps == 0.0 {
                    1.0
                } else {
                    (m * eps).sin() / (m * eps)
                };
                (m * theta0).sin() * (m * theta).sin() * sinc / m.powi(p)
            })
            .sum()
    };
    for (theta0, theta, eps) in [
        (0.3, 1.1, 0.08),
        (PI / 2.0, PI / 2.0, 0.05),
        (2.9, 0.4, 0.3),
    ] {
        for p in [2, 4] {
            let closed = asymptotic::beam_strip_sum(p, theta0, theta, eps);
            let sum = direct(p as i32, theta0, theta, eps);
            assert!(
                (closed - sum).abs() <= 1e-11,
                "p = {p}, ({theta0}, {theta}, {eps}): {closed} vs {sum}"
            );
        }
    }
    for eps in [0.0, 1e-7] {
        let closed = asymptotic::beam_strip_sum(4, 2.9, 0.4, eps);
        let sum = direct(4, 2.9, 0.4, eps);
        assert!(
            (closed - sum).abs() <= 1e-12,
            "p = 4, ε = {eps}: {closed} vs {sum}"
        );
    }
    for (x, xi) in [(0.2, 0.7), (0.5, 0.5), (0.35, 0.9)] {
        let moment = x * (1.0 - xi);
        let deflection = x * (1.0 - xi) * (1.0 - (1.0 - xi) * (1.0 - xi) - x * x) / 6.0;
        let m_sum = 2.0 / (PI * PI) * asymptotic::beam_strip_sum(2, PI * xi, PI * x, 0.0);
        let w_sum = 2.0 / PI.powi(4) * asymptotic::beam_strip_sum(4, PI * xi, PI * x, 0.0);
        assert!(
            (m_sum - moment).abs() <= 1e-15 && (w_sum - deflection).abs() <= 1e-15,
            "x = {x}, ξ = {xi}"
        );
        // Symmetric in load and response point (reciprocity of the beam).
        let (ab, ba) = (
            asymptotic::beam_strip_sum(4, PI * xi, PI * x, 0.0),
            asymptotic::beam_strip_sum(4, PI * x, PI * xi, 0.0),
        );
        assert!((ab - ba).abs() <= 1e-13 * ab.abs());
    }
    for e_over_a in [0.0, 0.01, 0.025, 0.1] {
        let sum = asymptotic::beam_strip_sum(2, PI / 2.0, PI / 2.0, PI * e_over_a);
        let beam = PI * PI * (1.0 - e_over_a) / 8.0;
        assert!(
            (sum - beam).abs() <= 1e-14,
            "e/a = {e_over_a}: {sum} vs {beam}"
        );
    }
}

/// Static extremes keep their sign: under an eccentric load the unloaded edge
/// deflects upward, and the loaded point's moment peaks with the load at
/// midspan.
#[test]
fn static_extremes_keep_their_sign() {
    let plate = Plate::new(20.0, 10.0, 6.25e8, 6.25e6, 2.5e7, 0.0, 90.0).unwrap();
    let points = [
        Point { x: 0.5, y: -0.45 },
        Point { x: 0.5, y: 0.0 },
        Point { x: 0.5, y: 0.45 },
    ];
    let all = lines(&plate, 0.45, 0.025, &points, &SeriesParams::default());
    let unloaded = static_extreme(&all[0].deflection);
    assert!(unloaded.value < 0.0, "{unloaded:?}");
    assert!(static_extreme(&all[0].moment_x).value < 0.0);
    let loaded = static_extreme(&all[2].moment_x);
    assert!(
        loaded.value > 0.0 && (loaded.x0 - 0.5).abs() <= 1e-6,
        "{loaded:?}"
    );
    // The extreme is the largest magnitude on a fine scan.
    for line in [&all[0].deflection, &all[1].moment_x, &all[2].deflection] {
        let extreme = static_extreme(line);
        let scan = (0..=10_000)
            .map(|i| line.eval(f64::from(i) / 1e4).abs())
            .fold(0.0, f64::max);
        assert!(
            extreme.value.abs() >= scan * (1.0 - 1e-12),
            "{extreme:?} vs scan {scan}"
        );
    }
}

/// The tabulated line stays within its stated interpolation bound.
#[test]
fn table_stays_within_its_bound() {
    for (name, plate) in plates() {
        let points = [Point { x: 0.5, y: 0.45 }, Point { x: 0.5, y: -0.45 }];
        let lane = if plate.span() / plate.width() > 1.5 {
            0.45
        } else {
            0.4
        };
        let all = lines(&plate, lane, 0.025, &points, &SeriesParams::default());
        for l in &all {
            for q in [Quantity::Deflection, Quantity::MomentX] {
                let line = l.line(q);
                let scale = static_extreme(line).value.abs();
                let table = InfluenceTable::new(line, 1e-9 * scale);
                let bound = table.interpolation_error();
                assert!(
                    bound <= 1e-9 * scale || table.intervals() == quasistatic::table::MAX_INTERVALS
                );
                for i in 0..=997 {
                    let x0 = f64::from(i) / 997.0;
                    let diff = (table.eval(x0) - line.eval(x0)).abs();
                    assert!(
                        diff <= bound + 1e-14 * scale,
                        "{name} {q:?} x0 {x0}: {diff:e} > {bound:e}"
                    );
                }
            }
        }
    }
}

/// Regressions from an independent review: a point on a free edge that the
/// patch touches (where `M_y` is identically zero and only rounding is
/// summed) converges; and near-repeated roots (`H` one ulp below
/// `sqrt(Dx Dy)`) take as few terms as exactly repeated ones.
#[test]
fn edge_points_and_near_repeated_roots_converge() {
    let plate = Plate::new(20.0, 10.0, 6.25e8, 6.25e6, 2.5e7, 0.0, 90.0).unwrap();
    for e in [0.00125, 0.005, 0.0125, 0.01875] {
        let lane = 0.5 - 2.0 * e;
        let lines = influence_lines(
            &plate,
            &Patch { lane, half_side: e },
            &[Point { x: 0.5, y: 0.5 }],
            &SeriesParams::default(),
        );
        let lines = lines.unwrap_or_else(|err| panic!("e/a = {e}: {err}"));
        assert!(lines[0].moment_y.eval(0.5).abs() <= 1e-9 * lines[0].moment_x.eval(0.5).abs());
    }
    let exact = Plate::new(5.0, 5.0, 1.0, 1.0, 1.0, 0.3, 1.0).unwrap();
    let below = Plate::new(5.0, 5.0, 1.0, 1.0, 1.0 - f64::EPSILON, 0.3, 1.0).unwrap();
    let patch = Patch {
        lane: 0.0,
        half_side: 0.025,
    };
    let point = [Point { x: 0.5, y: 0.0 }];
    let a = &lines_of(&exact, &patch, &point)[0];
    let b = &lines_of(&below, &patch, &point)[0];
    assert!(
        b.moment_x.info().terms <= 3 * a.moment_x.info().terms.max(50),
        "{} vs {}",
        b.moment_x.info().terms,
        a.moment_x.info().terms
    );
    assert!((a.moment_x.eval(0.5) - b.moment_x.eval(0.5)).abs() <= 1e-9 * a.moment_x.eval(0.5));
}

fn lines_of(plate: &Plate, patch: &Patch, points: &[Point]) -> Vec<PointLines> {
    influence_lines(plate, patch, points, &SeriesParams::default()).unwrap()
}

/// Maxwell-Betti where the near field is in closed form: the load 1e-8
/// (and 1e-4) across from the response line, and both near a free edge,
/// where the reflection is short.
#[test]
fn maxwell_betti_reciprocity_near_the_load_line_and_a_free_edge() {
    let pairs = [
        ((0.3, 0.2), (0.62, 0.2 + 1e-8)),
        ((0.45, -0.1), (0.5, -0.1 - 1e-4)),
        ((0.5, 0.5), (0.3, 0.4999)),
        ((0.4, -0.49999), (0.6, -0.5)),
    ];
    for (name, plate) in plates() {
        for ((xa, ya), (xb, yb)) in pairs {
            let params = SeriesParams::default();
            let at_a = lines(&plate, yb, 0.0, &[Point { x: xa, y: ya }], &params)[0]
                .deflection
                .eval(xb);
            let at_b = lines(&plate, ya, 0.0, &[Point { x: xb, y: yb }], &params)[0]
                .deflection
                .eval(xa);
            let rel = (at_a - at_b).abs() / at_a.abs();
            assert!(
                rel <= 1e-10,
                "{name}: δ(A; B) = {at_a:e}, δ(B; A) = {at_b:e}, rel {rel:e}"
            );
        }
    }
}

/// Gauss-Legendre nodes and weights over `[-1/2, 1/2]` on panels graded
/// geometrically towards the patch edges (where the moment under a tiny
/// patch has its logarithmic peak) and the free edges.
fn graded_quadrature(lane: f64, w: f64) -> (Vec<f64>, Vec<f64>) {
    let (x, wt) = gauss_legendre(10);
    let mut breaks = vec![-0.5, 0.5, lane - w, lane + w];
    for edge in [lane - w, lane + w, -0.5, 0.5] {
        let mut d = w.max(1e-9);
        while d < 1.0 {
            breaks.push(edge - d);
            breaks.push(edge + d);
            d *= 2.0;
        }
    }
    breaks.retain(|b| (-0.5..=0.5).contains(b));
    breaks.sort_by(f64::total_cmp);
    breaks.dedup_by(|a, b| (*a - *b).abs() < 1e-15);
    let (mut nodes, mut weights) = (Vec::new(), Vec::new());
    for seg in breaks.windows(2) {
        let (lo, hi) = (seg[0], seg[1]);
        for (xi, wi) in x.iter().zip(&wt) {
            nodes.push(0.5 * (lo + hi) + 0.5 * (hi - lo) * xi);
            weights.push(0.5 * (hi - lo) * wi);
        }
    }
    (nodes, weights)
}

/// Equilibrium of the midspan section, `∫ M_x(a/2, y) dy = P (a - e)/4`,
/// for a tiny patch (the moment peaks like `log(1/e)` under it, and the
/// points around it take the near field in closed form) and for patches
/// touching a free edge (points near that edge take the reflection in
/// closed form).
#[test]
fn moment_integral_equals_beam_moment_for_tiny_and_edge_patches() {
    let params = SeriesParams {
        tolerance: 1e-10,
        max_terms: 100_000,
    };
    for (name, plate) in plates() {
        let a_over_b = plate.span() / plate.width();
        let touching = 0.025_f64.min(0.1 / a_over_b);
        for (lane, e) in [
            (0.3, 1e-6),
            (0.5 - touching * a_over_b, touching),
            (-0.5 + touching * a_over_b + 1e-5, touching),
        ] {
            let w = e * a_over_b;
            let (etas, weights) = graded_quadrature(lane, w);
            let points: Vec<Point> = etas.iter().map(|&y| Point { x: 0.5, y }).collect();
            let all = lines(&plate, lane, e, &points, &params);
            let integral: f64 = all
                .iter()
                .zip(&weights)
                .map(|(l, wt)| wt * l.moment_x.eval(0.5))
                .sum::<f64>()
                / a_over_b;
            let beam = (1.0 - e) / 4.0;
            assert!(
                (integral - beam).abs() <= 1e-6 * beam,
                "{name}, lane {lane}, e {e}: {integral} vs {beam}"
            );
        }
    }
}

/// A line load on a free edge is the limit of loads inside the plate, at
/// either edge: the responses to loads on `y = +b/2` and `y = -b/2` mirror
/// each other, and equal the linear extrapolation of loads 1e-9 and 2e-9
/// inside the edge (before, a load on `y = -b/2` took the third derivative of
/// `G` from outside the plate at that edge).
#[test]
fn line_loads_on_either_free_edge_mirror_each_other() {
    for (name, plate) in plates() {
        let params = SeriesParams::default();
        let ys = [0.3, -0.2, 0.49999];
        for (lane, sign) in [(0.5, 1.0), (-0.5, -1.0)] {
            let points: Vec<Point> = ys
                .iter()
                .map(|&y| Point {
                    x: 0.4,
                    y: sign * y,
                })
                .collect();
            let on = lines(&plate, lane, 0.0, &points, &params);
            let in1 = lines(&plate, lane - sign * 1e-9, 0.0, &points, &params);
            let in2 = lines(&plate, lane - sign * 2e-9, 0.0, &points, &params);
            let mirror_points: Vec<Point> = ys
                .iter()
                .map(|&y| Point {
                    x: 0.4,
                    y: -sign * y,
                })
                .collect();
            let mirror = lines(&plate, -lane, 0.0, &mirror_points, &params);
            for (((a, b), c), m) in on.iter().zip(&in1).zip(&in2).zip(&mirror) {
                for x0 in [0.5, 0.3] {
                    let va = a.deflection.eval(x0);
                    let limit = 2.0 * b.deflection.eval(x0) - c.deflection.eval(x0);
                    let vm = m.deflection.eval(x0);
                    assert!(
                        (va - limit).abs() <= 1e-10 * va.abs(),
                        "{name}, lane {lane}, {:?}: {va} vs the limit from inside {limit}",
                        a.point
                    );
                    assert!(
                        (va - vm).abs() <= 1e-12 * va.abs(),
                        "{name}, lane {lane}, {:?}: {va} vs mirror {vm}",
                        a.point
                    );
                }
            }
        }
    }
}

/// Under a load on the centre line, mirrored points give bit-for-bit equal
/// lines (the plots draw identical lines once, e.g. `y/b -0.45 or 0.45` in
/// Fig. 3): in the explicit series, with a patch edge near the points, with
/// reflections at the free edges, and under a tiny patch.
#[test]
fn mirrored_points_under_a_centred_load_are_bit_identical() {
    for (name, plate) in plates() {
        let a_over_b = plate.span() / plate.width();
        let e = 0.025_f64.min(0.1 / a_over_b);
        let w = e * a_over_b;
        for (patch_e, ys) in [
            (e, vec![0.45, 0.3, w + 1e-5, 0.4999, 0.5]),
            (1e-9, vec![0.45, 1e-9, 0.0]),
        ] {
            let points: Vec<Point> = ys
                .iter()
                .flat_map(|&y| [Point { x: 0.5, y }, Point { x: 0.5, y: -y }])
                .collect();
            let all = lines(&plate, 0.0, patch_e, &points, &SeriesParams::default());
            for pair in all.chunks(2) {
                for q in Quantity::ALL {
                    for x0 in [0.5, 0.37, 0.5 + patch_e] {
                        let (a, b) = (pair[0].line(q).eval(x0), pair[1].line(q).eval(x0));
                        assert!(
                            a.to_bits() == b.to_bits(),
                            "{name} {q:?} at y = ±{}, x0 {x0}: {a:e} vs {b:e}",
                            pair[0].point.y
                        );
                    }
                }
            }
        }
    }
}

/// The classical simply supported beam's influence lines for a unit load at
/// `ξ` and response at `x` (both over the span): deflection `W EI/(P a³)`
/// and moment `M/(P a)`, with their slopes in `ξ` (Timoshenko & Young,
/// *Theory of Structures*, the beam under a point load).
fn beam_lines(x: f64, xi: f64) -> [f64; 4] {
    if xi >= x {
        let s = 1.0 - xi;
        [
            x * s * (1.0 - s * s - x * x) / 6.0,
            x * s,
            -x * (1.0 - 3.0 * s * s - x * x) / 6.0,
            -x,
        ]
    } else {
        let s = 1.0 - x;
        [
            xi * s * (1.0 - s * s - xi * xi) / 6.0,
            xi * s,
            s * (1.0 - s * s - 3.0 * xi * xi) / 6.0,
            s,
        ]
    }
}

/// The beam's lines averaged over a patch `[ξ₀ - e, ξ₀ + e]` inside the
/// span: Gauss-Legendre on each side of `x`, exact for the piecewise cubics
/// and free of the cancellation a difference of antiderivatives suffers.
fn patch_averaged_beam_lines(x: f64, xi0: f64, e: f64) -> [f64; 4] {
    let (nodes, weights) = gauss_legendre(4);
    // In offsets from ξ₀, so that the patch is exactly 2e wide (ξ₀ ± e
    // rounded would not be: a relative 1e-12 for e = 1e-4).
    let kink = x - xi0;
    let mut pieces = vec![(-e, e)];
    if -e < kink && kink < e {
        pieces = vec![(-e, kink), (kink, e)];
    }
    let mut out = [0.0; 4];
    for (a, b) in pieces {
        let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
        for (z, w) in nodes.iter().zip(&weights) {
            let f = beam_lines(x, xi0 + (mid + half * z));
            for k in 0..4 {
                out[k] += w * half * f[k] / (2.0 * e);
            }
        }
    }
    out
}

/// Under patches down to the point-load threshold (`ε = 1e-6`) and below,
/// over the response point and next to either support, the beam strip's
/// closed form and its slope equal the averaged classical beam lines to
/// rounding (a few 1e-16 of their scale): no `ε_mach/ε` cancellation, and
/// below the threshold within the bound it reports.
#[test]
fn beam_strip_under_tiny_patches_matches_the_averaged_beam() {
    let w_scale = 2.0 / PI.powi(4);
    let m_scale = 2.0 / (PI * PI);
    let mut worst = [0.0_f64; 4];
    for e in [3e-3, 1e-4, 1e-5, 1e-6, 4e-7, 3.2e-7, 1e-7, 1e-9] {
        let epsilon = PI * e;
        for x in [0.5, 0.37, 1e-6, 1.0 - 1e-6, 0.999_999_9] {
            let mut loads = vec![x, x + 0.3 * e, x - 0.7 * e, x + e, x - 1.5 * e, 0.5, 0.21];
            loads.extend([e, 1.5 * e, 1.0 - e, 1.0 - 2.5 * e]);
            for xi0 in loads {
                if xi0 - e < 0.0 || xi0 + e > 1.0 {
                    continue;
                }
                let [w, m, dw, dm] = patch_averaged_beam_lines(x, xi0, e);
                let (t0, t) = (PI * xi0, PI * x);
                let got = [
                    w_scale * asymptotic::beam_strip_sum(4, t0, t, epsilon),
                    m_scale * asymptotic::beam_strip_sum(2, t0, t, epsilon),
                    w_scale * PI * asymptotic::beam_strip_slope(4, t0, t, epsilon),
                    m_scale * PI * asymptotic::beam_strip_slope(2, t0, t, epsilon),
                ];
                // The lines' scales: |W| ≤ 1/48, |M| ≤ 1/4, slopes ≤ 1/16, 1.
                let scales = [1.0 / 48.0, 0.25, 1.0 / 16.0, 1.0];
                // Below the threshold the slopes are the point load's, not
                // bounded here.
                let below = asymptotic::point_load_error(2, epsilon) > 0.0;
                let untested = if below { f64::INFINITY } else { 0.0 };
                let allowed = [
                    w_scale * asymptotic::point_load_error(4, epsilon),
                    m_scale * asymptotic::point_load_error(2, epsilon),
                    untested,
                    untested,
                ];
                for k in 0..4 {
                    let exact = [w, m, dw, dm][k];
                    let off = (got[k] - exact).abs();
                    if allowed[k] > 0.0 {
                        // Below the threshold: within the reported bound.
                        assert!(
                            off <= allowed[k] + 4e-15 * scales[k],
                            "e {e}, x {x}, ξ₀ {xi0}, line {k}: off {off:e}, bound {:e}",
                            allowed[k]
                        );
                        continue;
                    }
                    worst[k] = worst[k].max(off / scales[k]);
                    // The moment's slope jumps by 1 under the patch's
                    // width, so an ulp of the load position moves it by
                    // ε_mach/(2e): the problem's conditioning, not rounding.
                    let conditioning = if k == 3 {
                        8.0 * f64::EPSILON / (2.0 * e)
                    } else {
                        0.0
                    };
                    assert!(
                        off <= 4e-15 * scales[k] + conditioning,
                        "e {e}, x {x}, ξ₀ {xi0}, line {k}: {} vs {exact} (off {:e} of scale)",
                        got[k],
                        off / scales[k]
                    );
                }
            }
        }
    }
    println!("beam strip against the averaged beam: worst {worst:?} of scale");
}
