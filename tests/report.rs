//! End-to-end tests of the design-review report: the verdict first, the Markdown tables against
//! `summary.csv`, the HTML damage table against `damage.csv`, and the page rendered in headless
//! Chromium, its first screen the verdict and no table wider than the page.

use crate::cli::{
    default_sweep, f64s, first_meshes, of_rows, read_csv, scratch, shao2022_pinions, strings,
};
use std::path::Path;
use std::process::Command;

/// The rows of the Markdown table under `## heading`, cells trimmed, `**` marks removed.
fn markdown_table(text: &str, heading: &str) -> Vec<Vec<String>> {
    let start = text
        .find(&format!("## {heading}\n"))
        .unwrap_or_else(|| panic!("no section {heading}"));
    text[start..]
        .lines()
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'))
        .map(|l| {
            l.trim_matches('|')
                .split('|')
                .map(|c| c.trim().trim_matches('*').to_string())
                .collect()
        })
        .collect()
}

/// The cells of every body row of the HTML table with `id`.
fn html_table(html: &str, id: &str) -> Vec<Vec<String>> {
    let start = html
        .find(&format!("<table id=\"{id}\">"))
        .unwrap_or_else(|| panic!("no table {id}"));
    let end = start + html[start..].find("</table>").unwrap();
    let body = &html[start..end];
    let body = &body[body.find("<tbody>").unwrap()..];
    body.split("<tr")
        .skip(1)
        .map(|row| {
            row.split("<td>")
                .skip(1)
                .map(|c| c[..c.find("</td>").unwrap()].to_string())
                .collect()
        })
        .collect()
}

fn close(a: f64, b: f64, relative: f64) -> bool {
    (a - b).abs() <= relative * b.abs().max(1e-300)
}

#[test]
fn the_markdown_tables_parse_and_hold_the_summary() {
    let out = default_sweep();
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    // The summary in two tables, each narrow enough for the page, rows by mode in both.
    let tables = [
        markdown_table(&md, "Per-mode summary: operating point"),
        markdown_table(&md, "Per-mode summary: mesh force, vibration and life"),
    ];
    let summary = read_csv(&out.join("summary.csv"));
    let ids = strings(&summary, "mode_id");
    for table in &tables {
        assert_eq!(table[0][0], "mode_id");
        assert!(table[1].iter().all(|c| c.starts_with("---")));
        assert_eq!(table.len() - 2, ids.len());
    }
    // Each column's table and place in it.
    let at = |column: &str| {
        tables
            .iter()
            .find_map(|t| t[0].iter().position(|h| h == column).map(|j| (t, j)))
            .unwrap_or_else(|| panic!("no column {column}"))
    };
    // The per-mesh and per-gear columns are shown for each row's first loaded mesh and its
    // driving gear.
    let meshes = first_meshes(&summary);
    let pinions = shao2022_pinions(&meshes);
    for (column, expected, decimals) in [
        ("pto_speed_rpm", f64s(&summary, "pto_speed_rpm"), 2),
        ("pto_torque_nm", f64s(&summary, "pto_torque_nm"), 2),
        (
            "mesh_frequency_hz_<first>",
            of_rows(&summary, "mesh_frequency_hz", &meshes),
            2,
        ),
        (
            "mesh_force_mean_n_<first>",
            of_rows(&summary, "mesh_force_mean_n", &meshes),
            1,
        ),
        (
            "mesh_force_p05_n_<first>",
            of_rows(&summary, "mesh_force_p05_n", &meshes),
            1,
        ),
        (
            "mesh_force_p95_n_<first>",
            of_rows(&summary, "mesh_force_p95_n", &meshes),
            1,
        ),
        (
            "accel_lateral_rms_g_<its pinion>",
            of_rows(&summary, "accel_lateral_rms_g", &pinions),
            4,
        ),
    ] {
        let (table, j) = at(column);
        for (i, row) in table[2..].iter().enumerate() {
            assert_eq!(row[0], ids[i]);
            let value: f64 = row[j].parse().unwrap();
            // Half a unit of the last printed digit.
            assert!(
                (value - expected[i]).abs() <= 0.5 * 10f64.powi(-decimals) + 1e-9,
                "{column} of {}: {value} vs {}",
                ids[i],
                expected[i]
            );
        }
    }
    let (table, j) = at("loaded_meshes");
    let loaded = strings(&summary, "loaded_meshes");
    for (i, row) in table[2..].iter().enumerate() {
        assert_eq!(row[j], loaded[i]);
    }
    // Table 5's 1000 position runs the engine above its rated 2200 r/min from group 8 (2236 r/min)
    // to group 12 (2982 r/min): the summary flags those five modes, and the report marks them.
    let (table, engine) = at("engine_speed_rpm");
    let above = summary
        .column("engine_above_rated_speed")
        .unwrap()
        .bool()
        .unwrap()
        .clone();
    let rpm = f64s(&summary, "engine_speed_rpm");
    let flagged: Vec<&str> = (0..ids.len())
        .filter(|&i| above.get(i) == Some(true))
        .map(|i| ids[i].as_str())
        .collect();
    assert_eq!(
        flagged,
        [
            "pto1000-g08",
            "pto1000-g09",
            "pto1000-g10",
            "pto1000-g11",
            "pto1000-g12"
        ]
    );
    for (i, row) in table[2..].iter().enumerate() {
        assert_eq!(
            row[engine].contains("above rated"),
            rpm[i] > 2200.0,
            "{}",
            ids[i]
        );
    }
    let (table, life) = at("life_hours");
    for (i, l) in f64s(&summary, "life_hours").iter().enumerate() {
        let value: f64 = table[2 + i][life].parse().unwrap();
        // Five significant figures: within 5e-5 relative.
        assert!(close(value, *l, 5e-5), "{}: {value} vs {l}", ids[i]);
    }
    // Every figure is linked, and written beside the report.
    for line in md.lines().filter(|l| l.starts_with("![")) {
        let file = &line[line.find("](").unwrap() + 2..line.len() - 1];
        assert!(out.join(file).is_file(), "{file}");
    }
    assert!(md.matches("![").count() >= 8, "{md}");
}

