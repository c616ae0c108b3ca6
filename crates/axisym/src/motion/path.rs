//! The geometric path of the TCP: pieces of polynomial curves, joined so
//! that the position, its first and (for splines and blends) second
//! derivative are continuous, with the path parameter `s` in metres.
//!
//! Two ways to make one from waypoints:
//!
//! * [`Path::spline`]: the natural cubic spline through the waypoints, C²,
//!   with chord-length knots (`s` is the chord length along the polygon of
//!   waypoints; `|p'(s)|` is close to, but not exactly, 1);
//! * [`Path::blended`]: the polyline through the waypoints with each corner
//!   replaced by a quintic blend, tangent and curvature-continuous with the
//!   straight parts (second derivative zero at both ends), that passes
//!   within the tolerance of the corner. On the straight parts `s` is arc
//!   length; on a blend it is scaled to the blend's arc length.
//!
//! Every piece is a vector polynomial `P(u)` of degree ≤ 5 in the local
//! parameter `u = (s − s₀)/len ∈ [0, 1]`, so `p(s)`, `p'(s) = P'(u)/len`
//! and `p''(s) = P''(u)/len²` are exact.

use super::error::MotionError;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::error::MAX_LENGTH;
use alloc::vec::Vec;

/// A polynomial piece: `P(u) = Σ c_n uⁿ`, `u ∈ [0, 1]`, over `[start, start + len]`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Piece {
    start: f64,
    len: f64,
    coefficients: [[f64; 3]; 6],
}

impl Piece {
    fn eval(&self, s: f64) -> ([f64; 3], [f64; 3], [f64; 3]) {
        let u = ((s - self.start) / self.len).clamp(0.0, 1.0);
        let c = &self.coefficients;
        let mut p = [0.0; 3];
        let mut d1 = [0.0; 3];
        let mut d2 = [0.0; 3];
        for k in 0..3 {
            // Horner for P, P', P''
            let mut v = c[5][k];
            let mut v1 = 5.0 * c[5][k];
            let mut v2 = 20.0 * c[5][k];
            for n in (0..5).rev() {
                v = v * u + c[n][k];
            }
            for n in (1..5).rev() {
                v1 = v1 * u + n as f64 * c[n][k];
            }
            for n in (2..5).rev() {
                v2 = v2 * u + (n * (n - 1)) as f64 * c[n][k];
            }
            p[k] = v;
            d1[k] = v1 / self.len;
            d2[k] = v2 / (self.len * self.len);
        }
        (p, d1, d2)
    }

    /// `P''(u)/len²` at `s`: [`Piece::eval`]'s third part, by the same
    /// operations (so the same bits), without the other two.
    fn second(&self, s: f64) -> [f64; 3] {
        let u = ((s - self.start) / self.len).clamp(0.0, 1.0);
        let c = &self.coefficients;
        core::array::from_fn(|k| {
            let mut v2 = 20.0 * c[5][k];
            for n in (2..5).rev() {
                v2 = v2 * u + (n * (n - 1)) as f64 * c[n][k];
            }
            v2 / (self.len * self.len)
        })
    }
}

/// A point of a [`Path`]: position and its derivatives in `s`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathPoint {
    /// The path parameter (m).
    pub s: f64,
    /// `p(s)`, the TCP (m).
    pub p: [f64; 3],
    /// `p'(s)` (dimensionless).
    pub dp: [f64; 3],
    /// `p''(s)` (1/m).
    pub ddp: [f64; 3],
}

