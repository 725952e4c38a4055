//! The integrators against exact solutions: observed orders, tolerance
//! proportionality, long Kepler runs, dense output and step bookkeeping.

use rkn::tableau::{DEP_RKN64, DOPRI54, RKN4, Tableau};
use rkn::{
    DampedSecondOrderSystem, Flow, Ignore, SecondOrderSystem, Step, StepControl, Undamped,
    Workspace, integrate,
};
use std::f64::consts::PI;

/// `q'' = -ω² q + F cos(Ω t)`, from rest at `q = q0`.
struct Forced {
    omega: f64,
    force: f64,
    drive: f64,
}

impl SecondOrderSystem for Forced {
    fn dimension(&self) -> usize {
        1
    }
    fn accel(&self, t: f64, q: &[f64], out: &mut [f64]) {
        out[0] = -self.omega * self.omega * q[0] + self.force * (self.drive * t).cos();
    }
}

impl Forced {
    /// The exact solution from `q(0) = 1`, `q'(0) = 0`.
    fn exact(&self, t: f64) -> f64 {
        let (w, o) = (self.omega, self.drive);
        let amplitude = self.force / (w * w - o * o);
        (1.0 - amplitude) * (w * t).cos() + amplitude * (o * t).cos()
    }
}

/// `q'' = -ω² q - 2ζω q'`, exact: underdamped decay.
struct Damped {
    omega: f64,
    zeta: f64,
}

impl Damped {
    /// The exact solution from `q(0) = 1`, `q'(0) = 0`.
    fn exact(&self, t: f64) -> f64 {
        let decay = self.zeta * self.omega;
        let wd = self.omega * (1.0 - self.zeta * self.zeta).sqrt();
        (-decay * t).exp() * ((wd * t).cos() + decay / wd * (wd * t).sin())
    }
}

impl DampedSecondOrderSystem for Damped {
    fn dimension(&self) -> usize {
        1
    }
    fn accel(&self, _t: f64, q: &[f64], v: &[f64], out: &mut [f64]) {
        out[0] = -self.omega * self.omega * q[0] - 2.0 * self.zeta * self.omega * v[0];
    }
}

fn final_state<const S: usize>(
    system: &impl DampedSecondOrderSystem,
    tableau: &Tableau<S>,
    control: StepControl,
    t_end: f64,
    q0: &[f64],
    v0: &[f64],
) -> (Vec<f64>, rkn::Outcome) {
    let mut ws = Workspace::new(q0.len(), S);
    let outcome = integrate(
        system,
        tableau,
        control,
        0.0,
        t_end,
        q0,
        v0,
        &mut ws,
        &mut Ignore,
    )
    .unwrap();
    (ws.q().to_vec(), outcome)
}

/// The log2 ratio of errors under step halving, from the last pair.
fn observed_order(errors: &[f64]) -> f64 {
    let n = errors.len();
    (errors[n - 2] / errors[n - 1]).log2()
}

fn fixed_errors<const S: usize>(
    system: &impl DampedSecondOrderSystem,
    tableau: &Tableau<S>,
    exact: f64,
    t_end: f64,
    steps: &[f64],
) -> Vec<f64> {
    steps
        .iter()
        .map(|&h| {
            (final_state(
                system,
                tableau,
                StepControl::Fixed { step: h },
                t_end,
                &[1.0],
                &[0.0],
            )
            .0[0]
                - exact)
                .abs()
        })
        .collect()
}

#[test]
fn rkn4_order_is_four() {
    let cases = [
        Forced {
            omega: 2.0,
            force: 0.0,
            drive: 1.0,
        },
        Forced {
            omega: 2.0,
            force: 3.0,
            drive: 0.7,
        },
        Forced {
            omega: 2.0,
            force: 3.0,
            drive: 1.9,
        }, // near resonance
    ];
    let steps = [0.02, 0.01, 0.005];
    for case in &cases {
        let errors = fixed_errors(&Undamped(case), &RKN4, case.exact(10.0), 10.0, &steps);
        let order = observed_order(&errors);
        println!(
            "RKN4, F = {}, Ω = {}: observed order {order:.3}",
            case.force, case.drive
        );
        assert!(
            (3.8..=4.2).contains(&order),
            "Ω = {}: errors {errors:?}, order {order}",
            case.drive
        );
    }
}

/// The velocity stages of RKN4 keep the order for `q'' = f(t, q, q')`.
#[test]
fn rkn4_order_is_four_with_damping() {
    let system = Damped {
        omega: 3.0,
        zeta: 0.1,
    };
    let t = 5.0_f64;
    let exact = system.exact(t);
    let errors = fixed_errors(&system, &RKN4, exact, t, &[0.02, 0.01, 0.005]);
    let order = observed_order(&errors);
    println!("RKN4, damped: observed order {order:.3}");
    assert!(
        (3.8..=4.2).contains(&order),
        "errors {errors:?}, order {order}"
    );
}

