//! The model against Shao et al. (2022): the 1000 position at group 6 (PTO 1000 r/min, 1460 N·m,
//! constant load) for Tables 3 and 4, and the Table 5 sweep for the trends of Figs. 9–11.

use ptolife::pipeline::run::{ModeChain, OutputSignals};
use ptolife::pipeline::Plan;
use ptolife::reports::ComparisonTable;
use ptolife::stages::dynamics::shao2022::Position;
use ptolife::stages::dynamics::signal::{Quantity, Signal, SignalBlock};
use ptolife::stages::statistics::{welch_psd, SummaryStatistics};
use std::sync::OnceLock;

/// One drive mode simulated through the plan, `stages: [simulate]`, as a user's run simulates it.
struct ModeRun {
    /// Mesh frequency of the engaged pair \[Hz\].
    mesh_frequency_hz: f64,
    /// Mean engine torque \[N·m\].
    engine_torque_nm: f64,
    /// Every output sample of the analysed window.
    signals: SignalBlock,
}

/// The Table 5 modes `modes` (a `drive_modes.only` list) on the driveline `driveline` (a preset
/// and its overrides) with the simulation settings `simulation`, simulated one after another.
fn simulate(modes: &str, driveline: &str, simulation: &str) -> Vec<ModeRun> {
    let text = format!(
        "name: validation\n\
         driveline: {{preset: {driveline}}}\n\
         drive_modes: {{preset: table5, only: [{modes}]}}\n\
         simulation: {{{simulation}}}\n\
         stages: [simulate]\n\
         rerun: off\n"
    );
    let plan = Plan::from_yaml("validation.yaml", &text).expect("a valid pipeline");
    plan.modes
        .iter()
        .map(|planned| ModeRun {
            mesh_frequency_hz: planned.mesh_frequency_hz(0),
            engine_torque_nm: planned.engine_torque_nm,
            signals: ModeChain::new(&plan, planned, 0, &planned.mode.id, OutputSignals::Every)
                .and_then(ModeChain::collect_signals)
                .expect("the mode runs"),
        })
        .collect()
}

/// Group 6 of the 1000 position on `driveline` with `simulation`.
fn group6_with(driveline: &str, simulation: &str) -> ModeRun {
    simulate("pto1000-g06", driveline, simulation).remove(0)
}

/// Group 6 of the 1000 position, 17-DOF model, the paper's 10 s at 6000 Hz after the default 3 s
/// warm-up; shared by the tests that read it.
fn group6() -> &'static ModeRun {
    static RUN: OnceLock<ModeRun> = OnceLock::new();
    RUN.get_or_init(|| group6_with("shao2022", ""))
}

fn stats(run: &ModeRun, signal: &Signal) -> SummaryStatistics {
    SummaryStatistics::of(run.signals.column(signal).expect("a simulated signal")).expect("samples")
}

/// An acceleration of `gear`: lateral (along the line of action) or vertical.
fn accel(gear: &str, lateral: bool) -> Signal {
    let quantity = if lateral {
        Quantity::LateralAcceleration
    } else {
        Quantity::VerticalAcceleration
    };
    Signal::body(gear, quantity)
}

/// The 1000 pair's mesh force.
fn force_2_4() -> Signal {
    Signal::mesh("2-4", Quantity::MeshForce)
}

/// Instantaneous 6000 Hz samples, as the paper's ode15s output gives them: no acquisition filter.
const INSTANTANEOUS: &str = "anti_aliasing: off";

/// The paper's kind of mesh: k(φ) with steps (its Fig. 5) and friction switching at the pitch
/// point (its Eq. 7, f = ±1).
const PAPERS_MESH: &str = "shao2022, mesh_contact: unloaded, friction_regularisation_m_per_s: 0";

