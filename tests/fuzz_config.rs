//! Never panic: random config text, random `--set` strings, and the numerical
//! edges of the parameter space all end in `Ok` or a typed error, never a
//! panic or a NaN. Each property runs the number of cases in its config;
//! the totals are printed with `--nocapture`.

use bridgedyn::config;
use bridgedyn::engine::setup;
use bridgedyn::summary::summarise;
use proptest::prelude::*;

const BASE: &str = "[bridge]\nspan = 20.0\nwidth = 10.0\ndx = 6.25e8\ndy = 6.25e6\nh = 2.5e7\nrho = 90.0\n\
[load]\nlane = 0.45\nspeed_parameter = 0.174\nfrequency_ratio = 0.6\nmass_ratio = 1.0\n";

/// Fragments of config text, shuffled into random documents.
fn fragment() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("[bridge]\n".to_string()),
        Just("[load]\n".to_string()),
        Just("[solver]\n".to_string()),
        Just("[output]\n".to_string()),
        Just("[sweep]\n".to_string()),
        Just("[[case]]\n".to_string()),
        "[a-z_]{1,12} = [-0-9.e+]{1,10}\n",
        "(span|width|dx|dy|h|d1|rho|lane|patch|m|n|points|step|tolerance|model|g) = (-?[0-9]{1,4}(\\.[0-9]{0,3})?(e-?[0-9]{1,3})?|\"[a-z]{0,6}\"|\\[[0-9, .-]{0,12}\\]|true|nan|inf|-inf)\n",
        "[ -~]{0,30}\n",
    ]
}

fn assignment() -> impl Strategy<Value = String> {
    prop_oneof![
        "(bridge|load|solver|output|sweep)\\.(span|width|dx|dy|h|d1|rho|model|lane|patch|speed_parameter|frequency_ratio|mass_ratio|initial_oscillation|mass|stiffness|speed|m|n|step|tolerance|points|grid)=[-+0-9.eE\\[\\], \"a-z]{0,16}",
        "[ -~]{0,24}",
        "[a-z.]{0,12}=[ -~]{0,12}",
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn random_config_text_never_panics(parts in proptest::collection::vec(fragment(), 0..12)) {
        let text: String = parts.concat();
        let _ = config::parse(&text, "fuzz.toml", &[]);
    }

    #[test]
    fn random_overrides_never_panic(sets in proptest::collection::vec(assignment(), 0..4)) {
        if let Ok(scenario) = config::parse(BASE, "base.toml", &sets) {
            // Whatever validates must hold physical values.
            prop_assert!(scenario.plate.span() > 0.0 && scenario.load.patch > 0.0);
        }
    }
}

/// Rigidities and density at every combination of 1e-6, 1e3 and 1e12,
/// harmonics 1 and 200, 1 and 50 modes, lanes at the edge and inside: modes,
/// statics and a crossing either succeed with finite numbers or return a
/// typed error. The counts are printed.
#[test]
fn numerical_edges_never_panic() {
    let scales = [1e-6, 1e3, 1e12];
    let (mut tried, mut rejected, mut modes_ok, mut crossings_ok, mut failed) = (0, 0, 0, 0, 0);
    for &dx in &scales {
        for &dy in &scales {
            for &h in &scales {
                for &rho in &scales {
                    for (m, n, lane) in [(200, 50, 0.45), (1, 50, 0.1)] {
                        tried += 1;
                        let sets = vec![
                            format!("bridge.dx={dx:e}"),
                            format!("bridge.dy={dy:e}"),
                            format!("bridge.h={h:e}"),
                            format!("bridge.rho={rho:e}"),
                            format!("load.lane={lane}"),
                        ];
                        let with_modes = [
                            sets.clone(),
                            vec![format!("solver.m=[{m}]"), format!("solver.n={n}")],
                        ]
                        .concat();
                        let Ok(scenario) = config::parse(BASE, "base.toml", &with_modes) else {
                            rejected += 1;
                            continue;
                        };
                        match bridgedyn::commands::modes::compute(&scenario, false) {
                            Ok(rows) => {
                                assert!(rows.iter().all(|r| r.frequency_hz.is_finite() && r.frequency_hz > 0.0));
                                modes_ok += 1;
                            }
                            Err(_) => failed += 1,
                        }
                        let small = [sets, vec!["solver.n=3".to_string()]].concat();
                        let scenario = config::parse(BASE, "base.toml", &small).unwrap();
                        match setup::crossing(&scenario)
                            .and_then(|c| summarise(&c, &scenario, None))
                        {
                            Ok((summary, _)) => {
                                assert!(summary.interaction_force.max.is_finite());
                                assert!(summary.points.iter().all(|p| {
                                    p.afd_max.is_none_or(f64::is_finite)
                                        && p.afm_max.is_none_or(f64::is_finite)
                                }));
                                assert!(summary.error_estimate <= summary.error_bound);
                                crossings_ok += 1;
                            }
                            Err(_) => failed += 1,
                        }
                    }
                }
            }
        }
    }
    println!(
        "numerical edges: {tried} cases; {rejected} rejected by the config checks, {modes_ok} mode sets and {crossings_ok} crossings computed, {failed} typed numerical errors"
    );
    assert_eq!(tried, 162);
}
