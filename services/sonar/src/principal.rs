//! Principal return detection, thesis 6.2.1 (Figure 6.6).
//!
//! The principal return is the first significant echo in a ping. Bins below
//! the noise threshold T_e are set to zero, a k-tap FIR low-pass (the mean of
//! the last k bins) removes large high-frequency noise, and the first bin n
//! where the FIR output exceeds T_Sigma marks the principal reflection as
//! beginning at bin n - k/2. Bins inside the blanking distance (the "blind
//! time" that hides transducer ringing) are never considered.
//!
//! Bin n is at range r_n = n dr with dr = W / N_s (thesis 6.2). For a sharp
//! echo the reported bin leads the echo peak by up to k/2 bins: that is the
//! thesis's definition (the beginning of the reflection), kept on purpose.

use serde::Serialize;

use crate::config::PrincipalConfig;
use crate::error::ConfigError;

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PrincipalReturn {
    /// Bin index n - k/2.
    pub bin: usize,
    /// R_p = bin * dr.
    pub range_m: f64,
    /// FIR output (mean of k thresholded bins) when T_Sigma was crossed.
    pub fir: f64,
}

#[derive(Debug, Clone)]
pub struct PrincipalDetector {
    t_e: u8,
    k: usize,
    /// T_Sigma * k: compare sums, not means, to stay in integers.
    sum_threshold: u32,
    blanking_m: f64,
}

impl PrincipalDetector {
    pub fn new(cfg: &PrincipalConfig) -> Result<Self, ConfigError> {
        cfg.validate()?;
        Ok(Self {
            t_e: cfg.noise_threshold,
            k: cfg.fir_taps,
            // sum > T_Sigma * k  <=>  sum > floor(T_Sigma * k) for integer sums
            sum_threshold: (cfg.fir_threshold * cfg.fir_taps as f64).floor() as u32,
            blanking_m: cfg.blanking_m,
        })
    }

    /// Find the principal return of one ping of `bins` over `max_range_m` (W).
    /// Allocation-free, one pass.
    pub fn detect(&self, bins: &[u8], max_range_m: f64) -> Option<PrincipalReturn> {
        let n_s = bins.len();
        if n_s == 0 || !(max_range_m.is_finite() && max_range_m > 0.0) {
            return None;
        }
        let dr = max_range_m / n_s as f64;
        let first = (self.blanking_m / dr).ceil() as usize;
        let gate = |e: u8| if e < self.t_e { 0 } else { u32::from(e) };
        let mut sum: u32 = 0;
        for n in first..n_s {
            sum += gate(bins[n]);
            if n >= first + self.k {
                sum -= gate(bins[n - self.k]);
            }
            if sum > self.sum_threshold {
                let bin = n.saturating_sub(self.k / 2).max(first);
                return Some(PrincipalReturn {
                    bin,
                    range_m: bin as f64 * dr,
                    fir: f64::from(sum) / self.k as f64,
                });
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn detector() -> PrincipalDetector {
        PrincipalDetector::new(&PrincipalConfig::default()).expect("defaults")
    }

    #[test]
    fn finds_the_first_significant_echo_not_the_strongest() {
        let mut bins = vec![10u8; 400];
        bins[100..103].copy_from_slice(&[120, 200, 120]);
        bins[300..303].copy_from_slice(&[250, 255, 250]);
        let p = detector().detect(&bins, 20.0).expect("a return");
        assert!((98..=101).contains(&p.bin), "{p:?}");
        assert!((p.range_m - p.bin as f64 * 0.05).abs() < 1e-12);
    }

    #[test]
    fn ringing_inside_the_blanking_distance_is_ignored() {
        let mut bins = vec![0u8; 400];
        bins[..12].fill(250); // 0.6 m of ringing, blanking is 0.8 m
        assert_eq!(detector().detect(&bins, 20.0), None);
    }

    #[test]
    fn single_spikes_do_not_pass_the_fir() {
        let mut bins = vec![5u8; 400];
        for i in (50..400).step_by(37) {
            bins[i] = 180;
        }
        assert_eq!(detector().detect(&bins, 20.0), None);
    }

    #[test]
    fn noise_below_t_e_is_removed() {
        // With T_Sigma low enough that a flat 23 would pass, T_e = 24 still zeroes it.
        let cfg = PrincipalConfig {
            fir_threshold: 20.0,
            ..PrincipalConfig::default()
        };
        let d = PrincipalDetector::new(&cfg).expect("valid");
        assert_eq!(d.detect(&[23u8; 400], 20.0), None);
        assert!(d.detect(&[24u8; 400], 20.0).is_some());
    }
}
