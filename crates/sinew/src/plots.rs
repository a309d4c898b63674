//! PNG line charts of a run: a [`Figure`] is a title, one or more stacked
//! [`Panel`]s sharing the x axis (one per unit, so metres and radians never
//! share an axis), and a caption stating what is shown and its sign conventions.
//!
//! * Every series gets its own colour **and** dash pattern ([`line_style`]):
//!   ten colours (Tableau 10), then the same colours dashed, dotted, long-dashed, …,
//!   so any number of series stay apart.
//! * Legends sit to the right of each panel, outside the data.
//! * [`Marker`]s are labelled points (a peak, an impact).
//! * The y axis of a panel is [`YScale::Fixed`] (activation: `[0, 1]`) or
//!   [`YScale::Auto`], which pads the data by 5 % of their span but never shows a span
//!   below the quantity's resolution ([`y_range`]): round-off noise (1e-22) is drawn
//!   as the flat line it is, not blown up to fill the axis.
//!
//! The width is 1200 px; the height 560 px for one panel, 360 px more per extra panel,
//! plus 22 px per caption line. The text is set in DejaVu Sans, compiled into the binary
//! (`assets/DejaVuSans.ttf`, licence in `assets/DejaVuSans-LICENSE.txt`) and rasterised
//! by `ab_glyph` (pure Rust): no system fonts, no fontconfig. Rendering is
//! deterministic: the same inputs give the same bytes.
//!
//! Data handling: a point whose coordinates are not finite (NaN, ±∞) or exceed 1e300 in
//! magnitude is skipped and the line broken there (an isolated point is a dot); if a
//! series' two slices differ in length the longer one's tail is ignored; the x axis spans
//! the drawable points exactly. Empty input is not an error: an empty chart (x 0…1) is
//! written. Errors (e.g. the output directory does not exist) are [`PlotError::Draw`].

use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::coord::Shift;
use plotters::coord::ranged1d::Ranged;
use plotters::coord::types::RangedCoordf64;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};

/// One line: `y[i]` at `x[i]` (time \[s\] or position along a link \[m\]).
pub struct Series<'a> {
    /// Legend text.
    pub name: String,
    /// Abscissae, in the figure's x unit.
    pub x: &'a [f64],
    /// Values, in the panel's y unit.
    pub y: &'a [f64],
    /// Drawn with a thick line (a peak).
    pub bold: bool,
}

/// A labelled point drawn over a panel's lines (a peak, an impact).
pub struct Marker {
    /// Abscissa, in the figure's x unit.
    pub x: f64,
    /// Ordinate, in the panel's y unit.
    pub y: f64,
    /// Text next to the point.
    pub label: String,
}

/// How a panel's y axis is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum YScale {
    /// Exactly this range (e.g. activation `[0, 1]`).
    Fixed(f64, f64),
    /// From the data, showing at least a span `resolution` (in the panel's unit; the
    /// smallest variation of the quantity worth seeing) and 0.1 % of the magnitude.
    Auto {
        /// Smallest span shown, in the panel's y unit (> 0).
        resolution: f64,
    },
}

/// One chart of a figure: lines against the shared x axis, with one y unit.
pub struct Panel<'a> {
    /// y-axis description with its unit, e.g. `"joint angle q [rad]"`.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series<'a>>,
    /// The y range.
    pub scale: YScale,
    /// Labelled points.
    pub markers: Vec<Marker>,
}

/// A PNG: title, stacked panels sharing the x axis, caption lines below.
pub struct Figure<'a> {
    /// Title, at the top.
    pub title: String,
    /// x-axis description with its unit, e.g. `"time t [s]"` (drawn on every panel).
    pub x_label: String,
    /// Panels, top to bottom.
    pub panels: Vec<Panel<'a>>,
    /// Caption lines (what is shown, sign conventions, what is not drawn).
    pub caption: Vec<String>,
}

/// Failure to draw or write a plot.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// Drawing or encoding/writing the PNG failed.
    #[error("plot {file}: {message}")]
    Draw {
        /// The PNG that was being written.
        file: PathBuf,
        /// What went wrong.
        message: String,
    },
}

