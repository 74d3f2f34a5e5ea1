//! Sonar settings, read from the mission file (`[sonar]` and its tables).
//!
//! Every table takes defaults for missing keys and rejects unknown keys, so
//! a misspelt threshold is an error rather than silently ignored.

use oberon_protocol::units::de as units;
use serde::{Deserialize, Serialize};

use crate::error::ConfigError;

/// Everything the sonar process needs besides the bus address.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SonarConfig {
    pub scan: ScanConfig,
    pub processing: ProcessingConfig,
    pub synth: SynthConfig,
    pub serial: SerialConfig,
}

impl SonarConfig {
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.scan.validate()?;
        self.processing.validate()?;
        self.synth.validate()?;
        self.serial.validate()
    }
}

/// The `serial` back end: a SeaNet head on a serial line (`[sonar.serial]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SerialConfig {
    /// The head's tty, e.g. /dev/ttyUSB0; `--device` overrides it.
    pub device: String,
    /// Line speed; a SeaKing talks at 115200 (thesis 5.5.2); `--baud` overrides.
    pub baud: u32,
    /// The head's SeaNet node id (2 for a sonar).
    pub node: u8,
    /// The host's node id (255, as SeaNet surface software uses).
    pub host_node: u8,
    /// How long to wait for a reply before sending the request again.
    #[serde(deserialize_with = "units::seconds")]
    pub reply_timeout_s: f64,
    /// Re-sends before giving up with an error naming the device.
    pub retries: u32,
    /// Send mtReBoot before setting the head up (clears its old state).
    pub reboot: bool,
}

impl Default for SerialConfig {
    fn default() -> Self {
        Self {
            device: String::new(),
            baud: 115_200,
            node: 2,
            host_node: 255,
            reply_timeout_s: 1.0,
            retries: 3,
            reboot: false,
        }
    }
}

impl SerialConfig {
    pub fn validate(&self) -> Result<(), ConfigError> {
        if !(50..=4_000_000).contains(&self.baud) {
            return Err(ConfigError::new(
                "serial.baud",
                format!("{} is outside 50..=4000000", self.baud),
            ));
        }
        positive("serial.reply_timeout_s", self.reply_timeout_s)?;
        if self.reply_timeout_s > 3600.0 {
            return Err(ConfigError::new(
                "serial.reply_timeout_s",
                format!("{} s is more than an hour", self.reply_timeout_s),
            ));
        }
        if self.node == self.host_node {
            return Err(ConfigError::new(
                "serial.node",
                format!("the head and the host cannot both be node {}", self.node),
            ));
        }
        Ok(())
    }
}

/// The scanning head: a SeaKing-like pencil beam turning continuously.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ScanConfig {
    /// Time for one full 360 degree turn (thesis 6.3.1: 3 s).
    #[serde(deserialize_with = "units::seconds")]
    pub scan_period_s: f64,
    /// Step between pings; rounded to the head's 1/16 gradian units.
    #[serde(deserialize_with = "units::degrees")]
    pub step_deg: f64,
    /// W, the maximum range (thesis 6.3.1: 20 m).
    #[serde(deserialize_with = "units::metres")]
    pub max_range_m: f64,
    /// N_s, echo bins per ping.
    pub bins: usize,
}

impl Default for ScanConfig {
    fn default() -> Self {
        Self {
            scan_period_s: 3.0,
            step_deg: 0.9,
            max_range_m: 20.0,
            bins: 400,
        }
    }
}

impl ScanConfig {
    pub fn validate(&self) -> Result<(), ConfigError> {
        positive("scan.scan_period_s", self.scan_period_s)?;
        if !(self.step_deg >= 0.05625 && self.step_deg <= 45.0) {
            return Err(ConfigError::new(
                "scan.step_deg",
                format!("{} is outside 0.05625..=45 degrees", self.step_deg),
            ));
        }
        positive("scan.max_range_m", self.max_range_m)?;
        if !(8..=8192).contains(&self.bins) {
            return Err(ConfigError::new(
                "scan.bins",
                format!("{} is outside 8..=8192", self.bins),
            ));
        }
        Ok(())
    }
}

/// Thresholds for thesis 6.2.1 and 6.2.2.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ProcessingConfig {
    pub principal: PrincipalConfig,
    pub landmarks: LandmarkConfig,
}

impl ProcessingConfig {
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.principal.validate()?;
        self.landmarks.validate()
    }
}

/// Principal return detection, thesis 6.2.1 and Figure 6.6.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PrincipalConfig {
    /// T_e: bins below this are set to zero.
    pub noise_threshold: u8,
    /// k: FIR taps (a moving average over the last k bins).
    pub fir_taps: usize,
    /// T_Sigma: the FIR output (mean of k bins) must exceed this.
    pub fir_threshold: f64,
    /// Blind distance: echoes closer than this are transducer ringing.
    #[serde(deserialize_with = "units::metres")]
    pub blanking_m: f64,
}

