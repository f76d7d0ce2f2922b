//! The reference of every table ptolife writes: each file, what a row is, and each column with
//! its unit, the stage that writes it and what it means. `docs/results.md` holds
//! [`reference_markdown`] between two markers; the end-to-end tests hold that page to this module
//! and this module to the files a run writes ([`undocumented`]).
//!
//! A column's name may stand for several: `{a,b}` is either word, `<x>` any one part of a name
//! (no `.`), so `accel_{lateral,vertical}_rms_g_{pinion,wheel}` names four columns and
//! `<gear>.accel_lateral_g` one per gear.

/// One column, or a family of them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ColumnDoc {
    /// The name, with `{a,b}` and `<x>` as above.
    pub name: &'static str,
    /// Its unit, empty for text, counts and ratios.
    pub unit: &'static str,
    /// The stage (or command) whose run writes it.
    pub stage: &'static str,
    /// What it is.
    pub meaning: &'static str,
}

/// One table: the files that hold it and its columns, in order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TableDoc {
    /// The files, as a run's folder holds them.
    pub files: &'static str,
    /// What a row is.
    pub row: &'static str,
    /// Its columns.
    pub columns: &'static [ColumnDoc],
}

const fn column(
    name: &'static str,
    unit: &'static str,
    stage: &'static str,
    meaning: &'static str,
) -> ColumnDoc {
    ColumnDoc {
        name,
        unit,
        stage,
        meaning,
    }
}

