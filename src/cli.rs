//! Command-line arguments (clap derive). Validation into a
//! [`crate::config::Scenario`] happens in the commands.

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

const ABOUT: &str = "Dynamic response of highway bridges to moving vehicles.

The bridge is an orthotropic plate simply supported at x = 0, a and free at
y = ±b/2 (or a beam); the vehicle the paper's sprung mass on a lane y = c
([load]), or a multi-axle vehicle that bounces, pitches and rolls
([vehicle]), on a level deck or a rough road ([road]). Configs are TOML in
any consistent unit system (the paper uses kgf, m, s; a [vehicle] is SI):
frequencies come out in cycles per unit of time of that system, Hz when it
is seconds.";

const EXIT_CODES: &str = "Exit codes:
  0  success: every number printed is within its error estimate's bound
  1  a `check` regression
  2  usage or configuration error (the message names the key, value and range)
  3  numerical failure: no root in a bracket, a verification that disagrees,
     a series that does not converge, a step outside the stability region,
     an estimated error above solver.max_error (the message names the
     setting to change); in a sweep, a case that failed so";

/// The config keys, their units, defaults and ranges, for the long help of
/// every command that reads a config.
const CONFIG_KEYS: &str = "Config keys (TOML; any consistent units, the paper's kgf, m, s):
  [bridge] span a, width b (> 0); dx, dy (rigidities, > 0); h = d1 + 2 Dxy
           (> d1); d1 (default 0, below min(h, sqrt(dx dy))); rho (mass per
           area, > 0); model \"plate\" (default) or \"beam\"; damping: a
           ratio of critical in [0, 1) (default 0); damping_model \"modal\" (default, every mode) or \"rayleigh\"
           (alpha M + beta K matched at the two lowest modes)
  [load]   lane c/b (default 0; |lane| + patch a/b <= 0.5); patch e/a
           (default 0.025, in [1e-100, 0.5)); the vehicle either as
           speed_parameter alpha (0, 10], frequency_ratio delta1 (0, or
           1e-6 to 1000), mass_ratio delta2 (0, 1e6], initial_oscillation
           delta3 (default 0, |delta3| <= 1000), or as mass > 0,
           stiffness >= 0 (k/M in [1e-200, 1e200]), speed > 0,
           initial_displacement (default 0, |z0| <= 1e100); g (default
           9.81, > 0)
  [output] points: y/b at midspan, each in [-0.5, 0.5] (default
           [-0.45, 0, 0.45], at most 1000); max_samples: step samples in a
           run's MCAP (default 20000, 1 to 10000000)
  [solver] m: harmonics (1 to 500) and n: modes per harmonic (1 to 200);
           give neither and the engine picks modes until truncation_estimate
           is within max_error/2 (and, at the engine's own step, with
           error_estimate within max_error; from [1] and 5); give either
           (the other defaults to [1] or 5) and they are the model, with a
           warning when truncation_estimate exceeds max_error;
           series_tolerance (default 1e-10, (0, 1e-3]); step: RKN4 step as
           a fraction of the shortest period of bridge, vehicle and load
           passage ((0, 1]; refused when h·omega exceeds 1 for the coupled
           system); or tolerance for the adaptive RKN6(4) pair
           (Dormand-Prince 5(4) when something is damped; [1e-14, 1e-2]; a
           --set of either replaces the other);
           give neither (the default) and the engine starts at step 0.1 and
           halves it until every estimate is within max_error; max_error:
           the largest relative error estimate a run may report, on each
           peak's scale (default 1e-3, [1e-5, 1]); contact: \"linear\"
           (default: the contact force may go negative, contact_lost flags
           it) or \"unilateral\" (a wheel leaves the ground at zero force
           and lands where its gap closes; each axle's flights in the
           summary, x over a of the front axle, gaps in m)
  [sweep]  grid: KEY=SPEC strings used when no --grid is given
  [vehicle] (instead of [load]; SI units: kg, m, s, N) preset: one of
           \"sprung-mass\", \"quarter-car\", \"two-axle-truck\",
           \"tractor-semitrailer\", \"full-car\" (keys given override it);
           speed (m/s, 1e-6 to 1e4) or speed_parameter alpha (0, 10];
           lane c/b (default 0; every wheel's patch on the deck); start: x of
           the front axle at t = 0 (m, default 0, negative on the approach);
           patch e/a (default 0.025, [1e-6, 0.5]); g (default 9.81)
  [[vehicle.body]] front first: mass (kg, required); centre (m behind the
           front axle, required); pitch_inertia, roll_inertia (kg m², about
           the centre of mass; required when the body pitches or rolls);
           hitch (m behind the front axle; every body after the first)
  [[vehicle.axle]] front first, the first at position 0: position (m behind
           the front axle, required); body (index, default 0); track (m,
           default 0 = one wheel); per axle: unsprung_mass (kg, default 0 =
           the suspension bears on the deck), suspension_stiffness (N/m,
           required), suspension_damping (N s/m, default 0), tyre_stiffness
           (N/m, required with an unsprung mass), tyre_damping (default 0),
           anti_roll_stiffness (N m/rad, default 0); --set reaches an entry
           by index: vehicle.axle.1.track=1.8
  [road]   (under [load] or [vehicle]) class \"A\" to \"H\" (ISO 8608, Gd(n0)
           at the class's geometric mean, n0 = 0.1 cycles/m) or psd Gd(n0)
           (m^3, > 0) or profile (CSV x,left[,right] in m, relative to the
           config's folder, covering the whole path); waviness w (default
           2, (0, 5]); band [n_min, n_max] cycles/m (default [0.01, 4]);
           seed (default 1, 0 to 2^63 - 1); tracks \"coherent\" (default,
           Lohe-Zehelein, the largest axle track apart), \"identical\" or
           \"independent\"; envelope: the tyre's moving-average length (m,
           default 0, [0, 2]; 0.24 in VBI-2D)
  [[road.feature]] kind \"ramp\", \"step\", \"cosine-bump\" or
           \"joint\"; position (m, bridge coordinates), length (m, > 0 but
           for a step), height (m, positive up, |height| <= 1)";

