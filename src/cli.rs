//! The command line (clap 4, derive).

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};
use pdp8::model::Model;
use pdp8::time::Nanos;

use crate::numbers::{parse_count, parse_presses, parse_seconds, parse_speed};
use crate::octal::parse_word;

/// manip8: a cycle-exact PDP-8/I, and Whitney's 1968 supervisory-controlled manipulator.
///
/// Without a subcommand it boots the planner at 5000 on the `film` scenario with the terminal as
/// the teletype, at the real machine's speed: type IS, as Whitney did.
#[derive(Debug, Parser)]
#[command(version, about, long_about = None)]
pub struct Cli {
    /// What to do (default: the planner on the rig, as `manip8 run` with its defaults, paced to
    /// the wall clock at a terminal).
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Load paper tapes (BIN or RIM, detected) into core and run them on the console teletype.
    Tape(TapeArgs),
    /// Boot a program on the manipulator rig with the plotting table of a scenario.
    Run(RunCmdArgs),
    /// Show the thesis's film: the planner on the `film` table plays the film's dialogue
    /// (grasp, carry, collisions, walls), in the operator's console at a terminal, at ten times
    /// real time. `--doorway`: Chapter V's blocked doorway (DW on `figure13`, typed and
    /// executed). `--echo`: the console-teletype echo demonstration.
    Demo(DemoArgs),
    /// Write the built-in planner's paper tape (BIN) and listing, to load it elsewhere (SIMH, a
    /// real PDP-8/I with this rig) or to read it, or print its words per page (`--budget`);
    /// `--no-option`: the thesis-map build's.
    Firmware(FirmwareArgs),
    /// Run an experiment on the emulated apparatus (`delay`: the operator at a distance,
    /// supervisory against rate control under transmission delay; docs/delay.md).
    Experiment(crate::experiment::ExperimentArgs),
    /// Chapter V's blocked doorway on the host: eq. 9's Pick-Put answer (what the planner's
    /// `DW` types) and the formal solution, the whole state space searched exactly by A*
    /// (docs/chapter5.md). The defaults are the `figure13` scenario's problem.
    Formal(FormalArgs),
}

/// `manip8 formal`.
#[derive(Debug, Clone, Args)]
pub struct FormalArgs {
    /// A built-in scenario (`figure13`, `doorway`, ...) or a TOML file.
    #[arg(long, default_value = "figure13")]
    pub scenario: String,
    /// The block to take to X (its name in the scenario).
    #[arg(long, default_value = "A")]
    pub object: String,
    /// The blockers B1... (block names, spaces between).
    #[arg(long, default_value = "B1 B2")]
    pub blockers: String,
    /// X, A's destination, as x,y.
    #[arg(long, default_value = "11,13")]
    pub x: String,
    /// L0, the jaws' last place, as x,y.
    #[arg(long, default_value = "13,12")]
    pub l0: String,
    /// The places L1... out of A's way, as x,y (spaces between).
    #[arg(long, default_value = "12,4 3,13 10,4")]
    pub places: String,
    /// Only eq. 9 (the formal search can take a while on big spaces).
    #[arg(long)]
    pub no_formal: bool,
}

/// `manip8 firmware`.
#[derive(Debug, Clone, Args)]
pub struct FirmwareArgs {
    /// Write the BIN tape here.
    #[arg(long, value_name = "FILE.bin")]
    pub bin: Option<PathBuf>,
    /// Write the assembly listing here.
    #[arg(long, value_name = "FILE.lst")]
    pub list: Option<PathBuf>,
    /// Print the planner's words per page against the thesis's memory map (docs/firmware.md).
    #[arg(long)]
    pub budget: bool,
    /// The thesis-map build instead: the planner without the option of ours (page 7400–7577:
    /// EST's lateral estimate, the width typed after a grip, TOUCHED WITH SENSORS OFF, RETREAT
    /// BLOCKED) and without Chapter V (5200–7377), every word inside the thesis's map. For
    /// --bin, --list and --budget; run the
    /// tape with `manip8 run --firmware FILE.bin`.
    #[arg(long)]
    pub no_option: bool,
}

/// The processor model to emulate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ModelArg {
    /// The 1968 PDP-8/I (1.5 µs core, KL8/I console).
    Pdp8i,
    /// The 1970 PDP-8/E (1.2/1.4 µs cycles, BSW, 8/E processor IOTs, KL8-E console).
    Pdp8e,
}

impl From<ModelArg> for Model {
    fn from(m: ModelArg) -> Model {
        match m {
            ModelArg::Pdp8i => Model::Pdp8I,
            ModelArg::Pdp8e => Model::Pdp8E,
        }
    }
}

