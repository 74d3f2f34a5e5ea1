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

use std::future::Future;
use std::time::{Duration, SystemTime, UNIX_EPOCH};

use tokio::time::Instant;

use super::output::PingOutput;
use super::tty::Tty;
use crate::angle::wrap_2pi;
use crate::config::SerialConfig;
use crate::decoder::{Decoder, Item};
use crate::head_command::{head_info, HeadCommand};
use crate::seanet::{self, Body, Message, SeaNetFramer};
use crate::setup::{Config, Error};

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

/// Run the host until `shutdown`, the head stops answering, or the device goes.
pub async fn run(
    config: &Config,
    device: &str,
    baud: u32,
    out: &mut PingOutput,
    shutdown: impl Future<Output = ()>,
) -> Result<(), Error> {
    let mut cfg = config.sonar.serial.clone();
    cfg.baud = baud;
    cfg.validate()?;
    let command = HeadCommand::for_scan(&config.sonar.scan)?;
    let tty = Tty::open(device, baud).map_err(|e| device_error(device, e))?;
    let mut host = Host {
        tty,
        device: device.to_owned(),
        decoder: Decoder::new(SeaNetFramer::default()),
        buf: vec![0u8; 4096],
        cfg,
        skipped_bytes: 0,
    };
    let (me, node) = (host.cfg.host_node, host.cfg.node);
    tokio::pin!(shutdown);
    let setup = async {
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
        .await
    };
    tokio::select! {
        _ = &mut shutdown => return Ok(()),
        r = setup => { r?; }
    }
    tracing::info!(
        device,
        baud,
        range = config.sonar.scan.max_range_m,
        bins = config.sonar.scan.bins,
        step_units = command.step,
        "sonar (serial back end): SeaNet head set up, scanning"
    );
    loop {
        let request = Message::send_data(me, node, time_of_day_ms());
        let reply = tokio::select! {
            _ = &mut shutdown => break,
            r = host.exchange(&request, "mtHeadData", |m| m.id() == seanet::id::HEAD_DATA) => r?,
        };
        let Body::HeadData(h) = &reply.body else {
            continue;
        };
        let bins = h.bins();
        let bearing = wrap_2pi(h.bearing_deg().to_radians());
        let heading = out.heading_or_unknown();
        out.ping(bearing, h.range_m(), &bins, heading, |_| None)
            .await?;
    }
    if host.skipped_bytes > 0 {
        tracing::info!(
            device,
            "skipped {} undecodable bytes in all",
            host.skipped_bytes
        );
    }
    out.flush(|_| None).await
}
