//! `delta-pid tune --epsilon N`: the ε-constrained method of swarm-opt
//! (`ConstraintHandling::Epsilon`) from the command line. A seeded run is reproducible, named
//! "epsilon" in the JSON, and ends feasible on the log scale; bad uses are exit 2 with one line
//! on stderr.

mod common;

use common::{assert_bad_input, json};

#[test]
fn tune_with_epsilon_is_seeded_feasible_and_named() {
    let args = [
        "tune",
        "--algorithm",
        "lshade",
        "--scale",
        "log",
        "--epsilon",
        "510",
        "--seed",
        "3",
        "--json",
    ];
    let a = json(&args);
    let b = json(&args);
    assert_eq!(a, b, "same seed, same result");
    assert_eq!(a["constraints"], serde_json::json!("epsilon"));
    assert_eq!(a["feasible"], serde_json::json!(true));
    assert!(
        a["cost"].as_f64().is_some_and(|c| c > 0.0 && c < 1.0),
        "{a}"
    );
}

#[test]
fn epsilon_misuse_is_bad_input() {
    assert_bad_input(&["tune", "--epsilon", "0"]);
    assert_bad_input(&["tune", "--epsilon", "x"]);
    assert_bad_input(&["tune", "--epsilon", "500", "--constraints", "resample"]);
    assert_bad_input(&["tune", "--epsilon", "500", "--algorithm", "cmaes"]);
}
