//! The scenario file as serde reads it, before checks and unit-free typing.

use std::fmt;
use std::marker::PhantomData;

use serde::Deserialize;
use serde::de::{self, MapAccess, Visitor};

use crate::{FlexInit, MethodName, SplineEnds};

/// A mapping from names to `T`, in file order, rejecting duplicate names.
#[derive(Debug)]
pub(crate) struct NamedMap<T>(pub Vec<(String, T)>);

impl<T> Default for NamedMap<T> {
    fn default() -> Self {
        Self(Vec::new())
    }
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for NamedMap<T> {
    fn deserialize<D: de::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V<T>(PhantomData<T>);
        impl<'de, T: Deserialize<'de>> Visitor<'de> for V<T> {
            type Value = NamedMap<T>;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a mapping from names to entries")
            }
            fn visit_unit<E: de::Error>(self) -> Result<Self::Value, E> {
                Ok(NamedMap::default())
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
                let mut out: Vec<(String, T)> = Vec::new();
                while let Some(key) = map.next_key::<String>()? {
                    if out.iter().any(|(k, _)| *k == key) {
                        return Err(de::Error::custom(format!("duplicate key `{key}`")));
                    }
                    let value = map.next_value::<T>()?;
                    out.push((key, value));
                }
                Ok(NamedMap(out))
            }
        }
        d.deserialize_map(V(PhantomData))
    }
}

#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a scenario mapping (model, duration, output_interval, …)"
)]
pub(crate) struct RawScenario {
    #[serde(default)]
    pub description: Option<String>,
    pub model: String,
    pub duration: f64,
    pub output_interval: f64,
    #[serde(default)]
    pub strain_profile_interval: Option<f64>,
    #[serde(default)]
    pub publish_interval: Option<f64>,
    #[serde(default)]
    pub strain_stations: Option<usize>,
    #[serde(default)]
    pub initial_state: Option<RawInitialState>,
    #[serde(default)]
    pub excitations: Option<NamedMap<RawExcitation>>,
    #[serde(default)]
    pub integrator: Option<RawIntegrator>,
    #[serde(default)]
    pub limits: Option<RawLimits>,
    #[serde(default)]
    pub gravity: Option<[f64; 3]>,
    #[serde(default)]
    pub extra_joint_torques: Option<NamedMap<f64>>,
    #[serde(default)]
    pub environment: Option<sinew_contact::EnvironmentSpec>,
    #[serde(default)]
    pub payloads: Option<Vec<RawPayload>>,
    #[serde(default)]
    pub drives: Option<NamedMap<RawDrive>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a mapping with joints, flex, muscles"
)]
pub(crate) struct RawInitialState {
    #[serde(default)]
    pub joints: Option<NamedMap<RawJoint>>,
    #[serde(default)]
    pub flex: Option<FlexInit>,
    #[serde(default)]
    pub muscles: Option<NamedMap<RawMuscleInit>>,
}

#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a joint state mapping such as { q: 0.0, s: 0.0 }"
)]
pub(crate) struct RawJoint {
    #[serde(default)]
    pub q: f64,
    #[serde(default)]
    pub s: f64,
}

#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a muscle state mapping such as { activation: 0.01 }"
)]
pub(crate) struct RawMuscleInit {
    pub activation: f64,
}

#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "an excitation mapping with one of constant, step, table, sine, csv, feedback"
)]
pub(crate) struct RawExcitation {
    #[serde(default)]
    pub constant: Option<f64>,
    #[serde(default)]
    pub step: Option<RawStep>,
    #[serde(default)]
    pub table: Option<RawTable>,
    #[serde(default)]
    pub sine: Option<RawSine>,
    #[serde(default)]
    pub csv: Option<RawCsv>,
    #[serde(default)]
    pub feedback: Option<RawFeedback>,
}

/// `feedback: { joint, target, kp, kd, base, sign }` (values range-checked later).
#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a feedback mapping { joint, target, kp, kd, base, sign }"
)]
pub(crate) struct RawFeedback {
    pub joint: String,
    pub target: RawTarget,
    pub kp: f64,
    #[serde(default)]
    pub kd: f64,
    #[serde(default)]
    pub base: f64,
    pub sign: f64,
}

