//! Problem files: the workspace, the speeds and the rod length, plus optional known target
//! paths, declared escape points and an initial configuration, read from TOML
//! (`problems/*.toml`) and validated with the file, line and field in every message.
//!
//! ```toml
//! name = "pillar"
//! description = "A square pillar in a room"   # optional
//! vt = 1.0                                     # target speed Vt
//! vo = 2.0                                     # observer speed Vo (> Vt)
//! lss = 1.0                                    # rod length Lss
//! [boundary]                                   # optional: none means the unbounded plane
//! vertices = [[0.0, 0.0], [8.0, 0.0], [8.0, 6.0], [0.0, 6.0]]
//! [[obstacles]]                                # any number, either orientation
//! vertices = [[3.0, 2.0], [5.0, 2.0], [5.0, 4.0], [3.0, 4.0]]
//! [[target_paths]]                             # optional, named polylines
//! name = "lap"
//! vertices = [[1.0, 1.0], [7.0, 1.0]]
//! speed = 1.0                                  # optional, default vt; 0 < speed ≤ vt
//! [[escape_points]]                            # optional, declared escape points
//! name = "door"
//! at = [8.0, 3.0]
//! safe_arc_deg = [90.0, 270.0]                 # optional: rod angles that survive there
//! [initial]                                    # optional
//! target = [1.0, 1.0]
//! rod_angle_deg = 45.0                         # optional
//! ```
//!
//! Unknown fields are refused. Polygons need at least three vertices, none repeated, none
//! collinear with its neighbours, no self-intersection; obstacles lie strictly inside the
//! boundary and strictly apart from each other (so the free space is connected); known
//! paths, declared escape points and the initial target lie in the free space (touching
//! edges is allowed); an initial rod angle must give a free rod.
//!
//! This is the only module that knows the file format. A [`Problem`] hands out the
//! algorithms' own types: the [`Environment`] and the [`Kinematics`], a [`TargetPath`] per
//! named path, the declared escape points as [`DeclaredEscape`]s (for
//! [`crate::decomposition::escape_points`]) and the `[initial]` section as an [`Initial`]
//! (for [`crate::simulation::resolve_start`]); [`Problem::policy`] builds the observer's
//! policy from them. The file's name travels on only as a string, in messages.
//!
//! ```
//! let text = r#"
//! name = "pillar"
//! vt = 1.0
//! vo = 2.0
//! lss = 1.0
//! [boundary]
//! vertices = [[0.0, 0.0], [8.0, 0.0], [8.0, 6.0], [0.0, 6.0]]
//! [[obstacles]]
//! vertices = [[3.0, 2.0], [5.0, 2.0], [5.0, 4.0], [3.0, 4.0]]
//! "#;
//! let p = vigil::problem::Problem::from_toml(text, "pillar.toml")?;
//! assert_eq!(p.environment.obstacles().len(), 1);
//! assert!(p.is_free(vigil::plane::Vec2::new(1.0, 1.0), 0.0));
//!
//! let bad = text.replace("vo = 2.0", "vo = 0.5");
//! let e = vigil::problem::Problem::from_toml(&bad, "pillar.toml").unwrap_err();
//! assert!(e.to_string().starts_with("pillar.toml:4: field `vo`: must be greater than vt"));
//! # Ok::<(), vigil::Error>(())
//! ```

use std::collections::BTreeSet;
use std::ops::Range;
use std::path::Path;

use serde::Deserialize;
use toml::de::{DeTable, DeValue};
use toml::Spanned;

use crate::bounds::Kinematics;
use crate::decomposition::DeclaredEscape;
use crate::error::{Error, Location, Parameter, Result};
use crate::geometry::{
    check_layout, check_polygon, Environment, FreeArcs, GeometrySettings, LayoutIssue,
    PointLocation,
};
use crate::path::TargetPath;
use crate::plane::SafeArc;
use crate::plane::Vec2;
use crate::simulation::Initial;
use crate::strategy::Policy;