/// Width of every PNG \[px\].
const WIDTH: u32 = 1200;
/// Height of a one-panel PNG without caption \[px\], and what each further panel adds.
const FIRST_PANEL: u32 = 560;
const MORE_PANEL: u32 = 360;
/// Height of one caption line \[px\].
const CAPTION_LINE: u32 = 22;
/// Font family under which the embedded font is registered.
const FONT: &str = "sans-serif";
/// Values of larger magnitude are treated like NaN (they would break the axis arithmetic).
const HUGE: f64 = 1e300;
/// Requested number of labelled ticks per axis.
const X_TICKS: usize = 11;
const Y_TICKS: usize = 9;
/// Line colours (Tableau 10), the first component of [`line_style`].
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// A line's look: colour and dash pattern.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct LineStyle {
    /// RGB colour.
    pub color: (u8, u8, u8),
    /// `None` for a solid line, else (dash, gap) lengths \[px\].
    pub dash: Option<(u32, u32)>,
}

/// Style of the `i`-th series of a panel: colour `i mod 10` of Tableau 10, dash pattern
/// `k = ⌊i/10⌋`: solid, dashed (12, 6), dotted (3, 4), long dash (20, 4), then
/// (4k + 4, 6) for k ≥ 4. Every `i` gets a different (colour, pattern) pair, and the
/// first ten differ in colour.
pub fn line_style(i: usize) -> LineStyle {
    let RGBColor(r, g, b) = PALETTE[i % PALETTE.len()];
    let k = i / PALETTE.len();
    let dash = match k {
        0 => None,
        1 => Some((12, 6)),
        2 => Some((3, 4)),
        3 => Some((20, 4)),
        _ => Some((u32::try_from(4 * k + 4).unwrap_or(u32::MAX), 6)),
    };
    LineStyle { color: (r, g, b), dash }
}

static FONT_DATA: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
static FONT_INIT: Once = Once::new();

/// Register the embedded font with plotters, once per process.
fn ensure_font() {
    FONT_INIT.call_once(|| {
        // The font is compiled in and known to be valid; a failure here would surface
        // as a drawing error (font unavailable) on the first text drawn.
        let _ = register_font(FONT, FontStyle::Normal, FONT_DATA);
    });
}

/// Write `figure` to `path` (PNG).
pub fn draw_figure(path: &Path, figure: &Figure<'_>) -> Result<(), PlotError> {
    ensure_font();
    let err = |e: &dyn std::fmt::Display| PlotError::Draw { file: path.to_path_buf(), message: e.to_string() };
    let n = u32::try_from(figure.panels.len().max(1)).unwrap_or(1);
    let caption_h = u32::try_from(figure.caption.len()).unwrap_or(0) * CAPTION_LINE + if figure.caption.is_empty() { 0 } else { 12 };
    let height = FIRST_PANEL + (n - 1) * MORE_PANEL + caption_h;
    let root = BitMapBackend::new(path, (WIDTH, height)).into_drawing_area();
    draw_on(&root, figure, caption_h).map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

fn draw_on<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, figure: &Figure<'_>, caption_h: u32) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let body = root.titled(&figure.title, (FONT, 26))?;
    let (_, body_h) = body.dim_in_pixel();
    let (charts, caption) = body.split_vertically(body_h.saturating_sub(caption_h));
    for (k, line) in figure.caption.iter().enumerate() {
        let y = 6 + i32::try_from(k).unwrap_or(0) * CAPTION_LINE as i32;
        caption.draw(&Text::new(line.as_str(), (24, y), (FONT, 16).into_font().color(&RGBColor(60, 60, 60))))?;
    }
    let xr = axis_range(min_max(figure.panels.iter().flat_map(|p| usable_points(p).map(|q| q.0))), 0.0, (0.0, 1.0));
    // One legend width for all panels, so their plot areas line up.
    let chars = figure.panels.iter().flat_map(|p| &p.series).map(|s| s.name.chars().count()).max().unwrap_or(0);
    let legend_w = if chars == 0 { 20 } else { (u32::try_from(chars).unwrap_or(40).min(40) * 9 + 64).min(WIDTH / 3) };
    let areas = charts.split_evenly((figure.panels.len().max(1), 1));
    let empty = Panel { y_label: String::new(), series: Vec::new(), scale: YScale::Fixed(-1.0, 1.0), markers: Vec::new() };
    for (k, area) in areas.iter().enumerate() {
        let panel = figure.panels.get(k).unwrap_or(&empty);
        let (w, _) = area.dim_in_pixel();
        let (plot, legend) = area.split_horizontally(w.saturating_sub(legend_w));
        draw_panel(&plot, panel, &figure.x_label, xr)?;
        draw_legend(&legend, panel)?;
    }
    Ok(())
}

