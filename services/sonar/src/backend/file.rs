//! The `file` back end: a raw capture of head data (SeaNet or Imagenex
//! 881A, as a serial logger records the line) decoded and published as if
//! the head were live, then processed exactly as live pings are (`output`).
//!
//! Pacing. A raw capture has no time stamps of its own, except that a
//! SeaNet capture of both directions holds the host's mtSendData requests,
//! which carry the time of day in milliseconds: where they are present the
//! pings keep their recorded spacing. Otherwise the head is taken to turn
//! at the mission's rate (`scan.scan_period_s` per 360 degrees), so a ping
//! follows the one before after scan_period x (bearing step / 360 degrees).
//! `rate` (pings per second) overrides both. Mission `time_scale` applies.
//!
//! Undecodable stretches are skipped, resynchronising on the next header,
//! and logged with their offsets. At the end of the file the landmarks still
//! held are published and the back end ends, or starts the file again.
//!
//! The player runs as the app's own task; each ping goes into the app's
//! loop as an event, where it is processed and published.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Duration;

use oberon_app::Clock;
use oberon_protocol::units::wrap_pi;
use tokio::io::AsyncReadExt;
use tokio::task::JoinHandle;
use tokio::time::Instant;

use super::event::{DeviceEvent, Events, Stop};
use crate::angle::wrap_2pi;
use crate::capture::Protocol;
use crate::config::ScanConfig;
use crate::decoder::{Decoder, Framer, Item};
use crate::imagenex::{self, Imagenex881Framer};
use crate::packet::Packet;
use crate::seanet::{self, Body, SeaNetFramer};
use crate::setup::{Error, FilePlayback};

/// Longest pause between two pings, recorded or from a very low `rate`
/// (a capture that spans a gap, or midnight, should not stall playback).
const MAX_RECORDED_GAP_S: f64 = 10.0;

/// A ping as decoded, and the host time stamp a frame may carry.
trait Recorded {
    fn ping(&self) -> Option<Packet>;
    fn host_time_ms(&self) -> Option<u32> {
        None
    }
}

impl Recorded for seanet::Message {
    fn ping(&self) -> Option<Packet> {
        matches!(self.body, Body::HeadData(_)).then(|| Packet::from(self))
    }
    fn host_time_ms(&self) -> Option<u32> {
        match &self.body {
            Body::Other { id, bytes } if *id == seanet::id::SEND_DATA && bytes.len() >= 4 => {
                Some(u32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]))
            }
            _ => None,
        }
    }
}

impl Recorded for imagenex::Frame {
    fn ping(&self) -> Option<Packet> {
        matches!(self, imagenex::Frame::Return(_)).then(|| Packet::from(self))
    }
}

struct Pacer {
    rate: Option<f64>,
    clock: Arc<dyn Clock>,
    scan_period_s: f64,
    /// The mission's step, radians: the gap before the first ping.
    default_step: f64,
    next: Option<Instant>,
    last_bearing: Option<f64>,
    last_host_ms: Option<u32>,
    host_ms: Option<u32>,
}

impl Pacer {
    /// Seconds (mission time) from the previous ping to this one.
    fn gap_s(&mut self, bearing: f64) -> f64 {
        let recorded = match (self.last_host_ms, self.host_ms) {
            (Some(a), Some(b)) => {
                let d = (i64::from(b) - i64::from(a)).rem_euclid(86_400_000);
                Some((d as f64 / 1000.0).min(MAX_RECORDED_GAP_S))
            }
            _ => None,
        };
        let step = self
            .last_bearing
            .map(|b| wrap_pi(bearing - b).abs())
            .filter(|s| *s > 0.0 && *s < std::f64::consts::FRAC_PI_4);
        self.last_bearing = Some(bearing);
        if self.host_ms.is_some() {
            self.last_host_ms = self.host_ms.take();
        }
        match (self.rate, recorded, step) {
            (Some(r), _, _) => 1.0 / r,
            (None, Some(s), _) => s,
            (None, None, Some(step)) => self.scan_period_s * step / std::f64::consts::TAU,
            // The first ping, or a jump: the mission's step.
            (None, None, None) => self.scan_period_s * self.default_step / std::f64::consts::TAU,
        }
    }

