//! Setting numbers in the model and scenario YAML by path.

use serde_yaml::Value;
use sinew_study::overrides::ParamPath;

fn model() -> Value {
    serde_yaml::from_str(&std::fs::read_to_string(super::root().join("models/forearm/forearm.yaml")).unwrap()).unwrap()
}

#[test]
fn list_entries_by_name_link_joint_and_index() {
    let mut m = model();
    let p = ParamPath::parse("model.muscles.brachialis.max_isometric_force").unwrap();
    assert_eq!(p.get(&m).unwrap(), Some(987.26), "the model file's value (arm26)");
    p.set(&mut m, 1234.5).unwrap();
    assert_eq!(m["muscles"][1]["max_isometric_force"].as_f64(), Some(1234.5));
    assert_eq!(m["muscles"][0]["max_isometric_force"].as_f64(), Some(624.3), "the other muscles untouched");
    let e = ParamPath::parse("model.flexible_links.forearm.youngs_modulus").unwrap();
    e.set(&mut m, 2.0e10).unwrap();
    assert_eq!(m["flexible_links"][0]["youngs_modulus"].as_f64(), Some(2.0e10));
    let k = ParamPath::parse("model.passive_joint_moments.elbow.k1").unwrap();
    assert_eq!(k.get(&m).unwrap(), Some(5.0));
    let idx = ParamPath::parse("model.muscles.2.tendon_slack_length").unwrap();
    assert_eq!(idx.get(&m).unwrap(), Some(0.143), "triceps by index");
    let nested = ParamPath::parse("model.muscles.biceps.tendon.strain_at_max_force").unwrap();
    nested.set(&mut m, 0.04).unwrap();
    assert_eq!(m["muscles"][0]["tendon"]["strain_at_max_force"].as_f64(), Some(0.04));
}

#[test]
fn integers_stay_integers() {
    let mut m = model();
    let p = ParamPath::parse("model.flexible_links.forearm.elements").unwrap();
    p.set(&mut m, 4.0).unwrap();
    assert!(m["flexible_links"][0]["elements"].is_u64() || m["flexible_links"][0]["elements"].is_i64());
    assert_eq!(serde_yaml::to_string(&m["flexible_links"][0]["elements"]).unwrap().trim(), "4");
    let err = p.set(&mut m, 2.5).unwrap_err();
    assert!(err.contains("an integer"), "{err}");
}

#[test]
fn absent_leaf_is_added_to_an_existing_mapping() {
    let mut s: Value = serde_yaml::from_str("integrator: { method: bdf }\n").unwrap();
    let p = ParamPath::parse("scenario.integrator.max_step").unwrap();
    assert_eq!(p.get(&s).unwrap(), None);
    p.set(&mut s, 0.001).unwrap();
    assert_eq!(s["integrator"]["max_step"].as_f64(), Some(0.001));
}

#[test]
fn bad_paths_say_what_exists() {
    let m = model();
    let err = ParamPath::parse("model.muscles.bicep.max_isometric_force").unwrap().get(&m).unwrap_err();
    assert!(err.contains("one of: biceps, brachialis, triceps") && err.contains("found `bicep`"), "{err}");
    let err = ParamPath::parse("model.flexible_links.forearm.tip_body").unwrap().get(&m).unwrap_err();
    assert!(err.contains("a number") && err.contains("a mapping"), "{err}");
    let err = ParamPath::parse("model.name.x").unwrap().get(&m).unwrap_err();
    assert!(err.contains("a mapping or list at `model.name`"), "{err}");
    assert!(ParamPath::parse("muscles.biceps").is_err());
    assert!(ParamPath::parse("model..x").is_err());
}
