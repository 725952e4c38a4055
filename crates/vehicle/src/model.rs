//! The assembled vehicle: independent degrees of freedom `q`, measured from
//! static equilibrium and positive downward, and its equations of motion on
//! the surface displacements `r_w` under its wheels (positive downward):
//!
//! ```text
//! M q'' + C q' + K q = Σ_w e_w (k_w r_w + c_w r_w'),
//! F_w = F_w,static + k_w (e_wᵀ q − r_w) + c_w (e_wᵀ q' − r_w'),
//! ```
//!
//! where `e_w` maps `q` to the displacement of the point that bears on the
//! surface (the wheel's own mass, or the body point above it when the axle
//! has no unsprung mass), `k_w, c_w` are the tyre's (or that suspension's)
//! share, and `F_w` is the wheel's contact force, compression positive. `K`
//! is the stiffness on a rigid road: it includes the contact springs.
//!
//! Each element is a spring or damper between two points; its energy
//! `½ k (aᵀu − bᵀu)²` over the unconstrained coordinates `u` (every body's
//! bounce, pitch and roll, then the wheels) gives `k (a − b)(a − b)ᵀ`. A hitch
//! makes the two bodies' displacements equal at the articulation point; the
//! later body's bounce is eliminated, `u = T q`, so `M = Tᵀ M_u T`, and so
//! for `C` and `K` (Lagrange's equations with holonomic constraints).
//! A body point `d` metres behind the front axle and `η` to the side (`+y`)
//! moves down by `z + (d − centre) φ + η θ`: positive pitch lowers the
//! back, positive roll lowers the `+y` side.
//!
//! This is the formulation VBI-2D generates with VEqMon2D for its planar
//! vehicles (Cantero, SoftwareX 19 (2022) 101113; `Vehicle_equations/` of
//! github.com/DanielCanteroNTNU/VBI-2D), with the contact force of its
//! `B50_ContactForce.m`, extended across the track as in the 3-D car of Jian,
//! Xia and Sun, Mech. Syst. Signal Process. 177 (2022) 109155.

use crate::VehicleError;
use crate::description::{Axle, Description};
use nalgebra::{DMatrix, DVector};

/// One independent degree of freedom.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dof {
    /// Vertical displacement of a body's centre of mass, m, down positive.
    Bounce { body: usize },
    /// Rotation of a body about the lateral axis, rad; positive lowers its back.
    Pitch { body: usize },
    /// Rotation of a body about its centre line, rad; positive lowers its `+y` side.
    Roll { body: usize },
    /// Vertical displacement of a wheel's unsprung mass, m, down positive;
    /// `side` is +1 (`+y`), −1 (`−y`) or 0 (on the centre line).
    Wheel { axle: usize, side: i8 },
}

impl std::fmt::Display for Dof {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Dof::Bounce { body } => write!(f, "body {body} bounce"),
            Dof::Pitch { body } => write!(f, "body {body} pitch"),
            Dof::Roll { body } => write!(f, "body {body} roll"),
            Dof::Wheel { axle, side: 0 } => write!(f, "axle {axle} wheel"),
            Dof::Wheel { axle, side } if side > 0 => write!(f, "axle {axle} wheel +y"),
            Dof::Wheel { axle, .. } => write!(f, "axle {axle} wheel -y"),
        }
    }
}

/// A wheel's contact with the surface.
#[derive(Debug, Clone, PartialEq)]
pub struct Wheel {
    /// The axle it belongs to.
    pub axle: usize,
    /// +1, −1, or 0 for the one wheel of a `track = 0` axle.
    pub side: i8,
    /// Metres behind the front axle.
    pub position: f64,
    /// Lateral offset from the vehicle's centre line, m (`+y` positive).
    pub offset: f64,
    /// `e_w`: the displacement of the bearing point is `e_wᵀ q`.
    pub contact: DVector<f64>,
    /// `k_w`, N/m: the tyre's share, or the suspension's without unsprung mass.
    pub stiffness: f64,
    /// `c_w`, N s/m.
    pub damping: f64,
    /// `F_w,static`, N: the contact force at rest on a level rigid road.
    pub static_load: f64,
}

/// The assembled vehicle.
#[derive(Debug, Clone)]
pub struct Vehicle {
    /// The independent degrees of freedom, in the order of `q`.
    pub dofs: Vec<Dof>,
    /// `M`, kg and kg m².
    pub mass: DMatrix<f64>,
    /// `C`: suspensions and contacts.
    pub damping: DMatrix<f64>,
    /// `K` on a rigid road: suspensions, anti-roll bars and contacts.
    pub stiffness: DMatrix<f64>,
    /// The wheels, front axle first, `+y` before `−y`.
    pub wheels: Vec<Wheel>,
    /// Total weight, N: the bodies and the unsprung masses.
    pub weight: f64,
    /// The static displacements from the unloaded springs to equilibrium.
    pub static_displacement: DVector<f64>,
}

