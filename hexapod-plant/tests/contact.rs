//! The contact model behaves as the paper's: static sinking = weight / Σk, no bounce.

use hexapod_model::params::{GRAVITY, LEGS, TOTAL_MASS};
use hexapod_plant::{EngineKind, Plant, PlantParams};

/// Mean depth of the 24 sole points, m.
fn mean_depth(plant: &Plant) -> f64 {
    let world = plant.world().unwrap();
    let depths: Vec<f64> = (0..LEGS).flat_map(|l| world.contacts(l).map(|c| c.depth)).collect();
    depths.iter().sum::<f64>() / depths.len() as f64
}

/// Issue 15's static check, every second from 2 s to 10 s of standing at the default step:
/// Σ f_n equals the weight to 1e-6, and the mean depth of the 24 sole points equals
/// weight / Σk to `sinking_tolerance` (relative). Panics with the first miss, naming the engine.
fn standing_carries_the_weight(engine: EngineKind, sinking_tolerance: f64) {
    let mut plant = Plant::initialized(PlantParams { engine, ..PlantParams::default() });
    let steps_per_second = (1.0 / plant.params.step).round() as usize;
    let weight = TOTAL_MASS * GRAVITY;
    let expected = weight / (24.0 * plant.params.contact.stiffness);
    plant.advance(steps_per_second);
    for second in 2..=10 {
        plant.advance(steps_per_second);
        let force: f64 = plant.out.foot_force.iter().sum();
        let mean = mean_depth(&plant);
        eprintln!(
            "{engine:?} at {second} s: Σ f − W = {:+.2e} W, mean sinking {mean:.6e} m ({:+.2e} of weight / Σk), v_z {:+.1e} m/s",
            (force - weight) / weight,
            (mean - expected) / expected,
            plant.out.velocity.z
        );
        assert!(
            (force - weight).abs() < 1e-6 * weight,
            "{engine:?} standing, {second} s: Σ contact force {force} N vs weight {weight} N"
        );
        assert!(
            (mean - expected).abs() < sinking_tolerance * expected,
            "{engine:?} standing, {second} s: mean sinking {mean} m vs weight / Σk {expected} m"
        );
    }
}

#[test]
fn the_reduced_engine_standing_carries_the_weight_on_the_papers_springs_exactly() {
    standing_carries_the_weight(EngineKind::Reduced, 1e-6);
}

/// The same check on the reference, with rapier's documented 2 % for the sinking (issue 15).
/// Not met, so expected to fail (a strict xfail: it fails the suite once it passes). Measured
/// 2026-12-25 at 1 ms: Σ f − W is +4.6e-4 W at 2 s and +1.0e-5 W at 10 s (+3.3e-5 at 30 s,
/// +1.2e-4 at 60 s), and the body never comes to rest (v_z −3.5 to −7 µm/s): rapier's 16 PGS
/// sweeps do not converge the 24 coupled soft contacts, and its joint warm start
/// (`IntegrationParameters::warmstart_joints`) does not reach joints attached to multibody
/// links (bit-identical results with it on). The mean sinking is 1.9-2.1 % below weight / Σk.
#[test]
#[should_panic(expected = "Rapier standing")]
fn the_reference_standing_carries_the_weight_to_the_issues_tolerance() {
    standing_carries_the_weight(EngineKind::Rapier, 0.02);
}

