//! Figures like the thesis's, each written as SVG and as PNG:
//! - `relative_unconstrained`, `relative_constrained`: the relative map as the thesis
//!   draws it (Figs. 6.14/6.15): every state p_r(i,j) an arrow from landmark i (placed
//!   by the GPF's absolute map) with its 1-sigma ellipse at the tip. The unconstrained
//!   arrows miss the landmarks they point at (the map is inconsistent); the constrained
//!   ones close every polygon;
//! - `det_rmf`, `det_gpf`, `det_diff`: evolution of det P_r(i,j) at each RMF update,
//!   of det P_rc(i,j) at each projection and of det P_r - det P_rc (never negative,
//!   eq. 4.40) (Figs. 6.31-6.33); `det_amf`: the AMF landmark determinants (Fig. 6.36);
//! - `absolute_gpf`, `absolute_amf`: the absolute maps with 1-sigma ellipses and the
//!   vehicle track, with the truth where the input has it (Figs. 6.34/6.37).
//!
//! PNG: plotters' bitmap backend draws into an RGB buffer, its text with ab_glyph and
//! the DejaVu Sans font embedded in the binary (tools/oberon/assets/fonts, its
//! Bitstream Vera licence beside it), so no system font is needed; the png crate
//! encodes the buffer. SVG text names the font family only.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use anyhow::Context;
use clap::Args;
use oberon_gpf::mapper::{DetSample, History};
use oberon_gpf::offline::OfflineResult;
use oberon_gpf::Event;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::execute::execute;
use super::filter_args::FilterArgs;

#[derive(Debug, Args)]
pub struct PlotArgs {
    /// JSONL event file or MCAP log.
    #[arg(
        value_name = "FILE",
        conflicts_with = "input",
        required_unless_present = "input"
    )]
    pub file: Option<PathBuf>,
    /// The same as FILE (the older spelling).
    #[arg(long, short = 'i')]
    pub input: Option<PathBuf>,
    /// Directory for the SVG and PNG figures (created if missing).
    #[arg(long, short = 'o', default_value = ".")]
    pub out: PathBuf,
    #[command(flatten)]
    pub filter: FilterArgs,
}

pub fn run(args: PlotArgs) -> anyhow::Result<()> {
    let Some(input) = args.file.as_ref().or(args.input.as_ref()) else {
        anyhow::bail!("map plot: give the FILE to plot");
    };
    let x = execute(input, &args.filter)?;
    for f in write_all(&args.out, &x.events, &x.result, &x.history)? {
        println!("wrote {}", f.display());
    }
    Ok(())
}

/// DejaVu Sans (Bitstream Vera licence: assets/fonts/DejaVuSans-LICENSE.txt).
static FONT: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");
const FAMILY: &str = "sans-serif";

/// Registers the embedded font once (text layout needs it for both back ends).
fn fonts() -> anyhow::Result<()> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE
        .get_or_init(|| plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).is_ok());
    anyhow::ensure!(ok, "map plot: the embedded font does not load");
    Ok(())
}

type Pt = (f64, f64);
type Res = Result<(), Box<dyn std::error::Error + Send + Sync>>;

/// Points of the 1-sigma ellipse of covariance `cov` (row major) around `c`.
fn ellipse(c: Pt, cov: [f64; 4]) -> Vec<Pt> {
    let (a, b, d) = (cov[0], 0.5 * (cov[1] + cov[2]), cov[3]);
    let tr = 0.5 * (a + d);
    let disc = (0.25 * (a - d) * (a - d) + b * b).sqrt();
    let (l1, l2) = ((tr + disc).max(0.0), (tr - disc).max(0.0));
    let ang = 0.5 * (2.0 * b).atan2(a - d);
    let (s, co) = ang.sin_cos();
    (0..=48)
        .map(|k| {
            let t = std::f64::consts::TAU * f64::from(k) / 48.0;
            let (u, v) = (l1.sqrt() * t.cos(), l2.sqrt() * t.sin());
            (c.0 + co * u - s * v, c.1 + s * u + co * v)
        })
        .collect()
}

