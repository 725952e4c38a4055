//! `bridgedyn plot`: the figures hold the data they claim to draw.
//!
//! Each SVG is parsed as XML (roxmltree is strict), its data polylines are
//! matched to the CSV or MCAP they were drawn from, read here independently
//! of the plotting code: one line per series, as many vertices as data
//! points, the extremes named in each line's `<title>` equal to the data's,
//! and every vertex where the panel's own tick labels put its value, within
//! the one-pixel rounding of the SVG backend.

mod common;

use common::{bridgedyn, json_doc, ok, scratch_dir, succeeded};
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A data point (x, y).
type Point = (f64, f64);
/// One line's data.
type Curve = Vec<Point>;

fn scratch(name: &str) -> PathBuf {
    scratch_dir("cli_plot").join(name)
}

/// One data line of a figure.
#[derive(Debug)]
struct Line {
    panel: usize,
    title: String,
    dashed: bool,
    stroke: String,
    pixels: Vec<(f64, f64)>,
}

/// The data lines of the SVG at `path`, and all its text.
fn lines_of(path: &Path) -> (Vec<Line>, Vec<String>) {
    let text = std::fs::read_to_string(path).unwrap();
    let doc = roxmltree::Document::parse(&text).expect("the SVG is well-formed XML");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    let mut lines = Vec::new();
    for node in doc.descendants().filter(|n| n.has_tag_name("polyline")) {
        let wide = node.attribute("stroke-width") == Some("2");
        if node.attribute("class") != Some("series") {
            assert!(!wide, "a 2 px polyline without the series class");
            continue;
        }
        let pixels = node
            .attribute("points")
            .unwrap()
            .split_whitespace()
            .map(|pair| {
                let (x, y) = pair.split_once(',').unwrap();
                (x.parse().unwrap(), y.parse().unwrap())
            })
            .collect();
        let title = node
            .children()
            .find(|c| c.has_tag_name("title"))
            .and_then(|t| t.text())
            .unwrap_or_default()
            .to_string();
        lines.push(Line {
            panel: node.attribute("data-panel").unwrap().parse().unwrap(),
            title,
            dashed: node.attribute("stroke-dasharray").is_some(),
            stroke: node.attribute("stroke").unwrap().to_string(),
            pixels,
        });
    }
    let texts = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text().map(|t| t.trim().to_string()))
        .collect();
    (lines, texts)
}

/// The number after `word ` in a line's title ("... max 1.23 at x = 0.5").
fn titled(title: &str, word: &str) -> (f64, f64) {
    let rest = &title[title.find(&format!(" {word} ")).unwrap() + word.len() + 2..];
    let mut parts = rest.split_whitespace();
    let value = parts.next().unwrap().parse().unwrap();
    let at = parts.nth(3).unwrap().trim_end_matches(';').parse().unwrap();
    (value, at)
}

/// Asserts that `line` draws `data` (sorted by x): count, extremes, and the
/// pixel map `map` of its panel.
fn assert_draws(line: &Line, data: &[(f64, f64)], map: &PixelMap) {
    assert_eq!(line.pixels.len(), data.len(), "{}", line.title);
    let max = data
        .iter()
        .copied()
        .reduce(|a, b| if b.1 > a.1 { b } else { a })
        .unwrap();
    let min = data
        .iter()
        .copied()
        .reduce(|a, b| if b.1 < a.1 { b } else { a })
        .unwrap();
    assert_eq!(titled(&line.title, "max"), (max.1, max.0), "{}", line.title);
    assert_eq!(titled(&line.title, "min"), (min.1, min.0), "{}", line.title);
    for (&(x, y), &(px, py)) in data.iter().zip(&line.pixels) {
        let (ex, ey) = map.pixel(x, y);
        assert!(
            (px - ex).abs() <= 2.0 && (py - ey).abs() <= 2.0,
            "{}: ({x}, {y}) drawn at ({px}, {py}), expected ({ex:.1}, {ey:.1})",
            line.title
        );
    }
}

/// The affine data-to-pixel map of a panel's axes.
struct PixelMap {
    x: (f64, f64),
    y: (f64, f64),
}

impl PixelMap {
    /// Fitted through the outermost tick labels of each axis: what a reader
    /// of the figure would measure against. Every other tick must lie on it.
    fn from_ticks(ticks: &Ticks) -> Self {
        let axis = |marks: &[Point]| {
            assert!(marks.len() >= 3, "an axis with {} tick labels", marks.len());
            let lo = marks
                .iter()
                .copied()
                .reduce(|a, b| if b.0 < a.0 { b } else { a })
                .unwrap();
            let hi = marks
                .iter()
                .copied()
                .reduce(|a, b| if b.0 > a.0 { b } else { a })
                .unwrap();
            let slope = (hi.1 - lo.1) / (hi.0 - lo.0);
            let map = (slope, lo.1 - slope * lo.0);
            for &(value, pixel) in marks {
                assert!(
                    (map.0 * value + map.1 - pixel).abs() <= 1.0,
                    "tick {value} at {pixel} is off its axis"
                );
            }
            map
        };
        Self {
            x: axis(&ticks.x),
            y: axis(&ticks.y),
        }
    }

    fn pixel(&self, x: f64, y: f64) -> Point {
        (self.x.0 * x + self.x.1, self.y.0 * y + self.y.1)
    }
}

