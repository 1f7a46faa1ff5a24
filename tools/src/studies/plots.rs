//! The studies' PNG figures (plotters, bitmap backend): force and stroke
//! against the hierarchy level, the tornado plot of Fig. 6a and the design
//! maps of Fig. 6b,c.
//!
//! Text is drawn with DejaVu Sans compiled in (plotters' `ab_glyph`
//! feature), registered here under the same family name the CLI's own plots
//! use, so the figures render on a machine without any fonts.

use super::maps::DesignMap;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{register_font, FontStyle};
use std::path::Path;
use std::sync::Once;

/// The family every text style asks for.
pub const FAMILY: &str = "sans-serif";
const BLUE_: RGBColor = RGBColor(31, 119, 180);
const RED_: RGBColor = RGBColor(214, 39, 40);

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// Registers the embedded DejaVu Sans as [`FAMILY`] once per process; any
/// plotting code of the crate may call it (a second registration of the
/// same family elsewhere is harmless: the same font either way).
pub fn register_embedded_font() -> Result<(), String> {
    static ONCE: Once = Once::new();
    let mut result = Ok(());
    ONCE.call_once(|| {
        if register_font(FAMILY, FontStyle::Normal, dejavu::sans::regular()).is_err() {
            result = Err("the embedded DejaVu Sans font does not parse".to_string());
        }
    });
    result
}

/// A white canvas of `size` pixels with a title, for `draw` to fill.
fn canvas(
    path: &Path,
    size: (u32, u32),
    title: &str,
    draw: impl FnOnce(&Area) -> Result<(), Box<dyn std::error::Error>>,
) -> Result<(), String> {
    register_embedded_font()?;
    let result = (|| {
        let root = BitMapBackend::new(path, size).into_drawing_area();
        root.fill(&WHITE)?;
        let inner = root.titled(title, (FAMILY, 24))?;
        draw(&inner)?;
        root.present()?;
        Ok(())
    })();
    result.map_err(|e: Box<dyn std::error::Error>| format!("cannot draw {}: {e}", path.display()))
}

/// One curve of the hierarchy plot, with the paper's points beside it.
pub struct LevelCurve<'a> {
    pub title: &'a str,
    pub y_label: &'a str,
    /// (N, value) of the model.
    pub model: Vec<(f64, f64)>,
    /// (N, value) the paper reports.
    pub paper: Vec<(f64, f64)>,
    /// Logarithmic y axis (the stroke spans two decades).
    pub log: bool,
    /// Where the legend goes (away from the curve).
    pub legend: SeriesLabelPosition,
}

/// Side-by-side panels of quantities against the hierarchy level N.
pub fn levels_plot(path: &Path, title: &str, curves: &[LevelCurve]) -> Result<(), String> {
    let size = (620 * curves.len() as u32, 440);
    canvas(path, size, title, |area| {
        for (panel, curve) in area.split_evenly((1, curves.len())).iter().zip(curves) {
            level_panel(panel, curve)?;
        }
        Ok(())
    })
}

fn level_panel(area: &Area, c: &LevelCurve) -> Result<(), Box<dyn std::error::Error>> {
    let all = || c.model.iter().chain(&c.paper);
    let n_max = all().map(|p| p.0).fold(1.0, f64::max);
    let (lo, hi) = all().fold((f64::MAX, f64::MIN), |(l, h), p| (l.min(p.1), h.max(p.1)));
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(c.title, (FAMILY, 20))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(70);
    let x = 0.5..n_max + 0.5;
    if c.log {
        let y = (lo / 2.0).max(1e-12)..hi * 2.0;
        let mut chart = builder.build_cartesian_2d(x, y.log_scale())?;
        mesh_and_points(&mut chart, c)?;
    } else {
        let mut chart = builder.build_cartesian_2d(x, 0.0..hi * 1.1)?;
        mesh_and_points(&mut chart, c)?;
    }
    Ok(())
}

