//! Points near a patch edge and very small patches: the influence series
//! against an independent direct summation of the strip solutions, the
//! point-load limit, continuity as the distance to the edge vanishes, and
//! term counts no larger than at the neighbouring configurations.

use plate_modes::Plate;
use quasistatic::asymptotic::beam_strip_sum;
use quasistatic::levy::{Ratios, StripOperator};
use quasistatic::{
    InfluenceTable, Patch, Point, Quantity, SeriesParams, influence_lines, static_extreme,
};
use std::f64::consts::PI;

mod common;
use common::lines;

/// Plates covering every form of the near field: complex roots, exactly
/// repeated roots (with and without `D1`), distinct real roots, strongly
/// distinct ones, and nearly repeated ones (`|ν̂| < μ̂/4`, the Taylor series
/// in `ν̂²`).
fn plates() -> Vec<(&'static str, Plate)> {
    vec![
        common::beam_and_slab(),
        common::isotropic(),
        common::torsion_stiff(),
        (
            "very torsion-stiff (strongly distinct roots)",
            Plate::new(1.0, 1.5, 2.0, 1.0, 30.0, 0.2, 1.0).unwrap(),
        ),
        (
            "nearly isotropic (nearly repeated roots)",
            Plate::new(2.0, 1.0, 1.0, 1.0, 1.1, 0.0, 1.0).unwrap(),
        ),
    ]
}

/// `[δ_D, δ_M, M_y/P]` y-factors from `u`, `u''` (the formulas of
/// `quasistatic::influence`, written out again here).
fn y_factors(ratios: &Ratios, b_over_a: f64, kappa: f64, u: f64, u2: f64) -> [f64; 3] {
    let k2 = kappa * kappa;
    [
        2.0 * ratios.d * b_over_a.powi(3) * u,
        2.0 * b_over_a * (ratios.d * k2 * u - ratios.d1 * u2),
        2.0 * b_over_a * (-u2 + ratios.d1 * k2 * u),
    ]
}

/// The reference: the Lévy series summed directly over `terms` harmonics from
/// the per-harmonic strip solutions, less the beam strip `A'/m^p` summed in
/// closed form, where `A'` is the beam strip's limit inside the patch
/// (`A = (b/a)³/(w κ₁⁴)` for `δ_D`, `(b/a)/(w κ₁²)` for `δ_M`, times `d₁/d`
/// for `M_y`), half of it on an edge, 0 outside. Returns the coefficients at
/// each `x₀` and a bound on the truncation error: beyond the last harmonic
/// the y-factor differs from `A'/m^p` by at most `|A|/m^p` (the edge's
/// transition from the edge value to the inside or outside value), whose
/// tail against `|sinc mε| <= 1/(mε)` is at most `|A|/(ε p M^p)`.
fn direct(
    plate: &Plate,
    lane: f64,
    e: f64,
    point: Point,
    x0s: &[f64],
    terms: usize,
) -> ([Vec<f64>; 3], [f64; 3]) {
    let ratios = Ratios::of(plate);
    let b_over_a = plate.width() / plate.span();
    let w = e / b_over_a;
    let kappa_1 = PI * b_over_a;
    let epsilon = PI * e;
    let x = point.y - lane;
    let share = if (x.abs() - w).abs() <= 1e-15 {
        0.5
    } else if x.abs() < w {
        1.0
    } else {
        0.0
    };
    let full = [
        b_over_a.powi(3) / (w * kappa_1.powi(4)),
        b_over_a / (w * kappa_1.powi(2)),
        b_over_a * ratios.d1 / ratios.d / (w * kappa_1.powi(2)),
    ];
    let power = [4, 2, 2];
    let theta = PI * point.x;
    let mut sums = [
        vec![0.0; x0s.len()],
        vec![0.0; x0s.len()],
        vec![0.0; x0s.len()],
    ];
    for m in 1..=terms {
        let mf = m as f64;
        let op = StripOperator::harmonic(plate, m as u32);
        let u = op.solve(lane, w).eval(point.y);
        let f = y_factors(&ratios, b_over_a, op.kappa, u.value, u.d2);
        let sinc = (mf * epsilon).sin() / (mf * epsilon);
        let st = (mf * theta).sin() * sinc;
        for q in 0..3 {
            let r = st * (f[q] - share * full[q] / mf.powi(power[q]));
            for (s, &x0) in sums[q].iter_mut().zip(x0s) {
                *s += r * (mf * PI * x0).sin();
            }
        }
    }
    for q in 0..3 {
        for (s, &x0) in sums[q].iter_mut().zip(x0s) {
            *s += share * full[q] * beam_strip_sum(power[q] as u32, PI * x0, theta, epsilon);
        }
    }
    let tail = std::array::from_fn(|q| {
        full[q].abs() / (epsilon * f64::from(power[q]) * (terms as f64).powi(power[q]))
    });
    (sums, tail)
}

