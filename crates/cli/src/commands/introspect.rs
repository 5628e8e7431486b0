//! `quadgait gaits`, `quadgait fsm`, `quadgait schedule`: introspection of the gait layer.

use clap::Args;
use quadgait_gait_core::{GaitId, SchedulerConfig};
use quadgait_experiments::introspect::{self, ScheduleRequest};

use super::print_json;
use crate::CliError;

/// Parses a gait name for clap; the error lists the valid names.
pub fn parse_gait(s: &str) -> Result<GaitId, String> {
    s.parse::<GaitId>().map_err(|e| e.to_string())
}

#[derive(Args, Debug)]
pub struct GaitsArgs {
    /// Stride periods instead of the defaults, e.g. walk=0.6,trot=0.4 (seconds; unnamed gaits keep theirs).
    #[arg(long)]
    periods: Option<String>,
    /// Print a JSON array of {name, id, duty_factor, phase, period}.
    #[arg(long)]
    json: bool,
}

/// The scheduler configuration with `--periods`, if given.
fn scheduler_config(periods: Option<&str>) -> Result<SchedulerConfig, CliError> {
    let mut config = SchedulerConfig::default();
    if let Some(spec) = periods {
        config.periods = introspect::parse_periods(spec).map_err(|e| CliError::Input(format!("--periods: {e}")))?;
    }
    Ok(config)
}

pub fn gaits(args: &GaitsArgs) -> Result<(), CliError> {
    let rows = introspect::gait_table(&scheduler_config(args.periods.as_deref())?);
    if args.json {
        return print_json(&rows);
    }
    outln!("{:<3} {:<9} {:>5}  {:>5} {:>5} {:>5} {:>5}  {:>8}", "id", "gait", "β", "φ_FR", "φ_FL", "φ_RR", "φ_RL", "T [s]");
    for r in rows {
        outln!(
            "{:<3} {:<9} {:>5.2}  {:>5.2} {:>5.2} {:>5.2} {:>5.2}  {:>8.3}",
            r.id, r.name, r.duty_factor, r.phase[0], r.phase[1], r.phase[2], r.phase[3], r.period
        );
    }
    Ok(())
}

#[derive(Args, Debug)]
pub struct FsmArgs {
    /// The current gait (walk, trot, bound, run, trot-run).
    #[arg(long, value_parser = parse_gait)]
    from: GaitId,
    /// The requested gait.
    #[arg(long, value_parser = parse_gait)]
    to: GaitId,
    /// Print {"actions": [[from_id, to_id], …]}.
    #[arg(long)]
    json: bool,
}

pub fn fsm(args: &FsmArgs) -> Result<(), CliError> {
    if args.json {
        return print_json(&serde_json::json!({ "actions": introspect::fsm_actions(args.from, args.to) }));
    }
    let labels = introspect::fsm_action_labels(args.from, args.to);
    outln!("{}", serde_json::to_string(&labels).map_err(|e| CliError::Run(e.to_string()))?);
    Ok(())
}

#[derive(Args, Debug)]
pub struct ScheduleArgs {
    /// The gait at t = 0.
    #[arg(long, value_parser = parse_gait, required_unless_present = "custom")]
    gait: Option<GaitId>,
    /// A user-defined gait instead: beta=0.6,phase=0.5/0/0/0.5,period=0.4 (phases FR/FL/RR/RL).
    #[arg(long, conflicts_with_all = ["gait", "to", "periods"])]
    custom: Option<String>,
    /// Stride periods instead of the defaults, e.g. walk=0.6,trot=0.4 (seconds).
    #[arg(long)]
    periods: Option<String>,
    /// Length of the schedule in seconds.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    duration: f64,
    /// Sampling interval in seconds.
    #[arg(long, default_value_t = 0.05, allow_negative_numbers = true)]
    dt: f64,
    /// Request this gait at time --at (the FSM orders the transitions).
    #[arg(long, value_parser = parse_gait, requires = "at")]
    to: Option<GaitId>,
    /// Time of the --to request in seconds.
    #[arg(long, requires = "to", allow_negative_numbers = true)]
    at: Option<f64>,
    /// Print the schedule as JSON ({dt, legs, rows: [{t, stance, gait, action, duty_factor, phase}]}).
    #[arg(long)]
    json: bool,
}

pub fn schedule(args: &ScheduleArgs) -> Result<(), CliError> {
    let schedule = match (&args.custom, args.gait) {
        (Some(spec), _) => {
            let gait = introspect::parse_gait_definition(spec).map_err(|e| CliError::Input(format!("--custom: {e}")))?;
            introspect::gait_schedule(&gait, args.duration, args.dt)
        }
        (None, Some(gait)) => {
            let request = ScheduleRequest { gait, duration: args.duration, dt: args.dt, switch: args.to.zip(args.at) };
            introspect::contact_schedule(&scheduler_config(args.periods.as_deref())?, &request)
        }
        (None, None) => return Err(CliError::Input("--gait or --custom is needed".into())),
    }
    // The request's fields are the flags of the same names.
    .map_err(|e| CliError::Input(format!("--{e}")))?;
    if args.json {
        return print_json(&schedule);
    }
    outln!("S = stance, - = swing");
    outln!("{:>7}  {}  {:<9} {:>5}  action", "t [s]", schedule.legs.join(" "), "gait", "β");
    for r in &schedule.rows {
        let marks: Vec<&str> = r.stance.iter().map(|&s| if s == 1 { "S " } else { "- " }).collect();
        let action = r
            .action
            .map(|[a, b]| format!("{}→{}", GaitId::from_index(a).map_or("?", GaitId::name), GaitId::from_index(b).map_or("?", GaitId::name)))
            .unwrap_or_default();
        outln!("{:>7.3}  {} {:<9} {:>5.3}  {}", r.t, marks.join(" "), r.gait, r.duty_factor, action);
    }
    Ok(())
}