fn usable_points<'p>(p: &'p Panel<'_>) -> impl Iterator<Item = (f64, f64)> + 'p {
    p.series.iter().flat_map(|s| s.x.iter().copied().zip(s.y.iter().copied())).filter(usable_point)
}

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, panel: &Panel<'_>, x_desc: &str, xr: (f64, f64)) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let extremes = min_max(usable_points(panel).map(|p| p.1).chain(panel.markers.iter().map(|m| m.y).filter(|v| usable(*v))));
    let mut yr = y_range(extremes, panel.scale);
    if !panel.markers.is_empty() && !matches!(panel.scale, YScale::Fixed(..)) {
        // Headroom for the marker labels above the highest point.
        yr.1 += 0.08 * (yr.1 - yr.0);
    }
    let xf = TickFormat::new(xr, X_TICKS);
    let yf = TickFormat::new(yr, Y_TICKS);
    let mut chart = ChartBuilder::on(area)
        .margin_left(10)
        .margin_right(20)
        .margin_top(10)
        .margin_bottom(6)
        .x_label_area_size(52)
        .y_label_area_size(yf.label_width(yr, Y_TICKS) + 50)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?;
    let x_fmt = |v: &f64| xf.format(*v);
    let y_fmt = |v: &f64| yf.format(*v);
    chart
        .configure_mesh()
        .x_labels(X_TICKS)
        .y_labels(Y_TICKS)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .x_desc(x_desc)
        .y_desc(panel.y_label.as_str())
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 18))
        .bold_line_style(RGBColor(200, 200, 200).stroke_width(1))
        .light_line_style(RGBColor(238, 238, 238).stroke_width(1))
        .draw()?;

    for (i, s) in panel.series.iter().enumerate() {
        let look = line_style(i);
        let color = RGBColor(look.color.0, look.color.1, look.color.2);
        let style = color.stroke_width(if s.bold { 5 } else { 2 });
        let points: Vec<(f64, f64)> = s.x.iter().copied().zip(s.y.iter().copied()).collect();
        for seg in segments(&points) {
            if seg.len() == 1 {
                chart.draw_series(std::iter::once(Circle::new(seg[0], 3, color.filled())))?;
            } else if let Some((on, off)) = look.dash {
                chart.draw_series(std::iter::once(DashedPathElement::new(seg, on, off, style)))?;
            } else {
                chart.draw_series(LineSeries::new(seg, style))?;
            }
        }
    }
    // Markers: a ringed dot and its label, to the left of the dot in the right third.
    for m in panel.markers.iter().filter(|m| usable(m.x) && usable(m.y)) {
        let right = (m.x - xr.0) / (xr.1 - xr.0) > 0.62;
        let dx = if right { -12 - i32::try_from(m.label.chars().count()).unwrap_or(0) * 8 } else { 12 };
        let dot = EmptyElement::at((m.x, m.y))
            + Circle::new((0, 0), 6, BLACK.stroke_width(2))
            + Circle::new((0, 0), 3, BLACK.filled())
            + Text::new(m.label.clone(), (dx, -20), (FONT, 15).into_font());
        chart.plotting_area().draw(&dot)?;
    }
    Ok(())
}

