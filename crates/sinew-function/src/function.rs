//! OpenSim's one-argument Functions, evaluated (value, first and second
//! derivative) with the same arithmetic as OpenSim 4.x.
//!
//! Each type follows its OpenSim source (opensim-core, `OpenSim/Common/`):
//!
//! - `Constant`: `f = value`, `f' = f'' = 0` (`Constant.cpp`, `SimTK::Function::Constant`).
//! - `LinearFunction`: `coefficients = [slope, intercept]`, `f = slope·x + intercept`,
//!   `f' = slope`, `f'' = 0` (`LinearFunction.cpp` → `SimTK::Function::Linear`).
//! - `PolynomialFunction`: coefficients in order of **decreasing** power,
//!   `f = c₀xⁿ⁻¹ + … + cₙ₋₁`, evaluated by Horner's rule, derivatives by
//!   Horner's rule on the differentiated coefficients (`SimTK::Function::Polynomial`).
//! - `MultiplierFunction`: `f = scale · g(x)`, derivatives `scale · g⁽ᵏ⁾(x)` (`MultiplierFunction.cpp`).
//! - `SimmSpline` (and its old names `NaturalCubicSpline`, `natCubicSpline`, which
//!   OpenSim 4 maps to it: `RegisterTypes_osimCommon.cpp`): the SIMM cubic spline of
//!   `SimmSpline.cpp`. It is **not** a natural spline: the end conditions match the
//!   third derivative at each end to that of the cubic through the four end points
//!   (divided differences), with 3 points a parabola-like end, with 2 points a line.
//!   On `[xₖ, xₖ₊₁]`, `f = yₖ + dx(bₖ + dx(cₖ + dx dₖ))`, `dx = x − xₖ`.
//!   Outside `[x₀, xₙ₋₁]` it is extended **linearly** with the end slope (`f'' = 0`).
//!   Within 2·10⁻¹³ of an end knot the value is the end ordinate exactly, the first
//!   derivative `b` and the second `2c` of that end.
//! - `PiecewiseLinearFunction`: straight segments, linear extension with the end
//!   slopes, `f'' = 0` (`PiecewiseLinearFunction.cpp`).
//! - `PiecewiseConstantFunction`: `f = yₖ` on `[xₖ, xₖ₊₁]` (the left knot's value),
//!   `y₀` below, `yₙ₋₁` above; all derivatives 0 (`PiecewiseConstantFunction.cpp`).
//!
//! The knot search of the spline and the piecewise functions is OpenSim's binary
//! search, so at an interior knot the same segment is chosen (it matters for the
//! piecewise-linear derivative, which is discontinuous there).

/// `TINY_NUMBER` of OpenSim's `SimmMacros.h`: the smallest knot spacing used.
const TINY_NUMBER: f64 = 0.0000001;
/// `ROUNDOFF_ERROR` of `SimmMacros.h`: abscissae this close to an end knot are that knot.
const ROUNDOFF_ERROR: f64 = 0.0000000000002;

fn equal_within_error(a: f64, b: f64) -> bool {
    (a - b).abs() <= ROUNDOFF_ERROR
}

/// A one-argument OpenSim Function.
#[derive(Debug, Clone, PartialEq)]
pub enum Function {
    /// `Constant`: `f(x) = value`.
    Constant(f64),
    /// `LinearFunction`: `f(x) = slope·x + intercept`.
    Linear {
        /// `coefficients[0]`.
        slope: f64,
        /// `coefficients[1]`.
        intercept: f64,
    },
    /// `PolynomialFunction`: coefficients in decreasing powers of `x`.
    Polynomial(Vec<f64>),
    /// `MultiplierFunction`: `f(x) = scale · function(x)`.
    Multiplier {
        /// `scale`.
        scale: f64,
        /// `function`.
        function: Box<Function>,
    },
    /// `SimmSpline` (also read from `NaturalCubicSpline` and `natCubicSpline`).
    SimmSpline(SimmSpline),
    /// `PiecewiseLinearFunction`.
    PiecewiseLinear(PiecewiseLinear),
    /// `PiecewiseConstantFunction`.
    PiecewiseConstant(PiecewiseConstant),
}

/// Value and first two derivatives of a function at a point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Eval {
    /// `f(x)`.
    pub value: f64,
    /// `f'(x)`.
    pub d1: f64,
    /// `f''(x)`.
    pub d2: f64,
}