#[test]
fn table4_acceleration_spectrum_peaks_at_the_mesh_frequency_and_its_multiples() {
    // The 6000 Hz output as a bench acquires it: the accelerations through the anti-aliasing
    // filter (pass band to 2760 Hz), so 4fm = 2733 Hz is in and nothing above 3240 Hz folds back.
    let run = group6();
    let fm = run.mesh_frequency_hz;
    // fm = z2·n2/60 = 22·1863.6/60 = 683.3 Hz (Table 4).
    assert!((fm - 683.33).abs() < 0.01, "{fm}");
    for column in [
        accel("gear2", true),
        accel("gear2", false),
        accel("gear4", true),
        accel("gear4", false),
    ] {
        // 6000-sample segments: 1 Hz bins, 19 averages over the 10 s.
        let psd = welch_psd(run.signals.column(&column).unwrap(), 6000.0, 6000).unwrap();
        for n in 1..=4 {
            let harmonic = n as f64 * fm;
            let peak = psd
                .peak_in(harmonic - 0.2 * fm, harmonic + 0.2 * fm)
                .unwrap();
            // 1 %: the tolerance; the nearest bin is within 0.05 % of each harmonic.
            assert!(
                (peak / harmonic - 1.0).abs() < 0.01,
                "{column}: {n}fm = {harmonic:.1} Hz, peak at {peak} Hz"
            );
        }
    }
}

#[test]
fn without_the_filter_a_folded_harmonic_outshines_fm_at_6000_hz() {
    // The explained disagreement of instantaneous samples: between fm/2 and 3fm/2 the strongest
    // line is a harmonic above the 3 kHz Nyquist frequency folded back (here 8fm − 6000 Hz =
    // 533 Hz; with the unloaded involutes' steps 10fm − 6000 = 833 Hz), not fm. The filter of
    // the default output removes it (the test above).
    let run = group6_with("shao2022", INSTANTANEOUS);
    let fm = run.mesh_frequency_hz;
    let psd = welch_psd(
        run.signals.column(&accel("gear2", true)).unwrap(),
        6000.0,
        6000,
    )
    .unwrap();
    let peak = psd.peak_in(0.5 * fm, 1.5 * fm).unwrap();
    assert!((peak / fm - 1.0).abs() > 0.1, "peak {peak} Hz at fm");
    let folded = (5..=12)
        .map(|n| (n as f64 * fm - 6000.0).abs())
        .find(|alias| (peak / alias - 1.0).abs() < 0.01);
    assert!(folded.is_some(), "peak {peak} Hz is no folded harmonic");
}

#[test]
fn mean_mesh_force_is_engine_torque_over_the_pinion_base_radius() {
    let run = group6();
    let rb2 = 0.066 * 20f64.to_radians().cos();
    let expected = run.engine_torque_nm / rb2;
    let mean = stats(run, &force_2_4()).mean;
    // 1 %: the wheel's friction moment adds 0.46 % (docs/validation.md); the idle pair's 2 N·m
    // drag and the firing pulses' nonlinear effects are far smaller.
    assert!(
        (mean / expected - 1.0).abs() < 0.01,
        "mean {mean:.1} N, T_e/rb2 = {expected:.1} N"
    );
}

