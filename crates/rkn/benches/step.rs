//! Nanoseconds per step on a 6-degree-of-freedom system shaped like the
//! paper's: five plate modes of the beam-and-slab bridge (Table 2's
//! frequencies, m = 1) and the sprung mass, `δ1 = 0.6`, `α = 0.174`.
//! Criterion reports the crossing's time and, through the throughput, the
//! time per step.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use rkn::tableau::{DEP_RKN64, RKN4};
use rkn::{Ignore, SecondOrderSystem, StepControl, Undamped, Workspace, integrate};
use std::f64::consts::PI;
use std::hint::black_box;

/// `Φ_n'' = -p_n² Φ_n + g_n sin(πvt/a) R/M`, `z'' = -ω²(z - W)`,
/// `R/M = g + ω²(z - W)`, `W = sin(πvt/a) Σ Y_n(c) Φ_n`.
struct PaperLike {
    p2: [f64; 5],
    gain: [f64; 5],
    shape_at_lane: [f64; 5],
    omega2: f64,
    crossing_rate: f64,
}

impl SecondOrderSystem for PaperLike {
    fn dimension(&self) -> usize {
        6
    }
    fn accel(&self, t: f64, q: &[f64], out: &mut [f64]) {
        let s = (self.crossing_rate * t).sin();
        let w: f64 = s * (0..5).map(|n| self.shape_at_lane[n] * q[n]).sum::<f64>();
        let force = 9.81 + self.omega2 * (q[5] - w);
        for n in 0..5 {
            out[n] = -self.p2[n] * q[n] + self.gain[n] * s * force;
        }
        out[5] = -self.omega2 * (q[5] - w);
    }
}

fn bench_steps(c: &mut Criterion) {
    let hz = [10.35, 12.09, 18.99, 33.89, 57.65];
    let p = hz.map(|f| 2.0 * PI * f);
    let system = PaperLike {
        p2: p.map(|x| x * x),
        gain: [2e-3, 2.5e-3, 1.5e-3, 1e-3, 5e-4],
        shape_at_lane: [1.0, 0.9, 0.6, 0.4, 0.3],
        omega2: (0.6 * p[0]).powi(2),
        // α = vT/2a = 0.174, so πv/a = 2π α / T = α p₁.
        crossing_rate: 0.174 * p[0],
    };
    let crossing = PI / system.crossing_rate;
    let step = 0.1 * 2.0 * PI / p[4];
    let q0 = [0.0; 6];
    let v0 = [0.0; 6];
    let steps = (crossing / step).ceil() as u64;
    let mut group = c.benchmark_group("rkn_6dof");
    group.throughput(Throughput::Elements(steps));
    let mut ws4 = Workspace::new(6, 4);
    group.bench_function("rkn4_paper_step_crossing", |b| {
        b.iter(|| {
            integrate(
                &Undamped(&system),
                &RKN4,
                StepControl::Fixed { step },
                0.0,
                crossing,
                black_box(&q0),
                &v0,
                &mut ws4,
                &mut Ignore,
            )
            .unwrap()
        })
    });
    let mut ws6 = Workspace::new(6, 6);
    let adaptive_steps = integrate(
        &Undamped(&system),
        &DEP_RKN64,
        StepControl::tolerance(1e-8),
        0.0,
        crossing,
        &q0,
        &v0,
        &mut ws6,
        &mut Ignore,
    )
    .unwrap()
    .stats
    .accepted as u64;
    group.throughput(Throughput::Elements(adaptive_steps));
    group.bench_function("rkn64_tol_1e-8_crossing", |b| {
        b.iter(|| {
            integrate(
                &Undamped(&system),
                &DEP_RKN64,
                StepControl::tolerance(1e-8),
                0.0,
                crossing,
                black_box(&q0),
                &v0,
                &mut ws6,
                &mut Ignore,
            )
            .unwrap()
        })
    });
    group.finish();
    println!(
        "paper step: {steps} steps per crossing; RKN6(4) at tol 1e-8: {adaptive_steps} accepted steps"
    );
}

criterion_group!(benches, bench_steps);
criterion_main!(benches);
