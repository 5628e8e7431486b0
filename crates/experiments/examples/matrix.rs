use experiments::trial::{run_trial, TrialConfig};
use experiments::gait_core::GaitId;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let terrain = args.get(1).cloned().unwrap_or("flat".into());
    let dur: f64 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(5.0);
    let seed: u64 = args.get(3).map(|s| s.parse().unwrap()).unwrap_or(0);
    let gaits: Vec<GaitId> = args.get(4).map(|s| s.split(',').map(|g| g.parse().unwrap()).collect()).unwrap_or(GaitId::ALL.to_vec());
    let model = experiments::quadgait_model::RobotModel::go2();
    for g in gaits {
        print!("{:<9}", g.name());
        for i in 0..13 {
            let v = 0.3 + 0.2 * i as f64;
            let mut cfg = TrialConfig::new(g, v, &terrain);
            cfg.duration = dur; cfg.seed = seed;
            let o = run_trial(&model, cfg).unwrap();
            let ok_speed = (o.mean_speed - v).abs() <= (0.1f64).max(0.1 * v);
            print!(" {}", if !o.success { " X  ".to_string() } else if ok_speed { format!("{:.2}", o.mean_speed) } else { format!("~{:.1}", o.mean_speed) });
            use std::io::Write; std::io::stdout().flush().unwrap();
        }
        println!();
    }
}
