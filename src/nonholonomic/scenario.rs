//! The environment of a differential-drive run and the minimal problem file it is read from.
//!
//! **Interim.** The shared problem loader (`problems/*.toml`, with full validation) and the
//! exact rod-freedom test belong to the `geometry` module, which is being built separately.
//! Until it lands, this file reads the *subset* of that schema a differential-drive run
//! needs and tests the rod against the polygons with a few lines of orientation arithmetic.
//! Both are meant to be replaced by the shared loader and `geometry`'s free-arc test; the
//! public types ([`Scenario`], [`Scene`]) are what `simulate` consumes, so only this file
//! changes then.
//!
//! The file (every key of the shared schema is accepted; `escape_points` is ignored):
//!
//! ```toml
//! name = "diffdrive-corner"
//! description = "optional text"
//! vt = 1.0          # target speed bound Vt
//! vo = 2.0          # observer speed: the differential drive's linear-speed limit u1*
//! lss = 1.0         # rod length l
//! [boundary]        # optional; none means the unbounded plane
//! vertices = [[x, y], ...]
//! [[obstacles]]     # any number
//! vertices = [[x, y], ...]
//! [[target_paths]]  # any number, named
//! name = "approach"
//! vertices = [[x, y], ...]
//! speed = 1.0       # at most vt
//! [initial]         # optional
//! target = [x, y]
//! rod_angle_deg = 130.0
//! ```

use std::path::Path;

use serde::Deserialize;
use toml::Spanned;

use crate::error::{Error, Location, Result};
use crate::path::{TargetPath, Vec2};

/// Whether the rod from target to observer is usable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RodStatus {
    /// The rod lies in free space.
    Free,
    /// An obstacle (or the boundary) cuts the rod: the target is hidden.
    Occluded,
    /// The observer itself is inside an obstacle or outside the boundary.
    Collision,
}

/// Polygonal obstacles and an optional outer boundary.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Scene {
    boundary: Option<Vec<Vec2>>,
    obstacles: Vec<Vec<Vec2>>,
}

impl Scene {
    /// The unbounded plane without obstacles.
    pub fn free_plane() -> Self {
        Scene::default()
    }

    /// A scene from polygons (either orientation, at least three finite vertices each).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `vertices` for a polygon with fewer than three
    /// vertices or a non-finite coordinate.
    pub fn new(boundary: Option<Vec<Vec2>>, obstacles: Vec<Vec<Vec2>>) -> Result<Self> {
        for poly in boundary.iter().chain(&obstacles) {
            check_polygon(poly).map_err(|rule| Error::invalid("vertices", rule, poly.len()))?;
        }
        Ok(Scene {
            boundary,
            obstacles,
        })
    }

    /// The outer boundary, if any.
    pub fn boundary(&self) -> Option<&[Vec2]> {
        self.boundary.as_deref()
    }

    /// The obstacles, in file order.
    pub fn obstacles(&self) -> &[Vec<Vec2>] {
        &self.obstacles
    }

    /// True when `p` is strictly inside an obstacle or outside the boundary.
    pub fn blocked_point(&self, p: Vec2) -> bool {
        self.obstacles.iter().any(|o| inside(o, p))
            || self.boundary.as_ref().is_some_and(|b| !inside(b, p))
    }

    /// The status of the rod from `target` to `observer`: a collision when the observer is
    /// blocked, occluded when some polygon edge crosses the segment or the segment runs
    /// through an obstacle's interior (probed next to every vertex lying on it).
    pub fn rod_status(&self, target: Vec2, observer: Vec2) -> RodStatus {
        if self.blocked_point(observer) {
            return RodStatus::Collision;
        }
        if self.blocked_point(target) {
            return RodStatus::Occluded;
        }
        let d = observer - target;
        let len2 = d.norm_squared();
        for poly in self.boundary.iter().chain(&self.obstacles) {
            for (i, &a) in poly.iter().enumerate() {
                let b = poly[(i + 1) % poly.len()];
                if crosses(target, observer, a, b) {
                    return RodStatus::Occluded;
                }
                // A vertex on the rod: probe either side of it along the rod.
                let t = (a - target).dot(&d) / len2;
                let off = cross(d, a - target).abs() / len2.sqrt();
                if t > 0.0 && t < 1.0 && off < 1e-12 * (1.0 + len2.sqrt()) {
                    let eps = 1e-9;
                    for s in [t - eps, t + eps] {
                        if (0.0..=1.0).contains(&s) && self.blocked_point(target + d * s) {
                            return RodStatus::Occluded;
                        }
                    }
                }
            }
        }
        RodStatus::Free
    }
}

