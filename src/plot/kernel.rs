//! The figure of `vigil plot kernel`: a room's surveillance kernel on two map panels, one
//! above the other. The upper panel colours every target position of the kernel's lattice
//! by the fraction of its rod angles that are kept (viridis, 0 to 1) and outlines the
//! decomposition's regions that have eliminated (escapable) cells; the lower panel is one
//! φ-slice: the target positions kept at one rod angle, those where the rod is free but the
//! observer loses, and those where the rod is not free ([`KernelSlice::Kept`]), or the
//! time to loss T at that rod angle ([`KernelSlice::TimeToLoss`]). Both panels have the same frame and
//! layout, so a target position sits at the same place in both. Same canvas, fonts, palette
//! and map layout as the other maps.

use std::collections::BTreeSet;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::decomposition::LOST;
use super::map::{draw_workspace, extent, map_chart, workspace_vertices, Frame, MapChart};
use super::{draw_err, series_labels, viridis, FIGURE_SIZE, FONT, KEY_BLACK};
use crate::decomposition::{Decomposition, SampleGrid};
use crate::error::Result;
use crate::game::Surveillance;
use crate::geometry::Environment;
use crate::plane::Vec2;

/// Canvas of the kernel figure: two 960 × 600 map panels, one above the other.
pub const KERNEL_FIGURE_SIZE: (u32, u32) = (FIGURE_SIZE.0, 2 * FIGURE_SIZE.1);
/// The kept fractions keyed in the upper panel's legend.
pub const FRACTION_KEYS: [f64; 5] = [0.0, 0.25, 0.5, 0.75, 1.0];
/// Outline of the regions with eliminated cells (vermillion, as lost regions elsewhere).
pub const ELIMINATED_OUTLINE: RGBColor = LOST;
/// Fill of the slice's kept target positions (sky blue), of its lost ones (vermillion) and
/// of the positions where the rod is not free at the slice's angle (pale grey).
pub const SLICE_KEPT: RGBColor = RGBColor(0x56, 0xB4, 0xE9);
/// Fill of the slice's lost target positions (rod free, the observer loses).
pub const SLICE_LOST: RGBColor = LOST;
/// Fill of the slice's target positions where the rod is not free.
pub const SLICE_BLOCKED: RGBColor = RGBColor(0xEE, 0xEE, 0xEE);

/// The times to loss keyed in the lower panel's legend, as fractions of T_max.
pub const TIME_KEYS: [f64; 5] = [0.0, 0.25, 0.5, 0.75, 1.0];

/// What the kernel figure's lower panel shows at its rod angle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum KernelSlice {
    /// Kept (V > τ), lost (rod free, V ≤ τ) and blocked target positions.
    #[default]
    Kept,
    /// The time to loss T ([`Surveillance::time_to_loss`]) in viridis from 0 to T_max
    /// ([`Surveillance::never_lost`]: not lost within the horizon); blocked positions grey.
    TimeToLoss,
}

/// The titles of the kernel figure's two panels (upper, lower).
#[derive(Debug, Clone, Copy)]
pub struct KernelTitles<'a> {
    /// The upper panel's (fraction of rod angles kept).
    pub fraction: &'a str,
    /// The lower panel's (the φ-slice).
    pub slice: &'a str,
}