/// A panel's numeric tick labels: (value, pixel) along x and along y.
#[derive(Default)]
struct Ticks {
    x: Vec<Point>,
    y: Vec<Point>,
}

/// The tick labels of each panel of the SVG at `path`. plotters writes a
/// panel's axis labels before its data lines: y labels right-aligned at the
/// tick's height, x labels centred under the tick.
fn ticks_of(path: &Path) -> Vec<Ticks> {
    let text = std::fs::read_to_string(path).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let mut panels: Vec<Ticks> = Vec::new();
    let mut pending = Ticks::default();
    for node in doc.descendants() {
        if node.has_tag_name("polyline") {
            if let Some(p) = node.attribute("data-panel")
                && p.parse::<usize>().unwrap() == panels.len()
            {
                panels.push(std::mem::take(&mut pending));
            }
            continue;
        }
        if !node.has_tag_name("text") || node.attribute("transform").is_some() {
            continue;
        }
        let Some(value) = node.text().and_then(|t| t.trim().parse::<f64>().ok()) else {
            continue;
        };
        let at = |name: &str| node.attribute(name).unwrap().parse::<f64>().unwrap();
        match (node.attribute("text-anchor"), node.attribute("dy")) {
            (Some("end"), _) => pending.y.push((value, at("y"))),
            (Some("middle"), Some("0.76em")) => pending.x.push((value, at("x"))),
            _ => {}
        }
    }
    panels
}

/// Checks every panel of the SVG at `svg` (whose data lines are `lines`)
/// against `expected[panel][series]`, on the map its tick labels give.
fn assert_figure(svg: &Path, lines: &[Line], expected: &[Vec<Curve>]) {
    let total: usize = expected.iter().map(Vec::len).sum();
    assert_eq!(lines.len(), total, "data lines in the SVG");
    let ticks = ticks_of(svg);
    assert_eq!(ticks.len(), expected.len(), "panels with tick labels");
    for (panel, series) in expected.iter().enumerate() {
        let drawn: Vec<&Line> = lines.iter().filter(|l| l.panel == panel).collect();
        assert_eq!(drawn.len(), series.len(), "lines in panel {panel}");
        let map = PixelMap::from_ticks(&ticks[panel]);
        assert!(map.x.0 > 0.0 && map.y.0 < 0.0, "x grows right, y up");
        for (line, data) in drawn.iter().zip(series) {
            assert_draws(line, data, &map);
        }
    }
}

/// A sweep CSV read by hand: header, rows of fields.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    (header, rows)
}

/// Rows grouped by the columns `by`, in order of first appearance; each
/// group as (x, AFD) and (x, AFM) sorted by x.
fn spectra(
    header: &[String],
    rows: &[Vec<String>],
    x: &str,
    by: &[&str],
) -> (Vec<Curve>, Vec<Curve>) {
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (xc, afd, afm) = (col(x), col("afd_max"), col("afm_max"));
    let by: Vec<usize> = by.iter().map(|b| col(b)).collect();
    let mut order: Vec<Vec<String>> = Vec::new();
    let mut groups: BTreeMap<Vec<String>, (Curve, Curve)> = BTreeMap::new();
    for row in rows {
        let id: Vec<String> = by.iter().map(|&k| row[k].clone()).collect();
        if !order.contains(&id) {
            order.push(id.clone());
        }
        let g = groups.entry(id).or_default();
        let xv: f64 = row[xc].parse().unwrap();
        g.0.push((xv, row[afd].parse().unwrap()));
        g.1.push((xv, row[afm].parse().unwrap()));
    }
    let sorted = |mut v: Vec<(f64, f64)>| {
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        v
    };
    order
        .iter()
        .map(|id| {
            let (d, m) = groups[id].clone();
            (sorted(d), sorted(m))
        })
        .unzip()
}

#[test]
fn spectrum_figure_draws_every_point_of_the_sweep() {
    let csv = scratch("fig02.csv");
    let svg = scratch("fig02.svg");
    ok(&[
        "sweep",
        "configs/paper/fig02.toml",
        "--grid",
        "load.speed_parameter=0.06:0.20:0.01",
        "-o",
        csv.to_str().unwrap(),
    ]);
    ok(&["plot", csv.to_str().unwrap(), "-o", svg.to_str().unwrap()]);
    let (header, rows) = read_csv(&csv);
    assert_eq!(rows.len(), 15 * 3);
    let (afd, afm) = spectra(&header, &rows, "load.speed_parameter", &["y"]);
    let (lines, texts) = lines_of(&svg);
    assert_figure(&svg, &lines, &[afd, afm]);
    for label in ["AFD max", "AFM max", "speed parameter α", "fig02.csv"] {
        assert!(texts.iter().any(|t| t == label), "no text `{label}`");
    }
    for y in ["-0.45", "0", "0.45"] {
        assert!(
            texts.contains(&format!("y/b {y}")),
            "no legend entry for y/b {y}"
        );
    }
}

/// Keeps the first of curves whose AFD and AFM data are identical: such
/// lines would hide each other and are drawn once.
fn drawn_once(afd: Vec<Curve>, afm: Vec<Curve>) -> (Vec<Curve>, Vec<Curve>) {
    let mut kept: Vec<(Curve, Curve)> = Vec::new();
    for pair in afd.into_iter().zip(afm) {
        if !kept.contains(&pair) {
            kept.push(pair);
        }
    }
    kept.into_iter().unzip()
}

