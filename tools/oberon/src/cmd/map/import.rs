//! `oberon map import-mrclam DIR [-o OUT]`: UTIAS MRCLAM (Leung et al., IJRR 2011) to
//! the JSONL event format. The dataset has no compass, so heading events are the Vicon
//! ground truth plus N(0, --heading-sigma) noise; the output's first line says so.

use std::io::Write;
use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use oberon_gpf::mrclam::{self, ImportOptions};

#[derive(Debug, Args)]
pub struct ImportArgs {
    /// The dataset directory (Barcodes.dat, Landmark_Groundtruth.dat, RobotN_*.dat).
    pub dir: PathBuf,
    /// Output file (default: stdout).
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
    /// Which robot's files to read.
    #[arg(long, default_value = "Robot1")]
    pub robot: String,
    /// Standard deviation of the synthetic heading noise [rad].
    #[arg(long, default_value_t = 0.01)]
    pub heading_sigma: f64,
    /// Range sigma given to every camera measurement [m].
    #[arg(long, default_value_t = 0.15)]
    pub sigma_range: f64,
    /// Bearing sigma given to every camera measurement [rad].
    #[arg(long, default_value_t = 0.05)]
    pub sigma_bearing: f64,
    /// Skip this much of the start [s].
    #[arg(long, default_value_t = 0.0)]
    pub start: f64,
    /// Keep at most this much [s] (default: everything).
    #[arg(long)]
    pub duration: Option<f64>,
    /// Emit every n-th ground-truth pose as a truth event (0: none).
    #[arg(long, default_value_t = 10)]
    pub truth_every: usize,
    /// Seed of the heading noise.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

pub fn run(args: ImportArgs) -> anyhow::Result<()> {
    let ds = mrclam::load(&args.dir, &args.robot)
        .with_context(|| format!("map import-mrclam: {}", args.dir.display()))?;
    let opt = ImportOptions {
        heading_sigma: args.heading_sigma,
        seed: args.seed,
        sigma_range: args.sigma_range,
        sigma_bearing: args.sigma_bearing,
        start: args.start,
        duration: args.duration,
        truth_every: args.truth_every,
    };
    let events = mrclam::to_events(&ds, &opt).context("map import-mrclam")?;
    let note = format!(
        "# UTIAS MRCLAM {} of {} (Leung et al., IJRR 2011). No compass: heading = Vicon \
         ground truth + N(0, {} rad). {} measurements of landmarks, {} of robots dropped, \
         {} unknown barcodes.\n",
        args.robot,
        args.dir.display(),
        args.heading_sigma,
        ds.measurements.len(),
        ds.robot_measurements,
        ds.unknown_barcodes
    );
    match &args.output {
        Some(p) => {
            let f = std::fs::File::create(p)
                .with_context(|| format!("map import-mrclam: cannot create {}", p.display()))?;
            let mut w = std::io::BufWriter::new(f);
            w.write_all(note.as_bytes())?;
            super::input::write_events(w, &events)
                .with_context(|| format!("map import-mrclam: writing {}", p.display()))?;
            eprintln!(
                "map import-mrclam: wrote {} events to {}",
                events.len(),
                p.display()
            );
        }
        None => {
            let stdout = std::io::stdout();
            let mut w = std::io::BufWriter::new(stdout.lock());
            w.write_all(note.as_bytes())?;
            super::input::write_events(w, &events)?;
        }
    }
    Ok(())
}