/// The TCP's geometric path. Immutable once built.
///
/// ```
/// use axisym::motion::Path;
/// let waypoints = [[1.0, 0.0, 0.0], [1.2, 0.2, 0.0], [1.4, 0.0, 0.1]];
/// let spline = Path::spline(&waypoints).unwrap();
/// assert!(spline.length() > 0.5);
/// let end = spline.at(spline.length());
/// assert!((end.p[2] - 0.1).abs() < 1e-15);
/// let blended = Path::blended(&waypoints, 0.01).unwrap();
/// // the blended path passes within 10 mm of the corner
/// assert!(blended.distance_to(waypoints[1]) <= 0.01 + 1e-12);
/// # Ok::<(), axisym::motion::MotionError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Path {
    pieces: Vec<Piece>,
    length: f64,
    /// Where each waypoint is reached, or passed nearest for a blended
    /// corner (s), in the waypoints' order.
    waypoint_s: Vec<f64>,
    /// A TCP speed limit for each segment between waypoints (m/s), if any.
    feeds: Option<Vec<f64>>,
    /// Where the robot rests, and how long: `(s, seconds)`, in order of `s`.
    dwells: Vec<(f64, f64)>,
}

/// Shortest segment between waypoints, relative to the path's extent: a
/// shorter one is a duplicate waypoint.
const DUPLICATE: f64 = 1e-9;

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

fn check_waypoints(waypoints: &[[f64; 3]]) -> Result<Vec<f64>, MotionError> {
    if waypoints.len() < 2 {
        return Err(MotionError::TooFewWaypoints {
            found: waypoints.len(),
        });
    }
    for (row, w) in waypoints.iter().enumerate() {
        if !w.iter().all(|v| v.is_finite()) {
            return Err(MotionError::NonFiniteWaypoint { row: row + 1 });
        }
        if let Some(&value) = w.iter().find(|v| v.abs() > MAX_LENGTH) {
            return Err(MotionError::WaypointOutOfRange {
                row: row + 1,
                value,
                max: MAX_LENGTH,
            });
        }
    }
    let extent = waypoints
        .iter()
        .flat_map(|w| w.iter())
        .fold(0.0_f64, |m, v| m.max(v.abs()))
        .max(1.0);
    let mut chords = Vec::with_capacity(waypoints.len() - 1);
    for (row, pair) in waypoints.windows(2).enumerate() {
        let chord = norm(sub(pair[1], pair[0]));
        if !(chord > DUPLICATE * extent) {
            return Err(MotionError::DuplicateWaypoint { row: row + 2 });
        }
        chords.push(chord);
    }
    Ok(chords)
}

impl Path {
    /// The natural cubic spline through the waypoints (at least two, no two
    /// consecutive ones equal), parametrised by chord length: C², zero
    /// second derivative at both ends; two waypoints give a straight line.
    ///
    /// # Errors
    ///
    /// [`MotionError::TooFewWaypoints`], [`MotionError::NonFiniteWaypoint`],
    /// [`MotionError::DuplicateWaypoint`] (naming the waypoint, from 1).
    pub fn spline(waypoints: &[[f64; 3]]) -> Result<Path, MotionError> {
        let h = check_waypoints(waypoints)?;
        let n = waypoints.len();
        // Second derivatives M_i (per unit of s²) of the natural spline:
        // h_{i-1} M_{i-1} + 2(h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 (Δ_i − Δ_{i-1}),
        // M_0 = M_{n-1} = 0; solved by the Thomas algorithm (diagonally dominant).
        let mut second = alloc::vec![[0.0; 3]; n];
        if n > 2 {
            let mut diag = alloc::vec![0.0; n];
            let mut rhs = alloc::vec![[0.0; 3]; n];
            for i in 1..n - 1 {
                diag[i] = 2.0 * (h[i - 1] + h[i]);
                for k in 0..3 {
                    let right = (waypoints[i + 1][k] - waypoints[i][k]) / h[i];
                    let left = (waypoints[i][k] - waypoints[i - 1][k]) / h[i - 1];
                    rhs[i][k] = 6.0 * (right - left);
                }
            }
            for i in 2..n - 1 {
                let factor = h[i - 1] / diag[i - 1];
                diag[i] -= factor * h[i - 1];
                for k in 0..3 {
                    rhs[i][k] -= factor * rhs[i - 1][k];
                }
            }
            for i in (1..n - 1).rev() {
                for k in 0..3 {
                    let next = if i + 1 < n - 1 { second[i + 1][k] } else { 0.0 };
                    second[i][k] = (rhs[i][k] - h[i] * next) / diag[i];
                }
            }
        }
        let mut pieces = Vec::with_capacity(n - 1);
        let mut start = 0.0;
        let mut waypoint_s = Vec::with_capacity(n);
        for i in 0..n - 1 {
            waypoint_s.push(start);
            let len = h[i];
            let mut c = [[0.0; 3]; 6];
            for k in 0..3 {
                let (y0, y1) = (waypoints[i][k], waypoints[i + 1][k]);
                let (m0, m1) = (second[i][k], second[i + 1][k]);
                // in u = t/h: y0 + (Δ − h²(2m0 + m1)/6) u + h² m0/2 u² + h²(m1 − m0)/6 u³
                c[0][k] = y0;
                c[1][k] = (y1 - y0) - len * len * (2.0 * m0 + m1) / 6.0;
                c[2][k] = len * len * m0 / 2.0;
                c[3][k] = len * len * (m1 - m0) / 6.0;
            }
            pieces.push(Piece {
                start,
                len,
                coefficients: c,
            });
            start += len;
        }
        waypoint_s.push(start);
        Ok(Path {
            pieces,
            length: start,
            waypoint_s,
            feeds: None,
            dwells: Vec::new(),
        })
    }