/// A sweep CSV and the figure drawn from it.
struct Plotted {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
    lines: Vec<Line>,
    texts: Vec<String>,
    svg: PathBuf,
}

/// Sweeps fig06.toml over plate and beam and the speeds 0.10 to 0.20, with
/// `points`, and plots the CSV.
fn plate_and_beam(name: &str, points: &str) -> Plotted {
    let csv = scratch(&format!("{name}.csv"));
    let svg = scratch(&format!("{name}.svg"));
    ok(&[
        "sweep",
        "configs/paper/fig06.toml",
        "--set",
        &format!("output.points={points}"),
        "--grid",
        "bridge.model=plate,beam",
        "--grid",
        "load.speed_parameter=0.10:0.20:0.02",
        "-o",
        csv.to_str().unwrap(),
    ]);
    ok(&["plot", csv.to_str().unwrap(), "-o", svg.to_str().unwrap()]);
    let (header, rows) = read_csv(&csv);
    let (lines, texts) = lines_of(&svg);
    Plotted {
        header,
        rows,
        lines,
        texts,
        svg,
    }
}

#[test]
fn beam_and_plate_are_overlaid_in_one_colour() {
    let Plotted {
        header,
        rows,
        lines,
        texts,
        svg,
    } = plate_and_beam("overlay", "[0.45]");
    let (afd, afm) = spectra(&header, &rows, "load.speed_parameter", &["bridge.model"]);
    assert_figure(&svg, &lines, &[afd, afm]);
    for panel in 0..2 {
        let l: Vec<&Line> = lines.iter().filter(|l| l.panel == panel).collect();
        assert_eq!(
            l.iter().map(|l| l.dashed).collect::<Vec<_>>(),
            [false, true]
        );
        assert_eq!(
            l[0].stroke, l[1].stroke,
            "plate and beam of a case share a colour"
        );
    }
    assert!(texts.iter().any(|t| t == "beam, y/b 0.45"), "{texts:?}");
}

#[test]
fn identical_lines_are_drawn_once() {
    let Plotted {
        header,
        rows,
        lines,
        texts,
        svg,
    } = plate_and_beam("identical", "[0.0, 0.45]");
    // Beam theory does not see the point across the width: its two points'
    // rows are identical, so the beam is one line.
    let beam: Vec<&Vec<String>> = rows.iter().filter(|r| r[0] == "beam").collect();
    for pair in beam.chunks(2) {
        assert_eq!(pair[0][3..5], pair[1][3..5], "beam rows at y/b 0 and 0.45");
    }
    let (afd, afm) = spectra(
        &header,
        &rows,
        "load.speed_parameter",
        &["bridge.model", "y"],
    );
    assert_eq!(afd.len(), 4);
    let (afd, afm) = drawn_once(afd, afm);
    assert_eq!(afd.len(), 3);
    assert_figure(&svg, &lines, &[afd, afm]);
    assert!(
        texts.iter().any(|t| t == "beam, y/b 0 or 0.45"),
        "{texts:?}"
    );
    assert!(texts.iter().any(|t| t == "plate, y/b 0.45"), "{texts:?}");
}

#[test]
fn transverse_distribution_is_drawn_against_y() {
    let csv = scratch("fig17.csv");
    let svg = scratch("fig17.svg");
    ok(&[
        "sweep",
        "configs/paper/fig17.toml",
        "-o",
        csv.to_str().unwrap(),
    ]);
    ok(&["plot", csv.to_str().unwrap(), "-o", svg.to_str().unwrap()]);
    let (header, rows) = read_csv(&csv);
    assert_eq!(rows.len(), 21);
    let (afd, afm) = spectra(&header, &rows, "y", &[]);
    let (lines, texts) = lines_of(&svg);
    assert_figure(&svg, &lines, &[afd, afm]);
    assert!(texts.iter().any(|t| t.starts_with("y/b")), "{texts:?}");
}

#[test]
fn an_axis_can_be_chosen() {
    let csv = scratch("fig08.csv");
    let svg = scratch("fig08-by-mass.svg");
    ok(&[
        "sweep",
        "configs/paper/fig08.toml",
        "--grid",
        "load.mass_ratio=0.25,0.5,1.0",
        "--grid",
        "load.frequency_ratio=0.2,0.6",
        "-o",
        csv.to_str().unwrap(),
    ]);
    ok(&[
        "plot",
        csv.to_str().unwrap(),
        "--x",
        "load.mass_ratio",
        "-o",
        svg.to_str().unwrap(),
    ]);
    let (header, rows) = read_csv(&csv);
    let (afd, afm) = spectra(
        &header,
        &rows,
        "load.mass_ratio",
        &["load.frequency_ratio", "y"],
    );
    assert_eq!(afd.len(), 2 * 3);
    let (lines, texts) = lines_of(&svg);
    assert_figure(&svg, &lines, &[afd, afm]);
    assert!(texts.iter().any(|t| t == "mass ratio δ₂"));
}