/// The config keys and the exit codes, for `--help`.
fn concat_help() -> String {
    format!("{CONFIG_KEYS}\n\n{EXIT_CODES}")
}

/// `bridgedyn`: the command line.
#[derive(Debug, Parser)]
#[command(name = "bridgedyn", version, about = ABOUT, after_help = EXIT_CODES)]
pub struct Cli {
    /// The command to run.
    #[command(subcommand)]
    pub command: Command,
}

/// The verbs.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// The plate's natural frequencies and modes (Table 2 of the paper).
    #[command(long_about = MODES_ABOUT, after_help = EXIT_CODES, after_long_help = concat_help())]
    Modes(ModesArgs),
    /// Static influence coefficients at the midspan output points.
    #[command(long_about = STATICS_ABOUT, after_help = EXIT_CODES, after_long_help = concat_help())]
    Statics(StaticsArgs),
    /// One crossing of a vehicle: time histories and peak amplifications.
    #[command(long_about = RUN_ABOUT, after_help = EXIT_CODES, after_long_help = concat_help())]
    Run(RunArgs),
    /// Amplification spectra: crossings over grids of config values.
    #[command(long_about = SWEEP_ABOUT, after_help = EXIT_CODES, after_long_help = concat_help())]
    Sweep(SweepArgs),
    /// A regression gate: rerun the cases of a baseline and compare their peaks.
    #[command(long_about = CHECK_ABOUT, after_help = EXIT_CODES)]
    Check(CheckArgs),
    /// Figures as SVG (and PNG): spectra, history curves, transverse distributions.
    #[command(long_about = PLOT_ABOUT, after_help = EXIT_CODES)]
    Plot(PlotArgs),
    /// A vehicle's degrees of freedom, static axle loads and natural frequencies.
    #[command(long_about = VEHICLE_ABOUT, after_help = EXIT_CODES, after_long_help = concat_help())]
    Vehicle(VehicleArgs),
    /// The road each wheel track sees, as CSV, and its estimated spectrum.
    #[command(long_about = ROAD_ABOUT, after_help = EXIT_CODES, after_long_help = concat_help())]
    Road(RoadArgs),
    /// Statistics of a sweep over one key: a Monte Carlo study over road seeds.
    #[command(long_about = STATS_ABOUT, after_help = EXIT_CODES)]
    Stats(StatsArgs),
    /// Design codes' dynamic allowances (1 + IM) for the bridge's span and frequency.
    #[command(long_about = ALLOWANCES_ABOUT, after_help = EXIT_CODES, after_long_help = concat_help())]
    Allowances(AllowancesArgs),
    /// Join the shards of a sweep into the unsharded sweep's table.
    #[command(long_about = MERGE_ABOUT, after_help = EXIT_CODES)]
    Merge(MergeArgs),
}