/// Options shared by everything that runs the machine on the console.
#[derive(Debug, Clone, Args)]
pub struct RunArgs {
    /// Pace emulated time to the wall clock (for interactive use); otherwise run as fast as the
    /// host allows.
    #[arg(long)]
    pub realtime: bool,
    /// Keystrokes for the console keyboard, typed as an operator would (ASR-33 speed, upper
    /// case). Escapes: \r RETURN, \n LINE FEED, \t, \e ALT MODE, \a, \\, \NNN octal. Without it
    /// the keyboard is the terminal, or standard input when that is not a terminal.
    #[arg(long, value_name = "TEXT")]
    pub input: Option<String>,
    /// Stop (successfully) once the teleprinter has printed TEXT (parity stripped; same escapes
    /// as --input).
    #[arg(long, value_name = "TEXT")]
    pub until: Option<String>,
    /// Stop after this many instructions (exit status 3): a whole number, 1000000 or 1e6.
    #[arg(long, value_name = "N", value_parser = parse_count)]
    pub limit_instructions: Option<u64>,
    /// Stop after this much emulated time, in seconds (exit status 3): 2, 0.5, 1e6, … (to the
    /// nanosecond, at most 18446744073).
    #[arg(long, value_name = "SECONDS", value_parser = parse_seconds)]
    pub limit_time: Option<Nanos>,
    /// Print every instruction to standard error as it runs (PC, registers before, the
    /// instruction disassembled, the effective address, the emulated time).
    #[arg(long)]
    pub trace: bool,
}

/// Which paper-tape reader the bootstrap reads through.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ReaderArg {
    /// The ASR-33's own reader, through the KL8/I (10 frames a second).
    Tty,
    /// The PR8/I high-speed reader (300 frames a second).
    Ptr,
}

impl From<ReaderArg> for pdp8::loaders::Reader {
    fn from(r: ReaderArg) -> pdp8::loaders::Reader {
        match r {
            ReaderArg::Tty => pdp8::loaders::Reader::LowSpeed,
            ReaderArg::Ptr => pdp8::loaders::Reader::HighSpeed,
        }
    }
}

/// `manip8 tape`.
#[derive(Debug, Clone, Args)]
pub struct TapeArgs {
    /// The tapes to load, in order (BIN or RIM; the format is detected). With --boot, the
    /// tapes the BIN loader reads. May be left out with --do (the script loads or boots) and
    /// with --tui (core empty and the machine stopped, for toggling in at the front panel).
    #[arg(value_name = "FILE", required_unless_present_any = ["do_file", "tui"])]
    pub files: Vec<PathBuf>,
    /// Load every section of a BIN tape (as DEC's BIN loader does when CONT is pressed at each
    /// halt), not only the first.
    #[arg(long)]
    pub all_sections: bool,
    /// Boot the 1968 way: toggle the RIM loader in at 7756 from the panel, read this BIN loader
    /// tape (RIM, e.g. DEC-08-LBAA-PM) through the reader, then the FILEs with it (CONT at each
    /// halt with AC = 0), then LOAD ADD --start and START.
    #[arg(long, value_name = "LOADER")]
    pub boot: Option<PathBuf>,
    /// The reader --boot reads through.
    #[arg(long, value_enum, default_value_t = ReaderArg::Tty)]
    pub reader: ReaderArg,
    /// Put this tape in the PR8/I high-speed reader for the program to read (300 frames/s).
    #[arg(long, value_name = "FILE")]
    pub ptr: Option<PathBuf>,
    /// Punch the PP8/I high-speed punch's output into this file (50 frames/s).
    #[arg(long, value_name = "FILE")]
    pub ptp: Option<PathBuf>,
    /// Symbols for the monitor: PAL-8 source (assembled) or a `pal8 --json` file.
    #[arg(long, value_name = "FILE.pa|FILE.json")]
    pub symbols: Option<PathBuf>,
    /// The console: the teletype's paper above the full PDP-8/I front panel, worked from the
    /// keyboard and the mouse (docs/console.md#the-front-panel). It stops at --limit-time and
    /// --limit-instructions; the keyboard is yours (no --input, --until, --trace).
    #[arg(long, conflicts_with_all = ["do_file", "input", "until", "trace"])]
    pub tui: bool,
    /// Run monitor commands from FILE (docs/console.md#the-monitor), SIMH's `do` file.
    #[arg(long = "do", value_name = "FILE")]
    pub do_file: Option<PathBuf>,
    /// Start address (octal), as set in the switches before LOAD ADD and START.
    #[arg(long, default_value = "0200", value_parser = parse_word, value_name = "OCTAL")]
    pub start: u16,
    /// Switch register (octal).
    #[arg(long, default_value = "0000", value_parser = parse_word, value_name = "OCTAL")]
    pub sr: u16,
    /// Processor model.
    #[arg(long, value_enum, default_value_t = ModelArg::Pdp8i)]
    pub model: ModelArg,
    /// Fit the extended arithmetic element (KE8/I on the 8/I, KE8-E on the 8/E).
    #[arg(long)]
    pub eae: bool,
    /// Press CONT this many times when the program halts before stopping for good.
    #[arg(long, default_value = "0", value_name = "N", value_parser = parse_presses)]
    pub cont: u32,
    /// Run options.
    #[command(flatten)]
    pub run: RunArgs,
}

