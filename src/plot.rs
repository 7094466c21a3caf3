//! Figures (SVG, plotters) in one house style: an 960×600 canvas, sans-serif text, the
//! Okabe–Ito colour-blind-safe palette, the paper's bound dashed, the exact straight-line
//! minimum solid and the SOCP bracket as a shaded band, axis labels with units, titles that
//! name the problem and its parameters.
//!
//! Every chart renders to a string, so the same input gives the same bytes.

mod engine;

use plotters::coord::Shift;
use plotters::prelude::*;

pub use engine::{convergence_chart, heat_map_chart, viridis, COLOUR_BAR_STEPS, COLOUR_BAR_WIDTH};

use crate::error::{Error, Result};
use crate::table::Row;

/// Canvas size in pixels (width, height).
pub const FIGURE_SIZE: (u32, u32) = (960, 600);
/// Font family of every text element.
pub const FONT: &str = "sans-serif";
/// Title font size (px).
pub const TITLE_SIZE: u32 = 22;
/// Axis-label font size (px).
pub const LABEL_SIZE: u32 = 18;
/// Tick-label and legend font size (px).
pub const TICK_SIZE: u32 = 15;

/// The Okabe–Ito palette (without its yellow, too pale on white), in the order series use it.
pub const PALETTE: [RGBColor; 7] = [
    RGBColor(0x00, 0x72, 0xB2), // blue
    RGBColor(0xE6, 0x9F, 0x00), // orange
    RGBColor(0x00, 0x9E, 0x73), // bluish green
    RGBColor(0xD5, 0x5E, 0x00), // vermillion
    RGBColor(0x56, 0xB4, 0xE9), // sky blue
    RGBColor(0xCC, 0x79, 0xA7), // reddish purple
    RGBColor(0x00, 0x00, 0x00), // black
];

/// Colour of the i-th series (cycling).
pub fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// Dash length and gap (px) of the paper bound's line.
pub const DASH: (u32, u32) = (8, 5);
/// Line width (px) of data lines.
pub const LINE_WIDTH: u32 = 2;
/// Opacity of the SOCP bracket band.
pub const BAND_OPACITY: f64 = 0.3;

pub(crate) fn draw_err<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> Error {
    Error::Verification(format!("drawing the figure failed: {e}"))
}

/// Which angle a table varies along its rows, for the x axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Axis {
    Theta1,
    Theta0,
}

/// The chart of an escape-distance table: L against θ₁ (or θ₀ when θ₁ is fixed) for each
/// combination of the other parameters, with the paper's bound dashed, the exact minimum
/// solid and the SOCP bracket shaded. `title` heads the figure.
///
/// # Errors
/// [`Error::InvalidParameter`] when there are no rows; [`Error::Verification`] if
/// plotters fails.
pub fn table_chart(rows: &[Row], title: &str) -> Result<String> {
    if rows.is_empty() {
        return Err(Error::invalid(
            "rows",
            "must not be empty to draw a chart",
            0,
        ));
    }
    let distinct = |f: fn(&Row) -> f64| {
        let mut v: Vec<f64> = rows.iter().map(f).collect();
        v.sort_by(f64::total_cmp);
        v.dedup();
        v.len()
    };
    let axis = if distinct(|r| r.theta1_deg) > 1 || distinct(|r| r.theta0_deg) == 1 {
        Axis::Theta1
    } else {
        Axis::Theta0
    };
    let x_of = |r: &Row| match axis {
        Axis::Theta1 => r.theta1_deg,
        Axis::Theta0 => r.theta0_deg,
    };
    // Series: rows sharing every parameter but the x angle, in first-seen order.
    let key = |r: &Row| -> [u64; 4] {
        let other = match axis {
            Axis::Theta1 => r.theta0_deg,
            Axis::Theta0 => r.theta1_deg,
        };
        [
            r.vt.to_bits(),
            r.vo.to_bits(),
            r.lss.to_bits(),
            other.to_bits(),
        ]
    };
    let mut series: Vec<([u64; 4], Vec<&Row>)> = Vec::new();
    for r in rows {
        let k = key(r);
        match series.iter_mut().find(|(sk, _)| *sk == k) {
            Some((_, v)) => v.push(r),
            None => series.push((k, vec![r])),
        }
    }
    for (_, v) in &mut series {
        v.sort_by(|a, b| x_of(a).total_cmp(&x_of(b)));
    }
    let varies = [
        distinct(|r| r.vo) > 1,
        distinct(|r| r.lss) > 1,
        match axis {
            Axis::Theta1 => distinct(|r| r.theta0_deg) > 1,
            Axis::Theta0 => distinct(|r| r.theta1_deg) > 1,
        },
    ];
    let label = |r: &Row| -> String {
        let mut s = format!("Vt/Vo = {}", fmt_short(r.vt / r.vo));
        if varies[0] {
            s += &format!(", Vo = {}", fmt_short(r.vo));
        }
        if varies[1] {
            s += &format!(", Lss = {}", fmt_short(r.lss));
        }
        if varies[2] {
            s += &match axis {
                Axis::Theta1 => format!(", θ₀ = {}°", fmt_short(r.theta0_deg)),
                Axis::Theta0 => format!(", θ₁ = {}°", fmt_short(r.theta1_deg)),
            };
        }
        s
    };

    let (x0, x1) = rows
        .iter()
        .map(x_of)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    let (x0, x1) = if x1 > x0 {
        (x0, x1)
    } else {
        (x0 - 1.0, x0 + 1.0)
    };
    let ymax = rows
        .iter()
        .map(|r| r.paper_distance.max(r.socp_upper_distance))
        .fold(0.0, f64::max);
    let ymax = if ymax > 0.0 { ymax * 1.08 } else { 1.0 };

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, FIGURE_SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        draw_table_chart(&root, &series, x_of, &label, axis, (x0, x1), ymax, title)?;
        root.present().map_err(draw_err)?;
    }
    Ok(svg)
}

