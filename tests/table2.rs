//! Table 2 of the seed paper: the first four frequencies of its two bridges,
//! computed from Table 1's data as shipped in `configs/`.
//!
//! The paper prints four significant figures, so agreement is asked to 0.2%.

use bridgedyn::commands::modes::compute;
use bridgedyn::config;
use std::path::Path;

fn frequencies(config_file: &str) -> Vec<(bool, f64)> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(config_file);
    let scenario = config::load(&path, &[]).unwrap();
    compute(&scenario, false)
        .unwrap()
        .iter()
        .map(|row| (row.symmetric, row.frequency_hz))
        .collect()
}

fn assert_table2(config_file: &str, table2: [f64; 4]) {
    let computed = frequencies(config_file);
    // Table 2's columns: fundamental, I asymmetric, II symmetric, II asymmetric.
    let parities = [true, false, true, false];
    for ((&(symmetric, hz), paper), parity) in computed.iter().zip(table2).zip(parities) {
        let rel = (hz - paper).abs() / paper;
        assert!(
            rel <= 2e-3,
            "{config_file}: {hz:.4} Hz against Table 2's {paper} ({rel:.1e})"
        );
        assert_eq!(
            symmetric, parity,
            "{config_file}: {hz} Hz has the wrong symmetry"
        );
    }
}

#[test]
fn table2_slab_frequencies() {
    assert_table2("configs/slab.toml", [20.27, 36.73, 80.57, 159.3]);
}

#[test]
fn table2_beam_and_slab_frequencies() {
    assert_table2("configs/beam-and-slab.toml", [10.34, 12.09, 18.98, 33.88]);
}
