//! `oberon topic info NAME`: the schema from the catalogue, the processes
//! subscribed (the hub's filter table) and the sources publishing it now
//! (seen over a short window by an ordinary subscription).

use std::collections::BTreeSet;

use clap::Args;
use oberon_client::Comms;

use super::{seconds, subscribers_of, Common};
use crate::cmd::msg::{find_message, show_json, show_text};
use crate::cmd::pipe::Out;

#[derive(Debug, Args)]
pub struct InfoArgs {
    #[command(flatten)]
    pub common: Common,
    /// The message name.
    #[arg(value_name = "NAME")]
    pub name: String,
    /// Seconds to watch for publishers.
    #[arg(long, default_value_t = 2.0)]
    pub window: f64,
}

pub fn run(args: InfoArgs, me: &str) -> anyhow::Result<()> {
    crate::cmd::name_globs::check(&args.name)?;
    let info = find_message(&args.name)?;
    let window = seconds("window", args.window)?;
    let opts = args.common.client.options(me)?.reconnect(false);
    let hub = opts.hub.clone();
    let name = args.name.clone();
    let (publishers, status) = crate::runtime::block_on(async move {
        let comms = Comms::connect(opts).await?;
        let mut sub = comms.subscribe_raw(&name);
        sub.ready().await;
        let mut sources = BTreeSet::new();
        let stop = tokio::time::sleep(window);
        tokio::pin!(stop);
        loop {
            tokio::select! {
                m = sub.recv() => match m {
                    Some(Ok(m)) => { sources.insert(m.header().source.to_owned()); }
                    Some(Err(_)) => {}
                    None => anyhow::bail!("the hub at {hub} closed the connection"),
                },
                _ = &mut stop => break,
            }
        }
        let status = crate::cmd::status::fetch_on(&comms, &hub).await?;
        Ok((sources, status))
    })??;
    let subscribers = subscribers_of(&status, &args.name, me);
    let mut out = Out::stdout();
    if args.common.json {
        let mut v = show_json(info);
        v["live_publishers"] = serde_json::json!(publishers);
        v["subscribers"] = serde_json::json!(subscribers);
        out.line(&serde_json::to_string_pretty(&v)?)?;
    } else {
        let list = |v: Vec<&str>| {
            if v.is_empty() {
                "none".to_owned()
            } else {
                v.join(", ")
            }
        };
        out.line(&format!(
            "publishing now ({:.1} s): {}",
            window.as_secs_f64(),
            list(publishers.iter().map(String::as_str).collect())
        ))?;
        out.line(&format!("subscribed: {}\n", list(subscribers)))?;
        out.text(&show_text(info)?)?;
    }
    out.flush()
}