/// Every table, in the order `docs/results.md` lists them.
pub const TABLES: &[TableDoc] = &[
    TableDoc {
        files: "summary.parquet, summary.csv",
        row: "one drive mode, in the plan's order (realization 0 of a random load)",
        columns: &[
            column("mode_id", "", "simulate", "`pto540-g01` … `pto1000-g12`, or the pipeline's own ids"),
            column("gear_position", "", "simulate", "the id of the driveline's gear position the mode runs in (`shao2022`: `pto540`, power through pair 1-3, or `pto1000`, pair 2-4)"),
            column("group", "", "simulate", "the paper's Table 5 group; empty for a mode not from Table 5"),
            column("pto_speed_rpm", "r/min", "simulate", "the PTO shaft's speed (a measured load's mean)"),
            column("pto_torque_nm", "N·m", "simulate", "the PTO shaft's torque (a measured load's mean)"),
            column("engine_speed_rpm", "r/min", "simulate", "the engine's speed: the PTO's times the engaged ratio (66/18 or 41/22)"),
            column("engine_torque_nm", "N·m", "simulate", "the engine's mean torque: the PTO's over the ratio"),
            column("engine_above_rated_speed", "", "simulate", "whether the engine runs above `engine_rated_speed_rpm` (2200): Table 5's 1000 position, groups 8–12"),
            column("loaded_meshes", "", "simulate", "the ids of the meshes that carry the power in this mode, from the engine to the load, separated by spaces: `1-3` or `2-4`; two for an idler or a two-stage train"),
            column("mesh_frequency_hz_<mesh>", "Hz", "simulate", "fm = z_pinion · n_pinion / 60 of each mesh any mode loads (`mesh_frequency_hz_2-4`); empty in a mode that does not load it"),
            column("mesh_force_nominal_n_<mesh>", "N", "simulate", "each loaded mesh's nominal force along the line of action: the mode's pinion torque over its base radius"),
            column("kv_iso_<mesh>", "", "simulate", "ISO 6336-1:2006 method B's dynamic factor KV at the mode's speed and load: the pair's reduced mass on its mesh stiffness cγα, excited by the accuracy grade's deviations (not applied: the dynamics are simulated)"),
            column("static_te_{pp,h1,h2,h3}_um_<mesh>", "µm", "simulate", "each loaded mesh's static transmission error under the mode's mean torques (the teeth's deflection F/k(φ) along the line of action; no micro-geometry): its peak-to-peak and the amplitudes of its 1st, 2nd and 3rd mesh harmonics, over one mesh period"),
            column("mesh_force_{mean,std,min,p05,p25,median,p75,p95,max}_n_<mesh>", "N", "mesh_force", "each loaded mesh's dynamic mesh force over the analysed window (the paper's Fig. 10 box plots); std divides by n; mean, std and extremes exact, percentiles from a streaming histogram"),
            column("mesh_force_percentile_bound_n_<mesh>", "N", "mesh_force", "the largest error of those percentiles: one bin of the histogram"),
            column("mesh_friction_loss_w_<mesh>", "W", "mesh_force", "the mean power the mesh's tooth friction dissipates: the sliding force's moments on the two gears and its work across the line of action"),
            column("mesh_efficiency_<mesh>", "", "mesh_force", "1 − that loss over the mean power the mesh force takes from the pinion, Fm·rb1·ω1"),
            column("kv_simulated_<mesh>", "", "mesh_force", "the simulated dynamic factor: the largest mesh force over the nominal one, beside kv_iso"),
            column("te_{pp,h1,h2,h3}_um_<mesh>", "µm", "mesh_force", "the dynamic transmission error rb1·θ1 − rb2·θ2 over the analysed window: its peak-to-peak, and the amplitudes of its mesh harmonics by order tracking on the pinion's angle (measured even above the output's Nyquist frequency)"),
            column("accel_{lateral,vertical}_{rms,std,max}_g_<gear>", "g", "mesh_force", "the acceleration of each gear the loaded meshes turn (g = 9.8 m/s²), lateral along the line of action of the gear's first mesh, as a bench acquires it (through the anti-aliasing filter); `max` the largest absolute value; `accel_lateral_rms_g_gear2` in the 1000 position is the paper's Fig. 11"),
            column("bending_stress_max_mpa_<gear>", "MPa", "tooth_stress", "the largest root stress of any tooth (its magnitude, for an idler's root bent both ways)"),
            column("contact_stress_max_mpa_<gear>", "MPa", "tooth_stress", "the largest flank contact stress of any tooth, on either flank"),
            column("{bending,contact}_damage_per_hour_<gear>", "1/h", "damage", "the worst tooth's Miner damage per operating hour in this mode (contact: of the worse flank)"),
            column("life_hours_<gear>", "h", "damage", "hours in this mode to damage 1: the gear's first failure, bending or pitting"),
            column("life_hours", "h", "damage", "the mode's: the shortest of its gears'"),
        ],
    },
    TableDoc {
        files: "damage.parquet, damage.csv",
        row: "one drive mode × stress history: each loaded gear's root, and each flank a loaded mesh works on",
        columns: &[
            column("mode_id", "", "damage", "the drive mode"),
            column("gear", "", "damage", "`gear1` … `gear4`"),
            column("flank", "", "damage", "the flank the stresses come from: `leading` (a driving gear's) or `trailing` (a driven gear's); `both` for an idler's root, bent one way in one mesh and the other way in the next"),
            column("failure_mode", "", "damage", "`bending` (tooth root) or `contact` (pitting)"),
            column("worst_tooth", "", "damage", "the tooth with the largest damage, 0 … z − 1; the columns below are its"),
            column("cycles", "", "damage", "rainflow cycles counted on it (half cycles count 0.5)"),
            column("max_range_mpa", "MPa", "damage", "its largest stress range"),
            column("damage", "", "damage", "its Miner damage over the analysed duration"),
            column("damage_per_hour", "1/h", "damage", "the same per operating hour"),
            column("life_hours", "h", "damage", "hours to damage 1: 1 / damage per hour"),
            column("safety_factor", "", "damage", "S on stress (ISO sense): every stress × S gives damage 1 at the required life; above 1 is safe; the smallest over the teeth; empty where no stress damages"),
            column("required_life_h", "h", "damage", "`fatigue.required_life_h`"),
            column("residue_policy", "", "damage", "what the rainflow residue counted as: `discard`, `half`, `full` or `repeated`"),
            column("residue_damage_share", "", "damage", "the residue's share of the damage"),
            column("below_knee_damage_share", "", "damage", "the share that stress ranges below the S-N curve's knee carry: what the Miner rule or the long-life line rates"),
            column("exceeds_static", "", "damage", "whether a range exceeded the curve's static strength"),
            column("failure_probability", "", "damage", "with `fatigue.scatter`, the probability of failure at the required life"),
            column("realizations", "", "damage", "the random load's realizations the next three columns are over (1 otherwise)"),
            column("damage_per_hour_{mean,p05,p95}", "1/h", "damage", "the damage per hour over the realizations: mean, 5 % and 95 % quantiles (with one, all equal `damage_per_hour`)"),
        ],
    },
    TableDoc {
        files: "rating.parquet, rating.csv",
        row: "one quantity of the ISO 6336 rating of one gear in one failure mode and drive mode, in the order a hand check retraces it: the stress side, the strength side, then `N_L`, `sigma_G_at_N_L` and `S_single`",
        columns: &[
            column("mode_id", "", "damage", "the drive mode"),
            column("gear", "", "damage", "the gear"),
            column("flank", "", "damage", "`leading`, `trailing`, or `both` for an idler's root (as `damage.csv`)"),
            column("failure_mode", "", "damage", "`bending` or `contact`"),
            column("symbol", "", "damage", "ISO 6336's symbol in ASCII: `YF`, `sigma_F0`, `KHbeta`, `ZL`, …"),
            column("value", "", "damage", "its value, in `unit`"),
            column("unit", "", "damage", "`1` for a factor, else `MPa`, `N`, `mm`, …"),
            column("meaning", "", "damage", "what it is and where it comes from, and whether it is taken as 1"),
        ],
    },
    TableDoc {
        files: "duty_cycle.parquet, duty_cycle.csv",
        row: "one gear's root, or one flank of a gear, the drive modes combined over `fatigue.duty_cycle`",
        columns: &[
            column("gear", "", "damage", "the gear"),
            column("flank", "", "damage", "a contact row's flank; a bending row's flanks over the modes (`both` where some mode loads both)"),
            column("failure_mode", "", "damage", "`bending` or `contact`"),
            column("loaded_hours", "h", "damage", "hours of the duty cycle in modes where the gear carries load"),
            column("duty_cycle_hours", "h", "damage", "all the duty cycle's hours"),
            column("damage", "", "damage", "Σ hours × damage per hour over the modes"),
            column("damage_per_hour", "1/h", "damage", "over all the duty cycle's hours"),
            column("life_hours", "h", "damage", "duty-cycle hours to damage 1"),
            column("safety_factor", "", "damage", "S on stress for damage 1 at the required life: the verdict"),
            column("failure_probability", "", "damage", "with `fatigue.scatter`, at the required life"),
        ],
    },
    TableDoc {
        files: "cycles/<mode_id>.parquet",
        row: "one rainflow cycle of one tooth (realization 0); with `outputs.cycles: binned`, one tooth's 0.1 MPa range bin",
        columns: &[
            column("signal", "", "rainflow", "`<gear>.bending` or `<gear>.contact`; `<gear>.leading_contact` and `<gear>.trailing_contact` for a gear whose two flanks the mode loads (an idler)"),
            column("tooth", "", "rainflow", "the tooth, from 0"),
            column("range_mpa", "MPa", "rainflow", "the cycle's range, peak to valley (not an amplitude); binned, the bin's centre"),
            column("mean_mpa", "MPa", "rainflow", "its mean stress; empty when binned"),
            column("count", "", "rainflow", "1 or 0.5 (a residue's half cycle); binned, the cycles in the bin"),
            column("{start,end}_sample", "", "rainflow", "the output samples at or before its two reversals; empty when binned"),
            column("from_residue", "", "rainflow", "whether it comes from the residue"),
            column("bin_width_mpa", "MPa", "rainflow", "0 for an exact cycle, 0.1 for a bin"),
        ],
    },
    TableDoc {
        files: "spectra/<mode_id>.parquet",
        row: "one bin of one load spectrum, long format: `time_at_level` of the PTO torque and of the engaged mesh force (bins 2 % of the mode's torque or nominal force wide), the PTO torque's `rainflow_from_to` matrix, and each gear's worst tooth's `cumulative_stress` spectrum (65 levels from 0 to its largest range)",
        columns: &[
            column("spectrum", "", "mesh_force", "`time_at_level`, `rainflow_from_to` or `cumulative_stress` (with `rainflow`)"),
            column("signal", "", "mesh_force", "`load_torque_nm`, `mesh<pair>.force_n`, or `<gear>.bending`, `<gear>.contact`"),
            column("tooth", "", "mesh_force", "the worst tooth, for `cumulative_stress`"),
            column("lower", "", "mesh_force", "the bin's lower edge in the signal's unit (N·m, N); for `cumulative_stress` the stress range level in MPa"),
            column("upper", "", "mesh_force", "the bin's upper edge (the next level)"),
            column("to_{lower,upper}", "N·m", "mesh_force", "for `rainflow_from_to`, the to-bin's edges"),
            column("value", "", "mesh_force", "the time spent in the bin (s), the cycles from bin to bin, or the cycles with at least that range"),
        ],
    },
    TableDoc {
        files: "mesh_stiffness.csv",
        row: "one point of one k(φ) curve: each pair's `unloaded` involutes, and each mode's `loaded` curve of its engaged pair (under instantaneous contact, the secant F/δ of its tooth pairs at the mode's static force), at 256 phases per mesh period",
        columns: &[
            column("pair", "", "simulate", "the pair, `1-3` or `2-4`"),
            column("curve", "", "simulate", "`unloaded` or `loaded`"),
            column("mode_id", "", "simulate", "the drive mode a loaded curve is for"),
            column("mesh_force_n", "N", "simulate", "the mesh force it is loaded by (0 unloaded)"),
            column("mesh_phase", "", "simulate", "φ over one mesh period, 0 where a tooth pair enters unloaded contact"),
            column("stiffness_n_per_m", "N/m", "simulate", "k(φ)"),
        ],
    },
    TableDoc {
        files: "modes.csv",
        row: "one natural mode of one gear position the run's drive modes use: the network linearised about rest, undamped, each mesh at the mean of its k(φ) under the static load of the position's heaviest mode; the rigid-body rotation left out; lowest first",
        columns: &[
            column("network", "", "simulate", "`file` for the file's driveline, else the preset a drive mode names in its `driveline`"),
            column("gear_position", "", "simulate", "the gear position's id"),
            column("stiffness_of_mode", "", "simulate", "the drive mode whose static load sets the loaded mesh's stiffness: the position's mode of the largest PTO torque"),
            column("mode", "", "simulate", "the mode's number in the position, from 1"),
            column("frequency_hz", "Hz", "simulate", "its natural frequency"),
            column("coordinate_1", "", "simulate", "the coordinate holding the largest share of the mode's kinetic energy (`gear2 rotation`, `gear4 lateral`)"),
            column("energy_share_1", "", "simulate", "that share, m·φ² over the mode's Σ m·φ²"),
            column("coordinate_2", "", "simulate", "the coordinate with the second largest share"),
            column("energy_share_2", "", "simulate", "its share"),
        ],
    },
    TableDoc {
        files: "timings.csv",
        row: "one drive mode's wall time per stage (apart from the summary: it changes from run to run)",
        columns: &[
            column("mode_id", "", "simulate", "the drive mode"),
            column("simulate_s", "s", "simulate", "the integration, warm-up included"),
            column("output_sampling_s", "s", "simulate", "the fine grid down to the output rate, the accelerations through the filter"),
            column("mesh_force_s", "s", "mesh_force", "the mesh-force statistics"),
            column("tooth_stress_rainflow_s", "s", "rainflow", "the tooth stresses and their rainflow counts, which run interleaved"),
            column("damage_s", "s", "damage", "the damage of every tooth"),
            column("{signals,cycles}_write_s", "s", "simulate", "writing `signals/` and `cycles/`"),
            column("recording_s", "s", "simulate", "sending the mode's series to the recording"),
        ],
    },
    TableDoc {
        files: "signals/<mode_id>.parquet",
        row: "one output sample of the analysed window (with `outputs.signals: full`, or every n-th with `decimated`)",
        columns: &[
            column("time_s", "s", "simulate", "0 at the end of the warm-up"),
            column("{engine,load}_torque_nm", "N·m", "simulate", "the engine's torque on the crank and the load's on the PTO shaft"),
            column("<body>.angle_rad", "rad", "simulate", "each body's rotation"),
            column("<body>.speed_rad_per_s", "rad/s", "simulate", "each body's speed"),
            column("<gear>.{lateral,vertical}_m", "m", "simulate", "each gear centre's displacement, lateral along the line of action, vertical perpendicular to it"),
            column("<gear>.accel_{lateral,vertical}_g", "g", "simulate", "the same as accelerations: with the anti-aliasing filter, the filtered mean acceleration over the fine samples either side (as an acquisition's integrating front end takes it in); without it, the instantaneous value"),
            column("mesh<pair>.force_n", "N", "simulate", "each mesh's dynamic force along the line of action"),
            column("mesh<pair>.friction_n", "N", "simulate", "its tooth friction force"),
            column("mesh<pair>.stiffness_n_per_m", "N/m", "simulate", "its stiffness at that instant: under instantaneous contact the force of its tooth pairs over the deflection of the flanks in contact, 0 while the teeth are apart"),
            column("mesh<pair>.friction_loss_w", "W", "simulate", "the power its tooth friction dissipates at that instant: the sliding force's moments about the two gears' axes and its work across the line of action"),
            column("mesh<pair>.transmission_error_m", "m", "simulate", "its transmission error rb1·θ1 − rb2·θ2, what encoders on its two shafts measure, as a displacement along the line of action (the static deflection included)"),
        ],
    },
    TableDoc {
        files: "comparison.parquet, comparison.csv (a study)",
        row: "one variant × gear × failure mode over the duty cycle",
        columns: &[
            column("variant", "", "study", "the variant, the first the reference"),
            column("gear", "", "study", "the gear"),
            column("failure_mode", "", "study", "`bending` or `contact`"),
            column("life_hours", "h", "study", "the duty cycle's life"),
            column("safety_factor", "", "study", "its safety factor"),
            column("limiting_mode", "", "study", "the drive mode with the largest share of that gear's damage"),
            column("required_life_h", "h", "study", "the required life"),
            column("meets_required_life", "", "study", "whether the life reaches it"),
            column("life_ratio", "", "study", "the life over the first variant's"),
            column("safety_factor_change", "", "study", "the safety factor less the first variant's"),
        ],
    },
    TableDoc {
        files: "sensitivity.parquet, sensitivity.csv (a study)",
        row: "one parameter, moved alone to both ends of its range about the first variant, for that variant's limiting gear and failure mode",
        columns: &[
            column(
                "parameter",
                "",
                "study",
                "its field path; an S-N curve's (`fatigue.material.contact`) stands for its knee \
                 stress σHlim or σFE, and the whole curve is scaled with it",
            ),
            column(
                "label",
                "",
                "study",
                "what it is, in words, as the tornado chart names it",
            ),
            column("value", "", "study", "the baseline's value"),
            column("{low,high}", "", "study", "the ends of its range"),
            column("gear", "", "study", "the baseline's limiting gear"),
            column("failure_mode", "", "study", "and failure mode"),
            column("life_hours", "h", "study", "the baseline's life"),
            column("life_hours_{low,high}", "h", "study", "the life at each end"),
            column("safety_factor", "", "study", "the baseline's safety factor"),
            column("safety_factor_{low,high}", "", "study", "at each end"),
            column("{life,safety_factor}_elasticity", "", "study", "d ln y / d ln p between the two ends"),
            column("flips_verdict", "", "study", "whether either end moves the safety factor across 1"),
            column("reason", "", "study", "the source of the range"),
        ],
    },
    TableDoc {
        files: "uncertainty.parquet, uncertainty.csv (a study)",
        row: "one gear × failure mode of the first variant, over the Latin hypercube samples",
        columns: &[
            column("gear", "", "study", "the gear"),
            column("failure_mode", "", "study", "`bending` or `contact`"),
            column("samples", "", "study", "samples run"),
            column("life_hours_{p10,p50,p90}", "h", "study", "percentiles of the duty cycle's life over the samples"),
            column("required_life_h", "h", "study", "the required life"),
            column("failure_probability", "", "study", "the probability of failing it: with `fatigue.scatter` the mean of each sample's under the S-N scatter, else the share of samples that fall short"),
            column("{life_hours_p50,failure_probability}_half", "", "study", "the same from the first half of the samples: where they differ much, N is too small"),
            column("with_sn_scatter", "", "study", "whether the S-N scatter is included"),
        ],
    },
    TableDoc {
        files: "calibration.csv (`ptolife calibrate`)",
        row: "one target: a statistic of one drive mode, before and after the fit",
        columns: &[
            column("mode_id", "", "calibrate", "the drive mode"),
            column("statistic", "", "calibrate", "a column of `summary.csv`"),
            column("measured", "", "calibrate", "the target, in that column's unit"),
            column("weight", "", "calibrate", "its weight in the objective"),
            column("{before,after}", "", "calibrate", "simulated with the pipeline's values and with the fitted ones"),
            column("error_{before,after}", "", "calibrate", "(simulated − measured) / measured"),
            column("met", "", "calibrate", "whether the fit is within `calibration.tolerance`"),
        ],
    },
];

