//! Stage 2, plan: the references of one sample. The tripod gait of Sec. 3 gives the body
//! reference and the sole targets; on a bump (Sec. 5.2) the height reference rises while the
//! measured CoG is over it, and a swing leg whose foot force exceeds a threshold stops its
//! downward motion. Inverse kinematics turns the targets into joint-angle references.

use hexapod_model::gait::{Gait, GaitState};
use hexapod_model::kinematics::{LegAngles, foot_position};
use hexapod_model::params::LEGS;

use crate::estimate::Estimate;
use crate::{BumpMap, ControllerParams};

/// A touchdown less than this above the planned ground (m) is taken to be on the ground.
const TOUCHDOWN_DEAD_BAND: f64 = 0.01;

/// Where the measured CoG is with respect to the bump on the map (Sec. 5.2), latched: it
/// moves on only forward, so a CoG that sways back and forth across an edge does not switch
/// the height reference on and off.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum BumpPhase {
    #[default]
    Before,
    Over,
    After,
}

impl BumpMap {
    /// The phase after a sample of the measured CoG y (m), from the phase before it.
    fn phase(&self, before: BumpPhase, y: f64) -> BumpPhase {
        if !self.enabled {
            return BumpPhase::Before;
        }
        match before {
            BumpPhase::Before if y >= self.start_y => BumpPhase::Over,
            BumpPhase::Over if y >= self.start_y + self.length => BumpPhase::After,
            phase => phase,
        }
    }
}

/// The references of one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plan {
    /// The gait: body reference (with the bump's height offset) and sole targets (with the
    /// heights at which swings stopped or feet landed).
    pub gait: GaitState,
    /// Joint-angle references θ_rij (rad) and their rates (rad/s).
    pub angles: [LegAngles; LEGS],
    pub angle_rates: [LegAngles; LEGS],
    /// Accelerations of the joint-angle references (rad/s²; for the optional feedforward).
    pub angle_accelerations: [LegAngles; LEGS],
    /// Rates of the walking references (x, y: m/s; yaw: rad/s).
    pub walking_rates: [f64; 3],
    /// Which legs lifted off in this sample (swinging now, not in the previous sample).
    pub lifted_off: [bool; LEGS],
    /// Whether a sole target was out of reach (that leg stretches towards it).
    pub out_of_reach: bool,
}

/// The gait planner and what it remembers of the legs' contacts.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Planner {
    gait: Gait,
    /// Where the measured CoG is with respect to the bump.
    bump_phase: BumpPhase,
    /// Per leg: the sole height the current or last support stands on (world z, m), and
    /// the height at which a swing was stopped by ground contact.
    foothold_z: [f64; LEGS],
    stopped_z: [Option<f64>; LEGS],
    /// Whether the leg has touched down since its last lift-off.
    landed: [bool; LEGS],
    was_swinging: [bool; LEGS],
}

impl Planner {
    pub fn new(gait: Gait) -> Self {
        Self {
            gait,
            bump_phase: BumpPhase::Before,
            foothold_z: [0.0; LEGS],
            stopped_z: [None; LEGS],
            landed: [true; LEGS],
            was_swinging: [false; LEGS],
        }
    }

    /// The references at time t (s), from the measurements of the same sample.
    pub fn update(&mut self, t: f64, measured: &Estimate, p: &ControllerParams) -> Plan {
        let mut gait = self.gait.state(t);
        // Sec. 5.2: the height reference rises "when the position of the CoG of the body is the
        // same as that of the bump": the measured CoG (laser range finder), latched.
        self.bump_phase = p.bump.phase(self.bump_phase, measured.pose.y);
        let offset = if self.bump_phase == BumpPhase::Over { p.bump_height_offset } else { 0.0 };
        gait.body.z += offset;
        let lifted_off = self.touchdown(&mut gait, measured, p);
        let (angles, out_of_reach) = self.gait.joint_references_for(&gait.body, &gait.feet_world);
        let (angle_rates, walking_rates) = self.reference_rates(t, offset, p.period);
        let angle_accelerations =
            if p.feedforward != 0.0 { self.reference_accelerations(t, offset, p.period) } else { [[0.0; 3]; LEGS] };
        Plan { gait, angles, angle_rates, angle_accelerations, walking_rates, lifted_off, out_of_reach }
    }

    /// Sec. 5.2: swing legs stop moving down on contact; support legs stand where they
    /// landed. The joints lag their references, so a foot may touch down only after its swing
    /// has ended: contact is watched from the second half of the swing until it happens.
    /// Sets the sole targets' heights in `gait` and returns the legs that lifted off.
    fn touchdown(&mut self, gait: &mut GaitState, measured: &Estimate, p: &ControllerParams) -> [bool; LEGS] {
        let mut lifted_off = [false; LEGS];
        for leg in 0..LEGS {
            let swinging = gait.swinging[leg];
            lifted_off[leg] = swinging && !self.was_swinging[leg];
            if lifted_off[leg] {
                self.landed[leg] = false;
            }
            let planned = if swinging {
                let s = gait.swing_progress[leg];
                self.foothold_z[leg] * (1.0 - p.gait.swing.travel(s)) + p.gait.swing_height * p.gait.swing.lift(s)
            } else {
                if self.was_swinging[leg] {
                    self.foothold_z[leg] = self.stopped_z[leg].take().unwrap_or(0.0);
                }
                self.foothold_z[leg]
            };
            let watching = !self.landed[leg] && (!swinging || gait.swing_progress[leg] > 0.5);
            if watching && measured.foot_force[leg] > p.touchdown_force {
                self.landed[leg] = true;
                // Where the sole is now in the world: the encoders' forward kinematics from the
                // measured body pose. A contact within the dead band of the planned ground
                // counts as the ground.
                let pose = &measured.pose;
                let sole = foot_position(leg, &p.geometry, &measured.angles[leg]);
                let z = (pose.position() + pose.rotation() * sole).z;
                let z = if z > TOUCHDOWN_DEAD_BAND { z } else { 0.0 };
                if swinging {
                    self.stopped_z[leg] = Some(z);
                } else {
                    self.foothold_z[leg] = z;
                }
            }
            gait.feet_world[leg].z = match (swinging, self.stopped_z[leg]) {
                (true, Some(z)) => z,
                _ => planned,
            };
            // Optional (not in the paper): every sole aims `landing_preload` below its ground, so
            // that a landing sole carries load and the six share it by force, not by the
            // 0.05 mm of position agreement the stiff contacts would need.
            if p.landing_preload != 0.0 {
                gait.feet_world[leg].z -= p.landing_preload;
            }
            self.was_swinging[leg] = swinging;
        }
        lifted_off
    }

