//! Prescribed joint motion ("kinematic driving"): a joint that follows a
//! given θ(t) instead of being integrated freely.
//!
//! [`Motion::eval`] gives θ, θ̇ and θ̈ in closed form (the derivatives are
//! exact, not differenced); [`Motion::discontinuities`] lists the times at
//! which θ̇ or θ̈ jumps, so that the runner can stop and restart the
//! integrator there (the same list as the excitations' jumps).
//!
//! Units: θ in rad for a revolute joint, m for a prismatic one; t in s.

use std::f64::consts::PI;

use serde::Deserialize;

use crate::excitation::{TableError, fmt_num};

/// One driven joint: the URDF joint name and its prescribed motion.
#[derive(Debug, Clone, PartialEq)]
pub struct Drive {
    /// URDF joint name (a moving joint; checked against the model by the runner).
    pub joint: String,
    /// The prescribed θ(t).
    pub motion: Motion,
}

/// A prescribed joint coordinate θ(t) \[rad or m\] as a function of time \[s\].
#[derive(Debug, Clone, PartialEq)]
pub enum Motion {
    /// `min_jerk`: from `from` to `to` over `[start, end]` along the
    /// fifth-order minimum-jerk profile of Flash & Hogan (1985),
    /// θ = from + (to − from)(10s³ − 15s⁴ + 6s⁵), s = (t − start)/(end − start);
    /// `from` before `start`, `to` after `end`. C² everywhere (θ̇ = θ̈ = 0 at
    /// both ends), so it has no discontinuities.
    MinJerk {
        /// θ before and at `start`.
        from: f64,
        /// θ at and after `end`.
        to: f64,
        /// Start of the movement \[s\].
        start: f64,
        /// End of the movement \[s\], > `start`.
        end: f64,
    },
    /// `constant_velocity`: θ = from + rate · t (`from` is θ at t = 0).
    ConstantVelocity {
        /// θ at t = 0.
        from: f64,
        /// θ̇ \[rad/s or m/s\].
        rate: f64,
    },
    /// `sine`: θ = offset + amplitude · sin(2π · frequency · t + phase).
    Sine {
        /// Mean θ.
        offset: f64,
        /// Amplitude (either sign).
        amplitude: f64,
        /// Frequency \[Hz\], ≥ 0.
        frequency: f64,
        /// Phase \[rad\].
        phase: f64,
    },
    /// `table`: a C² cubic spline through points (t, θ), constant beyond
    /// the first and last time.
    Table(SplineTable),
    /// `ramp_velocity`: θ̇ rises linearly from 0 at `start` to `rate` at
    /// `end` and stays at `rate`; θ = from + ∫ θ̇ (`from` is θ up to `start`).
    /// θ̈ = rate / (end − start) on `[start, end)` and 0 elsewhere, so θ̈
    /// jumps at `start` and `end`.
    RampVelocity {
        /// θ up to `start`.
        from: f64,
        /// Final speed \[rad/s or m/s\].
        rate: f64,
        /// Start of the ramp \[s\].
        start: f64,
        /// End of the ramp \[s\], > `start`.
        end: f64,
    },
}

impl Motion {
    /// θ, θ̇, θ̈ at time `t` \[s\]. At a time where θ̈ jumps (see
    /// [`Motion::discontinuities`]) the value from the right (later times) is
    /// returned. A NaN `t` gives NaN for all three.
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        if t.is_nan() {
            return (f64::NAN, f64::NAN, f64::NAN);
        }
        match *self {
            Self::MinJerk {
                from,
                to,
                start,
                end,
            } => {
                if t <= start {
                    return (from, 0.0, 0.0);
                }
                if t >= end {
                    return (to, 0.0, 0.0);
                }
                let d = end - start;
                let a = to - from;
                let s = (t - start) / d;
                let s2 = s * s;
                let s3 = s2 * s;
                let p = s3 * (10.0 + s * (-15.0 + 6.0 * s));
                let dp = 30.0 * s2 * (1.0 + s * (-2.0 + s));
                let ddp = 60.0 * s * (1.0 + s * (-3.0 + 2.0 * s));
                (from + a * p, a * dp / d, a * ddp / (d * d))
            }
            Self::ConstantVelocity { from, rate } => (from + rate * t, rate, 0.0),
            Self::Sine {
                offset,
                amplitude,
                frequency,
                phase,
            } => {
                let w = 2.0 * PI * frequency;
                let (sin, cos) = (w * t + phase).sin_cos();
                (
                    offset + amplitude * sin,
                    amplitude * w * cos,
                    -amplitude * w * w * sin,
                )
            }
            Self::Table(ref table) => table.eval(t),
            Self::RampVelocity {
                from,
                rate,
                start,
                end,
            } => {
                let d = end - start;
                if t < start {
                    (from, 0.0, 0.0)
                } else if t < end {
                    let acc = rate / d;
                    let tau = t - start;
                    (from + 0.5 * acc * tau * tau, acc * tau, acc)
                } else {
                    (from + rate * (0.5 * d + (t - end)), rate, 0.0)
                }
            }
        }
    }

    /// Times at which θ̈ (or, for a `natural` table, θ̇) jumps, sorted: an
    /// adaptive integrator should stop and restart there. θ itself is
    /// continuous for every kind.
    ///
    /// - `min_jerk`, `constant_velocity`, `sine`: none (C² or smoother).
    /// - `ramp_velocity`: `start` and `end` (unless `rate` is 0).
    /// - `table`: the first and last time, where the spline meets the
    ///   constant continuation — θ̈ jumps there for `clamped` ends (unless the
    ///   spline's end curvature happens to be 0), θ̇ for `natural` ends (unless
    ///   its end slope happens to be 0). Interior knots are C².
    pub fn discontinuities(&self) -> Vec<f64> {
        match self {
            Self::RampVelocity {
                rate, start, end, ..
            } if *rate != 0.0 => vec![*start, *end],
            Self::Table(table) => table.discontinuities(),
            _ => Vec::new(),
        }
    }
}