/// A validated problem.
#[derive(Debug, Clone)]
pub struct Problem {
    /// The file it came from (as given), for messages.
    pub file: String,
    /// Short name.
    pub name: String,
    /// Free text.
    pub description: Option<String>,
    /// Speeds and rod length (Vo > Vt > 0, Lss > 0).
    pub kinematics: Kinematics,
    /// Boundary and obstacles with the rod length.
    pub environment: Environment,
    /// Known target paths, in file order.
    pub target_paths: Vec<NamedPath>,
    /// Declared escape points, in file order.
    pub escape_points: Vec<DeclaredEscape>,
    /// The initial configuration, if given.
    pub initial: Option<Initial>,
}

/// A named polyline target path at constant speed.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedPath {
    /// Its name (unique in the file).
    pub name: String,
    /// The polyline's vertices.
    pub vertices: Vec<Vec2>,
    /// Constant speed along it (0 < speed ≤ Vt).
    pub speed: f64,
    /// The same, ready for the engine.
    pub path: TargetPath,
}

impl Problem {
    /// Reads and validates a problem file.
    ///
    /// # Errors
    /// [`Error::Problem`] naming the file, and where possible the line and field, when the
    /// file cannot be read, is not valid TOML, has unknown or missing fields or values of the
    /// wrong type, or breaks a validation rule (see the module documentation).
    pub fn load(path: impl AsRef<Path>) -> Result<Problem> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| Error::Problem {
            location: Location {
                file: file.clone(),
                line: None,
                field: None,
            },
            message: format!("cannot read the problem file: {e}"),
        })?;
        Self::from_toml(&text, &file)
    }

    /// Parses and validates problem text; `file` names it in messages.
    ///
    /// # Errors
    /// As [`Problem::load`].
    pub fn from_toml(text: &str, file: &str) -> Result<Problem> {
        let raw: RawProblem = toml::from_str(text).map_err(|e| {
            let span = e.span();
            let offset = span.as_ref().map_or(0, |s| s.start);
            let message = e.message().trim().to_string();
            let missing = missing_field(&message);
            // A missing field is reported at its table's span; the root's is empty.
            let mut field = span
                .filter(|s| !(missing.is_some() && s.is_empty()))
                .and_then(|s| field_at(text, s));
            if let Some(missing) = missing {
                field = Some(match field {
                    Some(f) if !f.is_empty() => format!("{f}.{missing}"),
                    _ => missing.to_string(),
                });
            }
            Error::Problem {
                location: Location {
                    file: file.to_string(),
                    line: Some(line_of(text, offset)),
                    field: field.filter(|f| !f.is_empty()),
                },
                message,
            }
        })?;
        Checker { text, file }.problem(raw)
    }

    /// The target path named `name`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `target-path` when the file has no path of that
    /// name; the message lists the file's paths.
    pub fn target_path(&self, name: &str) -> Result<&NamedPath> {
        self.target_paths
            .iter()
            .find(|p| p.name == name)
            .ok_or_else(|| {
                let names: Vec<&str> = self.target_paths.iter().map(|p| p.name.as_str()).collect();
                Error::invalid(
                    Parameter::TargetPath,
                    format!(
                        "must name a target path of {} (it has: {})",
                        self.file,
                        if names.is_empty() {
                            "none".to_string()
                        } else {
                            names.join(", ")
                        }
                    ),
                    name,
                )
            })
    }

    /// The `[initial]` target position, which `need` (a phrase for the message) needs.
    ///
    /// # Errors
    /// [`Error::Problem`] naming the field `initial.target` when the file has no
    /// `[initial]`.
    pub fn initial_target(&self, need: &str) -> Result<Vec2> {
        self.initial
            .map(|i| i.target)
            .ok_or_else(|| self.missing("initial.target", need))
    }

    /// The `[initial]` rod angle (radians), which `need` (a phrase for the message) needs.
    ///
    /// # Errors
    /// [`Error::Problem`] naming the field `initial.rod_angle_deg` when the file gives no
    /// initial rod angle.
    pub fn initial_rod_angle(&self, need: &str) -> Result<f64> {
        self.initial
            .and_then(|i| i.rod_angle)
            .ok_or_else(|| self.missing("initial.rod_angle_deg", need))
    }

    /// "`field` is missing; `need`", located at the field of this problem's file.
    fn missing(&self, field: &str, need: &str) -> Error {
        Error::Problem {
            location: Location {
                file: self.file.clone(),
                line: None,
                field: Some(field.to_string()),
            },
            message: format!("is missing; {need}"),
        }
    }

    /// The observer's policy on this problem's workspace and speeds, watching its declared
    /// escape points besides those the decomposition finds ([`Policy::new`]).
    ///
    /// # Errors
    /// As [`Policy::new`].
    pub fn policy(&self) -> Result<Policy<'_>> {
        Policy::new(&self.environment, self.kinematics, &self.escape_points)
    }

    /// The free arcs at target position `p`.
    pub fn free_arcs(&self, p: Vec2) -> FreeArcs {
        self.environment.free_arcs(p)
    }

    /// True when the rod at target position `p` and angle `phi` (radians) is free.
    pub fn is_free(&self, p: Vec2, phi: f64) -> bool {
        self.environment.is_free(p, phi)
    }
}

