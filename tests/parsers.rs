//! Fuzzing the parsers with random input: they return errors, never panic, and what they accept
//! round-trips.

use std::path::Path;

use proptest::prelude::*;
use stablegrasp::{Design, Param, RawDesign};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn set_arguments_never_panic(arg in ".{0,40}") {
        let mut raw = RawDesign::default();
        if raw.apply_set(&arg).is_ok() {
            let _ = Design::try_from(&raw);
        }
    }

    #[test]
    fn set_arguments_with_known_keys_never_panic(
        key in prop::sample::select(Param::ALL.to_vec()),
        value in prop_oneof![
            any::<f64>().prop_map(|v| v.to_string()),
            Just("inf".to_string()), Just("none".to_string()), Just("-inf".to_string()),
            "[-+0-9.eE]{0,12}",
        ],
    ) {
        let mut raw = RawDesign::default();
        let arg = format!("{}={value}", key.symbol());
        if raw.apply_set(&arg).is_ok() {
            // Whatever is accepted is a design whose equilibria can be searched.
            if let Ok(d) = Design::try_from(&raw) {
                let _ = stablegrasp::find_equilibria(&d);
            }
        }
    }

    #[test]
    fn toml_files_never_panic(text in "(([a-zA-Z_0-9]{1,12}) ?= ?([-0-9.e]{1,8}|\"[a-z]{0,5}\"|\\[1\\]|true)?\n){0,6}") {
        let mut raw = RawDesign::default();
        let _ = raw.apply_toml(Path::new("fuzz.toml"), &text);
    }

    #[test]
    fn arbitrary_bytes_as_toml_never_panic(text in "\\PC{0,80}") {
        let mut raw = RawDesign::default();
        let _ = raw.apply_toml(Path::new("fuzz.toml"), &text);
    }

    #[test]
    fn accepted_values_round_trip(v in -1e6..1e6f64) {
        let mut raw = RawDesign::default();
        raw.apply_set(&format!("L1={v}")).unwrap();
        if let Ok(d) = Design::try_from(&raw) {
            prop_assert_eq!(d.l1(), v);
        } else {
            prop_assert!(v <= 0.0);
        }
    }
}
