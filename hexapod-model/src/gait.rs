//! The tripod gait of Sec. 3 and Fig. 5.
//!
//! Support sets A = (I, IV, V) and B = (II, III, VI) alternate every half cycle T/2.
//! In each half cycle the other tripod swings for T/2 − t_sw and then all six feet stand
//! for the support-switching interval t_sw. The body reference moves at a constant speed
//! `stride / period` along +y; a foot lands where it will sit symmetrically under its
//! neutral position during its coming support phase (duration T/2 + t_sw), so support feet
//! stay put in the world while the body passes over them. See `docs/decisions.md` for what
//! "10 cm per step" was taken to mean.

use nalgebra::{Rotation3, Vector3};

use crate::kinematics::{LegAngles, feet_positions, inverse_clamped};
use crate::params::{Geometry, LEGS};

/// Support sets as leg indices (0-based): A = (I, IV, V), B = (II, III, VI).
pub const SUPPORT_SETS: [[usize; 3]; 2] = [[0, 3, 4], [1, 2, 5]];

/// Which support set (0 = A, 1 = B) a leg belongs to.
pub fn tripod_of(leg: usize) -> usize {
    if SUPPORT_SETS[0].contains(&leg) { 0 } else { 1 }
}

/// Gait parameters.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GaitParams {
    /// Walking cycle period T, s.
    pub period: f64,
    /// Distance the body travels per walking cycle, m.
    pub stride: f64,
    /// Height the sole rises above the ground in swing, m.
    pub swing_height: f64,
    /// Shape of the swing in time.
    pub swing: SwingProfile,
    /// Support-switching interval with all six feet down, s.
    pub switch_time: f64,
    /// Number of walking cycles; 0 stands still.
    pub cycles: u32,
    /// Time at which walking starts, s.
    pub start_time: f64,
    /// Neutral rotating angle of the front legs (I, II), rad; the rear legs (V, VI) use its
    /// negative and the middle legs 0.
    pub neutral_front_angle: f64,
    /// The support set that swings first (0 = A, 1 = B); the other carries the body first.
    pub first_swing: usize,
}

impl Default for GaitParams {
    fn default() -> Self {
        Self {
            period: 10.0,
            stride: 0.1,
            swing_height: 0.055,
            swing: SwingProfile::default(),
            switch_time: 1.0,
            cycles: 4,
            start_time: 0.0,
            neutral_front_angle: 15f64.to_radians(),
            first_swing: 1,
        }
    }
}

/// Body reference pose: position in the world (m) and yaw, pitch, roll (rad).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct BodyPose {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub yaw: f64,
    pub pitch: f64,
    pub roll: f64,
}

impl BodyPose {
    /// Rotation body → world, R = Rz(yaw) Rx(pitch) Ry(−roll). Pitch is about the body x
    /// axis (nose up positive, as Eq. 2's y_i F_iz moment); roll is about −y, so that a
    /// positive roll lifts the right side (+x), as Eq. 2's x_i F_iz moment (erratum 10).
    pub fn rotation(&self) -> Rotation3<f64> {
        Rotation3::from_axis_angle(&Vector3::z_axis(), self.yaw)
            * Rotation3::from_axis_angle(&Vector3::x_axis(), self.pitch)
            * Rotation3::from_axis_angle(&Vector3::y_axis(), -self.roll)
    }

    /// Yaw, pitch and roll of a rotation body → world (inverse of [`BodyPose::rotation`]).
    pub fn angles_of(r: &Rotation3<f64>) -> (f64, f64, f64) {
        let m = r.matrix();
        let pitch = m[(2, 1)].clamp(-1.0, 1.0).asin();
        let roll = m[(2, 0)].atan2(m[(2, 2)]);
        let yaw = (-m[(0, 1)]).atan2(m[(1, 1)]);
        (yaw, pitch, roll)
    }
    pub fn position(&self) -> Vector3<f64> {
        Vector3::new(self.x, self.y, self.z)
    }
}

/// What the gait prescribes at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaitState {
    /// Phase within the walking cycle, 0 ≤ phase < 1 (0 while standing before the start).
    pub phase: f64,
    /// Current support set (0 = A, 1 = B).
    pub support_set: usize,
    /// Whether each leg is in its swing phase.
    pub swinging: [bool; LEGS],
    /// Progress through the swing, 0 ≤ s < 1 (0 for a leg on the ground).
    pub swing_progress: [f64; LEGS],
    /// Body reference.
    pub body: BodyPose,
    /// Sole targets in the world frame, m.
    pub feet_world: [Vector3<f64>; LEGS],
}

