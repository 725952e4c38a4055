//! From a validated scenario to a crossing ready to run: the deck its
//! wheels need (shared by every case of a study with the same key), its
//! vehicle, and its road.

use super::crossing::Crossing;
use super::deck::{Deck, distinct};
use super::vehicle::CrossingVehicle;
use crate::Error;
use crate::bridge::retained_modes;
use crate::config::{ConfigError, Scenario};
use std::sync::Arc;

/// Each wheel's lane, `y/b`: the `[vehicle]`'s wheels about its centre line,
/// or the paper's one load on its lane.
pub fn wheel_lanes(scenario: &Scenario) -> Result<Vec<f64>, Error> {
    let width = scenario.plate.width();
    Ok(match &scenario.vehicle {
        Some(config) => vehicle::Vehicle::new(&config.description, config.g)
            .map_err(|e| Error::Config(ConfigError::Vehicle(e)))?
            .wheels
            .iter()
            .map(|w| config.lane + w.offset / width)
            .collect(),
        None => vec![scenario.load.lane],
    })
}

/// The vehicle's centre line and patch, `(c/b, e/a)`.
fn centre_and_patch(scenario: &Scenario) -> (f64, f64) {
    match &scenario.vehicle {
        Some(config) => (config.lane, config.patch),
        None => (scenario.load.lane, scenario.load.patch),
    }
}

/// What decides a scenario's deck: two scenarios with the same key share
/// one. Numbers print in their shortest round-trip form, so equal keys
/// mean equal decks.
pub fn deck_key(scenario: &Scenario) -> Result<String, Error> {
    let (centre, patch) = centre_and_patch(scenario);
    Ok(format!(
        "{:?}|{:?}|{:?}|{centre:?}|{patch:?}|{:?}|{:?}|{:?}",
        scenario.plate,
        scenario.model,
        distinct(&wheel_lanes(scenario)?),
        scenario.output.points,
        retained_modes(scenario),
        scenario.solver.series_tolerance
    ))
}

/// The deck of `scenario`'s wheels.
pub fn deck(scenario: &Scenario) -> Result<Deck, Error> {
    let lanes = distinct(&wheel_lanes(scenario)?);
    let (centre, patch) = centre_and_patch(scenario);
    let retained = retained_modes(scenario);
    let probe = super::truncation::probe_modes(scenario, &retained);
    Deck::new(scenario, (&lanes, centre), patch, &retained, &probe)
}

/// The crossing of `scenario` on `deck` (its [`deck`], perhaps shared).
pub fn crossing_on(deck: Arc<Deck>, scenario: &Scenario) -> Result<Crossing, Error> {
    let vehicle = CrossingVehicle::of(scenario, deck.fundamental)?;
    let surface = crate::surface::build(scenario)?;
    Crossing::new(deck, scenario, vehicle, surface)
}

/// The crossing of `scenario`, its deck built for it alone.
pub fn crossing(scenario: &Scenario) -> Result<Crossing, Error> {
    crossing_on(Arc::new(deck(scenario)?), scenario)
}
