//! The `serial` back end: a SeaNet host talking to a SeaKing-like head on a
//! serial line, as SeaNet surface software does:
//!
//! 1. open the tty raw at the configured speed (115200 for a SeaKing);
//! 2. optionally mtReBoot, then mtSendVersion until mtVersionData arrives
//!    (an mtAlive meanwhile shows the head is there but is not enough);
//! 3. mtHeadCommand with the mission's range, step and bins (continuous
//!    scan, 8-bit bins; layout in `head_command`) until an mtAlive says the
//!    head has its parameters;
//! 4. then, ping after ping, mtSendData and wait for the mtHeadData, which is
//!    decoded into SONAR_PING and processed exactly as the sim's pings are
//!    (`output`).
//!
//! Every request is re-sent after `reply_timeout_s` without the reply it
//! wants, up to `retries` times; then the back end stops with an error that
//! names the device and the request. Garbage on the line is skipped by the
//! resynchronising decoder (logged with its length), and a device that goes
//! away (EOF, EIO) is an error naming it. Nothing from the line can panic.
//!
//! The host runs as the app's own task: each mtHeadData goes into the
//! app's loop as a ping event, where it is processed and published.

use std::time::{Duration, SystemTime, UNIX_EPOCH};

use tokio::task::JoinHandle;
use tokio::time::Instant;

use super::event::{DeviceEvent, Events, Stop};
use super::tty::Tty;
use crate::angle::wrap_2pi;
use crate::config::{SerialConfig, SonarConfig};
use crate::decoder::{Decoder, Item};
use crate::head_command::{head_info, HeadCommand};
use crate::seanet::{self, Body, Message, SeaNetFramer};
use crate::setup::Error;

/// Milliseconds since midnight UTC, the time mtSendData carries.
fn time_of_day_ms() -> u32 {
    let ms = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_millis())
        .unwrap_or(0);
    (ms % 86_400_000) as u32
}

/// The host's end of the line.
struct Host {
    tty: Tty,
    device: String,
    cfg: SerialConfig,
    decoder: Decoder<SeaNetFramer>,
    buf: Vec<u8>,
    skipped_bytes: u64,
}

impl Host {
    fn io_error(&self, e: std::io::Error) -> Error {
        device_error(&self.device, e)
    }

    async fn send(&self, m: &Message) -> Result<(), Error> {
        let bytes = m.encode().map_err(|e| Error::Device {
            device: self.device.clone(),
            reason: format!("cannot encode {}: {e}", name(m.id())),
        })?;
        self.tty
            .write_all(&bytes)
            .await
            .map_err(|e| self.io_error(e))
    }

    /// The next message from the line, or None at `deadline`.
    async fn next_message(&mut self, deadline: Instant) -> Result<Option<Message>, Error> {
        loop {
            while let Some(item) = self.decoder.next_item() {
                match item {
                    Item::Frame { frame, .. } => return Ok(Some(frame)),
                    Item::Undecodable(u) => {
                        self.skipped_bytes += u.len as u64;
                        tracing::warn!(
                            device = %self.device,
                            offset = u.offset,
                            len = u.len,
                            "skipped {} undecodable bytes from the head: {}",
                            u.len,
                            u.reason
                        );
                    }
                }
            }
            let read = tokio::time::timeout_at(deadline, self.tty.read(&mut self.buf)).await;
            match read {
                Err(_elapsed) => return Ok(None),
                Ok(Err(e)) => return Err(self.io_error(e)),
                Ok(Ok(n)) => {
                    let got = &self.buf[..n];
                    self.decoder.push(got);
                }
            }
        }
    }

    /// Send `request` and wait for a message `want` accepts; re-send on
    /// timeout, then fail naming the device.
    async fn exchange(
        &mut self,
        request: &Message,
        wanted: &str,
        mut want: impl FnMut(&Message) -> bool,
    ) -> Result<Message, Error> {
        let timeout = Duration::from_secs_f64(self.cfg.reply_timeout_s);
        for attempt in 0..=self.cfg.retries {
            if attempt > 0 {
                tracing::warn!(
                    device = %self.device,
                    "no {wanted} from the head within {:.1} s; sending {} again ({attempt} of {})",
                    self.cfg.reply_timeout_s,
                    name(request.id()),
                    self.cfg.retries
                );
            }
            self.send(request).await?;
            let deadline = Instant::now() + timeout;
            while let Some(m) = self.next_message(deadline).await? {
                if m.node != self.cfg.node && m.tx_node != self.cfg.node {
                    continue;
                }
                if want(&m) {
                    return Ok(m);
                }
                tracing::debug!(device = %self.device, "ignoring {} while waiting for {wanted}", name(m.id()));
            }
        }
        Err(Error::Silent {
            device: self.device.clone(),
            request: name(request.id()),
            wanted: wanted.to_owned(),
            tries: self.cfg.retries + 1,
            timeout_s: self.cfg.reply_timeout_s,
        })
    }
}