const MERGE_ABOUT: &str = "Join the shards of a sweep into the unsharded sweep's table.

`sweep ... --shard K/N -o part-K.csv` runs the K-th of N contiguous blocks
of a study's cases and writes part-K.csv.manifest.json beside it: the
study's SHA-256 hash (bridgedyn's version, the config's text, the --set
overrides and the grids), K, N, the block's cases, and what the part holds:
its rows, each case's row count, and a SHA-256 of its content and of each
block of 4096 rows (a Parquet part holds the manifest in its metadata).

`merge` checks that the parts are every shard of one study, each once, and
reads every row against its part's manifest: the header, each row's field
count, each case's grid values in order, the row count and the hashes. It
writes their rows in case order under one header: byte for byte what the
unsharded sweep writes, for any N and --jobs. A missing, repeated, foreign,
cut or edited part is an error that names it and its first bad line, and
nothing is written. `sweep --resume` makes the same check and reruns a part
that fails it. The merged CSV gets a manifest too (shard 1 of 1).

Slurm: `sbatch --array=1-N` or `--array=MIN-MAX:STEP` with `--shard auto`
(task ID = MIN + (K - 1) STEP; see examples/slurm/study.sbatch). GNU parallel, eight shards:
  parallel bridgedyn sweep study.toml --grid road.seed=1:1000:1 \\
    --shard {}/8 --resume -o part-{}.csv ::: 1 2 3 4 5 6 7 8
  bridgedyn merge part-*.csv -o study.csv";

const ALLOWANCES_ABOUT: &str =
    "Design codes' dynamic allowances (1 + IM) for the bridge's span and frequency.

Prints the bridge's span and first flexural frequency (p11 / 2 pi, Hz), then
the allowance 1 + IM of each design code whose formula could be confirmed
from a source, with its clause and what it applies to: AASHTO LRFD art.
3.6.2.1 (1.33; 1.15 fatigue; 1.75 deck joints), AASHTO Standard
Specifications art. 3.8.2.1 (1 + 15.24/(L + 38.1) <= 1.30, L the span in m)
and JTG D60-2004 4.3.2 (1 + mu(f)). The codes left out are named. Each
allowance belongs to its code's own load model: beside a computed AF it is
indicative, not a design check.";

const STATS_ABOUT: &str = "Statistics of a sweep over one key: a Monte Carlo study over road seeds.

