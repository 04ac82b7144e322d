use hexapod_plant::{Plant, PlantParams};
fn main() {
    let t0 = std::time::Instant::now();
    let mut plant = Plant::initialized(PlantParams::default());
    for i in 0..40 {
        plant.advance(if i < 10 { 1 } else { 50 });
        let f: f64 = plant.out.foot_force.iter().sum();
        println!("z {:.7} F {:.2} pen {:?} yaw {:.6} ang00 {:.6} th {:.6} ", plant.out.position.z, f,
          plant.out.penetration.iter().map(|p| (p*1e6).round()/1e3).collect::<Vec<_>>(), plant.out.yaw, plant.out.angle[0][0], plant.out.angle[0][1]);
    }
    println!("wall {:?} for 1.51 s", t0.elapsed());
}
