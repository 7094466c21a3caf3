//! The escape-distance engine's outputs: the sweep of `vigil table` ([`Table`]) and the
//! single requirement of `vigil bound` ([`Bound`]).

use std::io::{self, Write};

use serde::Serialize;

use super::{human, optional, shown, write_csv, write_json, write_text, Column, Report};
use crate::bounds::Rotation;
use crate::plane::Sense;
use crate::socp::ScheduleNode;
use crate::table::{tightening, Evaluation, Row, RowInput};

/// The CSV columns of an escape-distance table: the fields of [`Row`], in order, which are
/// also the keys of its JSON rows.
pub const TABLE_CSV: &[Column<Row>] = &[
    Column::new("vt", |r| r.vt.to_string()),
    Column::new("vo", |r| r.vo.to_string()),
    Column::new("lss", |r| r.lss.to_string()),
    Column::degrees("theta0", |r| r.theta0_deg.to_string()),
    Column::degrees("theta1", |r| r.theta1_deg.to_string()),
    Column::new("paper_distance", |r| r.paper_distance.to_string()),
    Column::new("exact_distance", |r| r.exact_distance.to_string()),
    Column::new("exact_sense", |r| r.exact_sense.to_string()),
    Column::new("socp_lower_distance", |r| optional(r.socp_lower_distance)),
    Column::new("socp_upper_distance", |r| optional(r.socp_upper_distance)),
    Column::new("tightening", |r| r.tightening.to_string()),
];

/// The text columns of an escape-distance table: the CSV's, with distances to six
/// significant digits.
pub const TABLE_TEXT: &[Column<Row>] = &[
    Column::new("Vt", |r| shown(r.vt)),
    Column::new("Vo", |r| shown(r.vo)),
    Column::new("Lss", |r| shown(r.lss)),
    Column::degrees("θ₀", |r| shown(r.theta0_deg)),
    Column::degrees("θ₁", |r| shown(r.theta1_deg)),
    Column::new("L paper", |r| human(r.paper_distance)),
    Column::new("L exact", |r| human(r.exact_distance)),
    Column::new("sense", |r| r.exact_sense.to_string()),
    Column::new("L socp low", |r| {
        r.socp_lower_distance.map_or(NONE.into(), human)
    }),
    Column::new("L socp up", |r| {
        r.socp_upper_distance.map_or(NONE.into(), human)
    }),
    Column::new("exact/paper", |r| format!("{:.4}", r.tightening)),
];

/// The CSV columns of the bracket on L*, after [`TABLE_CSV`] when a table has them: the
/// fields of [`LStarColumns`](crate::table::LStarColumns), also the keys of its JSON rows.
pub const LSTAR_CSV: &[Column<Row>] = &[
    Column::new("lstar_lower_distance", |r| {
        optional(r.lstar.map(|l| l.lstar_lower_distance))
    }),
    Column::new("lstar_upper_distance", |r| {
        optional(r.lstar.map(|l| l.lstar_upper_distance))
    }),
    Column::new("lstar_upper_sense", |r| {
        optional(r.lstar.map(|l| l.lstar_upper_sense))
    }),
    Column::new("paper_unsafe", |r| {
        optional(r.lstar.map(|l| l.paper_unsafe))
    }),
];

/// The text columns of the bracket on L*, after [`TABLE_TEXT`].
pub const LSTAR_TEXT: &[Column<Row>] = &[
    Column::new("L* low", |r| {
        r.lstar
            .map_or(String::new(), |l| human(l.lstar_lower_distance))
    }),
    Column::new("L* up", |r| {
        r.lstar
            .map_or(String::new(), |l| human(l.lstar_upper_distance))
    }),
    Column::new("L* sense", |r| {
        optional(r.lstar.map(|l| l.lstar_upper_sense))
    }),
    Column::new("paper unsafe", |r| {
        r.lstar.map_or(String::new(), |l| {
            if l.paper_unsafe { "yes" } else { "no" }.into()
        })
    }),
];

/// The output of `vigil table`: the rows of a sweep. JSON is the array of rows. The L*
/// columns follow when the rows carry them (all rows of a sweep do, or none).
#[derive(Debug, Clone, Copy)]
pub struct Table<'a>(pub &'a [Row]);

impl Table<'_> {
    /// `base`, followed by `lstar` when the rows carry the L* columns.
    fn columns(&self, base: &[Column<Row>], lstar: &[Column<Row>]) -> Vec<Column<Row>> {
        if self.0.first().is_some_and(|r| r.lstar.is_some()) {
            [base, lstar].concat()
        } else {
            base.to_vec()
        }
    }
}

