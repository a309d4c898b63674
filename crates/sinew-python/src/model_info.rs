//! What `sinew.Model.load` shows of a model: names and parameters, as JSON
//! (the Python side turns it into dicts).

use std::path::Path;

use serde_json::{Value, json};
use sinew_model::Model;

/// The entries of the YAML list `field` of the model file, by the name they
/// are known by (`name` for muscles, `link` for flexible links).
fn yaml_entries(yaml: &serde_yaml::Value, field: &str, key: &str) -> Vec<(String, Value)> {
    let Some(items) = yaml.get(field).and_then(serde_yaml::Value::as_sequence) else {
        return Vec::new();
    };
    items
        .iter()
        .filter_map(|e| {
            let name = e.get(key)?.as_str()?.to_string();
            Some((name, serde_json::to_value(e).unwrap_or(Value::Null)))
        })
        .collect()
}

/// The JSON description of `model`, loaded from `path`.
pub fn describe(path: &Path, model: &Model) -> anyhow::Result<String> {
    let text = std::fs::read_to_string(path)?;
    let yaml: serde_yaml::Value = serde_yaml::from_str(&text)?;
    let muscle_yaml = yaml_entries(&yaml, "muscles", "name");
    let bone_yaml = yaml_entries(&yaml, "flexible_links", "link");
    let find = |list: &[(String, Value)], name: &str| list.iter().find(|(n, _)| n == name).map(|(_, v)| v.clone()).unwrap_or(Value::Null);
    let body = |b: usize| model.bodies[b].name.clone();
    let joints: Vec<Value> = model
        .joints
        .iter()
        .map(|j| {
            json!({
                "name": j.name,
                "kind": format!("{:?}", j.kind).to_lowercase(),
                "parent": body(j.parent),
                "child": body(j.child),
                "axis": [j.axis.x, j.axis.y, j.axis.z],
                "limits": j.limits.map(|(lo, hi)| vec![lo, hi]),
            })
        })
        .collect();
    let coordinates: Vec<Value> = model
        .coordinates
        .iter()
        .map(|c| {
            json!({
                "name": c.name,
                "joint": model.joints[c.joint].name,
                "default": c.default,
                "range": c.range.map(|(lo, hi)| vec![lo, hi]),
                "clamped": c.clamped,
            })
        })
        .collect();
    let muscles: Vec<Value> = model
        .muscles
        .iter()
        .map(|m| {
            json!({
                "name": m.name,
                "length_at_zero": m.length_at_zero,
                "joints": m.moment_arms.iter().map(|(j, _)| model.joints[*j].name.clone()).collect::<Vec<_>>(),
                "yaml": find(&muscle_yaml, &m.name),
            })
        })
        .collect();
    let bones: Vec<Value> = model
        .flexible
        .iter()
        .map(|l| {
            let name = body(l.body);
            json!({
                "name": name,
                "length": l.beam.length(),
                "elements": l.beam.n_elements(),
                "youngs_modulus": l.youngs_modulus,
                "second_moment_of_area": l.second_moment,
                "mass_per_length": l.mass_per_length,
                "surface_distance": l.surface_distance,
                "damping": l.damping,
                "yield_strain": l.yield_strain,
                "bending_planes": l.bending_planes,
                "yaml": find(&bone_yaml, &name),
            })
        })
        .collect();
    let out = json!({
        "name": model.name,
        "path": path.display().to_string(),
        "urdf": model.source.urdf.display().to_string(),
        "content_hash": model.source.content_hash,
        "gravity": [model.gravity.x, model.gravity.y, model.gravity.z],
        "joints": joints,
        "coordinates": coordinates,
        "muscles": muscles,
        "bones": bones,
    });
    Ok(serde_json::to_string(&out)?)
}