fn mesh_and_points<'a, Y>(
    chart: &mut ChartContext<'a, BitMapBackend<'a>, Cartesian2d<RangedCoordf64, Y>>,
    c: &LevelCurve,
) -> Result<(), Box<dyn std::error::Error>>
where
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    chart
        .configure_mesh()
        .x_desc("hierarchy level N")
        .y_desc(c.y_label)
        .x_labels(c.model.len().max(2))
        .x_label_formatter(&|v| format!("{v:.0}"))
        .label_style((FAMILY, 14))
        .axis_desc_style((FAMILY, 16))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    let model = BLUE_.stroke_width(2);
    chart
        .draw_series(LineSeries::new(c.model.iter().copied(), model))?
        .label("model")
        .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], model));
    chart.draw_series(c.model.iter().map(|&p| Circle::new(p, 4, BLUE_.filled())))?;
    chart
        .draw_series(
            c.paper
                .iter()
                .map(|&p| Cross::new(p, 7, RED_.stroke_width(3))),
        )?
        .label("paper")
        .legend(|(x, y)| Cross::new((x + 10, y), 6, RED_.stroke_width(2)));
    chart
        .configure_series_labels()
        .position(c.legend.clone())
        .label_font((FAMILY, 14))
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

/// One bar of the tornado plot.
pub struct Bar {
    pub label: String,
    pub value: f64,
}

/// Horizontal bars of correlation coefficients in [−1, 1], largest |ρ| on
/// top (Fig. 6a); positive bars red, negative blue.
pub fn tornado(path: &Path, title: &str, bars: &[Bar]) -> Result<(), String> {
    let mut order: Vec<&Bar> = bars.iter().collect();
    order.sort_by(|a, b| a.value.abs().total_cmp(&b.value.abs()));
    let k = order.len();
    canvas(path, (900, 120 + 70 * k as u32), title, |area| {
        let mut chart = ChartBuilder::on(area)
            .margin(16)
            .x_label_area_size(44)
            .build_cartesian_2d(-1.0..1.0, -0.5..k as f64 - 0.5)?;
        chart
            .configure_mesh()
            .disable_y_mesh()
            .disable_y_axis()
            .x_desc("Spearman rank correlation with the peak muscle force")
            .label_style((FAMILY, 15))
            .axis_desc_style((FAMILY, 16))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()?;
        for (i, b) in order.iter().enumerate() {
            draw_bar(&mut chart, i as f64, b)?;
        }
        Ok(())
    })
}

/// One bar at height y: the bar, its value at its end, and the factor's
/// name on the other side of zero (where there is room).
fn draw_bar<'a>(
    chart: &mut ChartContext<'a, BitMapBackend<'a>, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    y: f64,
    b: &Bar,
) -> Result<(), Box<dyn std::error::Error>> {
    let positive = b.value >= 0.0;
    let colour = if positive { RED_ } else { BLUE_ };
    let rect = Rectangle::new([(0.0, y - 0.32), (b.value, y + 0.32)], colour.filled());
    chart.draw_series(std::iter::once(rect))?;
    let (name_side, value_side) = if positive {
        (HPos::Right, HPos::Left)
    } else {
        (HPos::Left, HPos::Right)
    };
    let style = |h| TextStyle::from((FAMILY, 16).into_font()).pos(Pos::new(h, VPos::Center));
    let gap = if positive { 0.02 } else { -0.02 };
    let name = Text::new(b.label.clone(), (-gap, y), style(name_side));
    let value = Text::new(
        format!("{:+.3}", b.value),
        (b.value + gap, y),
        style(value_side),
    );
    chart.draw_series([name, value])?;
    Ok(())
}

/// A binned design map (mean peak force per cell) as a heat map with a
/// colour bar; a cell without an ok sample stays light grey and says how
/// many samples it had, and then the colour bar's foot says what grey means.
pub fn heat_map(path: &Path, title: &str, map: &DesignMap) -> Result<(), String> {
    let (lo, hi) = map.value_range().unwrap_or((0.0, 1.0));
    canvas(path, (800, 600), title, |area| {
        let (plot, bar) = area.split_horizontally(620);
        draw_cells(&plot, map, (lo, hi))?;
        colour_bar(&bar, (lo, hi), map.value_label)?;
        if map.means.iter().any(Option::is_none) {
            empty_cell_key(&bar)?;
        }
        Ok(())
    })
}