/// End conditions of a [`SplineTable`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SplineEnds {
    /// θ̇ = 0 at the first and last point (the spline then joins the constant
    /// continuation with continuous θ and θ̇).
    #[default]
    Clamped,
    /// θ̈ = 0 at the first and last point (θ and θ̈ continuous into the
    /// constant continuation, θ̇ in general not).
    Natural,
}

impl SplineEnds {
    /// The name used in scenario files.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Clamped => "clamped",
            Self::Natural => "natural",
        }
    }
}

/// An interpolating cubic spline θ(t) through points (t\[i\], θ\[i\]), C²
/// inside `[t[0], t[n-1]]`, held at the end values outside.
///
/// Stored in second-derivative form (M\[i\] = θ̈ at knot i, Press et al.,
/// *Numerical Recipes* 3rd ed. §3.3), the tridiagonal system for M solved by
/// the Thomas algorithm (it is strictly diagonally dominant for both end
/// conditions). Invariants (checked by [`SplineTable::new`]): at least 2
/// points, as many positions as times, all finite, times strictly increasing.
#[derive(Debug, Clone, PartialEq)]
pub struct SplineTable {
    t: Vec<f64>,
    y: Vec<f64>,
    /// θ̈ at the knots.
    m: Vec<f64>,
    ends: SplineEnds,
}

impl SplineTable {
    /// Builds the spline, checking the invariants listed on [`SplineTable`].
    /// Errors name the list `"time"` or `"position"`.
    pub fn new(time: Vec<f64>, position: Vec<f64>, ends: SplineEnds) -> Result<Self, TableError> {
        let err = |list, index, expected: String, found: String| TableError {
            list,
            index,
            expected,
            found,
        };
        let n = time.len();
        if n < 2 {
            return Err(err(
                "time",
                None,
                "at least 2 points".into(),
                format!("{n}"),
            ));
        }
        if position.len() != n {
            return Err(err(
                "position",
                None,
                format!("as many positions as times ({n})"),
                format!("{}", position.len()),
            ));
        }
        for (i, &ti) in time.iter().enumerate() {
            if !ti.is_finite() {
                return Err(err("time", Some(i), "a finite time".into(), fmt_num(ti)));
            }
            if i > 0 && ti <= time[i - 1] {
                return Err(err(
                    "time",
                    Some(i),
                    format!("a time > {} (strictly increasing)", fmt_num(time[i - 1])),
                    fmt_num(ti),
                ));
            }
        }
        for (i, &yi) in position.iter().enumerate() {
            if !yi.is_finite() {
                return Err(err(
                    "position",
                    Some(i),
                    "a finite number".into(),
                    fmt_num(yi),
                ));
            }
        }
        let m = second_derivatives(&time, &position, ends);
        Ok(Self {
            t: time,
            y: position,
            m,
            ends,
        })
    }

    /// The knot times \[s\].
    pub fn times(&self) -> &[f64] {
        &self.t
    }

    /// The knot positions \[rad or m\].
    pub fn positions(&self) -> &[f64] {
        &self.y
    }

    /// The end conditions.
    pub fn ends(&self) -> SplineEnds {
        self.ends
    }