    /// The polyline through the waypoints with every corner replaced by a
    /// quintic blend that passes within `tolerance` (m) of it (closer where
    /// the adjacent segments are short: a blend takes at most half of each).
    /// `tolerance = 0` keeps sharp corners, which a robot can only take at
    /// rest (the timing then stops there); a corner where the path turns
    /// back on itself (180°, down and up again) is always one.
    ///
    /// # Errors
    ///
    /// As [`Path::spline`], and [`MotionError::InvalidOption`] for a negative
    /// or non-finite tolerance.
    pub fn blended(waypoints: &[[f64; 3]], tolerance: f64) -> Result<Path, MotionError> {
        Self::blended_each(waypoints, &alloc::vec![tolerance; waypoints.len()])
    }

    /// [`Path::blended`] with a tolerance for each corner: `tolerances[i]`
    /// for waypoint `i` (one per waypoint; the first and the last are not
    /// corners and are ignored). A G-code program's G64 P… and G61, for
    /// example.
    ///
    /// ```
    /// use axisym::motion::Path;
    /// let w = [[1.0, 0.0, 0.0], [1.2, 0.0, 0.0], [1.2, 0.2, 0.0], [1.0, 0.2, 0.0]];
    /// let path = Path::blended_each(&w, &[0.0, 0.0, 5e-3, 0.0])?;
    /// assert_eq!(path.stops().len(), 1); // the sharp corner at waypoint 1
    /// # Ok::<(), axisym::motion::MotionError>(())
    /// ```
    ///
    /// # Errors
    ///
    /// As [`Path::blended`], and [`MotionError::InvalidOption`] for a count
    /// that is not one per waypoint.
    pub fn blended_each(waypoints: &[[f64; 3]], tolerances: &[f64]) -> Result<Path, MotionError> {
        if let Some(&tolerance) = tolerances.iter().find(|t| !(t.is_finite() && **t >= 0.0)) {
            return Err(MotionError::InvalidOption {
                option: "blend",
                value: tolerance,
                rule: "a finite distance ≥ 0 m",
            });
        }
        if tolerances.len() != waypoints.len() {
            return Err(MotionError::InvalidOption {
                option: "blend tolerances",
                value: tolerances.len() as f64,
                rule: "one per waypoint",
            });
        }
        let chords = check_waypoints(waypoints)?;
        let n = waypoints.len();
        let dirs: Vec<[f64; 3]> = (0..n - 1)
            .map(|i| {
                let d = sub(waypoints[i + 1], waypoints[i]);
                [d[0] / chords[i], d[1] / chords[i], d[2] / chords[i]]
            })
            .collect();
        // δ_i: how far before and after corner i its blend starts and ends.
        let mut delta = alloc::vec![0.0; n];
        let mut ratios = alloc::vec![0.0; n];
        for i in 1..n - 1 {
            let (e1, e2) = (dirs[i - 1], dirs[i]);
            let cos = e1[0] * e2[0] + e1[1] * e2[1] + e1[2] * e2[2];
            let tolerance = tolerances[i];
            if tolerance == 0.0 || !(-1.0 + 1e-9..=1.0 - 1e-12).contains(&cos) {
                // no blend asked for, no corner, or the path turns back on
                // itself: the robot stops there and reverses
                continue;
            }
            let ratio = blend_speed_ratio(e1, e2);
            let unit = blend_piece([0.0; 3], e1, e2, 1.0, ratio, 0.0);
            let reach = closest_distance(&unit, [0.0; 3]);
            let limit = 0.5 * chords[i - 1].min(chords[i]);
            delta[i] = (tolerance / reach).min(limit);
            ratios[i] = ratio;
        }
        let mut pieces = Vec::new();
        let mut waypoint_s = Vec::with_capacity(n);
        let mut s = 0.0;
        waypoint_s.push(0.0);
        for i in 0..n - 1 {
            let from = [
                waypoints[i][0] + delta[i] * dirs[i][0],
                waypoints[i][1] + delta[i] * dirs[i][1],
                waypoints[i][2] + delta[i] * dirs[i][2],
            ];
            let straight = chords[i] - delta[i] - delta[i + 1];
            if straight > 0.0 {
                let mut c = [[0.0; 3]; 6];
                for k in 0..3 {
                    c[0][k] = from[k];
                    c[1][k] = straight * dirs[i][k];
                }
                pieces.push(Piece {
                    start: s,
                    len: straight,
                    coefficients: c,
                });
                s += straight;
            }
            if i + 1 < n - 1 {
                if delta[i + 1] > 0.0 {
                    let piece = blend_piece(
                        waypoints[i + 1],
                        dirs[i],
                        dirs[i + 1],
                        delta[i + 1],
                        ratios[i + 1],
                        s,
                    );
                    waypoint_s.push(s + 0.5 * piece.len);
                    s += piece.len;
                    pieces.push(piece);
                } else {
                    waypoint_s.push(s);
                }
            }
        }
        waypoint_s.push(s);
        Ok(Path {
            pieces,
            length: s,
            waypoint_s,
            feeds: None,
            dwells: Vec::new(),
        })
    }

