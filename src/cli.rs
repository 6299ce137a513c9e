//! Command-line interface (00-product.md, "Command-line contract").

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};
use marsnet_scenario::Override;

/// Mars mission analysis: probe-network jettison targeting, TCM delivery analysis, EDL relay links.
#[derive(Debug, Parser)]
#[command(
    name = "marsnet",
    version,
    about,
    long_about = None,
    propagate_version = true,
    after_long_help = COMMAND_LIST
)]
pub struct Cli {
    /// Worker threads, 1 to 1024 (default: all cores).
    #[arg(long, global = true, value_name = "N", value_parser = parse_threads)]
    pub threads: Option<usize>,
    /// No progress bars or notes on stderr.
    #[arg(long, short, global = true)]
    pub quiet: bool,
    /// More detail on stderr.
    #[arg(long, short, global = true, conflicts_with = "quiet")]
    pub verbose: bool,
    /// The command.
    #[command(subcommand)]
    pub command: Command,
}

/// Top-level commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Probe network delivery from one carrier (Albert & Schaub).
    #[command(subcommand)]
    Target(TargetCommand),
    /// Trajectory-correction maneuvers and delivery accuracy of a Mars lander (Raofi, Phoenix).
    #[command(subcommand)]
    Tcm(TcmCommand),
    /// EDL relay link margins to orbiters, flyby spacecraft and Earth radio telescopes
    /// (Wallace et al., InSight 2018).
    #[command(subcommand)]
    Link(LinkCommand),
    /// Run an analysis over a grid of scenario values and collect result metrics per point:
    /// `marsnet trade tcm mc --vary 'tcm[TCM-1].time=["L+5d","L+15d"]' --metric
    /// total_dv_m_s.p99`, or a study file's `[trade]` table with `--config FILE`.
    Trade(TradeArgs),
    /// Combine the output directories of the shards of one Monte Carlo run into the result of
    /// the unsharded run.
    Merge {
        /// Shard output directories (all shards of one run).
        #[arg(required = true, value_name = "DIR")]
        dirs: Vec<PathBuf>,
        /// Output directory of the merged run.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Replace a non-empty --out that marsnet wrote (never another folder, never a shard);
        /// files you put inside that folder go with it.
        #[arg(long)]
        force: bool,
        /// Which records to compute again and compare bit for bit: `all` (default; any edited
        /// record is found, at the cost of the run's trials once more) or `sample=M`, M random
        /// records per shard (one edited record among a shard's n is found with probability
        /// M/n).
        #[arg(long, value_name = "all|sample=M", default_value = "all", value_parser = parse_verify)]
        verify: marsnet_engine::Verify,
    },
    /// List the embedded scenarios, or print one as TOML.
    Scenarios {
        #[command(subcommand)]
        action: Option<ScenariosAction>,
    },
    /// Print shell completions on stdout, e.g. `marsnet completions bash >
    /// ~/.local/share/bash-completion/completions/marsnet`.
    Completions {
        /// The shell.
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
    /// Print the man page (roff) on stdout, e.g. `marsnet man | man -l -` or
    /// `marsnet man tcm mc > marsnet-tcm-mc.1`.
    Man {
        /// A command's words (`target`, `tcm mc`, ...); none for marsnet(1) itself.
        #[arg(value_name = "COMMAND")]
        command: Vec<String>,
    },
}

/// Every command line, for `marsnet --help` and the man page.
const COMMAND_LIST: &str = "\
Commands:
  marsnet target sweep | design | mc     probe-network delivery (Albert & Schaub)
  marsnet tcm design | mc | budget       TCM delivery analysis (Raofi, Phoenix)
  marsnet link design | mc               EDL relay links (Wallace et al., InSight)
  marsnet trade COMMAND --vary K=V... --metric PATH...   an analysis over a grid of values
  marsnet trade --config STUDY.toml      the same from a study file's [trade] table
  marsnet merge DIR... --out DIR         shards of one Monte Carlo run or trade into the whole
  marsnet scenarios [show NAME]          the embedded scenarios
  marsnet completions SHELL              shell completions (bash, zsh, fish, powershell, elvish)
  marsnet man [COMMAND...]               the man page (roff) of marsnet or of one command";

/// `marsnet scenarios` actions.
#[derive(Debug, Subcommand)]
pub enum ScenariosAction {
    /// Print an embedded scenario as TOML.
    Show {
        /// Scenario name (see `marsnet scenarios`).
        name: String,
    },
}