// ---------------------------------------------------------------------------------------
// The file format.

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawProblem {
    name: Spanned<String>,
    #[serde(default)]
    description: Option<String>,
    vt: Spanned<f64>,
    vo: Spanned<f64>,
    lss: Spanned<f64>,
    #[serde(default)]
    boundary: Option<RawPolygon>,
    #[serde(default)]
    obstacles: Vec<RawPolygon>,
    #[serde(default)]
    target_paths: Vec<RawPath>,
    #[serde(default)]
    escape_points: Vec<RawEscapePoint>,
    #[serde(default)]
    initial: Option<RawInitial>,
}

type RawPoint = Spanned<Vec<f64>>;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPolygon {
    vertices: Spanned<Vec<RawPoint>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPath {
    name: Spanned<String>,
    vertices: Spanned<Vec<RawPoint>>,
    #[serde(default)]
    speed: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEscapePoint {
    name: Spanned<String>,
    at: RawPoint,
    #[serde(default)]
    safe_arc_deg: Option<Spanned<Vec<f64>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawInitial {
    target: RawPoint,
    #[serde(default)]
    rod_angle_deg: Option<Spanned<f64>>,
}

// ---------------------------------------------------------------------------------------
// Validation.

struct Checker<'a> {
    text: &'a str,
    file: &'a str,
}

impl Checker<'_> {
    fn err(
        &self,
        span: &Range<usize>,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> Error {
        Error::Problem {
            location: Location {
                file: self.file.to_string(),
                line: Some(line_of(self.text, span.start)),
                field: Some(field.into()),
            },
            message: message.into(),
        }
    }

    fn finite(&self, v: &Spanned<f64>, field: &str) -> Result<f64> {
        let x = *v.get_ref();
        if x.is_finite() {
            Ok(x)
        } else {
            Err(self.err(
                &v.span(),
                field,
                format!("must be a finite number (got {x})"),
            ))
        }
    }

    fn point(&self, p: &RawPoint, field: &str) -> Result<Vec2> {
        match p.get_ref().as_slice() {
            [x, y] if x.is_finite() && y.is_finite() => Ok(Vec2::new(*x, *y)),
            [x, y] => Err(self.err(
                &p.span(),
                field,
                format!("coordinates must be finite numbers (got [{x}, {y}])"),
            )),
            other => Err(self.err(
                &p.span(),
                field,
                format!("a point is [x, y] (got {} numbers)", other.len()),
            )),
        }
    }

    fn points(&self, pts: &Spanned<Vec<RawPoint>>, field: &str) -> Result<Vec<Vec2>> {
        pts.get_ref()
            .iter()
            .enumerate()
            .map(|(j, p)| self.point(p, &format!("{field}[{j}]")))
            .collect()
    }

    fn name(
        &self,
        n: &Spanned<String>,
        field: &str,
        seen: &mut BTreeSet<String>,
    ) -> Result<String> {
        let name = n.get_ref().trim().to_string();
        if name.is_empty() {
            return Err(self.err(&n.span(), field, "must not be empty"));
        }
        if !seen.insert(name.clone()) {
            return Err(self.err(&n.span(), field, format!("the name `{name}` is used twice")));
        }
        Ok(name)
    }

    fn polygon(
        &self,
        raw: &RawPolygon,
        field: &str,
        settings: &GeometrySettings,
    ) -> Result<Vec<Vec2>> {
        let vfield = format!("{field}.vertices");
        let v = self.points(&raw.vertices, &vfield)?;
        if let Some(issue) = check_polygon(&v, settings) {
            let (span, f) = match issue.vertex() {
                Some(j) => (raw.vertices.get_ref()[j].span(), format!("{vfield}[{j}]")),
                None => (raw.vertices.span(), vfield),
            };
            return Err(self.err(&span, f, issue.to_string()));
        }
        Ok(v)
    }

    /// The whole file, checked in file order (the first broken rule is reported).
    fn problem(&self, raw: RawProblem) -> Result<Problem> {
        let name = self.name(&raw.name, "name", &mut BTreeSet::new())?;
        let kinematics = self.kinematics(&raw)?;
        let environment = self.environment(&raw, kinematics.lss())?;
        let target_paths = self.target_paths(&raw.target_paths, &environment, kinematics.vt())?;
        let escape_points = self.escape_points(&raw.escape_points, &environment)?;
        let initial = raw
            .initial
            .as_ref()
            .map(|ri| self.initial(ri, &environment))
            .transpose()?;
        Ok(Problem {
            file: self.file.to_string(),
            name,
            description: raw.description,
            kinematics,
            environment,
            target_paths,
            escape_points,
            initial,
        })
    }

    /// `vt`, `vo` and `lss`, each finite, with [`Kinematics::new`]'s rules located at the
    /// field that breaks them.
    fn kinematics(&self, raw: &RawProblem) -> Result<Kinematics> {
        let vt = self.finite(&raw.vt, "vt")?;
        let vo = self.finite(&raw.vo, "vo")?;
        let lss = self.finite(&raw.lss, "lss")?;
        Kinematics::new(vt, vo, lss).map_err(|e| match e {
            Error::InvalidParameter {
                parameter,
                rule,
                value,
            } => {
                let span = match parameter {
                    Parameter::Vt => raw.vt.span(),
                    Parameter::Vo => raw.vo.span(),
                    _ => raw.lss.span(),
                };
                self.err(
                    &span,
                    parameter.to_string(),
                    format!("{rule} (got {value})"),
                )
            }
            other => other,
        })
    }

    /// The boundary and the obstacles: each a valid polygon, the obstacles inside the
    /// boundary and apart.
    fn environment(&self, raw: &RawProblem, lss: f64) -> Result<Environment> {
        let settings = GeometrySettings::default();
        let boundary = raw
            .boundary
            .as_ref()
            .map(|b| self.polygon(b, "boundary", &settings))
            .transpose()?;
        let obstacles = raw
            .obstacles
            .iter()
            .enumerate()
            .map(|(i, o)| self.polygon(o, &format!("obstacles[{i}]"), &settings))
            .collect::<Result<Vec<_>>>()?;
        if let Some(issue) = check_layout(boundary.as_deref(), &obstacles) {
            let i = match issue {
                LayoutIssue::OutsideBoundary { obstacle } => obstacle,
                LayoutIssue::Overlap { second, .. } => second,
            };
            return Err(self.err(
                &raw.obstacles[i].vertices.span(),
                format!("obstacles[{i}].vertices"),
                issue.to_string(),
            ));
        }
        Ok(Environment::build(lss, boundary, obstacles, settings))
    }

    /// The named paths, in file order: unique names, at least two vertices, a speed in
    /// (0, vt] (default vt), every leg in the free space of `env`.
    fn target_paths(&self, raw: &[RawPath], env: &Environment, vt: f64) -> Result<Vec<NamedPath>> {
        let mut names = BTreeSet::new();
        let mut paths = Vec::with_capacity(raw.len());
        for (i, rp) in raw.iter().enumerate() {
            let field = format!("target_paths[{i}]");
            let name = self.name(&rp.name, &format!("{field}.name"), &mut names)?;
            let vfield = format!("{field}.vertices");
            let vertices = self.points(&rp.vertices, &vfield)?;
            if vertices.len() < 2 {
                return Err(self.err(
                    &rp.vertices.span(),
                    vfield,
                    format!("a path needs at least 2 vertices (got {})", vertices.len()),
                ));
            }
            let speed = match &rp.speed {
                Some(s) => self.path_speed(s, &format!("{field}.speed"), vt)?,
                None => vt,
            };
            for (j, w) in vertices.windows(2).enumerate() {
                if !env.segment_is_free(w[0], w[1]) {
                    return Err(self.err(
                        &rp.vertices.get_ref()[j].span(),
                        format!("{vfield}[{j}]"),
                        format!(
                            "the path leaves the free space between vertex {j} and vertex {}",
                            j + 1
                        ),
                    ));
                }
            }
            let path = TargetPath::polyline(&vertices, speed)?;
            paths.push(NamedPath {
                name,
                vertices,
                speed,
                path,
            });
        }
        Ok(paths)
    }

    /// A path's speed: finite, positive, at most `vt`.
    fn path_speed(&self, s: &Spanned<f64>, field: &str, vt: f64) -> Result<f64> {
        let v = self.finite(s, field)?;
        if v > 0.0 && v <= vt {
            Ok(v)
        } else {
            Err(self.err(
                &s.span(),
                field,
                format!("must be positive and at most vt = {vt} (got {v})"),
            ))
        }
    }

    /// The declared escape points, in file order: unique names, each in the free space of
    /// `env`, with a safe arc if one is given.
    fn escape_points(
        &self,
        raw: &[RawEscapePoint],
        env: &Environment,
    ) -> Result<Vec<DeclaredEscape>> {
        let mut names = BTreeSet::new();
        let mut points = Vec::with_capacity(raw.len());
        for (i, re) in raw.iter().enumerate() {
            let field = format!("escape_points[{i}]");
            let name = self.name(&re.name, &format!("{field}.name"), &mut names)?;
            let afield = format!("{field}.at");
            let at = self.point(&re.at, &afield)?;
            if env.locate(at) == PointLocation::Forbidden {
                return Err(self.err(
                    &re.at.span(),
                    afield,
                    "lies inside an obstacle or outside the boundary",
                ));
            }
            let safe_arc = re
                .safe_arc_deg
                .as_ref()
                .map(|s| self.safe_arc(s, &format!("{field}.safe_arc_deg")))
                .transpose()?;
            points.push(DeclaredEscape { name, at, safe_arc });
        }
        Ok(points)
    }

    /// `[start, end]` in degrees, counter-clockwise, 0 < end − start ≤ 360.
    fn safe_arc(&self, s: &Spanned<Vec<f64>>, field: &str) -> Result<SafeArc> {
        match s.get_ref().as_slice() {
            [a, b] if a.is_finite() && b.is_finite() && b > a && b - a <= 360.0 => {
                SafeArc::new(a.to_radians(), b.to_radians())
            }
            other => Err(self.err(
                &s.span(),
                field,
                format!(
                    "is [start, end] in degrees, counter-clockwise, with 0 < end − start ≤ 360 \
                     (got {other:?})"
                ),
            )),
        }
    }

    /// The `[initial]` section: the target in the free space of `env`, the rod (if given)
    /// free there.
    fn initial(&self, ri: &RawInitial, env: &Environment) -> Result<Initial> {
        let target = self.point(&ri.target, "initial.target")?;
        if env.locate(target) == PointLocation::Forbidden {
            return Err(self.err(
                &ri.target.span(),
                "initial.target",
                "the initial target lies inside an obstacle or outside the boundary",
            ));
        }
        let rod_angle = ri
            .rod_angle_deg
            .as_ref()
            .map(|a| self.rod_angle(a, env, target))
            .transpose()?;
        Ok(Initial { target, rod_angle })
    }

    /// `initial.rod_angle_deg` in radians: finite, and a free rod at `target`.
    fn rod_angle(&self, a: &Spanned<f64>, env: &Environment, target: Vec2) -> Result<f64> {
        let deg = self.finite(a, "initial.rod_angle_deg")?;
        let phi = crate::plane::radians(deg);
        let arcs = env.free_arcs(target);
        if arcs.contains(phi) {
            return Ok(phi);
        }
        let free: Vec<String> = arcs
            .arcs()
            .iter()
            .map(|a| {
                format!(
                    "{:.2}°–{:.2}°",
                    a.start().to_degrees(),
                    a.end().to_degrees()
                )
            })
            .collect();
        Err(self.err(
            &a.span(),
            "initial.rod_angle_deg",
            format!(
                "the rod at {deg}° crosses an obstacle (free rod angles there: {})",
                if free.is_empty() {
                    "none".to_string()
                } else {
                    free.join(", ")
                }
            ),
        ))
    }
}

/// The problem file `problems/{name}.toml` of this repository (the unit tests' fixtures).
#[cfg(test)]
pub(crate) fn fixture(name: &str) -> Problem {
    Problem::load(format!(
        "{}/problems/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .expect("problem file loads")
}

/// 1-based line of a byte offset.
fn line_of(text: &str, offset: usize) -> usize {
    let end = offset.min(text.len());
    text.as_bytes()[..end]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

/// `missing field `x`` → `x`.
fn missing_field(message: &str) -> Option<&str> {
    let rest = message.strip_prefix("missing field `")?;
    rest.split('`').next()
}

/// The dotted path of the deepest key or value whose span holds `span.start`, e.g.
/// `obstacles[1].vertices[2]`; "" for the document itself.
fn field_at(text: &str, span: Range<usize>) -> Option<String> {
    let doc = DeTable::parse(text).ok()?;
    let mut best: Option<(usize, String)> = None;
    walk_table(doc.get_ref(), "", span.start, 0, &mut best);
    best.map(|(_, p)| p)
}

fn record(best: &mut Option<(usize, String)>, depth: usize, path: &str) {
    if best.as_ref().is_none_or(|(d, _)| depth >= *d) {
        *best = Some((depth, path.to_string()));
    }
}

fn walk_table(
    t: &DeTable,
    prefix: &str,
    at: usize,
    depth: usize,
    best: &mut Option<(usize, String)>,
) {
    for (k, v) in t.iter() {
        let path = if prefix.is_empty() {
            k.get_ref().to_string()
        } else {
            format!("{prefix}.{}", k.get_ref())
        };
        if k.span().contains(&at) {
            record(best, depth + 1, &path);
        }
        walk_value(v, &path, at, depth + 1, best);
    }
}

fn walk_value(
    v: &Spanned<DeValue>,
    path: &str,
    at: usize,
    depth: usize,
    best: &mut Option<(usize, String)>,
) {
    if v.span().contains(&at) {
        record(best, depth, path);
    }
    match v.get_ref() {
        DeValue::Table(t) => walk_table(t, path, at, depth, best),
        DeValue::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                walk_value(x, &format!("{path}[{i}]"), at, depth + 1, best);
            }
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PILLAR: &str = "name = \"pillar\"\nvt = 1.0\nvo = 2.0\nlss = 1.0\n[boundary]\nvertices = [[0.0, 0.0], [8.0, 0.0], [8.0, 6.0], [0.0, 6.0]]\n[[obstacles]]\nvertices = [[3.0, 2.0], [5.0, 2.0], [5.0, 4.0], [3.0, 4.0]]\n";

    fn message(text: &str) -> String {
        Problem::from_toml(text, "t.toml").unwrap_err().to_string()
    }

    #[test]
    fn loads_the_issue_example() {
        let p = Problem::from_toml(PILLAR, "pillar.toml").unwrap();
        assert_eq!(p.name, "pillar");
        assert_eq!(p.kinematics.vo(), 2.0);
        assert!(p.environment.boundary().is_some());
        assert!(p.initial.is_none());
    }

    #[test]
    fn serde_errors_name_line_and_field() {
        let m = message(&format!("colour = 3\n{PILLAR}"));
        assert!(
            m.starts_with("t.toml:1: field `colour`: unknown field `colour`"),
            "{m}"
        );
        // After a table header a key belongs to that table.
        let m = message(&format!("{PILLAR}colour = 3\n"));
        assert!(
            m.starts_with("t.toml:9: field `obstacles[0].colour`: unknown field"),
            "{m}"
        );
        let m = message(&PILLAR.replace("[[obstacles]]\n", "[[obstacles]]\nheight = 2\n"));
        assert!(
            m.starts_with("t.toml:8: field `obstacles[0].height`: unknown field"),
            "{m}"
        );
        let m = message(&PILLAR.replace("vt = 1.0\n", ""));
        assert!(m.contains("field `vt`: missing field `vt`"), "{m}");
        let m = message(&PILLAR.replace("vo = 2.0", "vo = \"fast\""));
        assert!(m.starts_with("t.toml:3: field `vo`: invalid type"), "{m}");
        let m = message("name = \"x\nvt = 1\n");
        assert!(m.starts_with("t.toml:1:"), "{m}");
    }

    #[test]
    fn validation_errors_name_line_and_field() {
        let m = message(&PILLAR.replace("[8.0, 6.0], [0.0, 6.0]]", "[8.0, 6.0, 1.0], [0.0, 6.0]]"));
        assert!(
            m.starts_with("t.toml:6: field `boundary.vertices[2]`: a point is [x, y]"),
            "{m}"
        );
        let m = message(&PILLAR.replace("[5.0, 4.0], [3.0, 4.0]]", "[5.0, 4.0], [5.0, 2.0]]"));
        assert!(
            m.starts_with("t.toml:8: field `obstacles[0].vertices[3]`: vertex 3 repeats vertex 1"),
            "{m}"
        );
        let m = message(&PILLAR.replace("lss = 1.0", "lss = inf"));
        assert!(
            m.starts_with("t.toml:4: field `lss`: must be a finite number"),
            "{m}"
        );
        let m = message(&format!("{PILLAR}[initial]\ntarget = [4.0, 3.0]\n"));
        assert!(
            m.starts_with("t.toml:10: field `initial.target`: the initial target lies inside"),
            "{m}"
        );
        let m = message(&format!(
            "{PILLAR}[initial]\ntarget = [0.5, 3.0]\nrod_angle_deg = 180.0\n"
        ));
        assert!(
            m.starts_with("t.toml:11: field `initial.rod_angle_deg`: the rod at 180° crosses"),
            "{m}"
        );
    }

    #[test]
    fn optional_sections() {
        let text = format!(
            "{PILLAR}[[target_paths]]\nname = \"lap\"\nvertices = [[1.0, 1.0], [7.0, 1.0], [7.0, 5.0]]\n\
             [[escape_points]]\nname = \"corner\"\nat = [3.0, 2.0]\nsafe_arc_deg = [180.0, 270.0]\n\
             [initial]\ntarget = [1.0, 1.0]\nrod_angle_deg = 45.0\n"
        );
        let p = Problem::from_toml(&text, "t.toml").unwrap();
        assert_eq!(p.target_paths[0].speed, 1.0);
        assert_eq!(p.target_paths[0].vertices.len(), 3);
        let arc = p.escape_points[0].safe_arc.unwrap();
        assert!((arc.len() - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert_eq!(p.initial.unwrap().rod_angle, Some(45f64.to_radians()));
        let through = text.replace("[7.0, 1.0], [7.0, 5.0]", "[7.0, 1.0], [1.0, 5.0]");
        let m = message(&through);
        assert!(
            m.contains("field `target_paths[0].vertices[1]`: the path leaves the free space"),
            "{m}"
        );
        let fast = text.replace("name = \"lap\"\n", "name = \"lap\"\nspeed = 1.5\n");
        assert!(message(&fast)
            .contains("field `target_paths[0].speed`: must be positive and at most vt"));
    }

    #[test]
    fn lookups_say_what_is_missing() {
        let text = format!(
            "{PILLAR}[[target_paths]]\nname = \"lap\"\nvertices = [[1.0, 1.0], [7.0, 1.0]]\n"
        );
        let p = Problem::from_toml(&text, "t.toml").unwrap();
        assert_eq!(p.target_path("lap").unwrap().vertices.len(), 2);
        assert_eq!(
            p.target_path("nope").unwrap_err().to_string(),
            "target-path must name a target path of t.toml (it has: lap) (got nope)"
        );
        let bare = Problem::from_toml(PILLAR, "t.toml").unwrap();
        assert_eq!(
            bare.target_path("x").unwrap_err().to_string(),
            "target-path must name a target path of t.toml (it has: none) (got x)"
        );
        assert_eq!(
            bare.initial_target("a walk starts there")
                .unwrap_err()
                .to_string(),
            "t.toml: field `initial.target`: is missing; a walk starts there"
        );
        assert_eq!(
            bare.initial_rod_angle("give one").unwrap_err().to_string(),
            "t.toml: field `initial.rod_angle_deg`: is missing; give one"
        );
    }
}
