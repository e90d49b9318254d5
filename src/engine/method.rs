//! The methods: which drilling features aid the INS, as data (paper Table 4; docs/algorithms.md §5.9).
//! A method is a row of [`Aiding`]: what is observed at every filter epoch while drilling and
//! while stopped, and at each pipe connection.

use crate::error::ParamError;
use std::fmt;
use std::str::FromStr;

/// Which drilling features aid the INS.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub enum Method {
    Ins,
    M1,
    M2,
    M3,
    /// Ours (beyond the paper): M3 + ZUPT in the stops + the axial speed from the tally.
    M4,
}

impl Method {
    /// Every method, in the order of their codes (the FMU's `method` enumeration items).
    pub const ALL: [Method; 5] = [Method::Ins, Method::M1, Method::M2, Method::M3, Method::M4];

    /// The key used in tables and JSON (`INS`, `M1`, …); the FMU's enumeration item names.
    pub const fn name(self) -> &'static str {
        match self {
            Method::Ins => "INS",
            Method::M1 => "M1",
            Method::M2 => "M2",
            Method::M3 => "M3",
            Method::M4 => "M4",
        }
    }

    /// What aids the INS, in a few words (the FMU's enumeration item descriptions).
    pub const fn summary(self) -> &'static str {
        match self {
            Method::Ins => "free INS, no aiding",
            Method::M1 => "ZUPT in the stops (paper M1)",
            Method::M2 => "pipe speed from the stand length (paper M2)",
            Method::M3 => "NHC while drilling + minimum-curvature stations (paper M3)",
            Method::M4 => {
                "ours: M3 with along-hole stations + ZUPT in the stops + the axial speed from the tally"
            }
        }
    }

    /// The method's code: its position in [`Method::ALL`] (the FMU's `method` value).
    pub const fn code(self) -> i32 {
        self as i32
    }

    /// The method of a code, `None` outside `0 ..= ALL.len() - 1`.
    pub fn from_code(code: i32) -> Option<Method> {
        usize::try_from(code)
            .ok()
            .and_then(|i| Method::ALL.get(i).copied())
    }

    /// The accepted names, for messages: `INS, M1, M2, M3, M4`.
    pub fn names() -> String {
        Method::ALL.map(Method::name).join(", ")
    }

    /// A method that aids the INS (a survey needs aiding): any but `INS`.
    pub fn parse_aided(s: &str) -> Result<Method, ParamError> {
        let aided = || {
            let names: Vec<_> = Method::ALL[1..].iter().map(|m| m.name()).collect();
            format!("one of {}: a survey needs aiding", names.join(", "))
        };
        match s.parse::<Method>() {
            Ok(Method::Ins) | Err(_) => Err(ParamError::new("method", s, aided())),
            Ok(m) => Ok(m),
        }
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Method {
    type Err = ParamError;
    fn from_str(s: &str) -> Result<Self, ParamError> {
        Method::ALL
            .into_iter()
            .find(|m| m.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| ParamError::new("method", s, format!("one of {}", Method::names())))
    }
}

/// What aids the INS at a filter epoch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EpochAid {
    None,
    /// Zero velocity ([`crate::aiding::Zupt`]).
    Zupt,
    /// Zero lateral body velocity ([`crate::aiding::NonHolonomic`]).
    NonHolonomic,
    /// Body velocity `[0, v̄, 0]`, `v̄` the last stand's length over the time between its
    /// connections (M2; nothing before the first connection).
    StandSpeed,
    /// Body velocity `[0, v̄_d, 0]`, `v̄_d` the last stand's tally length over its drilling time,
    /// before the first connection the rig's rate of penetration (M4; the NHC alone without
    /// either).
    AxialSpeed,
}

/// What aids the INS at a pipe connection.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StationAid {
    None,
    /// The minimum-curvature station's position, the chain's error as growing measurement
    /// noise ([`crate::aiding::StationPosition`]).
    Position,
    /// Its along-hole position against the chain's error state
    /// ([`crate::aiding::StationAlongHole`]).
    AlongHole,
}

/// One method's row: the observations that apply when.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Aiding {
    pub drilling: EpochAid,
    pub stopped: EpochAid,
    pub connection: StationAid,
    /// The chain's position error is a state of the filter ([`crate::filter::model::CHAIN`]):
    /// it starts as the tie-in's error, each stand adds its noise and the feedback corrects it.
    pub chain_state: bool,
}

impl Aiding {
    /// No aiding at all (the INS row).
    pub const fn none() -> Self {
        Aiding {
            drilling: EpochAid::None,
            stopped: EpochAid::None,
            connection: StationAid::None,
            chain_state: false,
        }
    }
}

impl Method {
    /// The method's row of the table.
    pub const fn aiding(self) -> Aiding {
        use EpochAid as E;
        let (drilling, stopped, connection, chain_state) = match self {
            Method::Ins => (E::None, E::None, StationAid::None, false),
            Method::M1 => (E::None, E::Zupt, StationAid::None, false),
            Method::M2 => (E::StandSpeed, E::StandSpeed, StationAid::None, false),
            Method::M3 => (E::NonHolonomic, E::None, StationAid::Position, false),
            Method::M4 => (E::AxialSpeed, E::Zupt, StationAid::AlongHole, true),
        };
        Aiding {
            drilling,
            stopped,
            connection,
            chain_state,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_every_method_has_a_row() {
        for m in Method::ALL {
            assert_eq!(m.name().parse::<Method>().unwrap(), m);
            let a = m.aiding();
            assert_eq!(a.chain_state, a.connection == StationAid::AlongHole);
        }
        assert!("M9".parse::<Method>().is_err());
        assert_eq!(Method::parse_aided("m4").unwrap(), Method::M4);
        let e = Method::parse_aided("ins").unwrap_err();
        assert!(e.accepted.contains("M1, M2, M3, M4"), "{e}");
    }

    #[test]
    fn codes_are_positions_and_round_trip() {
        for (i, m) in Method::ALL.into_iter().enumerate() {
            assert_eq!(m.code(), i as i32);
            assert_eq!(Method::from_code(m.code()), Some(m));
        }
        assert_eq!(Method::from_code(-1), None);
        assert_eq!(Method::from_code(Method::ALL.len() as i32), None);
    }

    #[test]
    fn the_table_is_the_papers_table_4_and_ours() {
        assert_eq!(Method::Ins.aiding().drilling, EpochAid::None);
        assert_eq!(Method::M1.aiding().stopped, EpochAid::Zupt);
        assert_eq!(Method::M3.aiding().connection, StationAid::Position);
        assert_eq!(Method::M4.aiding().drilling, EpochAid::AxialSpeed);
        assert_eq!(Method::M4.aiding().stopped, EpochAid::Zupt);
    }
}
