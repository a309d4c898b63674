//! Writing numbers, names and functions into YAML and URDF text.

use sinew_osim::Function;

/// A number as the shortest text that reads back to the same `f64` (Rust's
/// `Debug`, which YAML and URDF parse exactly).
pub(crate) fn num(x: f64) -> String {
    format!("{x:?}")
}

/// `[x, y, z]`.
pub(crate) fn vec3(v: &[f64; 3]) -> String {
    format!("[{}, {}, {}]", num(v[0]), num(v[1]), num(v[2]))
}

/// `[a, b, …]`.
pub(crate) fn list(xs: &[f64]) -> String {
    let items: Vec<String> = xs.iter().map(|&x| num(x)).collect();
    format!("[{}]", items.join(", "))
}

/// A YAML scalar for a name: plain when that is safe, double-quoted otherwise.
pub(crate) fn name(s: &str) -> String {
    let plain = !s.is_empty()
        && s.chars().all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.' | '/'))
        && s.chars().next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && !matches!(s.to_ascii_lowercase().as_str(), "true" | "false" | "yes" | "no" | "on" | "off" | "null" | "y" | "n");
    if plain { s.to_string() } else { quote(s) }
}

/// A double-quoted YAML string (JSON escaping, which YAML reads).
pub(crate) fn quote(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            c if (c as u32) < 0x20 => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// Text escaped for an XML attribute value.
pub(crate) fn xml(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// A sinew YAML Function (docs/model-format.md, Functions) for an OpenSim Function.
pub(crate) fn function(f: &Function) -> String {
    match f {
        Function::Constant(v) => format!("{{ constant: {} }}", num(*v)),
        Function::Linear { slope, intercept } => {
            format!("{{ linear: {{ slope: {}, intercept: {} }} }}", num(*slope), num(*intercept))
        }
        Function::Polynomial(c) => format!("{{ polynomial: {} }}", list(c)),
        Function::Multiplier { scale, function: g } => {
            format!("{{ multiplier: {{ scale: {}, function: {} }} }}", num(*scale), function(g))
        }
        Function::SimmSpline(s) => format!("{{ simm_spline: {{ x: {}, y: {} }} }}", list(s.x()), list(s.y())),
        Function::PiecewiseLinear(s) => format!("{{ piecewise_linear: {{ x: {}, y: {} }} }}", list(s.x()), list(s.y())),
        Function::PiecewiseConstant(s) => format!("{{ piecewise_constant: {{ x: {}, y: {} }} }}", list(s.x()), list(s.y())),
    }
}

/// Each line of `text` as a YAML comment line.
pub(crate) fn comment(text: &str) -> String {
    text.lines().map(|l| l.trim()).filter(|l| !l.is_empty()).map(|l| format!("# {l}\n")).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every number written reads back bit for bit (the YAML and URDF
    /// parsers use Rust's `f64` parsing, which is correctly rounded).
    #[test]
    fn numbers_round_trip() {
        for x in [0.1, -9.80665, 1e-7, 1.2345678901234567e-300, 2.0f64.sqrt(), -0.0, 7.0, 1e21] {
            let back: f64 = num(x).parse().unwrap();
            assert_eq!(back.to_bits(), x.to_bits(), "{x}");
        }
    }

    #[test]
    fn names_are_quoted_when_needed() {
        assert_eq!(name("r_humerus"), "r_humerus");
        assert_eq!(name("true"), "\"true\"");
        assert_eq!(name("a b: c"), "\"a b: c\"");
        assert_eq!(name("1abc"), "\"1abc\"");
        assert_eq!(xml("a<\"&"), "a&lt;&quot;&amp;");
    }
}
