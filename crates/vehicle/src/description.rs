//! What a user writes: rigid bodies, front first, and the axles that carry
//! them, in SI units and positions in metres behind the front axle.
//!
//! The names and meanings are those of `[[vehicle.body]]` and
//! `[[vehicle.axle]]` in a bridgedyn config; [`Description::validate`] names
//! the offending key in that form (`vehicle.axle.1.track`).

use crate::VehicleError;

/// A rigid body: a cab, a truck's chassis, a semitrailer.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// `mass`, kg.
    pub mass: f64,
    /// `pitch_inertia`, kg m², about the centre of mass; used when the body
    /// pitches (axles at more than one position, or a hitch).
    pub pitch_inertia: f64,
    /// `roll_inertia`, kg m², about the centre of mass; used when one of the
    /// body's axles has `track > 0`.
    pub roll_inertia: f64,
    /// `centre`: the centre of mass, metres behind the front axle.
    pub centre: f64,
    /// `hitch`: for every body after the first, the articulation point that
    /// joins it to the body before, metres behind the front axle.
    pub hitch: Option<f64>,
}

/// An axle: one wheel on the centre line (`track = 0`) or two at
/// `±track/2`, each with half the axle's unsprung mass, suspension and tyre.
#[derive(Debug, Clone, PartialEq)]
pub struct Axle {
    /// `position`: metres behind the front axle (0 for the first).
    pub position: f64,
    /// `body`: the index of the body it carries.
    pub body: usize,
    /// `track`: wheel spacing, m; 0 = one wheel on the centre line.
    pub track: f64,
    /// `unsprung_mass`, kg per axle; 0 = no wheel mass and no tyre: the
    /// suspension bears on the deck.
    pub unsprung_mass: f64,
    /// `suspension_stiffness`, N/m per axle.
    pub suspension_stiffness: f64,
    /// `suspension_damping`, N s/m per axle.
    pub suspension_damping: f64,
    /// `tyre_stiffness`, N/m per axle (used when `unsprung_mass > 0`).
    pub tyre_stiffness: f64,
    /// `tyre_damping`, N s/m per axle (used when `unsprung_mass > 0`).
    pub tyre_damping: f64,
    /// `anti_roll_stiffness`, N m/rad: an anti-roll bar between the body's
    /// roll and the roll of the axle's two wheels; 0 = none.
    pub anti_roll_stiffness: f64,
}

/// A whole vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct Description {
    /// Front first.
    pub bodies: Vec<Body>,
    /// Front first: positions never decrease, and the first is 0.
    pub axles: Vec<Axle>,
}

/// The largest magnitude accepted for a length, m.
const MAX_LENGTH: f64 = 1e3;
/// The largest magnitude accepted for a mass, inertia, stiffness or damping.
const MAX_PROPERTY: f64 = 1e12;

impl Description {
    /// Checks every value's range and the references between bodies and axles.
    pub fn validate(&self) -> Result<(), VehicleError> {
        if self.bodies.is_empty() {
            return Err(VehicleError::Empty { what: "body" });
        }
        if self.axles.is_empty() {
            return Err(VehicleError::Empty { what: "axle" });
        }
        for (i, body) in self.bodies.iter().enumerate() {
            self.validate_body(i, body)?;
        }
        for (j, axle) in self.axles.iter().enumerate() {
            self.validate_axle(j, axle)?;
        }
        Ok(())
    }

    /// Whether body `i` pitches: it carries axles at more than one position,
    /// or a hitch joins it to another body.
    pub fn pitches(&self, i: usize) -> bool {
        let mut positions = self
            .axles
            .iter()
            .filter(|a| a.body == i)
            .map(|a| a.position);
        let first = positions.next();
        let spread = first.is_some_and(|p0| positions.any(|p| p != p0));
        let hitched = self.bodies[i].hitch.is_some()
            || self
                .bodies
                .get(i + 1)
                .is_some_and(|next| next.hitch.is_some());
        spread || hitched
    }

    /// Whether body `i` rolls: one of its axles has `track > 0`.
    pub fn rolls(&self, i: usize) -> bool {
        self.axles.iter().any(|a| a.body == i && a.track > 0.0)
    }