    /// The same path with a TCP speed limit on each segment between
    /// waypoints (m/s; `f64::INFINITY` for none), on top of
    /// [`MotionLimits::feed`](super::MotionLimits::feed): the programmed
    /// feed of each G-code line, for example.
    ///
    /// ```
    /// use axisym::motion::Path;
    /// let path = Path::spline(&[[1.0, 0.0, 0.0], [1.2, 0.0, 0.0], [1.4, 0.0, 0.0]])?
    ///     .with_feeds(vec![0.5, 0.1])?;
    /// assert_eq!(path.feed_at(0.1), Some(0.5));
    /// assert_eq!(path.feed_at(0.3), Some(0.1));
    /// # Ok::<(), axisym::motion::MotionError>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`MotionError::InvalidOption`] for a count that is not one per
    /// segment, or a feed that is not positive.
    pub fn with_feeds(mut self, feeds: Vec<f64>) -> Result<Path, MotionError> {
        if feeds.len() + 1 != self.waypoint_s.len() {
            return Err(MotionError::InvalidOption {
                option: "feeds",
                value: feeds.len() as f64,
                rule: "one feed per segment between waypoints",
            });
        }
        if let Some(bad) = feeds.iter().find(|f| !(**f > 0.0)) {
            return Err(MotionError::InvalidOption {
                option: "feed",
                value: *bad,
                rule: "a positive speed (m/s), or infinity for none",
            });
        }
        self.feeds = Some(feeds);
        Ok(self)
    }

