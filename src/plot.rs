//! Figures (SVG, plotters) in one house style: an 960×600 canvas, sans-serif text, the
//! Okabe–Ito colour-blind-safe palette, the paper's bound dashed, the exact straight-line
//! minimum solid and the SOCP bracket as a shaded band, axis labels with units, titles that
//! name the problem and its parameters.
//!
//! Every chart renders to a string, so the same input gives the same bytes.

/// The legend key of a dashed line in colour `c` (stroke width 2, or `w`). Defined before
/// the chart modules so that every one of them can use it.
macro_rules! dashed_key {
    ($c:expr) => {
        dashed_key!($c, 2)
    };
    ($c:expr, $w:expr) => {{
        let c = $c;
        move |(x, y): (i32, i32)| {
            EmptyElement::at((x, y))
                + PathElement::new(vec![(0, 0), (9, 0)], c.stroke_width($w))
                + PathElement::new(vec![(15, 0), (24, 0)], c.stroke_width($w))
        }
    }};
}

mod decomposition;
mod engine;
mod game;
mod kernel;
mod map;
mod obstacle;

use plotters::coord::Shift;
use plotters::prelude::*;

pub use decomposition::{
    environment_chart, graph_chart, EnvironmentLayers, GRAPH_FIGURE_SIZE, LOST, LOST_OPACITY,
    MIN_BLOCK_PX, MIN_LABEL_AREA_PX, REGION_OPACITY, REGION_TINTS,
};
pub use engine::{convergence_chart, heat_map_chart, viridis, COLOUR_BAR_STEPS, COLOUR_BAR_WIDTH};
pub use game::game_compare_chart;
pub use kernel::{
    eliminated_regions, kernel_chart, KernelSlice, KernelTitles, ELIMINATED_OUTLINE, FRACTION_KEYS,
    KERNEL_FIGURE_SIZE, SLICE_BLOCKED, SLICE_KEPT, SLICE_LOST, TIME_KEYS,
};
pub use map::{
    diffdrive_run_chart, motion_colour, trajectory_chart, MAX_NUMBERED_ESCAPE_POINTS,
    MAX_TRAJECTORY_POINTS, OBSTACLE_FILL, OUTLINE, ROD_SNAPSHOTS,
};
pub use obstacle::{obstacle_chart, ObstacleSeries};
use plotters::coord::types::RangedCoordf64;

use crate::error::{Error, Parameter, Result};
use crate::nonholonomic::CornerAngles;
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

/// A plotters failure as [`Error::Render`], keeping plotters' error as the source.
pub(crate) fn draw_err<E: std::error::Error + Send + Sync + 'static>(
    e: DrawingAreaErrorKind<E>,
) -> Error {
    Error::Render {
        source: Box::new(e),
    }
}

/// Which angle a table varies along its rows, for the x axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Axis {
    Theta1,
    Theta0,
}

