//! Fixtures shared by the integration tests: named plates covering the root
//! regimes of the y-equation, and the influence lines of a patch.

#![allow(dead_code)]

use plate_modes::Plate;
use quasistatic::{Patch, Point, PointLines, SeriesParams, influence_lines};

/// The paper's beam-and-slab bridge: complex roots.
pub fn beam_and_slab() -> (&'static str, Plate) {
    let plate = Plate::new(20.0, 10.0, 6.25e8, 6.25e6, 2.5e7, 0.0, 90.0).unwrap();
    ("beam-and-slab (complex roots)", plate)
}

/// An isotropic plate with ν = 0.3: exactly repeated roots, with `D1`.
pub fn isotropic() -> (&'static str, Plate) {
    let plate = Plate::new(5.0, 5.0, 1.0, 1.0, 1.0, 0.3, 1.0).unwrap();
    ("isotropic nu = 0.3 (repeated roots)", plate)
}

/// A plate whose torsional rigidity exceeds `sqrt(Dx Dy)`: distinct real roots.
pub fn torsion_stiff() -> (&'static str, Plate) {
    let plate = Plate::new(1.0, 1.5, 2.0, 1.0, 3.0, 0.2, 1.0).unwrap();
    ("torsion-stiff (distinct real roots)", plate)
}

/// The influence lines of `points` under a square patch of half-side
/// `half_side` on `lane`; panics naming the patch if the series fails.
pub fn lines(
    plate: &Plate,
    lane: f64,
    half_side: f64,
    points: &[Point],
    params: &SeriesParams,
) -> Vec<PointLines> {
    influence_lines(plate, &Patch { lane, half_side }, points, params)
        .unwrap_or_else(|err| panic!("lane {lane}, half side {half_side}: {err}"))
}
