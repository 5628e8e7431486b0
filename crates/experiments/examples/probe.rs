use experiments::trial::{TrialConfig, TrialRun};
use experiments::gait_core::GaitId;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let gait: GaitId = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(GaitId::Trot);
    let speed: f64 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(1.0);
    let terrain = args.get(3).cloned().unwrap_or("flat".into());
    let dur: f64 = args.get(4).map(|s| s.parse().unwrap()).unwrap_or(4.0);
    let model = experiments::quadgait_model::RobotModel::go2();
    let mut cfg = TrialConfig::new(gait, speed, &terrain);
    cfg.duration = dur;
    if let Ok(w) = std::env::var("QG_WV") { let w: f64 = w.parse().unwrap(); for g in 0..5 { cfg.controller.weights[g].state[9] = w; } for g in 0..5 { cfg.controller.weights[g].state[10] = w; } }
    if let Ok(w) = std::env::var("QG_WX") { let w: f64 = w.parse().unwrap(); for g in 0..5 { cfg.controller.weights[g].state[3] = w; } for g in 0..5 { cfg.controller.weights[g].state[4] = w; } }
    if let Ok(w) = std::env::var("QG_KP") { let w: f64 = w.parse().unwrap(); cfg.controller.swing.kp = [w;3]; }
    if let Ok(w) = std::env::var("QG_KD") { let w: f64 = w.parse().unwrap(); cfg.controller.swing.kd = [w;3]; }
    if let Ok(w) = std::env::var("QG_FB") { let w: f64 = w.parse().unwrap(); cfg.controller.swing.velocity_feedback = w; }
    if let Ok(w) = std::env::var("QG_H") { let w: f64 = w.parse().unwrap(); cfg.controller.body_height = w; }
    if let Ok(w) = std::env::var("QG_DTMPC") { let w: f64 = w.parse().unwrap(); cfg.controller.mpc.dt = w; }
    if let Ok(w) = std::env::var("QG_SWEEP") { let w: f64 = w.parse().unwrap(); cfg.controller.periods.stance_sweep = w; }
    if let Ok(w) = std::env::var("QG_APEX") { let w: f64 = w.parse().unwrap(); cfg.controller.swing.apex_height = w; }
    if let Ok(w) = std::env::var("QG_DAMP") { cfg.controller.stance_damping = w.parse().unwrap(); }
    if let Ok(w) = std::env::var("QG_WO") { let w: f64 = w.parse().unwrap(); for g in 0..5 { cfg.controller.weights[g].state[0] = w; } for g in 0..5 { cfg.controller.weights[g].state[1] = w; } }
    if let Ok(w) = std::env::var("QG_WW") { let w: f64 = w.parse().unwrap(); for g in 0..5 { cfg.controller.weights[g].state[6] = w; } for g in 0..5 { cfg.controller.weights[g].state[7] = w; } }
    if let Ok(w) = std::env::var("QG_STAND") { cfg.stand_time = w.parse().unwrap(); }
    if let Ok(w) = std::env::var("QG_Q") { let v: Vec<f64> = w.split(',').map(|x| x.parse().unwrap()).collect(); for g in 0..5 { for i in 0..12 { cfg.controller.weights[g].state[i] = v[i]; } } }
    if let Ok(w) = std::env::var("QG_ALPHA") { for g in 0..5 { cfg.controller.weights[g].force = w.parse().unwrap(); } }
    if let Ok(w) = std::env::var("QG_LEGF") { let f: f64 = w.parse().unwrap(); cfg.controller.inertia = if f < 0.0 { experiments::control::InertiaModel::Composite } else { experiments::control::InertiaModel::Trunk { leg_fraction: f } }; }
    if let Ok(w) = std::env::var("QG_OFFX") { cfg.controller.swing.max_offset[0] = w.parse().unwrap(); }
    if let Ok(w) = std::env::var("QG_TMIN") { cfg.controller.periods.shortest[1] = w.parse().unwrap(); }
    if let Ok(w) = std::env::var("QG_FMAX") { cfg.controller.f_max = w.parse().unwrap(); }
    if let Ok(w) = std::env::var("QG_TB") { let v: Vec<f64> = w.split(',').map(|x| x.parse().unwrap()).collect(); let i = gait.index(); cfg.controller.periods.longest[i] = v[0]; cfg.controller.periods.shortest[i] = v[1]; }
    if let Ok(w) = std::env::var("QG_SEED") { cfg.seed = w.parse().unwrap(); }
    let mut run = TrialRun::new(&model, cfg.clone()).unwrap();
    let end = cfg.total_time();
    let mut k = 0;
    let mut sat = [[0u32; 2]; 12];
    let (mut sfx, mut n_f, mut spitch) = (0.0, 0.0, 0.0);
    while run.sim.state().time < end {
        let ok = run.step().unwrap();
        k += 1;
        { let tel = run.controller.telemetry(); if run.sim.state().time > cfg.window_start() { sfx += tel.forces.iter().enumerate().filter(|(l, _)| tel.contacts[*l].is_stance()).map(|(_, f)| f.x).sum::<f64>(); spitch += run.sim.state().roll_pitch_yaw().1; n_f += 1.0; } }
        { let tel = run.controller.telemetry(); for j in 0..12 { if tel.saturated & (1<<j) != 0 { sat[j][tel.contacts[j/3].is_stance() as usize] += 1; } } }
        let every: usize = std::env::var("QG_EVERY").map(|v| v.parse().unwrap()).unwrap_or(250);
        if (std::env::var("QG_QUIET").is_err() && k % every == 0) || !ok {
            let s = run.sim.state();
            let (r, p, y) = s.roll_pitch_yaw();
            let tel = run.controller.telemetry();
            let fz: f64 = tel.forces.iter().map(|f| f.z).sum();
            if std::env::var("QG_F").is_ok() { for l in 0..4 { if tel.contacts[l].is_stance() { print!(" L{} f=({:.0},{:.0},{:.0})", l, tel.forces[l].x, tel.forces[l].y, tel.forces[l].z); } } println!(); }
            if std::env::var("QG_Y").is_ok() { println!("   y {:.3} vy {:.3} hips {:.3} {:.3} {:.3} {:.3} feet_y {:.3} {:.3} {:.3} {:.3} wx {:.3}", s.base_position.y, s.base_linear_velocity.y, s.q[0], s.q[3], s.q[6], s.q[9], tel.feet[0].y, tel.feet[1].y, tel.feet[2].y, tel.feet[3].y, s.base_angular_velocity.x); }
            println!("t {:.2} x {:.3} z {:.3} vx {:.2} cmd {:.2} r {:.1} p {:.1} y {:.1} c {:?} fz {:.0} sat {}", s.time, s.base_position.x, s.base_position.z, s.base_linear_velocity.x, tel.speed_command, r.to_degrees(), p.to_degrees(), y.to_degrees(), tel.contacts.map(|c| c.is_stance() as u8), fz, run.controller.stats().saturated_ticks);
        }
        if !ok {
            println!("FALL: {:?}", run.fall());
            let s = run.sim.state(); let tel = run.controller.telemetry();
            for l in 0..4 { let k = model.leg_kinematics(l, [s.q[3*l], s.q[3*l+1], s.q[3*l+2]]); println!("  leg {l} contact {:?} q {:.2} {:.2} {:.2} foot_base {:.3} {:.3} {:.3} target {:.3} {:.3} {:.3} foot {:.3} {:.3} {:.3} phase {:?}", tel.contacts[l], s.q[3*l], s.q[3*l+1], s.q[3*l+2], k.foot.x, k.foot.y, k.foot.z, tel.foot_targets[l].x, tel.foot_targets[l].y, tel.foot_targets[l].z, tel.feet[l].x, tel.feet[l].y, tel.feet[l].z, run.controller.scheduler().leg(experiments::gait_core::Leg::ALL[l]).progress); }
            break;
        }
    }
    println!("mean commanded Σfx over the window {:.2} N, mean pitch {:.2}°", sfx / n_f, (spitch / n_f).to_degrees());
    println!("saturation [swing, stance] per joint: {:?}", sat);
    println!("{:?}", run.outcome());
}
