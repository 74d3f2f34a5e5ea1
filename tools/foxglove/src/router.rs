//! The fan-out: the bus task hands every frame here, and here it goes to
//! the clients subscribed to its channel, each through its own bounded
//! queue. Nothing is decoded for a channel without a subscriber (unless
//! the scene keeps its state, see `scene::KEEPS_STATE`), nothing is built
//! for a derived channel without one, and the bus side never waits: a
//! client whose queue is full (messages or bytes) is dropped, counted and
//! logged, and its session ends.

use std::collections::{BTreeMap, HashMap};
use std::net::SocketAddr;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};

use axum::extract::ws::Message;
use oberon_client::RawMessage;
use oberon_logfile::export::raw_frame;
use oberon_protocol::payloads::payload_to_json;
use tokio::sync::mpsc;
use tokio_util::sync::CancellationToken;

use crate::channels::{Channel, Kind, Table};
use crate::scene::{Derived, Scene};
use crate::wire;
use crate::Limits;

/// A queued message and its size in bytes.
pub type Queued = (Message, usize);

#[derive(Debug, Default)]
pub struct Stats {
    /// Messages queued to clients (bus, derived and control).
    pub forwarded: AtomicU64,
    /// Clients dropped because they did not keep up.
    pub dropped: AtomicU64,
    /// Frames that did not decode as their schema id says.
    pub undecodable: AtomicU64,
}

#[derive(Debug)]
struct Client {
    tx: mpsc::Sender<Queued>,
    queued: Arc<AtomicUsize>,
    kill: CancellationToken,
    /// Channel id -> subscription id.
    subs: HashMap<u64, u32>,
    peer: SocketAddr,
}

#[derive(Debug)]
struct Inner {
    table: Table,
    clients: BTreeMap<u64, Client>,
    /// Channel id -> (client, subscription id), the index the bus side reads.
    subscribers: HashMap<u64, Vec<(u64, u32)>>,
    next_client: u64,
}

/// What a session gets when it joins.
#[derive(Debug)]
pub struct Joined {
    pub id: u64,
    pub rx: mpsc::Receiver<Queued>,
    pub queued: Arc<AtomicUsize>,
    pub kill: CancellationToken,
}

#[derive(Debug)]
pub struct Shared {
    inner: Mutex<Inner>,
    pub stats: Stats,
    pub limits: Limits,
}

impl Shared {
    pub fn new(limits: Limits) -> Shared {
        Shared {
            inner: Mutex::new(Inner {
                table: Table::new(),
                clients: BTreeMap::new(),
                subscribers: HashMap::new(),
                next_client: 0,
            }),
            stats: Stats::default(),
            limits,
        }
    }