/// A data range holding every point with a margin, at equal scale on both axes for a
/// plot area of width/height `aspect`.
fn bounds(
    pts: impl Iterator<Item = Pt>,
    aspect: f64,
) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for (x, y) in pts.filter(|p| p.0.is_finite() && p.1.is_finite()) {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !x0.is_finite() {
        return (-1.0..1.0, -1.0..1.0);
    }
    let (mut w, mut h) = ((x1 - x0).max(1e-3) * 1.1, (y1 - y0).max(1e-3) * 1.1);
    if w / h < aspect {
        w = h * aspect;
    } else {
        h = w / aspect;
    }
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    (cx - w / 2.0..cx + w / 2.0, cy - h / 2.0..cy + h / 2.0)
}

/// A figure that can draw itself on any plotters back end.
trait Figure {
    fn size(&self) -> (u32, u32);
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Res
    where
        DB::ErrorType: 'static;
}

/// Writes `fig` as `dir/name.svg` and `dir/name.png`; returns both paths.
fn write_figure(dir: &Path, name: &str, fig: &impl Figure) -> anyhow::Result<[PathBuf; 2]> {
    let (w, h) = fig.size();
    let svg = dir.join(format!("{name}.svg"));
    {
        let root = SVGBackend::new(&svg, (w, h)).into_drawing_area();
        fig.draw(&root)
            .and_then(|()| root.present().map_err(Into::into))
            .map_err(|e| anyhow::anyhow!("map plot: {}: {e}", svg.display()))?;
    }
    let png = dir.join(format!("{name}.png"));
    let mut buf = vec![0u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        fig.draw(&root)
            .and_then(|()| root.present().map_err(Into::into))
            .map_err(|e| anyhow::anyhow!("map plot: {}: {e}", png.display()))?;
    }
    let file = std::fs::File::create(&png)
        .with_context(|| format!("map plot: cannot create {}", png.display()))?;
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let mut wr = enc
        .write_header()
        .with_context(|| format!("map plot: cannot write {}", png.display()))?;
    wr.write_image_data(&buf)
        .with_context(|| format!("map plot: cannot write {}", png.display()))?;
    wr.finish()
        .with_context(|| format!("map plot: cannot write {}", png.display()))?;
    Ok([svg, png])
}

const BLUE: RGBColor = RGBColor(20, 60, 200);
const RED: RGBColor = RGBColor(200, 40, 40);
const GREEN: RGBColor = RGBColor(30, 140, 30);
const GREY: RGBColor = RGBColor(150, 150, 150);
/// Distinct, dark enough to read on white (after Matplotlib's tab20, its dark half
/// first).
const PALETTE: [RGBColor; 20] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
    RGBColor(0, 0, 128),
    RGBColor(128, 0, 0),
    RGBColor(0, 100, 0),
    RGBColor(255, 0, 255),
    RGBColor(0, 0, 0),
    RGBColor(174, 199, 232),
    RGBColor(255, 187, 120),
    RGBColor(152, 223, 138),
    RGBColor(255, 152, 150),
    RGBColor(197, 176, 213),
];

/// One labelled estimate with its 1-sigma ellipse, optionally drawn as an arrow from
/// `from` (a relative state).
struct Blob {
    label: String,
    from: Option<Pt>,
    p: Pt,
    cov: [f64; 4],
}

/// A map figure: blobs (estimate + ellipse), truth points and tracks.
struct MapFigure<'a> {
    title: &'a str,
    blobs: Vec<Blob>,
    /// Where each landmark is (the relative maps' nodes), labelled.
    nodes: Vec<(String, Pt)>,
    truth: Vec<(String, Pt)>,
    tracks: Vec<(&'a str, RGBColor, Vec<Pt>)>,
}

