//! A seeded generator of valid configs for the property tests: the same
//! sample on every machine.
#![allow(dead_code)]

use bridgedyn::config::{self, Scenario};

/// splitmix64: a small, fixed generator for the sample of configs.
pub struct Random(pub u64);

impl Random {
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn log_uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.uniform(lo.ln(), hi.ln()).exp()
    }
    pub fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[(self.next() % items.len() as u64) as usize]
    }
}

const BASE: &str = "[bridge]\nspan = 20.0\nwidth = 10.0\ndx = 6.25e8\ndy = 6.25e6\nh = 2.5e7\nrho = 90.0\n\
[load]\nspeed_parameter = 0.174\nfrequency_ratio = 0.6\nmass_ratio = 1.0\n";

/// One random valid scenario: a paper bridge or a random orthotropic one,
/// any lane, patch, points, vehicle, mode set and integrator.
pub fn random_scenario(r: &mut Random) -> Scenario {
    scenario(r, false)
}

/// As [`random_scenario`], but under a tiny patch (1e-6 to 3e-3 of the
/// width) at a fast speed (α from 1 to 10), with the first point on the
/// lane: the near field, where the statics' series converge slowest.
pub fn random_small_patch_scenario(r: &mut Random) -> Scenario {
    scenario(r, true)
}

fn scenario(r: &mut Random, small_patch: bool) -> Scenario {
    let mut sets: Vec<String> = Vec::new();
    // The span over the width, for the lane's limit.
    let mut aspect = 2.0;
    match r.next() % 3 {
        0 => {}
        1 => {
            aspect = 1.0;
            sets.extend(
                [
                    "bridge.span=5",
                    "bridge.width=5",
                    "bridge.dx=6.25e6",
                    "bridge.dy=6.25e6",
                    "bridge.h=6.25e6",
                    "bridge.rho=60",
                ]
                .map(String::from),
            )
        }
        _ => {
            let span = r.uniform(5.0, 40.0);
            let width = span * r.uniform(0.3, 1.2);
            aspect = span / width;
            let dx = r.log_uniform(1e6, 1e9);
            let dy = dx * r.log_uniform(0.01, 1.0);
            let h = r.uniform(0.2, 1.5) * (dx * dy).sqrt();
            let d1 = if r.next().is_multiple_of(2) {
                0.0
            } else {
                0.3 * dy.min(0.9 * h)
            };
            sets.extend([
                format!("bridge.span={span}"),
                format!("bridge.width={width}"),
                format!("bridge.dx={dx}"),
                format!("bridge.dy={dy}"),
                format!("bridge.h={h}"),
                format!("bridge.d1={d1}"),
                format!("bridge.rho={}", r.uniform(50.0, 500.0)),
            ]);
        }
    }
    if r.next().is_multiple_of(4) {
        sets.push("bridge.model=beam".into());
    }
    let patch = if small_patch {
        r.log_uniform(1e-6, 3e-3)
    } else {
        *r.pick(&[0.01, 0.025, 0.05])
    };
    sets.push(format!("load.patch={patch}"));
    // The lane keeps the patch on the deck.
    let reach = 0.5 - patch * aspect;
    let lane = r.uniform(-reach, reach);
    sets.push(format!("load.lane={lane}"));
    let alpha = if small_patch {
        r.log_uniform(1.0, 10.0)
    } else {
        r.log_uniform(0.02, 10.0)
    };
    sets.push(format!("load.speed_parameter={alpha}"));
    let delta1 = if r.next().is_multiple_of(5) {
        0.0
    } else {
        r.uniform(0.05, 3.0)
    };
    sets.push(format!("load.frequency_ratio={delta1}"));
    sets.push(format!("load.mass_ratio={}", r.log_uniform(0.02, 4.0)));
    if delta1 > 0.0 {
        sets.push(format!("load.initial_oscillation={}", r.uniform(-1.0, 1.0)));
    }
    sets.push(
        r.pick(&["solver.m=[1]", "solver.m=[1, 2]", "solver.m=[1, 3]"])
            .to_string(),
    );
    sets.push(format!("solver.n={}", 1 + r.next() % 5));
    let first = if small_patch {
        lane
    } else {
        r.uniform(-0.5, 0.5)
    };
    sets.push(format!("output.points=[{first}, {}]", r.uniform(-0.5, 0.5)));
    if r.next().is_multiple_of(3) {
        sets.push(format!("solver.tolerance={:e}", r.log_uniform(1e-10, 1e-5)));
    } else {
        sets.push(format!("solver.step={}", r.log_uniform(0.02, 0.2)));
    }
    config::parse(BASE, "random.toml", &sets).unwrap_or_else(|e| panic!("{sets:?}: {e}"))
}

/// How many random cases a property test runs: the environment variable
/// `var` when it holds a count, else `default`.
pub fn case_count(var: &str, default: usize) -> usize {
    std::env::var(var)
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(default)
}

/// A preset at any lane, speed and start, on a level or rough road, with
/// linear or unilateral contact.
pub fn vehicle_case(r: &mut Random, sets: &mut Vec<String>) {
    sets.push(format!(
        "vehicle.preset=\"{}\"",
        r.pick(&vehicle::presets::NAMES)
    ));
    sets.push(format!("vehicle.lane={}", r.uniform(-0.25, 0.25)));
    sets.push(format!("vehicle.speed={}", r.uniform(8.0, 35.0)));
    sets.push(format!("vehicle.start={}", r.uniform(-8.0, 0.0)));
    match r.next() % 4 {
        0 => {}
        1 => sets.push(format!("road.class=\"{}\"", r.pick(&["A", "B", "C"]))),
        2 => {
            sets.push(format!("road.class=\"{}\"", r.pick(&["A", "B"])));
            sets.push("road.envelope=0.24".into());
            sets.push(format!("road.seed={}", r.next() % 1000));
        }
        _ => {
            let kind = r.pick(&["ramp", "cosine-bump", "joint", "step"]);
            sets.push(format!(
                "road.feature=[{{kind = \"{kind}\", position = {}, length = 0.5, height = {}}}]",
                r.uniform(2.0, 15.0),
                r.uniform(-0.01, 0.01)
            ));
            if r.next().is_multiple_of(2) {
                sets.push("road.envelope=0.24".into());
            }
        }
    }
    if r.next().is_multiple_of(4) {
        sets.push("solver.contact=\"unilateral\"".into());
    }
}

/// The paper's load: any lane, patch, α and δs.
pub fn load_case(r: &mut Random, sets: &mut Vec<String>) {
    let patch = *r.pick(&[0.01, 0.025, 0.05]);
    sets.push(format!("load.patch={patch}"));
    let reach = 0.5 - 2.0 * patch;
    sets.push(format!("load.lane={}", r.uniform(-reach, reach)));
    sets.push(format!("load.speed_parameter={}", r.log_uniform(0.02, 2.0)));
    let delta1 = if r.next().is_multiple_of(5) {
        0.0
    } else {
        r.uniform(0.1, 2.0)
    };
    sets.push(format!("load.frequency_ratio={delta1}"));
    sets.push(format!("load.mass_ratio={}", r.log_uniform(0.02, 1.0)));
    if delta1 > 0.0 {
        sets.push(format!("load.initial_oscillation={}", r.uniform(-0.5, 0.5)));
    }
}