    fn lock(&self) -> MutexGuard<'_, Inner> {
        self.inner.lock().unwrap_or_else(|p| p.into_inner())
    }

    pub fn clients(&self) -> usize {
        self.lock().clients.len()
    }

    /// A new client, unless `max_clients` are connected already.
    pub fn join(&self, peer: SocketAddr) -> Option<Joined> {
        let mut inner = self.lock();
        if inner.clients.len() >= self.limits.max_clients {
            return None;
        }
        inner.next_client += 1;
        let id = inner.next_client;
        let (tx, rx) = mpsc::channel(self.limits.queue_messages.max(1));
        let queued = Arc::new(AtomicUsize::new(0));
        let kill = CancellationToken::new();
        inner.clients.insert(
            id,
            Client {
                tx,
                queued: queued.clone(),
                kill: kill.clone(),
                subs: HashMap::new(),
                peer,
            },
        );
        Some(Joined {
            id,
            rx,
            queued,
            kill,
        })
    }

    pub fn leave(&self, id: u64) {
        let mut inner = self.lock();
        remove(&mut inner, id);
    }

    pub fn channels(&self) -> Vec<Channel> {
        self.lock().table.all().to_vec()
    }

    /// Queues a control message (text) to one client; false when the
    /// client is gone or was dropped for a full queue.
    pub fn send_text(&self, id: u64, text: String) -> bool {
        let mut inner = self.lock();
        let ok = match inner.clients.get(&id) {
            Some(c) => self.push(c, Message::Text(text.into())),
            None => return false,
        };
        if !ok {
            self.drop_client(&mut inner, id);
        }
        ok
    }

    /// Subscribes; per entry the (subscription id, channel id) taken or
    /// why not. Under sdk.v1 an entry without an id gets the channel's id
    /// when free, else the lowest free one.
    pub fn subscribe(
        &self,
        id: u64,
        subs: &[(Option<u32>, u64)],
    ) -> Vec<Result<(u32, u64), String>> {
        let mut inner = self.lock();
        let max = self.limits.max_subscriptions;
        let mut out = Vec::with_capacity(subs.len());
        for &(sub, ch) in subs {
            if inner.table.get(ch).is_none() {
                out.push(Err(format!("subscribe: no channel {ch}")));
                continue;
            }
            let Some(client) = inner.clients.get_mut(&id) else {
                break;
            };
            if client.subs.contains_key(&ch) {
                out.push(Err(format!(
                    "subscribe: already subscribed to channel {ch}"
                )));
                continue;
            }
            if client.subs.len() >= max {
                out.push(Err(format!(
                    "subscribe: at most {max} subscriptions per client (channel {ch} refused)"
                )));
                continue;
            }
            let used = |s: u32| client.subs.values().any(|&v| v == s);
            let sub = match sub {
                Some(s) if used(s) => {
                    out.push(Err(format!("subscribe: subscription id {s} is in use")));
                    continue;
                }
                Some(s) => s,
                None => {
                    let want = u32::try_from(ch).unwrap_or(0);
                    if !used(want) {
                        want
                    } else {
                        (0..=u32::MAX).find(|&s| !used(s)).unwrap_or(0)
                    }
                }
            };
            client.subs.insert(ch, sub);
            inner.subscribers.entry(ch).or_default().push((id, sub));
            out.push(Ok((sub, ch)));
        }
        out
    }

    /// Unsubscribes; the errors for ids that were not subscriptions.
    pub fn unsubscribe(&self, id: u64, subs: &[u32]) -> Vec<String> {
        let mut inner = self.lock();
        let mut errors = Vec::new();
        for &sub in subs {
            let Some(client) = inner.clients.get_mut(&id) else {
                break;
            };
            let Some(ch) = client.subs.iter().find(|(_, &s)| s == sub).map(|(&c, _)| c) else {
                errors.push(format!("unsubscribe: no subscription {sub}"));
                continue;
            };
            client.subs.remove(&ch);
            if let Some(list) = inner.subscribers.get_mut(&ch) {
                list.retain(|&(c, _)| c != id);
            }
        }
        errors
    }

    /// Queues `msg` within the client's bounds.
    fn push(&self, c: &Client, msg: Message) -> bool {
        let len = match &msg {
            Message::Text(t) => t.len(),
            Message::Binary(b) => b.len(),
            _ => 0,
        };
        let before = c.queued.fetch_add(len, Ordering::AcqRel);
        if before + len > self.limits.queue_bytes || c.tx.try_send((msg, len)).is_err() {
            c.queued.fetch_sub(len, Ordering::AcqRel);
            return false;
        }
        self.stats.forwarded.fetch_add(1, Ordering::Relaxed);
        true
    }

    fn drop_client(&self, inner: &mut Inner, id: u64) {
        if let Some(c) = remove(inner, id) {
            let n = self.stats.dropped.fetch_add(1, Ordering::Relaxed) + 1;
            tracing::warn!(
                "foxglove: dropped client {id} ({}): it does not keep up, its queue is full ({} bytes queued, bounds {} messages, {} bytes); {n} client(s) dropped so far",
                c.peer,
                c.queued.load(Ordering::Relaxed),
                self.limits.queue_messages,
                self.limits.queue_bytes
            );
        }
    }

    /// Queues a message of channel `ch` to its subscribers; the clients
    /// that could not take it are added to `drop`.
    fn fan_out(&self, inner: &Inner, ch: u64, stamp: u64, payload: &[u8], dead: &mut Vec<u64>) {
        let Some(subs) = inner.subscribers.get(&ch) else {
            return;
        };
        for &(client, sub) in subs {
            if let Some(c) = inner.clients.get(&client) {
                let frame = wire::message_data(sub, stamp, payload);
                if !self.push(c, Message::Binary(frame.into())) {
                    dead.push(client);
                }
            }
        }
    }

    /// One frame from the bus.
    pub fn on_frame(&self, scene: &mut Scene, msg: &RawMessage) {
        let h = msg.header();
        let mut inner = self.lock();
        let (ch, new) = inner.table.bus(h.name, h.source, h.schema);
        let mut dead = Vec::new();
        if new {
            if let Some(c) = inner.table.get(ch) {
                let text = wire::advertise(std::slice::from_ref(c));
                for (&id, client) in &inner.clients {
                    if !self.push(client, Message::Text(text.clone().into())) {
                        dead.push(id);
                    }
                }
            }
        }
        let has =
            |inner: &Inner, ch: u64| inner.subscribers.get(&ch).is_some_and(|s| !s.is_empty());
        let wanted: Vec<Derived> = Derived::ALL
            .into_iter()
            .filter(|&d| has(&inner, inner.table.derived(d)))
            .collect();
        let subscribed = has(&inner, ch);
        let raw = matches!(
            inner.table.get(ch).map(|c| &c.kind),
            Some(Kind::Bus { raw: true, .. })
        );
        let for_scene = !raw && Scene::needs(h.name, |d| wanted.contains(&d));
        if subscribed || for_scene {
            let value = if raw {
                Ok(raw_frame(&h, msg.payload()))
            } else {
                payload_to_json(h.name, h.schema, msg.payload())
            };
            match value {
                Ok(value) => {
                    if subscribed {
                        let text = value.to_string();
                        self.fan_out(&inner, ch, h.stamp, text.as_bytes(), &mut dead);
                    }
                    if for_scene {
                        for out in scene.ingest(h.name, h.stamp, &value, |d| wanted.contains(&d)) {
                            let text = out.value.to_string();
                            let dch = inner.table.derived(out.derived);
                            self.fan_out(&inner, dch, h.stamp, text.as_bytes(), &mut dead);
                        }
                    }
                }
                Err(e) => {
                    let n = self.stats.undecodable.fetch_add(1, Ordering::Relaxed) + 1;
                    if n.is_power_of_two() {
                        tracing::warn!(
                            "foxglove: {} from {}: {e} ({n} such frames)",
                            h.name,
                            h.source
                        );
                    }
                }
            }
        }
        dead.sort_unstable();
        dead.dedup();
        for id in dead {
            self.drop_client(&mut inner, id);
        }
    }
}

fn remove(inner: &mut Inner, id: u64) -> Option<Client> {
    let c = inner.clients.remove(&id)?;
    for ch in c.subs.keys() {
        if let Some(list) = inner.subscribers.get_mut(ch) {
            list.retain(|&(client, _)| client != id);
        }
    }
    c.kill.cancel();
    Some(c)
}
