use experiments::quadgait_model::{RobotModel, Terrain};
use experiments::sim_rapier::{SimConfig, Simulator};
use nalgebra::Vector3;
fn main() {
    let model = RobotModel::go2();
    let mut sim = Simulator::new(&model, &Terrain::flat(), SimConfig::default()).unwrap();
    let home = experiments::stand::home_pose();
    sim.spawn_standing(&home, 0.0, 0.0).unwrap();
    let fy: f64 = std::env::args().nth(1).map(|s| s.parse().unwrap()).unwrap_or(0.0);
    let mx: f64 = std::env::args().nth(2).map(|s| s.parse().unwrap()).unwrap_or(0.0);
    let w = model.total_mass() * 9.81 / 4.0;
    for k in 0..600 {
        let s = *sim.state();
        let r = s.base_orientation.to_rotation_matrix();
        let mut tau = [0.0; 12];
        for leg in 0..4 {
            let q = [s.q[3*leg], s.q[3*leg+1], s.q[3*leg+2]];
            let kin = model.leg_kinematics(leg, q);
            // extra vertical force asymmetry to create a roll moment: right legs (0, 2) get +mx, left −mx
            let side = if leg % 2 == 0 { 1.0 } else { -1.0 };
            let f = Vector3::new(0.0, fy, w + side * mx);
            let t = kin.jacobian.transpose() * (-(r.transpose() * f));
            for j in 0..3 { tau[3*leg+j] = t[j] - 0.5 * s.qd[3*leg+j]; }
        }
        sim.step(&tau).unwrap();
        if k % 100 == 99 { let s = sim.state(); let (ro, p, _) = s.roll_pitch_yaw(); println!("t {:.2} pos {:.3} {:.3} {:.3} v {:.3} {:.3} {:.3} roll {:.2} pitch {:.2} wx {:.2}", s.time, s.base_position.x, s.base_position.y, s.base_position.z, s.base_linear_velocity.x, s.base_linear_velocity.y, s.base_linear_velocity.z, ro.to_degrees(), p.to_degrees(), s.base_angular_velocity.x); }
    }
}
