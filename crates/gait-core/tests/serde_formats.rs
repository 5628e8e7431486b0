//! Serialised forms of gait ids, gaits and velocity-gait maps, and their validation on load.

use quadgait_gait_core::{Gait, GaitId, GaitMap, TerrainClass};

#[test]
fn a_map_round_trips_through_json() {
    let mut m = GaitMap::new(&[0.3, 0.5, 0.7, 0.9]).unwrap();
    m.insert(TerrainClass::Flat, 0.1, &[GaitId::Trot, GaitId::Trot, GaitId::Run, GaitId::Run]).unwrap();
    m.insert(TerrainClass::Flat, 0.9, &[GaitId::Trot; 4]).unwrap();
    m.insert(TerrainClass::Slope, 0.5, &[GaitId::Trot, GaitId::Trot, GaitId::Trot, GaitId::TrotRun]).unwrap();
    let json = serde_json::to_string(&m).unwrap();
    assert!(json.starts_with(r#"{"speeds":[0.3,0.5,0.7,0.9],"entries":[{"terrain":"flat","c":0.1,"gaits":["trot","trot","run","run"]}"#), "{json}");
    let back: GaitMap = serde_json::from_str(&json).unwrap();
    assert_eq!(back, m);
    assert_eq!(back.lookup(TerrainClass::Slope, 0.5, 1.0), Ok(GaitId::TrotRun));
}

#[test]
fn invalid_map_files_are_rejected_with_the_field_named() {
    let err = |s: &str| serde_json::from_str::<GaitMap>(s).unwrap_err().to_string();
    assert!(err(r#"{"speeds":[0.5,0.3],"entries":[]}"#).contains("speeds[1]"));
    assert!(err(r#"{"speeds":[0.3],"entries":[{"terrain":"flat","c":2.0,"gaits":["trot"]}]}"#).contains("entries[0].c"));
    assert!(err(r#"{"speeds":[0.3,0.5],"entries":[{"terrain":"flat","c":0.5,"gaits":["trot"]}]}"#).contains("entries[0].gaits"));
    assert!(err(r#"{"speeds":[0.3],"entries":[{"terrain":"mud","c":0.5,"gaits":["trot"]}]}"#).contains("mud"));
    assert!(err(r#"{"speeds":[0.3],"entries":[{"terrain":"flat","c":0.5,"gaits":["gallop"]}]}"#).contains("gallop"));
    assert!(err(r#"{"speeds":[0.3],"entries":[],"extra":1}"#).contains("extra"));
    // The provenance the tools write beside a map is read past.
    let sourced: GaitMap = serde_json::from_str(r#"{"speeds":[0.3],"entries":[{"terrain":"flat","c":0.5,"gaits":["trot"]}],"source":{"actuators":"go2","energy":"mechanical"}}"#).unwrap();
    assert_eq!(sourced.lookup(TerrainClass::Flat, 0.5, 0.3), Ok(GaitId::Trot));
}

#[test]
fn gaits_deserialise_only_when_valid() {
    let g: Gait = serde_json::from_str(r#"{"duty_factor":0.6,"phase":[0.0,0.5,0.25,0.75],"period":0.4}"#).unwrap();
    assert_eq!(g.duty_factor(), 0.6);
    let e = serde_json::from_str::<Gait>(r#"{"duty_factor":1.2,"phase":[0.0,0.5,0.25,0.75],"period":0.4}"#).unwrap_err();
    assert!(e.to_string().contains("duty_factor 1.2"), "{e}");
    let e = serde_json::from_str::<Gait>(r#"{"duty_factor":0.5,"phase":[0.0,1.5,0.25,0.75],"period":0.4}"#).unwrap_err();
    assert!(e.to_string().contains("leg FL"), "{e}");
    assert_eq!(serde_json::to_string(&GaitId::TrotRun).unwrap(), r#""trot-run""#);
    assert_eq!(serde_json::from_str::<GaitId>("4").unwrap(), GaitId::TrotRun);
}

#[test]
fn an_incline_map_round_trips_and_a_missing_row_is_refused() {
    use quadgait_gait_core::{GaitSet, InclineMap, MapCell};
    let mut m = InclineMap::new(&[-10.0, 0.0], &[0.5], &[0.5, 1.5]).unwrap();
    m.insert(0.5, -10.0, &[MapCell::eligible(GaitId::Walk, GaitSet::of(GaitId::Trot)), MapCell::fallback(GaitId::Trot)]).unwrap();
    m.insert(0.5, 0.0, &[MapCell::eligible(GaitId::Trot, GaitSet::EMPTY); 2]).unwrap();
    let json = serde_json::to_string(&m).unwrap();
    assert!(json.contains(r#""rows":[{"c":0.5,"incline":-10.0,"cells":[{"gait":"walk","eligible":true,"eligible_gaits":["walk","trot"]},{"gait":"trot","eligible":false,"eligible_gaits":[]}"#), "{json}");
    let back: InclineMap = serde_json::from_str(&json).unwrap();
    assert_eq!(back, m);
    // A map written before cells listed their eligible gaits: an eligible cell holds its own gait.
    let old = r#"{"inclines":[0.0],"coefficients":[0.5],"speeds":[1.0],"rows":[{"c":0.5,"incline":0.0,"cells":[{"gait":"trot","eligible":true}]}]}"#;
    let old: InclineMap = serde_json::from_str(old).unwrap();
    assert_eq!(old.row(0.5, 0.0).unwrap()[0].eligible_gaits, GaitSet::of(GaitId::Trot));
    let inconsistent = r#"{"inclines":[0.0],"coefficients":[0.5],"speeds":[1.0],"rows":[{"c":0.5,"incline":0.0,"cells":[{"gait":"trot","eligible":true,"eligible_gaits":["walk"]}]}]}"#;
    let err = serde_json::from_str::<InclineMap>(inconsistent).unwrap_err().to_string();
    assert!(err.contains("cell of trot: eligible_gaits must hold"), "{err}");
    let missing = r#"{"inclines":[-10.0,0.0],"coefficients":[0.5],"speeds":[1.0],"rows":[{"c":0.5,"incline":0.0,"cells":[{"gait":"trot","eligible":true}]}]}"#;
    let err = serde_json::from_str::<InclineMap>(missing).unwrap_err().to_string();
    assert!(err.contains("c = 0.5 on -10°"), "{err}");
    let short = r#"{"inclines":[0.0],"coefficients":[0.5],"speeds":[1.0, 2.0],"rows":[{"c":0.5,"incline":0.0,"cells":[{"gait":"trot","eligible":true}]}]}"#;
    let err = serde_json::from_str::<InclineMap>(short).unwrap_err().to_string();
    assert!(err.contains("rows[0].cells: 1 cells for 2 swept speeds"), "{err}");
}
