//! PNG plots of time series in a grid of panels (plotters, bitmap backend).
//!
//! Text is drawn with DejaVu Sans compiled into the binary (plotters'
//! `ab_glyph` feature), so the plot renders on a machine without any fonts.

use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};
use std::error::Error;
use std::path::Path;
use std::sync::Once;

/// The family name every text style below asks for.
const FAMILY: &str = "sans-serif";

/// One curve: legend name and (x, y) points.
pub struct Series {
    pub name: &'static str,
    pub points: Vec<(f64, f64)>,
}

/// One panel: title, axis labels and its curves.
pub struct Panel {
    pub title: &'static str,
    pub x_label: &'static str,
    pub y_label: &'static str,
    pub series: Vec<Series>,
}

/// Line colours, in the order of a panel's series.
const COLOURS: [RGBColor; 3] = [RGBColor(31, 119, 180), RGBColor(214, 39, 40), GREEN];

/// Registers the embedded font once per process.
fn register() -> Result<(), Box<dyn Error>> {
    static ONCE: Once = Once::new();
    let mut result = Ok(());
    ONCE.call_once(|| {
        if register_font(FAMILY, FontStyle::Normal, dejavu::sans::regular()).is_err() {
            result = Err("the embedded DejaVu Sans font does not parse".into());
        }
    });
    result
}

/// Draws the panels row by row into a `rows`×`cols` grid and writes a PNG.
pub fn draw(
    path: &Path,
    title: &str,
    panels: &[Panel],
    (rows, cols): (usize, usize),
) -> Result<(), Box<dyn Error>> {
    register()?;
    let root = BitMapBackend::new(path, (640 * cols as u32, 400 * rows as u32)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, (FAMILY, 28))?;
    for (area, panel) in root.split_evenly((rows, cols)).iter().zip(panels) {
        draw_panel(area, panel)?;
    }
    root.present()?;
    Ok(())
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    panel: &Panel,
) -> Result<(), Box<dyn Error>>
where
    DB::ErrorType: 'static,
{
    let (x, y) = ranges(panel);
    let mut chart = ChartBuilder::on(area)
        .caption(panel.title, (FAMILY, 22))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(70)
        .build_cartesian_2d(x, y)?;
    chart
        .configure_mesh()
        .x_desc(panel.x_label)
        .y_desc(panel.y_label)
        .label_style((FAMILY, 15))
        .axis_desc_style((FAMILY, 17))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    for (s, colour) in panel.series.iter().zip(COLOURS) {
        let style = colour.stroke_width(2);
        chart
            .draw_series(LineSeries::new(s.points.iter().copied(), style))?
            .label(s.name)
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], style));
    }
    if panel.series.len() > 1 {
        chart
            .configure_series_labels()
            .label_font((FAMILY, 15))
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
    }
    Ok(())
}

/// Axis ranges covering every point, with 5 % headroom on y so that flat
/// curves (a constant voltage, ξ = 1 before heating) still get an axis.
fn ranges(panel: &Panel) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
    let points = || panel.series.iter().flat_map(|s| s.points.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in points() {
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    if x0 > x1 {
        return (0.0..1.0, 0.0..1.0);
    }
    let pad = ((y1 - y0) * 0.05).max(1e-9 * y1.abs().max(1.0));
    let x1 = if x1 > x0 { x1 } else { x0 + 1.0 };
    (x0..x1, (y0 - pad)..(y1 + pad))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_series_gets_a_nonempty_range() {
        let panel = Panel {
            title: "t",
            x_label: "x",
            y_label: "y",
            series: vec![Series {
                name: "s",
                points: vec![(0.0, 1.0), (1.0, 1.0)],
            }],
        };
        let (x, y) = ranges(&panel);
        assert!(x.end > x.start && y.end > y.start);
    }
}
