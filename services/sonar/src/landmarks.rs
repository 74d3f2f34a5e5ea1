//! Point landmark extraction, thesis 6.2.2 (Figure 6.7).
//!
//! Principal returns of consecutive pings form the buffer B_p (a ping without
//! a return counts as range W). Its difference is the edge buffer
//! B_e^i = B_p^i - B_p^{i-1}. A point landmark is a narrow, steep-edged
//! valley in B_e: a fall of at least `edge_threshold_m`, a floor whose ranges
//! agree within `range_tolerance_m`, and a rise of at least the same.
//! Valleys are gated on width: fewer than `min_width_pings` returns is a
//! spurious ping; wider than `max_width_deg`, or more than `max_extent_m`
//! across once the beam width is removed, is not point-like (a wall near
//! normal incidence). Survivors go to the potential landmark buffer, where
//! clustering merges candidates closer than `cluster_radius_m` (one object
//! split by a dropout) and drops candidates next to a wide reflector, so
//! only spatially distinct landmarks reach the output.
//!
//! Streaming, one ping at a time, and allocation-free once constructed: the
//! valley is kept as running sums and the potential landmark buffer has a
//! fixed capacity.

use serde::Serialize;

use crate::config::LandmarkConfig;
use crate::error::ConfigError;
use oberon_protocol::units::wrap_pi;

/// One ping's principal return, as the extractor sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReturnSample {
    pub stamp_ns: u64,
    /// Head bearing, vehicle frame, radians.
    pub bearing: f64,
    /// R_p, or None if the ping had no principal return.
    pub range_m: Option<f64>,
    /// W, the ping's maximum range.
    pub max_range_m: f64,
    /// Vehicle heading when the ping was taken, and its sigma.
    pub heading: f64,
    pub heading_sigma: f64,
}

/// A point landmark observation (the LANDMARK_OBS payload, less the label).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LandmarkObs {
    pub stamp_ns: u64,
    pub range_m: f64,
    /// Vehicle frame, radians.
    pub bearing: f64,
    pub sigma_range_m: f64,
    pub sigma_bearing: f64,
    /// Vehicle heading at the time of the observation, and its sigma.
    pub heading: f64,
    pub sigma_heading: f64,
    /// Pings that saw the landmark.
    pub width_pings: u32,
}

impl LandmarkObs {
    /// The observed point in the world frame, seen from a vehicle at (x, y).
    pub fn project_from(&self, x: f64, y: f64) -> (f64, f64) {
        let a = self.heading + self.bearing;
        (x + self.range_m * a.cos(), y + self.range_m * a.sin())
    }

    /// The observed point relative to the vehicle, axes aligned with the world.
    fn offset(&self) -> (f64, f64) {
        self.project_from(0.0, 0.0)
    }
}

#[derive(Debug, Clone, Copy)]
struct Prev {
    bearing: f64,
    rho: f64,
    step: f64,
}

/// An open valley, as running sums.
#[derive(Debug, Clone, Copy)]
struct Valley {
    b0: f64,
    h0: f64,
    /// Unwrapped bearing of the latest ping relative to b0.
    off: f64,
    off_last_return: f64,
    /// Scan direction inside the valley (+1, -1, or 0 before the first step).
    dir: f64,
    sum_step: f64,
    n_steps: u32,
    n_returns: u32,
    dropouts: u32,
    sum_r: f64,
    sum_r2: f64,
    min_r: f64,
    max_r: f64,
    sum_dh: f64,
    sigma_heading: f64,
    stamp_first: u64,
    stamp_last: u64,
    first_xy: (f64, f64),
    last_xy: (f64, f64),
    too_wide: bool,
    /// The valley began against a nearer reflector, not with a fall.
    left_occluded: bool,
}

fn offset_xy(range: f64, bearing: f64, heading: f64) -> (f64, f64) {
    let a = heading + bearing;
    (range * a.cos(), range * a.sin())
}

fn dist(a: (f64, f64), b: (f64, f64)) -> f64 {
    (a.0 - b.0).hypot(a.1 - b.1)
}