impl Default for PrincipalConfig {
    fn default() -> Self {
        Self {
            noise_threshold: 24,
            fir_taps: 5,
            fir_threshold: 40.0,
            blanking_m: 0.8,
        }
    }
}

impl PrincipalConfig {
    pub fn validate(&self) -> Result<(), ConfigError> {
        if !(1..=64).contains(&self.fir_taps) {
            return Err(ConfigError::new(
                "processing.principal.fir_taps",
                format!("{} is outside 1..=64", self.fir_taps),
            ));
        }
        if !(self.fir_threshold >= 0.0 && self.fir_threshold < 255.0) {
            return Err(ConfigError::new(
                "processing.principal.fir_threshold",
                format!("{} is outside 0..255", self.fir_threshold),
            ));
        }
        non_negative("processing.principal.blanking_m", self.blanking_m)
    }
}

/// Point landmark extraction, thesis 6.2.2 and Figure 6.7.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LandmarkConfig {
    /// A valley edge in B_e must be at least this steep (range jump, m).
    #[serde(deserialize_with = "units::metres")]
    pub edge_threshold_m: f64,
    /// Principal ranges along a valley floor may spread this much.
    #[serde(deserialize_with = "units::metres")]
    pub range_tolerance_m: f64,
    /// Narrower valleys are spurious pings.
    pub min_width_pings: usize,
    /// Wider valleys (angle) are not point-like: walls near normal incidence.
    #[serde(deserialize_with = "units::degrees")]
    pub max_width_deg: f64,
    /// Wider valleys (metres across, after removing the beam width) are not point-like.
    #[serde(deserialize_with = "units::metres")]
    pub max_extent_m: f64,
    /// The head's beam width, removed from a valley's angular width.
    #[serde(deserialize_with = "units::degrees")]
    pub beam_width_deg: f64,
    /// Pings without a return tolerated inside a valley.
    pub max_dropout_pings: usize,
    /// Keep a valley that has one side against a nearer reflector if the
    /// beam swept fully across it. Off: such a landmark is not spatially
    /// distinct (thesis 6.2.2), and walls seen past a target pass as points.
    pub accept_partly_hidden: bool,
    /// A bearing jump larger than this between pings restarts the edge buffer.
    #[serde(deserialize_with = "units::degrees")]
    pub max_bearing_gap_deg: f64,
    /// Candidates closer than this (m) are one landmark (clustering).
    #[serde(deserialize_with = "units::metres")]
    pub cluster_radius_m: f64,
    /// Pings a candidate waits in the potential landmark buffer.
    pub cluster_hold_pings: usize,
    /// Capacity of the potential landmark buffer.
    pub max_pending: usize,
    /// Floor of the reported range sigma.
    #[serde(deserialize_with = "units::metres")]
    pub sigma_range_m: f64,
    /// Floor of the reported bearing sigma.
    #[serde(deserialize_with = "units::degrees")]
    pub sigma_bearing_deg: f64,
}

impl Default for LandmarkConfig {
    fn default() -> Self {
        Self {
            edge_threshold_m: 1.0,
            range_tolerance_m: 0.3,
            min_width_pings: 2,
            max_width_deg: 12.0,
            max_extent_m: 1.0,
            beam_width_deg: 3.0,
            max_dropout_pings: 1,
            accept_partly_hidden: false,
            max_bearing_gap_deg: 5.0,
            cluster_radius_m: 0.75,
            cluster_hold_pings: 12,
            max_pending: 32,
            sigma_range_m: 0.1,
            sigma_bearing_deg: 1.0,
        }
    }
}

impl LandmarkConfig {
    pub fn validate(&self) -> Result<(), ConfigError> {
        positive(
            "processing.landmarks.edge_threshold_m",
            self.edge_threshold_m,
        )?;
        non_negative(
            "processing.landmarks.range_tolerance_m",
            self.range_tolerance_m,
        )?;
        if self.min_width_pings < 1 {
            return Err(ConfigError::new(
                "processing.landmarks.min_width_pings",
                "must be at least 1",
            ));
        }
        positive("processing.landmarks.max_width_deg", self.max_width_deg)?;
        positive("processing.landmarks.max_extent_m", self.max_extent_m)?;
        non_negative("processing.landmarks.beam_width_deg", self.beam_width_deg)?;
        positive(
            "processing.landmarks.max_bearing_gap_deg",
            self.max_bearing_gap_deg,
        )?;
        non_negative(
            "processing.landmarks.cluster_radius_m",
            self.cluster_radius_m,
        )?;
        if !(1..=1024).contains(&self.max_pending) {
            return Err(ConfigError::new(
                "processing.landmarks.max_pending",
                format!("{} is outside 1..=1024", self.max_pending),
            ));
        }
        positive("processing.landmarks.sigma_range_m", self.sigma_range_m)?;
        positive(
            "processing.landmarks.sigma_bearing_deg",
            self.sigma_bearing_deg,
        )
    }
}

