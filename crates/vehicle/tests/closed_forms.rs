//! The assembled vehicles against hand calculations done another way:
//! two-mass closed forms for frequencies, the lever rule and a force-method
//! solution for static axle loads, and the peers' own numbers: VBI-2D's
//! `B45_VehicleModel.m` and `B08_VehFreq.m` run under Octave on its template
//! vehicles (commit 1d36c83 of github.com/DanielCanteroNTNU/VBI-2D), and the
//! full car of github.com/JxdEngineer/3D-Simulation-of-Vehicle-Bridge-Interaction
//! (commit 6fbdc61), with its anti-roll bar acting on the twist.

use vehicle::{Axle, Body, Description, Dof, Vehicle, VehicleError, presets};

const G: f64 = 9.81;

/// The two roots in Hz of `det([[k1, −k1], [−k1, k1 + k2]] − ω² diag(m1, m2))`:
/// a mass `m1` on a spring `k1` to a mass `m2` on a spring `k2` to ground.
fn two_mass_hz(m1: f64, m2: f64, k1: f64, k2: f64) -> [f64; 2] {
    let (a, b, c) = (m1 * m2, -(k1 * m2 + (k1 + k2) * m1), k1 * k2);
    let disc = (b * b - 4.0 * a * c).sqrt();
    let hz = |w2: f64| w2.sqrt() / (2.0 * std::f64::consts::PI);
    [hz((-b - disc) / (2.0 * a)), hz((-b + disc) / (2.0 * a))]
}

fn close(actual: f64, expected: f64, rel: f64) -> bool {
    (actual - expected).abs() <= rel * expected.abs()
}

fn assert_all_close(actual: &[f64], expected: &[f64], rel: f64, what: &str) {
    assert_eq!(
        actual.len(),
        expected.len(),
        "{what}: {actual:?} against {expected:?}"
    );
    for (a, e) in actual.iter().zip(expected) {
        assert!(
            close(*a, *e, rel),
            "{what}: {actual:?} against {expected:?}"
        );
    }
}

#[test]
fn the_papers_sprung_mass_is_one_spring_and_mass() {
    let sprung = Vehicle::new(&presets::sprung_mass(), G).unwrap();
    assert_eq!(sprung.dofs, vec![Dof::Bounce { body: 0 }]);
    let omega = (1.595e6f64 / 5750.0).sqrt();
    assert_all_close(
        &sprung.frequencies_hz(),
        &[omega / (2.0 * std::f64::consts::PI)],
        1e-14,
        "f",
    );
    assert_eq!(sprung.wheels.len(), 1);
    assert_eq!(sprung.wheels[0].stiffness, 1.595e6);
    assert!(close(sprung.wheels[0].static_load, 5750.0 * G, 1e-14));
}

#[test]
fn quarter_car_frequencies_match_the_closed_form_and_vbi2d() {
    let car = Vehicle::new(&presets::quarter_car(), G).unwrap();
    let expected = two_mass_hz(1.0e4, 1.0e3, 1.0e6, 1.0e6);
    assert_all_close(&car.frequencies_hz(), &expected, 1e-12, "quarter car");
    // VBI-2D's Vehicle_1, as quoted to three figures: 1.11 and 7.21 Hz.
    assert_all_close(
        &car.frequencies_hz(),
        &[1.11, 7.21],
        5e-3,
        "VBI-2D Vehicle_1",
    );
    assert!(close(car.static_axle_loads()[0], 1.1e4 * G, 1e-14));
}

#[test]
fn two_axle_truck_matches_the_lever_rule_and_vbi2d() {
    let truck = Vehicle::new(&presets::two_axle_truck(), G).unwrap();
    // VBI-2D's Vehicle_2, as quoted to three figures.
    assert_all_close(
        &truck.frequencies_hz(),
        &[1.55, 2.14, 7.30, 7.50],
        5e-3,
        "Vehicle_2",
    );
    // A body of 10 t centred 2 m behind the front axle, axles 4 m apart.
    let lever = [1.0e4 * G * 0.5 + 1.0e3 * G, 1.0e4 * G * 0.5 + 1.0e3 * G];
    assert_all_close(&truck.static_axle_loads(), &lever, 1e-12, "axle loads");
}

