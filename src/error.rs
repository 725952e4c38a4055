//! Errors of the `bridgedyn` library and the exit codes they map to.

use crate::config::ConfigError;
use plate_modes::ModeError;
use quasistatic::QuasistaticError;

/// Exit codes, documented in the README and in `bridgedyn --help`.
pub mod exit {
    /// Success.
    pub const SUCCESS: u8 = 0;
    /// A `check` regression (reserved for the `check` command).
    pub const REGRESSION: u8 = 1;
    /// A usage or configuration error.
    pub const USAGE: u8 = 2;
    /// A numerical failure: no root in a bracket, a check that disagrees, a
    /// series or step that does not converge.
    pub const NUMERICAL: u8 = 3;
}

/// Everything a command can fail with.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The configuration could not be read or is invalid.
    #[error(transparent)]
    Config(#[from] ConfigError),

    /// The mode solver failed.
    #[error("mode solver: {0}")]
    Modes(#[from] ModeError),

    /// The static influence series failed.
    #[error("static influence series: {0}")]
    Statics(#[from] QuasistaticError),

    /// The time integration failed.
    #[error("time integration: {0}")]
    Integration(rkn::RknError),

    /// `check` found values beyond their tolerance.
    #[error("{failed} of {total} checked values drifted beyond their tolerance")]
    Regression { failed: usize, total: usize },

    /// A command-line option out of its range.
    #[error("{0}")]
    Usage(String),

    /// `modes --verify` found the exact roots and the Rayleigh-Ritz
    /// discretisation in disagreement.
    #[error(
        "verification failed: the exact and Rayleigh-Ritz frequency parameters differ by \
         {worst:.3e} (relative) at m = {m}, n = {n}; the tolerance is {tolerance:.0e}"
    )]
    VerificationFailed {
        m: u32,
        n: u32,
        worst: f64,
        tolerance: f64,
    },

    /// A given fixed step too long for the coupled system's highest
    /// frequency.
    #[error(
        "solver.step = {step}: the step is {seconds:.3e} in the config's time unit and the \
         coupled system's highest frequency is about {frequency:.4e} rad per unit time, but a \
         stable, accurate step and error estimate need h·ω <= {limit} (RKN4 is stable to \
         h·ω = 2.5865); use --set solver.step={largest} or less, or give neither solver.step \
         nor solver.tolerance and the engine chooses the step"
    )]
    UnstableStep {
        step: String,
        seconds: f64,
        frequency: f64,
        limit: f64,
        largest: String,
    },

    /// The engine refined the step to a cost limit without meeting
    /// `solver.max_error`.
    #[error(
        "{what}: its estimated integration error is still {estimate:.2e} (relative), above \
         solver.max_error = {bound:e}, after {refinements} halvings of the step to {step} of \
         the shortest period ({seconds:.3e} in the config's time unit); the next refinement \
         would take {limit}: {advice}"
    )]
    RefinementStopped {
        what: String,
        estimate: f64,
        bound: f64,
        refinements: usize,
        step: String,
        seconds: f64,
        limit: String,
        advice: String,
    },

    /// The engine could not grow the modes until the truncation estimate
    /// was within half the bound and the two estimates together within it.
    #[error(
        "the modal truncation estimate is still {estimate:.2e} (relative), with the \
         integration estimate {integration:.2e}, where solver.max_error = {bound:e} allows half \
         of the bound for the first and all of it for the two together, on {modes} modes after \
         {rounds} run(s) choosing them: {reason}; {advice}"
    )]
    ModesStopped {
        estimate: f64,
        integration: f64,
        bound: f64,
        rounds: usize,
        modes: usize,
        reason: String,
        advice: String,
    },

    /// Some cases of a sweep failed; the outputs hold every case, the failed
    /// ones marked.
    #[error(
        "{failed} of {total} cases failed (status = error in the outputs); the first, case \
         {case}: {message}"
    )]
    CasesFailed {
        failed: usize,
        total: usize,
        case: String,
        message: String,
        exit_code: u8,
    },

    /// The patch straddles a nodal line of a retained mode: the paper's
    /// coupling then feeds energy into the crossing.
    #[error(
        "mode (m = {m}, n = {n}) has opposite signs over a wheel's patch (its patch average f \
         = {patch_factor:.3e}) and at the patch's centre (Y = {lane_value:.3e}): the patch \
         straddles one of its nodal lines, so the coupling (the spring follows the lane's \
         centre, its force is spread over the patch) is not reciprocal and can grow without \
         bound; use a smaller load.patch (vehicle.patch), move the lane, or retain fewer modes \
         (solver.n)"
    )]
    NonReciprocal {
        m: u32,
        n: u32,
        patch_factor: f64,
        lane_value: f64,
    },

    /// A run whose wheel leaves the ground a different number of times in
    /// its companion.
    #[error(
        "the {wheel} wheel of axle {axle} leaves the ground {run} time(s) in the run but \
         {companion} time(s) in its more accurate companion: the flights are not resolved; \
         lower solver.step (or solver.tolerance), e.g. to half its value"
    )]
    FlightsDiffer {
        axle: usize,
        wheel: &'static str,
        run: usize,
        companion: usize,
    },

    /// A shard `--resume` found done, whose run had failed cases: it ends
    /// as that run did.
    #[error(
        "the shard's {failed} failed case(s) are as its first run left them (status = error \
         in its CSV)"
    )]
    Resumed { failed: usize, exit_code: u8 },

    /// A run whose estimated error exceeds `solver.max_error`.
    #[error(
        "{what}: its estimated integration error is {estimate:.2e} (relative), above \
         solver.max_error = {bound:e}; {advice}, or raise solver.max_error"
    )]
    Inaccurate {
        what: String,
        estimate: f64,
        bound: f64,
        advice: String,
    },

    /// An input of `plot` cannot be plotted.
    #[error(transparent)]
    Plot(#[from] crate::plot::PlotError),

    /// An output file is refused or cannot be written.
    #[error(transparent)]
    File(#[from] crate::output::OutputError),

    /// Writing standard output (or an in-memory copy) failed.
    #[error("cannot write {what}: {source}")]
    Output {
        what: String,
        source: std::io::Error,
    },
}

impl Error {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> u8 {
        match self {
            Self::Config(_)
            | Self::Output { .. }
            | Self::File(_)
            | Self::Usage(_)
            | Self::Plot(_) => exit::USAGE,
            Self::Regression { .. } => exit::REGRESSION,
            Self::Statics(QuasistaticError::NotConverged { .. }) => exit::NUMERICAL,
            Self::Statics(_) => exit::USAGE,
            Self::Integration(rkn::RknError::InvalidInput { .. }) => exit::USAGE,
            Self::Integration(_) => exit::NUMERICAL,
            Self::Modes(ModeError::NoRootInBracket { .. } | ModeError::RitzFailed { .. })
            | Self::VerificationFailed { .. }
            | Self::Inaccurate { .. }
            | Self::FlightsDiffer { .. }
            | Self::UnstableStep { .. }
            | Self::RefinementStopped { .. }
            | Self::ModesStopped { .. }
            | Self::NonReciprocal { .. } => exit::NUMERICAL,
            Self::CasesFailed { exit_code, .. } | Self::Resumed { exit_code, .. } => *exit_code,
            Self::Modes(_) => exit::USAGE,
        }
    }
}
