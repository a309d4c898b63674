//! The metrics of a run, read from its `summary.json` (docs/outputs.md).

use serde_json::Value;

/// Named numbers from a run's `summary.json`, in a fixed order (columns of
/// the results table, docs/studies.md "Metrics"). Absent or non-finite
/// entries are left out.
pub fn metrics_from_summary(summary: &Value) -> Vec<(String, f64)> {
    let mut m = Metrics(Vec::new());
    m.put("end_time", summary.get("end_time"));
    for peak in array(summary, "peak_strain") {
        let link = peak.get("link").and_then(Value::as_str).unwrap_or("?");
        for key in ["max_principal_strain", "min_principal_strain", "max_von_mises", "curvature_strain"] {
            let e = peak.get(key);
            m.put(&format!("{link}.{key}"), e.and_then(|e| e.get("value")));
            m.put(&format!("{link}.{key}.time"), e.and_then(|e| e.get("time")));
            m.put(&format!("{link}.{key}.x"), e.and_then(|e| e.get("x")));
        }
        if let Some(b) = peak.get("yield_exceeded").and_then(Value::as_bool) {
            m.0.push((format!("{link}.yield_exceeded"), f64::from(u8::from(b))));
        }
    }
    for peak in array(summary, "peak_tendon_strain") {
        let muscle = peak.get("muscle").and_then(Value::as_str).unwrap_or("?");
        m.put(&format!("{muscle}.tendon_strain"), peak.pointer("/strain/value"));
        m.put(&format!("{muscle}.tendon_strain.time"), peak.pointer("/strain/time"));
        m.put(&format!("{muscle}.tendon_force"), peak.get("force"));
    }
    if let Some(Value::Object(split)) = summary.get("energy_split") {
        for (k, v) in split {
            m.put(&format!("energy.{k}"), Some(v));
        }
    }
    if let Some(Value::Array(episodes)) = summary.get("contacts") {
        m.0.push(("contact.episodes".into(), episodes.len() as f64));
        let peak = episodes.iter().filter_map(|e| Some((e.get("peak_normal_force")?.as_f64()?, e))).max_by(|a, b| a.0.total_cmp(&b.0));
        if let Some((f, e)) = peak {
            m.0.push(("contact.peak_normal_force".into(), f));
            m.put("contact.peak_normal_force.time", e.get("peak_time"));
        }
        let impulse: f64 = episodes.iter().filter_map(|e| e.get("impulse")?.as_f64()).sum();
        m.0.push(("contact.impulse".into(), impulse));
    }
    let stats = summary.pointer("/integrator/stats");
    m.put("steps", stats.and_then(|s| s.get("accepted_steps")));
    m.put("rejected_steps", stats.and_then(|s| s.get("rejected_steps")));
    m.put("rhs_evaluations", stats.and_then(|s| s.get("rhs_evaluations")));
    m.0
}

struct Metrics(Vec<(String, f64)>);

impl Metrics {
    fn put(&mut self, name: &str, v: Option<&Value>) {
        if let Some(x) = v.and_then(Value::as_f64).filter(|x| x.is_finite()) {
            self.0.push((name.to_string(), x));
        }
    }
}

fn array<'v>(v: &'v Value, key: &str) -> &'v [Value] {
    v.get(key).and_then(Value::as_array).map_or(&[], Vec::as_slice)
}