/// The scale of a line: its largest magnitude over a fine scan.
fn scale(line: &quasistatic::InfluenceLine) -> f64 {
    (0..=400)
        .map(|i| line.eval(f64::from(i) / 400.0).abs())
        .fold(0.0, f64::max)
}

/// For points at distances 1e-3, 1e-5, 1e-8 and 0 from either edge of a
/// patch, on both sides, `δ_D`, `δ_M` and `M_y/P` at several load positions
/// (including those where a corner of the patch passes the point) agree with
/// the direct summation to `1e-9` of the line's scale plus the reference's
/// own truncation bound.
#[test]
fn near_edge_points_match_direct_summation() {
    for (name, plate) in plates() {
        let a_over_b = plate.span() / plate.width();
        let e = 0.025_f64.min(0.1 / a_over_b);
        let w = e * a_over_b;
        let lane = 0.1;
        let x = 0.37;
        let mut points = Vec::new();
        for edge in [lane - w, lane + w] {
            for d in [1e-3, 1e-5, 1e-8, 0.0] {
                points.push(Point { x, y: edge - d });
                if d > 0.0 {
                    points.push(Point { x, y: edge + d });
                }
            }
        }
        let computed = lines(&plate, lane, e, &points, &SeriesParams::default());
        let x0s = [0.5, x - e, x + e, x - e + 1e-6, 0.2, 0.9];
        for (p, l) in points.iter().zip(&computed) {
            let (reference, tail) = direct(&plate, lane, e, *p, &x0s, 200_000);
            for (q, quantity) in Quantity::ALL.iter().enumerate() {
                let line = l.line(*quantity);
                let s = scale(line).max(scale(&computed[0].moment_x) * 1e-3);
                for (k, &x0) in x0s.iter().enumerate() {
                    let got = line.eval(x0);
                    let want = reference[q][k];
                    assert!(
                        (got - want).abs() <= 1e-9 * s + tail[q],
                        "{name} {quantity:?} at {p:?}, x0 {x0}: {got:e} vs direct {want:e} (scale {s:e}, tail {:e})",
                        tail[q]
                    );
                }
            }
        }
    }
}

/// As a point approaches a patch edge the coefficients tend continuously to
/// their value on the edge (to within the line's slope times the distance).
#[test]
fn coefficients_are_continuous_as_the_edge_is_reached() {
    for (name, plate) in plates() {
        let a_over_b = plate.span() / plate.width();
        let e = 0.025_f64.min(0.1 / a_over_b);
        let w = e * a_over_b;
        let lane = -0.05;
        let edge = lane + w;
        let ds = [1e-4, 1e-6, 1e-8, 1e-10, 1e-12];
        let mut points = vec![Point { x: 0.5, y: edge }];
        for d in ds {
            points.push(Point {
                x: 0.5,
                y: edge - d,
            });
            points.push(Point {
                x: 0.5,
                y: edge + d,
            });
        }
        let all = lines(&plate, lane, e, &points, &SeriesParams::default());
        for q in Quantity::ALL {
            let on = all[0].line(q);
            let s = scale(on);
            for x0 in [0.5, 0.5 + e, 0.31] {
                let v0 = on.eval(x0);
                let mut previous = f64::INFINITY;
                for (i, d) in ds.iter().enumerate() {
                    for side in [1, 2] {
                        let v = all[2 * i + side].line(q).eval(x0);
                        // |v(d) - v(0)| <= d |∂v/∂η| with |∂v/∂η| of the order of
                        // the line's scale times 1/(a few hundredths); allow 1e3.
                        let change = (v - v0).abs();
                        assert!(
                            change <= 1e3 * d * s + 1e-11 * s,
                            "{name} {q:?} x0 {x0}, d {d:e}: {v} vs {v0} on the edge"
                        );
                        if side == 1 {
                            assert!(change <= previous.max(1e-11 * s) * 1.01 + 1e-12 * s);
                            previous = change;
                        }
                    }
                }
            }
        }
    }
}

