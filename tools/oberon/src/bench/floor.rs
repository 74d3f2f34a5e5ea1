//! The latency floor (`oberon bench latency --floor`): the same ping-pong
//! as through the hub, three processes and four loopback hops per round
//! trip, but every party blocking and doing one read and one write per
//! message. The relay copies bytes between its two connections; the echo
//! sends back what it reads; the ping writes a frame of the hub's wire
//! size and waits for as many bytes. A C twin of the relay
//! (`floor_relay.c`) is built with the system `cc` when there is one.

use std::io::{Read, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use anyhow::Context;
use bytes::BytesMut;
use oberon_protocol::frame::encode_message_raw;
use oberon_protocol::HeaderRef;

use super::hub_roles::{iterations_for, ready, report_latency, RAW};
use super::RoleArgs;

/// The relay's C source, written out and compiled at bench time.
const C_RELAY: &str = include_str!("floor_relay.c");

/// Bytes one read may take: a whole 100 KB frame in one go.
const BUF: usize = 256 * 1024;

/// Accepts the echo, then the ping, and copies each way on a thread of its
/// own: one blocking read and one write per message.
pub fn relay(_args: RoleArgs) -> anyhow::Result<()> {
    let listener = TcpListener::bind("127.0.0.1:0").context("floor relay: bind")?;
    println!("relay listening on {}", listener.local_addr()?);
    std::io::stdout().flush()?;
    let (echo, _) = listener.accept().context("floor relay: accept the echo")?;
    let (ping, _) = listener.accept().context("floor relay: accept the ping")?;
    for s in [&echo, &ping] {
        s.set_nodelay(true)?;
    }
    let (echo2, ping2) = (echo.try_clone()?, ping.try_clone()?);
    let back = std::thread::spawn(move || copy(echo2, ping2));
    copy(ping, echo);
    let _ = back.join();
    Ok(())
}

/// One read, one write, until the peer closes.
fn copy(mut from: TcpStream, mut to: TcpStream) {
    let mut buf = vec![0u8; BUF];
    loop {
        match from.read(&mut buf) {
            Ok(0) | Err(_) => break,
            Ok(n) => {
                if to.write_all(&buf[..n]).is_err() {
                    break;
                }
            }
        }
    }
    let _ = to.shutdown(std::net::Shutdown::Write);
}

fn connect(args: &RoleArgs) -> anyhow::Result<TcpStream> {
    let stream = TcpStream::connect(&args.hub)
        .with_context(|| format!("floor: cannot connect to the relay at {}", args.hub))?;
    stream.set_nodelay(true)?;
    Ok(stream)
}

/// Sends back every byte it reads.
pub fn echo(args: RoleArgs) -> anyhow::Result<()> {
    let stream = connect(&args)?;
    ready();
    copy(stream.try_clone()?, stream);
    Ok(())
}

/// A message frame as the hub's ping sends it, so the bytes on the wire
/// are the same size.
fn frame(size: usize) -> anyhow::Result<Vec<u8>> {
    let header = HeaderRef {
        name: "BENCH_PING",
        source: "bench-ping",
        dest: Some("bench-echo"),
        seq: 1 << 20,
        stamp: oberon_protocol::now_ns(),
        schema: RAW,
    };
    let mut out = BytesMut::new();
    encode_message_raw(&mut out, &header, &vec![0x5au8; size])?;
    Ok(out.to_vec())
}

/// Round trips of each size; prints the same records as the hub's ping.
pub fn ping(args: RoleArgs) -> anyhow::Result<()> {
    let mut stream = connect(&args)?;
    stream.set_read_timeout(Some(Duration::from_secs(5)))?;
    let mut back = vec![0u8; BUF];
    for &size in &args.sizes {
        let out = frame(size)?;
        let iterations = iterations_for(size, args.iterations);
        let mut rtts = Vec::with_capacity(iterations);
        for i in 0..(iterations + iterations / 10) {
            let t0 = Instant::now();
            stream.write_all(&out)?;
            let mut got = 0;
            while got < out.len() {
                let n = stream
                    .read(&mut back[..out.len() - got])
                    .context("floor ping: no echo within 5 s")?;
                anyhow::ensure!(n > 0, "floor ping: the relay closed");
                got += n;
            }
            if i >= iterations / 10 {
                rtts.push(t0.elapsed().as_nanos() as u64);
            }
        }
        report_latency(size, &mut rtts)?;
    }
    Ok(())
}

/// Builds the C relay into `dir`; `None` when there is no `cc` or it fails
/// (said on stderr: the bench goes on without the twin).
pub fn build_c_relay(dir: &Path) -> Option<PathBuf> {
    let source = dir.join("floor_relay.c");
    let exe = dir.join("floor_relay");
    if let Err(e) = std::fs::write(&source, C_RELAY) {
        eprintln!("bench: cannot write {}: {e}", source.display());
        return None;
    }
    let built = Command::new("cc")
        .args(["-O2", "-pthread", "-o"])
        .arg(&exe)
        .arg(&source)
        .status();
    match built {
        Ok(s) if s.success() => Some(exe),
        Ok(s) => {
            eprintln!("bench: cc {} failed ({s}): no C floor", source.display());
            None
        }
        Err(e) => {
            eprintln!("bench: no system cc ({e}): no C floor");
            None
        }
    }
}