impl Figure for MapFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (900, 760)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Res
    where
        DB::ErrorType: 'static,
    {
        let (w, h) = self.size();
        let all = self
            .blobs
            .iter()
            .flat_map(|b| ellipse(b.p, b.cov).into_iter().chain(b.from))
            .chain(self.nodes.iter().map(|n| n.1))
            .chain(self.truth.iter().map(|t| t.1))
            .chain(self.tracks.iter().flat_map(|t| t.2.iter().copied()));
        let (xr, yr) = bounds(all, f64::from(w - 90) / f64::from(h - 90));
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(root)
            .caption(self.title, (FAMILY, 20))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(xr, yr)?;
        chart
            .configure_mesh()
            .light_line_style(RGBColor(235, 235, 235))
            .x_desc("x [m]")
            .y_desc("y [m]")
            .label_style((FAMILY, 14))
            .draw()?;
        for (name, color, pts) in &self.tracks {
            let c = *color;
            chart
                .draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(1)))?
                .label(*name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c));
        }
        if !self.truth.is_empty() {
            chart
                .draw_series(
                    self.truth
                        .iter()
                        .map(|t| Cross::new(t.1, 6, BLACK.stroke_width(2))),
                )?
                .label("truth")
                .legend(|(x, y)| Cross::new((x + 10, y), 5, BLACK));
        }
        for (k, b) in self.blobs.iter().enumerate() {
            if let Some(f) = b.from {
                chart.draw_series(std::iter::once(PathElement::new(
                    vec![f, b.p],
                    BLUE.stroke_width(2),
                )))?;
            }
            let s = chart.draw_series(LineSeries::new(ellipse(b.p, b.cov), RED))?;
            if k == 0 {
                s.label("1-sigma ellipse")
                    .legend(|(x, y)| Circle::new((x + 10, y), 5, RED));
            }
            chart.draw_series(std::iter::once(Circle::new(b.p, 3, BLUE.filled())))?;
            // relative states are labelled at the arrow's middle, landmarks beside them
            let at = b
                .from
                .map_or(b.p, |f| (0.5 * (f.0 + b.p.0), 0.5 * (f.1 + b.p.1)));
            chart.draw_series(std::iter::once(
                EmptyElement::at(at)
                    + Text::new(
                        b.label.clone(),
                        if b.from.is_some() { (4, 2) } else { (8, -18) },
                        (FAMILY, 13).into_font().color(&BLACK),
                    ),
            ))?;
        }
        for (label, p) in &self.nodes {
            chart.draw_series(std::iter::once(Circle::new(*p, 5, BLACK.filled())))?;
            chart.draw_series(std::iter::once(
                EmptyElement::at(*p)
                    + Text::new(
                        format!("p{label}"),
                        (7, -20),
                        (FAMILY, 16).into_font().color(&BLACK),
                    ),
            ))?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font((FAMILY, 14))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
        Ok(())
    }
}

/// A determinant-evolution figure: one step series per state.
struct DetFigure<'a> {
    title: &'a str,
    y_desc: &'a str,
    samples: &'a [DetSample],
    t0: f64,
    /// Log scale (determinants); linear for their differences, which may be zero.
    log: bool,
}