/// Dormand-Prince in Nyström form keeps order five on a damped system, and
/// its embedded solution order four.
#[test]
fn dopri54_order_is_five_with_damping() {
    let system = Damped {
        omega: 3.0,
        zeta: 0.1,
    };
    let t = 5.0_f64;
    let exact = system.exact(t);
    let errors = fixed_errors(&system, &DOPRI54, exact, t, &[0.1, 0.05, 0.025]);
    let order = observed_order(&errors);
    println!("DOPRI5(4) as RKN, damped: observed order {order:.3}");
    assert!(
        (4.7..=5.3).contains(&order),
        "errors {errors:?}, order {order}"
    );
    // The embedded solution alone: the same tableau with b̂ as its weights.
    let embedded = Tableau {
        b_bar: DOPRI54.b_bar_hat,
        b: DOPRI54.b_hat,
        fsal: false,
        ..DOPRI54
    };
    let errors = fixed_errors(&system, &embedded, exact, t, &[0.1, 0.05, 0.025]);
    let order = observed_order(&errors);
    println!("DOPRI5(4)'s embedded solution, damped: observed order {order:.3}");
    assert!(
        (3.7..=4.3).contains(&order),
        "errors {errors:?}, order {order}"
    );
}

/// Under error control on a damped system, the error follows the
/// tolerance, and first-same-as-last saves one evaluation per step.
#[test]
fn dopri54_adaptive_error_follows_the_tolerance_with_damping() {
    let system = Damped {
        omega: 20.0,
        zeta: 0.05,
    };
    let t = 2.0_f64;
    let exact = system.exact(t);
    let mut errors = Vec::new();
    for tol in [1e-6, 1e-8, 1e-10] {
        let (q, outcome) = final_state(
            &system,
            &DOPRI54,
            StepControl::tolerance(tol),
            t,
            &[1.0],
            &[0.0],
        );
        let error = (q[0] - exact).abs();
        println!("DOPRI5(4), tolerance {tol:e}: error {error:.3e}");
        assert!(error <= 100.0 * tol, "tolerance {tol:e}: error {error:e}");
        let stats = outcome.stats;
        assert_eq!(
            stats.evaluations,
            1 + 6 * (stats.accepted + stats.rejected),
            "six new stages per step, the seventh reused"
        );
        errors.push(error);
    }
    let slope = (errors[0] / errors[2]).log10() / 4.0;
    assert!((0.7..=1.3).contains(&slope), "errors {errors:?}");
}

/// The pair's sixth-order solution, stepped at fixed sizes.
#[test]
fn rkn64_order_is_six() {
    let case = Forced {
        omega: 2.0,
        force: 3.0,
        drive: 1.9,
    };
    let errors = fixed_errors(
        &Undamped(&case),
        &DEP_RKN64,
        case.exact(10.0),
        10.0,
        &[0.2, 0.1, 0.05],
    );
    let order = observed_order(&errors);
    println!("RKN6(4) at fixed steps, near resonance: observed order {order:.3}");
    assert!(
        (5.7..=6.3).contains(&order),
        "errors {errors:?}, order {order}"
    );
}

/// Decoupled oscillators with frequencies spread over two decades, like a
/// plate's modes.
struct Spread(Vec<f64>);

impl SecondOrderSystem for Spread {
    fn dimension(&self) -> usize {
        self.0.len()
    }
    fn accel(&self, _t: f64, q: &[f64], out: &mut [f64]) {
        for ((o, q), w) in out.iter_mut().zip(q).zip(&self.0) {
            *o = -w * w * q;
        }
    }
}

#[test]
fn adaptive_error_is_proportional_to_tolerance() {
    let omegas = vec![1.0, 3.3, 11.0, 37.0, 100.0];
    let system = Spread(omegas.clone());
    let q0 = vec![1.0; 5];
    let v0 = vec![0.0; 5];
    let t_end = 3.0;
    let mut points = Vec::new();
    for tol in [1e-5, 1e-7, 1e-9, 1e-11] {
        let (q, outcome) = final_state(
            &Undamped(&system),
            &DEP_RKN64,
            StepControl::tolerance(tol),
            t_end,
            &q0,
            &v0,
        );
        let error = q
            .iter()
            .zip(&omegas)
            .map(|(q, w)| (q - (w * t_end).cos()).abs())
            .fold(0.0, f64::max);
        assert_eq!(outcome.t, t_end);
        points.push((tol.log10(), error.log10()));
    }
    // Least-squares slope of log error against log tolerance.
    let n = points.len() as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0, b + p.1));
    let sxx: f64 = points.iter().map(|p| p.0 * p.0).sum();
    let sxy: f64 = points.iter().map(|p| p.0 * p.1).sum();
    let slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    println!(
        "RKN6(4) on five frequencies 1..100: log-log slope of error against tolerance {slope:.3}"
    );
    assert!(
        (0.8..=1.3).contains(&slope),
        "slope {slope}, points {points:?}"
    );
    for (log_tol, log_err) in &points {
        assert!(
            log_err - log_tol <= 2.0,
            "error {} for tolerance {}",
            10f64.powf(*log_err),
            10f64.powf(*log_tol)
        );
    }
}