Reads a sweep CSV or Parquet file (e.g. `sweep ... --grid road.seed=1:200:1
-o study.csv`; a study without rows is an error)
and groups its rows by every swept key but the one given with --over, and
by y. Per group and per quantity (afd_max, afm_max, r_max, axle_force_max)
it gives count, mean, std (the sample standard deviation, n - 1), min, p05,
p50, p95 and max; quantiles interpolate linearly between order statistics
(Hyndman and Fan's definition 7, as NumPy and R by default). Failed cases
(status = error) and null factors are left out of the counts, with a note
on stderr. -o writes CSV: the grouping keys by their dotted names, y, then
<quantity>_<statistic> columns (e.g. afm_max_p95); --json prints JSON.";

const ROAD_ABOUT: &str = "The road each wheel track sees, as CSV, and its estimated spectrum.

Builds the config's [road] over the whole path of its vehicle (from the last
axle's start to the front axle's end, x in bridge coordinates, m) and writes
the elevations (m, positive up) the left (+y) and right (-y) wheel tracks
see after the tyre's envelopment, every 0.01 m, as CSV with the header
x,left,right. A wheel on the vehicle's centre line reads their mean.

The road is level, or random after ISO 8608 (road.class A-H at the class's
geometric-mean Gd(n0), or road.psd = Gd(n0) in m^3; n0 = 0.1 cycles/m,
road.waviness w default 2, road.band default [0.01, 4] cycles/m,
road.seed default 1, road.tracks \"coherent\" (default), \"identical\" or
\"independent\"), or measured (road.profile, a CSV x,left[,right] in m,
relative to the config's folder, linearly interpolated); [[road.feature]]s
(ramp, step, cosine-bump, joint: position, length, height in m) are added.
road.envelope (default 0) is the tyre's moving-average length in m.

--psd writes Welch's estimate of each track's one-sided PSD (m^3) with the
target G_d(n) times the envelope's sinc^2 gain, as CSV n,left,right,target
(target empty for a measured or level road).";

const VEHICLE_ABOUT: &str =
    "A vehicle's degrees of freedom, static axle loads and natural frequencies.

Reads only the config's [vehicle] (a bridge is not needed) and prints, so
that a vehicle can be checked before it is run:
  - its weight (N; bodies and unsprung masses) and its degrees of freedom
    (displacements positive down; pitch positive lowers the back, roll
    positive lowers the +y side);
  - each axle's position (m behind the front axle), body, track, wheels,
    static load (N) and share of the weight, from the springs when the
    vehicle is statically indeterminate;
  - the undamped natural frequencies on a rigid road (Hz).";

const PLOT_ABOUT: &str =
    "Figures as SVG (and PNG): spectra, history curves, transverse distributions.

Each INPUT is one of:
  OUT.csv   a `sweep` CSV: AFD max and AFM max against the swept key (the
            innermost numeric one that varies, or --x), one line per output
            point and per value of every other varying key, as in Figs. 2-9.
            When bridge.model varies, the beam line is dashed in the colour
            of its plate line (Figs. 6-7). Over ten lines and several
            points, each point gets a row of panels, AFD beside AFM (Figs.
            8-9). When only the points vary, against y/b: the transverse
            distribution of Figs. 17-18.
  OUT.parquet  a `sweep` Parquet file, drawn as its CSV would be.
  OUT.mcap  a `run` MCAP: R/(Mg) against the load position x/a on one panel,
            AFM (solid) and AFD (dashed) at each output point on another, as
            in Figs. 10-16.
  CASE.toml a config, computed now: a sweep over its sweep.grid if it has
            one, else one crossing; --set applies to it.

The title is --title, or the config's `title` (also kept in a run's MCAP), or
the file name. Axes are labelled with the quantity; the line AF = 1 (or
R/(Mg) = 1) is drawn in grey. Text uses the generic sans-serif font, so the
SVG opens in any browser; --png also writes a PNG (1920 px wide, DejaVu Sans
built in) beside each SVG. Hovering a line in a browser shows its label and
extremes.

With one INPUT, -o is the SVG file (or a folder to write INPUT-stem.svg in);
with several, -o is a folder, created if missing, and each figure is named
after its input: `bridgedyn plot configs/paper/*.toml -o docs/figures`
renders the paper's figure set. Nothing is written unless every input plots.";

const SWEEP_ABOUT: &str = "Amplification spectra: crossings over grids of config values.