impl Report for Table<'_> {
    fn text(&self, out: &mut dyn Write) -> io::Result<()> {
        write_text(out, &self.columns(TABLE_TEXT, LSTAR_TEXT), self.0)?;
        // Each reason for a "none" once, in the order met.
        let mut reasons: Vec<&str> = Vec::new();
        for r in self.0 {
            for reason in [r.socp_lower_reason, r.socp_upper_reason]
                .into_iter()
                .flatten()
            {
                if !reasons.contains(&reason) {
                    reasons.push(reason);
                }
            }
        }
        for reason in reasons {
            writeln!(out, "{NONE}: {reason}")?;
        }
        if self.0.first().is_some_and(|r| r.lstar.is_some()) {
            writeln!(
                out,
                "L exact assumes a target running straight; against every target path L* lies in [L* low, L* up]: start turning at L* up (guaranteed by the maximal-rate observer in L* sense)."
            )?;
        }
        Ok(())
    }

    fn csv(&self, out: &mut dyn Write) -> io::Result<()> {
        write_csv(out, &self.columns(TABLE_CSV, LSTAR_CSV), self.0)
    }

    fn json(&self, out: &mut dyn Write) -> io::Result<()> {
        write_json(out, &self.0)
    }
}

/// The CSV columns of `vigil bound`: the input, both closed forms, the SOCP bracket and
/// exact/paper.
pub const BOUND_CSV: &[Column<Evaluation>] = &[
    Column::new("vt", |e| e.input.vt.to_string()),
    Column::new("vo", |e| e.input.vo.to_string()),
    Column::new("lss", |e| e.input.lss.to_string()),
    Column::degrees("theta0", |e| e.input.theta0_deg.to_string()),
    Column::degrees("theta1", |e| e.input.theta1_deg.to_string()),
    Column::new("paper_time", |e| e.paper.time.to_string()),
    Column::new("paper_distance", |e| e.paper.distance.to_string()),
    Column::new("exact_time", |e| e.exact.time.to_string()),
    Column::new("exact_distance", |e| e.exact.distance.to_string()),
    Column::new("exact_sense", |e| e.exact.sense.to_string()),
    Column::new("socp_sense", |e| e.socp.sense.to_string()),
    Column::new("socp_headings", |e| e.socp.headings.to_string()),
    Column::new("socp_lower_time", |e| {
        optional(e.socp.lower.as_ref().map(|l| l.time))
    }),
    Column::new("socp_lower_distance", |e| {
        optional(e.socp.lower.as_ref().map(|l| l.distance))
    }),
    Column::new("socp_upper_time", |e| {
        optional(e.socp.upper.as_ref().map(|u| u.time))
    }),
    Column::new("socp_upper_distance", |e| {
        optional(e.socp.upper.as_ref().map(|u| u.distance))
    }),
    Column::new("tightening", |e| {
        tightening(e.exact.distance, e.paper.distance).to_string()
    }),
];

/// What the text shows for an SOCP end that does not exist.
pub(super) const NONE: &str = "none";

/// One line of `vigil bound`'s text table: a method, its sense, rotation, time and distance
/// (`None` for an SOCP end that was not found).
struct Method {
    name: &'static str,
    sense: Sense,
    rotation: f64,
    time: Option<f64>,
    distance: Option<f64>,
}

const METHOD_TEXT: &[Column<Method>] = &[
    Column::new("", |m| m.name.to_string()),
    Column::new("sense", |m| m.sense.to_string()),
    Column::degrees("rotation", |m| format!("{:.3}", m.rotation.to_degrees())),
    Column::new("time", |m| m.time.map_or(NONE.into(), human)),
    Column::new("distance L", |m| m.distance.map_or(NONE.into(), human)),
];

/// The output of `vigil bound`: one evaluation. With `schedule`, the JSON carries the upper
/// schedule's nodes (heading in degrees, arrival and departure times).
///
/// `socp.solve_seconds` is wall-clock time: the one field of vigil's output that differs
/// between identical runs.
#[derive(Debug, Clone, Copy)]
pub struct Bound<'a> {
    /// The evaluation.
    pub evaluation: &'a Evaluation,
    /// Include the upper schedule's nodes in the JSON.
    pub schedule: bool,
}

/// The document of `vigil bound`.
#[derive(Serialize)]
struct BoundJson<'a> {
    input: &'a RowInput,
    paper: &'a Rotation,
    exact: &'a Rotation,
    socp: SocpJson<'a>,
    tightening: f64,
}

/// The SOCP bracket as `vigil bound` prints it: the time and distance of its two ends, and
/// the upper schedule's nodes only when asked for. It differs from
/// [`Bracket`](crate::socp::Bracket), which also carries the relaxation's nodes and the
/// schedule's slowness.
#[derive(Serialize)]
struct SocpJson<'a> {
    sense: Sense,
    headings: usize,
    lower: End,
    upper: UpperEnd<'a>,
    solve_seconds: f64,
}

/// The lower end of the bracket; `null` time and distance with `reason` when the solver
/// stopped without a certificate.
#[derive(Serialize)]
struct End {
    time: Option<f64>,
    distance: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    reason: Option<&'static str>,
}

