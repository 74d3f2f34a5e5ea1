//! The SVG of `oberon bench scale --plot`: for each factor (N processes,
//! K names, F filters) the pair's p50 and p99 latency above and its
//! lossless throughput below, every point labelled with its figure.

use std::path::Path;

use plotters::prelude::*;

use super::scale::ScaleResult;

const SWEEPS: [(&str, &str); 3] = [
    ("processes", "N idle subscribed connections"),
    ("names", "K distinct names seen"),
    ("filters", "F filters per process"),
];
const P50: RGBColor = RGBColor(31, 119, 180);
const P99: RGBColor = RGBColor(214, 39, 40);
const RATE: RGBColor = RGBColor(44, 160, 44);

type Res = Result<(), Box<dyn std::error::Error + Send + Sync>>;

pub fn write(path: &Path, results: &[ScaleResult]) -> anyhow::Result<()> {
    crate::cmd::map::plot::fonts()?;
    let root = SVGBackend::new(path, (1200, 640)).into_drawing_area();
    draw(&root, results)
        .and_then(|()| root.present().map_err(Into::into))
        .map_err(|e| anyhow::anyhow!("bench scale plot: {}: {e}", path.display()))
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    results: &[ScaleResult],
) -> Res
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let root = root.titled(
        "oberon bench scale: one pair through the hub (100 B, one-way latency; 1 -> 1 lossless)",
        ("sans-serif", 18),
    )?;
    let columns = root.split_evenly((2, 3));
    let lat_max = results.iter().map(|r| r.p99_us).fold(1.0f64, f64::max) * 1.2;
    let rate_max = results
        .iter()
        .map(|r| r.msgs_per_s / 1e6)
        .fold(0.1f64, f64::max)
        * 1.2;
    for (c, (sweep, label)) in SWEEPS.iter().enumerate() {
        let rows: Vec<&ScaleResult> = results.iter().filter(|r| r.sweep == *sweep).collect();
        let xs: Vec<String> = rows.iter().map(|r| factor(r, sweep).to_string()).collect();
        let n = rows.len().max(1) as f64;
        let x_label = |x: &f64| {
            let i = x.round();
            if (x - i).abs() < 0.01 && i >= 0.0 {
                xs.get(i as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        };

        let mut lat = ChartBuilder::on(&columns[c])
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(48)
            .caption(format!("latency vs {label}"), ("sans-serif", 14))
            .build_cartesian_2d(-0.5f64..n - 0.5, 0f64..lat_max)?;
        lat.configure_mesh()
            .x_labels(rows.len().max(1))
            .x_label_formatter(&x_label)
            .y_desc("us")
            .draw()?;
        for (color, name, get) in [
            (
                P50,
                "p50",
                (|r: &ScaleResult| r.p50_us) as fn(&ScaleResult) -> f64,
            ),
            (P99, "p99", |r: &ScaleResult| r.p99_us),
        ] {
            let pts: Vec<(f64, f64)> = rows
                .iter()
                .enumerate()
                .map(|(i, r)| (i as f64, get(r)))
                .collect();
            lat.draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))?
                .label(name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], color));
            lat.draw_series(pts.iter().map(|&(x, y)| {
                EmptyElement::at((x, y))
                    + Circle::new((0, 0), 3, color.filled())
                    + Text::new(format!("{y:.0}"), (4, -14), ("sans-serif", 11))
            }))?;
        }
        lat.configure_series_labels()
            .border_style(BLACK)
            .background_style(WHITE)
            .draw()?;

        let mut thr = ChartBuilder::on(&columns[c + 3])
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(48)
            .caption(format!("throughput vs {label}"), ("sans-serif", 14))
            .build_cartesian_2d(-0.5f64..n - 0.5, 0f64..rate_max)?;
        thr.configure_mesh()
            .x_labels(rows.len().max(1))
            .x_label_formatter(&x_label)
            .y_desc("M msgs/s")
            .draw()?;
        let pts: Vec<(f64, f64)> = rows
            .iter()
            .enumerate()
            .map(|(i, r)| (i as f64, r.msgs_per_s / 1e6))
            .collect();
        thr.draw_series(LineSeries::new(pts.clone(), RATE.stroke_width(2)))?;
        thr.draw_series(pts.iter().zip(&rows).map(|(&(x, y), r)| {
            let lost = if r.lost > 0 {
                format!(" ({} lost)", r.lost)
            } else {
                String::new()
            };
            EmptyElement::at((x, y))
                + Circle::new((0, 0), 3, RATE.filled())
                + Text::new(format!("{y:.2}{lost}"), (4, -14), ("sans-serif", 11))
        }))?;
    }
    Ok(())
}

fn factor(r: &ScaleResult, sweep: &str) -> usize {
    match sweep {
        "processes" => r.processes,
        "names" => r.names,
        _ => r.filters,
    }
}