/// A Kepler orbit of eccentricity 0.5, 100 periods: energy and angular
/// momentum drift, for the record and bounded.
struct Kepler;

impl SecondOrderSystem for Kepler {
    fn dimension(&self) -> usize {
        2
    }
    fn accel(&self, _t: f64, q: &[f64], out: &mut [f64]) {
        let r3 = (q[0] * q[0] + q[1] * q[1]).powf(1.5);
        out[0] = -q[0] / r3;
        out[1] = -q[1] / r3;
    }
}

fn invariants(q: &[f64], v: &[f64]) -> (f64, f64) {
    let r = (q[0] * q[0] + q[1] * q[1]).sqrt();
    (
        0.5 * (v[0] * v[0] + v[1] * v[1]) - 1.0 / r,
        q[0] * v[1] - q[1] * v[0],
    )
}

#[test]
fn kepler_orbit_drift_is_small() {
    let e = 0.5_f64;
    let q0 = [1.0 - e, 0.0];
    let v0 = [0.0, ((1.0 + e) / (1.0 - e)).sqrt()];
    let (energy0, momentum0) = invariants(&q0, &v0);
    let t_end = 100.0 * 2.0 * PI;
    let mut ws = Workspace::new(2, 6);
    integrate(
        &Undamped(&Kepler),
        &DEP_RKN64,
        StepControl::tolerance(1e-10),
        0.0,
        t_end,
        &q0,
        &v0,
        &mut ws,
        &mut Ignore,
    )
    .unwrap();
    let (energy, momentum) = invariants(ws.q(), ws.v());
    let energy_drift = ((energy - energy0) / energy0).abs();
    let momentum_drift = ((momentum - momentum0) / momentum0).abs();
    println!(
        "RKN6(4), tol 1e-10, 100 orbits: energy drift {energy_drift:.2e}, angular momentum drift {momentum_drift:.2e}"
    );
    assert!(energy_drift <= 1e-7 && momentum_drift <= 1e-7);
    // And the orbit closes: after 100 periods the body is back at perihelion.
    assert!(
        (ws.q()[0] - q0[0]).abs() <= 1e-5 && ws.q()[1].abs() <= 1e-4,
        "{:?}",
        ws.q()
    );

    let mut ws = Workspace::new(2, 4);
    let control = StepControl::fraction_of_period(1.0 / 2000.0, 2.0 * PI);
    integrate(
        &Undamped(&Kepler),
        &RKN4,
        control,
        0.0,
        t_end,
        &q0,
        &v0,
        &mut ws,
        &mut Ignore,
    )
    .unwrap();
    let (energy, momentum) = invariants(ws.q(), ws.v());
    let (ed, md) = (
        ((energy - energy0) / energy0).abs(),
        ((momentum - momentum0) / momentum0).abs(),
    );
    println!(
        "RKN4, 2000 steps per orbit, 100 orbits: energy drift {ed:.2e}, angular momentum drift {md:.2e}"
    );
    assert!(ed <= 1e-6 && md <= 1e-6);
}

