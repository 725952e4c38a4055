//! The systems the integrators solve: `q'' = f(t, q)` and, with damping,
//! `q'' = f(t, q, q')`.

/// A second-order system `q'' = f(t, q)`: the class Nyström methods serve.
pub trait SecondOrderSystem {
    /// Number of coordinates `q`.
    fn dimension(&self) -> usize;
    /// Writes `f(t, q)` into `out` (`out.len() == q.len() == dimension`).
    fn accel(&self, t: f64, q: &[f64], out: &mut [f64]);
}

/// A second-order system whose accelerations may depend on the velocities,
/// `q'' = f(t, q, q')`, as with damping.
pub trait DampedSecondOrderSystem {
    /// Number of coordinates `q`.
    fn dimension(&self) -> usize;
    /// Writes `f(t, q, v)` into `out`.
    fn accel(&self, t: f64, q: &[f64], v: &[f64], out: &mut [f64]);
    /// Whether `f` reads `v`. When it does not, stages that differ only in
    /// their velocity are evaluated once.
    fn velocity_dependent(&self) -> bool {
        true
    }
}

/// A [`SecondOrderSystem`] seen as a [`DampedSecondOrderSystem`] that ignores
/// the velocities.
#[derive(Debug, Clone, Copy)]
pub struct Undamped<'a, S: ?Sized>(pub &'a S);

impl<S: SecondOrderSystem + ?Sized> DampedSecondOrderSystem for Undamped<'_, S> {
    fn dimension(&self) -> usize {
        self.0.dimension()
    }
    fn accel(&self, t: f64, q: &[f64], _v: &[f64], out: &mut [f64]) {
        self.0.accel(t, q, out)
    }
    fn velocity_dependent(&self) -> bool {
        false
    }
}