/// The unconstrained coordinates `u` and the map `u = T q`.
struct Layout {
    /// Index in `u` of each body's bounce, pitch and roll.
    body: Vec<[Option<usize>; 3]>,
    /// Index in `u` of each wheel's mass, by wheel, if it has one.
    wheel: Vec<Option<usize>>,
    /// Size of `u`.
    size: usize,
}

/// A wheel before assembly: its axle, side and share of the axle.
struct WheelSpec<'a> {
    axle_index: usize,
    axle: &'a Axle,
    side: i8,
    offset: f64,
    share: f64,
}

fn wheel_specs(description: &Description) -> Vec<WheelSpec<'_>> {
    let mut wheels = Vec::new();
    for (axle_index, axle) in description.axles.iter().enumerate() {
        if axle.track > 0.0 {
            for side in [1i8, -1] {
                let offset = f64::from(side) * axle.track / 2.0;
                wheels.push(WheelSpec {
                    axle_index,
                    axle,
                    side,
                    offset,
                    share: 0.5,
                });
            }
        } else {
            wheels.push(WheelSpec {
                axle_index,
                axle,
                side: 0,
                offset: 0.0,
                share: 1.0,
            });
        }
    }
    wheels
}

impl Layout {
    fn new(description: &Description, wheels: &[WheelSpec]) -> Self {
        let mut size = 0;
        let mut next = |on: bool| {
            on.then(|| {
                size += 1;
                size - 1
            })
        };
        let body = (0..description.bodies.len())
            .map(|i| {
                [
                    next(true),
                    next(description.pitches(i)),
                    next(description.rolls(i)),
                ]
            })
            .collect();
        let wheel = wheels
            .iter()
            .map(|w| next(w.axle.unsprung_mass > 0.0))
            .collect();
        Self { body, wheel, size }
    }

    /// `a` with `aᵀu` the downward displacement of body `i`'s point `d`
    /// behind the front axle and `eta` to the side.
    fn body_point(&self, description: &Description, i: usize, d: f64, eta: f64) -> DVector<f64> {
        let mut a = DVector::zeros(self.size);
        let [bounce, pitch, roll] = self.body[i];
        a[bounce.expect("every body bounces")] = 1.0;
        if let Some(p) = pitch {
            a[p] = d - description.bodies[i].centre;
        }
        if let Some(r) = roll {
            a[r] = eta;
        }
        a
    }

    fn unit(&self, index: usize) -> DVector<f64> {
        let mut e = DVector::zeros(self.size);
        e[index] = 1.0;
        e
    }

    /// `T`: each hitch eliminates its body's bounce, expressing it through
    /// the body before (already independent or itself eliminated) and the
    /// body's own pitch.
    fn constraints(&self, description: &Description) -> (DMatrix<f64>, Vec<usize>) {
        let mut t = DMatrix::<f64>::identity(self.size, self.size);
        let mut eliminated = Vec::new();
        for (i, body) in description.bodies.iter().enumerate().skip(1) {
            let hitch = body.hitch.expect("validated: later bodies have a hitch");
            let front = self.body_point(description, i - 1, hitch, 0.0);
            let own = self.body_point(description, i, hitch, 0.0);
            let bounce = self.body[i][0].expect("every body bounces");
            // z_i = frontᵀu − (ownᵀu − z_i), in terms of the columns of T.
            let mut row = (t.transpose() * (&front - &own)).transpose();
            row[bounce] += 1.0;
            t.set_row(bounce, &row);
            eliminated.push(bounce);
        }
        let kept: Vec<usize> = (0..self.size).filter(|c| !eliminated.contains(c)).collect();
        (t.select_columns(&kept), kept)
    }
}

/// Mass, damping and stiffness over `u`, and each wheel's contact row.
struct Unconstrained {
    mass: DMatrix<f64>,
    damping: DMatrix<f64>,
    stiffness: DMatrix<f64>,
    gravity: DVector<f64>,
    contacts: Vec<(DVector<f64>, f64, f64)>,
}

fn add_element(matrix: &mut DMatrix<f64>, coefficient: f64, a: &DVector<f64>) {
    if coefficient != 0.0 {
        matrix.ger(coefficient, a, a, 1.0);
    }
}

