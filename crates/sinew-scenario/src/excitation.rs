//! Neural excitation signals u(t) ∈ [0, 1] (paper eq. 1.1).

use std::path::PathBuf;

use crate::drive::Motion;

/// A piecewise-linear signal through points `(t[i], u[i])`, held constant
/// (at the first/last value) outside `[t[0], t[n-1]]`.
///
/// Invariants (checked by [`Table::new`]): at least 2 points, as many `u` as
/// `t`, all finite, `t` strictly increasing, every `u` in [0, 1].
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    t: Vec<f64>,
    u: Vec<f64>,
}

/// Why a table was rejected by [`Table::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct TableError {
    /// Which list is at fault: `"t"` or `"u"`.
    pub list: &'static str,
    /// 0-based index of the bad entry, when one entry is at fault.
    pub index: Option<usize>,
    /// The condition not met.
    pub expected: String,
    /// What was given.
    pub found: String,
}

impl std::fmt::Display for TableError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.index {
            Some(i) => write!(f, "{}[{i}]", self.list)?,
            None => write!(f, "{}", self.list)?,
        }
        write!(f, ": expected {}, found {}", self.expected, self.found)
    }
}

impl std::error::Error for TableError {}

impl Table {
    /// Builds a table, checking the invariants listed on [`Table`].
    pub fn new(t: Vec<f64>, u: Vec<f64>) -> Result<Self, TableError> {
        let err = |list, index, expected: &str, found: String| TableError {
            list,
            index,
            expected: expected.to_string(),
            found,
        };
        if t.len() < 2 {
            return Err(err("t", None, "at least 2 points", format!("{}", t.len())));
        }
        if u.len() != t.len() {
            return Err(err(
                "u",
                None,
                &format!("as many values as t ({})", t.len()),
                format!("{}", u.len()),
            ));
        }
        for (i, &ti) in t.iter().enumerate() {
            if !ti.is_finite() {
                return Err(err("t", Some(i), "a finite time", fmt_num(ti)));
            }
            if i > 0 && ti <= t[i - 1] {
                return Err(err(
                    "t",
                    Some(i),
                    &format!("a time > {} (strictly increasing)", fmt_num(t[i - 1])),
                    fmt_num(ti),
                ));
            }
        }
        for (i, &ui) in u.iter().enumerate() {
            if !(0.0..=1.0).contains(&ui) {
                return Err(err("u", Some(i), "an excitation in [0, 1]", fmt_num(ui)));
            }
        }
        Ok(Self { t, u })
    }

    /// The times \[s\].
    pub fn times(&self) -> &[f64] {
        &self.t
    }

    /// The values.
    pub fn values(&self) -> &[f64] {
        &self.u
    }

    /// Linear interpolation, constant extrapolation.
    pub fn eval(&self, t: f64) -> f64 {
        let n = self.t.len();
        if t <= self.t[0] {
            return self.u[0];
        }
        if t >= self.t[n - 1] {
            return self.u[n - 1];
        }
        // First index with t[i] > t; 1 ≤ i ≤ n-1 here.
        let i = self.t.partition_point(|&ti| ti <= t);
        let (t0, t1, u0, u1) = (self.t[i - 1], self.t[i], self.u[i - 1], self.u[i]);
        u0 + (u1 - u0) * (t - t0) / (t1 - t0)
    }
}

/// Neural excitation of one muscle as a function of time.
///
/// [`Excitation::eval`] clamps its result to [0, 1]; only [`Excitation::Sine`]
/// can actually leave that range (the other kinds are checked at load time).
#[derive(Debug, Clone, PartialEq)]
pub enum Excitation {
    /// `u(t) = value`.
    Constant(f64),
    /// `u(t) = value` for `start ≤ t < end`, `base` elsewhere. `end` is
    /// `f64::INFINITY` when the scenario omits it.
    Step {
        /// Level during the step.
        value: f64,
        /// Start time \[s\] (inclusive).
        start: f64,
        /// End time \[s\] (exclusive), > `start`.
        end: f64,
        /// Level outside the step.
        base: f64,
    },
    /// Piecewise linear through a table given inline.
    Table(Table),
    /// `u(t) = offset + amplitude · sin(2π · frequency · t + phase)`, clamped.
    Sine {
        /// Mean level.
        offset: f64,
        /// Amplitude (≥ 0).
        amplitude: f64,
        /// Frequency \[Hz\] (≥ 0).
        frequency: f64,
        /// Phase \[rad\].
        phase: f64,
    },
    /// Piecewise linear through two columns of a CSV file, read at load time.
    Csv {
        /// The CSV file, resolved relative to the scenario file.
        file: PathBuf,
        /// Name of the time column.
        time_column: String,
        /// Name of the excitation column.
        value_column: String,
        /// The data read.
        table: Table,
    },
    /// Closed loop: a joint-angle PD "reflex", `u = clamp(base + sign ·
    /// (kp · (θ_target(t) − q) + kd · (θ̇_target(t) − q̇)), 0, 1)` with `q`, `q̇`
    /// the joint's coordinate and speed in the state being evaluated. Needs the state:
    /// see [`Feedback::eval`]; [`Excitation::eval`] gives `base` for it.
    Feedback(Feedback),
}