/// The error for a failed tty call; `Tty` names the device in its errors,
/// and `Error::Device` does too, so the first is dropped.
fn device_error(device: &str, e: std::io::Error) -> Error {
    let text = e.to_string();
    let reason = text
        .strip_prefix(device)
        .and_then(|r| r.strip_prefix(": "))
        .unwrap_or(&text)
        .to_owned();
    Error::Device {
        device: device.to_owned(),
        reason,
    }
}

fn name(msg_id: u8) -> String {
    seanet::message_name(msg_id)
        .map(str::to_owned)
        .unwrap_or_else(|| format!("mt#{msg_id}"))
}

/// Opens the line and starts the host on it; the set-up and every ping
/// after it arrive as events. Bad settings and a device that cannot be
/// opened are errors at once.
pub fn spawn(
    sonar: &SonarConfig,
    device: &str,
    baud: u32,
    events: Events,
) -> Result<JoinHandle<()>, Error> {
    let mut cfg = sonar.serial.clone();
    cfg.baud = baud;
    cfg.validate()?;
    let command = HeadCommand::for_scan(&sonar.scan)?;
    let tty = Tty::open(device, baud).map_err(|e| device_error(device, e))?;
    let host = Host {
        tty,
        device: device.to_owned(),
        decoder: Decoder::new(SeaNetFramer::default()),
        buf: vec![0u8; 4096],
        cfg,
        skipped_bytes: 0,
    };
    let (range, bins) = (sonar.scan.max_range_m, sonar.scan.bins);
    Ok(tokio::spawn(async move {
        let result = run(host, command, range, bins, &events).await;
        match result {
            Ok(()) => {}
            Err(Stop::Failed(e)) => events.finish(Err(e)).await,
            Err(Stop::AppGone) => {}
        }
    }))
}

/// Sets the head up, then asks for ping after ping until the head stops
/// answering or the device goes.
async fn run(
    mut host: Host,
    command: HeadCommand,
    range: f64,
    bins: usize,
    events: &Events,
) -> Result<(), Stop> {
    let (me, node) = (host.cfg.host_node, host.cfg.node);
    if host.cfg.reboot {
        host.exchange(
            &Message::command(me, node, seanet::id::REBOOT),
            "mtAlive",
            |m| m.id() == seanet::id::ALIVE,
        )
        .await?;
    }
    host.exchange(
        &Message::command(me, node, seanet::id::SEND_VERSION),
        "mtVersionData",
        |m| m.id() == seanet::id::VERSION_DATA,
    )
    .await?;
    // A head that took the parameters stops saying it has none.
    host.exchange(
        &command.to_message(me, node),
        "mtAlive with parameters",
        |m| matches!(&m.body, Body::Alive(a) if a.head_info & head_info::NO_PARAMS == 0),
    )
    .await?;
    tracing::info!(
        device = %host.device,
        baud = host.cfg.baud,
        range,
        bins,
        step_units = command.step,
        "sonar (serial back end): SeaNet head set up, scanning"
    );
    loop {
        let request = Message::send_data(me, node, time_of_day_ms());
        let reply = host
            .exchange(&request, "mtHeadData", |m| m.id() == seanet::id::HEAD_DATA)
            .await;
        let reply = match reply {
            Ok(r) => r,
            Err(e) => {
                if host.skipped_bytes > 0 {
                    tracing::info!(
                        device = %host.device,
                        "skipped {} undecodable bytes in all",
                        host.skipped_bytes
                    );
                }
                return Err(e.into());
            }
        };
        let Body::HeadData(h) = &reply.body else {
            continue;
        };
        events
            .send(DeviceEvent::Ping {
                bearing: wrap_2pi(h.bearing_deg().to_radians()),
                max_range_m: h.range_m(),
                bins: h.bins(),
            })
            .await?;
    }
}