impl Valley {
    fn start(s: &ReturnSample, r: f64, left_occluded: bool) -> Self {
        let xy = offset_xy(r, s.bearing, s.heading);
        Self {
            b0: s.bearing,
            h0: s.heading,
            off: 0.0,
            off_last_return: 0.0,
            dir: 0.0,
            sum_step: 0.0,
            n_steps: 0,
            n_returns: 1,
            dropouts: 0,
            sum_r: r,
            sum_r2: r * r,
            min_r: r,
            max_r: r,
            sum_dh: 0.0,
            sigma_heading: s.heading_sigma,
            stamp_first: s.stamp_ns,
            stamp_last: s.stamp_ns,
            first_xy: xy,
            last_xy: xy,
            too_wide: false,
            left_occluded,
        }
    }

    fn advance(&mut self, step: f64) {
        self.off += step;
        self.sum_step += step.abs();
        self.n_steps += 1;
    }

    fn fits(&self, r: f64, tol: f64) -> bool {
        self.max_r.max(r) - self.min_r.min(r) <= tol
    }

    fn add_return(&mut self, s: &ReturnSample, r: f64) {
        self.off_last_return = self.off;
        self.dropouts = 0;
        self.n_returns += 1;
        self.sum_r += r;
        self.sum_r2 += r * r;
        self.min_r = self.min_r.min(r);
        self.max_r = self.max_r.max(r);
        self.sum_dh += wrap_pi(s.heading - self.h0);
        self.sigma_heading = self.sigma_heading.max(s.heading_sigma);
        self.stamp_last = s.stamp_ns;
        self.last_xy = offset_xy(r, s.bearing, s.heading);
    }

    fn mean_step(&self, fallback: f64) -> f64 {
        if self.n_steps > 0 {
            self.sum_step / f64::from(self.n_steps)
        } else {
            fallback
        }
    }

    /// Angular width covered by the pings that saw a return.
    fn span(&self, fallback_step: f64) -> f64 {
        self.off_last_return.abs() + self.mean_step(fallback_step)
    }

    fn mean_r(&self) -> f64 {
        self.sum_r / f64::from(self.n_returns)
    }

    fn near(&self, p: (f64, f64), radius: f64) -> bool {
        dist(self.first_xy, p) <= radius || dist(self.last_xy, p) <= radius
    }
}

#[derive(Debug, Clone, Copy)]
struct Candidate {
    obs: LandmarkObs,
    xy: (f64, f64),
    release_at: u64,
}

impl Candidate {
    /// Merge another candidate of the same object, weighted by width.
    fn merge(&mut self, o: &LandmarkObs) {
        let a = &mut self.obs;
        let (wa, wb) = (f64::from(a.width_pings), f64::from(o.width_pings));
        let f = wb / (wa + wb).max(1.0);
        a.range_m += f * (o.range_m - a.range_m);
        a.bearing = wrap_pi(a.bearing + f * wrap_pi(o.bearing - a.bearing));
        a.heading = wrap_pi(a.heading + f * wrap_pi(o.heading - a.heading));
        a.stamp_ns = a.stamp_ns.min(o.stamp_ns) + a.stamp_ns.abs_diff(o.stamp_ns) / 2;
        a.sigma_range_m = a.sigma_range_m.max(o.sigma_range_m);
        a.sigma_bearing = a.sigma_bearing.max(o.sigma_bearing);
        a.sigma_heading = a.sigma_heading.max(o.sigma_heading);
        a.width_pings += o.width_pings;
        self.xy = a.offset();
    }
}

enum Gate {
    Pass(LandmarkObs),
    Narrow,
    Wide,
}

/// How a valley ends: rising out of it by this much, or against a nearer reflector.
enum Side {
    Clear(f64),
    Occluded,
}

/// Edge buffer, range valley detection, width gating and clustering.
#[derive(Debug)]
pub struct LandmarkExtractor {
    cfg: LandmarkConfig,
    max_width: f64,
    beam: f64,
    max_gap: f64,
    sigma_bearing: f64,
    prev: Option<Prev>,
    valley: Option<Valley>,
    ping: u64,
    pending: Vec<Candidate>,
    last_wide: Option<((f64, f64), u64)>,
}

impl LandmarkExtractor {
    pub fn new(cfg: &LandmarkConfig) -> Result<Self, ConfigError> {
        cfg.validate()?;
        Ok(Self {
            cfg: cfg.clone(),
            max_width: cfg.max_width_deg.to_radians(),
            beam: cfg.beam_width_deg.to_radians(),
            max_gap: cfg.max_bearing_gap_deg.to_radians(),
            sigma_bearing: cfg.sigma_bearing_deg.to_radians(),
            prev: None,
            valley: None,
            ping: 0,
            pending: Vec::with_capacity(cfg.max_pending),
            last_wide: None,
        })
    }

