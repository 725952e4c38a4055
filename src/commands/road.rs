//! `bridgedyn road`: the elevations each wheel track sees over the whole
//! path, after envelopment, as CSV `x,left,right`, and optionally Welch's
//! estimate of their PSD beside the target ([`::road::spectrum`]), so that a
//! road can be checked and plotted before it is run.

use crate::Error;
use crate::cli::RoadArgs;
use crate::config::{self, RoadBase};
use crate::output::Transaction;
use crate::surface;
use ::road::{Side, Surface, envelope, generate::SPACING, spectrum};
use std::io::Write;

/// The sampled elevations: `x` and the two tracks.
struct Elevations {
    x: Vec<f64>,
    left: Vec<f64>,
    right: Vec<f64>,
}

/// The surface every [`SPACING`] over `[from, to]`, on the grid `k Δx`.
fn sample(surface: &Surface, from: f64, to: f64) -> Elevations {
    let first = (from / SPACING).floor() as i64;
    let last = (to / SPACING).ceil() as i64;
    // k / 100 rather than k × 0.01, so that the positions print as decimals.
    let per_metre = (1.0 / SPACING).round();
    let x: Vec<f64> = (first..=last).map(|k| k as f64 / per_metre).collect();
    let track = |side| x.iter().map(|&x| surface.at(side, x).0).collect();
    Elevations {
        left: track(Side::Left),
        right: track(Side::Right),
        x,
    }
}

/// Runs `bridgedyn road`.
pub fn run(args: &RoadArgs, out: &mut impl Write) -> Result<(), Error> {
    let scenario = config::load(&args.config.config, &args.config.overrides)?;
    let mut outputs = Transaction::new([&args.config.config]);
    let mut profile_file = outputs.add("-o", &args.output)?;
    let mut psd_file = args
        .psd
        .as_deref()
        .map(|path| outputs.add("--psd", path))
        .transpose()?;
    let built = surface::build(&scenario)?;
    let (from, to) = surface::path(&scenario);
    let elevations = sample(&built, from, to);
    profile_file.write_with(|w| write_profile(w, &elevations))?;
    if let Some(file) = &mut psd_file {
        let target = target(&scenario);
        file.write_with(|w| write_psd(w, &elevations, &target))?;
    }
    outputs.commit(std::iter::once(profile_file).chain(psd_file))?;
    let rms = |z: &[f64]| (z.iter().map(|z| z * z).sum::<f64>() / z.len() as f64).sqrt();
    let description = scenario
        .road
        .as_ref()
        .map_or("level (no [road])".to_string(), |r| {
            surface::describe(r, surface::track_width(&scenario))
        });
    writeln!(
        out,
        "road: {description}\nx from {from:.2} to {to:.2} m: {} rows to {}; rms elevation left \
         {:.3e} m, right {:.3e} m",
        elevations.x.len(),
        args.output.display(),
        rms(&elevations.left),
        rms(&elevations.right)
    )
    .map_err(|source| Error::Output {
        what: "standard output".into(),
        source,
    })
}

fn write_profile(w: &mut dyn Write, e: &Elevations) -> std::io::Result<()> {
    writeln!(w, "x,left,right")?;
    for ((x, l), r) in e.x.iter().zip(&e.left).zip(&e.right) {
        writeln!(w, "{x},{l},{r}")?;
    }
    Ok(())
}

/// `G_d(n) sinc²(πnℓ)` inside the band for a random road; `None` otherwise.
fn target(scenario: &config::Scenario) -> Box<dyn Fn(f64) -> Option<f64>> {
    match scenario.road.as_ref() {
        Some(road) => match road.base {
            RoadBase::Random { psd, .. } => {
                let (band, length) = (road.band, road.envelope);
                Box::new(move |n| {
                    let inside = n >= band.0 && n <= band.1;
                    Some(if inside {
                        psd.at(n) * envelope::gain(n, length).powi(2)
                    } else {
                        0.0
                    })
                })
            }
            _ => Box::new(|_| None),
        },
        None => Box::new(|_| None),
    }
}

fn write_psd(
    w: &mut dyn Write,
    e: &Elevations,
    target: &dyn Fn(f64) -> Option<f64>,
) -> std::io::Result<()> {
    writeln!(w, "n,left,right,target")?;
    let (left, right) = (
        spectrum::welch(&e.left, SPACING),
        spectrum::welch(&e.right, SPACING),
    );
    for ((n, l), (_, r)) in left.iter().zip(&right) {
        let t = target(*n).map_or(String::new(), |t| t.to_string());
        writeln!(w, "{n},{l},{r},{t}")?;
    }
    Ok(())
}