/// A feedback target: a number, or a drive-style motion mapping
/// `{ kind: min_jerk, from, to, start, end }`.
#[derive(Debug)]
pub(crate) enum RawTarget {
    Number(f64),
    Motion(RawDrive),
}

impl<'de> Deserialize<'de> for RawTarget {
    fn deserialize<D: de::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = RawTarget;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str(
                    "a target angle [rad] or a motion mapping such as \
                     { kind: min_jerk, from, to, start, end }",
                )
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<RawTarget, E> {
                Ok(RawTarget::Number(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<RawTarget, E> {
                Ok(RawTarget::Number(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<RawTarget, E> {
                Ok(RawTarget::Number(v as f64))
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<RawTarget, A::Error> {
                RawDrive::deserialize(de::value::MapAccessDeserializer::new(map)).map(RawTarget::Motion)
            }
        }
        d.deserialize_any(V)
    }
}

#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a step mapping { value, start, end, base }"
)]
pub(crate) struct RawStep {
    pub value: f64,
    #[serde(default)]
    pub start: f64,
    #[serde(default)]
    pub end: Option<f64>,
    #[serde(default)]
    pub base: f64,
}

#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a table mapping { t: [...], u: [...] }"
)]
pub(crate) struct RawTable {
    pub t: Vec<f64>,
    pub u: Vec<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a sine mapping { offset, amplitude, frequency, phase }"
)]
pub(crate) struct RawSine {
    #[serde(default)]
    pub offset: f64,
    pub amplitude: f64,
    pub frequency: f64,
    #[serde(default)]
    pub phase: f64,
}

fn default_time_column() -> String {
    "time".into()
}
fn default_value_column() -> String {
    "u".into()
}

#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a csv mapping { file, time_column, value_column }"
)]
pub(crate) struct RawCsv {
    pub file: String,
    #[serde(default = "default_time_column")]
    pub time_column: String,
    #[serde(default = "default_value_column")]
    pub value_column: String,
}

#[derive(Debug, Default, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "an integrator mapping { method, rtol, atol, max_step, jacobian }"
)]
pub(crate) struct RawIntegrator {
    #[serde(default)]
    pub method: Option<MethodName>,
    #[serde(default)]
    pub rtol: Option<f64>,
    #[serde(default)]
    pub atol: Option<f64>,
    #[serde(default)]
    pub max_step: Option<f64>,
    #[serde(default)]
    pub jacobian: Option<crate::JacobianName>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a limits mapping { max_wall_time, max_rhs_evaluations }")]
pub(crate) struct RawLimits {
    #[serde(default)]
    pub max_wall_time: Option<f64>,
    #[serde(default)]
    pub max_rhs_evaluations: Option<u64>,
}

// ---------------------------------------------------------------------------
// Drives: `{ kind: min_jerk, from: 0, to: 1, start: 0, end: 1 }`.
//
// Read by hand rather than as a serde internally tagged enum: the tagged
// form buffers the mapping, which loses the field paths and lines of errors
// inside it, and its unknown-field message cannot name the fields of the
// kind at hand. Here every value is read with its key on the path, and the
// unknown/missing-field errors use the field list of the given kind.

/// The `kind` of a drive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum DriveKind {
    MinJerk,
    ConstantVelocity,
    Sine,
    Table,
    RampVelocity,
}

impl DriveKind {
    /// The keys allowed for this kind, `kind` first.
    fn fields(self) -> &'static [&'static str] {
        match self {
            Self::MinJerk => &["kind", "from", "to", "start", "end"],
            Self::ConstantVelocity => &["kind", "from", "rate"],
            Self::Sine => &["kind", "offset", "amplitude", "frequency", "phase"],
            Self::Table => &["kind", "time", "position", "ends"],
            Self::RampVelocity => &["kind", "from", "rate", "start", "end"],
        }
    }
}

/// A drive as written, fields checked for presence per kind (values are
/// range-checked later).
#[derive(Debug)]
pub(crate) enum RawDrive {
    MinJerk {
        from: f64,
        to: f64,
        start: f64,
        end: f64,
    },
    ConstantVelocity {
        from: f64,
        rate: f64,
    },
    Sine {
        offset: f64,
        amplitude: f64,
        frequency: f64,
        phase: f64,
    },
    Table {
        time: Vec<f64>,
        position: Vec<f64>,
        ends: SplineEnds,
    },
    RampVelocity {
        from: f64,
        rate: f64,
        start: f64,
        end: f64,
    },
}