/// Whether `name` is one of the columns `pattern` stands for.
pub fn matches(pattern: &str, name: &str) -> bool {
    fn go(p: &[u8], n: &[u8]) -> bool {
        match p.first() {
            None => n.is_empty(),
            Some(b'{') => {
                let close = p.iter().position(|&c| c == b'}').expect("a closed {…}");
                let rest = &p[close + 1..];
                p[1..close]
                    .split(|&c| c == b',')
                    .any(|word| n.starts_with(word) && go(rest, &n[word.len()..]))
            }
            Some(b'<') => {
                let close = p.iter().position(|&c| c == b'>').expect("a closed <…>");
                let rest = &p[close + 1..];
                // One or more characters of one part of a name.
                (1..=n.len())
                    .take_while(|&k| n[k - 1] != b'.')
                    .any(|k| go(rest, &n[k..]))
            }
            Some(&c) => n.first() == Some(&c) && go(&p[1..], &n[1..]),
        }
    }
    go(pattern.as_bytes(), name.as_bytes())
}

/// The table whose `files` name `file` (`summary.csv`, `cycles/<mode_id>.parquet`, …).
pub fn table(file: &str) -> Option<&'static TableDoc> {
    TABLES.iter().find(|t| {
        t.files
            .split([',', ' '])
            .any(|f| !f.is_empty() && f == file)
    })
}

