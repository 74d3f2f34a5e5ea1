//! Subscriptions: typed and raw message streams, and the callback form.
//!
//! A subscription registers with the hub on its first poll (so that
//! `.from(glob)` can refine it first) or on `ready()`, which also waits
//! until the hub has applied it. Dropping it unsubscribes.

use std::marker::PhantomData;
use std::pin::Pin;
use std::task::{Context, Poll};
use std::time::Duration;

use futures_core::Stream;
use tokio::sync::mpsc;

use crate::error::RecvError;
use crate::Comms;
use oberon_protocol::codec;
use oberon_protocol::frame::Frame;
use oberon_protocol::glob::is_valid_glob;
use oberon_protocol::header::{Header, HeaderRef};
use oberon_protocol::topic::Payload;

/// A typed message with its header.
#[derive(Debug, Clone, PartialEq)]
pub struct Message<T> {
    pub header: Header,
    pub value: T,
}

impl<T> Message<T> {
    pub fn source(&self) -> &str {
        &self.header.source
    }
}

/// A frame as received, header decoded on demand without allocation.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RawMessage {
    pub frame: Frame,
}

impl RawMessage {
    pub fn header(&self) -> HeaderRef<'_> {
        // The reader only hands on frames whose header decoded.
        self.frame.header().unwrap_or(HeaderRef::NONE)
    }

    pub fn payload(&self) -> &[u8] {
        self.frame.payload()
    }
}

#[derive(Debug)]
struct Registration {
    comms: Comms,
    id: u32,
    rx: mpsc::Receiver<Frame>,
}

impl Drop for Registration {
    fn drop(&mut self) {
        self.comms.unregister(self.id);
    }
}

/// What a typed and a raw subscription share.
#[derive(Debug)]
struct Core {
    comms: Comms,
    name: String,
    source: String,
    registration: Option<Registration>,
    bad_filter: Option<String>,
}

impl Core {
    fn new(comms: Comms, name: String) -> Core {
        let bad_filter = (!is_valid_glob(&name)).then(|| name.clone());
        Core {
            comms,
            name,
            source: "*".into(),
            registration: None,
            bad_filter,
        }
    }

    fn set_source(&mut self, glob: &str) {
        if !is_valid_glob(glob) {
            self.bad_filter = Some(glob.to_owned());
        }
        self.source = glob.to_owned();
        // A refinement after registration re-registers.
        self.registration = None;
    }

    fn bad_filter_error(&mut self) -> Option<RecvError> {
        self.bad_filter.take().map(|glob| RecvError::BadFilter {
            process: self.comms.name().to_owned(),
            glob,
        })
    }

    fn registration(&mut self) -> &mut Registration {
        if self.registration.is_none() {
            let (id, rx) = self.comms.register(&self.name, &self.source);
            self.registration = Some(Registration {
                comms: self.comms.clone(),
                id,
                rx,
            });
        }
        self.registration.as_mut().expect("registered above")
    }

    async fn ready(&mut self) -> bool {
        self.registration();
        self.comms.barrier(Duration::from_secs(5)).await
    }

    fn poll_frame(&mut self, cx: &mut Context<'_>) -> Poll<Option<Frame>> {
        self.registration().rx.poll_recv(cx)
    }
}

/// A typed stream of `Message<T>`; a frame of another schema is an error item.
#[derive(Debug)]
pub struct Subscription<T> {
    core: Core,
    _payload: PhantomData<fn() -> T>,
}

impl<T: Payload> Subscription<T> {
    pub(crate) fn new(comms: Comms, name: String) -> Subscription<T> {
        Subscription {
            core: Core::new(comms, name),
            _payload: PhantomData,
        }
    }

    /// Only messages whose source matches `glob`.
    pub fn from(mut self, glob: &str) -> Self {
        self.core.set_source(glob);
        self
    }

    /// Registers now and waits until the hub applies the filter.
    pub async fn ready(&mut self) -> bool {
        self.core.ready().await
    }

    /// The next message, or `None` when the connection is closed for good.
    pub async fn recv(&mut self) -> Option<Result<Message<T>, RecvError>> {
        std::future::poll_fn(|cx| self.poll_item(cx)).await
    }