    /// Feed one ping's principal return; landmarks leave through `emit`.
    pub fn push<F: FnMut(LandmarkObs)>(&mut self, s: &ReturnSample, mut emit: F) {
        self.ping += 1;
        self.release(false, &mut emit);
        let w = s.max_range_m;
        if !(w.is_finite() && w > 0.0 && s.bearing.is_finite()) {
            self.abandon();
            self.prev = None;
            return;
        }
        let (has, rho) = match s.range_m {
            Some(r) if r.is_finite() && r >= 0.0 && r < w => (true, r),
            // No principal return: B_p^i = W.
            _ => (false, w),
        };
        let Some(prev) = self.prev else {
            self.prev = Some(Prev {
                bearing: s.bearing,
                rho,
                step: 0.0,
            });
            return;
        };
        let step = wrap_pi(s.bearing - prev.bearing);
        self.prev = Some(Prev {
            bearing: s.bearing,
            rho,
            step: step.abs(),
        });
        // Lost pings, a held head or a reversal: B_e is meaningless across it.
        let reversed = self
            .valley
            .as_ref()
            .is_some_and(|v| v.dir != 0.0 && v.dir != step.signum());
        if step == 0.0 || step.abs() > self.max_gap || reversed {
            self.abandon();
            return;
        }
        // B_e^i = B_p^i - B_p^{i-1} (thesis 6.2.2)
        let e = rho - prev.rho;
        self.valley_step(s, has, rho, e, step, w, &mut emit);
    }

    /// End of data: an open valley has no rising edge and is dropped; every
    /// pending candidate is emitted.
    pub fn flush<F: FnMut(LandmarkObs)>(&mut self, mut emit: F) {
        self.abandon();
        self.prev = None;
        self.release(true, &mut emit);
    }

    #[allow(clippy::too_many_arguments)]
    fn valley_step<F: FnMut(LandmarkObs)>(
        &mut self,
        s: &ReturnSample,
        has: bool,
        rho: f64,
        e: f64,
        step: f64,
        w: f64,
        emit: &mut F,
    ) {
        let edge = self.cfg.edge_threshold_m;
        let Some(mut v) = self.valley.take() else {
            if has && e <= -edge {
                self.valley = Some(Valley::start(s, rho, false));
            }
            return;
        };
        if v.dir == 0.0 {
            v.dir = step.signum();
        }
        if !has {
            v.advance(step);
            if v.dropouts < self.cfg.max_dropout_pings as u32 {
                v.dropouts += 1;
                self.valley = Some(v);
            } else {
                // The rise happened at the first dropout.
                self.close(v, Side::Clear(w - v.max_r), emit);
            }
        } else if v.fits(rho, self.cfg.range_tolerance_m) {
            v.advance(step);
            v.add_return(s, rho);
            let fallback = self.prev.map_or(0.0, |p| p.step);
            if !v.too_wide && v.span(fallback) > self.max_width {
                v.too_wide = true;
                self.suppress_near(v.first_xy);
            }
            self.valley = Some(v);
        } else if v.dropouts > 0 {
            // The valley ended in the dropout (a rise to W); this ping starts afresh.
            self.close(v, Side::Clear(w - v.max_r), emit);
            if rho - w <= -edge {
                self.valley = Some(Valley::start(s, rho, false));
            }
        } else if e >= edge {
            // Rising edge. If it rises onto a farther reflector, that one's
            // near side is hidden behind this one.
            self.close(v, Side::Clear(rho - v.max_r), emit);
            self.valley = Some(Valley::start(s, rho, true));
        } else if e <= -edge {
            // A nearer reflector begins and hides this one's far side.
            self.close(v, Side::Occluded, emit);
            self.valley = Some(Valley::start(s, rho, false));
        } else {
            // The range drifts without a steep edge: not a compact reflector.
            self.discard(v);
        }
    }

    fn abandon(&mut self) {
        if let Some(v) = self.valley.take() {
            self.discard(v);
        }
    }

    fn discard(&mut self, v: Valley) {
        if v.too_wide {
            self.wide(&v);
        }
    }

    fn wide(&mut self, v: &Valley) {
        self.last_wide = Some((v.last_xy, self.ping));
        self.suppress_near(v.first_xy);
        self.suppress_near(v.last_xy);
    }