#[test]
fn crowded_spectra_get_a_row_of_panels_per_point() {
    let csv = scratch("fig09.csv");
    let svg = scratch("fig09.svg");
    ok(&[
        "sweep",
        "configs/paper/fig09.toml",
        "-o",
        csv.to_str().unwrap(),
    ]);
    ok(&["plot", csv.to_str().unwrap(), "-o", svg.to_str().unwrap()]);
    let (header, rows) = read_csv(&csv);
    let by = ["load.speed_parameter", "load.mass_ratio", "y"];
    let (afd, afm) = spectra(&header, &rows, "load.frequency_ratio", &by);
    assert_eq!(afd.len(), 2 * 3 * 3);
    // Groups cycle through the points fastest: group g is at point g % 3.
    let mut expected = Vec::new();
    for point in 0..3 {
        for quantity in [&afd, &afm] {
            expected.push(
                quantity
                    .iter()
                    .skip(point)
                    .step_by(3)
                    .cloned()
                    .collect::<Vec<_>>(),
            );
        }
    }
    let (lines, texts) = lines_of(&svg);
    assert_figure(&svg, &lines, &expected);
    for label in [
        "AFD max, y/b -0.45",
        "AFM max, y/b 0",
        "AFM max, y/b 0.45",
        "α 0.174, δ₂ 1.0",
    ] {
        assert!(
            texts.iter().any(|t| t == label),
            "no text `{label}` in {texts:?}"
        );
    }
    // The same case has the same colour at every point.
    let stroke = |panel: usize, k: usize| {
        &lines
            .iter()
            .filter(|l| l.panel == panel)
            .nth(k)
            .unwrap()
            .stroke
    };
    for k in 0..6 {
        assert_eq!(stroke(0, k), stroke(5, k));
    }
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("width=\"1920\""), "two columns of 960 px");
}

#[test]
fn history_figure_draws_the_run_and_its_peaks() {
    let mcap = scratch("fig11.mcap");
    let summary = scratch("fig11.json");
    let svg = scratch("fig11.svg");
    ok(&[
        "run",
        "configs/paper/fig11.toml",
        "-o",
        mcap.to_str().unwrap(),
        "--summary",
        summary.to_str().unwrap(),
    ]);
    ok(&["plot", mcap.to_str().unwrap(), "-o", svg.to_str().unwrap()]);
    let (vehicle, midspan) = common::run_messages(&mcap);
    let f = |v: &Value| v.as_f64().unwrap();
    let force: Vec<(f64, f64)> = vehicle
        .iter()
        .map(|m| (f(&m["x"]), f(&m["interaction_force"])))
        .collect();
    let mut afs = Vec::new();
    for k in 0..3 {
        for q in ["afm", "afd"] {
            afs.push(
                midspan
                    .iter()
                    .map(|m| (f(&m["x"]), f(&m["points"][k][q])))
                    .collect::<Vec<_>>(),
            );
        }
    }
    let (lines, texts) = lines_of(&svg);
    assert_figure(&svg, &lines, &[vec![force], afs]);
    // The drawn extremes are the run's peaks, found on the continuous solution.
    let peaks: Value = serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    assert_eq!(
        titled(&lines[0].title, "max").0,
        f(&peaks["interaction_force"]["max"])
    );
    for k in 0..3 {
        let p = &peaks["points"][k];
        assert_eq!(titled(&lines[1 + 2 * k].title, "max").0, f(&p["afm_max"]));
        assert_eq!(titled(&lines[2 + 2 * k].title, "max").0, f(&p["afd_max"]));
        assert!(lines[2 + 2 * k].dashed && !lines[1 + 2 * k].dashed);
    }
    for label in [
        "Fig. 11: beam-and-slab bridge, eccentric load",
        "R/(Mg)",
        "load position x/a",
        "AFM, y/b 0.45",
        "AFD, y/b -0.45",
        // The case under the title, and contact loss marked where the
        // summary puts it.
        "α 0.174 · δ₁ 0.6 · δ₂ 1 · δ₃ 0 · lane c/b 0.45 · patch e/a 0.025 · plate, 5 modes",
        &format!("R < 0 from x/a = {:.4}", f(&peaks["x_at_contact_lost"])),
    ] {
        assert!(
            texts.iter().any(|t| t == label),
            "no text `{label}` in {texts:?}"
        );
    }
}

#[test]
fn a_config_is_plotted_as_its_output_would_be() {
    let mcap = scratch("fig13.mcap");
    let from_mcap = scratch("fig13-from-mcap.svg");
    let from_config = scratch("fig13-from-config.svg");
    ok(&[
        "run",
        "configs/paper/fig13.toml",
        "-o",
        mcap.to_str().unwrap(),
    ]);
    ok(&[
        "plot",
        mcap.to_str().unwrap(),
        "-o",
        from_mcap.to_str().unwrap(),
    ]);
    ok(&[
        "plot",
        "configs/paper/fig13.toml",
        "-o",
        from_config.to_str().unwrap(),
    ]);
    assert_eq!(
        std::fs::read(&from_mcap).unwrap(),
        std::fs::read(&from_config).unwrap()
    );

    let csv = scratch("fig03.csv");
    let from_csv = scratch("fig03-from-csv.svg");
    ok(&[
        "sweep",
        "configs/paper/fig03.toml",
        "-o",
        csv.to_str().unwrap(),
    ]);
    ok(&[
        "plot",
        csv.to_str().unwrap(),
        "--title",
        "Fig. 3: amplification spectra, beam-and-slab bridge, load along y = 0",
        "-o",
        from_csv.to_str().unwrap(),
    ]);
    for jobs in ["1", "2"] {
        let from_config = scratch(&format!("fig03-jobs{jobs}.svg"));
        ok(&[
            "plot",
            "configs/paper/fig03.toml",
            "--jobs",
            jobs,
            "-o",
            from_config.to_str().unwrap(),
        ]);
        assert_eq!(
            std::fs::read(&from_csv).unwrap(),
            std::fs::read(&from_config).unwrap()
        );
    }
}