/// `marsnet link` subcommands.
#[derive(Debug, Subcommand)]
pub enum LinkCommand {
    /// Product 1 / Figs. 6-7, Tables 1-3 geometry: the nominal EDL with its events, the link to
    /// every relay asset vs time and at the events, the direct-to-Earth geometry per launch
    /// date, the sub-Mars point, the orbiter phasing map and window, the flyby target map.
    Design(RunArgs),
    /// Product 2 / Figs. 11-13, Table 3: Monte Carlo of the EDL (entry state and time,
    /// atmosphere, aerodynamics, deploy trigger, roll, wrist motion, orbiter timing, flyby
    /// targeting): percentile traces of the minimum received power per asset, the worst case
    /// (1st percentile minus the beard) and the metric table.
    Mc(LinkMcArgs),
}

/// `marsnet target` subcommands.
#[derive(Debug, Subcommand)]
pub enum TargetCommand {
    /// Table 1 / Figs. 1-2: landing sites of probes jettisoned along +/- along-track and
    /// +/- cross-track, for a list of jettison speeds and a list of separation times.
    Sweep(RunArgs),
    /// Table 2 / Figs. 3, 4, 6: linearized jettison targeting, its linearity limits, and a
    /// network of probe pairs with one common jettison speed.
    Design(RunArgs),
    /// Tables 3-4 / Fig. 8: Monte Carlo of the delivered network under atmosphere, entry,
    /// beta and jettison-speed dispersions; center and shape errors.
    Mc(TargetMcArgs),
}

/// `marsnet tcm` subcommands.
#[derive(Debug, Subcommand)]
pub enum TcmCommand {
    /// Tables 4-5 / Fig. 7: n-body nominal by differential correction, C3/DLA/RLA, entry
    /// aimpoint, K matrix of every TCM, biased injection aimpoint, its impact probability and
    /// removal dV, injection FOM.
    Design(RunArgs),
    /// Tables 6, 10, 11: Monte Carlo of the TCM sequence (injection, OD and Gates execution
    /// errors, TCM-1/2 joint optimization): dV statistics, delivery accuracy after each TCM
    /// beside a linear covariance analysis, non-nominal impact probability.
    Mc(TcmMcArgs),
    /// Table 7: the mission TCM dV budget per trajectory (budget.trajectories, or this
    /// scenario): the dV99 of tcm mc plus the line items (site retargeting within the region,
    /// the final TCM delayed, design margin), each a variant Monte Carlo, and the margin
    /// against mc.dv_allocation_m_s.
    Budget(RunArgs),
}

/// The Monte Carlo flags every `mc` subcommand shares (the trial count has the paper's word:
/// `--trials`, `--samples`, `--cases`).
#[derive(Debug, Args)]
pub struct McFlags {
    /// Random seed (same as --set mc.seed=S).
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
    /// Run only shard K of N (trial indices i with i mod N = K-1); combine the shard folders
    /// with `marsnet merge`.
    #[arg(long, value_name = "K/N", value_parser = parse_shard)]
    pub shard: Option<marsnet_stats::Shard>,
}

/// `target mc` flags.
#[derive(Debug, Args)]
pub struct TargetMcArgs {
    /// Scenario, overrides and output.
    #[command(flatten)]
    pub run: RunArgs,
    /// Number of trials (same as --set mc.trials=N).
    #[arg(long, value_name = "N")]
    pub trials: Option<usize>,
    /// Seed and shard.
    #[command(flatten)]
    pub mc: McFlags,
}

/// `tcm mc` flags.
#[derive(Debug, Args)]
pub struct TcmMcArgs {
    /// Scenario, overrides and output.
    #[command(flatten)]
    pub run: RunArgs,
    /// Number of samples (same as --set mc.samples=N).
    #[arg(long, value_name = "N")]
    pub samples: Option<usize>,
    /// Seed and shard.
    #[command(flatten)]
    pub mc: McFlags,
}

/// `link mc` flags.
#[derive(Debug, Args)]
pub struct LinkMcArgs {
    /// Scenario, overrides and output.
    #[command(flatten)]
    pub run: RunArgs,
    /// Number of cases (same as --set mc.cases=N).
    #[arg(long, value_name = "N")]
    pub cases: Option<usize>,
    /// Seed and shard.
    #[command(flatten)]
    pub mc: McFlags,
}

