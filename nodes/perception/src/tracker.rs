//! Multi-radar tracking of the surrounding vehicles.
//!
//! Each track lives in the AV-centred, road-aligned frame: `s` along the road and `l` to
//! the left, relative to the AV's centre. Its longitudinal motion is a constant
//! acceleration filter on (s, ṡ, s̈) — relative position, velocity and acceleration — and
//! its lateral motion a constant-velocity filter on (l, l̇). Radar tracks give position and
//! relative velocity, so the relative acceleration (and, adding the AV's, the absolute one)
//! is estimated from the track history by the filter; the radars' own acceleration field is
//! not used.
//!
//! Association per radar message (global nearest neighbour, greedy): every detection is
//! compared with every track predicted to the message time by the squared Mahalanobis
//! distance of the position innovation; pairs above `gate_chi2` are impossible. A pair
//! whose track already carries the detection's (radar, uuid) is taken first; the rest are
//! taken in increasing distance, each track and detection once. Unassigned detections
//! start tentative tracks; a track is reported after `confirm_hits` updates and dropped when
//! unseen for `max_unseen_s`. Tracks closer than `merge_distance_m` in both directions are
//! merged (the one with fewer updates goes): they are one vehicle seen twice.

use crate::config::{FilterConfig, TrackerConfig};
use crate::kalman::Kinematic;

/// One radar detection in the AV-centred road frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Detection {
    /// Along-road position relative to the AV centre (m).
    pub s: f64,
    /// Lateral position relative to the AV centre (m).
    pub l: f64,
    /// Relative velocity along the road (m/s).
    pub vs: f64,
    /// Relative lateral velocity (m/s).
    pub vl: f64,
    /// Variances of s, l, vs, vl.
    pub var: [f64; 4],
    /// Reported length (m).
    pub length: f64,
    /// Radar index (0 front, 1 rear, 2 left, 3 right).
    pub radar: u8,
    /// The radar's uuid of the target.
    pub uuid: [u8; 16],
}

/// A confirmed track at some instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackEstimate {
    /// Track id (stable while the track lives).
    pub id: u32,
    /// Relative along-road position (m).
    pub s: f64,
    /// Relative lateral position (m).
    pub l: f64,
    /// Relative along-road velocity (m/s).
    pub vs: f64,
    /// Relative lateral velocity (m/s, left positive).
    pub vl: f64,
    /// Relative along-road acceleration (m/s²).
    pub a_s: f64,
    /// Length (m), averaged over the detections.
    pub length: f64,
}

#[derive(Debug, Clone)]
struct Track {
    id: u32,
    lon: Kinematic<3>,
    lat: Kinematic<2>,
    t: f64,
    last_seen: f64,
    hits: u32,
    length: f64,
    sources: Vec<(u8, [u8; 16])>,
}

const MAX_SOURCES: usize = 8;

impl Track {
    fn predicted(&self, t: f64) -> (Kinematic<3>, Kinematic<2>) {
        let (mut lon, mut lat) = (self.lon, self.lat);
        lon.predict(t - self.t);
        lat.predict(t - self.t);
        (lon, lat)
    }
}

/// The tracker.
#[derive(Debug, Clone)]
pub struct Tracker {
    cfg: TrackerConfig,
    filter: FilterConfig,
    tracks: Vec<Track>,
    next_id: u32,
}

impl Tracker {
    /// An empty tracker.
    pub fn new(cfg: &TrackerConfig, filter: &FilterConfig) -> Tracker {
        Tracker {
            cfg: cfg.clone(),
            filter: filter.clone(),
            tracks: Vec::new(),
            next_id: 1,
        }
    }

    /// Number of live tracks (confirmed or not).
    pub fn len(&self) -> usize {
        self.tracks.len()
    }

    /// Whether there are no tracks.
    pub fn is_empty(&self) -> bool {
        self.tracks.is_empty()
    }

