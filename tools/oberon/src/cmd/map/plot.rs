//! Figures like the thesis's, as SVG (plotters' SVG backend; no fonts needed):
//! - `relative_unconstrained.svg`, `relative_constrained.svg`: the relative map states
//!   p_r(i,j) with 1-sigma ellipses before and after projection (Figs. 6.14/6.15);
//! - `det_rmf.svg`, `det_gpf.svg`, `det_amf.svg`: evolution of det P_r(i,j), of
//!   det P_rc(i,j) at each projection and of the AMF landmark determinants
//!   (Figs. 6.31-6.33);
//! - `absolute_gpf.svg`, `absolute_amf.svg`: the absolute maps with 1-sigma ellipses and
//!   the vehicle track, with the truth where the input has it (Figs. 6.34/6.37).
//!
//! PNG is not written: plotters' bitmap backend needs a font stack (font-kit,
//! freetype) to draw text, too heavy a dependency for this.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::Args;
use oberon_gpf::mapper::{DetSample, History};
use oberon_gpf::offline::OfflineResult;
use oberon_gpf::Event;
use plotters::prelude::*;

use super::run::FilterArgs;

#[derive(Debug, Args)]
pub struct PlotArgs {
    /// JSONL event file or MCAP log.
    #[arg(long, short = 'i')]
    pub input: PathBuf,
    /// Directory for the SVG figures (created if missing).
    #[arg(long, short = 'o', default_value = ".")]
    pub out: PathBuf,
    #[command(flatten)]
    pub filter: FilterArgs,
}

pub fn run(args: PlotArgs) -> anyhow::Result<()> {
    let cfg = args.filter.config()?;
    let (events, res, hist) = super::run::execute(&args.input, &cfg)?;
    for f in write_all(&args.out, &events, &res, &hist)? {
        println!("wrote {}", f.display());
    }
    Ok(())
}

type Pt = (f64, f64);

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

/// A square-ish data range holding every point, with a margin.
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
    // equal scale on both axes for a plot area of width/height `aspect`
    if w / h < aspect {
        w = h * aspect;
    } else {
        h = w / aspect;
    }
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    (cx - w / 2.0..cx + w / 2.0, cy - h / 2.0..cy + h / 2.0)
}

fn err(path: &Path) -> impl Fn(Box<dyn std::error::Error + Send + Sync>) -> anyhow::Error + '_ {
    move |e| anyhow::anyhow!("map plot: {}: {e}", path.display())
}

/// One labelled point with its ellipse.
struct Blob {
    label: String,
    p: Pt,
    cov: [f64; 4],
}

/// A map figure: blobs (estimate + ellipse), optional truth points and tracks.
fn map_figure(
    path: &Path,
    title: &str,
    blobs: &[Blob],
    truth: &[(String, Pt)],
    tracks: &[(&str, RGBColor, Vec<Pt>)],
) -> anyhow::Result<()> {
    let (w, h) = (900u32, 760u32);
    let all = blobs
        .iter()
        .flat_map(|b| ellipse(b.p, b.cov))
        .chain(truth.iter().map(|t| t.1))
        .chain(tracks.iter().flat_map(|t| t.2.iter().copied()))
        .chain(std::iter::once((0.0, 0.0)).filter(|_| blobs.is_empty() && truth.is_empty()));
    let (xr, yr) = bounds(all, f64::from(w - 90) / f64::from(h - 90));
    let root = SVGBackend::new(path, (w, h)).into_drawing_area();
    let e = err(path);
    root.fill(&WHITE).map_err(|x| e(Box::new(x)))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(xr, yr)
        .map_err(|x| e(Box::new(x)))?;
    chart
        .configure_mesh()
        .x_desc("x [m]")
        .y_desc("y [m]")
        .draw()
        .map_err(|x| e(Box::new(x)))?;
    for (name, color, pts) in tracks {
        let c = *color;
        chart
            .draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(1)))
            .map_err(|x| e(Box::new(x)))?
            .label(*name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c));
    }
    if !truth.is_empty() {
        chart
            .draw_series(
                truth
                    .iter()
                    .map(|t| Cross::new(t.1, 5, BLACK.stroke_width(2))),
            )
            .map_err(|x| e(Box::new(x)))?
            .label("truth")
            .legend(|(x, y)| Cross::new((x + 10, y), 5, BLACK));
    }
    let blue = RGBColor(20, 60, 200);
    for (k, b) in blobs.iter().enumerate() {
        let s = chart
            .draw_series(LineSeries::new(ellipse(b.p, b.cov), blue))
            .map_err(|x| e(Box::new(x)))?;
        if k == 0 {
            s.label("estimate, 1-sigma")
                .legend(move |(x, y)| Circle::new((x + 10, y), 4, blue));
        }
        chart
            .draw_series(std::iter::once(Circle::new(b.p, 3, blue.filled())))
            .map_err(|x| e(Box::new(x)))?;
        chart
            .draw_series(std::iter::once(Text::new(
                b.label.clone(),
                b.p,
                ("sans-serif", 12).into_font(),
            )))
            .map_err(|x| e(Box::new(x)))?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(|x| e(Box::new(x)))?;
    root.present().map_err(|x| e(Box::new(x)))?;
    Ok(())
}

