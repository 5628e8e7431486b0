//! `quadgait`: the command-line front of quadgait. Thin: arguments in, calls into the crates below
//! (harness, experiments, report, record, bench), text or JSON out. Bad input exits with status 2 and a
//! one-line message naming the argument and the reason.

#[macro_use]
mod stdout;
mod commands;
mod errors;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

#[derive(Parser, Debug)]
#[command(name = "quadgait", version, about = "Quadruped gait selection and locomotion on the simulated Unitree Go2")]
struct Cli {
    /// Without a subcommand: `reproduce` (the whole paper into out/reproduce).
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// The five gaits: duty factor, lift-off phases (FR FL RR RL) and stride period.
    Gaits(commands::introspect::GaitsArgs),
    /// The FSM's action sequence from one gait to another.
    Fsm(commands::introspect::FsmArgs),
    /// The contact matrix of a gait over time, optionally through a transition.
    Schedule(commands::introspect::ScheduleArgs),
    /// Hold the robot's home pose under joint PD and report height, tilt and foot forces.
    Stand(commands::sim::StandArgs),
    /// Benchmarks (medians over repeated runs).
    Bench(commands::bench::BenchArgs),
    /// One trial: a gait at a speed on a terrain.
    Run(commands::locomotion::RunArgs),
    /// A sequence of gaits at constant speed, each held, through the FSM's transitions (the paper's Fig. 5).
    Transition(commands::locomotion::TransitionArgs),
    /// The locomotion acceptance matrix: successes per gait, speed and terrain over seeds.
    Matrix(commands::locomotion::MatrixArgs),
    /// Sweep gaits × speeds × terrains × repetitions (the paper's Fig. 6 data); resumable.
    Sweep(commands::sweep::SweepArgs),
    /// Build the velocity-gait maps (Fig. 7) from a sweep, and its figures.
    Map(commands::sweep::MapArgs),
    /// The multi-gait strategy against its baselines on a course (Table I, Fig. 8).
    Strategy(commands::strategy::StrategyArgs),
    /// The whole paper (Fig. 5–8, Table I) into one folder with a report; resumes an interrupted run.
    Reproduce(commands::reproduce::ReproduceArgs),
    /// Push recovery: the largest lateral (or forward, backward) shove a gait recovers from.
    Push(commands::robustness::PushArgs),
    /// The controller on a Go2 (or a simulator) over Unitree SDK2's low-level DDS interface, in real time.
    Daemon(commands::robot::DaemonArgs),
    /// quadgait's simulated Go2 served over the Go2's low-level DDS topics (lock-step or wall clock).
    SimServe(commands::robot::SimServeArgs),
    /// Send a command to a running daemon's socket (`daemon --listen`).
    Drive(commands::robot::DriveArgs),
}

/// A failure to report: bad input (exit 2) or a failed run (exit 1).
#[derive(Debug)]
pub enum CliError {
    /// The user's input is wrong; the message names the argument, file or field and the reason.
    Input(String),
    /// The work itself failed.
    Run(String),
    /// Stopped by SIGINT or SIGTERM; what finished is saved (exit 130).
    Interrupted(String),
}

impl CliError {
    fn exit_code(&self) -> ExitCode {
        match self {
            CliError::Input(_) => ExitCode::from(2),
            CliError::Run(_) => ExitCode::from(1),
            CliError::Interrupted(_) => ExitCode::from(130),
        }
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return report_clap_error(e),
    };
    let command = cli.command.unwrap_or(Command::Reproduce(commands::reproduce::ReproduceArgs::default()));
    let result = match command {
        Command::Gaits(args) => commands::introspect::gaits(&args),
        Command::Fsm(args) => commands::introspect::fsm(&args),
        Command::Schedule(args) => commands::introspect::schedule(&args),
        Command::Stand(args) => commands::sim::stand(&args),
        Command::Bench(args) => commands::bench::bench(&args),
        Command::Run(args) => commands::locomotion::run(&args),
        Command::Transition(args) => commands::locomotion::transition(&args),
        Command::Matrix(args) => commands::locomotion::matrix(&args),
        Command::Sweep(args) => commands::sweep::sweep(&args),
        Command::Map(args) => commands::sweep::map(&args),
        Command::Strategy(args) => commands::strategy::strategy(&args),
        Command::Reproduce(args) => commands::reproduce::reproduce(&args),
        Command::Push(args) => commands::robustness::push(&args),
        Command::Daemon(args) => commands::robot::daemon(&args),
        Command::SimServe(args) => commands::robot::sim_serve(&args),
        Command::Drive(args) => commands::robot::drive(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            let (CliError::Input(msg) | CliError::Run(msg) | CliError::Interrupted(msg)) = &e;
            eprintln!("error: {msg}");
            e.exit_code()
        }
    }
}

/// Help and version go to stdout with status 0; an invalid value is reported on one line (clap's own
/// first line, which names the argument and carries the parser's reason) with status 2.
fn report_clap_error(e: clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    match e.kind() {
        ErrorKind::DisplayHelp | ErrorKind::DisplayVersion | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            let _ = e.print();
            if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand { ExitCode::from(2) } else { ExitCode::SUCCESS }
        }
        ErrorKind::InvalidValue | ErrorKind::ValueValidation => {
            let text = e.render().to_string();
            eprintln!("{}", text.lines().next().unwrap_or("error: invalid value"));
            ExitCode::from(2)
        }
        _ => {
            let _ = e.print();
            ExitCode::from(2)
        }
    }
}