    /// The same path with the robot at rest at some waypoints: `(i,
    /// seconds)` stops at waypoint `i` (from 0) and holds the pose there
    /// for `seconds` (0: an exact stop, at rest for an instant). At the
    /// first or the last waypoint it is a rest before the motion starts or
    /// after it ends; two at one waypoint add up. The corner must be sharp
    /// there (no blend: [`Path::blended_each`] tolerance 0, or any
    /// [`Path::spline`] waypoint): a G-code program's G4 dwells and G61
    /// exact stops, for example.
    ///
    /// ```
    /// use axisym::motion::Path;
    /// let w = [[1.0, 0.0, 0.0], [1.2, 0.0, 0.0], [1.4, 0.0, 0.0]];
    /// let path = Path::blended(&w, 0.0)?.with_dwells(&[(1, 0.5)])?;
    /// let s = path.waypoint_s()[1];
    /// assert_eq!(path.stops(), [s]); // no corner, but a stop
    /// assert_eq!(path.dwells(), [(s, 0.5)]);
    /// # Ok::<(), axisym::motion::MotionError>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`MotionError::InvalidOption`] for a waypoint that does not exist,
    /// a time that is not finite and ≥ 0, or a waypoint inside a blend.
    pub fn with_dwells(mut self, dwells: &[(usize, f64)]) -> Result<Path, MotionError> {
        let mut out: Vec<(f64, f64)> = Vec::new();
        for &(i, seconds) in dwells {
            let Some(&s) = self.waypoint_s.get(i) else {
                return Err(MotionError::InvalidOption {
                    option: "dwell waypoint",
                    value: i as f64,
                    rule: "a waypoint of the path (from 0)",
                });
            };
            if !(seconds.is_finite() && seconds >= 0.0) {
                return Err(MotionError::InvalidOption {
                    option: "dwell",
                    value: seconds,
                    rule: "a finite time ≥ 0 s",
                });
            }
            // a sharp corner: the waypoint is where two pieces meet (the
            // same sum of lengths, to the bit), or an end
            let same = |a: f64| a.to_bits() == s.to_bits();
            let sharp = s <= 0.0 || same(self.length) || self.pieces.iter().any(|p| same(p.start));
            if !sharp {
                return Err(MotionError::InvalidOption {
                    option: "dwell waypoint",
                    value: i as f64,
                    rule: "a waypoint the path reaches (not inside a corner blend)",
                });
            }
            match out.iter_mut().find(|d| d.0.to_bits() == s.to_bits()) {
                Some(d) => d.1 += seconds,
                None => out.push((s, seconds)),
            }
        }
        out.sort_by(|a, b| a.0.total_cmp(&b.0));
        self.dwells = out;
        Ok(self)
    }

    /// Where the robot rests and how long ([`Path::with_dwells`]): `(s,
    /// seconds)` in order of `s`.
    pub fn dwells(&self) -> &[(f64, f64)] {
        &self.dwells
    }

    /// The segment (between waypoints `i` and `i + 1`, from 0) that `s` is on.
    pub fn segment_at(&self, s: f64) -> usize {
        self.waypoint_s
            .partition_point(|w| *w <= s)
            .saturating_sub(1)
            .min(self.waypoint_s.len().saturating_sub(2))
    }

    /// Whether the path has speed limits of its own ([`Path::with_feeds`]).
    pub fn has_feeds(&self) -> bool {
        self.feeds.is_some()
    }

    /// The segment's own speed limit at `s`, if the path has feeds; at a
    /// waypoint between two segments, the smaller of their two.
    pub fn feed_at(&self, s: f64) -> Option<f64> {
        let feeds = self.feeds.as_ref()?;
        let i = self.segment_at(s);
        let here = feeds.get(i).copied()?;
        let close = 1e-12 * self.length.max(1e-12);
        let before = (i > 0 && (s - self.waypoint_s[i]).abs() <= close).then(|| feeds[i - 1]);
        let after = self
            .waypoint_s
            .get(i + 1)
            .filter(|w| (s - **w).abs() <= close)
            .and_then(|_| feeds.get(i + 1).copied());
        let feed = [before, after].into_iter().flatten().fold(here, f64::min);
        feed.is_finite().then_some(feed)
    }