#[test]
fn several_inputs_go_to_a_folder_with_pngs() {
    let folder = scratch("figures");
    let _ = std::fs::remove_dir_all(&folder);
    let report = ok(&[
        "plot",
        "configs/paper/fig12.toml",
        "configs/paper/fig18.toml",
        "--png",
        "-o",
        folder.to_str().unwrap(),
    ]);
    assert_eq!(report.lines().count(), 2, "{report}");
    // Again, into a new folder named with a trailing slash: the same bytes.
    let again = scratch("figures-again");
    let _ = std::fs::remove_dir_all(&again);
    ok(&[
        "plot",
        "configs/paper/fig12.toml",
        "--png",
        "-o",
        &format!("{}/", again.display()),
    ]);
    for name in ["fig12.svg", "fig12.png"] {
        assert!(
            std::fs::read(folder.join(name)).unwrap() == std::fs::read(again.join(name)).unwrap(),
            "{name} differs between two runs"
        );
    }
    for stem in ["fig12", "fig18"] {
        let svg = std::fs::read_to_string(folder.join(format!("{stem}.svg"))).unwrap();
        let height: f64 = svg
            .split("height=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        let png = std::fs::read(folder.join(format!("{stem}.png"))).unwrap();
        let image = resvg::tiny_skia::Pixmap::decode_png(&png).expect("a PNG");
        assert_eq!((image.width(), image.height()), (1920, 2 * height as u32));
        // The first line's colour, and dark text, are on the image.
        let has = |r: u8, g: u8, b: u8| {
            image.pixels().iter().any(|p| {
                let c = p.demultiply();
                (c.red(), c.green(), c.blue()) == (r, g, b)
            })
        };
        assert!(
            has(31, 119, 180),
            "{stem}.png has no line in the first colour"
        );
        assert!(has(0, 0, 0), "{stem}.png has no black text or axes");
    }
}

/// Runs `bridgedyn plot ARGS... -o OUT`, asserts exit 2, no OUT, and a
/// message containing `needle`.
fn refused(args: &[&str], needle: &str) {
    let out_path = scratch("refused.svg");
    let _ = std::fs::remove_file(&out_path);
    let out = bridgedyn()
        .arg("plot")
        .args(args)
        .args(["-o", out_path.to_str().unwrap()])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
    assert!(
        stderr.contains(needle),
        "{args:?}: `{needle}` not in: {stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(!out_path.exists(), "{args:?} wrote {}", out_path.display());
}

#[test]
fn unknown_and_empty_inputs_are_refused() {
    const SWEEP_HEADER: &str = "load.speed_parameter,y,afd_max,afm_max";
    let files: [(&str, Vec<u8>, &str); 12] = [
        ("notes.txt", b"hello".to_vec(), "cannot tell what to plot"),
        (
            "empty.csv",
            Vec::new(),
            "nothing to plot: the file is empty",
        ),
        (
            "header.csv",
            format!("{SWEEP_HEADER},x_at_afd_max,x_at_afm_max,r_max,r_min,contact_lost\n")
                .into_bytes(),
            "nothing to plot: the CSV has a header but no rows",
        ),
        (
            "line.csv",
            b"x,y,delta_d,delta_m,delta_my\n0,0,0,0,0\n".to_vec(),
            "not a bridgedyn sweep CSV: no `afd_max` column",
        ),
        (
            "nan.csv",
            format!("{SWEEP_HEADER}\n0.1,0,NaN,1\n0.2,0,1,1\n").into_bytes(),
            "line 2, column `afd_max`: `NaN` is not a finite number",
        ),
        (
            "one.csv",
            format!("{SWEEP_HEADER}\n0.1,0,1.1,1.2\n").into_bytes(),
            "nothing to plot: no column varies",
        ),
        (
            "huge.csv",
            format!("{SWEEP_HEADER}\n0.1,0,1.7e308,1\n0.2,0,1,1\n").into_bytes(),
            "holds the point (0.1, 1.7e308); bridgedyn draws finite values up to 1e300",
        ),
        (
            "twice.csv",
            format!("{SWEEP_HEADER}\n0.1,0,1,1\n0.2,0,1,1\n0.1,-0,2,2\n").into_bytes(),
            "lines 2 and 4 are the same case at load.speed_parameter = 0.1",
        ),
        (
            "comma.csv",
            format!("{SWEEP_HEADER}\n0.1,0,1,1\n\"0,2\",0,1,1\n").into_bytes(),
            "load.speed_parameter varies but `0,2` on line 3 is not a number",
        ),
        ("empty.mcap", Vec::new(), "not a bridgedyn run MCAP"),
        (
            "garbage.mcap",
            b"\x89MCAP0\r\nnot really".to_vec(),
            "not a bridgedyn run MCAP",
        ),
        ("missing.csv", Vec::new(), "cannot read"),
    ];
    for (name, bytes, needle) in &files {
        let path = scratch(name);
        if *name == "missing.csv" {
            let _ = std::fs::remove_file(&path);
        } else {
            std::fs::write(&path, bytes).unwrap();
        }
        refused(&[path.to_str().unwrap()], needle);
    }
    // A sweep's /spectrum MCAP is not a run.
    let spectrum = scratch("spectrum.mcap");
    ok(&[
        "sweep",
        "configs/paper/fig17.toml",
        "-o",
        scratch("spectrum.csv").to_str().unwrap(),
        "--mcap",
        spectrum.to_str().unwrap(),
    ]);
    refused(
        &[spectrum.to_str().unwrap()],
        "no /vehicle messages (topics: /spectrum); a sweep's /spectrum MCAP is plotted from the sweep's CSV",
    );
    let options: [(&[&str], &str); 5] = [
        (
            &["configs/paper/fig11.toml", "--set", "load.mass_ratio=-1"],
            "load.mass_ratio",
        ),
        (
            &["configs/paper/fig03.toml", "--x", "load.lane"],
            "--x load.lane: not a column",
        ),
        (
            &["configs/paper/fig11.toml", "--x", "y"],
            "--x y: applies to sweeps",
        ),
        (
            &["configs/paper/fig06.toml", "--x", "bridge.model"],
            "--x bridge.model: its values are not all numbers: `plate` on line 2",
        ),
        (
            &["configs/paper/fig17.toml", "--x", "load.speed_parameter"],
            "--x load.speed_parameter: it takes one value only (0.174)",
        ),
    ];
    for (args, needle) in options {
        refused(args, needle);
    }
}

#[test]
fn a_damaged_mcap_is_refused() {
    let good = scratch("good.mcap");
    ok(&[
        "run",
        "configs/paper/fig11.toml",
        "-o",
        good.to_str().unwrap(),
    ]);
    let bytes = std::fs::read(&good).unwrap();
    // One flipped bit in every 997th byte of the file, one file each: the
    // chunk and data-section checksums catch every one of them.
    let damaged = scratch("damaged.mcap");
    for at in (8..bytes.len() - 8).step_by(997) {
        let mut copy = bytes.clone();
        copy[at] ^= 0x10;
        std::fs::write(&damaged, &copy).unwrap();
        let out = bridgedyn()
            .args(["plot", damaged.to_str().unwrap(), "-o"])
            .arg(scratch("damaged.svg"))
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "byte {at}: {stderr}");
        assert!(
            stderr.contains("not a bridgedyn run MCAP"),
            "byte {at}: {stderr}"
        );
    }
}

#[test]
fn titles_with_control_characters_still_make_xml() {
    let svg = scratch("control.svg");
    ok(&[
        "plot",
        "configs/paper/fig17.toml",
        "--title",
        "Fig. 17 \u{1} & <b>",
        "-o",
        svg.to_str().unwrap(),
    ]);
    let (_, texts) = lines_of(&svg);
    assert!(
        texts.contains(&"Fig. 17 \u{FFFD} & <b>".to_string()),
        "{texts:?}"
    );
}

#[test]
fn crowded_legends_say_what_they_leave_out() {
    let mcap = scratch("many-points.mcap");
    ok(&[
        "run",
        "configs/paper/fig17.toml",
        "-o",
        mcap.to_str().unwrap(),
    ]);
    let svg = scratch("many-points.svg");
    let out =
        succeeded(bridgedyn().args(["plot", mcap.to_str().unwrap(), "-o", svg.to_str().unwrap()]));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains(
            "panel \"AF (midspan)\" has 42 lines: the legend lists 39 and the 20 colours repeat"
        ),
        "{stderr}"
    );
    let (lines, texts) = lines_of(&svg);
    assert_eq!(lines.len(), 1 + 42, "every line is drawn");
    assert!(
        texts.contains(&"… and 3 more (hover a line)".to_string()),
        "{texts:?}"
    );
    let legend = texts
        .iter()
        .filter(|t| t.starts_with("AFM, y/b") || t.starts_with("AFD, y/b"))
        .count();
    assert_eq!(legend, 39);
}

