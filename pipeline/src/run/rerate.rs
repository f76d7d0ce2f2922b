//! Rating again: a plan that differs from another only in its rating (a sensitivity point of
//! the material's strength, the oil or the roughness) takes that plan's simulated stresses and
//! counted cycles case by case, and only its `damage` stage runs; one that differs besides in
//! what sets the stresses from the simulation (an accuracy grade) has its stages run on that
//! plan's simulation ([`shared`]). Its tables are those a run of its own would write; its
//! timings show no simulation.

use super::chain::{rate_mode, ModeOutcome, StageTimer, Timed};
use super::outputs::write_spectra;
use super::results::summary_row;
use super::{mode_file, stress_peaks_mpa, CaseRef, CaseTarget, ModeResult, RunError};
use crate::plan::Plan;
use ptolife_load_spectra::load_spectrum::LoadSpectra;
use ptolife_stages::fatigue::tooth_rainflow::ToothCycles;
use std::collections::HashMap;

/// Whether `plan`'s cases can be those of `source` rated again. The caller has checked that
/// the two complete files differ only in the rating's sections (`study::RATING_ONLY`), none of
/// which reaches the stresses or the cycles; what that leaves to check is the run's shape: both
/// run the same modes and realizations over the same settings, `source` counts the cycles and
/// keeps them as `plan` would, and `plan` writes nothing besides its tables and spectra (no
/// report, signals, cycles or recording).
pub(crate) fn rates_alike(plan: &Plan, source: &Plan) -> bool {
    let ids = |p: &Plan| {
        p.modes
            .iter()
            .map(|m| m.mode.id.clone())
            .collect::<Vec<_>>()
    };
    source.stages.rainflow
        && plan.stages.rainflow
        && !plan.stages.report
        && plan.recording.is_none()
        && plan.signals.decimation().is_none()
        && !plan.cycles_file
        && plan.cycles == source.cycles
        && plan.realizations == source.realizations
        && plan.settings == source.settings
        && ids(plan) == ids(source)
}

/// `result` of `case` with the same mode and realization of every plan rated on it
/// ([`CaseTarget::dependents`]), rated on its stresses, which it then lets go: a study holds no
/// more cycles at a time than its running cases.
pub(super) fn rate_dependents(
    targets: &[CaseTarget],
    case: CaseRef,
    mut result: ModeResult,
) -> Result<ModeResult, RunError> {
    if let Some(stresses) = result.stresses.take() {
        for &plan in &targets[case.plan].dependents {
            let of = CaseRef { plan, ..case };
            result
                .dependents
                .push((plan, rerated(&targets[plan], of, &stresses)?));
        }
    }
    Ok(result)
}

/// Every case's result in the order of `cases`: the simulated ones from `simulated`, each
/// rated plan's ([`super::run_all_from`]'s `rated_from`) from its source case's dependents;
/// the first failed case's error, in case order, if one failed.
pub(super) fn complete(
    cases: &[CaseRef],
    simulated: impl Iterator<Item = (CaseRef, Result<ModeResult, RunError>)>,
) -> Result<Vec<ModeResult>, RunError> {
    let mut done: HashMap<CaseRef, ModeResult> = HashMap::new();
    for (case, result) in simulated {
        let mut result = result?;
        for (plan, rated) in std::mem::take(&mut result.dependents) {
            done.insert(CaseRef { plan, ..case }, rated);
        }
        done.insert(case, result);
    }
    Ok(cases
        .iter()
        .map(|case| done.remove(case).expect("every case simulated or rated"))
        .collect())
}

/// `case` of `target`'s plan from the stresses and cycles of the same mode and realization of
/// its source: the damage on the plan's own curves, the summary row, and in realization 0 the
/// spectra, whose worst teeth are the plan's.
fn rerated(
    target: &CaseTarget,
    case: CaseRef,
    source: &ModeOutcome,
) -> Result<ModeResult, RunError> {
    let plan = target.plan;
    let planned = &plan.modes[case.mode];
    let mut timer = StageTimer::default();
    let damage = match (&source.cycles, plan.stages.damage) {
        (Some(cycles), true) => timer.time(Timed::Damage, || rate_mode(plan, planned, cycles)),
        _ => Vec::new(),
    };
    let outcome = ModeOutcome {
        pairs: source.pairs.clone(),
        mesh: source.mesh.clone(),
        spectra: None,
        stress_peaks_pa: source.stress_peaks_pa.clone(),
        cycles: None,
        damage,
        output_samples: source.output_samples,
        timer,
        dependents: Vec::new(),
    };
    finished(
        target,
        case,
        &outcome,
        source.cycles.as_ref(),
        source.spectra.as_ref(),
    )
}

/// `case` of `target`'s plan from its stages' `outcome` on its source case's simulation
/// ([`ModeChain::with_dependents`](super::ModeChain::with_dependents)): a plan whose complete
/// file differs from the source's only in what sets the stresses from the simulation (an
/// accuracy grade, a shaft, a load factor) and in the rating.
pub(super) fn shared(
    target: &CaseTarget,
    case: CaseRef,
    outcome: &ModeOutcome,
) -> Result<ModeResult, RunError> {
    finished(
        target,
        case,
        outcome,
        outcome.cycles.as_ref(),
        outcome.spectra.as_ref(),
    )
}

/// The result of a case of `target`'s plan whose stages found `outcome`, over the counted
/// `cycles`: in realization 0 its `spectra` written, with the worst teeth of its damage.
fn finished(
    target: &CaseTarget,
    case: CaseRef,
    outcome: &ModeOutcome,
    cycles: Option<&ToothCycles>,
    spectra: Option<&LoadSpectra>,
) -> Result<ModeResult, RunError> {
    let plan = target.plan;
    let planned = &plan.modes[case.mode];
    if let (Some(spectra), 0) = (spectra, case.realization) {
        write_spectra(
            cycles,
            &outcome.damage,
            spectra,
            &outcome.pairs[0].force(),
            &planned.histories.histories,
            1.0 / plan.settings.sample_rate_hz,
            &target.dir.join(mode_file("spectra", &planned.mode.id)),
        )?;
    }
    Ok(ModeResult {
        row: summary_row(plan, planned, outcome),
        timings: outcome.timer.timings().clone(),
        stress_peaks_mpa: stress_peaks_mpa(outcome),
        damage: outcome.damage.clone(),
        traces: None,
        torque_from_to: None,
        tooth_from_to: Vec::new(),
        stresses: None,
        dependents: Vec::new(),
    })
}
