//! `oberon-gpf`: the mapping mathematics of OberonSuite, after Newman's 1999 thesis.
//!
//! This crate is for the two SLAM filters the vehicle runs side by side:
//! - the **GPF** (geometric projection filter, thesis ch. 4): a relative map filter
//!   ([`rmf`]) fed with ACRM observations ([`acrm`], eq. 6.2-6.5), loop constraints
//!   over the map network ([`network`], [`constraints`]), the constrained projection
//!   ([`projection`], eq. 4.34-4.36) run on a schedule apart from the O(1) updates
//!   ([`scheduler`], [`gpf`]), and the absolute map / vehicle fix deduced from it
//!   ([`absolute`], eq. 4.42);
//! - the **AMF** (absolute map filter, EKF-SLAM, thesis ch. 2) in [`amf`], and the
//!   odometry error model and the range-noise model both filters share ([`motion`],
//!   [`sensor_noise`]);
//! - a textbook EKF-SLAM written apart from the AMF, as the reference the figures are
//!   ratios to ([`baseline`]);
//! - online data association by NIS gating ([`association`]);
//! - a loader for the UTIAS MRCLAM text files ([`mrclam`]); the incremental
//!   [`mapper`] that feeds events one at a time through both filters, and the offline
//!   runner over a time-ordered event list built on it ([`offline`]); the events,
//!   configuration and results they share ([`vocabulary`], [`id`]), the settings
//!   chosen from what an input carries ([`defaults`]) and the run's metrics
//!   ([`evaluate`], [`metrics`]);
//! - what the suite's bus messages (LANDMARK_OBS, HEADING, THRUSTER_CMD) mean to the
//!   mapper, in [`feed`]: shared by the bus process and `oberon map run` over a log, so
//!   that both compute the same maps from the same messages;
//! - the bus process [`process::Gpf`], an app on the framework (`oberon-app`), which
//!   drives the [`feed`] and publishes MAP_RELATIVE, MAP_ABSOLUTE and VEHICLE_POSE for both
//!   filters.
//!
//! What it must not do: the [`process`] module is the only part that talks to the bus
//! (or uses async, clocks or threads); every other module is pure mathematics with no
//! I/O except reading the MRCLAM dataset files in [`mrclam`] ([`feed`] decodes payloads
//! handed to it but never touches a socket or a clock). The CLI lives in
//! `tools/oberon` and calls the functions here. Bad input (files, observations,
//! messages, configurations) yields an error, never a panic.

pub mod absolute;
pub mod acrm;
pub mod amf;
pub mod association;
pub mod baseline;
pub mod bridge_window;
pub mod constraints;
pub mod defaults;
pub mod error;
pub mod evaluate;
pub mod feed;
pub mod gpf;
pub mod id;
pub mod linalg;
pub mod mapper;
pub mod metrics;
pub mod motion;
pub mod mrclam;
pub mod network;
pub mod observation;
pub mod offline;
pub mod process;
pub mod projection;
pub mod rmf;
pub mod scheduler;
pub mod sensor_noise;
pub mod vocabulary;

pub use absolute::{AbsoluteLandmark, AbsoluteMap, Seed, Traversal, VehicleFix};
pub use acrm::{acrm_observation, AcrmObservation, AcrmPairer, PairingPolicy, PairingRule};
pub use amf::{Amf, AmfConfig, AmfOutcome, VehicleModel};
pub use association::{Association, AssociationConfig, Associator, Candidate, LabelPolicy};
pub use constraints::{ConstraintCounts, ConstraintRow, ExternalConstraint, Loop, LoopRule};
pub use error::GpfError;
pub use feed::{Feed, FeedConfig, Output};
pub use gpf::{Gpf, GpfConfig};
pub use mapper::{History, Mapper, Step};
pub use network::MapNetwork;
pub use observation::{LandmarkId, VlmObservation};
pub use offline::{run_offline, run_offline_with_history, Event, OfflineConfig, OfflineResult};
pub use projection::{project, ConstrainedMap};
pub use rmf::{RelativeState, Rmf, RmfUpdate};
pub use scheduler::{SchedulePolicy, Scheduler};