/// The numeric keys of a drive (any kind), in slot order.
const DRIVE_NUMBERS: [&str; 9] = [
    "from",
    "to",
    "start",
    "end",
    "rate",
    "offset",
    "amplitude",
    "frequency",
    "phase",
];

impl<'de> Deserialize<'de> for RawDrive {
    fn deserialize<D: de::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = RawDrive;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str(
                    "a drive mapping such as { kind: min_jerk, from, to, start, end } \
                     (kinds: min_jerk, constant_velocity, sine, table, ramp_velocity)",
                )
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<RawDrive, A::Error> {
                let mut kind: Option<DriveKind> = None;
                let mut num: [Option<f64>; DRIVE_NUMBERS.len()] = [None; DRIVE_NUMBERS.len()];
                let mut time: Option<Vec<f64>> = None;
                let mut position: Option<Vec<f64>> = None;
                let mut ends: Option<SplineEnds> = None;
                let mut seen: Vec<String> = Vec::new();
                while let Some(key) = map.next_key::<String>()? {
                    // Once the kind is known, a key it does not have is an
                    // error right away (with the key's own line).
                    if let Some(k) = kind
                        && !k.fields().contains(&key.as_str())
                    {
                        return Err(de::Error::unknown_field(&key, k.fields()));
                    }
                    if seen.contains(&key) {
                        return Err(de::Error::custom(format_args!("duplicate field `{key}`")));
                    }
                    match key.as_str() {
                        "kind" => kind = Some(map.next_value()?),
                        "time" => time = Some(map.next_value()?),
                        "position" => position = Some(map.next_value()?),
                        "ends" => ends = Some(map.next_value()?),
                        k => match DRIVE_NUMBERS.iter().position(|n| *n == k) {
                            Some(i) => num[i] = Some(map.next_value()?),
                            None => {
                                map.next_value::<de::IgnoredAny>()?;
                            }
                        },
                    }
                    seen.push(key);
                }
                let Some(kind) = kind else {
                    return Err(de::Error::missing_field("kind"));
                };
                // Keys given before `kind` that this kind does not have.
                if let Some(bad) = seen.iter().find(|k| !kind.fields().contains(&k.as_str())) {
                    return Err(de::Error::unknown_field(bad, kind.fields()));
                }
                let get = |name: &str| {
                    DRIVE_NUMBERS
                        .iter()
                        .position(|n| *n == name)
                        .and_then(|i| num[i])
                };
                let req =
                    |name: &'static str| get(name).ok_or_else(|| de::Error::missing_field(name));
                let opt = |name: &'static str| get(name).unwrap_or(0.0);
                Ok(match kind {
                    DriveKind::MinJerk => RawDrive::MinJerk {
                        from: req("from")?,
                        to: req("to")?,
                        start: opt("start"),
                        end: req("end")?,
                    },
                    DriveKind::ConstantVelocity => RawDrive::ConstantVelocity {
                        from: req("from")?,
                        rate: req("rate")?,
                    },
                    DriveKind::Sine => RawDrive::Sine {
                        offset: opt("offset"),
                        amplitude: req("amplitude")?,
                        frequency: req("frequency")?,
                        phase: opt("phase"),
                    },
                    DriveKind::Table => RawDrive::Table {
                        time: time.ok_or_else(|| de::Error::missing_field("time"))?,
                        position: position.ok_or_else(|| de::Error::missing_field("position"))?,
                        ends: ends.unwrap_or_default(),
                    },
                    DriveKind::RampVelocity => RawDrive::RampVelocity {
                        from: req("from")?,
                        rate: req("rate")?,
                        start: opt("start"),
                        end: req("end")?,
                    },
                })
            }
        }
        d.deserialize_map(V)
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a payload mapping (body, mass, com, inertia)")]
pub(crate) struct RawPayload {
    pub body: String,
    pub mass: f64,
    #[serde(default)]
    pub com: [f64; 3],
    #[serde(default)]
    pub inertia: f64,
}