/// The tripod gait planner.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Gait {
    pub params: GaitParams,
    pub geometry: Geometry,
    /// Body reference height above the ground, m.
    pub body_height: f64,
    /// Neutral sole positions in the body frame, m.
    neutral: [Vector3<f64>; LEGS],
}

impl Gait {
    pub fn new(params: GaitParams, geometry: Geometry, body_height: f64) -> Self {
        let neutral = feet_positions(&geometry, &neutral_angles(&params));
        Self { params, geometry, body_height, neutral }
    }

    fn half(&self) -> f64 {
        0.5 * self.params.period
    }

    fn swing_duration(&self) -> f64 {
        self.half() - self.params.switch_time
    }

    fn walk_end(&self) -> f64 {
        self.params.start_time + self.params.cycles as f64 * self.params.period
    }

    /// Body speed along +y, m/s.
    pub fn speed(&self) -> f64 {
        self.params.stride / self.params.period
    }

    /// Body reference at time t: moves at constant speed while walking.
    pub fn body_reference(&self, t: f64) -> BodyPose {
        let walking = (t.min(self.walk_end()) - self.params.start_time).max(0.0);
        BodyPose { y: self.speed() * walking, z: self.body_height, ..BodyPose::default() }
    }

    /// Start time of swing number m (0-based) of tripod `set`; `first_swing` swings first.
    fn swing_start(&self, set: usize, m: u32) -> f64 {
        let k = 2 * m + if set == self.params.first_swing { 0 } else { 1 };
        self.params.start_time + k as f64 * self.half()
    }

    /// Number of swings a tripod makes in the whole walk.
    fn swing_count(&self) -> u32 {
        self.params.cycles
    }

    /// Foothold (world) of `leg` before its swing number m (m = 0: the initial stance).
    fn foothold(&self, leg: usize, m: u32) -> Vector3<f64> {
        let t = if m == 0 {
            self.params.start_time
        } else {
            let land = self.swing_start(tripod_of(leg), m - 1) + self.swing_duration();
            land + 0.5 * (self.half() + self.params.switch_time)
        };
        let body = self.body_reference(t);
        let mut p = body.position() + body.rotation() * self.neutral[leg];
        p.z = 0.0;
        p
    }

    /// The gait at time t (s).
    pub fn state(&self, t: f64) -> GaitState {
        let p = &self.params;
        let body = self.body_reference(t);
        let since_start = t - p.start_time;
        let walking = p.cycles > 0 && since_start >= 0.0 && t < self.walk_end();
        let phase = if walking { (since_start / p.period).fract() } else { 0.0 };
        let first_support = 1 - p.first_swing;
        let support_set =
            if walking { ((since_start / self.half()) as usize + first_support) % 2 } else { first_support };
        let mut swinging = [false; LEGS];
        let mut swing_progress = [0.0; LEGS];
        let feet_world = std::array::from_fn(|leg| {
            let set = tripod_of(leg);
            // Swings of this tripod that have started by t.
            let mut m = 0;
            while m < self.swing_count() && self.swing_start(set, m) <= t {
                m += 1;
            }
            if m == 0 {
                return self.foothold(leg, 0);
            }
            let start = self.swing_start(set, m - 1);
            let s = (t - start) / self.swing_duration();
            if s >= 1.0 {
                return self.foothold(leg, m);
            }
            swinging[leg] = true;
            swing_progress[leg] = s;
            let from = self.foothold(leg, m - 1);
            let to = self.foothold(leg, m);
            p.swing.point(&from, &to, s, p.swing_height)
        });
        GaitState { phase, support_set, swinging, swing_progress, body, feet_world }
    }

    /// Joint-angle references at time t: the gait's sole targets seen from the reference
    /// body, through inverse kinematics.
    pub fn joint_references(&self, state: &GaitState) -> [LegAngles; LEGS] {
        self.joint_references_for(&state.body, &state.feet_world).0
    }

    /// Joint-angle references for sole targets `feet` (world) seen from the body pose `body`,
    /// and whether any target was out of reach (that leg then stretches towards it, see
    /// [`inverse_clamped`]).
    pub fn joint_references_for(&self, body: &BodyPose, feet: &[Vector3<f64>; LEGS]) -> ([LegAngles; LEGS], bool) {
        let rot_t = body.rotation().transpose();
        let pos = body.position();
        let mut clamped = false;
        let q = std::array::from_fn(|leg| {
            let (q, c) = inverse_clamped(leg, &self.geometry, &(rot_t * (feet[leg] - pos)));
            clamped |= c;
            q
        });
        (q, clamped)
    }
}