    fn validate_body(&self, i: usize, body: &Body) -> Result<(), VehicleError> {
        let key = |name: &str| format!("vehicle.body.{i}.{name}");
        positive(&key("mass"), body.mass, MAX_PROPERTY)?;
        length(&key("centre"), body.centre)?;
        let why = |error: VehicleError, reason: &str| match error {
            VehicleError::OutOfRange {
                key,
                value,
                expected,
            } => VehicleError::OutOfRange {
                key,
                value,
                expected: format!("{expected}: body {i} {reason}"),
            },
            other => other,
        };
        if self.pitches(i) {
            positive(&key("pitch_inertia"), body.pitch_inertia, MAX_PROPERTY)
                .map_err(|e| why(e, "pitches (it has axles at two positions or a hitch)"))?;
        }
        if self.rolls(i) {
            positive(&key("roll_inertia"), body.roll_inertia, MAX_PROPERTY)
                .map_err(|e| why(e, "rolls (one of its axles has track > 0)"))?;
        }
        match (i, body.hitch) {
            (0, Some(h)) => Err(out_of_range(
                key("hitch"),
                h,
                "must be absent: the first body has no hitch (a hitch joins a body to the one before it)",
            )),
            (0, None) => Ok(()),
            (_, None) => Err(VehicleError::OutOfRange {
                key: key("hitch"),
                value: "(missing)".into(),
                expected:
                    "is required: every body after the first needs a hitch, the point in metres \
                           behind the front axle that joins it to the body before"
                        .into(),
            }),
            (_, Some(h)) => length(&key("hitch"), h),
        }
    }

    fn validate_axle(&self, j: usize, axle: &Axle) -> Result<(), VehicleError> {
        let key = |name: &str| format!("vehicle.axle.{j}.{name}");
        self.validate_axle_geometry(j, axle)?;
        positive(
            &key("suspension_stiffness"),
            axle.suspension_stiffness,
            MAX_PROPERTY,
        )?;
        non_negative(
            &key("suspension_damping"),
            axle.suspension_damping,
            MAX_PROPERTY,
        )?;
        non_negative(&key("unsprung_mass"), axle.unsprung_mass, MAX_PROPERTY)?;
        if axle.unsprung_mass > 0.0 {
            positive(&key("tyre_stiffness"), axle.tyre_stiffness, MAX_PROPERTY)?;
            non_negative(&key("tyre_damping"), axle.tyre_damping, MAX_PROPERTY)?;
        }
        non_negative(
            &key("anti_roll_stiffness"),
            axle.anti_roll_stiffness,
            MAX_PROPERTY,
        )?;
        if axle.anti_roll_stiffness > 0.0 && (axle.track == 0.0 || axle.unsprung_mass == 0.0) {
            return Err(out_of_range(
                key("anti_roll_stiffness"),
                axle.anti_roll_stiffness,
                "must be 0 here: an anti-roll bar needs two wheels with their own mass \
                 (track > 0 and unsprung_mass > 0)",
            ));
        }
        Ok(())
    }

    fn validate_axle_geometry(&self, j: usize, axle: &Axle) -> Result<(), VehicleError> {
        let key = |name: &str| format!("vehicle.axle.{j}.{name}");
        if axle.body >= self.bodies.len() {
            return Err(VehicleError::OutOfRange {
                key: key("body"),
                value: axle.body.to_string(),
                expected: format!(
                    "must be an index of [[vehicle.body]], from 0 to {}",
                    self.bodies.len() - 1
                ),
            });
        }
        if j == 0 && axle.position != 0.0 {
            return Err(out_of_range(
                key("position"),
                axle.position,
                "must be 0: the first axle is the front axle",
            ));
        }
        length(&key("position"), axle.position)?;
        if j > 0 && axle.position < self.axles[j - 1].position {
            return Err(out_of_range(
                key("position"),
                axle.position,
                "must be no smaller than the axle before: axles are listed front first",
            ));
        }
        if !(0.0..=MAX_LENGTH).contains(&axle.track) {
            return Err(out_of_range(
                key("track"),
                axle.track,
                "must lie in [0, 1000] m",
            ));
        }
        Ok(())
    }
}

fn out_of_range(key: String, value: f64, expected: &str) -> VehicleError {
    VehicleError::OutOfRange {
        key,
        value: value.to_string(),
        expected: expected.into(),
    }
}

fn positive(key: &str, value: f64, max: f64) -> Result<(), VehicleError> {
    if value > 0.0 && value <= max {
        Ok(())
    } else {
        Err(out_of_range(
            key.into(),
            value,
            &format!("must be a positive number up to {max:e}"),
        ))
    }
}

fn non_negative(key: &str, value: f64, max: f64) -> Result<(), VehicleError> {
    if (0.0..=max).contains(&value) {
        Ok(())
    } else {
        Err(out_of_range(
            key.into(),
            value,
            &format!("must lie in [0, {max:e}]"),
        ))
    }
}

fn length(key: &str, value: f64) -> Result<(), VehicleError> {
    if value.abs() <= MAX_LENGTH {
        Ok(())
    } else {
        Err(out_of_range(
            key.into(),
            value,
            "must be a length within ±1000 m",
        ))
    }
}
