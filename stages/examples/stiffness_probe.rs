use ptolife_stages::gear::*;
use ptolife_stages::mesh_stiffness::*;
fn main() {
    let a = 20f64.to_radians();
    let pair = GearPair { pinion: GearGeometry::standard(22, 6e-3, 28e-3, a, 25e-3), wheel: GearGeometry::standard(41, 6e-3, 28e-3, a, 35e-3) };
    let m = GearMaterial::default();
    let mesh = MeshStiffness::new(&pair, &m);
    let t = mesh.tabulate(400);
    let min = t.iter().map(|x| x.1).fold(f64::MAX, f64::min);
    let max = t.iter().map(|x| x.1).fold(0.0, f64::max);
    println!("eps {} min {min:e} mean {:e} max {max:e} iso c' {:e} cga {:e}", mesh.contact_ratio(), mesh.mean_n_per_m(), iso6336_single_stiffness_n_per_m(&pair), iso6336_mesh_stiffness_n_per_m(&pair));
    let p = ToothModel::new(pair.pinion.clone(), m);
    let w = ToothModel::new(pair.wheel.clone(), m);
    let sp = pair.pitch_point_m();
    println!("pinion at pitch {:?}", p.compliance_at(pair.pinion_contact_radius_m(sp)));
    println!("wheel at pitch {:?}", w.compliance_at(pair.wheel_contact_radius_m(sp)));
    println!("pair at pitch {:e}", mesh.pair_stiffness_n_per_m(sp));
    println!("hertz {:e}", 1.0/hertz_compliance_m_per_n(&m, 28e-3));
    println!("phases {:?}", mesh.discontinuity_phases());
    let pair13 = GearPair { pinion: GearGeometry::standard(18, 4.5e-3, 28e-3, a, 25e-3), wheel: GearGeometry::standard(66, 4.5e-3, 28e-3, a, 35e-3) };
    let mesh13 = MeshStiffness::new(&pair13, &m);
    println!("13: eps {} mean {:e} iso {:e}", mesh13.contact_ratio(), mesh13.mean_n_per_m(), iso6336_mesh_stiffness_n_per_m(&pair13));
}
