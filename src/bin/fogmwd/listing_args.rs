//! The listing flags `survey` and `process` share: whose survey is listed, real-time or
//! definitive, and the files it is written to.

use fogmwd::survey::Method;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct ListingArgs {
    /// Method: m1, m2, m3 or m4
    #[arg(long, default_value = "m4")]
    pub method: String,
    /// List the filter's real-time survey instead of the smoothed (definitive) one
    #[arg(long)]
    pub real_time: bool,
    /// Write the listing as CSV here
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Write the listing as JSON here
    #[arg(long)]
    pub json: Option<PathBuf>,
}

impl ListingArgs {
    /// The listed method: any but INS, since a survey needs aiding.
    pub fn method(&self) -> Result<Method, String> {
        Method::parse_aided(&self.method).map_err(|e| format!("{e} [flag --method]"))
    }

    /// How the listing is described in its table and JSON.
    pub fn kind(&self) -> &'static str {
        if self.real_time {
            "real-time filter"
        } else {
            "definitive (smoothed)"
        }
    }
}