/// The default of `manip8 demo --speed`: ten times real time (the film's two emulated minutes
/// in about 12 s, the teletype still readable as it prints).
pub const DEMO_SPEED_DEFAULT: &str = "10";

/// Options of `manip8 demo`.
#[derive(Debug, Clone, Args)]
pub struct DemoArgs {
    /// Pace emulated time to N times real time (from 0.001 to 1000000: 10, 0.5, 1e3, …).
    #[arg(long, value_name = "N", value_parser = parse_speed, default_value = DEMO_SPEED_DEFAULT,
          conflicts_with_all = ["fast", "realtime"])]
    pub speed: f64,
    /// Real time: the 1968 machine's own pace (same as --speed 1).
    #[arg(long, conflicts_with = "fast")]
    pub realtime: bool,
    /// As fast as the host allows (with --echo: instead of the real machine's speed).
    #[arg(long)]
    pub fast: bool,
    /// The bare teletype on standard output even at a terminal (the default when standard
    /// output is not a terminal).
    #[arg(long)]
    pub no_tui: bool,
    /// The console-teletype demonstration instead (firmware/demo/: a banner, then an echo of
    /// what is typed).
    #[arg(long, conflicts_with_all = ["speed", "realtime", "no_tui"])]
    pub echo: bool,
    /// Chapter V's blocked doorway instead (docs/chapter5.md): the planner on the `figure13`
    /// table, its walls known, plays firmware/scripts/figure13-dw.txt (the blocks named, IS,
    /// DW): the Pick-Put answer typed, then executed with PK and CY (about 94 s of PDP-8 time,
    /// 39 s of it the silent search).
    #[arg(long, conflicts_with = "echo")]
    pub doorway: bool,
}

/// A two-position switch on the rig's panel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Switch {
    /// On.
    On,
    /// Off.
    Off,
}

/// When a scripted operator types the next line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Pacing {
    /// The program waits for input, the teletype has been quiet and the jaws still for 0.5 s.
    Settled,
    /// The program waits for input and the teletype has been quiet for 0.5 s (the jaws may be
    /// moving: a line `H` then stops them).
    Quiet,
    /// As soon as the program waits for input (type-ahead).
    Immediate,
}

/// The default of `manip8 run --end-quiet`, in seconds: the planner's longest silent stretch
/// (Ford's algorithm on a crowded 15 × 15 graph, a few passes of about 0.1 s) with a wide margin.
pub const END_QUIET_DEFAULT: &str = "5";

