//! Bad URDF input is an error naming the file, the element and the reason; never a panic.

use std::path::Path;

use quadgait_model::RobotModel;

fn go2_text() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/go2/go2.urdf")).unwrap()
}

/// Loads `text` as if from a file named `broken.urdf` and returns the error message.
fn error_of(text: &str) -> String {
    match RobotModel::from_urdf_str(text, Path::new("."), Path::new("broken.urdf")) {
        Ok(_) => panic!("the broken URDF loaded"),
        Err(e) => {
            let msg = e.to_string();
            assert!(msg.starts_with("broken.urdf: "), "the error names the file: {msg}");
            msg
        }
    }
}

fn replace_once(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "test setup: '{from}' not in the URDF");
    text.replacen(from, to, 1)
}

#[test]
fn text_that_is_not_xml() {
    assert!(error_of("this is not xml <robot").contains("not valid XML"));
    assert!(error_of("<robot><link name='a'></robot>").contains("not valid XML"));
    assert!(error_of("<?xml version='1.0'?><sdf/>").contains("expected <robot>"));
}

#[test]
fn a_missing_link() {
    let t = replace_once(&go2_text(), r#"<child link="FL_calf"/>"#, r#"<child link="FL_shin"/>"#);
    let e = error_of(&t);
    assert!(e.contains("joint 'FL_calf_joint'") && e.contains("child link 'FL_shin' does not exist"), "{e}");
}

#[test]
fn duplicate_links_and_joints() {
    let t = replace_once(&go2_text(), r#"<link name="FL_calf_rotor">"#, r#"<link name="FL_calf">"#);
    assert!(error_of(&t).contains("duplicate link name 'FL_calf'"));
    let t = replace_once(&go2_text(), r#"<joint name="RR_calf_rotor_joint""#, r#"<joint name="RR_calf_joint""#);
    assert!(error_of(&t).contains("duplicate joint name 'RR_calf_joint'"));
}

#[test]
fn a_leg_with_the_wrong_joint_count() {
    // Make the RL knee fixed: the RL leg then has two actuated joints.
    let t = replace_once(&go2_text(), r#"<joint name="RL_calf_joint" type="revolute">"#, r#"<joint name="RL_calf_joint" type="fixed">"#);
    let e = error_of(&t);
    assert!(e.contains("leg RL has 2 actuated joints (RL_hip_joint, RL_thigh_joint), expected 3"), "{e}");
}

#[test]
fn bad_masses() {
    let t = replace_once(&go2_text(), r#"<mass value="1.152"/>"#, r#"<mass value="-1.152"/>"#);
    let e = error_of(&t);
    assert!(e.contains("link 'FR_thigh': mass -1.152 is negative"), "{e}");
    let t = replace_once(&go2_text(), r#"<mass value="0.678"/>"#, r#"<mass value="NaN"/>"#);
    let e = error_of(&t);
    assert!(e.contains("link 'FR_hip': mass NaN"), "{e}");
}

#[test]
fn an_inertia_that_is_not_positive_definite() {
    let t = replace_once(&go2_text(), r#"ixx="0.02448""#, r#"ixx="-0.02448""#);
    let e = error_of(&t);
    assert!(e.contains("link 'base': inertia is not positive definite"), "{e}");
    // Positive diagonal but violating the triangle inequality.
    let t = replace_once(&go2_text(), r#"izz="0.107""#, r#"izz="0.5""#);
    let e = error_of(&t);
    assert!(e.contains("link 'base'") && e.contains("triangle inequality"), "{e}");
}

#[test]
fn a_missing_collision_mesh_names_the_file() {
    let t = replace_once(&go2_text(), r#"<geometry><box size="0.3762 0.0935 0.114"/></geometry>
    </collision>"#, r#"<geometry><mesh filename="package://go2_description/meshes/trunk.stl"/></geometry>
    </collision>"#);
    let e = error_of(&t);
    assert!(e.contains("link 'base': collision mesh 'package://go2_description/meshes/trunk.stl' is missing"), "{e}");
}

#[test]
fn a_joint_limit_with_lower_above_upper() {
    let t = replace_once(&go2_text(), r#"lower="-2.7227" upper="-0.83776""#, r#"lower="-0.83776" upper="-2.7227""#);
    let e = error_of(&t);
    assert!(e.contains("joint 'FR_calf_joint': limit lower -0.83776 is above upper -2.7227"), "{e}");
}

#[test]
fn an_unreadable_file_names_the_path() {
    let e = RobotModel::from_urdf_file("/nonexistent/robot.urdf").unwrap_err().to_string();
    assert!(e.starts_with("/nonexistent/robot.urdf: cannot read the file"), "{e}");
}

#[test]
fn visuals_with_several_materials_are_ignored() {
    let t = replace_once(&go2_text(), r#"<material name="grey"/>"#, r#"<material name="a"/><material name="b"><color rgba="1 1 1 1"/></material>"#);
    let m = RobotModel::from_urdf_str(&t, Path::new("."), Path::new("ok.urdf")).unwrap();
    assert!((m.total_mass() - 16.087).abs() < 1e-9);
}