/// The `sim` back end's acoustic model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SynthConfig {
    /// -3 dB beam width of the simulated head (SeaKing 0.6 MHz: about 3 degrees).
    #[serde(deserialize_with = "units::degrees")]
    pub beam_width_deg: f64,
    /// Radius of a point target; widens its return in bearing.
    #[serde(deserialize_with = "units::metres")]
    pub target_radius_m: f64,
    /// Peak amplitude of a target on the beam axis.
    pub target_amplitude: f64,
    /// Peak amplitude of a wall at normal incidence.
    pub wall_amplitude: f64,
    /// Wall return falls off as a Gaussian of the incidence angle, this sigma.
    #[serde(deserialize_with = "units::degrees")]
    pub wall_incidence_sigma_deg: f64,
    /// Pool corners reflect like strong point targets, this peak amplitude.
    pub corner_amplitude: f64,
    /// Multipath echoes at 2 and 3 times the wall distance, this fraction per bounce.
    pub multipath_gain: f64,
    /// Chance per bin of a reverberation speckle after a wall return.
    pub reverb_probability: f64,
    /// Length of the transducer ringing.
    #[serde(deserialize_with = "units::metres")]
    pub ringing_m: f64,
    /// Amplitude of the ringing at the transducer.
    pub ringing_amplitude: f64,
    /// Uniform background noise 0..=noise_max (15 is 4 bits).
    pub noise_max: u8,
    /// Chance per bin of an impulsive noise spike.
    pub spike_probability: f64,
    /// Largest impulsive spike.
    pub spike_max: u8,
}

impl Default for SynthConfig {
    fn default() -> Self {
        Self {
            beam_width_deg: 3.0,
            target_radius_m: 0.15,
            target_amplitude: 230.0,
            wall_amplitude: 220.0,
            wall_incidence_sigma_deg: 6.0,
            corner_amplitude: 200.0,
            multipath_gain: 0.5,
            reverb_probability: 0.03,
            ringing_m: 0.5,
            ringing_amplitude: 250.0,
            noise_max: 15,
            spike_probability: 0.01,
            spike_max: 80,
        }
    }
}

impl SynthConfig {
    pub fn validate(&self) -> Result<(), ConfigError> {
        positive("synth.beam_width_deg", self.beam_width_deg)?;
        non_negative("synth.target_radius_m", self.target_radius_m)?;
        positive(
            "synth.wall_incidence_sigma_deg",
            self.wall_incidence_sigma_deg,
        )?;
        for (key, p) in [
            ("synth.reverb_probability", self.reverb_probability),
            ("synth.spike_probability", self.spike_probability),
            ("synth.multipath_gain", self.multipath_gain),
        ] {
            if !(0.0..=1.0).contains(&p) {
                return Err(ConfigError::new(key, format!("{p} is outside 0..=1")));
            }
        }
        non_negative("synth.ringing_m", self.ringing_m)
    }
}

fn positive(key: &'static str, v: f64) -> Result<(), ConfigError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(ConfigError::new(
            key,
            format!("{v} must be a positive number"),
        ))
    }
}

fn non_negative(key: &'static str, v: f64) -> Result<(), ConfigError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(ConfigError::new(
            key,
            format!("{v} must be a non-negative number"),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid() {
        SonarConfig::default()
            .validate()
            .expect("defaults validate");
    }

    #[test]
    fn bad_values_name_their_key() {
        let mut c = SonarConfig::default();
        c.processing.principal.fir_taps = 0;
        let e = c.validate().expect_err("k = 0 is rejected");
        assert_eq!(e.key, "processing.principal.fir_taps");
    }

    #[test]
    fn partial_tables_take_defaults_and_unknown_keys_fail() {
        let c: SonarConfig =
            serde_json::from_str(r#"{"processing": {"principal": {"fir_taps": 7}}}"#)
                .expect("partial config");
        assert_eq!(c.processing.principal.fir_taps, 7);
        assert_eq!(c.processing.principal.noise_threshold, 24);
        assert_eq!(c.scan, ScanConfig::default());
        let e = serde_json::from_str::<SonarConfig>(r#"{"scan": {"step": 1}}"#);
        assert!(e.is_err());
    }
}