#[test]
fn the_report_opens_with_the_verdict_and_says_what_limits_each_failing_row() {
    let out = default_sweep();
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    // The first section is the verdict.
    let first_h2 = html.find("<h2>").unwrap();
    assert!(html[first_h2..].starts_with("<h2>Verdict</h2>"));
    let rows = html_table(&html, "verdict-table");
    let duty = read_csv(&out.join("duty_cycle.csv"));
    let (gears, failures, safety) = (
        strings(&duty, "gear"),
        strings(&duty, "failure_mode"),
        f64s(&duty, "safety_factor"),
    );
    assert_eq!(rows.len(), gears.len());
    // The limiting row first: the smallest safety factor here (the shortest life).
    let smallest = (0..safety.len())
        .min_by(|&a, &b| safety[a].total_cmp(&safety[b]))
        .unwrap();
    assert_eq!(rows[0][0], gears[smallest]);
    assert!(rows[0][1].starts_with(&failures[smallest]), "{:?}", rows[0]);
    let mut failing = 0;
    for row in &rows {
        let k = (0..gears.len())
            .find(|&k| gears[k] == row[0] && row[1].starts_with(&failures[k]))
            .unwrap();
        let s: f64 = row[4].parse().unwrap();
        // Printed to three decimals.
        assert!(
            (s - safety[k]).abs() <= 5e-4,
            "{row:?} against {}",
            safety[k]
        );
        assert_eq!(
            row[5],
            if safety[k] < 1.0 { "FAIL" } else { "pass" },
            "{row:?}"
        );
        failing += usize::from(safety[k] < 1.0);
    }
    // One sentence per failing row, naming the mode that damages it most, the tooth and the
    // stress against the permissible one, as damage.csv and rating.csv give them.
    let reasons: Vec<&str> = html
        .split("<li>")
        .skip(1)
        .map(|li| &li[..li.find("</li>").unwrap()])
        .collect();
    assert_eq!(reasons.len(), failing);
    let damage = read_csv(&out.join("damage.csv"));
    let rating = read_csv(&out.join("rating.csv"));
    let (d_modes, d_gears, d_failures, per_hour, teeth) = (
        strings(&damage, "mode_id"),
        strings(&damage, "gear"),
        strings(&damage, "failure_mode"),
        f64s(&damage, "damage_per_hour"),
        damage
            .column("worst_tooth")
            .unwrap()
            .cast(&polars::prelude::DataType::Float64)
            .unwrap(),
    );
    let teeth: Vec<f64> = teeth.f64().unwrap().into_no_null_iter().collect();
    let (r_modes, r_gears, r_symbols, r_values) = (
        strings(&rating, "mode_id"),
        strings(&rating, "gear"),
        strings(&rating, "symbol"),
        f64s(&rating, "value"),
    );
    for (reason, row) in reasons.iter().zip(rows.iter().filter(|r| r[5] == "FAIL")) {
        // The uniform duty cycle gives every mode the same hours: the worst mode has the largest
        // damage per hour.
        let worst = (0..d_modes.len())
            .filter(|&k| d_gears[k] == row[0] && row[1].starts_with(&d_failures[k]))
            .max_by(|&a, &b| per_hour[a].total_cmp(&per_hour[b]))
            .unwrap();
        let value = |symbol: &str| {
            (0..r_modes.len())
                .find(|&k| {
                    r_modes[k] == d_modes[worst] && r_gears[k] == row[0] && r_symbols[k] == symbol
                })
                .map(|k| r_values[k])
                .unwrap()
        };
        let (peak, permissible) = if row[1].starts_with("contact") {
            (value("sigma_H_max"), value("sigma_HG_reference"))
        } else {
            (value("sigma_F_max"), value("sigma_FG_reference"))
        };
        for part in [
            format!(
                "comes from {}, its worst tooth {}",
                d_modes[worst], teeth[worst]
            ),
            format!("stress, {:.0} MPa,", peak),
            format!("the {:.0} MPa permissible at the knee", permissible),
        ] {
            assert!(reason.contains(&part), "{part} not in: {reason}");
        }
    }
    // The chart of where the limiting row's damage comes from, beside the verdict.
    let verdict = &html[first_h2..html[first_h2..].find("</section>").unwrap() + first_h2];
    assert!(verdict.contains("id=\"verdict-damage-share\""));
    assert!(out.join("figures/verdict-damage-share.svg").is_file());
}

