//! How a process joins the hub.

use std::time::Duration;

use oberon_protocol::control::Overflow;
use oberon_protocol::frame::DEFAULT_MAX_FRAME;

/// How long a new zenoh process waits for an answer to "is my name taken?".
pub const DEFAULT_NAME_CHECK: Duration = Duration::from_millis(300);

/// The default hub address, as in MOOS's habit of one well-known port.
pub const DEFAULT_HUB: &str = "127.0.0.1:7500";

/// Join zenoh directly instead of a hub (`Options::zenoh`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ZenohOptions {
    pub domain: String,
    /// `peer`, `client` or `router`.
    pub mode: String,
    pub connect: Vec<String>,
    pub listen: Vec<String>,
    pub multicast: bool,
    /// How long to wait for a live process of the same name before joining.
    pub name_check: Duration,
    /// zenoh link lease, ms: how soon a silent peer counts as gone.
    pub lease_ms: Option<u64>,
    /// TLS on `tls/` endpoints.
    pub tls: Option<crate::zenoh_config::ZenohTls>,
    /// zenoh user/password authentication.
    pub auth: Option<crate::zenoh_config::ZenohAuth>,
}

impl ZenohOptions {
    pub fn new(domain: impl Into<String>) -> ZenohOptions {
        ZenohOptions {
            domain: domain.into(),
            mode: "peer".into(),
            connect: Vec::new(),
            listen: Vec::new(),
            multicast: false,
            name_check: DEFAULT_NAME_CHECK,
            lease_ms: None,
            tls: None,
            auth: None,
        }
    }
}

/// Connection options; `Options::new(name, hub)` gives sensible defaults.
#[derive(Debug, Clone)]
pub struct Options {
    pub name: String,
    pub hub: String,
    pub token: Option<String>,
    /// Allows sending under other processes' names (playback only).
    pub replay: bool,
    /// The receive queue asked of the hub.
    pub queue_frames: u32,
    pub queue_bytes: u64,
    pub overflow: Overflow,
    /// Reconnect with backoff when the hub goes away.
    pub reconnect: bool,
    /// Outgoing bytes buffered before publishers wait.
    pub outbox_bytes: usize,
    pub max_frame: usize,
    /// With no frame from the hub for this long, the link is taken as dead.
    pub ping_timeout: Duration,
    /// Asks the hub to wait this long for a frame from us before it takes
    /// the link as dead (and discards our queue); the hub clamps it to its
    /// bounds. None: the hub's own timeout.
    pub hub_ping_timeout: Option<Duration>,
    pub handshake_timeout: Duration,
    /// Messages buffered per subscription before the reader waits.
    pub subscription_capacity: usize,
    pub backoff_min: Duration,
    pub backoff_max: Duration,
    /// When set, the process joins zenoh directly and `hub` is unused.
    pub zenoh: Option<ZenohOptions>,
    /// TLS on the TCP link to the hub (its CA; a client certificate for
    /// mutual TLS); None: plain TCP, for a loopback hub.
    pub tls: Option<crate::tls::TlsOptions>,
}

impl Options {
    pub fn new(name: impl Into<String>, hub: impl Into<String>) -> Options {
        Options {
            name: name.into(),
            hub: hub.into(),
            token: None,
            replay: false,
            queue_frames: 8192,
            queue_bytes: 16 * 1024 * 1024,
            overflow: Overflow::DropOldest,
            reconnect: true,
            outbox_bytes: 1024 * 1024,
            max_frame: DEFAULT_MAX_FRAME,
            ping_timeout: Duration::from_secs(5),
            hub_ping_timeout: None,
            handshake_timeout: Duration::from_secs(5),
            subscription_capacity: 4096,
            backoff_min: Duration::from_millis(50),
            backoff_max: Duration::from_secs(2),
            zenoh: None,
            tls: None,
        }
    }

    /// A process on zenoh without a hub (`hub` is ignored).
    pub fn zenoh(mut self, zenoh: ZenohOptions) -> Self {
        self.zenoh = Some(zenoh);
        self
    }

    /// TLS to the hub (None: plain TCP).
    pub fn tls(mut self, tls: Option<crate::tls::TlsOptions>) -> Self {
        self.tls = tls;
        self
    }

    pub fn token(mut self, token: Option<String>) -> Self {
        self.token = token;
        self
    }

    pub fn replay(mut self, replay: bool) -> Self {
        self.replay = replay;
        self
    }

    pub fn queue(mut self, frames: u32, bytes: u64) -> Self {
        self.queue_frames = frames;
        self.queue_bytes = bytes;
        self
    }

    pub fn overflow(mut self, overflow: Overflow) -> Self {
        self.overflow = overflow;
        self
    }

    pub fn reconnect(mut self, reconnect: bool) -> Self {
        self.reconnect = reconnect;
        self
    }

    pub fn outbox_bytes(mut self, bytes: usize) -> Self {
        self.outbox_bytes = bytes;
        self
    }

    /// Asks the hub for a longer (or shorter) ping timeout on every link.
    pub fn hub_ping_timeout(mut self, timeout: Option<Duration>) -> Self {
        self.hub_ping_timeout = timeout;
        self
    }

    pub fn subscription_capacity(mut self, capacity: usize) -> Self {
        self.subscription_capacity = capacity.max(1);
        self
    }
}