impl Figure for DetFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (1000, 600)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Res
    where
        DB::ErrorType: 'static,
    {
        let mut series: BTreeMap<(u32, u32), Vec<Pt>> = BTreeMap::new();
        let keep = |d: f64| d.is_finite() && (!self.log || d > 0.0);
        for s in self.samples.iter().filter(|s| keep(s.det)) {
            let v = series.entry((s.i, s.j)).or_default();
            // a step plot: the determinant holds between updates
            if let Some(&(_, d)) = v.last() {
                v.push((s.t - self.t0, d));
            }
            v.push((s.t - self.t0, s.det));
        }
        let end = self
            .samples
            .iter()
            .map(|s| s.t - self.t0)
            .fold(f64::NEG_INFINITY, f64::max);
        for v in series.values_mut() {
            if let Some(&(t, d)) = v.last() {
                if end > t {
                    v.push((end, d));
                }
            }
        }
        let pts = || series.values().flatten();
        let (tmin, tmax) = pts().fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
            (a.0.min(p.0), a.1.max(p.0))
        });
        let (dmin, dmax) = pts().fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
            (a.0.min(p.1), a.1.max(p.1))
        });
        let tr = if !tmin.is_finite() {
            0.0..1.0
        } else if tmax > tmin {
            tmin..tmax
        } else {
            tmin - 1.0..tmin + 1.0
        };
        root.fill(&WHITE)?;
        let mut builder = ChartBuilder::on(root);
        builder
            .caption(self.title, (FAMILY, 20))
            .margin(12)
            .margin_right(120)
            .x_label_area_size(40)
            .y_label_area_size(80);
        let legend = series.len() <= 24;
        macro_rules! body {
            ($chart:expr) => {{
                let mut chart = $chart;
                chart
                    .configure_mesh()
                    .light_line_style(RGBColor(235, 235, 235))
                    .x_desc("time [s]")
                    .y_desc(self.y_desc)
                    .label_style((FAMILY, 14))
                    .y_label_formatter(&|v| format!("{v:.1e}"))
                    .draw()?;
                for (k, pts) in series.values().enumerate() {
                    let c = PALETTE[k % PALETTE.len()];
                    chart.draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(2)))?;
                }
                if legend {
                    // a key in the right margin, one swatch per state
                    let x = i32::try_from(self.size().0).unwrap_or(1000) - 118;
                    for (k, (i, j)) in series.keys().enumerate() {
                        let c = PALETTE[k % PALETTE.len()];
                        let y = 50 + 22 * i32::try_from(k).unwrap_or(0);
                        let name = if i == j {
                            format!("p{i}")
                        } else {
                            format!("p_r({i},{j})")
                        };
                        root.draw(&PathElement::new(
                            vec![(x, y), (x + 22, y)],
                            c.stroke_width(3),
                        ))?;
                        root.draw(&Text::new(name, (x + 28, y - 7), (FAMILY, 13)))?;
                    }
                }
            }};
        }
        if self.log {
            let dr = if dmin.is_finite() {
                dmin * 0.5..dmax * 2.0
            } else {
                1e-6..1.0
            };
            body!(builder.build_cartesian_2d(tr, dr.log_scale())?);
        } else {
            let dr = if dmin.is_finite() && dmax > dmin {
                let m = 0.05 * (dmax - dmin);
                (dmin - m).min(0.0)..dmax + m
            } else {
                -1.0..1.0
            };
            body!(builder.build_cartesian_2d(tr, dr)?);
        }
        Ok(())
    }
}