/// Every name `pattern` stands for with its `{a,b}` spelled out (a `<x>` stays).
fn expansions(pattern: &str) -> Vec<String> {
    let Some(open) = pattern.find('{') else {
        return vec![pattern.to_string()];
    };
    let close = open + pattern[open..].find('}').expect("a closed {…}");
    let rest = expansions(&pattern[close + 1..]);
    pattern[open + 1..close]
        .split(',')
        .flat_map(|word| {
            rest.iter()
                .map(move |r| format!("{}{word}{r}", &pattern[..open]))
        })
        .collect()
}

/// The columns of `names` (a file's header, in order) that `table` does not document, and the
/// documented ones missing from `names`: every name a `{a,b}` family spells out, and for a
/// `<x>` one at least one match.
pub fn undocumented<'n>(table: &TableDoc, names: &'n [String]) -> (Vec<&'n str>, Vec<String>) {
    let extra = names
        .iter()
        .filter(|n| !table.columns.iter().any(|c| matches(c.name, n)))
        .map(String::as_str)
        .collect();
    let missing = table
        .columns
        .iter()
        .flat_map(|c| expansions(c.name))
        .filter(|e| !names.iter().any(|n| matches(e, n)))
        .collect();
    (extra, missing)
}

/// The reference as Markdown: a section per table, its columns in a table of name, unit, stage
/// and meaning.
pub fn reference_markdown() -> String {
    let mut out = String::new();
    for t in TABLES {
        let (files, note) = t
            .files
            .split_once(" (")
            .map_or((t.files, ""), |(f, n)| (f, n));
        let files: Vec<String> = files.split(", ").map(|f| format!("`{f}`")).collect();
        let note = if note.is_empty() {
            String::new()
        } else {
            format!(" ({note}")
        };
        out.push_str(&format!("### {}{note}\n\n", files.join(", ")));
        out.push_str(&format!("A row is {}.\n\n", t.row));
        out.push_str("| column | unit | stage | meaning |\n|---|---|---|---|\n");
        for c in t.columns {
            out.push_str(&format!(
                "| `{}` | {} | `{}` | {} |\n",
                c.name, c.unit, c.stage, c.meaning
            ));
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pattern_names_its_alternatives_and_one_part_per_placeholder() {
        assert!(matches("mesh_force_{mean,std}_n", "mesh_force_std_n"));
        assert!(!matches("mesh_force_{mean,std}_n", "mesh_force_max_n"));
        assert!(matches(
            "<gear>.accel_{lateral,vertical}_g",
            "gear2.accel_vertical_g"
        ));
        assert!(matches("mesh<pair>.force_n", "mesh2-4.force_n"));
        // A placeholder is one part: it does not swallow a `.`.
        assert!(!matches("<body>.angle_rad", "a.b.angle_rad"));
        assert!(!matches("<body>.angle_rad", ".angle_rad"));
        assert!(matches("life_hours", "life_hours") && !matches("life_hours", "life_hours_gear1"));
        assert!(matches(
            "mesh_force_{mean,std}_n_<mesh>",
            "mesh_force_std_n_1-3"
        ));
    }

    #[test]
    fn every_file_finds_its_table_and_every_column_is_described() {
        for file in [
            "summary.csv",
            "damage.parquet",
            "cycles/<mode_id>.parquet",
            "calibration.csv",
        ] {
            assert!(table(file).is_some(), "{file}");
        }
        assert!(table("nothing.csv").is_none());
        for t in TABLES {
            for c in t.columns {
                assert!(
                    !c.meaning.is_empty() && !c.stage.is_empty(),
                    "{}: {}",
                    t.files,
                    c.name
                );
            }
        }
        let summary = table("summary.csv").unwrap();
        let header: Vec<String> = [
            "mode_id",
            "life_hours",
            "accel_vertical_max_g_gear4",
            "extra",
        ]
        .map(String::from)
        .to_vec();
        let (extra, missing) = undocumented(summary, &header);
        assert_eq!(extra, ["extra"]);
        assert!(missing.contains(&"loaded_meshes".to_string()));
        assert!(!missing.contains(&"life_hours".to_string()));
        // A family is whole only with every member; a placeholder with one match.
        assert!(missing.contains(&"accel_vertical_rms_g_<gear>".to_string()));
        assert!(!missing.contains(&"accel_vertical_max_g_<gear>".to_string()));
        assert_eq!(
            expansions("a_{x,y}_{1,2}"),
            ["a_x_1", "a_x_2", "a_y_1", "a_y_2"]
        );
    }
}
