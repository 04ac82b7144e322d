//! `hexapod-scene RESULT.csv --out SCENE.npz [--every N] [--set geometry.l1=M]`: the scene of
//! every (N-th) instant of a run, as NumPy arrays (see the `arrays` below), for
//! `python -m hexapod_cosim animate` and the report.

use std::path::PathBuf;

use clap::Parser;
use hexapod_model::bodies::POINTS;
use hexapod_model::params::{Geometry, JOINTS, LEGS};
use hexapod_scene::{BODY_SIZE, frame, link_shapes, npz};

#[derive(Parser)]
#[command(name = "hexapod-scene", version, about = "Poses of every body of a hexapod run, from its result CSV")]
struct Cli {
    /// The run's result CSV (`python -m hexapod_cosim run --out`).
    csv: PathBuf,
    /// The .npz file to write.
    #[arg(long)]
    out: PathBuf,
    /// Keep every N-th row.
    #[arg(long, default_value_t = 1)]
    every: usize,
    /// The plant's geometry parameters of the run, if not the defaults: geometry.l1=M,
    /// geometry.lis=M (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    set: Vec<String>,
}

fn geometry(sets: &[String]) -> Result<Geometry, String> {
    let mut g = Geometry::default();
    for item in sets {
        let (name, value) = item.split_once('=').ok_or_else(|| format!("--set '{item}': expected NAME=VALUE"))?;
        let v: f64 = value.trim().parse().map_err(|e| format!("--set '{item}': {e}"))?;
        if !(v.is_finite() && (0.0..=1.0).contains(&v)) {
            return Err(format!("--set '{item}': a length within [0, 1] m"));
        }
        match name.trim().trim_start_matches("plant.") {
            "geometry.l1" => g.l1 = v,
            "geometry.lis" => g.lis = v,
            other => return Err(format!("--set: '{other}' is not a geometry parameter (geometry.l1, geometry.lis)")),
        }
    }
    Ok(g)
}

fn run(cli: Cli) -> Result<(), String> {
    if cli.every == 0 {
        return Err("--every must be at least 1".into());
    }
    let g = geometry(&cli.set)?;
    let source = cli.csv.display().to_string();
    let text = std::fs::read_to_string(&cli.csv).map_err(|e| format!("cannot read {source}: {e}"))?;
    let data = hexapod_scene::csv::parse(&text, cli.every, &source)?;
    let n = data.time.len();
    let (mut body_position, mut body_rotation) = (Vec::with_capacity(3 * n), Vec::with_capacity(4 * n));
    let mut link_position = Vec::with_capacity(n * LEGS * JOINTS * 3);
    let mut link_rotation = Vec::with_capacity(n * LEGS * JOINTS * 4);
    let mut link_end = Vec::with_capacity(n * LEGS * JOINTS * 3);
    let mut sole_points = Vec::with_capacity(n * LEGS * POINTS * 3);
    let mut body_corners = Vec::with_capacity(n * 8 * 3);
    // quaternions as (x, y, z, w), Rerun's order
    let quat = |q: &nalgebra::UnitQuaternion<f64>| [q.i, q.j, q.k, q.w];
    for (pose, q) in data.pose.iter().zip(&data.angles) {
        if !(pose.position().iter().all(|v| v.is_finite()) && q.iter().flatten().all(|v| v.is_finite())) {
            return Err(format!("{source}: a non-finite pose or joint angle"));
        }
        let f = frame(&g, pose, q);
        body_position.extend(f.body.translation.vector.iter());
        body_rotation.extend(quat(&f.body.rotation));
        body_corners.extend(f.body_corners.iter().flat_map(|c| c.iter().copied()));
        for leg in 0..LEGS {
            for j in 0..JOINTS {
                link_position.extend(f.links[leg][j].translation.vector.iter());
                link_rotation.extend(quat(&f.links[leg][j].rotation));
                link_end.extend(f.ends[leg][j].iter());
            }
            for p in &f.soles[leg] {
                sole_points.extend(p.iter());
            }
        }
    }
    let geometry = [g.l1, g.l2, g.l3, g.l4, g.lis, g.sole_half, hexapod_model::bodies::LINK_RADIUS];
    let shapes = link_shapes(&g);
    let shape_rotation: Vec<f64> = shapes.iter().flatten().flat_map(|(q, _)| quat(q)).collect();
    let shape_length: Vec<f64> = shapes.iter().flatten().map(|(_, l)| *l).collect();
    let arrays = [
        npz::Array { name: "time", shape: vec![n], data: &data.time },
        npz::Array { name: "body_position", shape: vec![n, 3], data: &body_position },
        npz::Array { name: "body_rotation", shape: vec![n, 4], data: &body_rotation },
        npz::Array { name: "link_position", shape: vec![n, LEGS, JOINTS, 3], data: &link_position },
        npz::Array { name: "link_rotation", shape: vec![n, LEGS, JOINTS, 4], data: &link_rotation },
        npz::Array { name: "link_end", shape: vec![n, LEGS, JOINTS, 3], data: &link_end },
        npz::Array { name: "sole_points", shape: vec![n, LEGS, POINTS, 3], data: &sole_points },
        npz::Array { name: "body_corners", shape: vec![n, 8, 3], data: &body_corners },
        npz::Array { name: "body_size", shape: vec![3], data: &BODY_SIZE },
        npz::Array { name: "link_shape_rotation", shape: vec![LEGS, JOINTS, 4], data: &shape_rotation },
        npz::Array { name: "link_length", shape: vec![LEGS, JOINTS], data: &shape_length },
        // l1, l2, l3, l4, lis, sole_half, link radius (m)
        npz::Array { name: "geometry", shape: vec![geometry.len()], data: &geometry },
    ];
    let file = std::fs::File::create(&cli.out).map_err(|e| format!("cannot write {}: {e}", cli.out.display()))?;
    npz::write(std::io::BufWriter::new(file), &arrays).map_err(|e| format!("{}: {e}", cli.out.display()))
}

fn main() {
    if let Err(e) = run(Cli::parse()) {
        eprintln!("hexapod-scene: {e}");
        std::process::exit(1);
    }
}