/// The tractor-semitrailer with its tridem replaced by one axle at 12.8 m
/// is statically determinate: the lever rule gives the hitch force and every
/// axle load.
#[test]
fn a_determinate_articulated_truck_matches_the_lever_rule() {
    let mut truck = presets::tractor_semitrailer();
    truck.axles.truncate(2);
    truck.axles.push(Axle {
        position: 12.8,
        ..presets::tractor_semitrailer().axles[4].clone()
    });
    let loads = Vehicle::new(&truck, G).unwrap().static_axle_loads();
    let (tractor, trailer) = (4500.0 * G, 31450.0 * G);
    let hitch = trailer * (12.8 - 8.8) / (12.8 - 2.65);
    let rear = (tractor * 0.5 + hitch * 2.65) / 3.0;
    let front = tractor + hitch - rear;
    let lever = [
        front + 700.0 * G,
        rear + 1100.0 * G,
        trailer - hitch + 750.0 * G,
    ];
    assert_all_close(&loads, &lever, 1e-12, "lever rule");
}

/// The real tractor-semitrailer is statically indeterminate on its tridem.
/// A force-method solution: each body rigid, each axle's suspension force
/// `S = k_eq (y − m g / k_t)` from the body's deflection `y` above it, with
/// `k_eq` the suspension and tyre in series; unknowns the two bodies'
/// deflection lines and the hitch force; equations the two bodies' force
/// and moment balances and continuity at the hitch.
#[test]
fn the_tractor_semitrailer_matches_a_force_method_solution() {
    let preset = presets::tractor_semitrailer();
    let loads = Vehicle::new(&preset, G).unwrap().static_axle_loads();
    let hitch_x = preset.bodies[1].hitch.unwrap();
    // Unknowns: [A0, B0, A1, B1, H]; body i deflects by A_i + B_i x.
    let mut a = nalgebra::DMatrix::<f64>::zeros(5, 5);
    let mut rhs = nalgebra::DVector::<f64>::zeros(5);
    let (tractor, trailer) = (preset.bodies[0].mass * G, preset.bodies[1].mass * G);
    rhs[0] = tractor; // Σ S = W0 + H (H: the trailer's push down on the hitch)
    a[(0, 4)] = -1.0;
    rhs[1] = tractor * preset.bodies[0].centre; // Σ S x = W0 c0 + H xh
    a[(1, 4)] = -hitch_x;
    rhs[2] = trailer; // Σ S + H = W1
    a[(2, 4)] = 1.0;
    rhs[3] = trailer * (preset.bodies[1].centre - hitch_x); // Σ S (x − xh) = W1 (c1 − xh)
    for axle in &preset.axles {
        let k_eq = 1.0 / (1.0 / axle.suspension_stiffness + 1.0 / axle.tyre_stiffness);
        let offset = k_eq * axle.unsprung_mass * G / axle.tyre_stiffness;
        let (force_row, moment_row, arm) = if axle.body == 0 {
            (0, 1, axle.position)
        } else {
            (2, 3, axle.position - hitch_x)
        };
        let columns = [2 * axle.body, 2 * axle.body + 1];
        for (row, lever) in [(force_row, 1.0), (moment_row, arm)] {
            a[(row, columns[0])] += lever * k_eq;
            a[(row, columns[1])] += lever * k_eq * axle.position;
            rhs[row] += lever * offset;
        }
    }
    // Continuity: A0 + B0 xh = A1 + B1 xh.
    a[(4, 0)] = 1.0;
    a[(4, 1)] = hitch_x;
    a[(4, 2)] = -1.0;
    a[(4, 3)] = -hitch_x;
    let solution = a.lu().solve(&rhs).unwrap();
    let expected: Vec<f64> = preset
        .axles
        .iter()
        .map(|axle| {
            let k_eq = 1.0 / (1.0 / axle.suspension_stiffness + 1.0 / axle.tyre_stiffness);
            let y = solution[2 * axle.body] + solution[2 * axle.body + 1] * axle.position;
            k_eq * (y - axle.unsprung_mass * G / axle.tyre_stiffness) + axle.unsprung_mass * G
        })
        .collect();
    assert_all_close(&loads, &expected, 1e-10, "force method");
    let total: f64 = loads.iter().sum();
    assert!(close(total, 40_000.0 * G, 1e-13), "weight {total}");
}