const EMPTY_CELL: RGBColor = RGBColor(230, 230, 230);

/// An axis tick: integers for an integer factor (n), else as plotters does.
fn tick(integer: bool, v: f64) -> String {
    if integer {
        format!("{v:.0}")
    } else {
        format!("{v:.1}")
    }
}

fn draw_cells(
    area: &Area,
    map: &DesignMap,
    range: (f64, f64),
) -> Result<(), Box<dyn std::error::Error>> {
    let (x, y) = (map.x_axis, map.y_axis);
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(48)
        .y_label_area_size(64)
        .build_cartesian_2d(x.lo..x.hi, y.lo..y.hi)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(x.label)
        .y_desc(y.label)
        .x_label_formatter(&|v| tick(x.integer, *v))
        .y_label_formatter(&|v| tick(y.integer, *v))
        .label_style((FAMILY, 14))
        .axis_desc_style((FAMILY, 16))
        .draw()?;
    chart.draw_series(map.cells().map(|(x0, x1, y0, y1, value)| {
        let colour = value.map_or(EMPTY_CELL, |v| viridis(unit(v, range)));
        Rectangle::new([(x0, y0), (x1, y1)], colour.filled())
    }))?;
    // In a grey cell, how many samples it had (all of them failed, or none).
    let style = TextStyle::from((FAMILY, 12).into_font()).pos(Pos::new(HPos::Center, VPos::Center));
    let notes = map.cells().zip(&map.samples).filter(|(c, _)| c.4.is_none());
    chart.draw_series(notes.map(|((x0, x1, y0, y1, _), &n)| {
        let centre = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
        Text::new(format!("0/{n} ok"), centre, style.clone())
    }))?;
    Ok(())
}

fn colour_bar(
    area: &Area,
    (lo, hi): (f64, f64),
    label: &str,
) -> Result<(), Box<dyn std::error::Error>> {
    let hi = if hi > lo { hi } else { lo + 1.0 };
    let mut chart = ChartBuilder::on(area)
        .margin_top(12)
        .margin_bottom(60)
        .margin_left(4)
        .margin_right(12)
        .set_label_area_size(LabelAreaPosition::Right, 96)
        .build_cartesian_2d(0.0..1.0, lo..hi)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(label)
        .label_style((FAMILY, 13))
        .axis_desc_style((FAMILY, 14))
        .draw()?;
    let steps = 100;
    chart.draw_series((0..steps).map(|i| {
        let (a, b) = (i as f64 / steps as f64, (i + 1) as f64 / steps as f64);
        let colour = viridis((a + b) / 2.0);
        Rectangle::new(
            [(0.0, lo + a * (hi - lo)), (1.0, lo + b * (hi - lo))],
            colour.filled(),
        )
    }))?;
    Ok(())
}

/// Below the colour bar: a grey swatch and what it means.
fn empty_cell_key(area: &Area) -> Result<(), Box<dyn std::error::Error>> {
    let (_, h) = area.dim_in_pixel();
    let y = h as i32 - 40;
    area.draw(&Rectangle::new([(4, y), (22, y + 14)], EMPTY_CELL.filled()))?;
    let style = TextStyle::from((FAMILY, 12).into_font());
    area.draw(&Text::new("no ok sample", (28, y), style.clone()))?;
    area.draw(&Text::new("(0/k: all k failed)", (28, y + 16), style))?;
    Ok(())
}

/// Where v lies in [lo, hi], clamped to [0, 1].
fn unit(v: f64, (lo, hi): (f64, f64)) -> f64 {
    if hi > lo {
        ((v - lo) / (hi - lo)).clamp(0.0, 1.0)
    } else {
        0.5
    }
}

/// The viridis colour map, interpolated between five of its stops.
fn viridis(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let s = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let i = (s.floor() as usize).min(STOPS.len() - 2);
    let f = s - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |p: f64, q: f64| (p + f * (q - p)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}
