//! What a device back end's task (serial line, capture file) sends into
//! the app's loop: each ping as read, the end of a pass, the end, or why
//! it stopped. The app processes and publishes them (`output`).

use oberon_app::EventSender;

use crate::setup::Error;

/// One item from a device task.
#[derive(Debug)]
pub enum DeviceEvent {
    /// A ping: head bearing (vehicle frame, radians), range, bins.
    Ping {
        bearing: f64,
        max_range_m: f64,
        bins: Vec<u8>,
    },
    /// The end of the data or of a pass: publish what is still held.
    Flush,
    /// No more pings: the app stops.
    End,
    Failed(Error),
}

/// The task's end of the app's event queue.
#[derive(Debug, Clone)]
pub struct Events(pub EventSender);

/// The app is gone (it stopped or failed): the task ends too.
#[derive(Debug)]
pub struct AppGone;

/// How a back end's task ends early: its device or file failed, or the app
/// is gone.
#[derive(Debug)]
pub enum Stop {
    Failed(Error),
    AppGone,
}

impl From<Error> for Stop {
    fn from(e: Error) -> Stop {
        Stop::Failed(e)
    }
}

impl From<AppGone> for Stop {
    fn from(_: AppGone) -> Stop {
        Stop::AppGone
    }
}

impl Events {
    pub async fn send(&self, event: DeviceEvent) -> Result<(), AppGone> {
        self.0.send(Box::new(event)).await.map_err(|_| AppGone)
    }

    /// Reports how the task ended: an error, or the end of the data.
    pub async fn finish(&self, result: Result<(), Error>) {
        let last = match result {
            Ok(()) => DeviceEvent::End,
            Err(e) => DeviceEvent::Failed(e),
        };
        let _ = self.send(last).await;
    }
}