/// The number of explicit terms does not grow as a point approaches a patch
/// edge: at 1e-5 from it, the count is within 2× of the count on the edge
/// and at 1e-3 from it (the regression: 72,791 terms at 1e-5 against 58 on
/// the edge, Fig. 14's bridge with the lane at 0.05001).
#[test]
fn near_edge_series_take_as_many_terms_as_their_neighbours() {
    let plate = Plate::new(20.0, 10.0, 6.25e8, 6.25e6, 2.5e7, 0.0, 90.0).unwrap();
    for lane in [0.05, 0.05001, 0.04999, 0.051] {
        let l = lines(
            &plate,
            lane,
            0.025,
            &[Point { x: 0.5, y: 0.0 }],
            &SeriesParams::default(),
        );
        let terms = l[0].moment_x.info().terms.max(l[0].deflection.info().terms);
        assert!(terms <= 2 * 58, "lane {lane}: {terms} terms");
    }
    for (name, plate) in plates() {
        let a_over_b = plate.span() / plate.width();
        let e = 0.025_f64.min(0.1 / a_over_b);
        let w = e * a_over_b;
        let lane = 0.1;
        let count = |d: f64| {
            let l = lines(
                &plate,
                lane,
                e,
                &[Point {
                    x: 0.5,
                    y: lane + w + d,
                }],
                &SeriesParams::default(),
            );
            Quantity::ALL
                .iter()
                .map(|&q| l[0].line(q).info().terms)
                .max()
                .unwrap()
        };
        let (on, near, neighbour) = (count(0.0), count(1e-5), count(1e-3));
        assert!(
            near <= 2 * on && near <= 2 * neighbour,
            "{name}: {near} terms at 1e-5 against {on} on the edge and {neighbour} at 1e-3"
        );
    }
}

/// Patches of half-side `1e-100` to `1e-8` give, at points off the lane, the
/// point-load coefficients (`half_side = 0`, the Green's function) to `1e-9`
/// of the line's scale: the physical difference is `O(ε²)`. (Before, a
/// half-side of `1e-20` gave all-zero coefficients reported as converged, and
/// `1e-16` was 10-21% off with an error estimate of `7e-11`.)
#[test]
fn tiny_patches_agree_with_the_point_load() {
    for (name, plate) in plates() {
        let points = [
            Point { x: 0.5, y: -0.45 },
            Point { x: 0.4, y: 0.0 },
            Point { x: 0.5, y: 0.45 },
            Point {
                x: 0.5,
                y: -0.3474 + 1e-3,
            },
        ];
        let lane = -0.3474;
        let point = lines(&plate, lane, 0.0, &points, &SeriesParams::default());
        for e in [1e-100, 1e-60, 1e-20, 1e-16, 1e-12, 1e-8] {
            let patch = lines(&plate, lane, e, &points, &SeriesParams::default());
            for (p, (a, b)) in points.iter().zip(patch.iter().zip(&point)) {
                for q in Quantity::ALL {
                    let s = scale(b.line(q)).max(scale(b.line(Quantity::Deflection)) * 1e-6);
                    for x0 in [0.5, 0.42, 0.1] {
                        let (va, vb) = (a.line(q).eval(x0), b.line(q).eval(x0));
                        assert!(
                            (va - vb).abs() <= 1e-9 * s,
                            "{name} {q:?} e = {e:e} at {p:?}, x0 {x0}: {va:e} vs point load {vb:e}"
                        );
                    }
                }
            }
        }
    }
}

/// Under a tiny patch on the lane the deflection tends to the point load's,
/// which is continuous across the load line; and the moment grows like the
/// logarithm of the patch, by the same amount per decade of `e` from `1e-8`
/// down to `1e-100`, the smallest patch accepted (below it squares of the
/// patch's size would underflow: a typed error, not a wrong number).
#[test]
fn tiny_patches_on_the_lane() {
    for (name, plate) in plates() {
        let lane = 0.1;
        let on = [Point { x: 0.5, y: lane }];
        let near = lines(
            &plate,
            lane,
            0.0,
            &[Point {
                x: 0.5,
                y: lane + 1e-10,
            }],
            &SeriesParams::default(),
        );
        let sizes = [1e-8, 1e-12, 1e-20, 1e-60, 1e-100];
        let mut moments = Vec::new();
        for e in sizes {
            let l = lines(&plate, lane, e, &on, &SeriesParams::default());
            let s = scale(&near[0].deflection);
            for x0 in [0.5, 0.45] {
                let (a, b) = (l[0].deflection.eval(x0), near[0].deflection.eval(x0));
                assert!(
                    (a - b).abs() <= 1e-8 * s,
                    "{name} e = {e:e}, x0 {x0}: {a:e} vs {b:e}"
                );
            }
            moments.push(l[0].moment_x.eval(0.5));
            assert!(
                l[0].moment_x.info().terms <= 300,
                "{name} e = {e:e}: {} terms",
                l[0].moment_x.info().terms
            );
        }
        let per_decade: Vec<f64> = moments
            .windows(2)
            .zip(sizes.windows(2))
            .map(|(m, e)| (m[1] - m[0]) / (e[0] / e[1]).log10())
            .collect();
        for r in &per_decade[1..] {
            assert!(
                (r - per_decade[0]).abs() <= 1e-6 * per_decade[0].abs(),
                "{name}: moment increments per decade {per_decade:?}"
            );
        }
        let too_small = influence_lines(
            &plate,
            &Patch {
                lane,
                half_side: 1e-101,
            },
            &on,
            &SeriesParams::default(),
        );
        assert!(
            matches!(
                too_small,
                Err(quasistatic::QuasistaticError::PatchTooSmall { .. })
            ),
            "{name}: {too_small:?}"
        );
    }
}