/// The chart of an escape-distance table: L against θ₁ (or θ₀ when θ₁ is fixed) for each
/// combination of the other parameters, with the paper's bound dashed, the exact minimum
/// solid and a shaded band: the bracket on L* (any target path) with its upper edge, the
/// safe number, drawn as a thin line, when the rows carry the L* columns, else the SOCP
/// bracket. `title` heads the figure.
///
/// # Errors
/// [`Error::InvalidParameter`] when there are no rows; [`Error::Render`] if
/// plotters fails.
pub fn table_chart(rows: &[Row], title: &str) -> Result<String> {
    if rows.is_empty() {
        return Err(Error::invalid(
            Parameter::Rows,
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
        .map(|r| {
            let lstar = r.lstar.map_or(0.0, |l| l.lstar_upper_distance);
            r.paper_distance.max(socp_top(r)).max(lstar)
        })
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

/// The top of a row's SOCP band: the upper end, or the exact straight-line distance (which
/// the true minimum equals, and every upper end lies above) when no schedule was found.
fn socp_top(r: &Row) -> f64 {
    r.socp_upper_distance.unwrap_or(r.exact_distance)
}

/// The bottom of a row's SOCP band: the certified lower end, or the exact straight-line
/// distance (which every lower end lies below) when the solver gave none.
fn socp_bottom(r: &Row) -> f64 {
    r.socp_lower_distance.unwrap_or(r.exact_distance)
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

    let lstar = series
        .iter()
        .all(|(_, pts)| pts.iter().all(|r| r.lstar.is_some()));
    // The band: the L* bracket when every row has it, else the SOCP bracket.
    let band_of = |r: &Row| match r.lstar {
        Some(l) if lstar => (l.lstar_lower_distance, l.lstar_upper_distance),
        _ => (socp_bottom(r), socp_top(r)),
    };
    for (i, (_, pts)) in series.iter().enumerate() {
        let c = colour(i);
        let band: Vec<(f64, f64)> = pts
            .iter()
            .map(|r| (x_of(r), band_of(r).1))
            .chain(pts.iter().rev().map(|r| (x_of(r), band_of(r).0)))
            .collect();
        chart
            .draw_series(std::iter::once(Polygon::new(
                band,
                c.mix(BAND_OPACITY).filled(),
            )))
            .map_err(draw_err)?;
        if lstar {
            // The safe number: the bracket's upper edge.
            chart
                .draw_series(LineSeries::new(
                    pts.iter().map(|r| (x_of(r), band_of(r).1)),
                    c.stroke_width(1),
                ))
                .map_err(draw_err)?;
        }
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
        .legend(dashed_key!(black));
    chart
        .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())
        .map_err(draw_err)?
        .label(if lstar {
            "band: L* bracket, any target path; its top edge is the safe number"
        } else {
            "band: SOCP bracket (lower to upper)"
        })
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

// ---------------------------------------------------------------------------------------
// Nonholonomic observer (`vigil diffdrive`): the control ellipse with its projections, the
// admissible wheel–rod angles, the corner rule and a simulated run. Same canvas, fonts,
// palette and line conventions as above; data lines solid, bounds and limits dashed.
// ---------------------------------------------------------------------------------------

/// Grey of obstacles (fill) and of construction lines.
pub const OBSTACLE_GREY: RGBColor = RGBColor(0xBB, 0xBB, 0xBB);
const KEY_BLACK: RGBColor = RGBColor(0x30, 0x30, 0x30);

fn legend_line(c: RGBColor) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> {
    move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], c.stroke_width(3))
}

fn dashed_segment<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    a: (f64, f64),
    b: (f64, f64),
    style: ShapeStyle,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    chart
        .draw_series(DashedLineSeries::new([a, b], DASH.0, DASH.1, style))
        .map_err(draw_err)?;
    Ok(())
}

fn series_labels<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    position: SeriesLabelPosition,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    chart
        .configure_series_labels()
        .position(position)
        .label_font((FONT, TICK_SIZE))
        .background_style(WHITE.mix(0.9))
        .border_style(OBSTACLE_GREY)
        .draw()
        .map_err(draw_err)
}

/// Top of an ellipse figure's y range, in units of its lower half-height: room for the
/// legend above the ellipse.
const LEGEND_HEADROOM: f64 = 1.5;

/// The control ellipse E(δ) in the (u1, u3) plane (seed 002, figures 2–4): the boundary
/// solid, its principal axes thin, the projections on the u1 axis (±α) and the u3 axis (±β)
/// as dashed tangent lines with the tangent points marked, and the projected intervals drawn
/// thick along the axes.
///
/// # Errors
/// [`Error::Verification`] if the ellipse's axes cannot be computed; [`Error::Render`] if
/// plotters fails.
pub fn ellipse_chart(ellipse: &crate::nonholonomic::ControlEllipse, title: &str) -> Result<String> {
    render_svg(|root| draw_ellipse(root, ellipse, title))
}

/// The tangent lines of the control ellipse's projections, dashed across the chart: u1 = ±α
/// (orange) and u3 = ±β (green), the chart spanning ±`xr` by −`yr`…`ytop`.
fn draw_projection_guides<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    (alpha, beta): (f64, f64),
    (xr, yr, ytop): (f64, f64, f64),
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    for sign in [1.0, -1.0] {
        let style = colour(1).stroke_width(LINE_WIDTH);
        dashed_segment(chart, (sign * alpha, -yr), (sign * alpha, ytop), style)?;
    }
    for sign in [1.0, -1.0] {
        let style = colour(2).stroke_width(LINE_WIDTH);
        dashed_segment(chart, (-xr, sign * beta), (xr, sign * beta), style)?;
    }
    Ok(())
}

