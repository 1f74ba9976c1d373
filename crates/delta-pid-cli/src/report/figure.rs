//! A small, data-agnostic figure description rendered to SVG with `plotters`.
//!
//! The report builds every figure of the paper (Figs. 5–14) as a [`Figure`]: one or more stacked
//! [`Panel`]s, each with labelled axes (units in the label), named series, and reference lines
//! (specification bounds, crossover marks) that appear in the legend.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::CliError;

/// Line colours: blue for the robust PID / first series, orange for the baseline of [2] / second
/// series, as in the paper's figures; then further distinct colours (the beyond-PID figures draw
/// up to eleven controllers).
const COLORS: [RGBColor; 12] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(127, 127, 127),
    RGBColor(227, 119, 194),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
    RGBColor(0, 0, 0),
    RGBColor(255, 187, 120),
    RGBColor(152, 223, 138),
];
/// Colour of specification bounds and marks.
const BOUND_COLOR: RGBColor = RGBColor(214, 39, 40);

/// One named curve.
#[derive(Debug, Clone)]
pub(crate) struct Series {
    pub(crate) label: String,
    pub(crate) points: Vec<(f64, f64)>,
    /// Index into the colour palette.
    pub(crate) color: usize,
    /// A thin, lighter line (for spread bands drawn as lower/upper curves).
    pub(crate) light: bool,
    /// Filled circles at the points instead of a line (a scatter of marked controllers).
    pub(crate) markers: bool,
}

impl Series {
    pub(crate) fn new(label: impl Into<String>, color: usize, points: Vec<(f64, f64)>) -> Self {
        Self {
            label: label.into(),
            points,
            color,
            light: false,
            markers: false,
        }
    }

    /// The points drawn as filled circles, without a line.
    pub(crate) fn markers(mut self) -> Self {
        self.markers = true;
        self
    }

    /// The same curve drawn thin and light (no legend entry when the label is empty).
    pub(crate) fn light(mut self) -> Self {
        self.light = true;
        self
    }
}

/// A reference line drawn dashed in red, with a legend entry.
#[derive(Debug, Clone)]
pub(crate) enum Reference {
    /// y = value over the given x interval (e.g. |T| ≤ −15 dB for ω ≥ 350 rad/s).
    Horizontal {
        label: String,
        y: f64,
        x_from: f64,
        x_to: f64,
    },
    /// x = value over the whole y range (e.g. the gain crossover).
    Vertical { label: String, x: f64 },
    /// A single marked point (e.g. the phase margin at ωcg).
    Point { label: String, x: f64, y: f64 },
}

/// One chart: axes, series and references.
#[derive(Debug, Clone)]
pub(crate) struct Panel {
    pub(crate) title: String,
    pub(crate) x_label: String,
    pub(crate) y_label: String,
    pub(crate) x_log: bool,
    pub(crate) y_log: bool,
    pub(crate) series: Vec<Series>,
    pub(crate) references: Vec<Reference>,
    /// Where the legend goes (upper right unless the curves live there).
    pub(crate) legend: SeriesLabelPosition,
}

