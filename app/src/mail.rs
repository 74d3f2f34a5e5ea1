//! Mail: one frame from the inbox, decoded once by the framework into the
//! type its subscription named (or left raw for a raw subscription).

use std::any::Any;

use oberon_client::RecvError;
use oberon_protocol::frame::Frame;
use oberon_protocol::glob::glob_match;
use oberon_protocol::header::HeaderRef;
use oberon_protocol::topic::{Payload, Topic};

/// A message the app subscribed to.
#[derive(Debug)]
pub struct Mail {
    frame: Frame,
    value: Option<Box<dyn Any>>,
}

impl Mail {
    /// The header (name, source, stamp, seq), read from the frame.
    pub fn header(&self) -> HeaderRef<'_> {
        // The inbox only holds frames whose header decoded.
        self.frame.header().unwrap_or(HeaderRef::NONE)
    }

    pub fn name(&self) -> &str {
        self.header().name
    }

    pub fn source(&self) -> &str {
        self.header().source
    }

    /// The payload as `topic`'s type, when this is that message.
    pub fn get<T: Payload + 'static>(&self, topic: &Topic<T>) -> Option<&T> {
        if self.name() != topic.name() {
            return None;
        }
        self.value.as_ref()?.downcast_ref::<T>()
    }

    /// Whether this is `topic`'s message.
    pub fn is<T: Payload>(&self, topic: &Topic<T>) -> bool {
        self.name() == topic.name()
    }

    /// The frame as received, for apps that keep or forward it.
    pub fn frame(&self) -> &Frame {
        &self.frame
    }

    pub fn into_frame(self) -> Frame {
        self.frame
    }
}

type Decoder = fn(&str, &Frame) -> Result<Box<dyn Any>, RecvError>;

/// One subscription of the app: name and source globs, and how to decode.
#[derive(Debug, Clone)]
pub struct Interest {
    pub(crate) name: String,
    pub(crate) source: String,
    decode: Option<Decoder>,
}

impl Interest {
    pub(crate) fn typed<T: Payload + 'static>(topic: &Topic<T>) -> Interest {
        Interest {
            name: topic.name().to_owned(),
            source: "*".into(),
            decode: Some(decode_boxed::<T>),
        }
    }

    pub(crate) fn raw(name_glob: &str) -> Interest {
        Interest {
            name: name_glob.to_owned(),
            source: "*".into(),
            decode: None,
        }
    }

    /// Only messages from sources matching `glob`.
    pub fn from(&mut self, glob: &str) -> &mut Interest {
        self.source = glob.to_owned();
        self
    }

    fn matches(&self, header: &HeaderRef<'_>) -> bool {
        glob_match(&self.name, header.name)
            && (header.dest.is_some() || glob_match(&self.source, header.source))
    }
}

fn decode_boxed<T: Payload + 'static>(
    process: &str,
    frame: &Frame,
) -> Result<Box<dyn Any>, RecvError> {
    oberon_client::decode_message::<T>(process, frame).map(|m| Box::new(m.value) as Box<dyn Any>)
}

/// Turns a frame into mail by the first interest it matches: `Ok(None)`
/// when it matches none (a filter just removed), `Err` when its schema is
/// not the subscribed type's or it does not decode.
pub(crate) fn sort(
    process: &str,
    interests: &[Interest],
    frame: Frame,
) -> Result<Option<Mail>, RecvError> {
    let Ok(header) = frame.header() else {
        return Ok(None);
    };
    let Some(interest) = interests.iter().find(|i| i.matches(&header)) else {
        return Ok(None);
    };
    let value = match interest.decode {
        Some(decode) => Some(decode(process, &frame)?),
        None => None,
    };
    Ok(Some(Mail { frame, value }))
}
