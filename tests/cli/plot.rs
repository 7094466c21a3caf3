//! `vigil plot …`: every figure parses as XML and holds the series it should; `plot all` is
//! deterministic and reproduces the committed `plots/` exactly.

use std::path::{Path, PathBuf};

use crate::common::{json, vigil};

fn tmp(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temporary directory");
    dir
}

fn texts(svg: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(svg).expect("well-formed SVG");
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text().map(|t| t.trim().to_string()))
        .collect()
}

fn count(svg: &str, tag: &str) -> usize {
    let doc = roxmltree::Document::parse(svg).expect("well-formed SVG");
    doc.descendants().filter(|n| n.has_tag_name(tag)).count()
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn plot_all_is_deterministic_and_matches_the_committed_figures() {
    // One run: matching the committed figures, drawn by an earlier run, is the determinism
    // check (a second run here would add a minute of kernels, issue 15).
    let a = tmp("plot-all-a");
    let o = vigil(&["plot", "all", "--out", a.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(o.stdout.is_empty(), "plot all prints nothing on stdout");
    let committed = Path::new(env!("CARGO_MANIFEST_DIR")).join("plots");
    let mut names: Vec<String> = std::fs::read_dir(&a)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert!(names.len() >= 5, "{names:?}");
    // Both ways: every committed figure is still produced, and nothing else is.
    let mut kept: Vec<String> = std::fs::read_dir(&committed)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    kept.sort();
    assert_eq!(
        names, kept,
        "`vigil plot all` writes these figures, plots/ holds those"
    );
    for main in ["escape-distance.svg", "unsafe.svg"] {
        assert!(names.iter().any(|n| n == main), "{main} missing: {names:?}");
    }
    for stem in [
        "convex-corner",
        "corridor",
        "diffdrive-corner",
        "diffdrive-open",
        "nonconvex-corner",
        "open-room",
        "pillar",
    ] {
        let name = format!("kernel-{stem}.svg");
        assert!(
            names.contains(&name),
            "{name}: one kernel per file with a strategy"
        );
    }
    assert!(
        !names.iter().any(|n| n == "kernel-rectangle.svg"),
        "no strategy, no kernel"
    );
    for name in &names {
        let x = read(&a.join(name));
        assert_eq!(
            x,
            read(&committed.join(name)),
            "plots/{name} is stale: run `vigil plot all`"
        );
    }
}

/// The main job, `vigil table --svg plots/escape-distance.svg` on the embedded defaults,
/// draws the committed figure byte for byte (as `plot all` does).
#[test]
fn the_main_job_draws_the_committed_escape_distance_figure() {
    let dir = tmp("main-job");
    let out = dir.join("escape-distance.svg");
    let o = vigil(&["table", "--svg", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!o.stdout.is_empty(), "the table goes to stdout");
    let committed = Path::new(env!("CARGO_MANIFEST_DIR")).join("plots/escape-distance.svg");
    assert!(
        read(&out) == read(&committed),
        "plots/escape-distance.svg is not what the main job draws"
    );
}

#[test]
fn bounds_figure_has_a_line_per_ratio_and_sensible_axes() {
    let dir = tmp("plot-bounds");
    let out = dir.join("b.svg");
    let o = vigil(&[
        "plot",
        "bounds",
        "--ratio",
        "0.2,0.5,0.8",
        "--theta1-deg",
        "0:360:30",
        "--headings",
        "32",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = read(&out);
    let t = texts(&svg);
    for r in ["0.2", "0.5", "0.8"] {
        assert_eq!(
            t.iter().filter(|s| *s == &format!("Vt/Vo = {r}")).count(),
            1,
            "{r}: {t:?}"
        );
    }
    for key in [
        "solid: exact straight-line minimum",
        "dashed: paper bound (positive sense)",
        "band: SOCP bracket (lower to upper)",
    ] {
        assert!(t.iter().any(|s| s == key), "{key}");
    }
    // x ticks cover 0…360°, y starts at 0.
    let nums: Vec<f64> = t.iter().filter_map(|s| s.parse::<f64>().ok()).collect();
    assert!(
        nums.contains(&0.0) && nums.iter().any(|&v| v >= 300.0),
        "{nums:?}"
    );
    // A band (polygon) per ratio.
    assert_eq!(count(&svg, "polygon"), 3);
}

#[test]
fn heat_map_has_every_cell_and_a_colour_bar() {
    let dir = tmp("plot-heat");
    let out = dir.join("h.svg");
    let o = vigil(&[
        "plot",
        "table",
        "--quantity",
        "distance",
        "--theta0-deg",
        "-90:90:30",
        "--theta1-deg",
        "0:180:45",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = read(&out);
    // 7 × 5 cells, the colour bar's bands, and the background.
    assert!(
        count(&svg, "rect") >= 7 * 5 + 64,
        "{} rects",
        count(&svg, "rect")
    );
    let t = texts(&svg);
    assert!(
        t.iter().any(|s| s.contains("exact escape distance")),
        "{t:?}"
    );
    assert!(t.iter().any(|s| s.contains("θ₀")) && t.iter().any(|s| s.contains("θ₁")));
}

#[test]
fn convergence_figure_reports_second_order() {
    let dir = tmp("plot-conv");
    let out = dir.join("c.svg");
    let o = vigil(&[
        "plot",
        "convergence",
        "--headings-list",
        "32,64,128,256",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let t = texts(&read(&out));
    let orders: Vec<f64> = t
        .iter()
        .filter_map(|s| s.split("fitted order ").nth(1))
        .map(|v| v.trim().parse().expect("an order"))
        .collect();
    assert_eq!(orders.len(), 2, "{t:?}");
    for p in orders {
        assert!((1.8..=2.2).contains(&p), "order {p}");
    }
}

#[test]
fn bad_plot_arguments() {
    for (args, flag) in [
        (vec!["plot", "table", "--ratio", "1.5"], "--ratio"),
        (
            vec!["plot", "convergence", "--headings-list", "10,0.5"],
            "--headings-list",
        ),
        (
            vec![
                "plot",
                "convergence",
                "--theta0-deg",
                "10",
                "--theta1-deg",
                "370",
            ],
            "--theta1-deg",
        ),
    ] {
        let o = vigil(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(flag), "{args:?}: {err}");
    }
}

fn problem(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("problems")
        .join(name)
        .display()
        .to_string()
}

/// Elements `tag` whose attribute `key` equals `value`.
fn with_attr<'a>(
    doc: &'a roxmltree::Document<'a>,
    tag: &str,
    key: &str,
    value: &str,
) -> Vec<roxmltree::Node<'a, 'a>> {
    doc.descendants()
        .filter(|n| n.has_tag_name(tag) && n.attribute(key) == Some(value))
        .collect()
}

fn points_of(n: &roxmltree::Node) -> Vec<(f64, f64)> {
    n.attribute("points")
        .unwrap_or("")
        .split_whitespace()
        .map(|p| {
            let (x, y) = p.split_once(',').expect("x,y");
            (x.parse().unwrap(), y.parse().unwrap())
        })
        .collect()
}

/// The numbers among a figure's texts (tick labels).
fn numbers(svg: &str) -> Vec<f64> {
    texts(svg).iter().filter_map(|s| s.parse().ok()).collect()
}

/// Vertices [[x, y], …] of every obstacle and of the boundary of a problem file.
type Ring = Vec<[f64; 2]>;

fn polygons(file: &str) -> (Vec<Ring>, Option<Ring>) {
    let v: toml::Value = toml::from_str(&read(Path::new(file))).expect("TOML");
    let ring = |t: &toml::Value| -> Ring {
        t["vertices"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| [p[0].as_float().unwrap(), p[1].as_float().unwrap()])
            .collect()
    };
    let obstacles = v
        .get("obstacles")
        .and_then(|o| o.as_array())
        .map(|a| a.iter().map(ring).collect())
        .unwrap_or_default();
    (obstacles, v.get("boundary").map(ring))
}

const PALETTE: [&str; 7] = [
    "#0072B2", "#E69F00", "#009E73", "#D55E00", "#56B4E9", "#CC79A7", "#000000",
];

#[test]
fn environment_figures_hold_the_workspace_escape_points_regions_and_loci() {
    let dir = tmp("plot-env");
    for (name, rod) in [
        ("convex-corner.toml", "4.3,3,0"),
        ("nonconvex-corner.toml", "3,2.5,90"),
        ("rectangle.toml", "2.5,0.8,0"),
        ("open-room.toml", "3,2.5,90"),
    ] {
        let file = problem(name);
        let out = dir.join(name.replace(".toml", ".svg"));
        let o = vigil(&[
            "plot",
            "environment",
            &file,
            "--rod",
            rod,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(
            o.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let svg = read(&out);
        let doc = roxmltree::Document::parse(&svg).expect("well-formed SVG");
        let (obstacles, boundary) = polygons(&file);
        // One filled polygon per obstacle, with its vertex count.
        let filled = with_attr(&doc, "polygon", "fill", "#D9D9D9");
        assert_eq!(filled.len(), obstacles.len(), "{name}: obstacles");
        for (f, o) in filled.iter().zip(&obstacles) {
            assert_eq!(points_of(f).len(), o.len(), "{name}");
        }
        // The boundary: one closed outline (vertices + 1 points).
        let outlines: Vec<_> = with_attr(&doc, "polyline", "stroke", "#404040")
            .into_iter()
            .filter(|n| n.attribute("stroke-width") == Some("2"))
            .collect();
        assert_eq!(outlines.len(), boundary.iter().count(), "{name}: boundary");
        if let (Some(b), Some(o)) = (&boundary, outlines.first()) {
            assert_eq!(points_of(o).len(), b.len() + 1, "{name}");
        }
        // Escape points: one black diamond each, plus the legend's key.
        let (at, deg) = rod.rsplit_once(',').unwrap();
        let d = json(&[
            "decompose",
            &file,
            "--at",
            at,
            "--rod-angle-deg",
            deg,
            "--loci",
            "--headings",
            "8",
            "--format",
            "json",
        ]);
        let points = d["escape_points"].as_array().unwrap();
        let diamonds = with_attr(&doc, "polygon", "fill", "#000000")
            .into_iter()
            .filter(|n| points_of(n).len() == 4)
            .count();
        assert_eq!(diamonds, points.len() + 1, "{name}: escape points");
        // Region labels name regions of the decomposition.
        let regions = d["regions"].as_u64().unwrap() as usize;
        let labels: Vec<usize> = texts(&svg)
            .iter()
            .filter_map(|t| t.strip_prefix('R'))
            .filter_map(|t| t.split(' ').next().and_then(|n| n.parse().ok()))
            .collect();
        assert!(
            !labels.is_empty() && labels.iter().all(|&r| r < regions),
            "{name}: {labels:?}"
        );
        // Lost regions get the legend entry exactly when the decision says so.
        let no_strategy = d["decision"] == "no-strategy";
        assert_eq!(
            texts(&svg).iter().any(|t| t.starts_with("lost region")),
            no_strategy,
            "{name}"
        );
        // Loci: one width-2 palette-coloured polyline per escape point whose locus is not
        // the point itself, with the locus's points (+1 when it closes).
        let loci = d["state"]["loci"].as_array().unwrap();
        let expected: Vec<usize> = loci
            .iter()
            .filter(|l| {
                let q = &points[l["escape_point"].as_u64().unwrap() as usize];
                let (qx, qy) = (q["x"].as_f64().unwrap(), q["y"].as_f64().unwrap());
                l["exact"].as_array().unwrap().iter().any(|p| {
                    (p[0].as_f64().unwrap() - qx).hypot(p[1].as_f64().unwrap() - qy) > 1e-6
                })
            })
            .map(|l| l["exact"].as_array().unwrap().len())
            .collect();
        let mut drawn: Vec<usize> = doc
            .descendants()
            .filter(|n| {
                n.has_tag_name("polyline")
                    && n.attribute("stroke-width") == Some("2")
                    && PALETTE[..6].contains(&n.attribute("stroke").unwrap_or(""))
            })
            .map(|n| points_of(&n).len())
            .collect();
        drawn.sort();
        let mut want: Vec<usize> = expected
            .iter()
            .map(|&k| if k == 72 { 73 } else { k })
            .collect();
        want.sort();
        assert_eq!(drawn, want, "{name}: loci");
        // Axes cover the workspace.
        let all: Vec<[f64; 2]> = obstacles
            .iter()
            .flatten()
            .chain(boundary.iter().flatten())
            .copied()
            .collect();
        let nums = numbers(&svg);
        let (lo, hi) = (
            nums.iter().cloned().fold(f64::INFINITY, f64::min),
            nums.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
        );
        for p in &all {
            assert!(
                lo <= p[0].min(p[1]) + 1.0 && hi >= p[0].max(p[1]) - 1.0,
                "{name}: ticks {lo}…{hi}"
            );
        }
    }
}

#[test]
fn graph_figures_show_every_cell_before_and_the_survivors_after() {
    let dir = tmp("plot-graph");
    for name in [
        "convex-corner.toml",
        "nonconvex-corner.toml",
        "rectangle.toml",
        "pillar.toml",
    ] {
        let file = problem(name);
        let out = dir.join(name.replace(".toml", ".svg"));
        let o = vigil(&["plot", "graph", &file, "--out", out.to_str().unwrap()]);
        assert!(
            o.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let svg = read(&out);
        let doc = roxmltree::Document::parse(&svg).expect("well-formed SVG");
        let d = json(&["decompose", &file, "--format", "json"]);
        let cells = d["cells"].as_u64().unwrap() as usize;
        let mut survivors: Vec<String> = d["graph"]["cells"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c["label"].as_str().unwrap().to_string())
            .collect();
        survivors.sort();
        let half = 800.0;
        let (mut before, mut after) = (Vec::new(), Vec::new());
        for n in doc.descendants().filter(|n| n.has_tag_name("text")) {
            let Some(t) = n.text().map(str::trim) else {
                continue;
            };
            if !t.starts_with("(R") {
                continue;
            }
            let x: f64 = n.attribute("x").unwrap().parse().unwrap();
            // Eliminated cells carry their round after the label.
            let label = t.split(" r").next().unwrap().to_string();
            if x < half {
                before.push(label);
            } else {
                after.push(label);
            }
        }
        assert_eq!(before.len(), cells, "{name}: nodes before");
        after.sort();
        assert_eq!(after, survivors, "{name}: nodes after");
        let eliminated = texts(&svg)
            .iter()
            .filter(|t| t.starts_with("(R") && t.contains(" r"))
            .count();
        assert_eq!(
            eliminated,
            d["escapable"].as_u64().unwrap() as usize,
            "{name}"
        );
    }
}

#[test]
fn trajectory_figure_draws_the_run_coloured_by_motion() {
    let dir = tmp("plot-trajectory");
    let file = problem("open-room.toml");
    let out = dir.join("t.svg");
    let run = [
        "--target-path",
        "out-of-the-room",
        "--dt",
        "0.01",
        "--duration",
        "8",
    ];
    let mut args = vec!["plot", "trajectory", file.as_str()];
    args.extend(run);
    args.extend(["--out", out.to_str().unwrap()]);
    let o = vigil(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = read(&out);
    let doc = roxmltree::Document::parse(&svg).expect("well-formed SVG");
    let mut sim = vec!["simulate", file.as_str()];
    sim.extend(run);
    sim.extend(["--format", "csv"]);
    let o = vigil(&sim);
    assert!(o.status.success());
    let csv = String::from_utf8(o.stdout).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    let mut motions: Vec<String> = rows
        .iter()
        .map(|r| r.rsplit(',').next().unwrap().to_string())
        .collect();
    motions.sort();
    motions.dedup();
    // The legend names exactly the motions the run used.
    let mut keyed: Vec<String> = texts(&svg)
        .iter()
        .filter_map(|t| t.strip_prefix("target: "))
        .filter_map(|t| t.strip_suffix(" motion"))
        .map(str::to_string)
        .collect();
    keyed.sort();
    assert_eq!(keyed, motions);
    // The target's path: width-3 polylines whose points add up to the samples (each run of
    // one motion repeats its first sample as the previous run's last), minus the legend keys.
    let target: Vec<usize> = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke-width") == Some("3"))
        .map(|n| points_of(&n))
        .filter(|p| !(p.len() == 2 && p[0].1 == p[1].1 && p[1].0 - p[0].0 == 24.0))
        .map(|p| p.len())
        .collect();
    let runs = target.len();
    assert!(runs >= motions.len(), "{target:?}");
    assert_eq!(
        target.iter().sum::<usize>(),
        rows.len() + runs - 1,
        "{target:?}"
    );
}

#[test]
fn diffdrive_figure_has_the_ellipse_its_projections_and_the_intervals() {
    let dir = tmp("plot-diffdrive");
    let out = dir.join("d.svg");
    let o = vigil(&[
        "plot",
        "diffdrive",
        "--vt",
        "1",
        "--lss",
        "1",
        "--u1max",
        "2",
        "--u2max",
        "1.5",
        "--relative-deg",
        "30",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = read(&out);
    let doc = roxmltree::Document::parse(&svg).expect("well-formed SVG");
    // The ellipse's boundary: a closed curve of 361 points, symmetric about the origin.
    let ellipse: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline") && points_of(n).len() == 361)
        .collect();
    assert_eq!(ellipse.len(), 1);
    let b = json(&[
        "diffdrive",
        "bounds",
        "--vt",
        "1",
        "--lss",
        "1",
        "--relative-deg",
        "30",
        "--format",
        "json",
    ]);
    let alpha = b["alpha"].as_f64().unwrap();
    let beta = b["beta"].as_f64().unwrap();
    let t = texts(&svg);
    assert!(
        t.iter()
            .any(|s| s == &format!("projection on u1: ±α = ±{}", short(alpha))),
        "{t:?}"
    );
    assert!(
        t.iter()
            .any(|s| s == &format!("projection on u3: ±β = ±{}", short(beta))),
        "{t:?}"
    );
    let a = json(&[
        "diffdrive",
        "admissible",
        "--vt",
        "1",
        "--lss",
        "1",
        "--u1max",
        "2",
        "--u2max",
        "1.5",
        "--format",
        "json",
    ]);
    let half = a["half_width_deg"].as_f64().unwrap();
    assert!(
        t.iter()
            .any(|s| s.starts_with("admissible:") && s.contains(&format!("{}°", short(half)))),
        "{t:?}"
    );
    // Shaded intervals: two, the one around 180° split at the chart's edge.
    let green = doc
        .descendants()
        .filter(|n| n.has_tag_name("rect") && n.attribute("fill") == Some("#009E73"))
        .count();
    assert_eq!(green, 3 + 1, "three bands and the legend key");
    // The second panel's x axis spans −180…180°.
    let nums = numbers(&svg);
    assert!(nums.contains(&-150.0) && nums.contains(&150.0), "{nums:?}");
}

fn short(x: f64) -> String {
    let s = format!("{x:.4}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

#[test]
fn bad_map_plot_arguments() {
    let corner = problem("convex-corner.toml");
    for (args, flag) in [
        (
            vec!["plot", "environment", corner.as_str(), "--rod", "2,2,0"],
            "--rod",
        ),
        (
            vec!["plot", "environment", corner.as_str(), "--rod", "1,2"],
            "--rod",
        ),
        (
            vec![
                "plot",
                "trajectory",
                corner.as_str(),
                "--target-path",
                "nowhere",
            ],
            "--target-path",
        ),
        (vec!["plot", "diffdrive", "--vt", "-1"], "vt"),
        (
            vec!["plot", "graph", "no-such-file.toml"],
            "no-such-file.toml",
        ),
    ] {
        let o = vigil(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(flag), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
    }
}

/// A filled rectangle of a figure: x, y, width, height (px) and fill.
type SvgRect = (f64, f64, f64, f64, String);

/// The filled rectangles of `svg` outside its legend boxes (the rectangles outlined in the
/// legend's grey) and the white canvas.
fn data_rects(svg: &str) -> Vec<SvgRect> {
    let doc = roxmltree::Document::parse(svg).expect("well-formed SVG");
    let num = |n: &roxmltree::Node, k: &str| -> f64 { n.attribute(k).unwrap().parse().unwrap() };
    let rects: Vec<SvgRect> = doc
        .descendants()
        .filter(|n| n.has_tag_name("rect"))
        .map(|n| {
            let fill = n.attribute("fill").unwrap_or("none").to_string();
            let kind = if n.attribute("stroke") == Some("#BBBBBB") {
                "legend".to_string()
            } else {
                fill
            };
            (
                num(&n, "x"),
                num(&n, "y"),
                num(&n, "width"),
                num(&n, "height"),
                kind,
            )
        })
        .collect();
    let legends: Vec<&SvgRect> = rects.iter().filter(|r| r.4 == "legend").collect();
    let inside = |r: &SvgRect| {
        legends
            .iter()
            .any(|l| r.0 >= l.0 && r.1 >= l.1 && r.0 + r.2 <= l.0 + l.2 && r.1 + r.3 <= l.1 + l.3)
    };
    rects
        .iter()
        .filter(|r| r.4 != "legend" && r.4 != "none" && r.4 != "#FFFFFF" && !inside(r))
        .cloned()
        .collect()
}

/// One panel of the kernel figure decoded into lattice columns: for each row of `nx`
/// columns (bottom to top), each column's fill. Rows of the panel are the rectangles' y;
/// a run's width gives its number of columns (the panel spans `nx` columns exactly).
fn kernel_columns(rects: &[SvgRect], nx: usize) -> Vec<Vec<String>> {
    let left = rects.iter().map(|r| r.0).fold(f64::INFINITY, f64::min);
    let right = rects.iter().map(|r| r.0 + r.2).fold(0.0, f64::max);
    let cell = (right - left) / nx as f64;
    let mut ys: Vec<f64> = rects.iter().map(|r| r.1).collect();
    ys.sort_by(f64::total_cmp);
    ys.dedup();
    ys.reverse(); // SVG y grows downwards: the lattice's first row is the lowest.
    ys.iter()
        .map(|&y| {
            let mut row: Vec<&SvgRect> = rects.iter().filter(|r| r.1 == y).collect();
            row.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut cols = Vec::new();
            for r in row {
                let from = ((r.0 - left) / cell).round() as usize;
                let to = ((r.0 + r.2 - left) / cell).round() as usize;
                assert_eq!(from, cols.len(), "runs of a row follow each other");
                cols.extend(std::iter::repeat_n(r.4.clone(), to - from));
            }
            cols
        })
        .collect()
}

/// The kernel figure's upper panel is the kernel's kept-angle fraction (its share of
/// target positions with a kept angle is `synthesize`'s `keepable_fraction`), the lower one
/// a slice whose kept positions all have a kept angle above, the outlined regions are
/// exactly the decomposition's regions with eliminated cells, and the rectangle (no
/// strategy) keeps nothing in either panel.
#[test]
fn kernel_figure_shows_the_kernels_fractions_slice_and_eliminated_regions() {
    let dir = tmp("plot-kernel");
    let grid = ["--cell", "0.25", "--angles", "48"];
    for (name, phi) in [("nonconvex-corner", "90"), ("rectangle", "0")] {
        let file = problem(&format!("{name}.toml"));
        let k = dir.join(format!("{name}.kernel"));
        let svg = dir.join(format!("{name}.svg"));
        let (k, s) = if name == "nonconvex-corner" {
            // The same synthesis as `kernel_figure_draws_the_time_to_loss_on_request`'s,
            // computed once (tests/cli/common.rs).
            let (k, s) = crate::common::nonconvex_coarse_kernel();
            (k.to_str().unwrap().to_string(), s.clone())
        } else {
            let k = k.to_str().unwrap();
            let mut args = vec!["synthesize", &file, "--format", "json", "--out", k];
            args.extend(grid);
            (k.to_string(), json(&args))
        };
        let k = k.as_str();
        let (nx, ny) = (
            s["resolution"]["nx"].as_u64().unwrap() as usize,
            s["resolution"]["ny"].as_u64().unwrap() as usize,
        );
        let o = vigil(&[
            "plot",
            "kernel",
            &file,
            "--kernel",
            k,
            "--phi-deg",
            phi,
            "--out",
            svg.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let text = read(&svg);
        let rects = data_rects(&text);
        let (top, bottom): (Vec<SvgRect>, Vec<SvgRect>) =
            rects.into_iter().partition(|r| r.1 < 600.0);
        // Viridis at 0 (no rod angle kept), as the legend's first swatch; the slice's kept.
        let (none, kept_slice) = ("#440154", "#56B4E9");
        if name == "rectangle" {
            assert_eq!(
                s["keepable_fraction"].as_f64(),
                Some(0.0),
                "nothing is kept"
            );
            assert!(
                !top.is_empty() && top.iter().all(|r| r.4 == none),
                "{top:?}"
            );
            assert!(!bottom.is_empty() && bottom.iter().all(|r| r.4 != kept_slice));
            continue;
        }
        let top = kernel_columns(&top, nx);
        let bottom = kernel_columns(&bottom, nx);
        // Every lattice column of these rooms is a target position: ny full rows.
        assert_eq!(top.len(), ny, "{name}: rows");
        assert_eq!(bottom.len(), ny, "{name}: rows of the slice");
        assert!(
            top.iter().chain(&bottom).all(|r| r.len() == nx),
            "{name}: columns"
        );
        let cols = (nx * ny) as f64;
        let keepable = top.iter().flatten().filter(|c| *c != none).count() as f64 / cols;
        let expected = s["keepable_fraction"].as_f64().unwrap();
        assert!(
            (keepable - expected).abs() < 1e-12,
            "{name}: {keepable} vs {expected}"
        );
        let mut kept = 0;
        for (rt, rb) in top.iter().zip(&bottom) {
            for (ct, cb) in rt.iter().zip(rb) {
                if cb == kept_slice {
                    kept += 1;
                    assert_ne!(ct, none, "{name}: kept in the slice, no angle kept above");
                }
            }
        }
        let d = json(&["decompose", &file, "--format", "json"]);
        assert!(
            kept > 0 && (kept as f64) < cols,
            "{name}: the slice has both states ({kept})"
        );
        // The labels of the outlined regions: every region with eliminated cells, with
        // their number.
        let mut expected_labels = std::collections::BTreeMap::<u64, usize>::new();
        for c in d["eliminated"].as_array().unwrap() {
            *expected_labels
                .entry(c["region"].as_u64().unwrap())
                .or_default() += 1;
        }
        let mut labels: Vec<String> = texts(&text)
            .into_iter()
            .filter(|t| t.starts_with('R') && t.ends_with("✕)"))
            .collect();
        labels.sort();
        let mut want: Vec<String> = expected_labels
            .iter()
            .map(|(r, n)| format!("R{r} ({n}✕)"))
            .collect();
        want.sort();
        assert!(!want.is_empty());
        assert_eq!(labels, want, "{name}: outlined regions");
    }
}

/// `--slice time` draws the time to loss at the slice's angle: its blocked (grey) target
/// positions are exactly those of the kept/lost slice (both from the clearance, drawn by
/// two different paths), the free ones are shaded (more than two colours: T is graded),
/// and the legend's top key is T_max = (⌈H/Δt⌉ + 1)·Δt, computed here from `synthesize`'s
/// time step and the default horizon H = 10.
#[test]
fn kernel_figure_draws_the_time_to_loss_on_request() {
    let dir = tmp("plot-kernel-time");
    let file = problem("nonconvex-corner.toml");
    // `synthesize FILE --format json --out K --cell 0.25 --angles 48`, shared with
    // `kernel_figure_shows_the_kernels_fractions_slice_and_eliminated_regions`.
    let (k, s) = crate::common::nonconvex_coarse_kernel();
    let k = k.to_str().unwrap();
    let nx = s["resolution"]["nx"].as_u64().unwrap() as usize;
    let dt = s["resolution"]["time_step"].as_f64().unwrap();
    let mut panels = Vec::new();
    for shows in ["kept", "time"] {
        let svg = dir.join(format!("{shows}.svg"));
        let mut a = vec!["plot", "kernel", &file, "--kernel", k, "--phi-deg", "90"];
        a.extend(["--slice", shows, "--out", svg.to_str().unwrap()]);
        let o = vigil(&a);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let text = read(&svg);
        let bottom: Vec<SvgRect> = data_rects(&text)
            .into_iter()
            .filter(|r| r.1 >= 600.0)
            .collect();
        panels.push((kernel_columns(&bottom, nx), texts(&text)));
    }
    let (kept, time) = (&panels[0].0, &panels[1].0);
    let grey = "#EEEEEE";
    assert_eq!(kept.len(), time.len());
    let mut shades = std::collections::BTreeSet::new();
    for (rk, rt) in kept.iter().zip(time) {
        assert_eq!(rk.len(), rt.len());
        for (ck, ct) in rk.iter().zip(rt) {
            assert_eq!(ck == grey, ct == grey, "blocked in one slice only");
            if ct != grey {
                shades.insert(ct.clone());
            }
        }
    }
    assert!(shades.len() > 2, "{shades:?}");
    let t_max = ((10.0 / dt).ceil() + 1.0) * dt;
    let key = format!("T = {t_max:.3}: not lost within the horizon");
    assert!(panels[1].1.contains(&key), "{key} not in {:?}", panels[1].1);
    assert!(!panels[0].1.contains(&key));
}
