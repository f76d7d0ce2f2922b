use ptolife_load_spectra::*;
use ptolife_stages::model::DrivelineModel;
use ptolife_stages::shao2022::Shao2022Parameters;
use ptolife_stages::simulate::*;
use std::sync::Arc;
fn stats(x: &[f64]) -> (f64, f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let s = (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / n).sqrt();
    let mx = x.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    (m, s, mx)
}
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let reduced = args.get(1).map(|s| s == "reduced").unwrap_or(false);
    let spp: u32 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(10);
    let pulses = args.get(3).map(|s| s == "pulses").unwrap_or(false);
    let p = Shao2022Parameters::default();
    let d = if reduced { p.reduced() } else { p.full(GearPosition::Pto1000) };
    let ratio = d.transmission_ratio().unwrap();
    let model = Arc::new(DrivelineModel::new(d).unwrap());
    let mode = table5().into_iter().find(|m| m.id == "pto1000-g06").unwrap();
    let te = mode.engine_torque_nm(ratio);
    let exc = DriveExcitation::new(if pulses { EngineTorque::diesel_6cyl(te) } else { EngineTorque::constant(te) }, LoadTorque::Constant { torque_nm: mode.pto_torque_nm }).unwrap();
    let settings = SimulationSettings { duration_s: std::env::var("DUR").map(|s| s.parse().unwrap()).unwrap_or(2.0), steps_per_sample: spp, ..Default::default() };
    let t0 = std::time::Instant::now();
    let mut sim = Simulator::new("pto1000-g06", model, exc, Governor::default(), mode.engine_speed_rad_per_s(ratio), settings).unwrap();
    let mut all = sim.next_block(usize::MAX).unwrap().unwrap();
    while let Some(b) = sim.next_block(6000).unwrap() { all.append(&b); }
    println!("elapsed {:?} for {} samples", t0.elapsed(), all.len());
    for name in ["mesh2-4.force_n", "gear2.accel_lateral_g", "gear2.accel_vertical_g", "gear4.accel_lateral_g", "gear4.accel_vertical_g", "mesh2-4.friction_n", "mesh1-3.force_n", "load.speed_rad_per_s", "engine_torque_nm"] {
        if let Some(c) = all.column(name) { let (m, s, mx) = stats(c); println!("{name:28} mean {m:12.4} std {s:10.4} maxabs {mx:10.4}"); }
    }
    if let Ok(path) = std::env::var("DUMP") {
        let a = all.column("gear2.accel_lateral_g").unwrap();
        let f = all.column("mesh2-4.force_n").unwrap();
        let th = all.column("gear2.angle_rad").unwrap();
        let out: String = (0..a.len()).map(|i| format!("{} {} {} {}\n", all.time_s[i], a[i], f[i], th[i])).collect();
        std::fs::write(path, out).unwrap();
    }
    println!("te {te} te/rb2 {}", te / (0.066 * 20f64.to_radians().cos()));
}
#[allow(dead_code)]
fn unused() {}