/// Shape of a swing, as fractions of its duration: the sole rises during [0, `rise`), moves
/// forward during [`travel_start`, `travel_end`) and comes down during [1 − `descent`, 1).
/// The defaults travel at full height (a 55 mm swing clears the 50 mm bump of Sec. 5.2) and
/// finish the travel only just before touch-down, so that a lagging rotating link is still
/// short of its foothold when the foot lands, the landing error Sec. 5.1 names for Case C.
/// The choice and its effect on the reproduction: `docs/decisions.md`, "Swing profile".
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SwingProfile {
    /// Fraction of the swing in which the sole rises (half cosine), 0 < rise.
    pub rise: f64,
    /// Fraction of the swing in which the sole comes down (half cosine), 0 < descent and
    /// rise + descent ≤ 1.
    pub descent: f64,
    /// Fraction of the swing at which the horizontal travel starts, 0 ≤ travel_start.
    pub travel_start: f64,
    /// Fraction of the swing at which the horizontal travel ends, travel_start < travel_end ≤ 1.
    pub travel_end: f64,
}

impl Default for SwingProfile {
    fn default() -> Self {
        Self { rise: 0.35, descent: 0.15, travel_start: 0.2, travel_end: 0.95 }
    }
}

impl SwingProfile {
    /// Why these fractions do not make a swing, if they do not.
    pub fn check(&self) -> Result<(), String> {
        let Self { rise, descent, travel_start, travel_end } = *self;
        let finite = [rise, descent, travel_start, travel_end].iter().all(|v| v.is_finite());
        if !finite || rise <= 0.0 || descent <= 0.0 || rise + descent > 1.0 {
            return Err(format!(
                "the swing's rise ({rise}) and descent ({descent}) must be positive fractions with a sum of at most 1"
            ));
        }
        if !(0.0 <= travel_start && travel_start < travel_end && travel_end <= 1.0) {
            return Err(format!(
                "the swing's travel must satisfy 0 <= travel_start ({travel_start}) < travel_end ({travel_end}) <= 1"
            ));
        }
        Ok(())
    }

    /// Height profile, 0 → 1 → 0 over 0 ≤ s < 1: a half cosine up, a plateau, a half cosine
    /// down (zero vertical speed at lift-off and touch-down).
    pub fn lift(&self, s: f64) -> f64 {
        use std::f64::consts::PI;
        if s < self.rise {
            0.5 * (1.0 - (PI * s / self.rise).cos())
        } else if s > 1.0 - self.descent {
            0.5 * (1.0 - (PI * (1.0 - s) / self.descent).cos())
        } else {
            1.0
        }
    }

    /// Horizontal progress, 0 → 1: a cycloid over [travel_start, travel_end) with zero speed
    /// at both ends.
    pub fn travel(&self, s: f64) -> f64 {
        use std::f64::consts::PI;
        let u = ((s - self.travel_start) / (self.travel_end - self.travel_start)).clamp(0.0, 1.0);
        u - (2.0 * PI * u).sin() / (2.0 * PI)
    }

    /// A swing from `from` to `to` over 0 ≤ s < 1: [`SwingProfile::travel`] in the horizontal
    /// plane and [`SwingProfile::lift`] times `height` (m) above the line between the two
    /// footholds.
    pub fn point(&self, from: &Vector3<f64>, to: &Vector3<f64>, s: f64, height: f64) -> Vector3<f64> {
        let blend = self.travel(s);
        let mut p = from + (to - from) * blend;
        p.z = from.z + (to.z - from.z) * blend + height * self.lift(s);
        p
    }
}

