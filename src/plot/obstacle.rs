//! The figure of `vigil table FILE --svg`: the escape distance among obstacles (solid, the
//! verified upper bound) and in free space (dashed) against the approach heading, one
//! colour per escape point.

use plotters::prelude::*;

use super::{axes_chart, colour, draw_err, legend_line, render_svg, series_labels};
use crate::error::Result;

/// One escape point's curves: its label and, per approach heading (degrees), the free-space
/// distance and L_obs's upper bound (`None` where there is none: the line breaks).
pub struct ObstacleSeries {
    /// Legend label.
    pub label: String,
    /// (heading in degrees, free-space L, L_obs upper).
    pub points: Vec<(f64, Option<f64>, Option<f64>)>,
}

/// Draws `series` under `title`.
///
/// # Errors
/// [`crate::Error::Render`] if plotters fails.
pub fn obstacle_chart(series: &[ObstacleSeries], title: &str) -> Result<String> {
    let xs = series.iter().flat_map(|s| s.points.iter().map(|p| p.0));
    let (x0, x1) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    let (x0, x1) = if x0 < x1 {
        (x0, x1)
    } else {
        (x0 - 1.0, x0 + 1.0)
    };
    let ys = series
        .iter()
        .flat_map(|s| s.points.iter().flat_map(|p| [p.1, p.2]))
        .flatten();
    let y1 = ys.fold(0.0f64, f64::max).max(1e-9) * 1.1;
    render_svg(|root| {
        let mut chart = axes_chart(
            root,
            title,
            (x0, x1),
            (0.0, y1),
            ("approach heading (°)", "escape distance"),
        )?;
        for (i, s) in series.iter().enumerate() {
            let c = colour(i);
            for (j, run) in runs(&s.points, |p| p.2).into_iter().enumerate() {
                let a = chart
                    .draw_series(LineSeries::new(run, c.stroke_width(2)))
                    .map_err(draw_err)?;
                if j == 0 {
                    a.label(format!("{}: among obstacles (upper)", s.label))
                        .legend(legend_line(c));
                }
            }
            for (j, run) in runs(&s.points, |p| p.1).into_iter().enumerate() {
                let (on, off) = (super::DASH.0, super::DASH.1);
                let a = chart
                    .draw_series(DashedLineSeries::new(run, on, off, c.stroke_width(1)))
                    .map_err(draw_err)?;
                if j == 0 {
                    a.label(format!("{}: free space", s.label))
                        .legend(dashed_key!(c, 1));
                }
            }
        }
        series_labels(&mut chart, SeriesLabelPosition::UpperRight)
    })
}

/// The maximal runs of consecutive points where `f` has a value.
fn runs(
    points: &[(f64, Option<f64>, Option<f64>)],
    f: impl Fn(&(f64, Option<f64>, Option<f64>)) -> Option<f64>,
) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    for p in points {
        match f(p) {
            Some(y) => out
                .last_mut()
                .unwrap_or_else(|| unreachable!())
                .push((p.0, y)),
            None => out.push(Vec::new()),
        }
    }
    out.retain(|r| !r.is_empty());
    out
}
