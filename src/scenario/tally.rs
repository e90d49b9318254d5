//! The pipe tally: the measured depth the rig's tally reads, which changes only at a pipe
//! connection (a survey station). One convention for every producer and reader of it: from the
//! truth, the tally after a connection is the tie-in's measured depth plus the depth drilled
//! from it (plus, in a field hole, the depth errors of [`super::depth`]); read back, a change of
//! the tally's value is a connection at that depth.

use super::depth::DepthErrors;
use super::{Trajectory, TruthSample};

/// The tally's measured depth at a connection in `truth` (none between connections): the
/// tie-in's plus the depth drilled from it.
pub fn connection_md(tie_in_md: f64, truth: &TruthSample) -> Option<f64> {
    truth.connection.then_some(tie_in_md + truth.md)
}

/// The tally as formed from the truth, sample by sample.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct PipeTally {
    tie_in_md: f64,
    md: f64,
    /// The field hole's depth errors (none: the exact tally), the connections so far and the
    /// tie-in's height (for the vertical depth of the stretch).
    errors: Option<DepthErrors>,
    connections: usize,
    start_height_m: f64,
}

impl PipeTally {
    /// A tally at the tie-in (`tie_in_md`, the measured depth the truth's `md` counts from),
    /// reading `tie_in_md + start_md` until the first connection.
    pub fn new(tie_in_md: f64, start_md: f64) -> Self {
        PipeTally {
            tie_in_md,
            md: tie_in_md + start_md,
            errors: None,
            connections: 0,
            start_height_m: 0.0,
        }
    }

    /// The rig's tally of `trajectory`'s well: exact in the ideal hole, with the depth errors of
    /// its field effects and field seed otherwise.
    pub fn for_trajectory(trajectory: &Trajectory, tie_in_md: f64) -> Self {
        let initial = trajectory.initial();
        let (field, seed) = trajectory.field();
        PipeTally {
            errors: DepthErrors::draw(field, seed),
            start_height_m: initial.position.height,
            ..PipeTally::new(tie_in_md, initial.md)
        }
    }

    /// The depth errors drawn for this tally, if any.
    pub fn errors(&self) -> Option<&DepthErrors> {
        self.errors.as_ref()
    }

    /// The rig's rate of penetration for the planned `speed_m_s` at `truth`: the plan's set
    /// point scaled by the tally's depth errors (the rig measures the depth it reports).
    pub fn rop_m_s(&self, speed_m_s: f64, truth: &TruthSample) -> f64 {
        match &self.errors {
            None => speed_m_s,
            Some(e) => {
                let tvd = self.start_height_m - truth.position.height;
                speed_m_s * e.rate_factor(truth.md, tvd, truth.angles.inclination.cos())
            }
        }
    }

    /// The tally's value now.
    pub fn md(&self) -> f64 {
        self.md
    }

    /// Takes a truth sample; at a connection the tally moves to the depth drilled and that
    /// depth is returned (the station's measured depth).
    pub fn advance(&mut self, truth: &TruthSample) -> Option<f64> {
        let mut md = connection_md(self.tie_in_md, truth)?;
        self.connections += 1;
        if let Some(e) = &mut self.errors {
            let tvd = self.start_height_m - truth.position.height;
            md += e.error_m(self.connections, truth.md, tvd);
        }
        self.md = md;
        Some(md)
    }
}

/// The reading side: a tally value that differs from the last one read is a connection.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TallyReader {
    last_md: f64,
}

impl TallyReader {
    /// Starts from the value read at initialization (no connection there).
    pub fn new(initial_md: f64) -> Self {
        TallyReader {
            last_md: initial_md,
        }
    }

    /// The connection's measured depth when `md` differs from the last value read.
    pub fn read(&mut self, md: f64) -> Option<f64> {
        (md != self.last_md).then(|| {
            self.last_md = md;
            md
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{Trajectory, TrajectoryParams};

    /// What the tally forms from a well's truth is what its reader takes back, connection for
    /// connection, at the tie-in plus the true depth.
    #[test]
    fn the_reader_finds_every_connection_the_tally_forms() {
        let params = TrajectoryParams {
            duration_s: 1200.0,
            ..TrajectoryParams::default()
        };
        let trajectory = Trajectory::new(params).unwrap();
        let tie_in = 1234.5;
        let mut tally = PipeTally::new(tie_in, trajectory.initial().md);
        let mut reader = TallyReader::new(tally.md());
        let (mut formed, mut read) = (Vec::new(), Vec::new());
        for epoch in trajectory.epochs() {
            if let Some(md) = tally.advance(&epoch.truth) {
                assert_eq!(md, tie_in + epoch.truth.md);
                formed.push(md);
            }
            read.extend(reader.read(tally.md()));
        }
        assert!(formed.len() >= 2, "{formed:?}");
        assert_eq!(formed, read);
        assert!(formed.windows(2).all(|w| w[1] > w[0]));
    }
}