#[test]
fn standing_sinks_by_weight_over_total_stiffness_without_bounce() {
    let mut plant = Plant::initialized(PlantParams::default());
    let z0 = plant.out.position.z;
    let mut zs = Vec::new();
    for _ in 0..200 {
        plant.advance(10);
        zs.push(plant.out.position.z);
    }
    let k_total = 24.0 * plant.params.contact.stiffness;
    let expected = TOTAL_MASS * GRAVITY / k_total;
    let mean_pen: f64 = plant.out.penetration.iter().sum::<f64>() / LEGS as f64;
    let force: f64 = plant.out.foot_force.iter().sum();
    eprintln!("z0 {z0} z_end {} sink {mean_pen} expected {expected} force {force}", zs.last().unwrap());
    eprintln!("pitch {} roll {} yaw {}", plant.out.pitch, plant.out.roll, plant.out.yaw);
    assert!((mean_pen - expected).abs() < 0.1 * expected, "sinking {mean_pen} m, expected {expected} m");
    assert!((force - TOTAL_MASS * GRAVITY).abs() < 0.01 * TOTAL_MASS * GRAVITY, "total force {force} N");
    let span = zs[50..].iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        - zs[50..].iter().cloned().fold(f64::INFINITY, f64::min);
    assert!(span < 1e-5, "height moves by {span} m while standing");
}

/// Mean depth of the 24 sole points after `seconds` of standing, m.
fn standing_sinking(params: PlantParams, seconds: f64) -> f64 {
    let mut plant = Plant::initialized(params);
    plant.advance((seconds / plant.params.step).round() as usize);
    mean_depth(&plant)
}

#[test]
fn each_engine_sinks_half_as_deep_on_springs_twice_as_stiff() {
    // contact.stiffness acts in both engines: the static sinking is weight / Σk, so doubling k
    // halves it. Criterion (ours, from the static check above): to 1e-6 in the reduced engine;
    // in rapier to 4 %, since each of its two sinkings may be 2 % off.
    for (engine, tolerance) in [(EngineKind::Reduced, 1e-6), (EngineKind::Rapier, 0.04)] {
        let soft = PlantParams { engine, ..PlantParams::default() };
        let mut stiff = soft.clone();
        stiff.contact.stiffness *= 2.0;
        let ratio = standing_sinking(stiff, 2.0) / standing_sinking(soft, 2.0);
        eprintln!("{engine:?}: sinking at 2k / sinking at k = {ratio:.6}");
        assert!((ratio - 0.5).abs() < tolerance * 0.5, "{engine:?}: sinking ratio {ratio}, expected 0.5");
    }
}

#[test]
fn the_plant_has_the_papers_mass_and_a_physically_valid_inertia() {
    let mut plant = Plant::initialized(PlantParams::default());
    plant.advance(1); // rapier computes the mass properties in its first step
    let (mass, inertia) = plant.world().unwrap().total_inertia();
    assert!((mass - TOTAL_MASS).abs() < 1e-9, "total mass {mass} kg");
    let eig = inertia.symmetric_eigen().eigenvalues;
    eprintln!("whole-robot inertia at the neutral stance (body frame):\n{inertia:.4}");
    for k in 0..3 {
        let others = eig[(k + 1) % 3] + eig[(k + 2) % 3];
        assert!(eig[k] <= others + 1e-9, "triangle inequality violated: {eig:?}");
    }
    // The body link itself uses Table 1's pitch and roll inertia.
    assert!(inertia[(0, 0)] > hexapod_model::params::I_PITCH);
}

#[test]
fn before_the_first_step_each_engine_outputs_the_standing_robots_forces() {
    // The outputs at t = 0 are the standing robot's (the springs carry the weight at the
    // constructed sinking), not "no step yet": Σ sole force = weight to 1e-9 relative (ours:
    // both engines build the sinking as weight / Σk exactly), every foot loaded and sunk.
    for engine in [EngineKind::Reduced, EngineKind::Rapier] {
        let plant = Plant::initialized(PlantParams { engine, ..PlantParams::default() });
        let force: f64 = plant.out.foot_force.iter().sum();
        let weight = TOTAL_MASS * GRAVITY;
        assert!((force - weight).abs() < 1e-9 * weight, "{engine:?}: Σ force at t = 0 is {force} N");
        let sink = weight / (24.0 * plant.params.contact.stiffness);
        for leg in 0..LEGS {
            let pen = plant.out.penetration[leg];
            assert!((pen - sink).abs() < 1e-9, "{engine:?}: leg {leg} sinks {pen} m at t = 0, expected {sink} m");
        }
    }
}