/// A determinant-evolution figure: one series per state, log scale.
fn det_figure(path: &Path, title: &str, samples: &[DetSample], t0: f64) -> anyhow::Result<()> {
    let mut series: BTreeMap<(u32, u32), Vec<Pt>> = BTreeMap::new();
    for s in samples.iter().filter(|s| s.det > 0.0 && s.det.is_finite()) {
        let v = series.entry((s.i, s.j)).or_default();
        // a step plot: the determinant holds between updates
        if let Some(&(_, d)) = v.last() {
            v.push((s.t - t0, d));
        }
        v.push((s.t - t0, s.det));
    }
    let pts = || series.values().flatten();
    let (tmin, tmax) = pts().fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
        (a.0.min(p.0), a.1.max(p.0))
    });
    let (dmin, dmax) = pts().fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
        (a.0.min(p.1), a.1.max(p.1))
    });
    let (tr, dr) = if tmin.is_finite() {
        let tr = if tmax > tmin {
            tmin..tmax
        } else {
            tmin - 1.0..tmin + 1.0
        };
        (tr, dmin * 0.5..dmax * 2.0)
    } else {
        (0.0..1.0, 1e-6..1.0)
    };
    let root = SVGBackend::new(path, (900, 600)).into_drawing_area();
    let e = err(path);
    root.fill(&WHITE).map_err(|x| e(Box::new(x)))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(tr, dr.log_scale())
        .map_err(|x| e(Box::new(x)))?;
    chart
        .configure_mesh()
        .x_desc("time [s]")
        .y_desc("determinant [m^4]")
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .draw()
        .map_err(|x| e(Box::new(x)))?;
    let legend = series.len() <= 16;
    for (k, ((i, j), pts)) in series.iter().enumerate() {
        let c = Palette99::pick(k).to_rgba();
        let s = chart
            .draw_series(LineSeries::new(pts.iter().copied(), c))
            .map_err(|x| e(Box::new(x)))?;
        if legend {
            let name = if i == j {
                format!("{i}")
            } else {
                format!("{i}-{j}")
            };
            s.label(name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c));
        }
    }
    if legend && !series.is_empty() {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(|x| e(Box::new(x)))?;
    }
    root.present().map_err(|x| e(Box::new(x)))?;
    Ok(())
}

/// Writes every figure into `dir`; returns the files written.
pub fn write_all(
    dir: &Path,
    events: &[Event],
    res: &OfflineResult,
    hist: &History,
) -> anyhow::Result<Vec<PathBuf>> {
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
    if !t0.is_finite() {
        t0 = 0.0;
    }
    let rel = |constrained: bool| -> Vec<Blob> {
        res.gpf
            .relative
            .iter()
            .map(|s| Blob {
                label: format!("{}-{}", s.i, s.j),
                p: if constrained {
                    (s.constrained.x, s.constrained.y)
                } else {
                    (s.x, s.y)
                },
                cov: if constrained {
                    s.constrained.cov
                } else {
                    s.cov
                },
            })
            .collect()
    };
    let f = dir.join("relative_unconstrained.svg");
    map_figure(
        &f,
        "Unconstrained relative map p_r(i,j) (cf. Fig. 6.14)",
        &rel(false),
        &[],
        &[],
    )?;
    out.push(f);
    let f = dir.join("relative_constrained.svg");
    map_figure(
        &f,
        "Constrained relative map p_rc(i,j) (cf. Fig. 6.15)",
        &rel(true),
        &[],
        &[],
    )?;
    out.push(f);
    for (name, title, s) in [
        (
            "det_rmf.svg",
            "det P_r(i,j), unconstrained RMF (cf. Fig. 6.31)",
            &hist.rmf_det,
        ),
        (
            "det_gpf.svg",
            "det P_rc(i,j) at each projection (cf. Fig. 6.32)",
            &hist.gpf_det,
        ),
        (
            "det_amf.svg",
            "det P_nn of the AMF landmarks (cf. Fig. 6.33)",
            &hist.amf_det,
        ),
    ] {
        let f = dir.join(name);
        det_figure(&f, title, s, t0)?;
        out.push(f);
    }
    let blobs = |ls: &[oberon_gpf::AbsoluteLandmark]| -> Vec<Blob> {
        ls.iter()
            .map(|l| Blob {
                label: l.id.to_string(),
                p: (l.x, l.y),
                cov: l.cov,
            })
            .collect()
    };
    let truth_line = ("truth track", RGBColor(150, 150, 150), truth_track);
    let gpf_track: Vec<Pt> = res.gpf.track.iter().map(|f| (f.x, f.y)).collect();
    let amf_track: Vec<Pt> = res.amf.track.iter().map(|f| (f.x, f.y)).collect();
    let f = dir.join("absolute_gpf.svg");
    map_figure(
        &f,
        "GPF absolute map and vehicle fixes (cf. Fig. 6.34)",
        &blobs(&res.gpf.landmarks),
        &truth_lm,
        &[
            truth_line.clone(),
            ("GPF vehicle fixes", RGBColor(200, 40, 40), gpf_track),
        ],
    )?;
    out.push(f);
    let f = dir.join("absolute_amf.svg");
    map_figure(
        &f,
        "AMF map and vehicle track (cf. Fig. 6.37)",
        &blobs(&res.amf.landmarks),
        &truth_lm,
        &[
            truth_line,
            ("AMF vehicle track", RGBColor(30, 140, 30), amf_track),
        ],
    )?;
    out.push(f);
    Ok(out)
}
