//! `quadgait stand`: the simulator on its own.

use std::path::PathBuf;

use clap::Args;
use quadgait_harness::{run_stand, StandError, StandRequest, STAND_KD, STAND_KP};
use quadgait_model::TerrainSpec;

use super::print_json;
use crate::CliError;

#[derive(Args, Debug)]
pub struct StandArgs {
    /// A quadruped URDF (default: the embedded Go2 of models/go2/go2.urdf).
    #[arg(long)]
    urdf: Option<PathBuf>,
    /// Terrain: flat, slope:DEG, flat-slope, continuous-slope, up-down, friction-change[:at=3,mu=0.4].
    #[arg(long, default_value = "flat")]
    terrain: TerrainSpec,
    /// Seconds to hold the stand.
    #[arg(long, default_value_t = 5.0, allow_negative_numbers = true)]
    duration: f64,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

pub fn stand(args: &StandArgs) -> Result<(), CliError> {
    let request = StandRequest { urdf: args.urdf.clone(), terrain: args.terrain, duration: args.duration, ..StandRequest::default() };
    let report = run_stand(&request).map_err(|e| match e {
        StandError::Sim(sim) => CliError::Run(sim.to_string()),
        StandError::Duration(_) => CliError::Input(format!("--{e}")),
        other => CliError::Input(other.to_string()),
    })?;
    if args.json {
        return print_json(&report);
    }
    outln!("model        {} ({:.3} kg)", report.model, report.total_mass);
    outln!("terrain      {}", report.terrain);
    outln!("stood        {:.2} s under joint PD (Kp {}, Kd {}) at the home pose", report.duration, STAND_KP, STAND_KD);
    outln!("base height  {:.4} m above the ground", report.base_height);
    outln!("tilt         {:.3}° (largest after 1 s: {:.3}°), drift {:.4} m", report.tilt_deg, report.max_tilt_deg, report.drift);
    let f = report.foot_forces;
    outln!("foot forces  FR {:.1}  FL {:.1}  RR {:.1}  RL {:.1} N", f[0], f[1], f[2], f[3]);
    outln!(
        "sum / weight {:.4} (at rest on this ground: {:.4})",
        report.force_sum_over_weight, report.expected_force_ratio
    );
    if let Some(body) = &report.body_contact {
        outln!("warning      '{body}' touched the ground");
    }
    Ok(())
}