/// The damper's ramp (`contact.damping_depth`, docs/decisions.md "The damper at zero depth"):
/// the IMPACT function's cubic step, continuous with its derivative, 1 from the ramp's depth on
/// and at every depth when the ramp is 0 (the literal law).
#[test]
fn the_dampers_ramp_is_a_smooth_step_and_zero_depth_gives_the_literal_law() {
    use hexapod_plant::ContactParams;
    let literal = ContactParams { damping_depth: 0.0, ..ContactParams::default() };
    for depth in [1e-12, 1e-7, 1e-4] {
        assert_eq!(literal.damper_share(depth), (1.0, 0.0));
        assert_eq!(literal.normal_force(depth, -0.01).0, 1e5 * depth + 1e4 * 0.01);
    }
    let d = 1e-6;
    let ramp = ContactParams { damping_depth: d, ..ContactParams::default() };
    assert_eq!(ramp.damper_share(0.0), (0.0, 0.0));
    assert_eq!(ramp.damper_share(-1e-9), (0.0, 0.0));
    assert_eq!(ramp.damper_share(d), (1.0, 0.0));
    assert_eq!(ramp.damper_share(0.5 * d).0, 0.5);
    for k in 1..100 {
        let x = k as f64 / 100.0 * d;
        let (s, ds) = ramp.damper_share(x);
        let e = 1e-6 * d;
        let numeric = (ramp.damper_share(x + e).0 - ramp.damper_share(x - e).0) / (2.0 * e);
        assert!((0.0..=1.0).contains(&s), "share {s} at {x} m");
        assert!((ds - numeric).abs() < 1e-6 * (1.5 / d), "derivative {ds} vs {numeric} at {x} m");
    }
    // continuous at both ends of the ramp, with the derivative
    assert!(ramp.damper_share(1e-6 * d).0 < 1e-11 && ramp.damper_share(1e-6 * d).1 < 1e-5 / d);
    assert!(ramp.damper_share((1.0 - 1e-6) * d).0 > 1.0 - 1e-11 && ramp.damper_share((1.0 - 1e-6) * d).1 < 1e-5 / d);
}

/// Contact-solve steps left short while two legs (I and IV) are lifted and put down again
/// slowly by their thigh currents (`current` for 1 s, then its negative for 1 s; negative
/// lifts), at damper ramp `depth`.
fn short_steps_landing_slowly(depth: f64, current: f64) -> u64 {
    let mut params = PlantParams::default();
    params.contact.damping_depth = depth;
    let mut plant = Plant::initialized(params);
    for k in 0..4000 {
        let t = k as f64 * plant.params.step;
        let i = if t < 1.0 {
            current
        } else if t < 2.0 {
            -current
        } else {
            0.0
        };
        for leg in [0, 3] {
            plant.current[leg][1] = i;
        }
        plant.advance(1);
    }
    plant.unconverged_steps()
}

/// What the ramp is for: a sole point that closes slowly on the ground meets the literal law's
/// force jump c |δ̇| at zero depth, where the implicit step has no root and the solve stops
/// short; with a 1 µm ramp every step of the same landings is solved. (Measured 2026-12-25: 1
/// short step in each landing with the literal law, none with the ramp; in the PD walk 30 of
/// 40 000 steps and none.)
#[test]
fn the_dampers_ramp_lets_the_contact_solve_converge_where_a_sole_lands_slowly() {
    let ramp = 1e-6;
    assert_eq!(PlantParams::default().contact.damping_depth, 0.0, "the default is the literal law");
    for current in [-0.2, -0.5] {
        let literal = short_steps_landing_slowly(0.0, current);
        let ramped = short_steps_landing_slowly(ramp, current);
        eprintln!("thigh current {current} A: {literal} short step(s) with the literal law, {ramped} with the ramp");
        assert!(literal > 0, "the literal law's landing at {current} A left no step short: the test shows nothing");
        assert_eq!(ramped, 0, "the ramp's landing at {current} A left {ramped} step(s) short");
    }
}