fn assemble_unconstrained(
    description: &Description,
    layout: &Layout,
    wheels: &[WheelSpec],
    g: f64,
) -> Unconstrained {
    let n = layout.size;
    let mut u = Unconstrained {
        mass: DMatrix::zeros(n, n),
        damping: DMatrix::zeros(n, n),
        stiffness: DMatrix::zeros(n, n),
        gravity: DVector::zeros(n),
        contacts: Vec::new(),
    };
    for (i, body) in description.bodies.iter().enumerate() {
        let inertia = [body.mass, body.pitch_inertia, body.roll_inertia];
        for (slot, value) in layout.body[i].iter().zip(inertia) {
            if let Some(k) = slot {
                u.mass[(*k, *k)] = value;
            }
        }
        let centre = layout.body_point(description, i, body.centre, 0.0);
        u.gravity.axpy(body.mass * g, &centre, 1.0);
    }
    for (w, spec) in wheels.iter().enumerate() {
        add_wheel(description, layout, spec, layout.wheel[w], g, &mut u);
    }
    add_anti_roll_bars(description, layout, wheels, &mut u);
    u
}

fn add_wheel(
    description: &Description,
    layout: &Layout,
    spec: &WheelSpec,
    own_mass: Option<usize>,
    g: f64,
    u: &mut Unconstrained,
) {
    let axle = spec.axle;
    let body_point = layout.body_point(description, axle.body, axle.position, spec.offset);
    let (suspension_k, suspension_c) = (
        spec.share * axle.suspension_stiffness,
        spec.share * axle.suspension_damping,
    );
    match own_mass {
        Some(k) => {
            let wheel = layout.unit(k);
            u.mass[(k, k)] = spec.share * axle.unsprung_mass;
            u.gravity[k] += spec.share * axle.unsprung_mass * g;
            let stretch = &body_point - &wheel;
            add_element(&mut u.stiffness, suspension_k, &stretch);
            add_element(&mut u.damping, suspension_c, &stretch);
            let contact = (
                wheel,
                spec.share * axle.tyre_stiffness,
                spec.share * axle.tyre_damping,
            );
            u.contacts.push(contact);
        }
        None => u.contacts.push((body_point, suspension_k, suspension_c)),
    }
}

/// `½ k_ar (θ − (u₊ − u₋)/track)²` for each axle with a bar.
fn add_anti_roll_bars(
    description: &Description,
    layout: &Layout,
    wheels: &[WheelSpec],
    u: &mut Unconstrained,
) {
    for (j, axle) in description.axles.iter().enumerate() {
        if axle.anti_roll_stiffness == 0.0 {
            continue;
        }
        let roll = layout.body[axle.body][2].expect("validated: a tracked axle's body rolls");
        let mut relative = layout.unit(roll);
        for (w, spec) in wheels.iter().enumerate().filter(|(_, s)| s.axle_index == j) {
            let wheel = layout.wheel[w].expect("validated: a bar needs unsprung wheels");
            relative[wheel] -= f64::from(spec.side) / axle.track;
        }
        add_element(&mut u.stiffness, axle.anti_roll_stiffness, &relative);
    }
}

impl Vehicle {
    /// Assembles a validated description under gravity `g` (m/s²).
    pub fn new(description: &Description, g: f64) -> Result<Self, VehicleError> {
        description.validate()?;
        let specs = wheel_specs(description);
        let layout = Layout::new(description, &specs);
        let (t, kept) = layout.constraints(description);
        let u = assemble_unconstrained(description, &layout, &specs, g);
        let project = |m: &DMatrix<f64>| t.transpose() * m * &t;
        let mut stiffness = project(&u.stiffness);
        let mut wheels = Vec::with_capacity(specs.len());
        for (spec, (row, k, c)) in specs.iter().zip(&u.contacts) {
            let contact = t.transpose() * row;
            stiffness.ger(*k, &contact, &contact, 1.0);
            wheels.push(Wheel {
                axle: spec.axle_index,
                side: spec.side,
                position: spec.axle.position,
                offset: spec.offset,
                contact,
                stiffness: *k,
                damping: *c,
                static_load: 0.0,
            });
        }
        let mut damping = project(&u.damping);
        for wheel in &wheels {
            damping.ger(wheel.damping, &wheel.contact, &wheel.contact, 1.0);
        }
        let dofs = kept
            .iter()
            .map(|&k| layout.dof(k, &specs))
            .collect::<Vec<_>>();
        let gravity = t.transpose() * &u.gravity;
        let static_displacement = solve_static(&stiffness, &gravity, &dofs)?;
        for wheel in &mut wheels {
            wheel.static_load = wheel.stiffness * wheel.contact.dot(&static_displacement);
        }
        let sprung: f64 = description.bodies.iter().map(|b| b.mass).sum();
        let unsprung: f64 = description.axles.iter().map(|a| a.unsprung_mass).sum();
        let weight = (sprung + unsprung) * g;
        Ok(Self {
            dofs,
            mass: project(&u.mass),
            damping,
            stiffness,
            wheels,
            weight,
            static_displacement,
        })
    }