Each --grid KEY=SPEC sweeps one config key: SPEC is start:stop:step (exact
decimal steps, stop included when on the grid, at most 1000000 values) or
v1,v2,... (TOML values; bare words such as plate,beam are strings). Several
grids form the Cartesian product, the first outermost; a key may have one
grid only.
Cases run in parallel (--jobs, default and most: all cores); the output is
identical for any --jobs. Modes and static tables are computed once per
distinct bridge, lane, patch and output points.

-o writes a CSV with one row per case and output point: a column per swept key
(its dotted name), then y, afd_max, afm_max, x_at_afd_max, x_at_afm_max,
r_max, r_min (R/(Mg)), axle_force_max, contact_lost, x_at_contact_lost,
flights (times a wheel left the ground), deflection_max,
deflection_min, moment_max, moment_min, static_deflection, static_moment,
error_estimate, truncation_estimate, step_s (the final step, s; empty for
the adaptive pair), refinements (how many times the engine halved it),
status and error. A null AF is an empty field. --json writes
every case; --mcap writes a /spectrum channel for Foxglove. Rows are written
as cases finish, in case order. A case that fails (a cost limit that stops
the engine's refinement, an estimate above solver.max_error at a given step
or tolerance, an unstable given step, an invalid value) is a row with status
= error and the message; the study goes on, and exits with that case's code.
A progress bar is drawn on stderr when it is a terminal.

-o study.parquet writes the same rows as typed Parquet columns. --shard K/N
runs the K-th of N contiguous blocks of the cases (auto: from a Slurm job
array) and writes a manifest for `bridgedyn merge`; --resume skips a shard
already written. See `bridgedyn merge --help`.";

const CHECK_ABOUT: &str =
    "A regression gate: rerun the cases of a baseline and compare their peaks.