/// Between steps the dense output keeps the method's order: RKN4's error at
/// step midpoints falls like h⁴, RKN6(4)'s like h⁶ (quintic Hermite is exact
/// to O(h⁶)).
#[test]
fn dense_output_keeps_the_order() {
    let case = Forced {
        omega: 2.0,
        force: 3.0,
        drive: 0.7,
    };
    for (order, steps, low, high) in [
        (4, [0.04, 0.02, 0.01], 3.7, 4.3),
        (6, [0.2, 0.1, 0.05], 5.5, 6.5),
    ] {
        let mut errors = Vec::new();
        for h in steps {
            let mut worst = 0.0_f64;
            let mut observer = |step: &Step<'_>| {
                for theta in [0.25, 0.5, 0.8] {
                    let t = step.t0 + theta * step.h();
                    worst = worst.max((step.component(0, t).0 - case.exact(t)).abs());
                }
                Flow::Continue
            };
            let mut ws = Workspace::new(1, 6);
            let control = StepControl::Fixed { step: h };
            if order == 4 {
                integrate(
                    &Undamped(&case),
                    &RKN4,
                    control,
                    0.0,
                    8.0,
                    &[1.0],
                    &[0.0],
                    &mut ws,
                    &mut observer,
                )
                .unwrap();
            } else {
                integrate(
                    &Undamped(&case),
                    &DEP_RKN64,
                    control,
                    0.0,
                    8.0,
                    &[1.0],
                    &[0.0],
                    &mut ws,
                    &mut observer,
                )
                .unwrap();
            }
            errors.push(worst);
        }
        let observed = observed_order(&errors);
        println!("dense output, order-{order} method: observed order between steps {observed:.3}");
        assert!(
            (low..=high).contains(&observed),
            "order {order}: errors {errors:?}, observed {observed}"
        );
    }
}

/// The last step lands on the stop time exactly, the observer sees every
/// accepted step in order, and `Flow::Stop` stops.
#[test]
fn steps_are_contiguous_and_end_on_time() {
    let case = Forced {
        omega: 2.0,
        force: 0.0,
        drive: 1.0,
    };
    let t_end = 1.0 + 1e-3 * PI;
    for control in [
        StepControl::fraction_of_period(0.1, PI),
        StepControl::tolerance(1e-8),
    ] {
        let mut previous = 0.0;
        let mut count = 0;
        let mut observer = |step: &Step<'_>| {
            assert_eq!(step.t0, previous);
            assert!(step.t1 > step.t0);
            previous = step.t1;
            count += 1;
            Flow::Continue
        };
        let mut ws = Workspace::new(1, 6);
        let outcome = integrate(
            &Undamped(&case),
            &DEP_RKN64,
            control,
            0.0,
            t_end,
            &[1.0],
            &[0.0],
            &mut ws,
            &mut observer,
        )
        .unwrap();
        assert_eq!(outcome.t, t_end);
        assert_eq!(previous, t_end);
        assert_eq!(outcome.stats.accepted, count);
    }
    let mut seen = 0;
    let mut ws = Workspace::new(1, 4);
    let outcome = integrate(
        &Undamped(&case),
        &RKN4,
        StepControl::Fixed { step: 0.01 },
        0.0,
        1.0,
        &[1.0],
        &[0.0],
        &mut ws,
        &mut |_: &Step<'_>| {
            seen += 1;
            if seen == 3 {
                Flow::Stop
            } else {
                Flow::Continue
            }
        },
    )
    .unwrap();
    assert!(
        outcome.stopped_by_observer
            && outcome.stats.accepted == 3
            && (outcome.t - 0.03).abs() < 1e-15
    );
}

/// Bad inputs are typed errors.
#[test]
fn invalid_inputs_are_errors() {
    let case = Forced {
        omega: 2.0,
        force: 0.0,
        drive: 1.0,
    };
    let mut ws = Workspace::new(1, 6);
    let run = |control, ws: &mut Workspace| {
        integrate(
            &Undamped(&case),
            &RKN4,
            control,
            0.0,
            1.0,
            &[1.0],
            &[0.0],
            ws,
            &mut Ignore,
        )
    };
    assert!(run(StepControl::Fixed { step: 0.0 }, &mut ws).is_err());
    assert!(
        run(StepControl::tolerance(1e-8), &mut ws).is_err(),
        "RKN4 has no embedded solution"
    );
    let damped = Damped {
        omega: 1.0,
        zeta: 0.1,
    };
    assert!(
        integrate(
            &damped,
            &DEP_RKN64,
            StepControl::tolerance(1e-8),
            0.0,
            1.0,
            &[1.0],
            &[0.0],
            &mut ws,
            &mut Ignore
        )
        .is_err()
    );
    struct Blow;
    impl SecondOrderSystem for Blow {
        fn dimension(&self) -> usize {
            1
        }
        fn accel(&self, _t: f64, q: &[f64], out: &mut [f64]) {
            out[0] = q[0] * q[0] * q[0];
        }
    }
    // q'' = q³ from q = 1 blows up in finite time: an error, not a NaN.
    let result = integrate(
        &Undamped(&Blow),
        &DEP_RKN64,
        StepControl::tolerance(1e-8),
        0.0,
        10.0,
        &[1.0],
        &[0.0],
        &mut ws,
        &mut Ignore,
    );
    assert!(
        matches!(
            result,
            Err(rkn::RknError::StepTooSmall { .. }) | Err(rkn::RknError::NonFinite { .. })
        ),
        "{result:?}"
    );
}