/// `marsnet trade` flags.
#[derive(Debug, Args)]
pub struct TradeArgs {
    /// The analysis command of every point, e.g. `tcm mc` (not with --config).
    #[arg(value_name = "COMMAND")]
    pub command: Vec<String>,
    /// A study file with a `[trade]` table (command, scenario or config, set, trials, seed,
    /// vary, metrics); --set then overrides its keys, e.g. --set trade.trials=500.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// The points' embedded scenario (default: the command's own).
    #[arg(long, value_name = "NAME", conflicts_with = "scenario_file")]
    pub scenario: Option<String>,
    /// The points' scenario file.
    #[arg(long, value_name = "FILE")]
    pub scenario_file: Option<PathBuf>,
    /// A varied key: KEY=[v1, v2, ...] or KEY=FROM..TO:COUNT (repeatable: a grid). An element
    /// of an array of tables by name or index: tcm[TCM-1].time.
    #[arg(long, value_name = "KEY=VALUES", value_parser = parse_vary)]
    pub vary: Vec<marsnet_trade::Vary>,
    /// A metric: a path into each point's summary.json results, e.g. total_dv_m_s.p99,
    /// tcms[TCM-6].dv_m_s.p99 (repeatable).
    #[arg(long, value_name = "PATH")]
    pub metric: Vec<String>,
    /// Override a key of every point's scenario (of the study file with --config).
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = parse_override)]
    pub overrides: Vec<Override>,
    /// The points' trial count (--trials/--samples/--cases of the command).
    #[arg(long, value_name = "N")]
    pub trials: Option<u64>,
    /// The points' seed.
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
    /// Run only shard K of N of the points; combine with `marsnet merge`.
    #[arg(long, value_name = "K/N", value_parser = parse_shard)]
    pub shard: Option<marsnet_stats::Shard>,
    /// Output directory (default: marsnet-out/trade).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Replace a non-empty --out that marsnet wrote (it holds .marsnet-output); files you put
    /// inside that folder go with it.
    #[arg(long)]
    pub force: bool,
}

fn parse_verify(s: &str) -> Result<marsnet_engine::Verify, String> {
    s.parse()
        .map_err(|e: marsnet_engine::EngineError| e.to_string())
}

fn parse_vary(s: &str) -> Result<marsnet_trade::Vary, String> {
    s.parse()
}

fn parse_shard(s: &str) -> Result<marsnet_stats::Shard, String> {
    s.parse()
        .map_err(|e: marsnet_stats::StatsError| e.to_string())
}

/// Flags shared by every analysis run.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// An embedded scenario by name (default: the command's own, e.g. cerberus-network).
    #[arg(long, value_name = "NAME", conflicts_with = "config")]
    pub scenario: Option<String>,
    /// A scenario file (TOML); keys left out take the defaults.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Override one scenario key, e.g. --set probe.beta_kg_m2=12 (repeatable, applied in order).
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = parse_override)]
    pub overrides: Vec<Override>,
    /// Output directory (default: marsnet-out/<command>-<subcommand>, where a previous marsnet
    /// run is replaced).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Replace a non-empty --out that marsnet wrote (it holds .marsnet-output); other folders
    /// are never replaced. Files you put inside a marsnet output folder go with it.
    #[arg(long)]
    pub force: bool,
}

/// The most worker threads a run starts (a bound that keeps start-up instant; far above the
/// cores of any machine the trials could use).
pub const MAX_THREADS: usize = 1024;

fn parse_threads(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if (1..=MAX_THREADS).contains(&n) => Ok(n),
        _ => Err(format!("must be a whole number in 1..={MAX_THREADS}")),
    }
}

/// The thread count `RAYON_NUM_THREADS` asks for when `--threads` is not given, held to the same
/// bound as `--threads` (rayon alone would start any number). Unset or empty: `None` (all cores).
///
/// # Errors
/// A value that is not a whole number in 1..=[`MAX_THREADS`] (rayon's own `0` = all cores is
/// accepted as unset).
pub fn threads_from_env() -> anyhow::Result<Option<usize>> {
    let Some(v) = std::env::var_os("RAYON_NUM_THREADS") else {
        return Ok(None);
    };
    let text = v.to_string_lossy();
    if text.trim().is_empty() || text.trim() == "0" {
        return Ok(None);
    }
    parse_threads(&text)
        .map(Some)
        .map_err(|e| anyhow::anyhow!("RAYON_NUM_THREADS={text}: {e} (or give --threads N)"))
}

fn parse_override(s: &str) -> Result<Override, String> {
    s.parse()
}
