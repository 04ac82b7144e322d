//! The robot's numbers: Table 1 (geometry, inertia, actuators) and Table 2 (control).
//!
//! Frames and leg numbering are described in `docs/conventions.md`: body frame x to the
//! right of the travel direction, y forward (travel), z up; legs I, II in front, legs
//! I, III, V on the left (x < 0).

/// Number of legs.
pub const LEGS: usize = 6;
/// Actuated joints per leg: rotating (j = 1), thigh (j = 2), shank (j = 3).
pub const JOINTS: usize = 3;
/// Standard gravity, m/s².
pub const GRAVITY: f64 = 9.81;

/// Joint names as used in variable names, index j − 1.
pub const JOINT_NAMES: [&str; JOINTS] = ["rotating", "thigh", "shank"];
/// Roman leg numerals of the paper, index i − 1.
pub const LEG_NUMERALS: [&str; LEGS] = ["I", "II", "III", "IV", "V", "VI"];
/// Leg numbers as variable names carry them (`leg[1]` is leg I).
pub const LEG_LABELS: [&str; LEGS] = ["1", "2", "3", "4", "5", "6"];

/// The actuated joints of a leg (j = 1, 2, 3), in the order of every `[_; JOINTS]` array,
/// which they index: `angles[Joint::Thigh]` is θ_i2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Joint {
    /// Rotating link, θ_i1: about the vertical axis at the shoulder.
    Rotating = 0,
    /// Thigh link, θ_i2.
    Thigh = 1,
    /// Shank link, θ_i3.
    Shank = 2,
}

impl Joint {
    /// All joints, in array order.
    pub const ALL: [Joint; JOINTS] = [Joint::Rotating, Joint::Thigh, Joint::Shank];

    /// Index j − 1 into a `[_; JOINTS]` array.
    pub const fn index(self) -> usize {
        self as usize
    }

    /// Name as used in variable names (`leg[1].thigh.angle`).
    pub const fn name(self) -> &'static str {
        JOINT_NAMES[self as usize]
    }
}

impl<T> std::ops::Index<Joint> for [T; JOINTS] {
    type Output = T;
    fn index(&self, joint: Joint) -> &T {
        &self[joint as usize]
    }
}

impl<T> std::ops::IndexMut<Joint> for [T; JOINTS] {
    fn index_mut(&mut self, joint: Joint) -> &mut T {
        &mut self[joint as usize]
    }
}

/// Whether a leg is on the right (x > 0): legs II, IV, VI; I, III, V are on the left.
pub fn is_right(leg: usize) -> bool {
    !leg.is_multiple_of(2)
}

/// Side of a leg: −1 for legs I, III, V (left, x < 0), +1 for II, IV, VI (right).
pub fn side(leg: usize) -> f64 {
    if is_right(leg) { 1.0 } else { -1.0 }
}

/// Whether a leg is a front leg (I, II).
pub fn is_front(leg: usize) -> bool {
    leg < 2
}

/// Whether a leg is a middle leg (III, IV), whose rotating angle selects the walking design
/// (Sec. 4.2: ±5°).
pub fn is_middle(leg: usize) -> bool {
    leg == 2 || leg == 3
}

/// Table 1: the shoulder (rotating-axis) coordinates in the body frame, m.
pub const SHOULDER_X: [f64; LEGS] = [-0.105, 0.105, -0.105, 0.105, -0.105, 0.105];
/// Table 1: y_1i, m.
pub const SHOULDER_Y: [f64; LEGS] = [0.285, 0.285, 0.01, 0.01, -0.285, -0.285];

/// Leg geometry (Table 1, plus the two lengths the table leaves blank).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Geometry {
    /// Rotating-link length l_1, m (blank in Table 1; default from the 710 mm width,
    /// see `docs/decisions.md`).
    pub l1: f64,
    /// Thigh length l_2, m.
    pub l2: f64,
    /// Shank length l_3, m.
    pub l3: f64,
    /// Foot length l_4, m.
    pub l4: f64,
    /// Knee offset l_is perpendicular to the thigh, m (blank in Table 1; default 0).
    pub lis: f64,
    /// Half side of the square sole that carries the four contact points, m.
    pub sole_half: f64,
}

impl Default for Geometry {
    fn default() -> Self {
        Self { l1: 0.082, l2: 0.168, l3: 0.287, l4: 0.025, lis: 0.0, sole_half: 0.025 }
    }
}

impl Geometry {
    /// Height of the shoulders (= of the CoG, which lies in the shoulder plane) above the
    /// soles when θ_i2 = 0 and the shank is vertical: the paper's "body height zero", m.
    pub fn nominal_height(&self) -> f64 {
        self.lis + self.l3 + self.l4
    }
    /// Shank plus foot: the straight link from the knee to the sole, m.
    pub fn shank_to_sole(&self) -> f64 {
        self.l3 + self.l4
    }
}

/// Second-order actuator G_ij(s) = b / (s (s + a)) of Eq. (1), Table 1.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Actuator {
    /// a_ij, 1/s.
    pub a: f64,
    /// b_ij, rad/(A s²).
    pub b: f64,
}

/// Table 1: rotating, thigh, shank.
pub const ACTUATORS: [Actuator; JOINTS] =
    [Actuator { a: 4.60, b: 0.490 }, Actuator { a: 10.4, b: 0.661 }, Actuator { a: 7.16, b: 0.310 }];

/// Table 1: total mass of the robot, kg.
pub const TOTAL_MASS: f64 = 24.9;
/// Table 1: moments of inertia about pitch (x), roll (y) and yaw (z), kg m².
pub const I_PITCH: f64 = 0.6804;
pub const I_ROLL: f64 = 0.2697;
pub const I_YAW: f64 = 1.966;

/// Masses of the leg links, kg (not in the paper; see `docs/decisions.md`).
pub const LINK_MASSES: [f64; JOINTS] = [0.25, 0.5, 0.45];

/// Mass of the body link alone: the total minus the six legs, kg.
pub fn body_link_mass() -> f64 {
    TOTAL_MASS - LEGS as f64 * LINK_MASSES.iter().sum::<f64>()
}

/// Joint ranges, rad: rotating and thigh ±30° (Sec. 4.1.2, 4.2); the shank's range is not
/// given, ±60° is assumed.
pub const JOINT_LIMITS: [f64; JOINTS] =
    [30.0 * std::f64::consts::PI / 180.0, 30.0 * std::f64::consts::PI / 180.0, 60.0 * std::f64::consts::PI / 180.0];

/// Table 2: PD gains, A/rad and A s/rad, per joint (rotating, thigh, shank).
pub const KP: [f64; JOINTS] = [26.7, 33.3, 42.5];
pub const KV: [f64; JOINTS] = [0.267, 0.333, 0.425];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joints_index_their_arrays_and_sides_match_the_shoulders() {
        for (j, joint) in Joint::ALL.into_iter().enumerate() {
            assert_eq!(joint.index(), j);
            assert_eq!(JOINT_NAMES[joint], joint.name());
            assert_eq!(KP[joint], KP[j]);
        }
        for leg in 0..LEGS {
            assert_eq!(side(leg), SHOULDER_X[leg].signum(), "leg {}", LEG_NUMERALS[leg]);
            assert_eq!(is_right(leg), SHOULDER_X[leg] > 0.0);
            assert_eq!(is_front(leg), SHOULDER_Y[leg] == SHOULDER_Y[0]);
            assert_eq!(is_middle(leg), SHOULDER_Y[leg] == SHOULDER_Y[2]);
        }
    }
}