    /// The seed paper's moving load as a vehicle: a mass `M` on a spring `k`
    /// bearing on the deck through one wheel on the centre line, with no
    /// unsprung mass and no damper (eqs. 7-8 of the seed). One DOF, the
    /// body's bounce, and `F = M g + k (z − r)`. With `k = 0` it is the
    /// moving constant force `M g` (Fryba 1972, ch. 1): no DOF at all, a
    /// wheel whose force never changes. Any `mass > 0` and `stiffness >= 0`
    /// are taken as given (the paper's `[load]` may be in any consistent
    /// units); the caller checks their ranges.
    pub fn point_load(mass: f64, stiffness: f64, g: f64) -> Self {
        let weight = mass * g;
        let dofs: Vec<Dof> = if stiffness > 0.0 {
            vec![Dof::Bounce { body: 0 }]
        } else {
            Vec::new()
        };
        let n = dofs.len();
        let wheel = Wheel {
            axle: 0,
            side: 0,
            position: 0.0,
            offset: 0.0,
            contact: DVector::from_element(n, 1.0),
            stiffness,
            damping: 0.0,
            static_load: weight,
        };
        Self {
            dofs,
            mass: DMatrix::from_element(n, n, mass),
            damping: DMatrix::zeros(n, n),
            stiffness: DMatrix::from_element(n, n, stiffness),
            wheels: vec![wheel],
            weight,
            static_displacement: DVector::from_element(
                n,
                if n > 0 { weight / stiffness } else { 0.0 },
            ),
        }
    }

    /// The undamped natural frequencies on a rigid road, Hz, ascending:
    /// `det(K − ω² M) = 0`, solved as the symmetric `L⁻¹ K L⁻ᵀ` with
    /// `M = L Lᵀ`.
    pub fn frequencies_hz(&self) -> Vec<f64> {
        if self.dofs.is_empty() {
            return Vec::new();
        }
        let l = self
            .mass
            .clone()
            .cholesky()
            .expect("masses and inertias are positive")
            .unpack();
        let l_inv = l.try_inverse().expect("a Cholesky factor is invertible");
        let a = &l_inv * &self.stiffness * l_inv.transpose();
        let a = (&a + a.transpose()) * 0.5;
        let mut omega2: Vec<f64> = a.symmetric_eigenvalues().iter().copied().collect();
        omega2.sort_by(f64::total_cmp);
        omega2
            .into_iter()
            .map(|w2| w2.max(0.0).sqrt() / (2.0 * std::f64::consts::PI))
            .collect()
    }

    /// Each axle's static load, N: its wheels' together.
    pub fn static_axle_loads(&self) -> Vec<f64> {
        let axles = self.wheels.iter().map(|w| w.axle + 1).max().unwrap_or(0);
        let mut loads = vec![0.0; axles];
        for wheel in &self.wheels {
            loads[wheel.axle] += wheel.static_load;
        }
        loads
    }
}

impl Layout {
    fn dof(&self, k: usize, specs: &[WheelSpec]) -> Dof {
        for (body, slots) in self.body.iter().enumerate() {
            match slots.iter().position(|s| *s == Some(k)) {
                Some(0) => return Dof::Bounce { body },
                Some(1) => return Dof::Pitch { body },
                Some(_) => return Dof::Roll { body },
                None => {}
            }
        }
        let w = self
            .wheel
            .iter()
            .position(|s| *s == Some(k))
            .expect("k indexes u");
        Dof::Wheel {
            axle: specs[w].axle_index,
            side: specs[w].side,
        }
    }
}

/// `K q = G`; a singular `K` means some motion strains no spring.
fn solve_static(
    stiffness: &DMatrix<f64>,
    gravity: &DVector<f64>,
    dofs: &[Dof],
) -> Result<DVector<f64>, VehicleError> {
    let mechanism = |dof: String| VehicleError::Mechanism {
        dof,
        hint: "give each body axles at two positions or a hitch, and check the hitch positions",
    };
    let Some(cholesky) = stiffness.clone().cholesky() else {
        let weakest = (0..dofs.len())
            .min_by(|&a, &b| stiffness[(a, a)].total_cmp(&stiffness[(b, b)]))
            .unwrap_or(0);
        return Err(mechanism(dofs[weakest].to_string()));
    };
    let l = cholesky.l();
    let diagonal = l.diagonal();
    let (smallest, largest) = (diagonal.min(), diagonal.max());
    if smallest <= 1e-7 * largest {
        let weakest = diagonal.imin();
        return Err(mechanism(dofs[weakest].to_string()));
    }
    Ok(cholesky.solve(gravity))
}