#[test]
fn the_tractor_semitrailer_matches_vbi2d() {
    let truck = Vehicle::new(&presets::tractor_semitrailer(), G).unwrap();
    assert_eq!(truck.dofs.len(), 8);
    let loads = [55162.2066, 105278.2788, 78252.4774, 77319.8382, 76387.1989];
    assert_all_close(
        &truck.static_axle_loads(),
        &loads,
        1e-9,
        "Vehicle_2A3 loads",
    );
    let hz = [
        1.41055, 1.58908, 5.23508, 8.85083, 10.5353, 11.9807, 11.9817, 12.1271,
    ];
    assert_all_close(
        &truck.frequencies_hz(),
        &hz,
        1e-5,
        "Vehicle_2A3 frequencies",
    );
}

/// A one-axle car with two wheels and an anti-roll bar separates into a
/// symmetric quarter car and an antisymmetric roll pair: body roll
/// inertia `I` on a spring `k_s t²/4 + k_ar` to the wheels' roll inertia
/// `m t²/4`, on the tyres' `k_t t²/4`.
#[test]
fn a_tracked_axle_separates_into_bounce_and_roll_closed_forms() {
    let (mass, roll_inertia, unsprung, ks, kt, bar, track) =
        (800.0, 400.0, 100.0, 4.0e4, 4.0e5, 2.5e4, 1.6);
    let car = Description {
        bodies: vec![Body {
            mass,
            pitch_inertia: 0.0,
            roll_inertia,
            centre: 0.0,
            hitch: None,
        }],
        axles: vec![Axle {
            position: 0.0,
            body: 0,
            track,
            unsprung_mass: unsprung,
            suspension_stiffness: ks,
            suspension_damping: 1.0e3,
            tyre_stiffness: kt,
            tyre_damping: 100.0,
            anti_roll_stiffness: bar,
        }],
    };
    let car = Vehicle::new(&car, G).unwrap();
    assert_eq!(car.dofs.len(), 4);
    let t2 = track * track / 4.0;
    let mut expected = two_mass_hz(mass, unsprung, ks, kt).to_vec();
    expected.extend(two_mass_hz(
        roll_inertia,
        unsprung * t2,
        ks * t2 + bar,
        kt * t2,
    ));
    expected.sort_by(f64::total_cmp);
    assert_all_close(&car.frequencies_hz(), &expected, 1e-10, "bounce and roll");
    let loads: Vec<f64> = car.wheels.iter().map(|w| w.static_load).collect();
    assert_all_close(
        &loads,
        &[(mass + unsprung) * G / 2.0; 2],
        1e-13,
        "wheel loads",
    );
}

#[test]
fn the_full_car_is_symmetric_across_its_track() {
    let car = Vehicle::new(&presets::full_car(), G).unwrap();
    assert_eq!(car.dofs.len(), 7);
    assert_eq!(car.wheels.len(), 4);
    for pair in car.wheels.chunks(2) {
        assert_eq!(pair[0].offset, -pair[1].offset);
        assert!(close(pair[0].static_load, pair[1].static_load, 1e-13));
    }
    // The centre of mass is midway between the axles.
    let loads = car.static_axle_loads();
    assert!(close(loads[0], (520.0 + 106.0) * G, 1e-12), "{loads:?}");
    assert!(close(loads[1], (520.0 + 152.0) * G, 1e-12), "{loads:?}");
    // Jian, Xia and Sun's matrices with the bar on the twist: 3070.53 N per
    // front wheel and 3296.16 N per rear wheel at g = 9.81.
    let wheels: Vec<f64> = car.wheels.iter().map(|w| w.static_load).collect();
    assert_all_close(
        &wheels,
        &[3070.53, 3070.53, 3296.16, 3296.16],
        2e-6,
        "wheel loads",
    );
    let hz = [
        1.00614, 1.09887, 1.26930, 8.42731, 8.43146, 10.0212, 10.3847,
    ];
    assert_all_close(&car.frequencies_hz(), &hz, 1e-5, "full car");
}