    fn poll_item(&mut self, cx: &mut Context<'_>) -> Poll<Option<Result<Message<T>, RecvError>>> {
        if let Some(e) = self.core.bad_filter_error() {
            return Poll::Ready(Some(Err(e)));
        }
        self.core
            .poll_frame(cx)
            .map(|f| f.map(|frame| decode_message(self.core.comms.name(), &frame)))
    }

    /// Calls `f` for every item on a task of its own, until the link closes
    /// or the returned handle is aborted.
    pub fn callback<F>(mut self, mut f: F) -> tokio::task::JoinHandle<()>
    where
        F: FnMut(Result<Message<T>, RecvError>) + Send + 'static,
    {
        self.core.registration();
        tokio::spawn(async move {
            while let Some(item) = self.recv().await {
                f(item);
            }
        })
    }
}

/// Decodes `frame` as a `T` for `process`: a frame of another schema, or
/// one that does not decode, is an error naming the message and its source.
pub fn decode_message<T: Payload>(process: &str, frame: &Frame) -> Result<Message<T>, RecvError> {
    let header = frame.header().map_err(|e| RecvError::Decode {
        process: process.to_owned(),
        name: "?".into(),
        source_name: "?".into(),
        reason: e.to_string(),
    })?;
    if header.schema != T::SCHEMA {
        return Err(RecvError::SchemaMismatch {
            process: process.to_owned(),
            name: header.name.to_owned(),
            source_name: header.source.to_owned(),
            expected: T::SCHEMA,
            got: header.schema,
            type_name: T::TYPE_NAME,
        });
    }
    let value =
        codec::decode_exact::<T>(frame.payload(), "payload").map_err(|e| RecvError::Decode {
            process: process.to_owned(),
            name: header.name.to_owned(),
            source_name: header.source.to_owned(),
            reason: e.to_string(),
        })?;
    Ok(Message {
        header: header.to_owned_header(),
        value,
    })
}

impl<T: Payload> Stream for Subscription<T> {
    type Item = Result<Message<T>, RecvError>;

    fn poll_next(self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<Option<Self::Item>> {
        self.get_mut().poll_item(cx)
    }
}

/// An untyped stream of frames by name glob (spy, logger, bench).
#[derive(Debug)]
pub struct RawSubscription {
    core: Core,
}

impl RawSubscription {
    pub(crate) fn new(comms: Comms, name_glob: String) -> RawSubscription {
        RawSubscription {
            core: Core::new(comms, name_glob),
        }
    }

    pub fn from(mut self, glob: &str) -> Self {
        self.core.set_source(glob);
        self
    }

    pub async fn ready(&mut self) -> bool {
        self.core.ready().await
    }

    pub async fn recv(&mut self) -> Option<Result<RawMessage, RecvError>> {
        std::future::poll_fn(|cx| self.poll_item(cx)).await
    }

    /// Waits for a frame, then takes it and whatever else is waiting, up to
    /// `limit` in all, into `frames`. Returns how many were added; 0 means
    /// the subscription ended. For consumers of floods (the logger), one
    /// wake-up per batch instead of one per frame.
    pub async fn recv_many(
        &mut self,
        frames: &mut Vec<Frame>,
        limit: usize,
    ) -> Result<usize, RecvError> {
        if let Some(e) = self.core.bad_filter_error() {
            return Err(e);
        }
        Ok(self.core.registration().rx.recv_many(frames, limit).await)
    }

    fn poll_item(&mut self, cx: &mut Context<'_>) -> Poll<Option<Result<RawMessage, RecvError>>> {
        if let Some(e) = self.core.bad_filter_error() {
            return Poll::Ready(Some(Err(e)));
        }
        self.core
            .poll_frame(cx)
            .map(|f| f.map(|frame| Ok(RawMessage { frame })))
    }
}

impl Stream for RawSubscription {
    type Item = Result<RawMessage, RecvError>;

    fn poll_next(self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<Option<Self::Item>> {
        self.get_mut().poll_item(cx)
    }
}