    /// The path's length in `s` (m).
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Where the path reaches (or, for a blended corner, passes nearest to)
    /// each waypoint, in the waypoints' order (m of `s`).
    pub fn waypoint_s(&self) -> &[f64] {
        &self.waypoint_s
    }

    /// The piece boundaries in `s`, from 0 to [`Path::length`].
    pub fn breaks(&self) -> impl Iterator<Item = f64> + '_ {
        self.pieces
            .iter()
            .map(|p| p.start)
            .chain(core::iter::once(self.length))
    }

    /// The interior points where the tangent jumps (sharp corners, of a
    /// [`Path::blended`] with tolerance 0), and those of the interior
    /// [`Path::dwells`]: the robot must stop there. In order of `s`.
    pub fn stops(&self) -> Vec<f64> {
        let mut stops: Vec<f64> = self
            .pieces
            .windows(2)
            .filter_map(|pair| {
                let b = pair[1].start;
                let left = pair[0].eval(b).1;
                let right = pair[1].eval(b).1;
                (norm(sub(left, right)) > 1e-9).then_some(b)
            })
            .chain(
                self.dwells
                    .iter()
                    .map(|d| d.0)
                    .filter(|s| *s > 0.0 && *s < self.length),
            )
            .collect();
        stops.sort_by(f64::total_cmp);
        stops.dedup();
        stops
    }

    fn piece(&self, s: f64) -> &Piece {
        &self.pieces[self.piece_index(s)]
    }

    /// How much the path turns over `[from, to]`: `∫ |p''| ds` by the
    /// midpoint rule on `n` intervals. The same sum as `n` calls of
    /// [`Path::at`] (bit for bit), at a fraction of their cost: the pieces
    /// found by walking along them rather than by a search each, and only
    /// `p''` evaluated.
    pub(crate) fn turning(&self, from: f64, to: f64, n: usize) -> f64 {
        let h = (to - from) / n as f64;
        let mut i = 0;
        let mut sum = 0.0;
        for j in 0..n {
            let s = (from + (j as f64 + 0.5) * h).clamp(0.0, self.length);
            if j == 0 {
                i = self.piece_index(s);
            }
            // the piece `piece_index(s)` finds, for s not decreasing
            while i + 1 < self.pieces.len() && self.pieces[i + 1].start <= s {
                i += 1;
            }
            let d = self.pieces[i].second(s);
            sum += (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() * h;
        }
        sum
    }

    fn piece_index(&self, s: f64) -> usize {
        let i = self.pieces.partition_point(|p| p.start <= s);
        i.saturating_sub(1).min(self.pieces.len() - 1)
    }

    /// The position and its derivatives at `s` (clamped to the path).
    pub fn at(&self, s: f64) -> PathPoint {
        let s = s.clamp(0.0, self.length);
        let (p, dp, ddp) = self.piece(s).eval(s);
        PathPoint { s, p, dp, ddp }
    }

    /// The distance from a point to the path (by sampling each piece
    /// finely and refining the nearest sample): for checks and reports.
    pub fn distance_to(&self, point: [f64; 3]) -> f64 {
        self.pieces
            .iter()
            .map(|piece| closest_distance(piece, point))
            .fold(f64::INFINITY, f64::min)
    }
}

/// The end speed (per unit of u) of a corner's blend, over δ, for which the
/// blend's arc length equals that speed: then `p'(s)` is the unit direction
/// at both ends and `s` is arc length there (a fixed point of
/// `L → arc_length(L)`, which contracts; five steps reach rounding).
fn blend_speed_ratio(e1: [f64; 3], e2: [f64; 3]) -> f64 {
    let mut ratio = 2.0;
    for _ in 0..8 {
        ratio = arc_length(&blend_piece([0.0; 3], e1, e2, 1.0, ratio, 0.0));
    }
    ratio
}