#[test]
fn the_html_damage_table_holds_the_numbers_of_damage_csv() {
    let out = default_sweep();
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    let rows = html_table(&html, "damage");
    let damage = read_csv(&out.join("damage.csv"));
    let (modes, gears, failures, per_hour) = (
        strings(&damage, "mode_id"),
        strings(&damage, "gear"),
        strings(&damage, "failure_mode"),
        f64s(&damage, "damage_per_hour"),
    );
    assert_eq!(rows.len(), 24);
    // Each mode's cell holds the largest damage per hour of its failure mode, and its gear.
    for row in &rows {
        for (failure, j) in [("bending", 3), ("contact", 4)] {
            let k = (0..modes.len())
                .filter(|&k| modes[k] == row[0] && failures[k] == failure)
                .max_by(|&a, &b| per_hour[a].total_cmp(&per_hour[b]))
                .unwrap();
            let (number, gear) = row[j].split_once(" (").unwrap();
            let cell: f64 = number.parse().unwrap();
            assert!(
                close(cell, per_hour[k], 5e-5),
                "{} {failure}: {cell} vs {}",
                row[0],
                per_hour[k]
            );
            let named = gear.trim_end_matches(')').split(", ").next().unwrap();
            assert_eq!(named, gears[k], "{} {failure}", row[0]);
        }
    }
    // The shares of the limiting damage add up to 100 %, and the largest is highlighted.
    let shares: Vec<f64> = rows.iter().map(|r| r[7].parse().unwrap()).collect();
    assert!((shares.iter().sum::<f64>() - 100.0).abs() < 0.1 * shares.len() as f64);
    // The limiting gear is marked in the verdict, damage, duty-cycle and rating tables.
    assert_eq!(html.matches("<tr class=\"limiting\">").count(), 4);
    // One self-contained file: no script, nothing fetched (the SVG namespace URIs are names).
    assert!(!html.contains("<script"));
    for fetch in ["src=\"http", "href=\"http", "url(http", "@import"] {
        assert!(!html.contains(fetch), "{fetch}");
    }
    assert!(html.matches("<svg").count() >= 8);
}

/// Chromium, if installed: `.ci/run` installs it and sets `PTOLIFE_REQUIRE_CHROMIUM`, which turns
/// its absence into a failure; on a machine without it the test says so and checks nothing else.
fn chromium() -> Option<&'static str> {
    let found = ["/usr/bin/chromium", "/usr/bin/chromium-browser"]
        .into_iter()
        .find(|p| Path::new(p).is_file());
    if found.is_none() {
        assert!(
            std::env::var_os("PTOLIFE_REQUIRE_CHROMIUM").is_none(),
            "Chromium is required (PTOLIFE_REQUIRE_CHROMIUM) but not installed"
        );
        eprintln!(
            "Chromium not installed: the rendering test is not run (apt-get install chromium)"
        );
    }
    found
}

