//! `vigil plot table`: a heat map over (θ₀, θ₁) of a closed-form quantity.

use std::path::PathBuf;

use clap::ValueEnum;

use vigil::bounds::Kinematics;
use vigil::plot;
use vigil::table::{self, Quantity};

use super::super::args::{parse_finite, parse_sweep, NumberList, ObserverArgs};
use super::super::{write_figure, Failure};

/// What the colours of the heat map show (the command line's name for [`Quantity`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum QuantityArg {
    /// The exact straight-line escape distance.
    Distance,
    /// The paper's escape distance.
    Paper,
    /// exact / paper.
    Tightening,
    /// L* lower / paper (the bracket's lower end: where the paper's number is beaten).
    Unsafe,
}

impl QuantityArg {
    /// The library's quantity.
    fn quantity(self) -> Quantity {
        match self {
            QuantityArg::Distance => Quantity::Distance,
            QuantityArg::Paper => Quantity::Paper,
            QuantityArg::Tightening => Quantity::Tightening,
            QuantityArg::Unsafe => Quantity::Unsafe,
        }
    }

    /// Its name on the command line and in the default file name.
    fn name(self) -> &'static str {
        match self {
            QuantityArg::Distance => "distance",
            QuantityArg::Paper => "paper",
            QuantityArg::Tightening => "tightening",
            QuantityArg::Unsafe => "unsafe",
        }
    }

    /// The targets the quantity is about, for the figure's title.
    fn targets(self) -> &'static str {
        match self {
            QuantityArg::Unsafe => "any target path",
            _ => "target running straight",
        }
    }

    /// The start of the figure's title.
    fn title(self) -> &'static str {
        match self {
            QuantityArg::Distance => "Exact escape distance",
            QuantityArg::Paper => "Paper escape distance",
            QuantityArg::Tightening => "Tightening exact/paper",
            QuantityArg::Unsafe => "Where the paper is beaten: L* lower/paper",
        }
    }
}

/// Arguments of `vigil plot table`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Speed ratio Vt/Vo.
    #[arg(long, default_value_t = Args::default().ratio, value_parser = parse_finite, allow_hyphen_values = true)]
    pub ratio: f64,
    /// Observer speed and rod length.
    #[command(flatten)]
    pub observer: ObserverArgs,
    /// What the colours show.
    #[arg(long, value_enum, default_value_t = Args::default().quantity)]
    pub quantity: QuantityArg,
    /// θ₀ grid in degrees (evenly spaced).
    #[arg(long = "theta0-deg", default_value_t = Args::default().theta0_deg, value_parser = parse_sweep, allow_hyphen_values = true)]
    pub theta0_deg: NumberList,
    /// θ₁ grid in degrees (evenly spaced).
    #[arg(long = "theta1-deg", default_value_t = Args::default().theta1_deg, value_parser = parse_sweep, allow_hyphen_values = true)]
    pub theta1_deg: NumberList,
    /// Output SVG file (default plots/heatmap-QUANTITY.svg).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

impl Default for Args {
    /// The defaults of the command line.
    fn default() -> Self {
        Args {
            ratio: 0.75,
            observer: ObserverArgs::default(),
            quantity: QuantityArg::Tightening,
            theta0_deg: NumberList::range(-180.0, 180.0, 6.0),
            theta1_deg: NumberList::range(-180.0, 180.0, 6.0),
            out: None,
        }
    }
}

/// Runs `vigil plot table`.
///
/// # Errors
/// See [`Failure`].
pub fn run(a: &Args) -> Result<(), Failure> {
    let ObserverArgs { vo, lss } = a.observer;
    let k = Kinematics::from_ratio(a.ratio, vo, lss)?;
    let (t0, t1) = (a.theta0_deg.values(), a.theta1_deg.values());
    let quantity = a.quantity.quantity();
    let values = table::heat_map(&k, t0, t1, quantity)?;
    let title = format!(
        "{} — Vt/Vo = {}, Vo = {}, Lss = {}, {}",
        a.quantity.title(),
        plot::fmt_short(a.ratio),
        plot::fmt_short(vo),
        plot::fmt_short(lss),
        a.quantity.targets()
    );
    let svg = plot::heat_map_chart(
        t0,
        t1,
        &values,
        "initial relative angle θ₀ (degrees)",
        "final relative angle θ₁ (degrees)",
        quantity.label(),
        &title,
    )?;
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("plots/heatmap-{}.svg", a.quantity.name())));
    write_figure(&out, &svg)?;
    Ok(())
}