#[test]
fn bad_outputs_are_refused_before_any_work() {
    let out = bridgedyn()
        .args([
            "plot",
            "configs/paper/fig11.toml",
            "-o",
            scratch("fig11.png").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("name it *.svg"));
    // Two inputs with one stem would overwrite each other.
    let folder = scratch("clash");
    let out = bridgedyn()
        .args([
            "plot",
            "configs/paper/fig11.toml",
            "configs/paper/fig11.toml",
            "-o",
        ])
        .arg(&folder)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("would both be drawn to"));
    // When one input fails, no figure is written.
    let folder = scratch("partial");
    let _ = std::fs::remove_dir_all(&folder);
    let bad = scratch("bad.csv");
    std::fs::write(&bad, "a,b\n").unwrap();
    let out = bridgedyn()
        .args(["plot", "configs/paper/fig11.toml"])
        .arg(&bad)
        .arg("-o")
        .arg(&folder)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(!folder.join("fig11.svg").exists());
    // When a later target cannot be written, the earlier ones are not either.
    let folder = scratch("blocked");
    let _ = std::fs::remove_dir_all(&folder);
    std::fs::create_dir_all(folder.join("fig18.svg")).unwrap();
    let out = bridgedyn()
        .args([
            "plot",
            "configs/paper/fig17.toml",
            "configs/paper/fig18.toml",
            "--png",
            "-o",
        ])
        .arg(&folder)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("fig18.svg: it is a folder"));
    let left: Vec<_> = std::fs::read_dir(&folder)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(left, ["fig18.svg"], "nothing written, no temporary files");
}

