//! Line plots as SVG (plotters' SVG backend): the thesis's figures 8.4-8.6 and Table 8.1's
//! columns against weight, our curves beside the thesis's points.

use plotters::prelude::*;

/// One curve: a label, its points, and whether to draw it as markers only (the thesis's
/// published values) or as a line with markers (ours).
pub(crate) struct Curve {
    pub(crate) label: String,
    pub(crate) points: Vec<(f64, f64)>,
    pub(crate) markers_only: bool,
}

/// A chart: title, axis labels with units, curves.
pub(crate) struct Chart {
    pub(crate) title: String,
    pub(crate) x_label: String,
    pub(crate) y_label: String,
    pub(crate) curves: Vec<Curve>,
}

const COLOURS: [RGBColor; 8] = [
    RGBColor(192, 57, 43),
    RGBColor(36, 113, 163),
    RGBColor(23, 165, 137),
    RGBColor(142, 68, 173),
    RGBColor(214, 137, 16),
    RGBColor(86, 101, 115),
    RGBColor(125, 102, 8),
    RGBColor(0, 0, 0),
];

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !lo.is_finite() || !hi.is_finite() {
        return (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.08).max(1e-9 * hi.abs().max(1.0));
    (lo - pad, hi + pad)
}

impl Chart {
    /// Renders the chart as an SVG document.
    pub(crate) fn render(&self) -> Result<String, String> {
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (760, 520)).into_drawing_area();
            root.fill(&WHITE).map_err(|e| e.to_string())?;
            let all = || self.curves.iter().flat_map(|c| c.points.iter());
            let (x0, x1) = range(all().map(|p| p.0));
            let (y0, y1) = range(all().map(|p| p.1));
            let mut chart = ChartBuilder::on(&root)
                .caption(&self.title, ("sans-serif", 18))
                .margin(14)
                .x_label_area_size(44)
                .y_label_area_size(64)
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(|e| e.to_string())?;
            chart
                .configure_mesh()
                .x_desc(&self.x_label)
                .y_desc(&self.y_label)
                .light_line_style(WHITE.mix(0.0))
                .draw()
                .map_err(|e| e.to_string())?;
            for (i, c) in self.curves.iter().enumerate() {
                let colour = COLOURS[i % COLOURS.len()];
                if c.markers_only {
                    chart
                        .draw_series(
                            c.points
                                .iter()
                                .map(|&p| Cross::new(p, 6, colour.stroke_width(2))),
                        )
                        .map_err(|e| e.to_string())?
                        .label(&c.label)
                        .legend(move |(x, y)| Cross::new((x + 10, y), 5, colour.stroke_width(2)));
                } else {
                    chart
                        .draw_series(LineSeries::new(
                            c.points.iter().copied(),
                            colour.stroke_width(2),
                        ))
                        .map_err(|e| e.to_string())?
                        .label(&c.label)
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                        });
                    chart
                        .draw_series(c.points.iter().map(|&p| Circle::new(p, 3, colour.filled())))
                        .map_err(|e| e.to_string())?;
                }
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperLeft)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .draw()
                .map_err(|e| e.to_string())?;
            root.present().map_err(|e| e.to_string())?;
        }
        Ok(svg)
    }
}