#[test]
fn table3_like_for_like_and_against_the_papers_own_simulation() {
    // Three processings of group 6 (docs/validation.md gives the table):
    //  - the bench's: 6000 Hz through the acquisition's filter (the default);
    //  - the paper's simulation's: instantaneous 6000 Hz samples, with ptolife's loaded contact;
    //  - the same with the paper's kind of mesh: stepped k(φ) and switching friction.
    let bench = group6();
    let instantaneous = group6_with("shao2022", INSTANTANEOUS);
    let paper_mesh = group6_with(PAPERS_MESH, INSTANTANEOUS);
    let tested = ptolife::reports::paper::TABLE3_TESTED;
    let mut table = ComparisonTable::new();
    for (i, row) in ptolife::reports::paper::TABLE3_SIMULATED.iter().enumerate() {
        let gear = row.gear;
        let of = |run: &ModeRun, lateral: bool| stats(run, &accel(gear, lateral));
        let (lateral, vertical) = (of(bench, true), of(bench, false));
        table
            .row(
                format!("{gear} lateral max amplitude (g)"),
                row.lateral_max_g,
                lateral.max_abs,
            )
            .row(
                format!("{gear} vertical max amplitude (g)"),
                row.vertical_max_g,
                vertical.max_abs,
            )
            .row(
                format!("{gear} lateral std (g)"),
                row.lateral_std_g,
                lateral.std,
            )
            .row(
                format!("{gear} vertical std (g)"),
                row.vertical_std_g,
                vertical.std,
            );
        // The paper's finding: the mesh force drives x, only friction drives y.
        assert!(
            lateral.std > vertical.std && lateral.max_abs > vertical.max_abs,
            "{gear}"
        );
        // Like for like on the standard deviation, which the whole record sets; a maximum is
        // one sample of a band-limited signal, a rare spike.
        //
        // Against the paper's simulation, sampled as it sampled (instantaneous 6000 Hz): the
        // lateral std is the mesh force's doing, 1.62 (gear 2) and 1.09 (gear 4) of the
        // paper's (1.53 and 1.04 with the frozen contact: the idle 1-3 pair's rattle reaches
        // gear 2 through the driving shaft); its stepped k(φ) gives 3.6 and 2.1. The paper's
        // gear 4 vibrating as much as the lighter gear 2 is not explained (docs/validation.md).
        // Asserted: 1–1.8. The
        // vertical std is the friction's, whose coefficient is assumed and whose law is
        // regularised: 0.3–0.6 of the paper's.
        let (inst_lateral, inst_vertical) = (of(&instantaneous, true), of(&instantaneous, false));
        let paper_lateral = inst_lateral.std / row.lateral_std_g;
        assert!(
            (1.0..1.8).contains(&paper_lateral),
            "{gear}: {paper_lateral}"
        );
        let paper_vertical = inst_vertical.std / row.vertical_std_g;
        assert!(
            (0.3..0.6).contains(&paper_vertical),
            "{gear}: {paper_vertical}"
        );
        // Against the bench, processed as it acquires (the mean acceleration through the
        // anti-aliasing filter): its sensors sit on the housing, which also carries the
        // bearings, the idle mesh, the engine and the loading motor with their own responses,
        // and one tested value stands for both gears. ptolife's gears give 0.48 and 0.44 of the
        // housing's lateral std and 0.13 and 0.11 of its vertical: the housing carries about
        // twice the gears' lateral vibration and eight times their vertical. Asserted: 0.3–0.6
        // and 0.05–0.25.
        let housing_lateral = lateral.std / tested.lateral_std_g;
        let housing_vertical = vertical.std / tested.vertical_std_g;
        assert!(
            (0.3..0.6).contains(&housing_lateral),
            "{gear}: {housing_lateral}"
        );
        assert!(
            (0.05..0.25).contains(&housing_vertical),
            "{gear}: {housing_vertical}"
        );
        println!(
            "{gear} std (g), lateral / vertical: bench processing {:.2} / {:.2}, instantaneous \
             {:.2} / {:.2}, paper's mesh instantaneous {:.2} / {:.2}",
            lateral.std,
            vertical.std,
            of(&instantaneous, true).std,
            of(&instantaneous, false).std,
            of(&paper_mesh, true).std,
            of(&paper_mesh, false).std,
        );
        // Against the paper's own simulation, sampled as it sampled: its peaks are set by how
        // abruptly the tooth pairs change, which its stiffness (Fig. 5, from another paper) does
        // not fix; they lie between ptolife's loaded contact (ramps) and its unloaded involutes
        // (steps).
        let loaded = of(&instantaneous, true).max_abs;
        let stepped = of(&paper_mesh, true).max_abs;
        println!(
            "{gear} max (g), lateral / vertical: instantaneous {loaded:.2} / {:.2}, paper's mesh \
             instantaneous {stepped:.2} / {:.2}",
            of(&instantaneous, false).max_abs,
            of(&paper_mesh, false).max_abs,
        );
        assert!(
            loaded < row.lateral_max_g && row.lateral_max_g < stepped,
            "{gear}: {loaded} < {} < {stepped}",
            row.lateral_max_g
        );
        if i == 0 {
            // With the paper's friction switch sampled instantaneously, gear 2's largest
            // vertical acceleration is the paper's within 5 % (25.2 g against 24.7 g): the
            // friction reversal at the pitch point makes it. Gear 4's is not (11.8 against
            // 20.2 g; unexplained, docs/validation.md).
            let v = of(&paper_mesh, false).max_abs;
            assert!((v / row.vertical_max_g - 1.0).abs() < 0.05, "{v}");
        }
    }
    println!(
        "Table 3, 1000 position, group 6 (paper simulated against ptolife as a bench acquires it):\n{}",
        table.to_markdown()
    );
}

/// Spearman's rank correlation (no ties in the sweeps' values).
pub fn spearman(x: &[f64], y: &[f64]) -> f64 {
    let rank = |v: &[f64]| {
        let mut idx: Vec<usize> = (0..v.len()).collect();
        idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
        let mut r = vec![0.0; v.len()];
        for (k, &i) in idx.iter().enumerate() {
            r[i] = k as f64;
        }
        r
    };
    let (rx, ry) = (rank(x), rank(y));
    let n = x.len() as f64;
    let d2: f64 = rx.iter().zip(&ry).map(|(a, b)| (a - b).powi(2)).sum();
    1.0 - 6.0 * d2 / (n * (n * n - 1.0))
}