/// The legend of `panel`, in its own area right of the plot: a line sample and the name
/// per series, rows shrinking (down to 12 px) when there are many.
fn draw_legend<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, panel: &Panel<'_>) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    if panel.series.len() < 2 {
        return Ok(());
    }
    let (_, h) = area.dim_in_pixel();
    let n = i32::try_from(panel.series.len()).unwrap_or(i32::MAX);
    let row = ((i32::try_from(h).unwrap_or(400) - 70) / n).clamp(12, 22);
    let font = (row - 4).clamp(11, 16);
    for (i, s) in panel.series.iter().enumerate() {
        let look = line_style(i);
        let style = RGBColor(look.color.0, look.color.1, look.color.2).stroke_width(if s.bold { 4 } else { 2 });
        let y = 16 + i32::try_from(i).unwrap_or(0) * row + row / 2;
        let sample = vec![(4, y), (40, y)];
        match look.dash {
            Some((on, off)) => area.draw(&DashedPathElement::new(sample, on.min(14), off, style))?,
            None => area.draw(&PathElement::new(sample, style))?,
        }
        area.draw(&Text::new(s.name.as_str(), (48, y - font / 2 - 1), (FONT, font)))?;
    }
    Ok(())
}

fn usable(v: f64) -> bool {
    v.is_finite() && v.abs() <= HUGE
}

fn usable_point(&(x, y): &(f64, f64)) -> bool {
    usable(x) && usable(y)
}