/// The quintic blend of a corner at `w` from direction `e1` to `e2`,
/// starting `delta` before the corner and ending `delta` after it:
/// quintic Hermite with end velocities `ratio·δ·e1`, `ratio·δ·e2` (per unit
/// of u) and zero second derivatives, so it joins the straight parts C²;
/// its length in s is `ratio·δ`.
fn blend_piece(
    w: [f64; 3],
    e1: [f64; 3],
    e2: [f64; 3],
    delta: f64,
    ratio: f64,
    start: f64,
) -> Piece {
    let mut c = [[0.0; 3]; 6];
    let l = ratio * delta;
    for k in 0..3 {
        let p0 = w[k] - delta * e1[k];
        let p1 = w[k] + delta * e2[k];
        let (v0, v1) = (l * e1[k], l * e2[k]);
        // quintic Hermite with a0 = a1 = 0
        c[0][k] = p0;
        c[1][k] = v0;
        c[2][k] = 0.0;
        c[3][k] = 10.0 * (p1 - p0) - 6.0 * v0 - 4.0 * v1;
        c[4][k] = -15.0 * (p1 - p0) + 8.0 * v0 + 7.0 * v1;
        c[5][k] = 6.0 * (p1 - p0) - 3.0 * v0 - 3.0 * v1;
    }
    Piece {
        start,
        len: l,
        coefficients: c,
    }
}