    fn close<F: FnMut(LandmarkObs)>(&mut self, v: Valley, right: Side, emit: &mut F) {
        let right_occluded = match right {
            Side::Clear(rise) if rise < self.cfg.edge_threshold_m => {
                self.discard(v);
                return;
            }
            Side::Clear(_) => false,
            Side::Occluded => true,
        };
        match self.gate(&v, right_occluded) {
            Gate::Pass(obs) => self.candidate(obs, emit),
            Gate::Wide => self.wide(&v),
            Gate::Narrow => {}
        }
    }

    /// Width gating. A valley with a side against a nearer reflector is not
    /// spatially distinct (thesis 6.2.2) and may be cut short, so it is
    /// dropped, unless `accept_partly_hidden` is set and the whole beam
    /// swept across it. Hidden on both sides, it is always dropped.
    fn gate(&self, v: &Valley, right_occluded: bool) -> Gate {
        if v.too_wide {
            return Gate::Wide;
        }
        if (v.n_returns as usize) < self.cfg.min_width_pings {
            return Gate::Narrow;
        }
        let fallback = self.prev.map_or(0.0, |p| p.step);
        let span = v.span(fallback);
        let step = v.mean_step(fallback);
        let r = v.mean_r();
        if span > self.max_width || r * (span - self.beam).max(0.0) > self.cfg.max_extent_m {
            return Gate::Wide;
        }
        let hidden_sides = usize::from(v.left_occluded) + usize::from(right_occluded);
        let partly_ok = self.cfg.accept_partly_hidden && span >= self.beam + step;
        if hidden_sides == 2 || (hidden_sides == 1 && !partly_ok) {
            return Gate::Narrow;
        }
        let n = f64::from(v.n_returns);
        let var = (v.sum_r2 / n - r * r).max(0.0);
        Gate::Pass(LandmarkObs {
            stamp_ns: v.stamp_first + (v.stamp_last - v.stamp_first) / 2,
            range_m: r,
            bearing: wrap_pi(v.b0 + v.off_last_return / 2.0),
            sigma_range_m: self.cfg.sigma_range_m.max(var.sqrt()),
            // A landmark anywhere within one step gives the same valley.
            sigma_bearing: self.sigma_bearing.max(step / 12f64.sqrt()),
            heading: wrap_pi(v.h0 + v.sum_dh / n),
            sigma_heading: v.sigma_heading,
            width_pings: v.n_returns,
        })
    }

    /// Potential landmark buffer: merge, suppress, or hold for clustering.
    fn candidate<F: FnMut(LandmarkObs)>(&mut self, obs: LandmarkObs, emit: &mut F) {
        let xy = obs.offset();
        let radius = self.cfg.cluster_radius_m;
        let hold = self.cfg.cluster_hold_pings as u64;
        if let Some((p, at)) = self.last_wide {
            if self.ping.saturating_sub(at) <= hold && dist(p, xy) <= radius {
                return;
            }
        }
        let release_at = self.ping + hold;
        if let Some(c) = self.pending.iter_mut().find(|c| dist(c.xy, xy) <= radius) {
            c.merge(&obs);
            c.release_at = release_at;
            return;
        }
        if self.pending.len() >= self.cfg.max_pending {
            // Full: the oldest goes out now rather than growing the buffer.
            let oldest = self.pending.remove(0);
            emit(oldest.obs);
        }
        self.pending.push(Candidate {
            obs,
            xy,
            release_at,
        });
    }

    fn suppress_near(&mut self, p: (f64, f64)) {
        let radius = self.cfg.cluster_radius_m;
        self.pending.retain(|c| dist(c.xy, p) > radius);
    }