    /// θ, θ̇, θ̈ at `t`: the spline inside `[t[0], t[n-1]]`, the end value
    /// with zero derivatives outside (right-continuous at the last knot,
    /// so θ̈ there is 0; at the first knot the spline's value from the right).
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let n = self.t.len();
        if t < self.t[0] {
            return (self.y[0], 0.0, 0.0);
        }
        if t >= self.t[n - 1] {
            return (self.y[n - 1], 0.0, 0.0);
        }
        let i = self
            .t
            .partition_point(|&ti| ti <= t)
            .saturating_sub(1)
            .min(n - 2);
        self.piece(i, t)
    }

    /// θ, θ̇, θ̈ of the cubic of piece `i` (`[t[i], t[i+1]]`) at `t`.
    fn piece(&self, i: usize, t: f64) -> (f64, f64, f64) {
        let h = self.t[i + 1] - self.t[i];
        let a = self.t[i + 1] - t;
        let b = t - self.t[i];
        let (m0, m1) = (self.m[i], self.m[i + 1]);
        let c0 = self.y[i] / h - m0 * h / 6.0;
        let c1 = self.y[i + 1] / h - m1 * h / 6.0;
        let y = (m0 * a * a * a + m1 * b * b * b) / (6.0 * h) + c0 * a + c1 * b;
        let dy = (m1 * b * b - m0 * a * a) / (2.0 * h) - c0 + c1;
        let ddy = (m0 * a + m1 * b) / h;
        (y, dy, ddy)
    }

    /// The end knots at which the spline does not join the constant
    /// continuation smoothly (θ̈ ≠ 0 there for clamped ends; θ̇ ≠ 0 for natural).
    fn discontinuities(&self) -> Vec<f64> {
        let n = self.t.len();
        let kinked = |i: usize, piece: usize| match self.ends {
            SplineEnds::Clamped => self.m[i] != 0.0,
            SplineEnds::Natural => self.piece(piece, self.t[i]).1 != 0.0,
        };
        let mut v = Vec::new();
        if kinked(0, 0) {
            v.push(self.t[0]);
        }
        if kinked(n - 1, n - 2) {
            v.push(self.t[n - 1]);
        }
        v
    }
}

/// Knot second derivatives M of the cubic spline through (t, y) with the
/// given end conditions (clamped: zero end slopes).
///
/// Interior rows (Numerical Recipes eq. 3.3.7):
/// `h[i-1] M[i-1] + 2(h[i-1] + h[i]) M[i] + h[i] M[i+1] = 6 (d[i] − d[i-1])`,
/// with `h[i] = t[i+1] − t[i]`, `d[i] = (y[i+1] − y[i]) / h[i]`.
/// Clamped end rows (θ̇ = 0): `2h[0] M[0] + h[0] M[1] = 6 d[0]` and
/// `h[n-2] M[n-2] + 2h[n-2] M[n-1] = −6 d[n-2]`. Natural: `M[0] = M[n-1] = 0`.
fn second_derivatives(t: &[f64], y: &[f64], ends: SplineEnds) -> Vec<f64> {
    let n = t.len();
    let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let d: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / h[i]).collect();
    // Tridiagonal system: sub[i] M[i-1] + diag[i] M[i] + sup[i] M[i+1] = rhs[i].
    let mut sub = vec![0.0; n];
    let mut diag = vec![0.0; n];
    let mut sup = vec![0.0; n];
    let mut rhs = vec![0.0; n];
    for i in 1..n - 1 {
        sub[i] = h[i - 1];
        diag[i] = 2.0 * (h[i - 1] + h[i]);
        sup[i] = h[i];
        rhs[i] = 6.0 * (d[i] - d[i - 1]);
    }
    match ends {
        SplineEnds::Clamped => {
            diag[0] = 2.0 * h[0];
            sup[0] = h[0];
            rhs[0] = 6.0 * d[0];
            sub[n - 1] = h[n - 2];
            diag[n - 1] = 2.0 * h[n - 2];
            rhs[n - 1] = -6.0 * d[n - 2];
        }
        SplineEnds::Natural => {
            diag[0] = 1.0;
            diag[n - 1] = 1.0;
        }
    }
    // Thomas algorithm (no pivoting needed: strictly diagonally dominant).
    for i in 1..n {
        let w = sub[i] / diag[i - 1];
        diag[i] -= w * sup[i - 1];
        rhs[i] -= w * rhs[i - 1];
    }
    let mut m = vec![0.0; n];
    m[n - 1] = rhs[n - 1] / diag[n - 1];
    for i in (0..n - 1).rev() {
        m[i] = (rhs[i] - sup[i] * m[i + 1]) / diag[i];
    }
    m
}