#[test]
fn a_body_with_nothing_under_it_is_a_mechanism() {
    let mut truck = presets::tractor_semitrailer();
    truck.axles.truncate(2);
    let error = Vehicle::new(&truck, G).unwrap_err();
    assert!(matches!(error, VehicleError::Mechanism { .. }), "{error}");
    assert!(error.to_string().contains("body 1 pitch"), "{error}");
}

#[test]
fn invalid_values_name_their_key() {
    let mut truck = presets::tractor_semitrailer();
    truck.axles[1].track = -1.0;
    let message = Vehicle::new(&truck, G).unwrap_err().to_string();
    assert!(
        message.starts_with("vehicle.axle.1.track = -1"),
        "{message}"
    );
    let mut truck = presets::tractor_semitrailer();
    truck.bodies[1].hitch = None;
    let message = Vehicle::new(&truck, G).unwrap_err().to_string();
    assert!(message.starts_with("vehicle.body.1.hitch"), "{message}");
    let mut truck = presets::two_axle_truck();
    truck.axles[1].position = f64::NAN;
    let message = Vehicle::new(&truck, G).unwrap_err().to_string();
    assert!(
        message.starts_with("vehicle.axle.1.position = NaN"),
        "{message}"
    );
}

/// The paper's `[load]` as a vehicle: one bounce at `sqrt(k/M)/2π` carrying
/// `M g` on its wheel, and with `k = 0` a moving force with no DOF.
#[test]
fn a_point_load_is_the_papers_sprung_mass_or_a_moving_force() {
    let (mass, stiffness) = (18000.0, 27_396_306.853_313_178);
    let sprung = Vehicle::point_load(mass, stiffness, G);
    let same = Vehicle::new(&one_spring_and_mass(mass, stiffness), G).unwrap();
    assert_eq!(sprung.dofs, same.dofs);
    assert_eq!(sprung.mass, same.mass);
    assert_eq!(sprung.stiffness, same.stiffness);
    assert_eq!(sprung.wheels[0].contact, same.wheels[0].contact);
    assert!(close(
        sprung.wheels[0].static_load,
        same.wheels[0].static_load,
        1e-15
    ));
    let omega = (stiffness / mass).sqrt();
    assert_all_close(
        &sprung.frequencies_hz(),
        &[omega / (2.0 * std::f64::consts::PI)],
        1e-14,
        "f",
    );
    let force = Vehicle::point_load(mass, 0.0, G);
    assert!(force.dofs.is_empty());
    assert!(force.frequencies_hz().is_empty());
    assert_eq!(force.wheels.len(), 1);
    assert_eq!(force.wheels[0].static_load, mass * G);
    assert_eq!(force.wheels[0].stiffness, 0.0);
    assert_eq!(force.static_axle_loads(), vec![mass * G]);
}

fn one_spring_and_mass(mass: f64, stiffness: f64) -> Description {
    Description {
        bodies: vec![Body {
            mass,
            pitch_inertia: 0.0,
            roll_inertia: 0.0,
            centre: 0.0,
            hitch: None,
        }],
        axles: vec![Axle {
            position: 0.0,
            body: 0,
            track: 0.0,
            unsprung_mass: 0.0,
            suspension_stiffness: stiffness,
            suspension_damping: 0.0,
            tyre_stiffness: 0.0,
            tyre_damping: 0.0,
            anti_roll_stiffness: 0.0,
        }],
    }
}
