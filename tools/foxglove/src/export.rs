//! `oberon log export FILE --format foxglove`: an MCAP file Foxglove opens
//! with everything the live server advertises, at the logged times: a
//! `json` channel per bus message with the catalogue's schema (topics as
//! the live server names them, `channels::Table`), and the derived scene
//! channels (`scene`) in the official `foxglove.*` JSON Schemas. Each
//! message's log time is the logger's, its publish time the header stamp.

use std::collections::{BTreeMap, HashMap};
use std::io::{Seek, Write};
use std::path::Path;

use oberon_logfile::export::{for_each, payload_json, raw_frame, ExportReport};
use oberon_logfile::filter::Selection;
use oberon_logfile::LogError;

use crate::channels::{Kind, Table};
use crate::scene::Scene;

/// What the export did beyond the logged messages.
#[derive(Debug, Clone, Default)]
pub struct FoxgloveReport {
    pub log: ExportReport,
    /// Derived scene messages written.
    pub derived: u64,
    /// Frames of a known type whose payload did not decode (left out).
    pub undecodable: u64,
}

pub fn export_mcap<W: Write + Seek>(
    path: &Path,
    selection: &Selection,
    out: W,
    out_name: &Path,
) -> Result<FoxgloveReport, LogError> {
    let mut writer = mcap::WriteOptions::new()
        .compression(Some(mcap::Compression::Zstd))
        .compression_threads(0)
        .create(out)
        .map_err(|e| LogError::mcap(out_name, "cannot start", e))?;
    let mcap_err = |e| LogError::mcap(out_name, "cannot write", e);
    let mut table = Table::new();
    let mut scene = Scene::new();
    // MCAP schema per schema name, channel per table id, added when first used.
    let mut schemas: HashMap<String, u16> = HashMap::new();
    let mut channels: HashMap<u64, u16> = HashMap::new();
    let mut seqs: HashMap<u64, u32> = HashMap::new();
    let (mut derived, mut undecodable) = (0u64, 0u64);
    let mut write = |writer: &mut mcap::Writer<W>,
                     table: &Table,
                     id: u64,
                     source: Option<&str>,
                     log_time: u64,
                     publish_time: u64,
                     data: &[u8]|
     -> Result<(), LogError> {
        let Some(ch) = table.get(id) else {
            return Ok(());
        };
        let mcap_id = match channels.get(&id) {
            Some(&c) => c,
            None => {
                let sid = match schemas.get(&ch.schema_name) {
                    Some(&s) => s,
                    None => {
                        let s = writer
                            .add_schema(&ch.schema_name, "jsonschema", ch.schema.as_bytes())
                            .map_err(mcap_err)?;
                        schemas.insert(ch.schema_name.clone(), s);
                        s
                    }
                };
                let mut meta = BTreeMap::new();
                if let Some(s) = source {
                    meta.insert("source".to_owned(), s.to_owned());
                }
                let c = writer
                    .add_channel(sid, &ch.topic, "json", &meta)
                    .map_err(mcap_err)?;
                channels.insert(id, c);
                c
            }
        };
        let seq = seqs.entry(id).or_default();
        *seq = seq.wrapping_add(1);
        let header = mcap::records::MessageHeader {
            channel_id: mcap_id,
            sequence: *seq,
            log_time,
            publish_time,
        };
        writer
            .write_to_known_channel(&header, data)
            .map_err(mcap_err)
    };
    let log = for_each(path, selection, |rec, h| {
        let (id, _) = table.bus(h.name, h.source, h.schema);
        let raw = matches!(
            table.get(id).map(|c| &c.kind),
            Some(Kind::Bus { raw: true, .. })
        );
        let payload = rec.frame.payload();
        let value = if raw {
            raw_frame(h, payload)
        } else {
            match payload_json(h.schema, payload).0 {
                Some(v) => v,
                None => {
                    undecodable += 1;
                    return Ok(());
                }
            }
        };
        let text = value.to_string();
        write(
            &mut writer,
            &table,
            id,
            Some(h.source),
            rec.log_time,
            h.stamp,
            text.as_bytes(),
        )?;
        if !raw {
            for out in scene.ingest(h.name, h.stamp, &value, |_| true) {
                let text = out.value.to_string();
                let did = table.derived(out.derived);
                write(
                    &mut writer,
                    &table,
                    did,
                    None,
                    rec.log_time,
                    h.stamp,
                    text.as_bytes(),
                )?;
                derived += 1;
            }
        }
        Ok(())
    })?;
    writer
        .finish()
        .map_err(|e| LogError::mcap(out_name, "cannot finish", e))?;
    Ok(FoxgloveReport {
        log,
        derived,
        undecodable,
    })
}