fn draw_ellipse(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    ellipse: &crate::nonholonomic::ControlEllipse,
    title: &str,
) -> Result<()> {
    let b = ellipse.bounds();
    let axes = ellipse.axes()?;
    let boundary = ellipse.boundary(360)?;
    let tangent = ellipse.tangent_points();
    let (xr, yr) = (b.alpha * 1.25, b.beta * 1.25);
    // Room above the ellipse for the legend.
    let ytop = yr * LEGEND_HEADROOM;
    {
        let mut chart = axes_chart(
            root,
            title,
            (-xr, xr),
            (-yr, ytop),
            (
                "linear speed u1 (length / time)",
                "rod rate u3 (rad / time)",
            ),
        )?;
        let grey = OBSTACLE_GREY.stroke_width(1);
        chart
            .draw_series(LineSeries::new([(-xr, 0.0), (xr, 0.0)], grey))
            .map_err(draw_err)?;
        chart
            .draw_series(LineSeries::new([(0.0, -yr), (0.0, ytop)], grey))
            .map_err(draw_err)?;
        let blue = colour(0);
        chart
            .draw_series(std::iter::once(Polygon::new(
                boundary.iter().map(|p| (p.x, p.y)).collect::<Vec<_>>(),
                blue.mix(BAND_OPACITY).filled(),
            )))
            .map_err(draw_err)?;
        chart
            .draw_series(LineSeries::new(
                boundary.iter().map(|p| (p.x, p.y)),
                blue.stroke_width(LINE_WIDTH),
            ))
            .map_err(draw_err)?
            .label(format!(
                "E(δ): controls needed by target velocities |v| ≤ Vt (δ = {}°)",
                fmt_short(b.relative.to_degrees())
            ))
            .legend(legend_line(blue));
        for a in &axes {
            let d = a.direction * a.semi_length;
            chart
                .draw_series(LineSeries::new(
                    [(-d.x, -d.y), (d.x, d.y)],
                    blue.stroke_width(1),
                ))
                .map_err(draw_err)?;
        }
        let (orange, green) = (colour(1), colour(2));
        draw_projection_guides(&mut chart, (b.alpha, b.beta), (xr, yr, ytop))?;
        chart
            .draw_series(LineSeries::new(
                [(-b.alpha, 0.0), (b.alpha, 0.0)],
                orange.stroke_width(5),
            ))
            .map_err(draw_err)?
            .label(format!("projection on u1: ±α = ±{}", fmt_short(b.alpha)))
            .legend(dashed_key!(orange));
        chart
            .draw_series(LineSeries::new(
                [(0.0, -b.beta), (0.0, b.beta)],
                green.stroke_width(5),
            ))
            .map_err(draw_err)?
            .label(format!("projection on u3: ±β = ±{}", fmt_short(b.beta)))
            .legend(dashed_key!(green));
        chart
            .draw_series(
                [(tangent[0], orange), (tangent[1], green)]
                    .into_iter()
                    .flat_map(|(t, c)| {
                        [(t.x, t.y), (-t.x, -t.y)].map(|p| Circle::new(p, 5, c.filled()))
                    }),
            )
            .map_err(draw_err)?;
        series_labels(&mut chart, SeriesLabelPosition::UpperLeft)?;
        Ok(())
    }
}

/// α/u1* and β/u2* against the relative angle δ = θ_w − φ over [−180°, 180°], with the
/// admissible intervals (both ratios ≤ 1, seed 002 figure 7) shaded and the limit 1 dashed.
///
/// # Errors
/// [`Error::Render`] if plotters fails.
pub fn admissible_chart(
    drive: &crate::nonholonomic::DiffDrive,
    limits: &crate::nonholonomic::Limits,
    title: &str,
) -> Result<String> {
    render_svg(|root| draw_admissible(root, drive, limits, title))
}

/// Top of the admissible-angle chart's y range (the required fraction of a limit).
const ADMISSIBLE_YMAX: f64 = 3.0;