impl Function {
    /// `f(x)`, as OpenSim's `calcValue`.
    pub fn value(&self, x: f64) -> f64 {
        match self {
            Function::Constant(v) => *v,
            Function::Linear { slope, intercept } => x * slope + intercept,
            Function::Polynomial(c) => {
                let mut value = 0.0;
                for ci in c {
                    value = value * x + ci;
                }
                value
            }
            Function::Multiplier { scale, function } => function.value(x) * scale,
            Function::SimmSpline(s) => s.value(x),
            Function::PiecewiseLinear(p) => p.value(x),
            Function::PiecewiseConstant(p) => p.value(x),
        }
    }

    /// The `order`-th derivative (`order` ≥ 1), as OpenSim's `calcDerivative`
    /// with `order` derivative components. The splines have no third
    /// derivative in OpenSim (it throws); here it is 0 beyond the second.
    pub fn derivative(&self, x: f64, order: usize) -> f64 {
        if order == 0 {
            return self.value(x);
        }
        match self {
            Function::Constant(_) => 0.0,
            Function::Linear { slope, .. } => {
                if order == 1 {
                    *slope
                } else {
                    0.0
                }
            }
            Function::Polynomial(c) => {
                // SimTK::Function::Polynomial::calcDerivative.
                let n = c.len() as i64;
                let poly_order = n - 1;
                let d = order as i64;
                let mut value = 0.0;
                let mut i = 0i64;
                while i <= poly_order - d {
                    let mut coeff = c[i as usize];
                    for j in 0..d {
                        coeff *= (poly_order - i - j) as f64;
                    }
                    value = value * x + coeff;
                    i += 1;
                }
                value
            }
            Function::Multiplier { scale, function } => function.derivative(x, order) * scale,
            Function::SimmSpline(s) => match order {
                1 => s.d1(x),
                2 => s.d2(x),
                _ => 0.0,
            },
            Function::PiecewiseLinear(p) => {
                if order == 1 {
                    p.d1(x)
                } else {
                    0.0
                }
            }
            Function::PiecewiseConstant(_) => 0.0,
        }
    }

    /// Value, first and second derivative at `x`.
    pub fn eval(&self, x: f64) -> Eval {
        Eval {
            value: self.value(x),
            d1: self.derivative(x, 1),
            d2: self.derivative(x, 2),
        }
    }

    /// The OpenSim class name this function is written as.
    pub fn kind(&self) -> &'static str {
        match self {
            Function::Constant(_) => "Constant",
            Function::Linear { .. } => "LinearFunction",
            Function::Polynomial(_) => "PolynomialFunction",
            Function::Multiplier { .. } => "MultiplierFunction",
            Function::SimmSpline(_) => "SimmSpline",
            Function::PiecewiseLinear(_) => "PiecewiseLinearFunction",
            Function::PiecewiseConstant(_) => "PiecewiseConstantFunction",
        }
    }

    /// Whether the function is a `LinearFunction` of slope ±1, the test OpenSim
    /// uses to call a CustomJoint coordinate Rotational or Translational
    /// (`CustomJoint::constructCoordinates`).
    pub fn is_unit_linear(&self) -> bool {
        matches!(self, Function::Linear { slope, .. } if *slope == 1.0 || *slope == -1.0)
    }
}

/// Whether `x` is strictly increasing (false if it holds a NaN).
pub fn strictly_increasing(x: &[f64]) -> bool {
    x.windows(2).all(|w| w[0] < w[1])
}

/// OpenSim's binary search for the segment `k` with `x[k] ≤ x ≤ x[k+1]`,
/// for `x[0] < x < x[n−1]` (the callers handle the ends). Bounded and
/// bounds-checked; for NaN it returns the first midpoint, as OpenSim does.
fn find_segment(xs: &[f64], x: f64) -> usize {
    let n = xs.len();
    if n < 3 {
        return 0;
    }
    bisect(xs, x).min(n - 2)
}

/// OpenSim's bisection over knots `xs` (at least one): the midpoint `k` at
/// which `xs[k] ≤ x ≤ xs[k+1]` holds or the search stops (bounded to
/// `2 × usize::BITS` halvings).
fn bisect(xs: &[f64], x: f64) -> usize {
    let n = xs.len();
    let (mut i, mut j) = (0usize, n);
    let mut k = 0;
    for _ in 0..(2 * usize::BITS) {
        k = (i + j) / 2;
        if x < xs[k] {
            j = k;
        } else if k + 1 < n && x > xs[k + 1] {
            i = k;
        } else {
            break;
        }
    }
    k
}

