//! SVG figures (plotters, SVG backend only): one chart type, lines and markers over x, with
//! optional logarithmic axes. Used by `paper` and `compare`.

use plotters::prelude::*;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Style {
    Line,
    /// Small markers (e.g. original keys).
    Dots,
    /// Large markers (e.g. kept keys).
    Markers,
}

pub(crate) struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub style: Style,
}

pub(crate) struct Chart<'a> {
    pub title: &'a str,
    pub x_label: &'a str,
    pub y_label: &'a str,
    pub log_x: bool,
    pub log_y: bool,
    pub series: Vec<Series>,
}

const COLORS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

fn range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && (!log || *v > 0.0))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return (if log { 1.0 } else { 0.0 }, if log { 10.0 } else { 1.0 });
    }
    if log {
        (lo / 1.5, hi * 1.5)
    } else {
        let pad = ((hi - lo) * 0.05).max(1e-9);
        (lo - pad, hi + pad)
    }
}

macro_rules! draw_on {
    ($chart:expr, $spec:expr) => {{
        let chart = &mut $chart;
        chart
            .configure_mesh()
            .x_desc($spec.x_label)
            .y_desc($spec.y_label)
            .draw()
            .map_err(|e| e.to_string())?;
        let mut color_index = 0;
        for s in &$spec.series {
            let color = if s.style == Style::Dots {
                RGBColor(90, 90, 90)
            } else {
                COLORS[color_index % COLORS.len()]
            };
            if s.style != Style::Dots {
                color_index += 1;
            }
            let label = s.label.clone();
            match s.style {
                Style::Line => chart
                    .draw_series(LineSeries::new(
                        s.points.iter().copied(),
                        color.stroke_width(2),
                    ))
                    .map_err(|e| e.to_string())?
                    .label(label)
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                    }),
                Style::Dots | Style::Markers => {
                    let size = if s.style == Style::Dots { 2 } else { 5 };
                    chart
                        .draw_series(
                            s.points
                                .iter()
                                .map(|&p| Circle::new(p, size, color.filled())),
                        )
                        .map_err(|e| e.to_string())?
                        .label(label)
                        .legend(move |(x, y)| Circle::new((x + 10, y), size, color.filled()))
                }
            };
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(|e| e.to_string())?;
    }};
}

impl Chart<'_> {
    /// The chart as an SVG document of `width` x `height` pixels.
    pub(crate) fn svg(&self, width: u32, height: u32) -> Result<String, String> {
        let mut out = String::new();
        {
            let root = SVGBackend::with_string(&mut out, (width, height)).into_drawing_area();
            root.fill(&WHITE).map_err(|e| e.to_string())?;
            let all = || self.series.iter().flat_map(|s| s.points.iter());
            let (x0, x1) = range(all().map(|p| p.0), self.log_x);
            let (y0, y1) = range(all().map(|p| p.1), self.log_y);
            let mut builder = ChartBuilder::on(&root);
            builder
                .caption(self.title, ("sans-serif", 18))
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(70);
            match (self.log_x, self.log_y) {
                (true, true) => {
                    let mut c = builder
                        .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
                        .map_err(|e| e.to_string())?;
                    draw_on!(c, self);
                }
                (false, false) => {
                    let mut c = builder
                        .build_cartesian_2d(x0..x1, y0..y1)
                        .map_err(|e| e.to_string())?;
                    draw_on!(c, self);
                }
                (true, false) => {
                    let mut c = builder
                        .build_cartesian_2d((x0..x1).log_scale(), y0..y1)
                        .map_err(|e| e.to_string())?;
                    draw_on!(c, self);
                }
                (false, true) => {
                    let mut c = builder
                        .build_cartesian_2d(x0..x1, (y0..y1).log_scale())
                        .map_err(|e| e.to_string())?;
                    draw_on!(c, self);
                }
            }
            root.present().map_err(|e| e.to_string())?;
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_every_series_with_its_label() {
        let chart = Chart {
            title: "t",
            x_label: "points",
            y_label: "seconds",
            log_x: true,
            log_y: true,
            series: vec![
                Series {
                    label: "cm".into(),
                    points: vec![(10.0, 1e-6), (1e4, 1e-3)],
                    style: Style::Line,
                },
                Series {
                    label: "keys".into(),
                    points: vec![(100.0, 1e-5)],
                    style: Style::Markers,
                },
            ],
        };
        let svg = chart.svg(400, 300).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("cm") && svg.contains("keys"));
        assert!(svg.contains("<polyline") || svg.contains("<path"));
        assert!(svg.contains("<circle"));
    }
}
