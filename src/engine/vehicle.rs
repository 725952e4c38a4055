//! The vehicle a crossing carries: a `[vehicle]` assembled by
//! `crates/vehicle`, or the seed paper's `[load]` as a one-axle vehicle.
//!
//! The paper's load is a mass `M` on a spring `k` whose lower end follows
//! the deck under its patch (eqs. 7-8 of the seed, with the `ρ` eq. 7
//! omits): one body on one axle, no unsprung mass, no damper, so that the
//! contact force is `R = M g + k (z − W)`. With `δ1 = 0` (`k = 0`) it is the
//! moving constant force `M g`, a vehicle without degrees of freedom
//! ([`vehicle::Vehicle::point_load`]). Its nondimensional parameters
//! resolve through the bridge's fundamental `p_11`:
//!
//! $$ v = \frac{2 a α}{T} = \frac{a α p_{11}}{π}, \quad k = M (δ_1 p_{11})^2, \quad
//!    M = δ_2 ρ a b, \quad z(0) = δ_3 \frac{M g}{k}, $$
//!
//! and it enters at `x = 0` at `t = 0` with the bridge at rest and `z'(0) = 0`.

use crate::Error;
use crate::config::{ConfigError, Scenario, Vehicle as PaperVehicle, VehicleSpeed};
use std::f64::consts::PI;

/// The vehicle of one crossing, in the config's units.
#[derive(Debug, Clone)]
pub struct CrossingVehicle {
    /// Its equations of motion and wheels.
    pub model: vehicle::Vehicle,
    /// `vehicle.preset`, if one was named.
    pub preset: Option<String>,
    /// Each axle's distance behind the front axle.
    pub axle_positions: Vec<f64>,
    /// `v`.
    pub speed: f64,
    /// `c/b` of its centre line.
    pub lane: f64,
    /// The front axle's `x` at `t = 0`.
    pub start: f64,
    /// `e/a` of each wheel's patch.
    pub patch: f64,
    /// `g`.
    pub g: f64,
    /// `q(0)` less the static equilibrium on the road: the paper's `z₀`
    /// (`δ3`); zero for a `[vehicle]`.
    pub initial_offset: Vec<f64>,
}

impl CrossingVehicle {
    /// The vehicle of `scenario`, on a bridge of fundamental `p11`.
    pub fn of(scenario: &Scenario, p11: f64) -> Result<Self, Error> {
        match &scenario.vehicle {
            Some(config) => {
                let model = vehicle::Vehicle::new(&config.description, config.g)
                    .map_err(|e| Error::Config(ConfigError::Vehicle(e)))?;
                let speed = match config.speed {
                    Some(VehicleSpeed::Physical(v)) => v,
                    Some(VehicleSpeed::Parameter(alpha)) => {
                        scenario.plate.span() * alpha * p11 / PI
                    }
                    None => {
                        return Err(Error::Usage(
                            "vehicle.speed is missing: give vehicle.speed (m/s) or \
                             vehicle.speed_parameter"
                                .into(),
                        ));
                    }
                };
                let dofs = model.dofs.len();
                Ok(Self {
                    model,
                    preset: config.preset.clone(),
                    axle_positions: config
                        .description
                        .axles
                        .iter()
                        .map(|a| a.position)
                        .collect(),
                    speed,
                    lane: config.lane,
                    start: config.start,
                    patch: config.patch,
                    g: config.g,
                    initial_offset: vec![0.0; dofs],
                })
            }
            None => Self::of_load(scenario, p11),
        }
    }

    /// The paper's `[load]` (module docs).
    fn of_load(scenario: &Scenario, p11: f64) -> Result<Self, Error> {
        let load = &scenario.load;
        let plate = &scenario.plate;
        let rho_ab = plate.rho() * plate.span() * plate.width();
        let (mass, stiffness, speed, z0) = match load.vehicle {
            Some(PaperVehicle::Nondimensional {
                speed_parameter,
                frequency_ratio,
                mass_ratio,
                initial_oscillation,
            }) => {
                let mass = mass_ratio * rho_ab;
                let omega = frequency_ratio * p11;
                let z0 = if omega > 0.0 {
                    initial_oscillation * load.g / (omega * omega)
                } else {
                    0.0
                };
                (
                    mass,
                    mass * omega * omega,
                    plate.span() * speed_parameter * p11 / PI,
                    z0,
                )
            }
            Some(PaperVehicle::Physical {
                mass,
                stiffness,
                speed,
                initial_displacement,
            }) => (mass, stiffness, speed, initial_displacement),
            None => {
                return Err(Error::Config(ConfigError::Missing {
                    key: "load",
                    meaning: "the config has no vehicle: give [load] speed_parameter, \
                              frequency_ratio and mass_ratio (and initial_oscillation), or \
                              mass, stiffness and speed (and initial_displacement); or a \
                              [vehicle]",
                }));
            }
        };
        let model = vehicle::Vehicle::point_load(mass, stiffness, load.g);
        let initial_offset = if model.dofs.is_empty() {
            Vec::new()
        } else {
            vec![z0]
        };
        Ok(Self {
            model,
            preset: None,
            axle_positions: vec![0.0],
            speed,
            lane: load.lane,
            start: 0.0,
            patch: load.patch,
            g: load.g,
            initial_offset,
        })
    }

    /// Each wheel's lane, `y/b`, on a deck `width` wide.
    pub fn wheel_lanes(&self, width: f64) -> Vec<f64> {
        self.model
            .wheels
            .iter()
            .map(|w| self.lane + w.offset / width)
            .collect()
    }

    /// The paper's parameters of this vehicle on a bridge of fundamental
    /// `p11` and mass `rho_ab`, `[α, δ1, δ2, δ3]`: `α = vT/(2a)` with
    /// `T = 2π/p_11`, `δ1 = ω/p_11`, `δ2 = M/(ρab)`, `δ3 = z₀ k/(M g)`,
    /// from its first (bounce) frequency and its weight.
    pub fn paper_parameters(&self, span: f64, p11: f64, rho_ab: f64) -> [f64; 4] {
        let omega2 = match self.model.dofs.len() {
            0 => 0.0,
            _ => self.model.stiffness[(0, 0)] / self.model.mass[(0, 0)],
        };
        let mass = self.model.weight / self.g;
        let z0 = self.initial_offset.first().copied().unwrap_or(0.0);
        [
            self.speed * PI / (span * p11),
            omega2.sqrt() / p11,
            mass / rho_ab,
            z0 * omega2 / self.g,
        ]
    }

    /// The number of wheels.
    pub fn wheels(&self) -> usize {
        self.model.wheels.len()
    }
}