/// A required fraction f(α) of a limit against the relative angle δ ∈ [−180°, 180°] in
/// steps of 0.1°, split where it leaves the chart (it blows up at ±90°), each piece ending
/// on the top edge.
fn ratio_curve(
    drive: &crate::nonholonomic::DiffDrive,
    f: &dyn Fn(f64) -> f64,
) -> Vec<Vec<(f64, f64)>> {
    let ymax = ADMISSIBLE_YMAX;
    let mut parts: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    let mut above = false;
    for k in 0..=3600 {
        let d = -180.0 + 0.1 * k as f64;
        let v = drive.bounds(d.to_radians()).map(|b| f(b.alpha)).ok();
        match v {
            Some(v) if v <= ymax => {
                if let Some(part) = parts.last_mut() {
                    if above {
                        part.push((d, ymax));
                    }
                    part.push((d, v));
                }
                above = false;
            }
            _ => {
                if !above {
                    if let Some(part) = parts.last_mut() {
                        part.push((d, ymax));
                    }
                    parts.push(Vec::new());
                }
                above = true;
            }
        }
    }
    parts.retain(|p| p.len() > 1);
    parts
}

/// The admissible intervals of the relative angle as green bands (the one around 180°
/// wraps: it is drawn as [start, 180] and [−180, end − 360]), keyed once.
fn draw_admissible_bands<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    drive: &crate::nonholonomic::DiffDrive,
    limits: &crate::nonholonomic::Limits,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let crate::nonholonomic::Admissible::Intervals {
        intervals,
        half_width,
        ..
    } = drive.admissible(limits)
    else {
        return Ok(());
    };
    let green = colour(2);
    let mut label = Some(format!(
        "admissible: |θ_w − φ| ≤ {}° or |θ_w − φ − 180°| ≤ {}°",
        fmt_short(half_width.to_degrees()),
        fmt_short(half_width.to_degrees())
    ));
    for iv in intervals {
        let (a, b) = (iv.start.to_degrees(), iv.end.to_degrees());
        let pieces: Vec<(f64, f64)> = if b > 180.0 {
            vec![(a, 180.0), (-180.0, b - 360.0)]
        } else {
            vec![(a, b)]
        };
        for (a, b) in pieces {
            let s = chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(a, 0.0), (b, ADMISSIBLE_YMAX)],
                    green.mix(BAND_OPACITY).filled(),
                )))
                .map_err(draw_err)?;
            if let Some(text) = label.take() {
                s.label(text).legend(move |(x, y)| {
                    Rectangle::new(
                        [(x, y - 5), (x + 24, y + 5)],
                        green.mix(BAND_OPACITY).filled(),
                    )
                });
            }
        }
    }
    Ok(())
}

/// Draws [`admissible_chart`] on `root`.
fn draw_admissible(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    drive: &crate::nonholonomic::DiffDrive,
    limits: &crate::nonholonomic::Limits,
    title: &str,
) -> Result<()> {
    let ymax = ADMISSIBLE_YMAX;
    // Room below the curves (which never drop under 1/2) for the legend.
    let ymin = -0.85;
    let (u1, u2, l) = (limits.u1_max, limits.u2_max, drive.lss());
    let alpha_ratio = ratio_curve(drive, &|alpha| alpha / u1);
    let beta_ratio = ratio_curve(drive, &|alpha| alpha / (l * u2));
    {
        let mut chart = axes_chart(
            root,
            title,
            (-180.0, 180.0),
            (ymin, ymax),
            (
                "relative angle θ_w − φ (degrees)",
                "required fraction of the limit",
            ),
        )?;
        draw_admissible_bands(&mut chart, drive, limits)?;
        for (parts, c, text) in [
            (
                &alpha_ratio,
                colour(0),
                format!("α / u1* (u1* = {})", fmt_short(u1)),
            ),
            (
                &beta_ratio,
                colour(3),
                format!("β / u2* (u2* = {}, l = {})", fmt_short(u2), fmt_short(l)),
            ),
        ] {
            for (i, part) in parts.iter().enumerate() {
                let s = chart
                    .draw_series(LineSeries::new(
                        part.iter().copied(),
                        c.stroke_width(LINE_WIDTH),
                    ))
                    .map_err(draw_err)?;
                if i == 0 {
                    s.label(text.clone()).legend(legend_line(c));
                }
            }
        }
        dashed_segment(
            &mut chart,
            (-180.0, 1.0),
            (180.0, 1.0),
            KEY_BLACK.stroke_width(LINE_WIDTH),
        )?;
        for x in [-90.0, 90.0] {
            chart
                .draw_series(LineSeries::new(
                    [(x, 0.0), (x, ymax)],
                    OBSTACLE_GREY.stroke_width(1),
                ))
                .map_err(draw_err)?;
        }
        chart
            .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())
            .map_err(draw_err)?
            .label("dashed: the limit (ratio 1); grey: wheels perpendicular to the rod")
            .legend(dashed_key!(KEY_BLACK));
        series_labels(&mut chart, SeriesLabelPosition::LowerMiddle)?;
        Ok(())
    }
}