/// The upper end of the bracket, with the schedule's nodes when asked for; `null` times
/// and distances with `reason` when no schedule was found.
#[derive(Serialize)]
struct UpperEnd<'a> {
    time: Option<f64>,
    distance: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    reason: Option<&'static str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    nodes: Option<&'a [ScheduleNode]>,
}

impl Report for Bound<'_> {
    fn text(&self, out: &mut dyn Write) -> io::Result<()> {
        let e = self.evaluation;
        let i = e.input;
        writeln!(
            out,
            "Vt = {}, Vo = {}, Lss = {}, θ₀ = {}°, θ₁ = {}° (target running straight, free space)",
            shown(i.vt),
            shown(i.vo),
            shown(i.lss),
            shown(i.theta0_deg),
            shown(i.theta1_deg)
        )?;
        let method = |name, r: &Rotation| Method {
            name,
            sense: r.sense,
            rotation: r.delta,
            time: Some(r.time),
            distance: Some(r.distance),
        };
        // The bracket is solved in the exact minimum's sense, over its rotation.
        let socp = |name, time, distance| Method {
            name,
            sense: e.socp.sense,
            rotation: e.exact.delta,
            time,
            distance,
        };
        let (lower, upper) = (e.socp.lower.as_ref(), e.socp.upper.as_ref());
        let methods = [
            method("paper", &e.paper),
            method("exact", &e.exact),
            socp(
                "socp lower",
                lower.map(|l| l.time),
                lower.map(|l| l.distance),
            ),
            socp(
                "socp upper",
                upper.map(|u| u.time),
                upper.map(|u| u.distance),
            ),
        ];
        write_text(out, METHOD_TEXT, &methods)?;
        let gap = match (lower, upper, e.socp.upper_reason()) {
            (Some(l), Some(u), _) if e.exact.time > 0.0 => human((u.time - l.time) / e.exact.time),
            (Some(_), Some(_), _) => "0".to_string(),
            (_, _, reason) => format!("none ({})", reason.unwrap_or_default()),
        };
        writeln!(
            out,
            "exact/paper = {:.6}; SOCP with N = {} headings, gap (upper − lower)/exact = {gap}; solved in {:.1} ms",
            tightening(e.exact.distance, e.paper.distance),
            e.socp.headings,
            e.socp.solve_seconds * 1e3
        )?;
        writeln!(
            out,
            "These distances assume a target running straight at the escape point; a target that curves its path can need more."
        )
    }

    fn csv(&self, out: &mut dyn Write) -> io::Result<()> {
        write_csv(out, BOUND_CSV, [self.evaluation])
    }

    fn json(&self, out: &mut dyn Write) -> io::Result<()> {
        let e = self.evaluation;
        let (lower, upper) = (e.socp.lower.as_ref(), e.socp.upper.as_ref());
        let doc = BoundJson {
            input: &e.input,
            paper: &e.paper,
            exact: &e.exact,
            socp: SocpJson {
                sense: e.socp.sense,
                headings: e.socp.headings,
                lower: End {
                    time: lower.map(|l| l.time),
                    distance: lower.map(|l| l.distance),
                    reason: e.socp.lower_reason(),
                },
                upper: UpperEnd {
                    time: upper.map(|u| u.time),
                    distance: upper.map(|u| u.distance),
                    reason: e.socp.upper_reason(),
                    nodes: upper.filter(|_| self.schedule).map(|u| u.nodes.as_slice()),
                },
                solve_seconds: e.socp.solve_seconds,
            },
            tightening: tightening(e.exact.distance, e.paper.distance),
        };
        write_json(out, &doc)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::socp::SocpSettings;
    use crate::table::evaluate;

    /// The table's CSV header is the keys of its JSON rows, in order.
    #[test]
    fn table_csv_header_is_the_json_keys() {
        let input = RowInput {
            vt: 0.5,
            vo: 1.0,
            lss: 1.0,
            theta0_deg: 0.0,
            theta1_deg: 90.0,
        };
        let settings = SocpSettings {
            headings: 16,
            ..SocpSettings::default()
        };
        let row = evaluate(&input, &settings).unwrap().row();
        // serde_json's maps sort their keys: read the order from the text.
        let text = serde_json::to_string(&row).unwrap();
        let parts: Vec<&str> = text.split('"').collect();
        let keys: Vec<&str> = parts
            .windows(2)
            .filter(|w| w[1].starts_with(':'))
            .map(|w| w[0])
            .collect();
        let header: Vec<String> = TABLE_CSV.iter().map(Column::csv_header).collect();
        assert_eq!(keys, header);
        let json = serde_json::to_value(row).unwrap();
        for (c, key) in TABLE_CSV.iter().zip(&keys) {
            let cell = (c.cell)(&row);
            match &json[key] {
                serde_json::Value::String(s) => assert_eq!(&cell, s),
                v => assert_eq!(cell.parse::<f64>().unwrap(), v.as_f64().unwrap()),
            }
        }
        assert_eq!(TABLE_TEXT.len(), TABLE_CSV.len());
    }
}