/// A joint-angle PD feedback excitation (a stretch-reflex-like loop):
///
/// `u(t, q, q̇) = clamp(base + sign · (kp · (θ_target(t) − q) + kd · (θ̇_target(t) − q̇)), 0, 1)`.
///
/// The derivative term damps the velocity error: `θ̇_target` is the target
/// motion's own time derivative (the velocity [`Motion::eval`] gives for
/// kinematic driving), 0 for a constant target, where the law is
/// `base + sign · (kp · (θ_target − q) − kd · q̇)`. Following a moving target
/// at its speed (`q̇ = θ̇_target`) then costs no excitation; with `−kd · q̇`
/// alone a ramp `θ̇_target = v` would be followed with an extra lag of
/// `kd · v / kp`.
///
/// Invariants (checked at load time): `kp`, `kd` finite and ≥ 0, `base` in
/// [0, 1], `sign` = ±1, the target's parameters finite. The joint name is
/// checked against the model by the runner (a moving joint, not driven).
#[derive(Debug, Clone, PartialEq)]
pub struct Feedback {
    /// URDF joint name whose coordinate `q` and speed `q̇` are fed back.
    pub joint: String,
    /// θ_target(t) \[rad or m\]: a [`Motion`] (a constant target is
    /// `ConstantVelocity { from: target, rate: 0 }`), whose velocity
    /// θ̇_target(t) the derivative term tracks.
    pub target: Motion,
    /// Proportional gain \[1/rad\] (1/m for a prismatic joint), ≥ 0.
    pub kp: f64,
    /// Derivative gain \[s/rad\] (s/m), ≥ 0.
    pub kd: f64,
    /// Excitation on target at rest, in [0, 1].
    pub base: f64,
    /// +1 for a muscle that increases `q` (its excitation rises when `q` is
    /// below target), −1 for one that decreases it.
    pub sign: f64,
}

impl Feedback {
    /// The unclamped law `base + sign · (kp · (θ_target(t) − q) + kd · (θ̇_target(t) − q̇))`,
    /// evaluated as `base + sign · (kp · (θ_target − q) − kd · (q̇ − θ̇_target))`: for a
    /// constant target (θ̇_target = +0.0) that is bit for bit `… − kd · q̇`.
    pub fn unclamped(&self, t: f64, q: f64, qdot: f64) -> f64 {
        let (target, target_rate, _) = self.target.eval(t);
        self.base + self.sign * (self.kp * (target - q) - self.kd * (qdot - target_rate))
    }

    /// u at time `t` \[s\] with the joint at `q` moving at `qdot`, clamped
    /// to [0, 1]. NaN in gives NaN out.
    pub fn eval(&self, t: f64, q: f64, qdot: f64) -> f64 {
        let u = self.unclamped(t, q, qdot);
        if u.is_nan() { u } else { u.clamp(0.0, 1.0) }
    }

    /// `(∂u/∂q, ∂u/∂q̇) = (−sign · kp, −sign · kd)` where the clamp is
    /// inactive (0 < unclamped u < 1), `(0, 0)` where it is active.
    pub fn gradient(&self, t: f64, q: f64, qdot: f64) -> (f64, f64) {
        let u = self.unclamped(t, q, qdot);
        if u > 0.0 && u < 1.0 {
            (-self.sign * self.kp, -self.sign * self.kd)
        } else {
            (0.0, 0.0)
        }
    }
}

impl Excitation {
    /// Excitation at time `t` \[s\], clamped to [0, 1]. A NaN `t` gives NaN.
    /// A [`Excitation::Feedback`] needs the joint state: this gives its value
    /// on target at rest, `base` (use [`Feedback::eval`] with the state).
    pub fn eval(&self, t: f64) -> f64 {
        if t.is_nan() {
            return f64::NAN;
        }
        let u = match self {
            Self::Constant(v) => *v,
            Self::Step {
                value,
                start,
                end,
                base,
            } => {
                if t >= *start && t < *end {
                    *value
                } else {
                    *base
                }
            }
            Self::Table(table) | Self::Csv { table, .. } => table.eval(t),
            Self::Sine {
                offset,
                amplitude,
                frequency,
                phase,
            } => offset + amplitude * (2.0 * std::f64::consts::PI * frequency * t + phase).sin(),
            Self::Feedback(f) => f.base,
        };
        u.clamp(0.0, 1.0)
    }

    /// The feedback law, for [`Excitation::Feedback`].
    pub fn feedback(&self) -> Option<&Feedback> {
        match self {
            Self::Feedback(f) => Some(f),
            _ => None,
        }
    }

    /// Times at which `eval` jumps (a step's `start` and finite `end` when
    /// `value ≠ base`). An adaptive integrator should stop and restart there.
    /// Tables are continuous and give none. A feedback excitation gives its
    /// target motion's ([`Motion::discontinuities`]); the clamp's kinks are
    /// not restarts.
    pub fn discontinuities(&self) -> Vec<f64> {
        match self {
            Self::Feedback(f) => f.target.discontinuities(),
            Self::Step {
                value,
                start,
                end,
                base,
            } if value != base => {
                let mut v = vec![*start];
                if end.is_finite() {
                    v.push(*end);
                }
                v
            }
            _ => Vec::new(),
        }
    }
}

/// Formats a number for messages: shortest round-trip form, `NaN`, `inf`.
pub(crate) fn fmt_num(x: f64) -> String {
    if x.is_nan() {
        "NaN".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf".into() } else { "-inf".into() }
    } else {
        let plain = format!("{x}");
        let sci = format!("{x:e}");
        if sci.len() < plain.len() { sci } else { plain }
    }
}