/// The kernel figure of `kernel` over `env`: per lattice column (a square of one cell
/// centred on it) the fraction of its φ nodes with V > τ in viridis, the regions of `d`
/// with an eliminated cell outlined along their samples' edges and labelled `Rk (n✕)`;
/// below, the slice at the φ node nearest `phi`: kept (V > τ), lost (c > 0, V ≤ τ) and
/// blocked (c = 0) columns, or with [`KernelSlice::TimeToLoss`] each free column's time to
/// loss T in viridis over [0, T_max] and the blocked ones grey. Columns that are not target
/// positions are left blank.
///
/// # Errors
/// [`crate::Error::Render`] if plotters fails.
pub fn kernel_chart(
    env: &Environment,
    kernel: &Surveillance,
    d: &Decomposition,
    phi: f64,
    shows: KernelSlice,
    titles: KernelTitles,
) -> Result<String> {
    let frame = kernel_frame(env, kernel);
    let fractions = kernel.kept_angles();
    let clearance = kernel.slice_clearance(phi);
    let (tau, t_max) = (kernel.threshold(), kernel.never_lost());
    let slice: Vec<f64> = match shows {
        KernelSlice::Kept => kernel
            .slice(phi)
            .iter()
            .zip(&clearance)
            .map(|(&v, &c)| slice_state(v, c, tau))
            .collect(),
        KernelSlice::TimeToLoss => kernel
            .slice_time_to_loss(phi)
            .iter()
            .zip(&clearance)
            .map(|(&t, &c)| time_state(t, c))
            .collect(),
    };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, KERNEL_FIGURE_SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let (top, bottom) = root.split_vertically(FIGURE_SIZE.1);
        {
            let (mut chart, legend, _) =
                map_chart(&top, frame, FRACTION_KEYS.len() + 1, titles.fraction)?;
            draw_columns(&mut chart, kernel, &fractions, |f| viridis(f, 0.0, 1.0))?;
            draw_workspace(&mut chart, env)?;
            draw_eliminated(&mut chart, d)?;
            draw_fraction_keys(&mut chart)?;
            series_labels(&mut chart, legend)?;
        }
        {
            let keys = match shows {
                KernelSlice::Kept => 3,
                KernelSlice::TimeToLoss => TIME_KEYS.len() + 1,
            };
            let (mut chart, legend, _) = map_chart(&bottom, frame, keys, titles.slice)?;
            match shows {
                KernelSlice::Kept => draw_columns(&mut chart, kernel, &slice, slice_colour)?,
                KernelSlice::TimeToLoss => {
                    draw_columns(&mut chart, kernel, &slice, |t| time_colour(t, t_max))?
                }
            }
            draw_workspace(&mut chart, env)?;
            match shows {
                KernelSlice::Kept => draw_slice_keys(&mut chart)?,
                KernelSlice::TimeToLoss => draw_time_keys(&mut chart, t_max)?,
            }
            series_labels(&mut chart, legend)?;
        }
        root.present().map_err(draw_err)?;
    }
    Ok(svg)
}

/// The box both panels show: the lattice's columns (half a cell beyond the outer nodes)
/// and the workspace.
fn kernel_frame(env: &Environment, kernel: &Surveillance) -> Frame {
    let r = kernel.resolution();
    let h = r.cell;
    let lo = Vec2::new(r.origin[0] - 0.5 * h, r.origin[1] - 0.5 * h);
    let hi = lo + Vec2::new(r.nx as f64 * h, r.ny as f64 * h);
    extent([lo, hi].into_iter().chain(workspace_vertices(env))).unwrap_or((lo, hi))
}

/// A slice column's state: 1 kept (V > τ), 0.5 lost (rod free, V ≤ τ), 0 rod not free,
/// NaN not a target position.
fn slice_state(v: f64, c: f64, tau: f64) -> f64 {
    if v.is_nan() || c.is_nan() {
        f64::NAN
    } else if v > tau {
        1.0
    } else if c > 0.0 {
        0.5
    } else {
        0.0
    }
}

/// The fill of a slice state of [`slice_state`].
fn slice_colour(s: f64) -> RGBColor {
    if s >= 1.0 {
        SLICE_KEPT
    } else if s > 0.0 {
        SLICE_LOST
    } else {
        SLICE_BLOCKED
    }
}

/// A time-slice column's state: its time to loss T where the rod is free (c > 0), −1 where
/// it is not, NaN not a target position.
fn time_state(t: f64, c: f64) -> f64 {
    if t.is_nan() || c.is_nan() {
        f64::NAN
    } else if c > 0.0 {
        t.max(0.0)
    } else {
        -1.0
    }
}

/// The fill of a time state of [`time_state`]: viridis of T over [0, `t_max`], grey where
/// the rod is not free.
fn time_colour(t: f64, t_max: f64) -> RGBColor {
    if t < 0.0 {
        SLICE_BLOCKED
    } else {
        viridis(t, 0.0, t_max)
    }
}