/// The SIMM cubic spline (`SimmSpline.cpp`), with its polynomial coefficients.
#[derive(Debug, Clone, PartialEq)]
pub struct SimmSpline {
    x: Vec<f64>,
    y: Vec<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
    d: Vec<f64>,
}

impl SimmSpline {
    /// Builds the spline from knots (`x` strictly increasing, at least 2
    /// points, same length as `y`; the parser checks this). Returns `None`
    /// when those conditions fail.
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Option<SimmSpline> {
        let n = x.len();
        if n < 2 || y.len() != n || !strictly_increasing(&x) {
            return None;
        }
        let mut b = vec![0.0; n];
        let mut c = vec![0.0; n];
        let mut d = vec![0.0; n];
        if n == 2 {
            let t = TINY_NUMBER.max(x[1] - x[0]);
            b[0] = (y[1] - y[0]) / t;
            b[1] = b[0];
            return Some(SimmSpline { x, y, b, c, d });
        }
        let nm1 = n - 1;
        let nm2 = n - 2;
        // Tridiagonal system: b = diagonal, d = off-diagonal, c = right-hand side.
        d[0] = TINY_NUMBER.max(x[1] - x[0]);
        c[1] = (y[1] - y[0]) / d[0];
        for i in 1..nm1 {
            d[i] = TINY_NUMBER.max(x[i + 1] - x[i]);
            b[i] = 2.0 * (d[i - 1] + d[i]);
            c[i + 1] = (y[i + 1] - y[i]) / d[i];
            c[i] = c[i + 1] - c[i];
        }
        // End conditions: third derivatives at the ends from divided differences.
        b[0] = -d[0];
        b[nm1] = -d[nm2];
        c[0] = 0.0;
        c[nm1] = 0.0;
        if n > 3 {
            let d31 = TINY_NUMBER.max(x[3] - x[1]);
            let d20 = TINY_NUMBER.max(x[2] - x[0]);
            let d1 = TINY_NUMBER.max(x[nm1] - x[n - 3]);
            let d2 = TINY_NUMBER.max(x[nm2] - x[n - 4]);
            let d30 = TINY_NUMBER.max(x[3] - x[0]);
            let d3 = TINY_NUMBER.max(x[nm1] - x[n - 4]);
            c[0] = c[2] / d31 - c[1] / d20;
            c[nm1] = c[nm2] / d1 - c[n - 3] / d2;
            c[0] = c[0] * d[0] * d[0] / d30;
            c[nm1] = -c[nm1] * d[nm2] * d[nm2] / d3;
        }
        // Forward elimination.
        for i in 1..n {
            let t = d[i - 1] / b[i - 1];
            b[i] -= t * d[i - 1];
            c[i] -= t * c[i - 1];
        }
        // Back substitution.
        c[nm1] /= b[nm1];
        for j in 0..nm1 {
            let i = nm2 - j;
            c[i] = (c[i] - d[i] * c[i + 1]) / b[i];
        }
        // Polynomial coefficients.
        b[nm1] = (y[nm1] - y[nm2]) / d[nm2] + d[nm2] * (c[nm2] + 2.0 * c[nm1]);
        for i in 0..nm1 {
            b[i] = (y[i + 1] - y[i]) / d[i] - d[i] * (c[i + 1] + 2.0 * c[i]);
            d[i] = (c[i + 1] - c[i]) / d[i];
            c[i] *= 3.0;
        }
        c[nm1] *= 3.0;
        d[nm1] = d[nm2];
        Some(SimmSpline { x, y, b, c, d })
    }

    /// Knot abscissae.
    pub fn x(&self) -> &[f64] {
        &self.x
    }
    /// Knot ordinates.
    pub fn y(&self) -> &[f64] {
        &self.y
    }

    fn value(&self, ax: f64) -> f64 {
        let n = self.x.len();
        let (x, y, b, c, d) = (&self.x, &self.y, &self.b, &self.c, &self.d);
        if ax < x[0] {
            return y[0] + (ax - x[0]) * b[0];
        } else if ax > x[n - 1] {
            return y[n - 1] + (ax - x[n - 1]) * b[n - 1];
        }
        if equal_within_error(ax, x[0]) {
            return y[0];
        } else if equal_within_error(ax, x[n - 1]) {
            return y[n - 1];
        }
        let k = find_segment(x, ax);
        let dx = ax - x[k];
        y[k] + dx * (b[k] + dx * (c[k] + dx * d[k]))
    }

