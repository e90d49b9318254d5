//! `fogmwd fmu`: builds and packs the FMI 2.0 co-simulation FMU `target/fmu/FogMwd.fmu`
//! (FMI 2.0 §2.3 archive layout), or with `--model DrillModel` the drilling-model FMU
//! `target/fmu/DrillModel.fmu` (`modelDescription.xml` from `drillmodel/modelDescription.xml`,
//! `binaries/linux64/DrillModel.so` from the `fogmwd-drillmodel` crate, its documentation):
//!
//! ```text
//! modelDescription.xml          the checked-in modelDescription/modelDescription.xml
//! binaries/linux64/FogMwd.so    the `fogmwd-fmu` cdylib (built here with cargo unless --no-build)
//! resources/noise_default.txt   synthetic still-tool noise in the recorded format, generated here
//! documentation/index.html      what the FMU does, its variables and its time semantics
//! ```
//!
//! The XML is the file a test in `fmu/` checks against the variable table, and the library is
//! built from the same tree, so the GUID in the XML is the one the binary accepts. The default
//! noise file is the project's own (`fogmwd noise --model paper --seed 1`, 120 s): recordings of
//! real units are the user's, pointed at through `sensor.noiseFile`.

use crate::noise::still_tool_noise;
use fogmwd::sensor::{SensorErrorParams, SensorModel};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use zip::write::SimpleFileOptions;

/// The repository the binary was built from (the workspace root).
const REPO: &str = env!("CARGO_MANIFEST_DIR");
const MODEL_DESCRIPTION: &str = include_str!("../../../modelDescription/modelDescription.xml");
const DRILL_MODEL_DESCRIPTION: &str = include_str!("../../../drillmodel/modelDescription.xml");
const NOISE_FILE: &str = "noise_default.txt";
const NOISE_DURATION_S: f64 = 120.0;

/// The workspace's FMUs.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FmuModel {
    /// The surveying unit (the `fogmwd-fmu` crate)
    #[value(name = "FogMwd")]
    FogMwd,
    /// The drilling model that drives it in examples/coupled (the `fogmwd-drillmodel` crate)
    #[value(name = "DrillModel")]
    DrillModel,
}

impl FmuModel {
    /// (model identifier, cargo package, modelDescription.xml)
    fn parts(self) -> (&'static str, &'static str, &'static str) {
        match self {
            FmuModel::FogMwd => ("FogMwd", "fogmwd-fmu", MODEL_DESCRIPTION),
            FmuModel::DrillModel => ("DrillModel", "fogmwd-drillmodel", DRILL_MODEL_DESCRIPTION),
        }
    }
}

#[derive(clap::Args)]
pub struct FmuArgs {
    /// Which FMU to pack
    #[arg(long, value_enum, default_value = "FogMwd")]
    pub model: FmuModel,
    /// Where to write the FMU (default: target/fmu/<model>.fmu in the repository)
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Do not run `cargo build --release -p <the model's crate>`; pack the library already built
    #[arg(long)]
    pub no_build: bool,
}

fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(REPO).join("target"))
}

pub fn run(args: &FmuArgs) -> Result<(), String> {
    let (id, package, description) = args.model.parts();
    if !args.no_build {
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let status = Command::new(&cargo)
            .args(["build", "--release", "-p", package])
            .current_dir(REPO)
            .status()
            .map_err(|e| format!("running {cargo} build: {e} (or use --no-build)"))?;
        if !status.success() {
            return Err(format!(
                "{cargo} build --release -p {package} failed ({status})"
            ));
        }
    }
    let lib = target_dir().join("release").join(format!("lib{id}.so"));
    let binary = std::fs::read(&lib)
        .map_err(|e| format!("reading the FMU library {}: {e}", lib.display()))?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| target_dir().join("fmu").join(format!("{id}.fmu")));
    let so_entry = format!("binaries/linux64/{id}.so");
    if args.model == FmuModel::DrillModel {
        let entries: [(&str, &[u8]); 3] = [
            ("modelDescription.xml", description.as_bytes()),
            (&so_entry, &binary),
            ("documentation/index.html", DRILL_DOCUMENTATION.as_bytes()),
        ];
        return write_fmu(&out, &entries);
    }

    let mut params = SensorErrorParams::paper();
    params.sample_rate_hz = 100.0;
    let mut model = SensorModel::new(params, 1).map_err(|e| e.to_string())?;
    let noise = still_tool_noise(
        &mut model,
        NOISE_DURATION_S,
        100.0,
        "fogmwd noise --model paper --seed 1 (the FMU's default noise file)".into(),
    );
    let mut noise_text = Vec::new();
    noise
        .write(&mut noise_text)
        .map_err(|e| format!("writing the noise file: {e}"))?;

    let noise_entry = format!("resources/{NOISE_FILE}");
    let entries: [(&str, &[u8]); 4] = [
        ("modelDescription.xml", description.as_bytes()),
        (&so_entry, &binary),
        (&noise_entry, &noise_text),
        ("documentation/index.html", DOCUMENTATION.as_bytes()),
    ];
    write_fmu(&out, &entries)
}