/// z-component of a × b.
fn cross(a: Vec2, b: Vec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Proper crossing of segments pq and ab (interiors cross at one point).
fn crosses(p: Vec2, q: Vec2, a: Vec2, b: Vec2) -> bool {
    let d1 = cross(q - p, a - p);
    let d2 = cross(q - p, b - p);
    let d3 = cross(b - a, p - a);
    let d4 = cross(b - a, q - a);
    d1 * d2 < 0.0 && d3 * d4 < 0.0
}

/// Even–odd point-in-polygon test (points on an edge may go either way).
fn inside(poly: &[Vec2], p: Vec2) -> bool {
    let mut c = false;
    let n = poly.len();
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + n - 1) % n]);
        if (a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x {
            c = !c;
        }
    }
    c
}

fn check_polygon(poly: &[Vec2]) -> std::result::Result<(), String> {
    if poly.len() < 3 {
        return Err("must list at least 3 vertices".into());
    }
    if poly.iter().any(|v| !(v.x.is_finite() && v.y.is_finite())) {
        return Err("must be finite numbers".into());
    }
    Ok(())
}

/// A named target path of the problem file.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedPath {
    /// Its name.
    pub name: String,
    /// Its vertices, as written.
    pub vertices: Vec<Vec2>,
    /// The constant-speed motion along them.
    pub path: TargetPath,
}