    async fn wait(&mut self, bearing: f64) {
        let gap_s = self.gap_s(bearing);
        let gap = self.clock.wall(gap_s).as_secs_f64();
        let now = Instant::now();
        let at = match self.next {
            // Keep to the schedule, but do not rush to catch up after a stall.
            Some(next) if next + Duration::from_secs(1) > now => next,
            _ => now,
        };
        tokio::time::sleep_until(at).await;
        // A gap beyond the recorded cap (a rate of almost nothing) is capped.
        let gap = Duration::try_from_secs_f64(gap.clamp(0.0, MAX_RECORDED_GAP_S))
            .unwrap_or(Duration::ZERO);
        self.next = Some(at + gap);
    }
}

async fn play<F>(
    framer: F,
    path: &Path,
    pacer: &mut Pacer,
    events: &Events,
) -> Result<(u64, u64), Stop>
where
    F: Framer,
    F::Frame: Recorded,
{
    let file_error = |e: std::io::Error| Error::File {
        path: path.display().to_string(),
        reason: e.to_string(),
    };
    let mut file = tokio::fs::File::open(path).await.map_err(file_error)?;
    let mut decoder = Decoder::new(framer);
    let mut buf = vec![0u8; 64 * 1024];
    let (mut pings, mut skipped) = (0u64, 0u64);
    let mut eof = false;
    loop {
        while let Some(item) = decoder.next_item() {
            match item {
                Item::Frame { frame, .. } => {
                    if let Some(t) = frame.host_time_ms() {
                        pacer.host_ms = Some(t);
                    }
                    let Some(p) = frame.ping() else { continue };
                    let (Some(deg), Some(range)) = (p.bearing_deg, p.range_m) else {
                        continue;
                    };
                    if p.bins.is_empty() || range.is_nan() || range <= 0.0 {
                        continue;
                    }
                    let bearing = wrap_2pi(deg.to_radians());
                    pacer.wait(bearing).await;
                    events
                        .send(DeviceEvent::Ping {
                            bearing,
                            max_range_m: range,
                            bins: p.bins,
                        })
                        .await?;
                    pings += 1;
                }
                Item::Undecodable(u) => {
                    skipped += u.len as u64;
                    tracing::warn!(
                        file = %path.display(),
                        "skipped {} undecodable bytes at offset {}: {}",
                        u.len,
                        u.offset,
                        u.reason
                    );
                }
            }
        }
        if eof {
            return Ok((pings, skipped));
        }
        let n = file.read(&mut buf).await.map_err(file_error)?;
        if n == 0 {
            decoder.finish();
            eof = true;
        } else {
            decoder.push(&buf[..n]);
        }
    }
}

/// Checks the playback settings and starts playing `path`: until its end
/// (or forever with `repeat`), each ping an event, a flush at each end.
pub fn spawn(
    scan: &ScanConfig,
    clock: Arc<dyn Clock>,
    path: PathBuf,
    playback: FilePlayback,
    events: Events,
) -> Result<JoinHandle<()>, Error> {
    if let Some(r) = playback.rate {
        if !(r.is_finite() && r > 0.0) {
            return Err(Error::File {
                path: path.display().to_string(),
                reason: format!("--rate {r}: must be a positive number of pings per second"),
            });
        }
    }
    let pacer = Pacer {
        rate: playback.rate,
        clock,
        scan_period_s: scan.scan_period_s,
        default_step: scan.step_deg.to_radians(),
        next: None,
        last_bearing: None,
        last_host_ms: None,
        host_ms: None,
    };
    Ok(tokio::spawn(async move {
        match run(&path, &playback, pacer, &events).await {
            Ok(()) => events.finish(Ok(())).await,
            Err(Stop::Failed(e)) => events.finish(Err(e)).await,
            Err(Stop::AppGone) => {}
        }
    }))
}

async fn run(
    path: &Path,
    playback: &FilePlayback,
    mut pacer: Pacer,
    events: &Events,
) -> Result<(), Stop> {
    tracing::info!(file = %path.display(), protocol = %playback.protocol, "sonar (file back end) playing");
    loop {
        let (pings, skipped) = match playback.protocol {
            Protocol::SeaNet => play(SeaNetFramer::default(), path, &mut pacer, events).await?,
            Protocol::Imagenex881 => {
                play(Imagenex881Framer::default(), path, &mut pacer, events).await?
            }
        };
        tracing::info!(file = %path.display(), pings, skipped_bytes = skipped, "end of capture");
        events.send(DeviceEvent::Flush).await?;
        if !playback.repeat {
            return Ok(());
        }
        if pings == 0 {
            return Err(Stop::Failed(Error::File {
                path: path.display().to_string(),
                reason: format!("no {} pings in the capture to repeat", playback.protocol),
            }));
        }
        // A new pass: the head "jumps" back to the first bearing.
        pacer.last_bearing = None;
        pacer.last_host_ms = None;
    }
}