/// Height of the combined differential-drive figure: the control ellipse above the
/// admissible angles, each on a house-size panel.
pub const DIFFDRIVE_FIGURE_SIZE: (u32, u32) = (FIGURE_SIZE.0, 2 * FIGURE_SIZE.1);

/// The differential-drive observer on one page: the control ellipse E(δ) with its
/// projections α and β at one relative angle (top, as [`ellipse_chart`]) and α/u1*, β/u2*
/// against δ with the admissible intervals (bottom, as [`admissible_chart`]).
///
/// # Errors
/// As [`ellipse_chart`] and [`admissible_chart`].
pub fn diffdrive_chart(
    ellipse: &crate::nonholonomic::ControlEllipse,
    drive: &crate::nonholonomic::DiffDrive,
    limits: &crate::nonholonomic::Limits,
    titles: (&str, &str),
) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, DIFFDRIVE_FIGURE_SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let (top, bottom) = root.split_vertically(FIGURE_SIZE.1);
        draw_ellipse(&top, ellipse, titles.0)?;
        draw_admissible(&bottom, drive, limits, titles.1)?;
        root.present().map_err(draw_err)?;
    }
    Ok(svg)
}

/// Data ranges that contain `points` with a margin and have the plotting area's aspect
/// ratio, so that lengths and angles in the plane are drawn true.
fn equal_aspect(points: impl Iterator<Item = (f64, f64)>, aspect: f64) -> ((f64, f64), (f64, f64)) {
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for (x, y) in points {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !(x0.is_finite() && y0.is_finite()) {
        return ((-1.0, 1.0), (-1.0, 1.0));
    }
    let (mut w, mut h) = ((x1 - x0).max(1e-9) * 1.1, (y1 - y0).max(1e-9) * 1.1);
    if w / h < aspect {
        w = h * aspect;
    } else {
        h = w / aspect;
    }
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    ((cx - 0.5 * w, cx + 0.5 * w), (cy - 0.5 * h, cy + 0.5 * h))
}

/// Plotting area of a plane figure (px): the canvas minus the margins (16 each side), the
/// y label area (70), the x label area (48) and the caption (40), as [`axes_chart`] lays it
/// out.
const PLOT_AREA: (f64, f64) = (960.0 - 32.0 - 70.0, 600.0 - 32.0 - 48.0 - 40.0);

/// Width / height of the plotting area of a plane figure.
const PLANE_ASPECT: f64 = PLOT_AREA.0 / PLOT_AREA.1;

fn plane_chart<'a, 'b>(
    root: &'a DrawingArea<SVGBackend<'b>, Shift>,
    title: &str,
    (x, y): ((f64, f64), (f64, f64)),
) -> Result<ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>> {
    axes_chart(root, title, x, y, ("x (length units)", "y (length units)"))
}

/// Renders a figure on a fresh white canvas to an SVG string.
fn render_svg(
    draw: impl for<'b> FnOnce(&DrawingArea<SVGBackend<'b>, Shift>) -> Result<()>,
) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, FIGURE_SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        draw(&root)?;
        root.present().map_err(draw_err)?;
    }
    Ok(svg)
}

