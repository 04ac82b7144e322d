//! The reduced floating-base engine against mechanics: free flight conserves what it must
//! (standing on the paper's springs: tests/contact.rs).

mod common;
use common::swinging;

use hexapod_model::params::{GRAVITY, JOINTS, LEGS, TOTAL_MASS};
use hexapod_plant::PlantParams;
use hexapod_plant::engine::{Engine, InitialPose, Setup};
use hexapod_plant::reduced::Reduced;
use hexapod_plant::terrain::Terrain;
use nalgebra::Vector3;

fn flat() -> Terrain {
    Terrain { bump: None }
}

/// The robot 100 m above the ground, so nothing touches during the test.
fn flying(h: f64) -> Reduced {
    let pose = InitialPose { x: 0.0, y: 0.0, yaw: 0.2, angles: PlantParams::default().initial.angles };
    let mut w = Reduced::new(&Setup { pose, terrain: flat(), step: h, ..PlantParams::default().setup() });
    w.translate(Vector3::new(0.0, 0.0, 100.0));
    w
}

#[test]
fn free_flight_keeps_the_angular_momentum_and_the_com_falls_on_a_parabola() {
    let h = 1e-3;
    let mut w = flying(h);
    let base = PlantParams::default().initial.angles;
    let v0 = Vector3::new(0.1, -0.2, 0.5);
    w.set_velocity(v0, Vector3::new(0.3, -0.1, 0.4));
    let (p0, h0) = w.momenta();
    let c0 = w.com();
    let mut yaw_moved = 0.0_f64;
    for n in 1..=1000 {
        let t = n as f64 * h;
        w.step(&swinging(t, &base));
        let (p, hc) = w.momenta();
        let g = Vector3::new(0.0, 0.0, -GRAVITY);
        assert!((p - (p0 + TOTAL_MASS * g * t)).norm() < 1e-9, "linear momentum at {t} s");
        assert!((hc - h0).norm() < 1e-12, "angular momentum about the CoM at {t} s: {hc} vs {h0}");
        // Symplectic Euler on constant gravity: c_n = c_0 + v_0 t + ½ g t (t + h), a parabola
        // that converges to the exact one as h → 0.
        let expected = c0 + v0 * t + 0.5 * g * t * (t + h);
        assert!((w.com() - expected).norm() < 1e-9, "CoM at {t} s: {} vs {expected}", w.com());
        yaw_moved = yaw_moved.max((w.body_pose().1.matrix() - nalgebra::Matrix3::identity()).norm());
    }
    assert!(yaw_moved > 0.1, "the body turned while the legs swung");
}

/// Largest relative change of the rotational kinetic energy of the rigid robot (legs still)
/// spinning in free flight for 2 s at the physics step `h`.
fn spin_energy_drift(h: f64) -> f64 {
    let mut w = flying(h);
    let base = PlantParams::default().initial.angles;
    let fixed: [[(f64, f64); JOINTS]; LEGS] = std::array::from_fn(|l| std::array::from_fn(|j| (base[l][j], 0.0)));
    w.step(&fixed);
    w.set_velocity(Vector3::zeros(), Vector3::new(0.5, 1.0, 2.0));
    let e0 = w.kinetic_energy();
    let mut worst = 0.0_f64;
    for _ in 0..(2.0 / h).round() as usize {
        w.step(&fixed);
        // gravity only changes the CoM's kinetic energy, ½ P²/M
        let (p, _) = w.momenta();
        let rot = w.kinetic_energy() - 0.5 * p.norm_squared() / TOTAL_MASS;
        worst = worst.max((rot - e0).abs() / e0);
    }
    worst
}

#[test]
fn a_rigid_robot_spinning_in_free_flight_keeps_its_energy_to_first_order() {
    // The rotation update R⁺ = exp(h ω⁺) R is first order: its energy error must halve with
    // the step (criterion: a ratio between 1.6 and 2.5) and stay below 1 % at 1 ms for rates
    // (up to 2 rad/s) 100 times those of walking.
    let (coarse, fine) = (spin_energy_drift(1e-3), spin_energy_drift(5e-4));
    eprintln!("relative change of the rotational energy over 2 s: {coarse:.2e} at 1 ms, {fine:.2e} at 0.5 ms");
    assert!(coarse < 1e-2, "energy drifts by {coarse:.2e} at 1 ms");
    let order = coarse / fine;
    assert!((1.6..2.5).contains(&order), "halving the step divides the drift by {order:.2}");
}
