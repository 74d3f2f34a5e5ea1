//! oberon-sonar: the sonar driver's library, for a SeaKing-like scanning
//! sonar (thesis 5.5, 6.2).
//!
//! It holds the pure parts of the `oberon sonar` process: the Tritech SeaNet
//! and Imagenex 881A codecs with a streaming, resynchronising decoder; a
//! protocol-neutral packet model and the `decode --json` report; ping
//! synthesis for the `sim` back end; and the thesis's processing, principal
//! returns (6.2.1) and point landmarks (6.2.2).
//!
//! The codec, processing and synthesis modules do no I/O: no networking,
//! no bus, no serial ports, no files, no clocks or threads. Callers pass
//! bytes, pings, time stamps and noise in, and get values out; `head_sim`
//! (the simulated head's protocol) is pure in the same way. All I/O lives in
//! `backend` (the bus publishing path, the sim, serial and file back ends,
//! the fake head, raw ttys and pseudo-terminals) and `process`, the
//! `oberon sonar` process as an `oberon_app::App` ([`Sonar`]) that picks a
//! back end.

pub mod angle;
pub mod backend;
pub mod capture;
pub mod config;
pub mod decoder;
pub mod error;
pub mod head_command;
pub mod head_sim;
pub mod imagenex;
pub mod landmarks;
pub mod packet;
pub mod principal;
pub mod process;
pub mod processor;
pub mod scan;
pub mod seanet;
pub mod setup;
pub mod synth;

pub use capture::{decode_capture, report_json, CaptureReport, DecodedPacket, Protocol};
pub use config::{
    LandmarkConfig, PrincipalConfig, ProcessingConfig, ScanConfig, SerialConfig, SonarConfig,
    SynthConfig,
};
pub use decoder::{Decoder, Framer, Item, Undecodable};
pub use error::{ConfigError, EncodeError, FrameError};
pub use imagenex::Imagenex881Framer;
pub use landmarks::{LandmarkExtractor, LandmarkObs, ReturnSample};
pub use packet::{Packet, PacketKind};
pub use principal::{PrincipalDetector, PrincipalReturn};
pub use process::Sonar;
pub use processor::{Ping, SonarProcessor};
pub use scan::ScanHead;
pub use seanet::SeaNetFramer;
pub use setup::{Backend, FilePlayback, Settings};
pub use synth::{synth_ping, Noise, Pose, SplitMix64, Target, World};
