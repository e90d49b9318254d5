//! The field states' position consistency under the depth errors (issue 21): M4's station NEES
//! over 20 seeds with the field hole's depth effect alone (`--scenario field --field-effects
//! depth --consistency`). The first course from the exact tie-in depth carries the depth
//! reference error (0.35 m at the preset); a drilling speed taken from it biased the next stand's
//! axial speed by `e_ref/T`, which the filter's white speed noise does not describe: the
//! along-hole error at the second station was three times its 1σ (average NEES 5.6 against the
//! interval's 4.17).

mod common;

use fogmwd::montecarlo::station_nees;
use fogmwd::scenario::field::{FieldEffect, Scenario};

#[test]
fn m4_position_nees_under_the_depth_errors_is_never_above_the_95_percent_interval() {
    let field = Scenario::Field.params().only(&[FieldEffect::Depth]);
    let nees = station_nees(&common::m4_field_runs(field, 20, |_| {}));
    let hi = nees[0].upper;
    for s in &nees {
        println!("MD {:>5.1} m: position {:.3}", s.md_m, s.position);
    }
    assert_eq!(nees.len(), 14);
    let over: Vec<_> = nees
        .iter()
        .filter(|s| s.position > hi || !s.position.is_finite())
        .map(|s| s.md_m)
        .collect();
    assert!(
        over.is_empty(),
        "position NEES above {hi:.3} at MD {over:?}"
    );
}