The baseline is TOML: an optional file-wide `tolerance` (relative drift,
default 1e-6) and [[case]] tables, each with `config` (a path relative to the
baseline), optional `set` (a list of \"KEY=VALUE\" overrides) and `tolerance`,
and the expected values under the names of the run summary:
[case.interaction_force] max/min/x_at_max/x_at_min, [[case.points]] with y and
any of afd_max/afm_max/x_at_afd_max/x_at_afm_max/static_delta_d/static_delta_m,
and contact_lost. Any other key is an error (exit 2, with its line), and so
is a case that checks no value. It prints case, quantity, expected, got and
relative drift, and exits 1 if any value drifts beyond its tolerance.
--bless rewrites the expected values with the values got, keeping the file's
layout and comments.";

const RUN_ABOUT: &str = "One crossing of a vehicle: time histories and peak amplifications.

The vehicle ([vehicle]: a preset or bodies and axles; or [load]: the paper's
sprung mass on a square patch, run as a one-axle vehicle) crosses the span
along its lane; the bridge starts at rest and the vehicle in static
equilibrium (the paper's mass at z = delta3 M g / k, zero velocity). Give the [load] either by the paper's
parameters, speed_parameter (alpha = vT/2a), frequency_ratio (delta1 =
omega/p11, 0 for a constant force), mass_ratio (delta2 = M/(rho a b)) and
initial_oscillation (delta3, default 0), or physically, mass, stiffness, speed
and initial_displacement (default 0), in the config's units; g defaults to
9.81. bridge.model = \"beam\" uses beam theory instead of the plate.

By default the engine chooses its own discretisation: fixed RKN4 steps from a
tenth of the shortest period of the coupled system (bridge modes, vehicle,
load passage), halved until every peak's estimated error is within
solver.max_error (default 1e-3, relative to the peak's scale); it exits 3
only at a cost limit, naming it. A given solver.step (a fraction of that
period) or solver.tolerance (the adaptive RKN6(4) pair) is honoured: a run
whose estimate exceeds solver.max_error, or whose step the coupled system
makes unstable, exits 3 with the exact --set to try, and prints nothing
else. Peaks are found on the continuous solution; each has its integration
error, estimated against a more accurate companion pass. With neither
solver.m nor solver.n given, the engine also picks the modes, until the
modal truncation_estimate is within max_error/2 and, where the engine
chooses the step too, the two estimates together within max_error, over at
most 6 runs; on a terminal each run that grows them prints a line on stderr.
solver.integrator = \"exponential\" advances every mode and the vehicle
exactly for a cubic-Hermite interface instead, with steps set by the vehicle
and the road, not the highest mode (its solver.step is a fraction of
2 pi / max(vehicle's highest frequency, load passage, lowest bridge mode,
passage over the shortest road feature); its first step at defaults is a
tenth of that, a twentieth on a generated or measured profile). It is
opt-in while it is not yet faster than the default (docs/model.md 6.1).

It prints the peaks: R/(Mg) and, per output point, AFD and AFM (eqs. 18-19:
responses over the signed static extremes under Mg) with the load positions
x/a where they occur, then the dynamic and static extremes of the deflection
W and the moment Mx in the config's units. An AF whose static extreme is
negligible (below 1e-3 of the largest among the points) is null, with a
warning. -o writes the time histories as MCAP for Foxglove (/vehicle with
every wheel's position and contact force and every DOF, /midspan, /modes,
/summary; strict JSON schemas); --summary writes the JSON summary, every
peak with its error estimate.";

const STATICS_ABOUT: &str = "Static influence coefficients at the midspan output points.

A unit load P spread over a square patch of half-side e (load.patch = e/a,
default 0.025) moves along the lane y = c (load.lane = c/b, default 0). For
each output point (output.points, y/b at x = a/2, default [-0.45, 0, 0.45])
it prints the static extremes along the lane, sign kept, and where they occur:

  delta_D    deflection coefficient, W = P a^2 delta_D / Dx
  delta_M    moment coefficient, Mx = P delta_M, Mx = -(Dx W_xx + D1 W_yy)
  delta_My   transverse moment coefficient, My = P delta_My
  x/a        load position (patch centre / span) of the extreme
  terms      harmonics summed; error: estimated relative truncation error

The extremes normalise the amplification factors AFD and AFM (eqs. 18-19).
At an unloaded edge they are negative.";

const MODES_ABOUT: &str = "The plate's natural frequencies and modes (Table 2 of the paper).

For every harmonic m in solver.m (default [1]) it finds the first solver.n
(default 5) modes Y_mn(y) sin(m pi x / a), symmetric and antisymmetric in y,
and prints them sorted by frequency:

  m, n       harmonic along the span, rank within the harmonic
  symmetry   symmetric or antisymmetric about the centre line
  alpha      alpha_mn of the Appendix (nondimensional, per width b)
  beta       beta_mn; negative values mean beta^2 < 0 (hyperbolic shape,
             D1 > 0, below the beam frequency) and give -|beta|
  lambda     rho p^2 a^4 / Dx (nondimensional)
  omega      circular frequency p_mn, rad per unit of time of the config
  frequency  p_mn / 2 pi, Hz when the config's time unit is the second";

/// `bridgedyn statics`.
#[derive(Debug, Args)]
pub struct StaticsArgs {
    #[command(flatten)]
    pub config: ConfigArgs,

    /// Print JSON, `{"lane", "patch", "points": [{"y", "delta_d", "delta_m",
    /// "x_at_delta_d", "x_at_delta_m", "delta_my", "x_at_delta_my", "terms_d",
    /// "error_d", "terms_m", "error_m"}]}`, instead of a table. x is the load
    /// position / a, y is y/b.
    #[arg(long)]
    pub json: bool,

    /// Also write the influence lines to this CSV file, in long form: columns
    /// x (load position / a), y (y/b), delta_d, delta_m, delta_my.
    #[arg(long, value_name = "OUT.csv")]
    pub line: Option<PathBuf>,

    /// Load positions in the --line CSV, evenly spaced from x/a = 0 to 1.
    #[arg(long, value_name = "N", default_value_t = 201)]
    pub line_samples: usize,
}

/// `bridgedyn run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    #[command(flatten)]
    pub config: ConfigArgs,

    /// Write the time histories to this MCAP file (channels /vehicle,
    /// /midspan, /modes; log time = simulated time in ns).
    #[arg(short = 'o', long = "output", value_name = "OUT.mcap")]
    pub output: Option<PathBuf>,

    /// Write the JSON summary of the peaks to this file.
    #[arg(long, value_name = "OUT.json")]
    pub summary: Option<PathBuf>,

    /// Print the JSON summary instead of a table: {"interaction_force":
    /// {"max", "min", "x_at_max", "x_at_min"}, "points": [{"y", "afd_max",
    /// "afm_max", "x_at_afd_max", "x_at_afm_max", ...}], "contact_lost", ...}.
    #[arg(long)]
    pub json: bool,
}

/// `bridgedyn sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    #[command(flatten)]
    pub config: ConfigArgs,

    /// A swept key: KEY=start:stop:step or KEY=v1,v2,... Repeatable.
    #[arg(long = "grid", value_name = "KEY=SPEC")]
    pub grids: Vec<String>,

    /// The table to write: CSV, or Parquet (typed columns) for a name
    /// ending in .parquet.
    #[arg(short = 'o', long = "output", value_name = "OUT.csv|OUT.parquet")]
    pub output: PathBuf,

    /// Also write every case's summary as JSON.
    #[arg(long, value_name = "OUT.json")]
    pub json: Option<PathBuf>,

    /// Also write a /spectrum MCAP channel (one message per case).
    #[arg(long, value_name = "OUT.mcap")]
    pub mcap: Option<PathBuf>,

    /// Worker threads, from 1 to the number of cores available (default: all
    /// of them); a larger N is capped there, with a note on stderr.
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,

    /// Run only the K-th of N contiguous blocks of the study's cases (K from
    /// 1), writing OUT.manifest.json beside the CSV for `bridgedyn merge`;
    /// `auto` reads Slurm's SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN and
    /// SLURM_ARRAY_TASK_COUNT.
    #[arg(long, value_name = "K/N|auto")]
    pub shard: Option<String>,

    /// With --shard: do nothing if the output and its manifest already hold
    /// this shard of this study.
    #[arg(long, requires = "shard")]
    pub resume: bool,
}

/// `bridgedyn merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The parts: the outputs of `sweep --shard K/N` (each CSV with its
    /// OUT.manifest.json, or Parquet files), in any order.
    #[arg(value_name = "PARTS", required = true)]
    pub parts: Vec<PathBuf>,

    /// The merged table, CSV or Parquet as the parts are: byte for byte the
    /// unsharded sweep's.
    #[arg(short = 'o', long = "output", value_name = "OUT.csv|OUT.parquet")]
    pub output: PathBuf,
}

