//! Built-in vehicles, with their sources. Positions are metres behind the
//! front axle; stiffness, damping and unsprung mass are per axle (a tracked
//! axle splits them equally between its two wheels).
//!
//! The planar presets are VBI-2D's template vehicles as its
//! `A01_VBI_input_and_run.m` sets them (github.com/DanielCanteroNTNU/VBI-2D),
//! so that a user can compare like for like; `--set` of `track` and
//! `roll_inertia` makes them 3-D.

use crate::description::{Axle, Body, Description};

/// The names `vehicle.preset` accepts.
pub const NAMES: [&str; 5] = [
    "sprung-mass",
    "quarter-car",
    "two-axle-truck",
    "tractor-semitrailer",
    "full-car",
];

/// The preset called `name`, if there is one.
pub fn by_name(name: &str) -> Option<Description> {
    match name {
        "sprung-mass" => Some(sprung_mass()),
        "quarter-car" => Some(quarter_car()),
        "two-axle-truck" => Some(two_axle_truck()),
        "tractor-semitrailer" => Some(tractor_semitrailer()),
        "full-car" => Some(full_car()),
        _ => None,
    }
}

fn body(mass: f64, pitch_inertia: f64, centre: f64) -> Body {
    Body {
        mass,
        pitch_inertia,
        roll_inertia: 0.0,
        centre,
        hitch: None,
    }
}

/// A planar axle with the given unsprung mass, suspension `(k, c)` and
/// tyre `(k, c)`.
fn axle(
    position: f64,
    body: usize,
    unsprung_mass: f64,
    suspension: [f64; 2],
    tyre: [f64; 2],
) -> Axle {
    Axle {
        position,
        body,
        track: 0.0,
        unsprung_mass,
        suspension_stiffness: suspension[0],
        suspension_damping: suspension[1],
        tyre_stiffness: tyre[0],
        tyre_damping: tyre[1],
        anti_roll_stiffness: 0.0,
    }
}

/// VBI-2D's verification vehicle (`V01`/`V02`, also Yang and Yau's
/// benchmark): 5750 kg on an undamped 1.595e6 N/m spring, no unsprung mass.
pub fn sprung_mass() -> Description {
    Description {
        bodies: vec![body(5750.0, 0.0, 0.0)],
        axles: vec![axle(0.0, 0, 0.0, [1.595e6, 0.0], [0.0, 0.0])],
    }
}

/// VBI-2D `Vehicle_1`: a 10 t body on a 1 t axle.
pub fn quarter_car() -> Description {
    Description {
        bodies: vec![body(1.0e4, 0.0, 0.0)],
        axles: vec![axle(0.0, 0, 1.0e3, [1.0e6, 1.0e4], [1.0e6, 1.0e4])],
    }
}

/// VBI-2D `Vehicle_2`: a 10 t body pitching on two axles 4 m apart.
pub fn two_axle_truck() -> Description {
    let each = |position| axle(position, 0, 1.0e3, [1.0e6, 1.0e4], [1.0e6, 1.0e4]);
    Description {
        bodies: vec![body(1.0e4, 2.0e4, 2.0)],
        axles: vec![each(0.0), each(4.0)],
    }
}

/// VBI-2D `Vehicle_2A3`: a 40 t five-axle tractor and semitrailer. VBI-2D's
/// geometry (`ai = [0, 6.15]`, `bi = 2.15`, `dj = [−0.5, 2.5, 1.8, 2.9, 4]`
/// from each body's centre of mass) puts, behind the front axle, the
/// tractor's centre at 0.5, its axles at 0 and 3.0, the hitch at 2.65, the
/// trailer's centre at 8.8 and its axles at 10.6, 11.7 and 12.8.
pub fn tractor_semitrailer() -> Description {
    let tractor = body(4500.0, 4604.0, 0.5);
    let trailer = Body {
        hitch: Some(2.65),
        ..body(31450.0, 16302.0, 8.8)
    };
    let trailer_axle = |position| axle(position, 1, 750.0, [7.5e5, 1.0e3], [3.5e6, 1.0e4]);
    Description {
        bodies: vec![tractor, trailer],
        axles: vec![
            axle(0.0, 0, 700.0, [4.0e5, 1.0e3], [1.75e6, 1.0e4]),
            axle(3.0, 0, 1100.0, [1.0e6, 1.0e3], [3.5e6, 1.0e4]),
            trailer_axle(10.6),
            trailer_axle(11.7),
            trailer_axle(12.8),
        ],
    }
}

/// The 3-D car of Jian, Xia and Sun, Mech. Syst. Signal Process. 177 (2022)
/// 109155 (github.com/JxdEngineer/3D-Simulation-of-Vehicle-Bridge-Interaction):
/// 7 DOF, a 1040 kg body on two axles 3 m apart with a 1.8 m track. Per
/// wheel: unsprung 53 kg front and 76 kg rear, suspension 10000 and
/// 13000 N/m with 2000 N s/m, tyre 2e5 N/m with 430 N s/m; doubled here to
/// per axle. An anti-roll bar of 2.5e4 N m/rad on the front axle only
/// (`Simulation_VBI.m`, lines 65-106; its stiffness matrix has the bar on
/// wheels 1 and 2). Their matrix couples the bar to the body's roll with the
/// opposite sign of a bar's twist, so that it resists even a rigid roll of
/// the whole car; here the bar acts on the twist, `θ − (u₊ − u₋)/track`.
pub fn full_car() -> Description {
    let axle_3d = |position, unsprung_per_wheel: f64, suspension_per_wheel: f64| Axle {
        track: 1.8,
        ..axle(
            position,
            0,
            2.0 * unsprung_per_wheel,
            [2.0 * suspension_per_wheel, 2.0 * 2000.0],
            [2.0 * 2.0e5, 2.0 * 430.0],
        )
    };
    Description {
        bodies: vec![Body {
            roll_inertia: 1180.0,
            ..body(1040.0, 1580.0, 1.5)
        }],
        axles: vec![
            Axle {
                anti_roll_stiffness: 2.5e4,
                ..axle_3d(0.0, 53.0, 10000.0)
            },
            axle_3d(3.0, 76.0, 13000.0),
        ],
    }
}
