//! `bridgedyn allowances`: the frequency is `bridgedyn modes`' first, and
//! each allowance its code's formula evaluated independently here (AASHTO
//! Standard in feet, JTG D60 in each of its three ranges, with the worked
//! example f = 4.5 Hz giving μ = 0.250).

mod common;

use common::json_doc;
use serde_json::Value;

const BRIDGE: &str = "configs/vehicles/tractor-semitrailer.toml";

fn report(extra: &[&str]) -> Value {
    json_doc("allowances", &[&[BRIDGE], extra].concat())
}

fn factor(r: &Value, code: &str, applies: &str) -> f64 {
    r["allowances"]
        .as_array()
        .unwrap()
        .iter()
        .find(|a| {
            a["code"].as_str().unwrap().starts_with(code)
                && a["applies_to"].as_str().unwrap().contains(applies)
        })
        .unwrap_or_else(|| panic!("no {code} ({applies}) in {r}"))["factor"]
        .as_f64()
        .unwrap()
}

#[test]
fn allowances_follow_their_formulas() {
    let r = report(&[]);
    let modes = json_doc("modes", &[BRIDGE]);
    let first = modes["modes"][0]["frequency_hz"].as_f64().unwrap();
    let f = r["first_flexural_frequency_hz"].as_f64().unwrap();
    assert!(
        (f - first).abs() < 1e-9 * first,
        "{f} against modes' {first}"
    );
    assert_eq!(factor(&r, "AASHTO LRFD", "design truck"), 1.33);
    assert_eq!(factor(&r, "AASHTO LRFD", "fatigue and fracture"), 1.15);
    assert_eq!(factor(&r, "AASHTO LRFD", "deck joints"), 1.75);
    let span_ft: f64 = 20.0 / 0.3048;
    let standard = 1.0 + (50.0 / (span_ft + 125.0)).min(0.30);
    assert!((factor(&r, "AASHTO Standard", "truck") - standard).abs() < 1e-12);
    let jtg = 1.0 + 0.1767 * f.ln() - 0.0157;
    assert!((factor(&r, "JTG D60", "vehicle") - jtg).abs() < 1e-12);
    assert_eq!(r["left_out"].as_array().unwrap().len(), 3);
    assert!(r["note"].as_str().unwrap().contains("load model"));
    // A short span reaches the Standard Specifications' cap of 0.30.
    let short = report(&["--set", "bridge.span=5.0"]);
    assert_eq!(factor(&short, "AASHTO Standard", "truck"), 1.30);
}

/// The frequency scales as `1/sqrt(ρ)`: a heavier deck below 1.5 Hz gives
/// 1.05, a lighter one above 14 Hz 1.45, and one at 4.5 Hz the clause's
/// worked example, 1.250.
#[test]
fn jtg_d60_has_its_three_ranges() {
    let rho = 882.9;
    let base = report(&[])["first_flexural_frequency_hz"].as_f64().unwrap();
    let at = |target: f64| {
        let scaled = rho * (base / target).powi(2);
        report(&["--set", &format!("bridge.rho={scaled}")])
    };
    let low = at(1.2);
    assert_eq!(factor(&low, "JTG D60", "vehicle"), 1.05);
    let high = at(16.0);
    assert_eq!(factor(&high, "JTG D60", "vehicle"), 1.45);
    let example = at(4.5);
    let f = example["first_flexural_frequency_hz"].as_f64().unwrap();
    assert!((f - 4.5).abs() < 1e-9, "{f}");
    assert!((factor(&example, "JTG D60", "vehicle") - 1.250).abs() < 5e-4);
}