/// Follows a Foxglove message path such as `/midspan.points[2].afm` into a
/// message of its topic.
fn resolve<'a>(message: &'a Value, fields: &str) -> Option<&'a Value> {
    fields
        .split('.')
        .try_fold(message, |v, part| match part.split_once('[') {
            Some((name, index)) => v
                .get(name)?
                .get(index.trim_end_matches(']').parse::<usize>().ok()?),
            None => v.get(part),
        })
}

#[test]
fn foxglove_layout_plots_channels_a_run_writes() {
    let layout: Value =
        serde_json::from_str(&std::fs::read_to_string("configs/foxglove/bridgedyn.json").unwrap())
            .unwrap();
    let mcap = scratch("layout.mcap");
    ok(&[
        "run",
        "configs/paper/fig11.toml",
        "-o",
        mcap.to_str().unwrap(),
    ]);
    let (vehicle, midspan) = common::run_messages(&mcap);
    // A multi-axle run writes the same channels, with more wheels and DOFs.
    let semi = scratch("layout-semi.mcap");
    ok(&[
        "run",
        "configs/vehicles/tractor-semitrailer.toml",
        "-o",
        semi.to_str().unwrap(),
    ]);
    let (semi_vehicle, semi_midspan) = common::run_messages(&semi);
    let panels = layout["configById"].as_object().unwrap();
    assert!(panels.len() >= 3);
    let mut plotted = Vec::new();
    for (id, config) in panels {
        assert!(id.starts_with("Plot!"), "{id}");
        // Without a custom x axis Foxglove ignores xAxisPath and plots
        // against time.
        assert_eq!(config["xAxisVal"], "custom", "{id}");
        assert_eq!(config["xAxisPath"]["enabled"], true, "{id}");
        for path in config["paths"].as_array().unwrap() {
            assert_eq!(path["enabled"], true, "{id}");
            assert_eq!(path["timestampMethod"], "receiveTime", "{id}");
        }
        let x = config["xAxisPath"]["value"].as_str().unwrap();
        let ys: Vec<&str> = config["paths"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p["value"].as_str().unwrap())
            .collect();
        for path in std::iter::once(x).chain(ys.iter().copied()) {
            let (topic, fields) = path.split_once('.').unwrap();
            let samples = match topic {
                "/vehicle" => [
                    &vehicle[vehicle.len() / 2],
                    &semi_vehicle[semi_vehicle.len() / 2],
                ],
                "/midspan" => [
                    &midspan[midspan.len() / 2],
                    &semi_midspan[semi_midspan.len() / 2],
                ],
                other => panic!("{id} plots {other}, which a run does not write"),
            };
            for sample in samples {
                assert!(
                    resolve(sample, fields).is_some_and(Value::is_number),
                    "{id}: {path} is not a number in a {topic} message"
                );
            }
            assert_eq!(
                topic,
                x.split_once('.').unwrap().0,
                "{id}: x and y from one topic"
            );
        }
        plotted.extend(ys);
    }
    for needed in [
        "/vehicle.interaction_force",
        "/vehicle.wheels[0].force",
        "/midspan.points[0].afm",
        "/midspan.points[0].afd",
    ] {
        assert!(
            plotted.contains(&needed),
            "the layout does not plot {needed}"
        );
    }
    // The layout tree names only panels that exist.
    fn leaves(node: &Value, out: &mut Vec<String>) {
        match node {
            Value::String(id) => out.push(id.clone()),
            Value::Object(split) => {
                leaves(&split["first"], out);
                leaves(&split["second"], out);
            }
            other => panic!("a layout node {other}"),
        }
    }
    let mut ids = Vec::new();
    leaves(&layout["layout"], &mut ids);
    ids.sort();
    let mut defined: Vec<String> = panels.keys().cloned().collect();
    defined.sort();
    assert_eq!(ids, defined);
}

#[test]
fn shipped_figures_are_the_rendered_paper_set() {
    let mut configs: Vec<String> = std::fs::read_dir("configs/paper")
        .unwrap()
        .map(|e| e.unwrap().path().to_string_lossy().into_owned())
        .filter(|p| p.ends_with(".toml"))
        .collect();
    configs.sort();
    let folder = scratch("paper-set");
    let _ = std::fs::remove_dir_all(&folder);
    let mut args = vec!["plot".to_string()];
    args.extend(configs.iter().cloned());
    args.extend(["-o".into(), folder.to_string_lossy().into_owned()]);
    ok(&args.iter().map(String::as_str).collect::<Vec<_>>());
    let mut shipped: Vec<String> = std::fs::read_dir("docs/figures")
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".svg"))
        .collect();
    shipped.sort();
    let expected: Vec<String> = configs
        .iter()
        .map(|c| {
            format!(
                "{}.svg",
                Path::new(c).file_stem().unwrap().to_string_lossy()
            )
        })
        .collect();
    assert_eq!(
        shipped, expected,
        "docs/figures holds one SVG per paper config"
    );
    for name in &expected {
        let fresh = std::fs::read(folder.join(name)).unwrap();
        let old = std::fs::read(Path::new("docs/figures").join(name)).unwrap();
        assert!(
            fresh == old,
            "docs/figures/{name} is stale: rerun `cargo run --release -- plot configs/paper/*.toml -o docs/figures`"
        );
    }
}