    /// Emit candidates whose hold has expired, unless a still-open valley
    /// next to them may yet turn out to be a wide reflector.
    fn release<F: FnMut(LandmarkObs)>(&mut self, all: bool, emit: &mut F) {
        let radius = self.cfg.cluster_radius_m;
        let mut i = 0;
        while i < self.pending.len() {
            let c = self.pending[i];
            let blocked = !all && self.valley.as_ref().is_some_and(|v| v.near(c.xy, radius));
            if all || (c.release_at <= self.ping && !blocked) {
                self.pending.remove(i);
                emit(c.obs);
            } else {
                i += 1;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const STEP: f64 = 0.9 * std::f64::consts::PI / 180.0;

    fn run(ranges: &[Option<f64>]) -> Vec<LandmarkObs> {
        run_with(&LandmarkConfig::default(), ranges)
    }

    fn run_with(cfg: &LandmarkConfig, ranges: &[Option<f64>]) -> Vec<LandmarkObs> {
        let mut x = LandmarkExtractor::new(cfg).expect("valid config");
        let mut out = Vec::new();
        for (i, r) in ranges.iter().enumerate() {
            let s = ReturnSample {
                stamp_ns: i as u64 * 7_500_000,
                bearing: i as f64 * STEP,
                range_m: *r,
                max_range_m: 20.0,
                heading: 0.5,
                heading_sigma: 0.01,
            };
            x.push(&s, |o| out.push(o));
        }
        x.flush(|o| out.push(o));
        out
    }

    #[test]
    fn a_narrow_valley_is_a_landmark_at_its_centre() {
        let mut r = vec![None; 40];
        for slot in r.iter_mut().skip(10).take(5) {
            *slot = Some(8.0);
        }
        let out = run(&r);
        assert_eq!(out.len(), 1, "{out:?}");
        let o = out[0];
        assert!((o.range_m - 8.0).abs() < 1e-9);
        assert!((o.bearing - 12.0 * STEP).abs() < 1e-9);
        assert_eq!(o.width_pings, 5);
        assert_eq!(o.heading, 0.5);
        assert_eq!(o.stamp_ns, 12 * 7_500_000);
    }

    #[test]
    fn single_pings_and_wide_valleys_are_gated_out() {
        let mut r = vec![None; 80];
        r[5] = Some(6.0); // spurious single ping
        for slot in r.iter_mut().skip(20).take(20) {
            *slot = Some(9.0); // 18 degrees: a wall at normal incidence
        }
        assert!(run(&r).is_empty());
    }

    #[test]
    fn shallow_edges_are_not_valleys() {
        // a target 0.5 m in front of a wall: not spatially distinct
        let mut r = vec![Some(9.0); 40];
        for slot in r.iter_mut().skip(10).take(4) {
            *slot = Some(8.5);
        }
        assert!(run(&r).is_empty());
    }

    #[test]
    fn a_dropout_inside_a_valley_does_not_split_it() {
        let mut r = vec![None; 40];
        for slot in r.iter_mut().skip(10).take(6) {
            *slot = Some(5.0);
        }
        r[12] = None;
        let out = run(&r);
        assert_eq!(out.len(), 1, "{out:?}");
        assert!((out[0].bearing - 12.5 * STEP).abs() < 1e-9);
    }

    fn adjacent_targets() -> Vec<Option<f64>> {
        let mut r = vec![None; 60];
        r[10..16].fill(Some(13.5)); // far target, its right side against...
        r[16..22].fill(Some(5.0)); // ...a near one
        r[22..27].fill(Some(11.0)); // and one behind it on the other side
        r
    }

    #[test]
    fn targets_next_to_a_nearer_reflector_are_not_distinct() {
        let ranges: Vec<f64> = run(&adjacent_targets()).iter().map(|o| o.range_m).collect();
        assert_eq!(ranges, vec![5.0]);
    }

    #[test]
    fn partly_hidden_targets_can_be_accepted() {
        let cfg = LandmarkConfig {
            accept_partly_hidden: true,
            ..LandmarkConfig::default()
        };
        let ranges: Vec<f64> = run_with(&cfg, &adjacent_targets())
            .iter()
            .map(|o| o.range_m)
            .collect();
        assert_eq!(ranges, vec![13.5, 5.0, 11.0]);
    }

    #[test]
    fn a_reflector_hidden_on_both_sides_or_cut_short_is_dropped() {
        let mut r = vec![None; 60];
        r[10..14].fill(Some(5.0));
        r[14..16].fill(Some(12.0)); // 2 pings against a near one: cut short
        r[16..20].fill(Some(4.0));
        let ranges: Vec<f64> = run(&r).iter().map(|o| o.range_m).collect();
        assert_eq!(ranges, vec![5.0, 4.0]);
    }

    #[test]
    fn a_flicker_before_a_wall_is_suppressed() {
        let mut r = vec![None; 80];
        r[10] = Some(9.0);
        r[11] = Some(9.0);
        for slot in r.iter_mut().skip(14).take(20) {
            *slot = Some(9.0);
        }
        r[36] = Some(9.0);
        r[37] = Some(9.0);
        assert!(run(&r).is_empty(), "{:?}", run(&r));
    }
}