/// Tightening the tolerance tenfold moves near-edge and tiny-patch lines by
/// less than the error reported for the looser one.
#[test]
fn near_edge_convergence_report_is_honest() {
    for (name, plate) in plates() {
        let a_over_b = plate.span() / plate.width();
        let e = 0.025_f64.min(0.1 / a_over_b);
        let w = e * a_over_b;
        let lane = 0.1;
        let points = [
            Point {
                x: 0.5,
                y: lane + w + 1e-5,
            },
            Point {
                x: 0.5,
                y: lane - w,
            },
            Point {
                x: 0.43,
                y: lane + w - 1e-8,
            },
        ];
        for (patch_e, points) in [(e, &points[..]), (1e-9, &[Point { x: 0.5, y: lane }][..])] {
            for tolerance in [1e-6, 1e-8] {
                let params = |t: f64| SeriesParams {
                    tolerance: t,
                    max_terms: 100_000,
                };
                let loose = lines(&plate, lane, patch_e, points, &params(tolerance));
                let tight = lines(&plate, lane, patch_e, points, &params(tolerance / 10.0));
                for (l, t) in loose.iter().zip(&tight) {
                    for q in Quantity::ALL {
                        for x0 in [0.5, 0.5 + patch_e, 0.2] {
                            let change = (l.line(q).eval(x0) - t.line(q).eval(x0)).abs();
                            let reported = l.line(q).info().error;
                            assert!(
                                change <= reported * 1.000_001 + 1e-14 * t.line(q).eval(x0).abs(),
                                "{name} {q:?} at {:?}, tol {tolerance:e}: change {change:e} > reported {reported:e}",
                                l.point
                            );
                        }
                    }
                }
            }
        }
    }
}

/// Tables of near-edge and tiny-patch lines meet their tolerance, and the
/// bound they report holds against the exact line at many random load
/// positions and at positions crowding the corners of the patch.
#[test]
fn tables_of_near_edge_lines_stay_within_their_bound() {
    let mut seed = 0x2545_f491_4f6c_dd1d_u64;
    let mut random = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for (name, plate) in plates() {
        let a_over_b = plate.span() / plate.width();
        let e = 0.025_f64.min(0.1 / a_over_b);
        let w = e * a_over_b;
        let lane = 0.1;
        let x = 0.5;
        for (patch_e, y) in [
            (e, lane + w + 1e-5),
            (e, lane - w),
            (e, lane + w - 1e-8),
            (1e-9, lane),
        ] {
            let l = &lines(
                &plate,
                lane,
                patch_e,
                &[Point { x, y }],
                &SeriesParams::default(),
            )[0];
            for q in [Quantity::Deflection, Quantity::MomentX] {
                let line = l.line(q);
                let s = static_extreme(line).value.abs();
                let tolerance = 1e-9 * s;
                let table = InfluenceTable::new(line, tolerance);
                let bound = table.interpolation_error();
                assert!(
                    bound <= tolerance,
                    "{name} {q:?} y {y}: bound {bound:e} > {tolerance:e}"
                );
                let mut positions: Vec<f64> = (0..2000).map(|_| random()).collect();
                for corner in [x - patch_e, x + patch_e, x] {
                    for k in 1..=40 {
                        let d = 0.5f64.powi(k);
                        positions.push(corner + d);
                        positions.push(corner - d);
                    }
                }
                for x0 in positions.into_iter().filter(|x0| (0.0..=1.0).contains(x0)) {
                    let diff = (table.eval(x0) - line.eval(x0)).abs();
                    assert!(
                        diff <= bound + 1e-13 * s,
                        "{name} {q:?} y {y}, x0 {x0}: {diff:e} > bound {bound:e}"
                    );
                }
            }
        }
    }
}

