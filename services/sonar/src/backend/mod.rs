//! The sonar's I/O: where pings come from and where they go. Everything
//! here touches the outside world (the bus, serial lines, files, clocks);
//! the codecs, the processing and the ping synthesis it drives are the
//! crate's pure modules.
//!
//! - `event`: what the serial and file tasks send into the app's loop.
//! - `output`: the one path every ping takes: SONAR_PING, then the
//!   processing (principal returns, landmarks) and PRINCIPAL_RETURN /
//!   LANDMARK_OBS; shared by all back ends.
//! - `sim`: pings synthesised from SIM_WORLD and SIM_TRUTH.
//! - `serial`: a SeaNet host driving a real head over a tty.
//! - `file`: a raw capture (SeaNet or Imagenex 881A) played back.
//! - `fake_head`: the other end of `serial`, a simulated head on a
//!   pseudo-terminal or device, for tests and bench work.
//! - `tty`: raw serial lines and pseudo-terminals (rustix, no unsafe).

pub mod event;
pub mod fake_head;
pub mod file;
pub mod output;
pub mod serial;
pub mod sim;
pub mod tty;

pub use crate::setup::FilePlayback;
pub use event::{DeviceEvent, Events};
pub use fake_head::{FakeHeadConfig, Faults};
pub use output::PingOutput;
pub use sim::SimHead;
pub use tty::Tty;