/// Arc length of a piece in u ∈ [0, 1] (Gauss–Legendre, 8 nodes on each of
/// 8 sub-intervals: the speed is smooth, this is exact to rounding).
fn arc_length(piece: &Piece) -> f64 {
    const NODES: [(f64, f64); 4] = [
        (0.183_434_642_495_649_8, 0.362_683_783_378_362),
        (0.525_532_409_916_329, 0.313_706_645_877_887_3),
        (0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
        (0.960_289_856_497_536_3, 0.101_228_536_290_376_3),
    ];
    let unit = Piece {
        start: 0.0,
        len: 1.0,
        ..*piece
    };
    // in u: |P'(u)| integrated over [0, 1]
    let parts = 8;
    let mut total = 0.0;
    for j in 0..parts {
        let (a, b) = (j as f64 / parts as f64, (j + 1) as f64 / parts as f64);
        let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
        for (x, weight) in NODES {
            for u in [mid - half * x, mid + half * x] {
                total += weight * half * norm(unit.eval(u).1);
            }
        }
    }
    total
}

fn closest_distance(piece: &Piece, point: [f64; 3]) -> f64 {
    let samples = 256;
    let at = |u: f64| norm(sub(piece.eval(piece.start + u * piece.len).0, point));
    let mut best = (0.0, at(0.0));
    for j in 1..=samples {
        let u = j as f64 / samples as f64;
        let d = at(u);
        if d < best.1 {
            best = (u, d);
        }
    }
    // golden-section refinement around the best sample
    let (mut lo, mut hi) = (
        (best.0 - 1.0 / samples as f64).max(0.0),
        (best.0 + 1.0 / samples as f64).min(1.0),
    );
    for _ in 0..60 {
        let m1 = lo + 0.382 * (hi - lo);
        let m2 = lo + 0.618 * (hi - lo);
        if at(m1) < at(m2) {
            hi = m2;
        } else {
            lo = m1;
        }
    }
    best.1.min(at(0.5 * (lo + hi)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn spline_interpolates_is_c2_and_natural() {
        let w = [
            [1.0, 0.0, 0.0],
            [1.2, 0.3, 0.1],
            [1.5, 0.1, -0.1],
            [1.3, -0.2, 0.0],
        ];
        let path = Path::spline(&w).unwrap();
        for (k, s) in path.waypoint_s().iter().enumerate() {
            let p = path.at(*s).p;
            for i in 0..3 {
                assert_relative_eq!(p[i], w[k][i], epsilon = 1e-14);
            }
        }
        let breaks: Vec<f64> = path.breaks().collect();
        for s in &breaks[1..breaks.len() - 1] {
            let (a, b) = (path.at(s - 1e-12), path.at(s + 1e-12));
            for i in 0..3 {
                assert!((a.dp[i] - b.dp[i]).abs() < 1e-9);
                assert!((a.ddp[i] - b.ddp[i]).abs() < 1e-8);
            }
        }
        for end in [0.0, path.length()] {
            assert!(norm(path.at(end).ddp) < 1e-12);
        }
    }

    #[test]
    fn derivatives_are_those_of_the_position() {
        let w = [[1.0, 0.0, 0.0], [1.2, 0.3, 0.1], [1.5, 0.1, -0.1]];
        for path in [Path::spline(&w).unwrap(), Path::blended(&w, 0.02).unwrap()] {
            let h = 1e-5;
            for j in 1..50 {
                let s = path.length() * j as f64 / 50.0;
                let (a, b, c) = (path.at(s - h), path.at(s), path.at(s + h));
                let curvature = norm(b.ddp).max(1.0);
                for i in 0..3 {
                    let fd1 = (c.p[i] - a.p[i]) / (2.0 * h);
                    let fd2 = (c.dp[i] - a.dp[i]) / (2.0 * h);
                    assert!((fd1 - b.dp[i]).abs() < 1e-9 * curvature * curvature, "{s}");
                    assert!((fd2 - b.ddp[i]).abs() < 1e-6 * curvature * curvature, "{s}");
                }
            }
        }
    }

    #[test]
    fn blend_passes_within_the_tolerance_and_joins_c2() {
        let w = [
            [1.0, 0.0, 0.0],
            [1.3, 0.0, 0.0],
            [1.3, 0.3, 0.05],
            [1.0, 0.4, 0.0],
        ];
        for tolerance in [1e-4, 5e-4, 1e-2] {
            let path = Path::blended(&w, tolerance).unwrap();
            for corner in &w[1..3] {
                let d = path.distance_to(*corner);
                assert!(d <= tolerance * (1.0 + 1e-9), "{d} > {tolerance}");
                assert!(d >= 0.9 * tolerance, "the blend uses its tolerance: {d}");
            }
            let breaks: Vec<f64> = path.breaks().collect();
            for s in &breaks[1..breaks.len() - 1] {
                let (a, b) = (path.at(s - 1e-12), path.at(s + 1e-12));
                // within 1e-12 m of the break, the curvature (≈ 1/tolerance
                // on a blend) moves by about 1e-12/tolerance³
                for i in 0..3 {
                    assert!((a.dp[i] - b.dp[i]).abs() < 1e-9);
                    assert!((a.ddp[i] - b.ddp[i]).abs() < 1e-11 / tolerance.powi(3));
                }
                // unit speed where a blend joins a straight part
                assert!((norm(b.dp) - 1.0).abs() < 1e-9);
            }
            assert!(path.distance_to(w[0]) < 1e-15 && path.distance_to(w[3]) < 1e-15);
        }
    }

    #[test]
    fn bad_waypoints_are_named() {
        assert_eq!(
            Path::spline(&[[1.0, 0.0, 0.0]]).unwrap_err(),
            MotionError::TooFewWaypoints { found: 1 }
        );
        let dup = [[1.0, 0.0, 0.0], [1.1, 0.0, 0.0], [1.1, 0.0, 0.0]];
        assert_eq!(
            Path::spline(&dup).unwrap_err(),
            MotionError::DuplicateWaypoint { row: 3 }
        );
        let nan = [[1.0, 0.0, 0.0], [f64::NAN, 0.0, 0.0]];
        assert_eq!(
            Path::blended(&nan, 0.0).unwrap_err(),
            MotionError::NonFiniteWaypoint { row: 2 }
        );
        // turning back is a stop, blended or not
        let back = [[1.0, 0.0, 0.0], [1.1, 0.0, 0.0], [1.0, 0.0, 0.0]];
        assert_eq!(Path::blended(&back, 1e-3).unwrap().stops().len(), 1);
        assert!(Path::blended(&[[1.0, 0.0, 0.0], [1.1, 0.0, 0.0]], -1.0).is_err());
    }
}