/// Writes every figure (SVG and PNG) into `dir`; returns the files written.
pub fn write_all(
    dir: &Path,
    events: &[Event],
    res: &OfflineResult,
    hist: &History,
) -> anyhow::Result<Vec<PathBuf>> {
    fonts()?;
    std::fs::create_dir_all(dir)
        .with_context(|| format!("map plot: cannot create {}", dir.display()))?;
    let mut out = Vec::new();
    let mut truth_lm = Vec::new();
    let mut truth_track = Vec::new();
    let mut t0 = f64::INFINITY;
    for e in events {
        if let Some(t) = e.time() {
            t0 = t0.min(t);
        }
        match *e {
            Event::LandmarkTruth { id, x, y } => truth_lm.push((id.to_string(), (x, y))),
            Event::Truth { x, y, .. } => truth_track.push((x, y)),
            _ => {}
        }
    }
    // a log's events hold only its truth: the first updates count too
    for s in [hist.rmf_det.first(), hist.amf_det.first()]
        .into_iter()
        .flatten()
    {
        t0 = t0.min(s.t);
    }
    if !t0.is_finite() {
        t0 = 0.0;
    }
    // the relative maps drawn from the GPF's absolute positions (the seed's component)
    let at: BTreeMap<u32, Pt> = res
        .gpf
        .landmarks
        .iter()
        .map(|l| (l.id, (l.x, l.y)))
        .collect();
    let nodes: Vec<(String, Pt)> = at.iter().map(|(id, p)| (id.to_string(), *p)).collect();
    let rel = |constrained: bool| -> Vec<Blob> {
        res.gpf
            .relative
            .iter()
            .map(|s| {
                let v = if constrained {
                    (s.constrained.x, s.constrained.y)
                } else {
                    (s.x, s.y)
                };
                let from = at.get(&s.i).copied();
                let o = from.unwrap_or((0.0, 0.0));
                Blob {
                    label: format!("{}-{}", s.i, s.j),
                    from: Some(o),
                    p: (o.0 + v.0, o.1 + v.1),
                    cov: if constrained {
                        s.constrained.cov
                    } else {
                        s.cov
                    },
                }
            })
            .collect()
    };
    let k = res.stats.acrm_obs;
    let titles = [
        format!("Unconstrained relative map after {k} observations (cf. Fig. 6.14)"),
        format!("Constrained relative map after {k} observations (cf. Fig. 6.15)"),
    ];
    for (name, title, constrained) in [
        ("relative_unconstrained", &titles[0], false),
        ("relative_constrained", &titles[1], true),
    ] {
        let fig = MapFigure {
            title,
            blobs: rel(constrained),
            nodes: nodes.clone(),
            truth: Vec::new(),
            tracks: Vec::new(),
        };
        out.extend(write_figure(dir, name, &fig)?);
    }
    for (name, title, y_desc, samples, log) in [
        (
            "det_rmf",
            "det P_r(i,j) in the unconstrained relative map (cf. Fig. 6.31)",
            "det P_r(i,j) [m^4]",
            &hist.rmf_det,
            true,
        ),
        (
            "det_gpf",
            "det P_rc(i,j) in the constrained relative map (cf. Fig. 6.32)",
            "det P_rc(i,j) [m^4]",
            &hist.gpf_det,
            true,
        ),
        (
            "det_diff",
            "det P_r(i,j) - det P_rc(i,j), never negative (cf. Fig. 6.33)",
            "difference [m^4]",
            &hist.det_diff,
            false,
        ),
        (
            "det_amf",
            "det P_ii of the AMF landmarks (cf. Fig. 6.36)",
            "det P_ii [m^4]",
            &hist.amf_det,
            true,
        ),
    ] {
        let fig = DetFigure {
            title,
            y_desc,
            samples,
            t0,
            log,
        };
        out.extend(write_figure(dir, name, &fig)?);
    }
    let blobs = |ls: &[oberon_gpf::AbsoluteLandmark]| -> Vec<Blob> {
        ls.iter()
            .map(|l| Blob {
                label: l.id.to_string(),
                from: None,
                p: (l.x, l.y),
                cov: l.cov,
            })
            .collect()
    };
    let truth_line = ("truth track", GREY, truth_track);
    let gpf_track: Vec<Pt> = res.gpf.track.iter().map(|f| (f.x, f.y)).collect();
    let amf_track: Vec<Pt> = res.amf.track.iter().map(|f| (f.x, f.y)).collect();
    let fig = MapFigure {
        title: "Estimated vehicle and landmark locations, GPF (cf. Fig. 6.34)",
        blobs: blobs(&res.gpf.landmarks),
        nodes: Vec::new(),
        truth: truth_lm.clone(),
        tracks: vec![truth_line.clone(), ("GPF vehicle fixes", RED, gpf_track)],
    };
    out.extend(write_figure(dir, "absolute_gpf", &fig)?);
    let fig = MapFigure {
        title: "Estimated vehicle position and landmark locations, AMF (cf. Fig. 6.37)",
        blobs: blobs(&res.amf.landmarks),
        nodes: Vec::new(),
        truth: truth_lm,
        tracks: vec![truth_line, ("AMF vehicle track", GREEN, amf_track)],
    };
    out.extend(write_figure(dir, "absolute_amf", &fig)?);
    Ok(out)
}
