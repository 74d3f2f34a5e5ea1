//! `oberon topic echo NAME`: each message's whole payload as JSON, one per
//! line and never cut, or one field of it by path (`--field output.port`).

use clap::Args;
use oberon_client::Comms;
use oberon_protocol::payloads::payload_to_json;
use serde_json::Value;

use super::Common;
use crate::cmd::pipe::Out;

#[derive(Debug, Args)]
pub struct EchoArgs {
    #[command(flatten)]
    pub common: Common,
    /// The message name (a glob is allowed).
    #[arg(value_name = "NAME")]
    pub name: String,
    /// Print only this field, by path (`a.b`, `landmarks.0.x`).
    #[arg(long, value_name = "PATH")]
    pub field: Option<String>,
    #[command(flatten)]
    pub filters: crate::cmd::name_globs::LiveFilters,
    /// Exit after this many messages.
    #[arg(long)]
    pub count: Option<u64>,
    /// Print the header too: {"name","source","dest","seq","stamp","payload"}.
    #[arg(long)]
    pub header: bool,
}

/// The value at `path` (dot-separated keys or array indexes).
pub fn field<'a>(v: &'a Value, path: &str) -> Option<&'a Value> {
    path.split('.').try_fold(v, |v, key| match v {
        Value::Object(m) => m.get(key),
        Value::Array(a) => key.parse::<usize>().ok().and_then(|i| a.get(i)),
        _ => None,
    })
}

pub fn run(args: EchoArgs, me: &str) -> anyhow::Result<()> {
    args.filters.check(std::slice::from_ref(&args.name))?;
    let opts = args.common.client.options(me)?.queue(1 << 16, 256 << 20);
    crate::runtime::block_on(echo(args, opts))?
}

async fn echo(args: EchoArgs, opts: oberon_client::Options) -> anyhow::Result<()> {
    let comms = Comms::connect(opts).await?;
    let globs = [args.name.clone()];
    let mut rx = crate::cmd::name_globs::subscribe(&comms, &globs, &args.filters).await?;
    let shutdown = crate::runtime::shutdown_signal();
    tokio::pin!(shutdown);
    let mut out = Out::stdout();
    let mut seen = 0u64;
    loop {
        let m = tokio::select! {
            m = rx.recv() => m,
            _ = &mut shutdown => return Ok(()),
        };
        let Some(m) = m else {
            anyhow::bail!("the hub closed the connection")
        };
        let m = m?;
        let h = m.header();
        let payload = payload_to_json(h.name, h.schema, m.payload())
            .map_err(|e| anyhow::anyhow!("{} from {}: {e}", h.name, h.source))?;
        let shown = match &args.field {
            Some(path) => field(&payload, path).cloned().ok_or_else(|| {
                anyhow::anyhow!(
                    "{} has no field {path:?} (see `oberon topic info {}`)",
                    h.name,
                    h.name
                )
            })?,
            None => payload,
        };
        let line = if args.header {
            serde_json::json!({
                "name": h.name, "source": h.source, "dest": h.dest,
                "seq": h.seq, "stamp": h.stamp, "payload": shown,
            })
        } else {
            shown
        };
        out.line(&line.to_string())?;
        out.flush()?;
        seen += 1;
        if args.count.is_some_and(|c| seen >= c) {
            return Ok(());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_by_path() {
        let v = serde_json::json!({"output": {"port": 0.5}, "l": [{"x": 1}]});
        assert_eq!(field(&v, "output.port"), Some(&serde_json::json!(0.5)));
        assert_eq!(field(&v, "l.0.x"), Some(&serde_json::json!(1)));
        assert_eq!(field(&v, "output.nope"), None);
    }
}