/// A differential-drive problem read from the minimal problem file (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Problem name.
    pub name: String,
    /// Free text.
    pub description: Option<String>,
    /// Target speed bound Vt.
    pub vt: f64,
    /// Observer speed Vo, used as the linear-speed limit u1*.
    pub vo: f64,
    /// Rod length l.
    pub lss: f64,
    /// Obstacles and boundary.
    pub scene: Scene,
    /// Named target paths, in file order.
    pub paths: Vec<NamedPath>,
    /// `[initial] target`, if given.
    pub initial_target: Option<Vec2>,
    /// `[initial] rod_angle_deg` in radians, if given.
    pub initial_rod: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScenario {
    name: String,
    description: Option<String>,
    vt: Spanned<f64>,
    vo: Spanned<f64>,
    lss: Spanned<f64>,
    boundary: Option<RawPolygon>,
    #[serde(default)]
    obstacles: Vec<RawPolygon>,
    #[serde(default)]
    target_paths: Vec<RawPath>,
    /// Part of the shared schema; not used by differential-drive runs.
    #[serde(default, rename = "escape_points")]
    _escape_points: Vec<toml::Table>,
    initial: Option<RawInitial>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPolygon {
    vertices: Spanned<Vec<[f64; 2]>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPath {
    name: String,
    vertices: Spanned<Vec<[f64; 2]>>,
    speed: Spanned<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawInitial {
    target: Spanned<[f64; 2]>,
    rod_angle_deg: Option<Spanned<f64>>,
}

impl Scenario {
    /// Reads and checks a problem file.
    ///
    /// # Errors
    /// [`Error::Io`] when the file cannot be read; otherwise as [`Scenario::from_toml`].
    pub fn load(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
            path: path.display().to_string(),
            source,
        })?;
        Scenario::from_toml(&text, &path.display().to_string())
    }

    /// Parses and checks the text of a problem file named `file` (for messages).
    ///
    /// # Errors
    /// [`Error::Problem`] with the file, line and field for malformed TOML, unknown keys,
    /// and broken rules: finite numbers, vt > 0, vo > vt, lss > 0, polygons with at least
    /// three vertices, paths with at least two vertices and a speed in (0, vt], unique path
    /// names, and an initial target in free space.
    pub fn from_toml(text: &str, file: &str) -> Result<Self> {
        let at = |span: std::ops::Range<usize>, field: &str, message: String| Error::Problem {
            location: Location {
                file: file.to_string(),
                line: Some(text[..span.start.min(text.len())].matches('\n').count() + 1),
                field: Some(field.to_string()),
            },
            message,
        };
        let raw: RawScenario = toml::from_str(text).map_err(|e| Error::Problem {
            location: Location {
                file: file.to_string(),
                line: e
                    .span()
                    .map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1),
                field: None,
            },
            message: e.message().trim().to_string(),
        })?;
        let positive = |v: &Spanned<f64>, field: &str| -> Result<f64> {
            let x = *v.get_ref();
            if x.is_finite() && x > 0.0 {
                Ok(x)
            } else {
                Err(at(
                    v.span(),
                    field,
                    format!("must be a positive finite number (got {x})"),
                ))
            }
        };
        let vt = positive(&raw.vt, "vt")?;
        let vo = positive(&raw.vo, "vo")?;
        let lss = positive(&raw.lss, "lss")?;
        if vo <= vt {
            return Err(at(
                raw.vo.span(),
                "vo",
                format!("must be greater than vt = {vt} (got {vo})"),
            ));
        }
        let points = |v: &Spanned<Vec<[f64; 2]>>, field: &str, min: usize| -> Result<Vec<Vec2>> {
            let pts: Vec<Vec2> = v.get_ref().iter().map(|p| Vec2::new(p[0], p[1])).collect();
            if pts.len() < min {
                return Err(at(
                    v.span(),
                    field,
                    format!("must list at least {min} vertices (got {})", pts.len()),
                ));
            }
            if pts.iter().any(|p| !(p.x.is_finite() && p.y.is_finite())) {
                return Err(at(v.span(), field, "must be finite numbers".into()));
            }
            Ok(pts)
        };
        let boundary = raw
            .boundary
            .as_ref()
            .map(|b| points(&b.vertices, "boundary.vertices", 3))
            .transpose()?;
        let obstacles = raw
            .obstacles
            .iter()
            .enumerate()
            .map(|(i, o)| points(&o.vertices, &format!("obstacles[{i}].vertices"), 3))
            .collect::<Result<Vec<_>>>()?;
        let scene = Scene {
            boundary,
            obstacles,
        };
        let mut paths: Vec<NamedPath> = Vec::with_capacity(raw.target_paths.len());
        for (i, p) in raw.target_paths.iter().enumerate() {
            let vertices = points(&p.vertices, &format!("target_paths[{i}].vertices"), 2)?;
            let speed = positive(&p.speed, &format!("target_paths[{i}].speed"))?;
            if speed > vt {
                return Err(at(
                    p.speed.span(),
                    &format!("target_paths[{i}].speed"),
                    format!("must not exceed vt = {vt} (got {speed})"),
                ));
            }
            if paths.iter().any(|q| q.name == p.name) {
                return Err(at(
                    p.vertices.span(),
                    &format!("target_paths[{i}].name"),
                    format!("repeats the name `{}`", p.name),
                ));
            }
            let path = TargetPath::polyline(&vertices, speed)?;
            paths.push(NamedPath {
                name: p.name.clone(),
                vertices,
                path,
            });
        }
        let (mut initial_target, mut initial_rod) = (None, None);
        if let Some(init) = &raw.initial {
            let [x, y] = *init.target.get_ref();
            let t = Vec2::new(x, y);
            if !(x.is_finite() && y.is_finite()) || scene.blocked_point(t) {
                return Err(at(
                    init.target.span(),
                    "initial.target",
                    "must be a finite point in free space".into(),
                ));
            }
            initial_target = Some(t);
            if let Some(r) = &init.rod_angle_deg {
                let deg = *r.get_ref();
                if !deg.is_finite() {
                    return Err(at(
                        r.span(),
                        "initial.rod_angle_deg",
                        "must be a finite number".into(),
                    ));
                }
                initial_rod = Some(deg.to_radians());
            }
        }
        Ok(Scenario {
            name: raw.name,
            description: raw.description,
            vt,
            vo,
            lss,
            scene,
            paths,
            initial_target,
            initial_rod,
        })
    }

    /// The path named `name`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `target-path` when there is no such path.
    pub fn path(&self, name: &str) -> Result<&NamedPath> {
        self.paths.iter().find(|p| p.name == name).ok_or_else(|| {
            let names: Vec<&str> = self.paths.iter().map(|p| p.name.as_str()).collect();
            Error::invalid(
                "target-path",
                format!(
                    "must name a path of the problem file ({})",
                    names.join(", ")
                ),
                name,
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(x0: f64, y0: f64, s: f64) -> Vec<Vec2> {
        vec![
            Vec2::new(x0, y0),
            Vec2::new(x0 + s, y0),
            Vec2::new(x0 + s, y0 + s),
            Vec2::new(x0, y0 + s),
        ]
    }

    /// The rod test against dense sampling of the segment: a rod is free exactly when no
    /// sample lies inside the obstacle (up to grazing contacts, which the samples miss).
    #[test]
    fn rod_status_matches_sampling() {
        let mut obstacle = square(0.0, 0.0, 1.0);
        obstacle.reverse(); // clockwise: orientation must not matter
        let scene = Scene::new(None, vec![obstacle]).unwrap();
        let mut disagreements = 0;
        for i in 0..400 {
            let a = i as f64 * 0.731;
            let t = Vec2::new(0.5 + 1.6 * (a * 1.3).cos(), 0.5 + 1.6 * (a * 0.7).sin());
            let o = t + crate::path::unit(a * 2.1) * 1.5;
            if scene.blocked_point(t) {
                continue;
            }
            let status = scene.rod_status(t, o);
            let sampled =
                (0..=2000).any(|k| scene.blocked_point(t + (o - t) * (k as f64 / 2000.0)));
            let expected = if scene.blocked_point(o) {
                RodStatus::Collision
            } else if sampled {
                RodStatus::Occluded
            } else {
                RodStatus::Free
            };
            if status != expected {
                disagreements += 1;
            }
        }
        assert_eq!(disagreements, 0);
        // Through two opposite corners exactly: occluded (probes beside the vertices).
        assert_eq!(
            scene.rod_status(Vec2::new(-1.0, -1.0), Vec2::new(2.0, 2.0)),
            RodStatus::Occluded
        );
        // Along an edge's line, touching only the vertex: free.
        assert_eq!(
            scene.rod_status(Vec2::new(-1.0, 1.0), Vec2::new(0.0, 1.0)),
            RodStatus::Free
        );
    }

    #[test]
    fn boundary_counts() {
        let scene = Scene::new(Some(square(0.0, 0.0, 4.0)), vec![]).unwrap();
        assert_eq!(
            scene.rod_status(Vec2::new(1.0, 1.0), Vec2::new(2.0, 1.0)),
            RodStatus::Free
        );
        assert_eq!(
            scene.rod_status(Vec2::new(3.5, 1.0), Vec2::new(4.5, 1.0)),
            RodStatus::Collision
        );
        assert!(Scene::new(None, vec![vec![Vec2::zeros(); 2]]).is_err());
    }

    #[test]
    fn file_errors_name_line_and_field() {
        let ok = "name = \"x\"\nvt = 1.0\nvo = 2.0\nlss = 1.0\n[[obstacles]]\nvertices = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]\n[[target_paths]]\nname = \"a\"\nvertices = [[2.0, 2.0], [3.0, 2.0]]\nspeed = 1.0\n[initial]\ntarget = [2.0, 2.0]\nrod_angle_deg = 90.0\n";
        let s = Scenario::from_toml(ok, "ok.toml").unwrap();
        assert_eq!(s.scene.obstacles().len(), 1);
        assert!((s.initial_rod.unwrap() - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert!(s.path("a").is_ok() && s.path("b").is_err());
        for (bad, line, needle) in [
            (ok.replace("vo = 2.0", "vo = 0.5"), 3, "vo"),
            (ok.replace("lss = 1.0", "lss = -1.0"), 4, "lss"),
            (
                ok.replace("[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]", "[[0.0, 0.0]]"),
                6,
                "obstacles[0].vertices",
            ),
            (ok.replace("speed = 1.0", "speed = 3.0"), 10, "speed"),
            (
                ok.replace("target = [2.0, 2.0]", "target = [0.1, 0.1]"),
                12,
                "initial.target",
            ),
            (ok.replace("vt = 1.0", "vt = 1.0\nwheel = 3"), 3, "wheel"),
        ] {
            let e = Scenario::from_toml(&bad, "bad.toml").unwrap_err();
            let msg = e.to_string();
            assert!(e.is_input_error(), "{msg}");
            assert!(msg.starts_with(&format!("bad.toml:{line}")), "{msg}");
            assert!(msg.contains(needle), "{msg}");
        }
    }
}