#[allow(clippy::too_many_arguments)]
fn draw_table_chart(
    root: &DrawingArea<SVGBackend, Shift>,
    series: &[([u64; 4], Vec<&Row>)],
    x_of: impl Fn(&Row) -> f64,
    label: &dyn Fn(&Row) -> String,
    axis: Axis,
    (x0, x1): (f64, f64),
    ymax: f64,
    title: &str,
) -> Result<()> {
    let mut chart = ChartBuilder::on(root)
        .caption(title, (FONT, TITLE_SIZE))
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, 0.0..ymax)
        .map_err(draw_err)?;
    chart
        .configure_mesh()
        .x_desc(match axis {
            Axis::Theta1 => "final relative angle θ₁ (degrees)",
            Axis::Theta0 => "initial relative angle θ₀ (degrees)",
        })
        .y_desc("escape distance L (length units)")
        .x_label_formatter(&|x| fmt_short(*x))
        .y_label_formatter(&|y| fmt_short(*y))
        .axis_desc_style((FONT, LABEL_SIZE))
        .label_style((FONT, TICK_SIZE))
        .light_line_style(RGBColor(0xEE, 0xEE, 0xEE))
        .draw()
        .map_err(draw_err)?;

    for (i, (_, pts)) in series.iter().enumerate() {
        let c = colour(i);
        // SOCP bracket: the band between lower and upper bounds.
        let band: Vec<(f64, f64)> = pts
            .iter()
            .map(|r| (x_of(r), r.socp_upper_distance))
            .chain(pts.iter().rev().map(|r| (x_of(r), r.socp_lower_distance)))
            .collect();
        chart
            .draw_series(std::iter::once(Polygon::new(
                band,
                c.mix(BAND_OPACITY).filled(),
            )))
            .map_err(draw_err)?;
        chart
            .draw_series(DashedLineSeries::new(
                pts.iter().map(|r| (x_of(r), r.paper_distance)),
                DASH.0,
                DASH.1,
                c.stroke_width(LINE_WIDTH),
            ))
            .map_err(draw_err)?;
        chart
            .draw_series(LineSeries::new(
                pts.iter().map(|r| (x_of(r), r.exact_distance)),
                c.stroke_width(LINE_WIDTH),
            ))
            .map_err(draw_err)?
            .label(label(pts[0]))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], c.stroke_width(3)));
    }
    // Style key, in black.
    let black = RGBColor(0x30, 0x30, 0x30);
    chart
        .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())
        .map_err(draw_err)?
        .label("solid: exact straight-line minimum")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], black.stroke_width(2)));
    chart
        .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())
        .map_err(draw_err)?
        .label("dashed: paper bound (positive sense)")
        .legend(move |(x, y)| {
            EmptyElement::at((x, y))
                + PathElement::new(vec![(0, 0), (9, 0)], black.stroke_width(2))
                + PathElement::new(vec![(15, 0), (24, 0)], black.stroke_width(2))
        });
    chart
        .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())
        .map_err(draw_err)?
        .label("band: SOCP bracket (lower to upper)")
        .legend(move |(x, y)| {
            Rectangle::new(
                [(x, y - 5), (x + 24, y + 5)],
                black.mix(BAND_OPACITY).filled(),
            )
        });
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .label_font((FONT, TICK_SIZE))
        .background_style(WHITE.mix(0.9))
        .border_style(RGBColor(0xBB, 0xBB, 0xBB))
        .draw()
        .map_err(draw_err)?;
    Ok(())
}

/// A short number for labels: up to 4 significant digits, no trailing zeros.
pub fn fmt_short(x: f64) -> String {
    let s = format!("{:.4}", x);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s.is_empty() || s == "-" {
        "0".into()
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_numbers() {
        assert_eq!(fmt_short(0.25), "0.25");
        assert_eq!(fmt_short(1.0), "1");
        assert_eq!(fmt_short(0.123456), "0.1235");
    }
}