/// The direct summation for a point whose y-factor tends to a constant it
/// does not know (a reflection of zero length): nothing is subtracted beyond
/// the beam strip inside the patch, and the truncation is bounded by twice
/// the largest `|residual| m^p` over the last half of the terms, against
/// `|sinc mε| <= 1/(mε)`.
fn direct_with_measured_tail(
    plate: &Plate,
    lane: f64,
    e: f64,
    point: Point,
    x0s: &[f64],
    terms: usize,
) -> ([Vec<f64>; 3], [f64; 3]) {
    let ratios = Ratios::of(plate);
    let b_over_a = plate.width() / plate.span();
    let w = e / b_over_a;
    let kappa_1 = PI * b_over_a;
    let epsilon = PI * e;
    let inside = (point.y - lane).abs() < w;
    let full = [
        b_over_a.powi(3) / (w * kappa_1.powi(4)),
        b_over_a / (w * kappa_1.powi(2)),
        b_over_a * ratios.d1 / ratios.d / (w * kappa_1.powi(2)),
    ];
    let share = if inside { 1.0 } else { 0.0 };
    let power = [4, 2, 2];
    let theta = PI * point.x;
    let mut sums = [
        vec![0.0; x0s.len()],
        vec![0.0; x0s.len()],
        vec![0.0; x0s.len()],
    ];
    let mut late = [0.0_f64; 3];
    for m in 1..=terms {
        let mf = m as f64;
        let op = StripOperator::harmonic(plate, m as u32);
        let u = op.solve(lane, w).eval(point.y);
        let f = y_factors(&ratios, b_over_a, op.kappa, u.value, u.d2);
        let sinc = (mf * epsilon).sin() / (mf * epsilon);
        let st = (mf * theta).sin() * sinc;
        for q in 0..3 {
            let residual = f[q] - share * full[q] / mf.powi(power[q]);
            if 2 * m > terms {
                late[q] = late[q].max(residual.abs() * mf.powi(power[q]));
            }
            for (s, &x0) in sums[q].iter_mut().zip(x0s) {
                *s += st * residual * (mf * PI * x0).sin();
            }
        }
    }
    for q in 0..3 {
        for (s, &x0) in sums[q].iter_mut().zip(x0s) {
            *s += share * full[q] * beam_strip_sum(power[q] as u32, PI * x0, theta, epsilon);
        }
    }
    let tail = std::array::from_fn(|q| {
        2.0 * late[q] / (epsilon * f64::from(power[q]) * (terms as f64).powi(power[q]))
    });
    (sums, tail)
}

/// Points near a free edge with the patch touching that edge, or just short
/// of it (the reflection at the free edge is then as short as the direct
/// path): against the direct summation, at 1e-3, 1e-5, 1e-8 and 0 from the
/// edge, inside and beyond the patch.
#[test]
fn points_near_a_free_edge_match_direct_summation() {
    for (name, plate) in plates() {
        let a_over_b = plate.span() / plate.width();
        let e = 0.025_f64.min(0.1 / a_over_b);
        let w = e * a_over_b;
        for gap in [0.0, 1e-4] {
            let lane = 0.5 - w - gap;
            let points: Vec<Point> = [1e-3, 1e-5, 1e-8, 0.0]
                .iter()
                .map(|&d| Point {
                    x: 0.37,
                    y: 0.5 - d,
                })
                .chain([Point { x: 0.5, y: lane }])
                .collect();
            let computed = lines(&plate, lane, e, &points, &SeriesParams::default());
            let x0s = [0.5, 0.37 - e, 0.37 + e, 0.2];
            for (p, l) in points.iter().zip(&computed) {
                let (reference, tail) =
                    direct_with_measured_tail(&plate, lane, e, *p, &x0s, 100_000);
                for (q, quantity) in Quantity::ALL.iter().enumerate() {
                    let line = l.line(*quantity);
                    let s = scale(line).max(scale(&l.moment_x) * 1e-3);
                    for (k, &x0) in x0s.iter().enumerate() {
                        let (got, want) = (line.eval(x0), reference[q][k]);
                        assert!(
                            (got - want).abs() <= 1e-9 * s + tail[q],
                            "{name} gap {gap} {quantity:?} at {p:?}, x0 {x0}: {got:e} vs direct {want:e} (tail {:e})",
                            tail[q]
                        );
                    }
                }
                let terms = Quantity::ALL
                    .iter()
                    .map(|&q| l.line(q).info().terms)
                    .max()
                    .unwrap();
                assert!(terms <= 300, "{name} gap {gap} at {p:?}: {terms} terms");
            }
        }
    }
}
