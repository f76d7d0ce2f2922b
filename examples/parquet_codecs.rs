//! Which Parquet codec and row-group size to write the signals and cycles with (docs/performance.md): each
//! given file is read once, then written `N` times (default 5) with each codec and row-group
//! size on one thread, as the pipeline writes it; prints the median write time, the size, and the
//! time to read it back.
//!
//! ```text
//! ptolife run PIPELINE_WITH_SIGNALS_FULL --out /tmp/codecs
//! cargo run --release --example parquet_codecs -- /tmp/codecs/signals/pto1000-g06.parquet \
//!     /tmp/codecs/cycles/pto1000-g06.parquet [N]
//! ```

use polars::prelude::*;
use ptolife::stages::statistics::SummaryStatistics;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The median of `x`, which has at least one value.
fn median(x: &[f64]) -> f64 {
    SummaryStatistics::of(x).expect("at least one run").median
}

fn read(path: &Path) -> DataFrame {
    ParquetReader::new(std::fs::File::open(path).expect("the file opens"))
        .finish()
        .expect("a Parquet file")
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let runs: usize = args.last().and_then(|a| a.parse().ok()).unwrap_or(5);
    let files: Vec<PathBuf> = args
        .iter()
        .filter(|a| a.parse::<usize>().is_err())
        .map(PathBuf::from)
        .collect();
    assert!(!files.is_empty(), "usage: parquet_codecs FILE.parquet… [N]");
    let codecs = [
        (
            "zstd level 3 (polars' default)",
            ParquetCompression::Zstd(None),
        ),
        ("lz4", ParquetCompression::Lz4Raw),
        ("snappy", ParquetCompression::Snappy),
        ("uncompressed", ParquetCompression::Uncompressed),
    ];
    let scratch = std::env::temp_dir().join(format!("ptolife-codecs-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).expect("a scratch folder");
    for file in &files {
        let mut frame = read(file);
        let bytes = frame.estimated_size();
        println!(
            "{}: {} rows × {} columns, {:.1} MB in memory",
            file.display(),
            frame.height(),
            frame.width(),
            bytes as f64 * 1e-6
        );
        println!(
            "{:<32} {:>12} {:>10} {:>9} {:>10} {:>9}",
            "codec", "row group", "write ms", "MB/s", "size MB", "read ms"
        );
        for (name, codec) in codecs {
            for rows in [frame.height().div_ceil(8), frame.height()] {
                let out = scratch.join("out.parquet");
                let mut write_s = Vec::new();
                let mut read_s = Vec::new();
                for _ in 0..runs {
                    let started = Instant::now();
                    let mut w = std::io::BufWriter::with_capacity(
                        1 << 16,
                        std::fs::File::create(&out).expect("a scratch file"),
                    );
                    ParquetWriter::new(&mut w)
                        .with_compression(codec)
                        .with_row_group_size(Some(rows.max(1)))
                        .set_parallel(false)
                        .finish(&mut frame)
                        .expect("written");
                    drop(w);
                    write_s.push(started.elapsed().as_secs_f64());
                    let started = Instant::now();
                    let back = read(&out);
                    read_s.push(started.elapsed().as_secs_f64());
                    assert!(back.equals_missing(&frame), "{name} reads back unchanged");
                }
                let size = std::fs::metadata(&out).expect("written").len() as f64;
                let write = median(&write_s);
                println!(
                    "{name:<32} {rows:>12} {:>10.1} {:>9.0} {:>10.2} {:>9.1}",
                    1e3 * write,
                    bytes as f64 * 1e-6 / write,
                    size * 1e-6,
                    1e3 * median(&read_s)
                );
            }
        }
        println!();
    }
    std::fs::remove_dir_all(&scratch).expect("the scratch folder goes");
}