/// `manip8 run`.
#[derive(Debug, Clone, Args)]
pub struct RunCmdArgs {
    /// The scenario: a built-in name (film, maze, doorway, delay, figure13, thesis-maze) or a
    /// TOML file.
    #[arg(long, default_value = "film", value_name = "NAME|FILE")]
    pub scenario: String,
    /// The program: `planner` (the built-in planner firmware, the default), `rig-demo` (the
    /// built-in rig demonstration), a paper tape (BIN or RIM, detected) or PAL-8 source (`.pa`,
    /// assembled with the rig's IOT names predefined).
    #[arg(long, value_name = "FILE")]
    pub firmware: Option<PathBuf>,
    /// Start address (octal). Default: the program's START label (PAL-8 source and the
    /// built-in demonstration), else 0200.
    #[arg(long, value_parser = parse_word, value_name = "OCTAL")]
    pub start: Option<u16>,
    /// Lines for the operator to type, one at a time, each when the program waits for input and
    /// the teletype has been quiet (and, with the default --pacing settled, the jaws still) for
    /// half a second. Without it the keyboard is the terminal,
    /// or standard input (read the same way, a line at a time) when that is not a terminal.
    #[arg(long, value_name = "FILE")]
    pub script: Option<PathBuf>,
    /// When the scripted operator types each line.
    #[arg(long, value_enum, default_value_t = Pacing::Settled)]
    pub pacing: Pacing,
    /// Once the script is used up, how long the program must wait for input with the teletype
    /// quiet and the jaws still before the run ends, in emulated seconds: long enough for the
    /// planner to plan (Ford's algorithm prints nothing while it runs) and carry out the last
    /// command. 0 ends the run as soon as the operator would have typed another line.
    #[arg(long, value_name = "SECONDS", value_parser = parse_seconds,
          default_value = END_QUIET_DEFAULT)]
    pub end_quiet: Nanos,
    /// Switch register (octal).
    #[arg(long, default_value = "0000", value_parser = parse_word, value_name = "OCTAL")]
    pub sr: u16,
    /// Pace emulated time to the wall clock (same as --speed 1).
    #[arg(long, conflicts_with = "speed")]
    pub realtime: bool,
    /// Pace emulated time to N times real time (from 0.001 to 1000000: 10, 0.5, 1e3, …). Without it or --realtime the
    /// run goes as fast as the host allows.
    #[arg(long, value_name = "N", value_parser = parse_speed)]
    pub speed: Option<f64>,
    /// Write the truth at the end (machine, rig counters, jaws, blocks, sensors) as JSON.
    #[arg(long, value_name = "FILE.json")]
    pub report: Option<PathBuf>,
    /// Write every teletype character, printed and typed, with its emulated time, as JSON
    /// lines.
    #[arg(long, value_name = "FILE")]
    pub transcript: Option<PathBuf>,
    /// Write a picture of the run (SVG): walls, blocks at start and end, the jaws'
    /// trajectory, collisions and planned paths. In the console, Ctrl-P writes it too.
    #[arg(long, value_name = "FILE.svg")]
    pub svg: Option<PathBuf>,
    /// Stop after this much emulated time, in seconds (exit status 3): 2, 0.5, 1e6, … (to the
    /// nanosecond, at most 18446744073).
    #[arg(long, value_name = "SECONDS", value_parser = parse_seconds)]
    pub limit_time: Option<Nanos>,
    /// Ford's algorithm made visible (docs/firmware.md): write an SVG frame into DIR for every
    /// pass of every planning of the run (D, the arrows, the pass, the sweep order, the tally
    /// and the switch decision, read from the built-in planner's memory at each pass's end).
    /// Runs on the bare teletype.
    #[arg(long, value_name = "DIR")]
    pub svg_passes: Option<PathBuf>,
    /// With --svg-passes: beside each planning, the same IS (initial state, switches,
    /// criterion) planned by a second built-in planner that knows this scenario's walls.
    #[arg(long, value_name = "NAME|FILE", requires = "svg_passes")]
    pub svg_passes_beside: Option<String>,
    /// Tell the built-in planner the scenario's walls before START (WALTBL preloaded with the
    /// wall points, as `NM … W` would enter them), so that it plans round them from the first IS.
    #[arg(long)]
    pub walls_known: bool,
    /// The rig's Touch switch: off, closing contact sensors do not set the contact flag.
    #[arg(long, value_enum, default_value_t = Switch::On, value_name = "on|off")]
    pub touch: Switch,
    /// Fit the optional corner sensors (device code 34; the table gets its four corner
    /// sensors).
    #[arg(long)]
    pub corner_sensors: bool,
    /// Put this tape in the PR8/I high-speed reader for the program to read (as `manip8 tape`).
    #[arg(long, value_name = "FILE")]
    pub ptr: Option<PathBuf>,
    /// Punch the PP8/I high-speed punch's output into this file (as `manip8 tape`).
    #[arg(long, value_name = "FILE")]
    pub ptp: Option<PathBuf>,
    /// Open the operator's console (docs/console.md): the table as it is and as the firmware
    /// believes it, the teletype and the front panel. The default when standard input and
    /// standard output are both terminals and no --script is given.
    #[arg(long, conflicts_with = "no_tui")]
    pub tui: bool,
    /// The bare teletype even at a terminal (for scripts and for terminals the console does
    /// not suit).
    #[arg(long)]
    pub no_tui: bool,
    /// Delay every character between the operator (terminal, script) and the teletype by this
    /// many emulated seconds each way, as a radio link to the remote site would (docs/rig.md,
    /// the link). 0, the default, is no link.
    #[arg(long, value_name = "SECONDS", value_parser = parse_seconds, default_value = "0")]
    pub link_delay: Nanos,
}

impl RunCmdArgs {
    /// `manip8 run` with every option at its default, as clap gives it (the start of
    /// `manip8` without a subcommand and of `manip8 demo`).
    pub fn defaults() -> RunCmdArgs {
        match Cli::parse_from(["manip8", "run"]).command {
            Some(Command::Run(args)) => args,
            _ => unreachable!("parsing `manip8 run` gives the run command"),
        }
    }
}