    /// The joint-angle references the gait plans for time t (with the height offset, without
    /// the touchdown heights): what the rates and accelerations are differences of.
    fn planned_angles(&self, t: f64, offset: f64) -> [LegAngles; LEGS] {
        let mut st = self.gait.state(t);
        st.body.z += offset;
        self.gait.joint_references_for(&st.body, &st.feet_world).0
    }

    /// Accelerations of the joint-angle references at time t: the second central difference of
    /// the planned references over one sample period (0 in the first period).
    fn reference_accelerations(&self, t: f64, offset: f64, period: f64) -> [LegAngles; LEGS] {
        if t < period {
            return [[0.0; 3]; LEGS];
        }
        let q = |t| self.planned_angles(t, offset);
        let (ahead, now, behind) = (q(t + period), q(t), q(t - period));
        std::array::from_fn(|leg| {
            std::array::from_fn(|j| (ahead[leg][j] - 2.0 * now[leg][j] + behind[leg][j]) / (period * period))
        })
    }

    /// Rates of the joint-angle and walking references at time t: central differences of the
    /// planned references (with the height offset, without the touchdown heights) over one
    /// sample period (one-sided from the start at t = 0).
    fn reference_rates(&self, t: f64, offset: f64, period: f64) -> ([LegAngles; LEGS], [f64; 3]) {
        let gait = &self.gait;
        let half = 0.5 * period;
        let (q_ahead, q_behind) =
            (self.planned_angles(t + half, offset), self.planned_angles((t - half).max(0.0), offset));
        let span = if t - half < 0.0 { t + half } else { period };
        let angle_rates: [LegAngles; LEGS] = std::array::from_fn(|leg| {
            std::array::from_fn(|j| if span > 0.0 { (q_ahead[leg][j] - q_behind[leg][j]) / span } else { 0.0 })
        });
        let (ahead, behind) = (gait.body_reference(t + half), gait.body_reference((t - half).max(0.0)));
        let walking_rates = [(ahead.x - behind.x) / span, (ahead.y - behind.y) / span, (ahead.yaw - behind.yaw) / span];
        (angle_rates, walking_rates)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn planner(p: &ControllerParams) -> Planner {
        let height = p.geometry.nominal_height() + p.height_offset;
        Planner::new(Gait::new(p.gait, p.geometry, height))
    }

    fn at_y(y: f64) -> Estimate {
        Estimate { pose: hexapod_model::BodyPose { y, ..Default::default() }, ..Estimate::default() }
    }

    #[test]
    fn height_reference_rises_over_the_bump_once() {
        let p = ControllerParams {
            bump: BumpMap { enabled: true, start_y: 0.4, length: 0.5 },
            ..ControllerParams::default()
        };
        let mut planner = planner(&p);
        let nominal = p.geometry.nominal_height();
        let offset = p.bump_height_offset;
        let mut raised = |y: f64| {
            let z = planner.update(0.0, &at_y(y), &p).gait.body.z;
            assert!(z == nominal || (z - (nominal + offset)).abs() < 1e-12, "y = {y}: z = {z}");
            z != nominal
        };
        assert!(!raised(0.3));
        assert!(raised(0.5));
        // A CoG that sways back behind the leading edge stays over the bump.
        assert!(raised(0.35));
        assert!(!raised(0.95));
        // Past the bump for good.
        assert!(!raised(0.5));
    }

    #[test]
    fn a_swing_stopped_by_contact_holds_its_height() {
        let p = ControllerParams::default();
        let mut planner = planner(&p);
        // Legs II, III, VI swing first, from t = 0 for 4 s; at t = 3 s leg II is 3/4 through.
        let leg = 1;
        let mut measured = Estimate::default();
        // All joints at zero: the sole is the nominal height below the shoulders, so a body
        // 5 cm above the nominal height puts it 5 cm above the ground.
        measured.pose.z = p.geometry.nominal_height() + 0.05;
        measured.foot_force[leg] = 2.0 * p.touchdown_force;
        let plan = planner.update(3.0, &measured, &p);
        assert!(plan.gait.swinging[leg] && plan.lifted_off[leg]);
        assert!((plan.gait.feet_world[leg].z - 0.05).abs() < 1e-12, "{}", plan.gait.feet_world[leg].z);
        measured.foot_force[leg] = 0.0;
        let later = planner.update(3.5, &measured, &p);
        assert!(!later.lifted_off[leg]);
        assert!((later.gait.feet_world[leg].z - 0.05).abs() < 1e-12);
        // The other swing legs follow the planned swing.
        assert!(later.gait.feet_world[2].z > 0.0 && later.gait.feet_world[2].z != 0.05);
    }
}