impl Panel {
    pub(crate) fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x_log: false,
            y_log: false,
            series: Vec::new(),
            references: Vec::new(),
            legend: SeriesLabelPosition::UpperRight,
        }
    }

    pub(crate) fn log_x(mut self) -> Self {
        self.x_log = true;
        self
    }

    pub(crate) fn log_y(mut self) -> Self {
        self.y_log = true;
        self
    }

    pub(crate) fn legend_at(mut self, position: SeriesLabelPosition) -> Self {
        self.legend = position;
        self
    }

    pub(crate) fn with(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    pub(crate) fn reference(mut self, reference: Reference) -> Self {
        self.references.push(reference);
        self
    }

    /// Data range over series and references, padded by 5 % (y) so curves do not touch the frame.
    fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let mut x = (f64::INFINITY, f64::NEG_INFINITY);
        let mut y = (f64::INFINITY, f64::NEG_INFINITY);
        let mut add = |px: f64, py: Option<f64>| {
            if px.is_finite() && (!self.x_log || px > 0.0) {
                x = (x.0.min(px), x.1.max(px));
            }
            if let Some(py) = py.filter(|v| v.is_finite() && (!self.y_log || *v > 0.0)) {
                y = (y.0.min(py), y.1.max(py));
            }
        };
        for s in &self.series {
            for &(px, py) in &s.points {
                add(px, Some(py));
            }
        }
        for r in &self.references {
            match *r {
                Reference::Horizontal { y: ry, .. } => add(f64::NAN, Some(ry)),
                Reference::Vertical { .. } => {}
                Reference::Point { x: px, y: py, .. } => add(px, Some(py)),
            }
        }
        let x = if x.0 < x.1 { x } else { (0.0, 1.0) };
        let y = if y.0 < y.1 && self.y_log {
            (y.0 / 1.2, y.1 * 1.2)
        } else if y.0 < y.1 {
            let pad = 0.05 * (y.1 - y.0);
            (y.0 - pad, y.1 + pad)
        } else if y.0.is_finite() {
            (y.0 - 1.0, y.0 + 1.0)
        } else {
            (0.0, 1.0)
        };
        (x, y)
    }
}

/// A figure: panels stacked vertically, written as one SVG file.
#[derive(Debug, Clone)]
pub(crate) struct Figure {
    pub(crate) panels: Vec<Panel>,
    pub(crate) width: u32,
    pub(crate) panel_height: u32,
}

impl Figure {
    pub(crate) fn new(panels: Vec<Panel>) -> Self {
        Self {
            panels,
            width: 900,
            panel_height: 340,
        }
    }

    /// Renders the figure to `path` as SVG.
    pub(crate) fn write_svg(&self, path: &Path) -> Result<(), CliError> {
        let height = self.panel_height * self.panels.len().max(1) as u32;
        let root = SVGBackend::new(path, (self.width, height)).into_drawing_area();
        let fail = |e: &dyn std::fmt::Display| CliError::Figure {
            path: path.to_path_buf(),
            reason: e.to_string(),
        };
        root.fill(&WHITE).map_err(|e| fail(&e))?;
        let areas = root.split_evenly((self.panels.len().max(1), 1));
        for (panel, area) in self.panels.iter().zip(areas.iter()) {
            draw_panel(panel, area).map_err(|e| fail(&e))?;
        }
        root.present().map_err(|e| fail(&e))?;
        Ok(())
    }
}

type DrawResult = Result<(), Box<dyn std::error::Error>>;

/// A tick label with at most four significant digits and no trailing zeros.
fn tick(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return "0".into();
    }
    let digits = (3 - v.abs().log10().floor() as i32).clamp(0, 6) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