/// `bridgedyn check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The baseline TOML file.
    #[arg(value_name = "BASELINE.toml")]
    pub baseline: PathBuf,

    /// Rewrite the expected values with the values computed now.
    #[arg(long)]
    pub bless: bool,
}

/// `bridgedyn plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// What to plot: sweep CSVs, run MCAPs or configs (.toml).
    #[arg(value_name = "INPUT", required = true)]
    pub inputs: Vec<PathBuf>,

    /// The SVG file to write, or a folder for one figure per input.
    #[arg(short = 'o', long = "output", value_name = "OUT.svg|DIR")]
    pub output: PathBuf,

    /// Also write a PNG beside each SVG (same name, .png).
    #[arg(long)]
    pub png: bool,

    /// For sweep CSVs: the column on the horizontal axis, a swept key (e.g.
    /// load.frequency_ratio) or y. Default: the innermost numeric swept key
    /// that varies, else y.
    #[arg(long = "x", value_name = "KEY")]
    pub x_key: Option<String>,

    /// The figure's title (one INPUT only). Default: the config's `title`,
    /// else the file name.
    #[arg(long, value_name = "TEXT")]
    pub title: Option<String>,

    /// For config inputs: override a key, as in `run --set`. Repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub overrides: Vec<String>,

    /// For a stats CSV: the config whose bridge gives the codes'
    /// allowances, drawn as lines (without one, AASHTO LRFD's 1.33 only).
    #[arg(long, value_name = "CONFIG")]
    pub bridge: Option<PathBuf>,

    /// Worker threads for config inputs that sweep, from 1 to the number of
    /// cores available (default: all of them); a larger N is capped there,
    /// with a note on stderr.
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
}