#[test]
fn the_html_report_renders_in_headless_chromium_without_console_errors() {
    let Some(browser) = chromium() else { return };
    let out = default_sweep();
    let dir = scratch("chromium");
    let report = format!("file://{}", out.join("report.html").display());
    let open = |page: &str, extra: &[String]| {
        Command::new(browser)
            .args([
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                "--disable-background-networking",
                "--disable-component-update",
                "--disable-sync",
                "--no-first-run",
                "--enable-logging=stderr",
                "--v=0",
            ])
            .arg(format!("--user-data-dir={}", dir.join("profile").display()))
            .args(extra)
            .arg(page)
            .output()
            .expect("chromium starts")
    };
    let run = |extra: &[String]| open(&report, extra);
    let shot = dir.join("report.png");
    let result = run(&[
        format!("--screenshot={}", shot.display()),
        "--window-size=900,4000".into(),
    ]);
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert!(result.status.success(), "{stderr}");
    // Console messages are logged as `CONSOLE(…)` or `:CONSOLE:`; the page has no script, so any
    // is an error of the page (a broken SVG, a bad character).
    assert!(!stderr.contains("CONSOLE"), "{stderr}");
    // A blank 900 × 4000 page compresses to a few kB; the report's tables and figures do not.
    let bytes = std::fs::metadata(&shot).unwrap().len();
    assert!(bytes > 100_000, "screenshot of {bytes} bytes");
    let dom = run(&["--dump-dom".into()]);
    let dom = String::from_utf8_lossy(&dom.stdout);
    for id in [
        "verdict-damage-share",
        "fig10-mesh-force",
        "fig11-rms-acceleration",
        "fig9-mesh-force-history",
        "fig8-acceleration-spectrum",
        "fig5-mesh-stiffness",
        "fatigue-stress-spectrum",
        "fatigue-rainflow-matrix",
        "fatigue-damage-per-mode",
    ] {
        assert!(dom.contains(&format!("id=\"{id}\"")), "{id} not rendered");
    }
    // The first screen, 1280 × 800: the verdict's table and its reasons are on it (the default
    // run fails in one row), and no table reaches past the page's 800 px column. A copy of the report with a script that measures the laid-out
    // page and writes what it found into it, for --dump-dom to print (the report itself has no
    // script).
    let probe = dir.join("probe.html");
    let measure = "<script>window.onload=function(){var r=[];\
        var bottom=function(id){return Math.round(document.getElementById(id).getBoundingClientRect().bottom)};\
        r.push('verdict-table '+bottom('verdict-table'));r.push('verdict-reasons '+bottom('verdict-reasons'));\
        var column=document.body.getBoundingClientRect().right;\
        document.querySelectorAll('table').forEach(function(t){if(t.getBoundingClientRect().right>column+1)r.push('wide '+t.id)});\
        if(document.documentElement.scrollWidth>window.innerWidth)r.push('page scrolls sideways');\
        var p=document.createElement('pre');p.id='layout';p.textContent=r.join('\\n');document.body.appendChild(p);}</script>";
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    std::fs::write(
        &probe,
        html.replace("</body>", &format!("{measure}</body>")),
    )
    .unwrap();
    let laid_out = open(
        &format!("file://{}", probe.display()),
        &[
            "--window-size=1280,800".into(),
            "--virtual-time-budget=5000".into(),
            "--dump-dom".into(),
        ],
    );
    let dom = String::from_utf8_lossy(&laid_out.stdout);
    let layout = &dom[dom.find("<pre id=\"layout\">").expect("the probe ran") + 17..];
    let layout = &layout[..layout.find("</pre>").unwrap()];
    let mut lines = layout.lines();
    for id in ["verdict-table", "verdict-reasons"] {
        let line = lines.next().unwrap();
        let bottom: f64 = line
            .strip_prefix(&format!("{id} "))
            .unwrap()
            .parse()
            .unwrap();
        assert!(
            bottom <= 800.0,
            "{id} ends at {bottom} px, below the first screen"
        );
    }
    let rest: Vec<&str> = lines.collect();
    assert!(rest.is_empty(), "{rest:?}");
}

#[test]
fn an_output_folder_that_cannot_be_made_exits_2_before_anything_runs() {
    let dir = scratch("unwritable");
    // A file where the output's parent folder should be.
    let blocker = dir.join("file");
    std::fs::write(&blocker, "not a folder").unwrap();
    let out = blocker.join("out");
    let result = crate::cli::ptolife(&["run", "--out", out.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert_eq!(result.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains(blocker.to_str().unwrap()), "{stderr}");
    // Refused before the sweep: no summary table, nothing written beside the blocker.
    assert!(result.stdout.is_empty());
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
}
