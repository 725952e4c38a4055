//! bridgedyn: the dynamic response of orthotropic-plate highway bridges to
//! moving sprung loads.
//!
//! The library wires the crates together: [`plate_modes`] for the plate's
//! normal modes, [`quasistatic`] for the static influence series,
//! [`vehicle`] and [`road`] for what crosses and what it rolls on, and
//! [`rkn`] for the integration, under the one crossing [`engine`]. Data
//! flows one way: [`config`] → [`engine`] (bridge, vehicle, road, the run
//! and its estimates) → [`summary`] → [`output`]; [`sweep`] runs the engine
//! per case. The binary is a thin shell around [`run`].

pub mod allowances;
pub mod bridge;
pub mod cli;
pub mod commands;
pub mod config;
pub mod engine;
mod error;
pub mod output;
pub mod plot;
pub mod shard;
pub mod statics;
pub mod stats;
pub mod summary;
pub mod surface;
pub mod sweep;

pub use error::{Error, exit};

/// Runs one parsed command line, writing its report to `out`.
pub fn run(cli: &cli::Cli, out: &mut impl std::io::Write) -> Result<(), Error> {
    match &cli.command {
        cli::Command::Modes(args) => commands::modes::run(args, out),
        cli::Command::Statics(args) => commands::statics::run(args, out),
        cli::Command::Run(args) => commands::run::run(args, out),
        cli::Command::Sweep(args) => commands::sweep::run(args, out),
        cli::Command::Check(args) => commands::check::run(args, out),
        cli::Command::Plot(args) => commands::plot::run(args, out),
        cli::Command::Vehicle(args) => commands::vehicle::run(args, out),
        cli::Command::Road(args) => commands::road::run(args, out),
        cli::Command::Stats(args) => commands::stats::run(args, out),
        cli::Command::Allowances(args) => commands::allowances::run(args, out),
        cli::Command::Merge(args) => commands::merge::run(args, out),
    }
}