    /// Associate and fuse the detections of one radar message stamped `t`.
    pub fn process(&mut self, t: f64, dets: &[Detection]) {
        let predicted: Vec<_> = self.tracks.iter().map(|tr| tr.predicted(t)).collect();
        let mut pairs: Vec<(bool, f64, usize, usize)> = Vec::new();
        for (i, d) in dets.iter().enumerate() {
            for (j, (lon, lat)) in predicted.iter().enumerate() {
                let ds = d.s - lon.x[0];
                let dl = d.l - lat.x[0];
                let d2 = ds * ds / lon.innovation_var(0, d.var[0])
                    + dl * dl / lat.innovation_var(0, d.var[1]);
                if d2.is_finite() && d2 <= self.cfg.gate_chi2 {
                    let hinted = self.tracks[j].sources.contains(&(d.radar, d.uuid));
                    pairs.push((!hinted, d2, i, j));
                }
            }
        }
        // Hinted pairs first (false < true), then by distance; ties by index.
        pairs.sort_by(|a, b| {
            a.0.cmp(&b.0)
                .then(a.1.total_cmp(&b.1))
                .then(a.2.cmp(&b.2))
                .then(a.3.cmp(&b.3))
        });
        let mut det_done = vec![false; dets.len()];
        let mut track_done = vec![false; self.tracks.len()];
        for &(_, _, i, j) in &pairs {
            if det_done[i] || track_done[j] {
                continue;
            }
            det_done[i] = true;
            track_done[j] = true;
            let (lon, lat) = predicted[j];
            let tr = &mut self.tracks[j];
            tr.lon = lon;
            tr.lat = lat;
            tr.t = tr.t.max(t);
            Self::update(tr, &dets[i], t);
        }
        for (i, d) in dets.iter().enumerate() {
            if !det_done[i] {
                self.start(d, t);
            }
        }
        self.tracks
            .retain(|tr| tr.lon.is_finite() && tr.lat.is_finite());
        self.merge_duplicates();
        if self.tracks.len() > self.cfg.max_tracks {
            self.tracks
                .sort_by(|a, b| b.last_seen.total_cmp(&a.last_seen).then(a.id.cmp(&b.id)));
            self.tracks.truncate(self.cfg.max_tracks);
        }
    }

    /// Two tracks closer than `merge_distance_m` along the road and laterally are one
    /// vehicle (two vehicles cannot be that close without colliding; adjacent lanes are a
    /// lane width apart): the one with fewer updates is dropped.
    fn merge_duplicates(&mut self) {
        let d = self.cfg.merge_distance_m;
        let n = self.tracks.len();
        let mut drop = vec![false; n];
        for i in 0..n {
            for j in (i + 1)..n {
                if drop[i] || drop[j] {
                    continue;
                }
                let (a, b) = (&self.tracks[i], &self.tracks[j]);
                let t = a.t.max(b.t);
                let ((alon, alat), (blon, blat)) = (a.predicted(t), b.predicted(t));
                if (alon.x[0] - blon.x[0]).abs() < d && (alat.x[0] - blat.x[0]).abs() < d {
                    let weaker = if (a.hits, b.id) >= (b.hits, a.id) {
                        j
                    } else {
                        i
                    };
                    drop[weaker] = true;
                }
            }
        }
        let mut k = 0;
        self.tracks.retain(|_| {
            k += 1;
            !drop[k - 1]
        });
    }

    fn update(tr: &mut Track, d: &Detection, t: f64) {
        tr.lon.update(0, d.s, d.var[0]);
        tr.lon.update(1, d.vs, d.var[2]);
        tr.lat.update(0, d.l, d.var[1]);
        tr.lat.update(1, d.vl, d.var[3]);
        tr.hits = tr.hits.saturating_add(1);
        tr.last_seen = tr.last_seen.max(t);
        tr.length += (d.length - tr.length) / f64::from(tr.hits.min(20));
        if !tr.sources.contains(&(d.radar, d.uuid)) {
            if tr.sources.len() >= MAX_SOURCES {
                tr.sources.remove(0);
            }
            tr.sources.push((d.radar, d.uuid));
        }
    }

    fn start(&mut self, d: &Detection, t: f64) {
        let f = &self.filter;
        let sd = |v: f64| v.sqrt();
        self.tracks.push(Track {
            id: self.next_id,
            lon: Kinematic::new(
                [d.s, d.vs, 0.0],
                [sd(d.var[0]), sd(d.var[2]), f.initial_accel_sd_mps2],
                f.track_jerk_psd,
            ),
            lat: Kinematic::new(
                [d.l, d.vl],
                [sd(d.var[1]), sd(d.var[3])],
                f.track_lateral_psd,
            ),
            t,
            last_seen: t,
            hits: 1,
            length: d.length,
            sources: vec![(d.radar, d.uuid)],
        });
        self.next_id = self.next_id.wrapping_add(1).max(1);
    }

    /// Drop the tracks unseen for longer than `max_unseen_s` at `now`.
    pub fn prune(&mut self, now: f64) {
        let max = self.cfg.max_unseen_s;
        self.tracks.retain(|tr| now - tr.last_seen <= max);
    }

    /// Number of live tracks not yet confirmed (fewer than `confirm_hits` updates).
    pub fn tentative(&self) -> usize {
        self.tracks
            .iter()
            .filter(|tr| tr.hits < self.cfg.confirm_hits)
            .count()
    }

    /// The confirmed tracks predicted to `now`.
    pub fn confirmed(&self, now: f64) -> Vec<TrackEstimate> {
        self.tracks
            .iter()
            .filter(|tr| tr.hits >= self.cfg.confirm_hits)
            .map(|tr| {
                let (lon, lat) = tr.predicted(now);
                TrackEstimate {
                    id: tr.id,
                    s: lon.x[0],
                    l: lat.x[0],
                    vs: lon.x[1],
                    vl: lat.x[1],
                    a_s: lon.x[2],
                    length: tr.length,
                }
            })
            .collect()
    }
}
