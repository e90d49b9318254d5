use super::*;

#[test]
fn signals_fit_their_message_and_do_not_overlap() {
    for m in message_set() {
        let mut used = vec![false; 8 * m.length];
        for s in &m.signals {
            assert!((1..=64).contains(&s.length), "{}.{}", m.name, s.name);
            for b in s.start_bit..s.start_bit + s.length {
                assert!(
                    !used[b as usize],
                    "{}.{} overlaps at bit {b}",
                    m.name, s.name
                );
                used[b as usize] = true;
            }
            // The physical range is reachable with the signal's bits.
            let (lo, hi) = s.raw_range();
            let (pa, pb) = (s.physical(lo), s.physical(hi));
            let (pmin, pmax) = (pa.min(pb), pa.max(pb));
            let slack = s.scale.abs() * 0.5 + 1e-9 * s.maximum.abs().max(1.0);
            assert!(
                s.minimum >= pmin - slack && s.maximum <= pmax + slack,
                "{}.{}",
                m.name,
                s.name
            );
        }
        assert!(m.fd || m.length == 8, "{}", m.name);
    }
    let ids: std::collections::BTreeSet<_> = message_set().iter().map(|m| m.id).collect();
    assert_eq!(ids.len(), message_set().len());
}

#[test]
fn encode_and_decode_are_inverse_and_signed_values_sign_extend() {
    let m = message(id::RAW_FD).unwrap();
    let values: Vec<(&str, i128)> = m
        .signals
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let (lo, hi) = s.raw_range();
            let v = if s.signed {
                lo + k as i128
            } else {
                hi - k as i128
            };
            (s.name, v)
        })
        .collect();
    let data = m.encode_raw(&values).unwrap();
    let back = m.decode_raw(&data).unwrap();
    for ((n, v), (n2, v2)) in values.iter().zip(&back) {
        assert_eq!((n, v), (n2, v2));
    }
}

#[test]
fn bad_input_is_named_with_the_accepted_range() {
    let m = message(id::SURVEY).unwrap();
    let e = m.decode_raw(&[0; 7]).unwrap_err().to_string();
    assert!(
        e.contains("SURVEY: data length 7 bytes (accepted: exactly 8)"),
        "{e}"
    );
    let e = decode(0x7FF, &[0; 8]).unwrap_err().to_string();
    assert!(
        e.contains("0x7ff is not in the message set") && e.contains("0x300 SURVEY"),
        "{e}"
    );
    let s = m.signal("Inclination").unwrap();
    let e = s.raw_of("SURVEY", 181.0).unwrap_err().to_string();
    assert!(
        e.contains("SURVEY.Inclination: value 181 (accepted: finite, 0 to 180)"),
        "{e}"
    );
    assert!(s.raw_of("SURVEY", f64::NAN).is_err());
    let e = m.encode_raw(&[("Inclination", 0)]).unwrap_err().to_string();
    assert!(
        e.contains("no signal `Azimuth`") || e.contains("Azimuth"),
        "{e}"
    );
    let e = m
        .encode_raw(&[
            ("Inclination", 1 << 18),
            ("Azimuth", 0),
            ("Toolface", 0),
            ("Station", 0),
        ])
        .unwrap_err()
        .to_string();
    assert!(e.contains("SURVEY.Inclination"), "{e}");
}

#[test]
fn the_dbc_names_every_message_and_signal_once() {
    let text = dbc();
    for m in message_set() {
        assert_eq!(
            text.matches(&format!("BO_ {} {}:", m.id, m.name)).count(),
            1
        );
        for s in &m.signals {
            assert!(text.contains(&format!(" SG_ {} : {}|{}@1", s.name, s.start_bit, s.length)));
        }
    }
    assert!(text.contains("BA_ \"VFrameFormat\" BO_ 273 14;"));
}

#[test]
fn a_classic_8_byte_frame_is_at_most_138_bits_with_the_interframe_space() {
    assert_eq!(classic_frame_bits(8), 138);
}
