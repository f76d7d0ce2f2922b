//! The documentation held to the code: the README's and the pipeline page's example are what
//! `ptolife init` writes, the results page's column reference is the code's, every column of every
//! table a run writes is in it, and the README stays a landing page (short, no issue numbers, its
//! guide's pages there). `PTOLIFE_WRITE_DOCS=1` rewrites the generated parts instead of checking
//! them.

use crate::cli::{default_sweep, pipeline_file, ptolife, read_csv, scratch, SHORT};
use ptolife::reports::columns::{reference_markdown, table, undocumented};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The text of `file` between the line starting `<!-- {marker}:` and `<!-- end of {marker} -->`
/// is `content`; with `PTOLIFE_WRITE_DOCS` set, it is made so.
fn assert_generated(file: &Path, marker: &str, content: &str) {
    let text = std::fs::read_to_string(file).unwrap();
    let start = text
        .find(&format!("<!-- {marker}:"))
        .unwrap_or_else(|| panic!("{}: no {marker} marker", file.display()));
    let start = start + text[start..].find('\n').unwrap() + 1;
    let end_marker = format!("<!-- end of {marker} -->");
    let end = text
        .find(&end_marker)
        .unwrap_or_else(|| panic!("{}: no end of {marker}", file.display()));
    if std::env::var_os("PTOLIFE_WRITE_DOCS").is_some() {
        std::fs::write(file, format!("{}{content}{}", &text[..start], &text[end..])).unwrap();
        return;
    }
    assert!(
        text[start..end] == *content,
        "{} is not what the code gives between its {marker} markers; run the tests with \
         PTOLIFE_WRITE_DOCS=1 to write it:\n{content}",
        file.display()
    );
}

#[test]
fn the_readme_and_the_pipeline_page_show_what_ptolife_init_writes() {
    let dir = scratch("docs-init");
    let file = dir.join("my-pto.yaml");
    let result = ptolife(&["init", file.to_str().unwrap()]);
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
    let written = std::fs::read_to_string(&file).unwrap();
    // It runs as it is.
    let validate = ptolife(&["validate", file.to_str().unwrap()]);
    assert!(
        validate.status.success(),
        "{}",
        String::from_utf8_lossy(&validate.stderr)
    );
    // And is never written over.
    let again = ptolife(&["init", file.to_str().unwrap()]);
    assert_eq!(again.status.code(), Some(2));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), written);
    let block = format!("```yaml\n{written}```\n");
    for page in ["README.md", "docs/pipeline.md"] {
        assert_generated(&root().join(page), "init", &block);
    }
}

#[test]
fn the_readme_and_the_driveline_page_show_the_idler_example_as_it_is() {
    let example = std::fs::read_to_string(root().join("pipeline/examples/idler-pto.yaml")).unwrap();
    let lines: Vec<&str> = example.lines().collect();
    for (page, start, end) in [
        ("README.md", "<!-- idler:", "<!-- end of idler -->"),
        (
            "docs/driveline.md",
            "## An idler, a two-stage train",
            "- **`direction_deg`**",
        ),
    ] {
        let text = std::fs::read_to_string(root().join(page)).unwrap();
        let from = text
            .find(start)
            .unwrap_or_else(|| panic!("{page}: no {start}"));
        let section = &text[from..from + text[from..].find(end).unwrap()];
        let block = section
            .split("```yaml\n")
            .nth(1)
            .unwrap()
            .split("```")
            .next()
            .unwrap();
        // Every line shown is a line of the example, and in its order.
        let mut at = 0;
        for shown in block.lines() {
            at += lines[at..]
                .iter()
                .position(|l| *l == shown)
                .unwrap_or_else(|| panic!("{page}: `{shown}` is not the example's next line"));
        }
    }
}

#[test]
fn the_results_page_holds_the_codes_column_reference() {
    assert_generated(
        &root().join("docs/results.md"),
        "columns",
        &reference_markdown(),
    );
}

/// The columns of a CSV or Parquet file.
fn header(path: &Path) -> Vec<String> {
    let frame = if path.extension().is_some_and(|e| e == "parquet") {
        let file = std::fs::File::open(path).unwrap();
        use polars::prelude::SerReader;
        polars::prelude::ParquetReader::new(file).finish().unwrap()
    } else {
        read_csv(path)
    };
    frame
        .get_column_names()
        .iter()
        .map(|n| n.to_string())
        .collect()
}