/// Writes the archive (deflated entries, in the order given).
fn write_fmu(out: &Path, entries: &[(&str, &[u8])]) -> Result<(), String> {
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("creating {}: {e}", dir.display()))?;
    }
    let file =
        std::fs::File::create(out).map_err(|e| format!("creating {}: {e}", out.display()))?;
    let mut zip = zip::ZipWriter::new(std::io::BufWriter::new(file));
    let opts = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    for &(name, bytes) in entries {
        zip.start_file(name, opts)
            .and_then(|_| zip.write_all(bytes).map_err(Into::into))
            .map_err(|e| format!("writing {name} into {}: {e}", out.display()))?;
    }
    zip.finish()
        .map_err(|e| format!("finishing {}: {e}", out.display()))?;
    eprintln!("fogmwd: wrote {}", out.display());
    Ok(())
}

const DRILL_DOCUMENTATION: &str = r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>DrillModel FMU</title></head>
<body>
<h1>DrillModel: a drilling plan as the bottom-hole assembly's true motion (FMI 2.0 co-simulation)</h1>
<p>The parameters are a drilling plan: the tie-in (<code>initial.*</code>, named as FogMwd's),
build and turn rates per 30 m, rate of penetration, stand length (a pipe connection at the start
of each stop), connection and ramp durations, string rotation, toolface indexing at connections
(<code>plan.toolfaceIndex</code>, <code>plan.toolfaceIndexDuration</code>), and the plan's duration. The
kinematics are FogMwd's own trajectory generator, so the default plan is the paper's standard
well (35&deg; N, 116&deg; E, h = &minus;1000 m, inclination 20&deg; to 50&deg;, 2 m/min, a
connection every 10 m, 5100 s).</p>
<p>The outputs are FogMwd's external-mode inputs, wired name for name:
<code>imu.angularRate[1..3]</code> (rad/s) and <code>imu.specificForce[1..3]</code> (m/s&sup2;),
the ideal body rate and specific force as the mean over the last communication step;
<code>tally.md</code> (changes at each connection) and <code>drilling</code>; plus the truth at the
end of the step (<code>truth.*</code>) and <code>connection</code>, true in the step of a
connection.</p>
<h2>Time</h2>
<p>Whole samples at <code>sampleRate</code>, as FogMwd: a step generates every sample ending at or
before <code>t + h</code>. With <code>h</code> one sample period (the natural coupling, 0.01 s) the
outputs are that sample exactly; a longer step outputs the mean of its samples, which FogMwd then
holds over the step. Step the drilling model first, then FogMwd over the same interval.
Stepping past <code>plan.duration</code> returns fmi2Discard with the outputs at its end.</p>
</body></html>
"#;

const DOCUMENTATION: &str = r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>FogMwd FMU</title></head>
<body>
<h1>FogMwd: FOG measurement-while-drilling surveying (FMI 2.0 co-simulation)</h1>
<p>The FMU runs the FogMwd engine: a strapdown INS on fibre-optic gyros aided by drilling
features (method 0 free INS, 1 = M1 ZUPT while stopped, 2 = M2 pipe-speed velocity, 3 = M3
non-holonomic constraint plus minimum-curvature station positions at pipe connections).</p>
<h2>Sources</h2>
<ul>
<li><code>source = 1</code> (default): the built-in standard trajectory (35&deg; N, 116&deg; E,
h = &minus;1000 m, inclination 20&deg; to 50&deg;, 2 m/min, a pipe connection every 10 m, 5100 s).
No inputs are needed; the truth, the errors and the running maxima of the absolute errors are
outputs. The maxima are taken over every sensor sample, so a master sampling at any interval
still sees the true maxima.</li>
<li><code>source = 0</code>: external inputs <code>imu.angularRate[1..3]</code> (rad/s),
<code>imu.specificForce[1..3]</code> (m/s&sup2;), <code>drilling</code> and <code>tally.md</code>
(a change of the tally's measured depth is a pipe connection). With
<code>sensor.enabled = true</code> the inputs are the true motion and the sensor model is applied
inside; with <code>false</code> they are raw sensor readings.</li>
</ul>
<h2>Time</h2>
<p>The FMU integrates whole sensor samples at <code>sampleRate</code> (100 Hz): a step
<code>doStep(t, h)</code> integrates every sample ending at or before <code>t + h</code>. When
<code>h</code> is not a multiple of the sample period the fractional remainder is carried to the
next step, and the outputs at <code>t + h</code> are those of the last whole sample; the sample
sequence is the same whatever the communication steps. Inputs are held over each step (the
values set before <code>doStep</code>), so the sample over (t<sub>k&minus;1</sub>, t<sub>k</sub>]
uses the inputs of the step that contains it. Variable steps are allowed; <code>h &le; 0</code> and
a communication point other than the end of the previous step are refused with fmi2Error.
Stepping past the end of the built-in trajectory returns fmi2Discard with the outputs at its end.</p>
<h2>Sensor errors</h2>
<p><code>sensor.noise</code>: 0 none, 1 fixed biases only, 2 synthetic noise of the paper's
Table 3 from <code>sensor.seed</code> (default), 3 a recorded-noise file
<code>sensor.noiseFile</code> (a relative name is looked up in this FMU's
<code>resources/</code>, which holds <code>noise_default.txt</code>, synthetic noise made by
<code>fogmwd noise</code>; point it at an absolute path to replay a recording of your own).</p>
<h2>State</h2>
<p>fmi2GetFMUstate / fmi2SetFMUstate restore the simulation exactly; the serialized state is a
versioned, checksummed encoding that refuses bytes from elsewhere.</p>
<p>Every variable, with its unit, range and description, is in <code>modelDescription.xml</code>.</p>
</body></html>
"#;