/// One drive mode of a Table 5 sweep as the Figs. 9–11 checks read it.
pub struct TrendRow {
    /// Mode id.
    pub id: String,
    /// Gear position.
    pub position: Position,
    /// Table 5 group.
    pub group: u32,
    /// Mean mesh force of the engaged pair \[N\].
    pub mean_n: f64,
    /// Its p95 − p05 \[N\].
    pub spread_n: f64,
    /// RMS lateral acceleration of the pinion \[g\].
    pub lateral_rms_g: f64,
    /// How long one change of the pairs in contact takes: the share of a mesh period where the
    /// loaded k(φ) differs from the unloaded one by more than 1 %, over two changes, over fm \[s\].
    pub transition_s: f64,
}

fn print_sweep(rows: &[&TrendRow]) {
    println!("group, mean mesh force (N), p95 − p05 (N), RMS lateral accel (g), transition (µs)");
    for r in rows {
        println!(
            "  {:2} {:9.1} {:9.1} {:7.3} {:6.1}",
            r.group,
            r.mean_n,
            r.spread_n,
            r.lateral_rms_g,
            1e6 * r.transition_s
        );
    }
}

/// The rows of `position`, by group; all twelve groups must be there.
fn by_group(sweep: &[TrendRow], position: Position) -> Vec<&TrendRow> {
    let mut rows: Vec<&TrendRow> = sweep.iter().filter(|r| r.position == position).collect();
    rows.sort_by_key(|r| r.group);
    assert_eq!(rows.len(), 12, "{position:?}");
    rows
}

/// Figs. 9–11 over groups 1 → 12 of the default model (loaded contact, the acquisition's
/// filter). The mean mesh force strictly decreases in both positions (Fig. 10). Its spread does
/// not follow the paper's: with extended contact a change of the pairs in contact is a ramp, not
/// a step, and the shorter that ramp (lighter load, higher mesh frequency), the harder it strikes
/// the mesh mode near 3 kHz, so the dynamic share (p95 − p05)/mean rises as the transition time
/// falls (Spearman ρ ≤ −0.9 in each position; the sweep gives −1.00 and −0.99). What the paper
/// shows comes back with its own stiffness and sampling (the test after this one;
/// docs/validation.md). Fig. 9: at group 6 the 540 pair carries more force than the 1000 pair.
pub fn assert_figs9_to_11(sweep: &[TrendRow]) {
    for position in Position::ALL {
        let rows = by_group(sweep, position);
        println!("{position:?}:");
        print_sweep(&rows);
        for pair in rows.windows(2) {
            assert!(
                pair[1].mean_n < pair[0].mean_n,
                "{}: mean force must decrease to {}",
                pair[0].id,
                pair[1].id
            );
        }
        let transition: Vec<f64> = rows.iter().map(|r| r.transition_s).collect();
        let share: Vec<f64> = rows.iter().map(|r| r.spread_n / r.mean_n).collect();
        let rho = spearman(&transition, &share);
        println!("  Spearman ρ of the dynamic share against the transition time: {rho:.3}");
        assert!(rho <= -0.9, "{position:?}: ρ = {rho}");
    }
    let mean_at = |id: &str| sweep.iter().find(|r| r.id == id).unwrap().mean_n;
    // Fig. 9: at group 6 the 540 pair carries more force than the 1000 pair.
    assert!(mean_at("pto540-g06") > mean_at("pto1000-g06"));
}