    fn d1(&self, ax: f64) -> f64 {
        let n = self.x.len();
        let (x, b, c, d) = (&self.x, &self.b, &self.c, &self.d);
        if ax < x[0] {
            return b[0];
        } else if ax > x[n - 1] {
            return b[n - 1];
        }
        if equal_within_error(ax, x[0]) {
            return b[0];
        } else if equal_within_error(ax, x[n - 1]) {
            return b[n - 1];
        }
        let k = find_segment(x, ax);
        let dx = ax - x[k];
        b[k] + dx * (2.0 * c[k] + 3.0 * dx * d[k])
    }

    fn d2(&self, ax: f64) -> f64 {
        let n = self.x.len();
        let (x, c, d) = (&self.x, &self.c, &self.d);
        if ax < x[0] || ax > x[n - 1] {
            return 0.0;
        }
        if equal_within_error(ax, x[0]) {
            return 2.0 * c[0];
        } else if equal_within_error(ax, x[n - 1]) {
            return 2.0 * c[n - 1];
        }
        let k = find_segment(x, ax);
        let dx = ax - x[k];
        2.0 * c[k] + 6.0 * dx * d[k]
    }
}

/// `PiecewiseLinearFunction`: knots and segment slopes.
#[derive(Debug, Clone, PartialEq)]
pub struct PiecewiseLinear {
    x: Vec<f64>,
    y: Vec<f64>,
    b: Vec<f64>,
}

impl PiecewiseLinear {
    /// Builds it from knots (`x` strictly increasing, at least 2 points).
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Option<PiecewiseLinear> {
        let n = x.len();
        if n < 2 || y.len() != n || !strictly_increasing(&x) {
            return None;
        }
        let mut b = vec![0.0; n];
        for i in 0..n - 1 {
            let range = TINY_NUMBER.max(x[i + 1] - x[i]);
            b[i] = (y[i + 1] - y[i]) / range;
        }
        b[n - 1] = b[n - 2];
        Some(PiecewiseLinear { x, y, b })
    }
    /// Knot abscissae.
    pub fn x(&self) -> &[f64] {
        &self.x
    }
    /// Knot ordinates.
    pub fn y(&self) -> &[f64] {
        &self.y
    }
    fn value(&self, ax: f64) -> f64 {
        let n = self.x.len();
        let (x, y, b) = (&self.x, &self.y, &self.b);
        if ax < x[0] {
            return y[0] + (ax - x[0]) * b[0];
        } else if ax > x[n - 1] {
            return y[n - 1] + (ax - x[n - 1]) * b[n - 1];
        }
        if equal_within_error(ax, x[0]) {
            return y[0];
        } else if equal_within_error(ax, x[n - 1]) {
            return y[n - 1];
        }
        let k = find_segment_always(x, ax);
        y[k] + (ax - x[k]) * b[k]
    }
    fn d1(&self, ax: f64) -> f64 {
        let n = self.x.len();
        let (x, b) = (&self.x, &self.b);
        if ax < x[0] {
            return b[0];
        } else if ax > x[n - 1] {
            return b[n - 1];
        }
        if equal_within_error(ax, x[0]) {
            return b[0];
        } else if equal_within_error(ax, x[n - 1]) {
            return b[n - 1];
        }
        b[find_segment_always(x, ax)]
    }
}

/// The binary search without the `n < 3` shortcut (the piecewise functions
/// of OpenSim always search).
fn find_segment_always(xs: &[f64], x: f64) -> usize {
    let n = xs.len();
    if n < 2 {
        return 0;
    }
    bisect(xs, x).min(n - 1)
}

/// `PiecewiseConstantFunction`: a step at each knot.
#[derive(Debug, Clone, PartialEq)]
pub struct PiecewiseConstant {
    x: Vec<f64>,
    y: Vec<f64>,
}

impl PiecewiseConstant {
    /// Builds it from knots (`x` strictly increasing, at least 1 point).
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Option<PiecewiseConstant> {
        if x.is_empty() || y.len() != x.len() || !strictly_increasing(&x) {
            return None;
        }
        Some(PiecewiseConstant { x, y })
    }
    /// Knot abscissae.
    pub fn x(&self) -> &[f64] {
        &self.x
    }
    /// Knot ordinates.
    pub fn y(&self) -> &[f64] {
        &self.y
    }
    fn value(&self, ax: f64) -> f64 {
        let n = self.x.len();
        let (x, y) = (&self.x, &self.y);
        if ax < x[0] || equal_within_error(ax, x[0]) {
            return y[0];
        }
        if ax > x[n - 1] || equal_within_error(ax, x[n - 1]) {
            return y[n - 1];
        }
        y[find_segment_always(x, ax)]
    }
}