fn draw_panel(panel: &Panel, area: &DrawingArea<SVGBackend<'_>, Shift>) -> DrawResult {
    let ((x0, x1), (y0, y1)) = panel.ranges();
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(&panel.title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(70);
    macro_rules! draw {
        ($x:expr, $y:expr) => {{
            let mut chart = builder.build_cartesian_2d($x, $y)?;
            chart
                .configure_mesh()
                .x_desc(panel.x_label.as_str())
                .y_desc(panel.y_label.as_str())
                .x_label_formatter(&|v| tick(*v))
                .y_label_formatter(&|v| tick(*v))
                .draw()?;
            draw_contents(panel, &mut chart, (y0, y1))
        }};
    }
    match (panel.x_log, panel.y_log) {
        (false, false) => draw!(x0..x1, y0..y1),
        (true, false) => draw!((x0..x1).log_scale(), y0..y1),
        (false, true) => draw!(x0..x1, (y0..y1).log_scale()),
        (true, true) => draw!((x0..x1).log_scale(), (y0..y1).log_scale()),
    }
}

fn draw_contents<'a, X, Y>(
    panel: &Panel,
    chart: &mut ChartContext<'a, SVGBackend<'a>, Cartesian2d<X, Y>>,
    (y0, y1): (f64, f64),
) -> DrawResult
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let mut legend = false;
    for s in &panel.series {
        let color = COLORS[s.color % COLORS.len()];
        let style = if s.light {
            color.mix(0.45).stroke_width(1)
        } else {
            color.stroke_width(2)
        };
        let pts = s.points.iter().copied().filter(|(x, y)| {
            x.is_finite()
                && y.is_finite()
                && (!panel.x_log || *x > 0.0)
                && (!panel.y_log || *y > 0.0)
        });
        if s.markers {
            let fill = color.filled();
            let drawn = chart.draw_series(pts.map(|p| Circle::new(p, 6, fill)))?;
            if !s.label.is_empty() {
                legend = true;
                drawn
                    .label(s.label.as_str())
                    .legend(move |(x, y)| Circle::new((x + 11, y), 5, fill));
            }
            continue;
        }
        let drawn = chart.draw_series(LineSeries::new(pts, style))?;
        if !s.label.is_empty() {
            legend = true;
            drawn
                .label(s.label.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], style));
        }
    }
    let dashed = BOUND_COLOR.stroke_width(2);
    for r in &panel.references {
        legend = true;
        // References with an empty label are drawn without a legend entry (e.g. the second
        // edge of an interval).
        match r {
            Reference::Horizontal {
                label,
                y,
                x_from,
                x_to,
            } => {
                chart
                    .draw_series(DashedLineSeries::new(
                        [(*x_from, *y), (*x_to, *y)],
                        8,
                        5,
                        dashed,
                    ))?
                    .label(label.as_str())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], dashed));
            }
            Reference::Vertical { label, x } => {
                let drawn =
                    chart.draw_series(DashedLineSeries::new([(*x, y0), (*x, y1)], 8, 5, dashed))?;
                if !label.is_empty() {
                    drawn
                        .label(label.as_str())
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], dashed));
                }
            }
            Reference::Point { label, x, y } => {
                chart
                    .draw_series(std::iter::once(Circle::new((*x, *y), 5, dashed.filled())))?
                    .label(label.as_str())
                    .legend(move |(x, y)| Circle::new((x + 11, y), 4, dashed.filled()));
            }
        }
    }
    if legend {
        chart
            .configure_series_labels()
            .position(panel.legend.clone())
            .border_style(BLACK)
            .background_style(WHITE.mix(0.85))
            .label_font(("sans-serif", 13))
            .draw()?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(tick(1.000_000_000_000_1), "1");
        assert_eq!(tick(0.25), "0.25");
        assert_eq!(tick(10_000.0), "10000");
        assert_eq!(tick(-17.5), "-17.5");
        assert_eq!(tick(0.0906129), "0.09061"); // four significant digits
    }

    #[test]
    fn writes_an_svg_with_labels_legend_and_bounds() {
        let dir = std::env::temp_dir().join(format!("delta-pid-fig-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("t.svg");
        let pts: Vec<(f64, f64)> = (1..100)
            .map(|i| (i as f64, -20.0 * (i as f64).log10()))
            .collect();
        Figure::new(vec![
            Panel::new("Test", "ω (rad/s)", "|T| (dB)")
                .log_x()
                .with(Series::new("robust PID", 0, pts))
                .reference(Reference::Horizontal {
                    label: "Mt = −15 dB".into(),
                    y: -15.0,
                    x_from: 35.0,
                    x_to: 99.0,
                }),
        ])
        .write_svg(&path)
        .unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        assert!(svg.contains("ω (rad/s)"));
        assert!(svg.contains("robust PID"));
        assert!(svg.contains("Mt = −15 dB"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
