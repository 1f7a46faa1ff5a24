//! pareto.png: every co-simulated design's opening time against its
//! holding power, the Pareto set marked.

use super::search::Evaluated;
use crate::studies::plots::{register_embedded_font, FAMILY};
use plotters::prelude::*;
use std::path::Path;

/// Draws the scatter of `all` with `set` highlighted.
pub fn pareto_plot(path: &Path, all: &[&Evaluated], set: &[&Evaluated]) -> Result<(), String> {
    register_embedded_font()?;
    let point = |e: &&Evaluated| (e.figures.open_time, e.figures.holding_power);
    let ok: Vec<(f64, f64)> = all
        .iter()
        .filter(|e| e.missed.is_none())
        .map(point)
        .collect();
    let front: Vec<(f64, f64)> = set.iter().map(point).collect();
    let x_max = ok.iter().map(|p| p.0).fold(1.0, f64::max) * 1.1;
    let y_max = ok.iter().map(|p| p.1).fold(1.0, f64::max) * 1.1;
    let result = (|| -> Result<(), Box<dyn std::error::Error>> {
        let root = BitMapBackend::new(path, (900, 600)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                "Designs within every limit: opening time vs holding power",
                (FAMILY, 22),
            )
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..x_max, 0.0..y_max)?;
        chart
            .configure_mesh()
            .x_desc("opening time (s)")
            .y_desc("holding power (W)")
            .label_style((FAMILY, 14))
            .draw()?;
        let grey = RGBColor(150, 150, 150);
        chart
            .draw_series(ok.iter().map(|&p| Circle::new(p, 2, grey.filled())))?
            .label("within every limit")
            .legend(move |(x, y)| Circle::new((x, y), 3, grey.filled()));
        let red = RGBColor(214, 39, 40);
        chart
            .draw_series(front.iter().map(|&p| Circle::new(p, 4, red.filled())))?
            .label("Pareto set")
            .legend(move |(x, y)| Circle::new((x, y), 4, red.filled()));
        chart
            .configure_series_labels()
            .label_font((FAMILY, 14))
            .background_style(WHITE)
            .border_style(BLACK)
            .draw()?;
        root.present()?;
        Ok(())
    })();
    result.map_err(|e| format!("cannot draw {}: {e}", path.display()))
}