/// Neutral joint angles: front legs at +θ_f, middle 0, rear −θ_f; thighs level, shanks
/// vertical.
pub fn neutral_angles(p: &GaitParams) -> [LegAngles; LEGS] {
    let f = p.neutral_front_angle;
    [[f, 0.0, 0.0], [f, 0.0, 0.0], [0.0; 3], [0.0; 3], [-f, 0.0, 0.0], [-f, 0.0, 0.0]]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gait() -> Gait {
        let g = Geometry::default();
        Gait::new(GaitParams::default(), g, g.nominal_height())
    }

    #[test]
    fn angles_round_trip_and_signs() {
        let pose = BodyPose { yaw: 0.3, pitch: -0.2, roll: 0.1, ..BodyPose::default() };
        let (y, p, r) = BodyPose::angles_of(&pose.rotation());
        assert!((y - 0.3).abs() < 1e-12 && (p + 0.2).abs() < 1e-12 && (r - 0.1).abs() < 1e-12);
        let nose_up = BodyPose { pitch: 0.1, ..BodyPose::default() }.rotation();
        assert!((nose_up * Vector3::y()).z > 0.0);
        let right_up = BodyPose { roll: 0.1, ..BodyPose::default() }.rotation();
        assert!((right_up * Vector3::x()).z > 0.0);
    }

    #[test]
    fn standing_start_matches_neutral_angles() {
        let gait = gait();
        let st = gait.state(0.0);
        let q = gait.joint_references(&st);
        let n = neutral_angles(&gait.params);
        for leg in 0..LEGS {
            for j in 0..3 {
                assert!((q[leg][j] - n[leg][j]).abs() < 1e-9, "leg {leg} joint {j}");
            }
        }
    }

    #[test]
    fn support_feet_stay_put_and_swing_feet_rise() {
        let gait = gait();
        let dt = 0.01;
        let mut t = 0.0;
        let mut prev = gait.state(0.0);
        while t < 40.0 {
            t += dt;
            let st = gait.state(t);
            for leg in 0..LEGS {
                if !st.swinging[leg] && !prev.swinging[leg] {
                    assert!((st.feet_world[leg] - prev.feet_world[leg]).norm() < 1e-12, "t {t} leg {leg}");
                }
                if st.swinging[leg] {
                    assert!(st.feet_world[leg].z >= 0.0 && st.feet_world[leg].z <= 0.055 + 1e-12);
                    assert_ne!(tripod_of(leg), st.support_set, "a support leg swings at t {t}");
                }
            }
            prev = st;
        }
    }

    #[test]
    fn either_tripod_can_swing_first() {
        for first in 0..2 {
            let g = Geometry::default();
            let gait = Gait::new(GaitParams { first_swing: first, ..GaitParams::default() }, g, g.nominal_height());
            let st = gait.state(1.0);
            assert_eq!(st.support_set, 1 - first);
            for leg in 0..LEGS {
                assert_eq!(st.swinging[leg], tripod_of(leg) == first, "first swing {first}, leg {leg}");
            }
            let later = gait.state(6.0);
            assert_eq!(later.support_set, first);
            assert!((gait.state(45.0).body.y - 0.4).abs() < 1e-12);
        }
    }

    #[test]
    fn body_travels_stride_per_cycle_and_feet_follow() {
        let gait = gait();
        let end = gait.state(45.0);
        assert!((end.body.y - 0.4).abs() < 1e-12);
        for leg in 0..LEGS {
            let rel = end.feet_world[leg] - end.body.position();
            let n = gait.neutral[leg];
            assert!((rel.x - n.x).abs() < 1e-9);
            assert!((rel.y - n.y).abs() < 0.04, "leg {leg} is {} m off neutral", rel.y - n.y);
        }
    }

    #[test]
    fn default_swing_moves_forward_only_above_the_bump() {
        // Sec. 5.2: a 55 mm swing over a 50 mm bump. Wherever the sole is lower than the
        // bump, it is within 2 mm of its lift-off point or of its foothold along a 0.15 m
        // swing (the longest in the body frame is 0.14 m).
        let sw = SwingProfile::default();
        let height = GaitParams::default().swing_height;
        for k in 0..=10_000 {
            let s = k as f64 / 10_000.0;
            if height * sw.lift(s) < 0.05 {
                let progress = sw.travel(s);
                let off = 0.15 * progress.min(1.0 - progress);
                assert!(
                    off < 0.002,
                    "s = {s}: {:.1} mm high, {:.2} mm from both ends",
                    1e3 * height * sw.lift(s),
                    1e3 * off
                );
            }
        }
        assert_eq!(sw.travel(1.0), 1.0);
        assert_eq!(sw.lift(1.0), 0.0);
    }

    #[test]
    fn swing_profiles_that_are_no_swing_are_refused() {
        assert!(SwingProfile::default().check().is_ok());
        let bad = [
            SwingProfile { rise: 0.0, ..SwingProfile::default() },
            SwingProfile { rise: 0.6, descent: 0.5, ..SwingProfile::default() },
            SwingProfile { descent: f64::NAN, ..SwingProfile::default() },
            SwingProfile { travel_start: 0.5, travel_end: 0.5, ..SwingProfile::default() },
            SwingProfile { travel_end: 1.2, ..SwingProfile::default() },
            SwingProfile { travel_start: -0.1, ..SwingProfile::default() },
        ];
        for p in bad {
            let err = p.check().unwrap_err();
            assert!(err.contains("swing"), "{p:?}: {err}");
        }
    }

    #[test]
    fn references_stay_inside_the_joint_ranges() {
        let gait = gait();
        let mut t = 0.0;
        while t < 45.0 {
            let q = gait.joint_references(&gait.state(t));
            for leg in q {
                for j in 0..3 {
                    assert!(leg[j].abs() < crate::params::JOINT_LIMITS[j], "t {t}: {leg:?}");
                }
            }
            t += 0.05;
        }
    }
}