/// Options shared by every command that reads a config.
#[derive(Debug, Args)]
pub struct ConfigArgs {
    /// The case: a TOML file (`[bridge]` and `[solver]` tables).
    #[arg(value_name = "CONFIG")]
    pub config: PathBuf,

    /// Override a config key: a dotted path and a TOML value, e.g.
    /// `--set bridge.d1=0.3` or `--set solver.m=[1,3]`. Repeatable; applied in
    /// order after the file.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub overrides: Vec<String>,
}

/// `bridgedyn allowances`.
#[derive(Debug, Args)]
pub struct AllowancesArgs {
    #[command(flatten)]
    pub config: ConfigArgs,

    /// Print JSON, `{"span", "first_flexural_frequency_hz", "allowances":
    /// [{"code", "applies_to", "factor"}], "left_out": [...], "note"}`.
    #[arg(long)]
    pub json: bool,
}

/// `bridgedyn stats`.
#[derive(Debug, Args)]
pub struct StatsArgs {
    /// The study: a sweep's CSV, or its Parquet file (.parquet).
    #[arg(value_name = "STUDY.csv")]
    pub study: PathBuf,

    /// The swept key the statistics are over, e.g. road.seed.
    #[arg(long, value_name = "KEY")]
    pub over: String,

    /// Write the statistics as CSV.
    #[arg(short = 'o', long = "output", value_name = "OUT.csv")]
    pub output: Option<PathBuf>,

    /// Print them as JSON, `[{"keys": {KEY: value, "y": ...}, "statistics":
    /// {QUANTITY: {"count", "mean", "std", "min", "p05", "p50", "p95",
    /// "max"}}}]`.
    #[arg(long)]
    pub json: bool,
}

/// `bridgedyn road`.
#[derive(Debug, Args)]
pub struct RoadArgs {
    #[command(flatten)]
    pub config: ConfigArgs,

    /// Write the elevations to this CSV (`x,left,right`, m).
    #[arg(short = 'o', long = "output", value_name = "OUT.csv")]
    pub output: PathBuf,

    /// Also write the estimated PSD beside its target to this CSV
    /// (`n,left,right,target`: cycles/m and m^3).
    #[arg(long, value_name = "PSD.csv")]
    pub psd: Option<PathBuf>,
}

/// `bridgedyn vehicle`.
#[derive(Debug, Args)]
pub struct VehicleArgs {
    #[command(flatten)]
    pub config: ConfigArgs,

    /// Print JSON, `{"preset", "weight", "dofs": [names], "axles":
    /// [{"position", "body", "track", "wheels", "static_load", "share"}],
    /// "frequencies_hz": [...]}`, instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// `bridgedyn modes`.
#[derive(Debug, Args)]
pub struct ModesArgs {
    #[command(flatten)]
    pub config: ConfigArgs,

    /// Print JSON, `{"modes": [{"m", "n", "symmetric", "alpha", "beta",
    /// "beta_squared", "lambda", "omega", "frequency_hz"}, ...]}`, sorted by
    /// frequency, instead of a table.
    #[arg(long)]
    pub json: bool,

    /// Check every root against an independent Rayleigh-Ritz discretisation
    /// (solved at two polynomial degrees, whose difference is its own
    /// uncertainty) and report the relative difference of lambda: a mode
    /// passes within max(1e-8, 4 × that uncertainty), is reported unverified
    /// when the uncertainty exceeds 1e-6, and exit 3 follows any failure.
    #[arg(long)]
    pub verify: bool,
}