/// Every lattice column with a value in `per_column` (laid out as
/// [`Surveillance::kept_angles`]; NaN is left blank) as a square of one cell centred on its
/// node, filled by `fill` of the value; runs of equal value along a row are one rectangle.
fn draw_columns(
    chart: &mut MapChart,
    kernel: &Surveillance,
    per_column: &[f64],
    fill: impl Fn(f64) -> RGBColor,
) -> Result<()> {
    let r = kernel.resolution();
    let h = r.cell;
    let mut rects = Vec::new();
    for iy in 0..r.ny {
        let row = &per_column[iy * r.nx..(iy + 1) * r.nx];
        // Both edges from the row's index, so that neighbouring rows share theirs exactly.
        let (ya, yb) = (
            r.origin[1] + (iy as f64 - 0.5) * h,
            r.origin[1] + (iy as f64 + 0.5) * h,
        );
        let mut ix = 0;
        while ix < r.nx {
            let v = row[ix];
            if v.is_nan() {
                ix += 1;
                continue;
            }
            let start = ix;
            while ix < r.nx && row[ix] == v {
                ix += 1;
            }
            let xa = r.origin[0] + (start as f64 - 0.5) * h;
            let xb = r.origin[0] + (ix as f64 - 0.5) * h;
            let style = fill(v).filled();
            rects.push(Rectangle::new([(xa, ya), (xb, yb)], style));
        }
    }
    chart.draw_series(rects).map_err(draw_err)?;
    Ok(())
}

/// The regions of `d` with at least one eliminated cell.
pub fn eliminated_regions(d: &Decomposition) -> BTreeSet<usize> {
    d.cells
        .iter()
        .filter(|c| !c.alive)
        .map(|c| c.region)
        .collect()
}

/// The outline of the regions in `set` on the sample grid `g` (sample (i, j) covers
/// origin + [i, i+1]·hx × [j, j+1]·hy, as the environment map draws it): every edge between
/// two samples of different regions, or a sample and the grid's edge or forbidden space,
/// where one side is in `set`; edges along a line are joined.
fn outline(g: &SampleGrid, set: &BTreeSet<usize>) -> Vec<[(f64, f64); 2]> {
    let (nx, ny) = g.size;
    let (hx, hy) = g.spacing;
    let at = |i: isize, j: isize| -> Option<u32> {
        if i < 0 || j < 0 || i >= nx as isize || j >= ny as isize {
            None
        } else {
            g.region[j as usize * nx + i as usize]
        }
    };
    let marked = |r: Option<u32>| r.is_some_and(|r| set.contains(&(r as usize)));
    let edge = |a: Option<u32>, b: Option<u32>| a != b && (marked(a) || marked(b));
    let mut out = Vec::new();
    // Horizontal edges at y = origin + j·hy, between rows j − 1 and j.
    for j in 0..=ny as isize {
        let y = g.origin.y + j as f64 * hy;
        let on = |i: isize| edge(at(i, j - 1), at(i, j));
        runs(nx, on, |a, b| {
            out.push([
                (g.origin.x + a as f64 * hx, y),
                (g.origin.x + b as f64 * hx, y),
            ])
        });
    }
    // Vertical edges at x = origin + i·hx, between columns i − 1 and i.
    for i in 0..=nx as isize {
        let x = g.origin.x + i as f64 * hx;
        let on = |j: isize| edge(at(i - 1, j), at(i, j));
        runs(ny, on, |a, b| {
            out.push([
                (x, g.origin.y + a as f64 * hy),
                (x, g.origin.y + b as f64 * hy),
            ])
        });
    }
    out
}

/// Calls `emit(a, b)` for every maximal run a..b of indices in 0..n where `on` holds.
fn runs(n: usize, on: impl Fn(isize) -> bool, mut emit: impl FnMut(usize, usize)) {
    let mut i = 0;
    while i < n {
        if !on(i as isize) {
            i += 1;
            continue;
        }
        let start = i;
        while i < n && on(i as isize) {
            i += 1;
        }
        emit(start, i);
    }
}

/// The regions with eliminated cells: outlined, labelled `Rk (n✕)` on a white box at their
/// most interior sample, with a legend entry.
fn draw_eliminated(chart: &mut MapChart, d: &Decomposition) -> Result<()> {
    let set = eliminated_regions(d);
    let style = ELIMINATED_OUTLINE.stroke_width(3);
    chart
        .draw_series(
            outline(&d.grid, &set)
                .into_iter()
                .map(|seg| PathElement::new(seg.to_vec(), style)),
        )
        .map_err(draw_err)?
        .label("region with eliminated cells (Rk: n cells)")
        .legend(move |(x, y)| {
            Rectangle::new(
                [(x, y - 5), (x + 24, y + 5)],
                ELIMINATED_OUTLINE.stroke_width(3),
            )
        });
    chart
        .draw_series(set.iter().map(|&r| {
            let region = &d.regions[r];
            let n = region.cells.iter().filter(|&&k| !d.cells[k].alive).count();
            let text = format!("R{r} ({n}✕)");
            let w = 7 * text.chars().count() as i32 + 6;
            let p = region.representative;
            EmptyElement::at((p.x, p.y))
                + Rectangle::new([(-w / 2, -9), (w / 2, 9)], WHITE.mix(0.85).filled())
                + Text::new(
                    text,
                    (0, 0),
                    (FONT, 12)
                        .into_font()
                        .color(&KEY_BLACK)
                        .pos(Pos::new(HPos::Center, VPos::Center)),
                )
        }))
        .map_err(draw_err)?;
    Ok(())
}