/// Split a line at unusable points into runs of usable ones.
fn segments(points: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut cur = Vec::new();
    for p in points {
        if usable_point(p) {
            cur.push(*p);
        } else if !cur.is_empty() {
            out.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// Smallest and largest of `values` (already filtered to usable), if any.
fn min_max(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}

/// The y range of a panel from its data extremes. `Fixed` is returned as is. `Auto`
/// pads the data by 5 % of their span on each side, the span being at least
/// `max(resolution, 1e-3 · max(|lo|, |hi|))` (centred on the data): a span below that is
/// round-off or a quantity at rest, drawn flat in a readable range instead of magnified
/// into noise. No data: `[-1, 1]` (Auto).
pub fn y_range(extremes: Option<(f64, f64)>, scale: YScale) -> (f64, f64) {
    let resolution = match scale {
        YScale::Fixed(lo, hi) => return (lo, hi),
        YScale::Auto { resolution } => resolution,
    };
    let Some((lo, hi)) = extremes else { return (-1.0, 1.0) };
    let min_span = resolution.max(1e-3 * lo.abs().max(hi.abs()));
    let (lo, hi) = if hi - lo < min_span {
        let mid = 0.5 * (lo + hi);
        (mid - 0.5 * min_span, mid + 0.5 * min_span)
    } else {
        (lo, hi)
    };
    axis_range(Some((lo, hi)), 0.05, (-1.0, 1.0))
}

/// Axis range from data extremes: `pad` is the fraction of the span added on each side.
/// Degenerate (constant) data get ±5 % of their value, or ±1 when zero.
fn axis_range(extremes: Option<(f64, f64)>, pad: f64, empty: (f64, f64)) -> (f64, f64) {
    let Some((lo, hi)) = extremes else {
        return empty;
    };
    let span = hi - lo;
    let scale = lo.abs().max(hi.abs());
    let (a, b) = if span > scale * 1e-12 && span > 0.0 {
        (lo - pad * span, hi + pad * span)
    } else if scale > 0.0 {
        let mid = 0.5 * (lo + hi);
        (mid - 0.05 * scale, mid + 0.05 * scale)
    } else {
        (-1.0, 1.0)
    };
    if a.is_finite() && b.is_finite() && b > a { (a, b) } else { empty }
}

/// How tick values of one axis are printed: fixed or scientific, with a common number
/// of decimals chosen so that every tick plotters will draw is shown exactly.
#[derive(Clone, Copy)]
struct TickFormat {
    scientific: bool,
    decimals: usize,
    /// Values smaller than this are printed as zero (avoids "-0.0" and "1e-17").
    zero: f64,
}

impl TickFormat {
    fn new(range: (f64, f64), n: usize) -> Self {
        let ticks = RangedCoordf64::from(range.0..range.1).key_points(n);
        let step = ticks.windows(2).map(|w| (w[1] - w[0]).abs()).filter(|d| *d > 0.0).fold(f64::INFINITY, f64::min);
        let step = if step.is_finite() { step } else { (range.1 - range.0).abs().max(f64::MIN_POSITIVE) };
        let zero = step * 1e-9;
        let max_abs = ticks.iter().map(|t| t.abs()).fold(0.0_f64, f64::max);
        let scientific = max_abs >= 1e5 || (max_abs > zero && max_abs < 1e-3);
        let mut fmt = TickFormat { scientific, decimals: 0, zero };
        for decimals in 0..=15 {
            fmt.decimals = decimals;
            let exact = ticks.iter().all(|&t| fmt.format(t).parse::<f64>().is_ok_and(|back| (back - t).abs() <= step * 1e-6));
            if exact {
                break;
            }
        }
        fmt
    }

    fn format(&self, v: f64) -> String {
        let d = self.decimals;
        if v.abs() < self.zero {
            if self.scientific { "0".to_string() } else { format!("{:.d$}", 0.0) }
        } else if self.scientific {
            format!("{v:.d$e}")
        } else {
            format!("{v:.d$}")
        }
    }

    /// Width in px of the widest label at 15 px, generously estimated.
    fn label_width(&self, range: (f64, f64), n: usize) -> u32 {
        let ticks = RangedCoordf64::from(range.0..range.1).key_points(n);
        let chars = ticks.iter().map(|&t| self.format(t).chars().count()).max().unwrap_or(1);
        u32::try_from(chars).unwrap_or(20).min(20) * 10
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("sinew-plots-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("create temp dir");
        dir.join(name)
    }

    fn figure<'a>(series: Vec<Series<'a>>, markers: Vec<Marker>) -> Figure<'a> {
        Figure {
            title: "Joint angles".into(),
            x_label: "time t [s]".into(),
            panels: vec![Panel { y_label: "q [rad]".into(), series, scale: YScale::Auto { resolution: 1e-3 }, markers }],
            caption: vec!["a caption".into()],
        }
    }

    #[test]
    fn figure_writes_deterministic_png() {
        let t: Vec<f64> = (0..200).map(|i| f64::from(i) * 0.005).collect();
        let a: Vec<f64> = t.iter().map(|&t| (-2.0 * t).exp() * (9.0 * t).cos()).collect();
        let mut b: Vec<f64> = t.iter().map(|&t| 0.5 * (5.0 * t).sin()).collect();
        b[50] = f64::NAN;
        let make = || {
            let mut f = figure(
                (0..12).map(|i| Series { name: format!("q{i}"), x: &t, y: if i % 2 == 0 { &a } else { &b }, bold: i == 3 }).collect(),
                vec![Marker { x: 0.9, y: 0.4, label: "peak".into() }],
            );
            f.panels.push(Panel { y_label: "s [m]".into(), series: vec![Series { name: "s".into(), x: &t, y: &a, bold: false }], scale: YScale::Fixed(0.0, 1.0), markers: Vec::new() });
            f
        };
        let p1 = scratch("fig1.png");
        let p2 = scratch("fig2.png");
        draw_figure(&p1, &make()).expect("plot 1");
        draw_figure(&p2, &make()).expect("plot 2");
        let b1 = std::fs::read(&p1).expect("read 1");
        assert_eq!(&b1[..8], b"\x89PNG\r\n\x1a\n");
        assert!(b1.len() > 10_000, "PNG suspiciously small: {} bytes", b1.len());
        assert_eq!(b1, std::fs::read(&p2).expect("read 2"), "same data must give identical bytes");
        let _ = std::fs::remove_file(&p1);
        let _ = std::fs::remove_file(&p2);
    }

    #[test]
    fn degenerate_inputs_do_not_panic() {
        let t = [0.0, 0.1, 0.2];
        let zero = [0.0; 3];
        let konst = [2.5; 3];
        let nan = [f64::NAN; 3];
        let p = scratch("degenerate.png");
        draw_figure(&p, &figure(Vec::new(), Vec::new())).expect("empty");
        draw_figure(&p, &Figure { title: "none".into(), x_label: "x".into(), panels: Vec::new(), caption: Vec::new() }).expect("no panel");
        for y in [&zero[..], &konst, &nan] {
            draw_figure(&p, &figure(vec![Series { name: "z".into(), x: &t, y, bold: false }], Vec::new())).expect("degenerate");
        }
        draw_figure(&p, &figure(vec![Series { name: "1".into(), x: &t[..1], y: &konst[..1], bold: false }], vec![Marker { x: f64::NAN, y: 1.0, label: "x".into() }])).expect("single point");
        let bad = Path::new("/nonexistent-sinew-dir/x.png");
        let e = draw_figure(bad, &figure(vec![Series { name: "z".into(), x: &t, y: &zero, bold: false }], Vec::new()));
        assert!(matches!(e, Err(PlotError::Draw { .. })));
        let _ = std::fs::remove_file(&p);
    }

    /// Round-off data (±7.7e-23 rad, the span of an activation at rest integrated
    /// freely) get a range of the quantity's resolution (1e-3 rad, padded 5 % each side:
    /// 1.1e-3 to round-off), centred on the data; a normal span keeps the 5 % padding of
    /// its own span exactly as before; a large constant (1000 N ± 1e-10) shows 0.1 % of
    /// its magnitude; `Fixed` is returned as given.
    #[test]
    fn y_range_never_magnifies_round_off() {
        let auto = YScale::Auto { resolution: 1e-3 };
        let (a, b) = y_range(Some((-7.73136e-23, 5e-23)), auto);
        assert!(((b - a) - 1.1e-3).abs() < 1e-15, "span {}", b - a);
        assert!(a < -7.73136e-23 && b > 5e-23);
        let (a, b) = y_range(Some((0.0, 1.2)), auto);
        assert_eq!((a, b), (0.0 - 0.05 * 1.2, 1.2 + 0.05 * 1.2));
        let (a, b) = y_range(Some((1000.0 - 1e-10, 1000.0 + 1e-10)), YScale::Auto { resolution: 1e-2 });
        assert!(((b - a) - 1.1).abs() < 1e-9 && a < 1000.0 && b > 1000.0, "{a} {b}");
        assert_eq!(y_range(Some((-1e-22, 1e-22)), YScale::Fixed(0.0, 1.0)), (0.0, 1.0));
        assert_eq!(y_range(None, auto), (-1.0, 1.0));
        // The ticks of the round-off range are readable numbers, not "-7.73136e-23".
        let (a, b) = y_range(Some((-7.73136e-23, -7.73136e-23)), auto);
        let f = TickFormat::new((a, b), Y_TICKS);
        let ticks = RangedCoordf64::from(a..b).key_points(Y_TICKS);
        assert!(ticks.len() >= 3, "{ticks:?}");
        assert!(ticks.iter().all(|&t| t.abs() < 1e-12 || t.abs() >= 1e-4), "{ticks:?}");
        assert!(ticks.iter().any(|&t| f.format(t) == "0"), "{:?}", ticks.iter().map(|&t| f.format(t)).collect::<Vec<_>>());
    }

    /// Every series index up to 24 (and well beyond) gets its own (colour, dash) pair;
    /// the first ten are ten different colours; neighbours never share a colour.
    #[test]
    fn line_styles_are_distinct() {
        for n in [1, 2, 10, 12, 24, 100] {
            let styles: Vec<LineStyle> = (0..n).map(line_style).collect();
            let set: std::collections::HashSet<LineStyle> = styles.iter().copied().collect();
            assert_eq!(set.len(), n, "n = {n}");
            assert!(styles.windows(2).all(|w| w[0].color != w[1].color));
        }
        let colours: std::collections::HashSet<(u8, u8, u8)> = (0..10).map(|i| line_style(i).color).collect();
        assert_eq!(colours.len(), 10);
        assert_eq!(line_style(0).dash, None);
        assert!(line_style(11).dash.is_some(), "arm_shoulder's 12th muscle is dashed");
    }

    #[test]
    fn tick_format_is_readable() {
        let f = TickFormat::new((0.0, 1.0), Y_TICKS);
        assert!(!f.scientific);
        assert_eq!(f.format(0.5), "0.5");
        let f = TickFormat::new((-3e-6, 3e-6), Y_TICKS);
        assert!(f.scientific);
        assert_eq!(f.format(0.0), "0");
        assert!(f.format(-2e-6).starts_with("-2"));
    }
}