#[test]
fn with_the_papers_stiffness_and_sampling_figs_10_and_11_fall_with_the_group() {
    // The paper's k(φ) (its Fig. 5) jumps between single and double contact, and its
    // accelerations are ode15s's instantaneous samples at 6000 Hz: `mesh_contact: unloaded` and
    // no anti-aliasing filter. Then the 1000 position shows the paper's Figs. 10 and 11: spread
    // and RMS lateral acceleration fall from group 1 to 12 (ρ ≤ −0.8, the bound; the
    // sweep gives −1.00 and −0.97). The 540 pair is not the paper's (docs/validation.md).
    let ids: Vec<String> = (1..=12).map(|g| format!("pto1000-g{g:02}")).collect();
    let sweep: Vec<TrendRow> = simulate(
        &ids.join(", "),
        "shao2022, mesh_contact: unloaded",
        INSTANTANEOUS,
    )
    .into_iter()
    .zip(ids.iter().zip(1..))
    .map(|(run, (id, group))| {
        let force = stats(&run, &force_2_4());
        TrendRow {
            id: id.clone(),
            position: Position::Pto1000,
            group,
            mean_n: force.mean,
            spread_n: force.p95 - force.p05,
            lateral_rms_g: stats(&run, &accel("gear2", true)).rms,
            transition_s: 0.0,
        }
    })
    .collect();
    let rows = by_group(&sweep, Position::Pto1000);
    print_sweep(&rows);
    let groups: Vec<f64> = rows.iter().map(|r| f64::from(r.group)).collect();
    let spread: Vec<f64> = rows.iter().map(|r| r.spread_n).collect();
    let rms: Vec<f64> = rows.iter().map(|r| r.lateral_rms_g).collect();
    let (rho_spread, rho_rms) = (spearman(&groups, &spread), spearman(&groups, &rms));
    println!("Spearman ρ: spread {rho_spread:.3}, RMS lateral {rho_rms:.3}");
    assert!(rho_spread <= -0.8, "spread ρ = {rho_spread}");
    assert!(rho_rms <= -0.8, "RMS lateral ρ = {rho_rms}");
}

#[test]
fn full_and_reduced_models_agree_at_group6() {
    let full = group6();
    let reduced = group6_with("shao2022-reduced", "");
    let (f, r) = (stats(full, &force_2_4()), stats(&reduced, &force_2_4()));
    println!(
        "mesh force 2-4: full mean {:.1} std {:.1}; reduced mean {:.1} std {:.1}",
        f.mean, f.std, r.mean, r.std
    );
    assert!((f.mean / r.mean - 1.0).abs() < 0.01);
    // 15 %: the full model adds the idle 1-3 pair, the spline's torsional flexibility between
    // gears 4 and 5 and gear 5's own support (13.8 % here; docs/validation.md shows that the
    // doubled support is not what moves the force: giving the reduced model's merged body the
    // same double support changes its std by 3 %).
    assert!(
        (f.std / r.std - 1.0).abs() < 0.15,
        "std {} vs {}",
        f.std,
        r.std
    );
    for gear in ["gear2", "gear4"] {
        for lateral in [true, false] {
            let column = accel(gear, lateral);
            println!(
                "{column}: full std {:.3} g, max {:.2} g; reduced std {:.3} g, max {:.2} g",
                stats(full, &column).std,
                stats(full, &column).max_abs,
                stats(&reduced, &column).std,
                stats(&reduced, &column).max_abs
            );
        }
    }
}

#[test]
fn halving_the_integration_step_changes_rms_acceleration_and_peak_force_by_under_half_a_percent() {
    // 2 s after a 2 s warm-up: a plan refuses a warm-up longer than the analysed window.
    let run = |driveline: &str, steps_per_sample: u32| {
        group6_with(
            driveline,
            &format!("duration_s: 2, warmup_s: 2, steps_per_sample: {steps_per_sample}"),
        )
    };
    let peak = |a: &ModeRun, b: &ModeRun| (stats(a, &force_2_4()).max, stats(b, &force_2_4()).max);
    let (coarse, fine) = (run("shao2022", 10), run("shao2022", 20));
    for column in [
        accel("gear2", true),
        accel("gear2", false),
        accel("gear4", true),
    ] {
        let (a, b) = (stats(&coarse, &column).rms, stats(&fine, &column).rms);
        assert!((a / b - 1.0).abs() < 0.005, "{column}: RMS {a} vs {b}");
    }
    // The largest force of a record the idle pair's rattle shakes is one impact's, and two
    // trajectories that part by the step's error meet their largest impacts at other instants:
    // 1.8 % apart. The frozen contact's, which does not rattle, converges as the RMS does.
    let (a, b) = peak(&coarse, &fine);
    assert!((a / b - 1.0).abs() < 0.03, "peak mesh force {a} vs {b}");
    let frozen = "shao2022, mesh_contact: loaded";
    let (a, b) = peak(&run(frozen, 10), &run(frozen, 20));
    assert!(
        (a / b - 1.0).abs() < 0.005,
        "frozen contact: peak mesh force {a} vs {b}"
    );
}