/// Every column of the table in `path` (named in the reference as `documented_as`) is
/// documented, and every documented column is in it.
pub(crate) fn assert_documented(path: &Path, documented_as: &str) {
    let doc = table(documented_as).unwrap_or_else(|| panic!("no table {documented_as}"));
    let names = header(path);
    let (extra, missing) = undocumented(doc, &names);
    assert!(
        extra.is_empty() && missing.is_empty(),
        "{}: columns not in docs/results.md {extra:?}, documented but not written {missing:?}",
        path.display()
    );
}

/// The one file of `dir`.
fn one_file(dir: &Path) -> PathBuf {
    std::fs::read_dir(dir)
        .unwrap()
        .next()
        .unwrap()
        .unwrap()
        .path()
}

#[test]
fn every_column_of_every_table_a_run_writes_is_in_the_reference() {
    let out = default_sweep();
    for file in [
        "summary.csv",
        "summary.parquet",
        "damage.csv",
        "damage.parquet",
        "rating.csv",
        "duty_cycle.csv",
        "mesh_stiffness.csv",
        "timings.csv",
    ] {
        assert_documented(&out.join(file), file);
    }
    assert_documented(&one_file(&out.join("cycles")), "cycles/<mode_id>.parquet");
    assert_documented(&one_file(&out.join("spectra")), "spectra/<mode_id>.parquet");
    // The signals, of a short run that writes them.
    let (file, signals_out) = pipeline_file(
        "docs-signals",
        &SHORT.replace("stages:", "outputs: { signals: full }\nrerun: off\nstages:"),
    );
    let result = ptolife(&["run", file.to_str().unwrap()]);
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
    assert_documented(
        &one_file(&signals_out.join("signals")),
        "signals/<mode_id>.parquet",
    );
}

#[test]
fn the_readme_is_a_landing_page_and_the_guide_is_whole() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    assert!(
        readme.lines().count() <= 150,
        "{} lines",
        readme.lines().count()
    );
    let guide: Vec<&str> = readme
        .split("](docs/")
        .skip(1)
        .filter_map(|rest| rest.split(')').next())
        .filter(|page| page.ends_with(".md"))
        .collect();
    for page in [
        "getting-started.md",
        "pipeline.md",
        "command-line.md",
        "results.md",
        "field-loads.md",
        "studies.md",
        "cluster.md",
        "recording.md",
        "validation.md",
        "parameters.md",
        "architecture.md",
        "performance.md",
    ] {
        assert!(
            guide.contains(&page),
            "the README does not link docs/{page}"
        );
    }
    let pages: Vec<PathBuf> = std::fs::read_dir(root().join("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    for page in pages
        .iter()
        .chain([&root().join("README.md"), &root().join("CHANGELOG.md")])
    {
        let text = std::fs::read_to_string(page).unwrap();
        // Users do not know the project's issue numbers, nor the folders beside the project.
        for (i, line) in text.lines().enumerate() {
            let lower = line.to_lowercase();
            let numbered = ["issue ", "issues ", "#"].iter().any(|word| {
                lower
                    .match_indices(word)
                    .any(|(k, _)| lower[k + word.len()..].starts_with(|c: char| c.is_ascii_digit()))
            });
            assert!(!numbered, "{}:{}: {line}", page.display(), i + 1);
            for outside in ["../shared", "DESIGN.md", "DEPENDENCIES.md"] {
                assert!(
                    !line.contains(outside),
                    "{}:{}: {line}",
                    page.display(),
                    i + 1
                );
            }
            // Every relative link leads to a file.
            for link in line.split("](").skip(1) {
                let target = link.split([')', '#']).next().unwrap();
                if !target.is_empty() && !target.contains("://") {
                    let base = page.parent().unwrap();
                    assert!(
                        base.join(target).exists(),
                        "{}:{}: no {target}",
                        page.display(),
                        i + 1
                    );
                }
            }
        }
        // A guide page says first what its reader will be able to do.
        if page.starts_with(root().join("docs")) {
            let opening: String = text
                .lines()
                .skip_while(|l| l.starts_with('#') || l.trim().is_empty())
                .take_while(|l| !l.trim().is_empty())
                .collect::<Vec<_>>()
                .join(" ");
            assert!(
                opening.contains("you will"),
                "{} opens with: {opening}",
                page.display()
            );
        }
    }
}