/// The upper panel's legend: a viridis swatch per key fraction.
fn draw_fraction_keys(chart: &mut MapChart) -> Result<()> {
    for f in FRACTION_KEYS {
        let c = viridis(f, 0.0, 1.0);
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(draw_err)?
            .label(format!("{:.0} % of rod angles kept", 100.0 * f))
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 24, y + 5)], c.filled()));
    }
    Ok(())
}

/// The lower panel's legend: kept, lost and blocked.
fn draw_slice_keys(chart: &mut MapChart) -> Result<()> {
    for (c, label) in [
        (SLICE_KEPT, "kept at this rod angle (V > τ)"),
        (SLICE_LOST, "rod free, observer loses (V ≤ τ)"),
        (SLICE_BLOCKED, "rod not free at this angle"),
    ] {
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(draw_err)?
            .label(label)
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 24, y + 5)], c.filled()));
    }
    Ok(())
}

/// The lower panel's legend for the time to loss: a viridis swatch per key time, and grey
/// for the rod not free.
fn draw_time_keys(chart: &mut MapChart, t_max: f64) -> Result<()> {
    for f in TIME_KEYS {
        let c = viridis(f * t_max, 0.0, t_max);
        let label = if f >= 1.0 {
            format!("T = {t_max:.3}: not lost within the horizon")
        } else {
            format!("time to loss T = {:.3}", f * t_max)
        };
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(draw_err)?
            .label(label)
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 24, y + 5)], c.filled()));
    }
    chart
        .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
        .map_err(draw_err)?
        .label("rod not free at this angle")
        .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 24, y + 5)], SLICE_BLOCKED.filled()));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outline_of_a_square_region_is_its_four_sides() {
        // 4 × 4 samples of spacing 1 from the origin; region 1 is the 2 × 2 block in the
        // middle, region 0 around it.
        let mut region = vec![Some(0u32); 16];
        for (i, j) in [(1, 1), (2, 1), (1, 2), (2, 2)] {
            region[j * 4 + i] = Some(1);
        }
        let g = SampleGrid {
            origin: Vec2::new(0.0, 0.0),
            spacing: (1.0, 1.0),
            size: (4, 4),
            region,
        };
        let mut segs = outline(&g, &BTreeSet::from([1]));
        segs.sort_by(|a, b| a.partial_cmp(b).unwrap());
        assert_eq!(
            segs,
            vec![
                [(1.0, 1.0), (1.0, 3.0)],
                [(1.0, 1.0), (3.0, 1.0)],
                [(1.0, 3.0), (3.0, 3.0)],
                [(3.0, 1.0), (3.0, 3.0)],
            ]
        );
        // Region 0 touches the grid's edge too: its outline adds the 4 outer sides.
        assert_eq!(outline(&g, &BTreeSet::from([0])).len(), 8);
        assert!(outline(&g, &BTreeSet::new()).is_empty());
    }

    #[test]
    fn time_states_colour_free_columns_by_their_time_and_blocked_ones_grey() {
        assert_eq!(time_state(2.5, 0.3), 2.5);
        assert_eq!(time_state(0.0, 0.0), -1.0);
        assert!(time_state(f64::NAN, f64::NAN).is_nan());
        assert_eq!(time_colour(-1.0, 10.0), SLICE_BLOCKED);
        assert_eq!(time_colour(0.0, 10.0), viridis(0.0, 0.0, 1.0));
        assert_eq!(time_colour(10.0, 10.0), viridis(1.0, 0.0, 1.0));
        assert_ne!(time_colour(5.0, 10.0), time_colour(10.0, 10.0));
    }

    #[test]
    fn slice_states_follow_value_and_clearance() {
        assert_eq!(slice_state(0.5, 0.6, 0.1), 1.0);
        assert_eq!(slice_state(0.05, 0.6, 0.1), 0.5);
        assert_eq!(slice_state(0.0, 0.0, 0.1), 0.0);
        assert!(slice_state(f64::NAN, f64::NAN, 0.1).is_nan());
    }
}