/// A titled Cartesian chart over `x` × `y` with the house mesh and axis descriptions.
fn axes_chart<'a, 'b>(
    root: &'a DrawingArea<SVGBackend<'b>, Shift>,
    title: &str,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    (x_desc, y_desc): (&str, &str),
) -> Result<ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>> {
    let mut chart = ChartBuilder::on(root)
        .caption(title, (FONT, TITLE_SIZE))
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(draw_err)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_label_formatter(&|x| fmt_short(*x))
        .y_label_formatter(&|y| fmt_short(*y))
        .axis_desc_style((FONT, LABEL_SIZE))
        .label_style((FONT, TICK_SIZE))
        .light_line_style(RGBColor(0xEE, 0xEE, 0xEE))
        .draw()
        .map_err(draw_err)?;
    Ok(chart)
}

/// The corner rule's geometry (seed 002, figure 6), drawn from the four angles: the obstacle
/// corner with internal angle p, the target's straight approach at q to the edge, the rod at
/// γ_i and at γ_f (observer → target at those angles to the velocity), the perpendicular to
/// the velocity dashed, and the verdict in the title.
///
/// # Errors
/// [`Error::Render`] if plotters fails.
pub fn corner_chart(angles: &crate::nonholonomic::CornerAngles, title: &str) -> Result<String> {
    use crate::plane::{unit, Vec2};
    use std::f64::consts::{FRAC_PI_2, PI};
    let CornerAngles {
        p,
        q,
        gamma_i,
        gamma_f,
    } = *angles;
    // Corner at the origin, first edge along −x, obstacle clockwise below it.
    let wedge = [Vec2::zeros(), unit(PI) * 4.0, unit(PI + p) * 4.0];
    let heading = -q;
    let target = unit(PI - q) * 1.6;
    let start = unit(PI - q) * 3.6;
    // Observer on the free side: O = T − l·u(h − γ).
    let rod_end = |g: f64| target - unit(heading - g);
    let (oi, of) = (rod_end(gamma_i), rod_end(gamma_f));
    let perp = unit(heading + FRAC_PI_2) * 0.7;
    let pts: Vec<(f64, f64)> = wedge
        .iter()
        .chain([start, target, oi, of, target + perp, target - perp].iter())
        .map(|v| (v.x, v.y))
        .chain([(1.0, 0.5)])
        .collect();
    let ranges = equal_aspect(pts.into_iter(), PLANE_ASPECT);
    render_svg(|root| {
        let mut chart = plane_chart(root, title, ranges)?;
        chart
            .draw_series(std::iter::once(Polygon::new(
                wedge.iter().map(|v| (v.x, v.y)).collect::<Vec<_>>(),
                OBSTACLE_GREY.filled(),
            )))
            .map_err(draw_err)?
            .label(format!(
                "obstacle, internal angle p = {}°",
                fmt_short(p.to_degrees())
            ))
            .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 24, y + 5)], OBSTACLE_GREY.filled()));
        let black = KEY_BLACK;
        chart
            .draw_series(LineSeries::new(
                [(start.x, start.y), (0.0, 0.0)],
                black.stroke_width(LINE_WIDTH),
            ))
            .map_err(draw_err)?
            .label(format!(
                "target's straight approach, q = {}° to the edge",
                fmt_short(q.to_degrees())
            ))
            .legend(legend_line(black));
        dashed_segment(
            &mut chart,
            ((target - perp).x, (target - perp).y),
            ((target + perp).x, (target + perp).y),
            OBSTACLE_GREY.stroke_width(LINE_WIDTH),
        )?;
        for (o, g, c, name) in [
            (oi, gamma_i, colour(0), "initial"),
            (of, gamma_f, colour(3), "final"),
        ] {
            chart
                .draw_series(LineSeries::new(
                    [(target.x, target.y), (o.x, o.y)],
                    c.stroke_width(3),
                ))
                .map_err(draw_err)?
                .label(format!("{name} rod, γ = {}°", fmt_short(g.to_degrees())))
                .legend(legend_line(c));
            chart
                .draw_series(std::iter::once(Circle::new((o.x, o.y), 6, c.filled())))
                .map_err(draw_err)?;
        }
        chart
            .draw_series(std::iter::once(Circle::new(
                (target.x, target.y),
                6,
                black.filled(),
            )))
            .map_err(draw_err)?;
        chart
            .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())
            .map_err(draw_err)?
            .label("dashed: perpendicular to the target's velocity (γ = 90°)")
            .legend(dashed_key!(OBSTACLE_GREY));
        series_labels(&mut chart, SeriesLabelPosition::LowerRight)?;
        Ok(())
    })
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