/// A `stats` CSV: the mean, p05 and p95 of AFM (then AFD) against the swept
/// key, each line drawn where its CSV column puts it, and the truck
/// allowances of `bridgedyn allowances` for `--bridge` as level lines
/// across the range (not the fatigue or deck-joint ones).
#[test]
fn a_stats_figure_draws_its_columns_and_the_allowances() {
    let (csv, svg) = (scratch("stats.csv"), scratch("stats.svg"));
    let mut text = String::from("vehicle.speed,y");
    for q in ["afd_max", "afm_max", "r_max", "axle_force_max"] {
        for s in ["count", "mean", "std", "min", "p05", "p50", "p95", "max"] {
            text.push_str(&format!(",{q}_{s}"));
        }
    }
    text.push('\n');
    let rows = [(10.0, 1.10, 1.20), (20.0, 1.30, 1.45), (30.0, 1.25, 1.35)];
    for (v, d, m) in rows {
        let stats = |mean: f64| {
            format!(
                "3,{mean},0.1,{},{},{mean},{},{}",
                mean - 0.1,
                mean - 0.09,
                mean + 0.09,
                mean + 0.1
            )
        };
        text.push_str(&format!(
            "{v},0,{},{},{},{}\n",
            stats(d),
            stats(m),
            stats(1.0),
            stats(1.0)
        ));
    }
    std::fs::write(&csv, &text).unwrap();
    let bridge = "configs/vehicles/tractor-semitrailer.toml";
    ok(&[
        "plot",
        csv.to_str().unwrap(),
        "-o",
        svg.to_str().unwrap(),
        "--bridge",
        bridge,
    ]);
    let allowances = json_doc("allowances", &[bridge]);
    let levels: Vec<f64> = allowances["allowances"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|a| {
            let applies = a["applies_to"].as_str().unwrap();
            !applies.contains("fatigue and fracture") && !applies.starts_with("deck joints")
        })
        .map(|a| a["factor"].as_f64().unwrap())
        .collect();
    assert_eq!(levels.len(), 3);
    let panel = |mean: &dyn Fn(usize) -> f64| -> Vec<Curve> {
        let mut curves: Vec<Curve> = [0.0, -0.09, 0.09]
            .iter()
            .map(|shift| {
                rows.iter()
                    .enumerate()
                    .map(|(k, r)| (r.0, mean(k) + shift))
                    .collect()
            })
            .collect();
        curves.extend(levels.iter().map(|&f| vec![(10.0, f), (30.0, f)]));
        curves
    };
    let (lines, texts) = lines_of(&svg);
    assert_figure(
        &svg,
        &lines,
        &[panel(&|k| rows[k].2), panel(&|k| rows[k].1)],
    );
    for label in [
        "mean, y/b 0",
        "p05, y/b 0",
        "p95, y/b 0",
        "AASHTO LRFD 1.330",
    ] {
        assert!(texts.iter().any(|t| t == label), "no text `{label}`");
    }
    // Without a bridge, only AASHTO LRFD's, which do not depend on it.
    let alone = scratch("stats-alone.svg");
    ok(&["plot", csv.to_str().unwrap(), "-o", alone.to_str().unwrap()]);
    let (lines, _) = lines_of(&alone);
    assert_eq!(lines.len(), 2 * (3 + 1));
}

/// Every shipped config with a vehicle is drawn from its config, as its
/// run: each figure's first line is the run's total contact force, its
/// extremes named as the run's summary gives them.
#[test]
fn every_shipped_vehicle_config_is_drawn() {
    let folder = scratch("shipped");
    let _ = std::fs::remove_dir_all(&folder);
    let mut configs: Vec<String> = ["configs/vehicles", "configs/verification"]
        .iter()
        .flat_map(|dir| std::fs::read_dir(dir).unwrap())
        .map(|entry| entry.unwrap().path().display().to_string())
        .filter(|path| path.ends_with(".toml"))
        .collect();
    configs.sort();
    assert!(configs.len() >= 8, "{configs:?}");
    let mut args = vec!["plot"];
    args.extend(configs.iter().map(String::as_str));
    args.extend(["-o", folder.to_str().unwrap()]);
    let report = ok(&args);
    assert_eq!(report.lines().count(), configs.len(), "{report}");
    for config in &configs {
        let stem = Path::new(config).file_stem().unwrap().to_str().unwrap();
        let (lines, _) = lines_of(&folder.join(format!("{stem}.svg")));
        assert!(lines.len() >= 2, "{config}: {} lines", lines.len());
        let summary = json_doc("run", &[config.as_str()]);
        let force = &summary["interaction_force"];
        let title = &lines[0].title;
        // The drawn peak is the recorded sample of the run's peak, read at
        // a kink of a measured profile 1 nm inside the step that holds it
        // (`road::Surface::at_within`): equal within the peak's estimate.
        for key in ["max", "min"] {
            let (value, error) = (
                force[key].as_f64().unwrap(),
                force[format!("{key}_error")].as_f64().unwrap(),
            );
            let drawn = titled(title, key).0;
            assert!(
                (drawn - value).abs() <= error,
                "{config}: {key} {value} drawn {drawn}: {title}"
            );
        }
    }
}
