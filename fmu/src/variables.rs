//! The FMU's variable table: the one source of truth for value references, names, causality,
//! units and start values. `modelDescription.xml` is generated from it ([`model_description`]);
//! a test regenerates the checked-in `modelDescription/modelDescription.xml` and compares, so the
//! two never drift (one place owns each convention).
//!
//! Names follow the FMI 2.0 structured naming convention (§2.2.9, `variableNamingConvention =
//! "structured"`): dots for hierarchy, `[i]` (1-based) for array elements. Angles cross the
//! boundary in degrees, everything else in SI; the unit is on every Real.

use fmi2::description::units;
use fmi2::{variables, EnumItem, Enumeration, Unit};
pub use fmi2::{Causality, Start, Ty, Var, Variability};
use fogmwd::scenario::field as F;
use fogmwd::scenario::spec as P;
use fogmwd::survey::Method;

const INF: f64 = f64::INFINITY;

use Start::{Boolean as B, Integer as I, None as NO, Real as R, String as S};

variables! {
    // ---- parameters (fixed: set before ExitInitializationMode) ----
    METHOD = "method", Integer, Parameter, Fixed, "", I(Method::M3.code()), [0.0, LAST_METHOD],
        "Aiding method: an item of the Method type (its value the code, its name the method's in fogmwd simulate and the campaigns)";
    SOURCE = "source", Integer, Parameter, Fixed, "", I(1), [0.0, 2.0],
        "Where the motion comes from: 0 = external inputs, 1 = the built-in standard trajectory (truth, errors and maxima outputs), 2 = FPGA frames (one 58-byte frame per communication step in frame.word[1..15]; raw sensor readings, sensor model bypassed; timing checked)";
    SENSOR_ENABLED = "sensor.enabled", Boolean, Parameter, Fixed, "", B(true), [0.0, 1.0],
        "true: the sensor error model turns the true motion into sensor readings; false: the inputs are raw sensor readings (model bypassed)";
    SENSOR_NOISE = "sensor.noise", Integer, Parameter, Fixed, "", I(2), [0.0, 3.0],
        "Sensor errors (as fogmwd simulate --noise): 0 = none, 1 = fixed biases only, 2 = synthetic noise (paper Table 3) + fixed biases from sensor.seed, 3 = recorded noise file + fixed biases";
    SENSOR_SEED = "sensor.seed", Integer, Parameter, Fixed, "", I(1), [0.0, 2147483647.0],
        "Seed of the synthetic noise";
    SENSOR_NOISE_FILE = "sensor.noiseFile", String, Parameter, Fixed, "", S("noise_default.txt"), [-INF, INF],
        "Recorded-noise file (fogmwd recorded format); a relative path is taken in the FMU's resources/ folder";
    SAMPLE_RATE = spec P::SAMPLE_RATE, Parameter, Fixed;
    INITIAL_LATITUDE = spec P::START_LATITUDE, Parameter, Fixed;
    INITIAL_LONGITUDE = spec P::START_LONGITUDE, Parameter, Fixed;
    INITIAL_HEIGHT = spec P::START_HEIGHT, Parameter, Fixed;
    INITIAL_INCLINATION = spec P::START_INCLINATION, Parameter, Fixed;
    INITIAL_AZIMUTH = spec P::START_AZIMUTH, Parameter, Fixed;
    INITIAL_TOOLFACE = spec P::START_TOOLFACE, Parameter, Fixed;
    INITIAL_MD = spec P::TIE_IN_MD, Parameter, Fixed;
    INITIAL_VEL_E = "initial.velocity[1]", Real, Parameter, Fixed, "m/s", R(0.0), [-10.0, 10.0],
        "External mode: velocity at the tie-in, east (the built-in trajectory starts with its own)";
    INITIAL_VEL_N = "initial.velocity[2]", Real, Parameter, Fixed, "m/s", R(0.0), [-10.0, 10.0],
        "External mode: velocity at the tie-in, north";
    INITIAL_VEL_U = "initial.velocity[3]", Real, Parameter, Fixed, "m/s", R(0.0), [-10.0, 10.0],
        "External mode: velocity at the tie-in, up";
    PIPE_LENGTH = spec P::STAND_LENGTH, Parameter, Fixed;
    DURATION = spec P::DURATION, Parameter, Fixed;
    GYRO_BIAS = "sensor.gyro.constantBias", Real, Parameter, Fixed, "deg/h", R(0.2), [-100.0, 100.0],
        "Fixed FOG bias on every axis (paper section 4.2: 0.2 deg/h)";
    ACCEL_BIAS = "sensor.accel.constantBias", Real, Parameter, Fixed, "m/s2", R(1.0e-3), [-1.0, 1.0],
        "Fixed accelerometer bias on every axis (paper section 4.2: 1.0e-3 m/s2)";
    GYRO_NOISE_SCALE = "sensor.gyro.noiseScale", Real, Parameter, Fixed, "1", R(1.0), [0.0, 1000.0],
        "Multiplier on the synthetic FOG noise below (angle random walk and bias instability)";
    ACCEL_NOISE_SCALE = "sensor.accel.noiseScale", Real, Parameter, Fixed, "1", R(1.0), [0.0, 1000.0],
        "Multiplier on the synthetic accelerometer noise below";
    GYRO_ARW_X = "sensor.gyro.arw[1]", Real, Parameter, Fixed, "deg/h0.5", R(0.0198), [0.0, 100.0],
        "Synthetic noise: FOG angle random walk, x (paper Table 3: 0.0198 deg/sqrt(h))";
    GYRO_ARW_Y = "sensor.gyro.arw[2]", Real, Parameter, Fixed, "deg/h0.5", R(0.0232), [0.0, 100.0],
        "Synthetic noise: FOG angle random walk, y (paper Table 3: 0.0232 deg/sqrt(h))";
    GYRO_ARW_Z = "sensor.gyro.arw[3]", Real, Parameter, Fixed, "deg/h0.5", R(0.0193), [0.0, 100.0],
        "Synthetic noise: FOG angle random walk, z (paper Table 3: 0.0193 deg/sqrt(h))";
    GYRO_BI_X = "sensor.gyro.biasInstability[1]", Real, Parameter, Fixed, "deg/h", R(0.21911313397974677), [0.0, 1000.0],
        "Synthetic noise: stationary 1 sigma of the FOG's Gauss-Markov bias, x (default: Table 3's 0.287 deg/h bias stability over 30 s averages, with the ARW)";
    GYRO_BI_Y = "sensor.gyro.biasInstability[2]", Real, Parameter, Fixed, "deg/h", R(0.23429019597748982), [0.0, 1000.0],
        "Synthetic noise: Gauss-Markov FOG bias 1 sigma, y (default from Table 3's 0.324 deg/h)";
    GYRO_BI_Z = "sensor.gyro.biasInstability[3]", Real, Parameter, Fixed, "deg/h", R(0.28776256040098536), [0.0, 1000.0],
        "Synthetic noise: Gauss-Markov FOG bias 1 sigma, z (default from Table 3's 0.325 deg/h)";
    GYRO_BI_TIME = "sensor.gyro.biasCorrelationTime", Real, Parameter, Fixed, "s", R(30.0), [0.01, 1.0e7],
        "Synthetic noise: correlation time of the FOG Gauss-Markov biases (all axes)";
    ACCEL_VRW_X = "sensor.accel.vrw[1]", Real, Parameter, Fixed, "m/s/s0.5", R(3.46e-5), [0.0, 1.0],
        "Synthetic noise: accelerometer white noise as velocity random walk, x (Table 3: 3.46e-4 m/s2 1 sigma at 100 Hz)";
    ACCEL_VRW_Y = "sensor.accel.vrw[2]", Real, Parameter, Fixed, "m/s/s0.5", R(6.26e-5), [0.0, 1.0],
        "Synthetic noise: accelerometer velocity random walk, y (Table 3: 6.26e-4 m/s2 at 100 Hz)";
    ACCEL_VRW_Z = "sensor.accel.vrw[3]", Real, Parameter, Fixed, "m/s/s0.5", R(7.68e-5), [0.0, 1.0],
        "Synthetic noise: accelerometer velocity random walk, z (Table 3: 7.68e-4 m/s2 at 100 Hz)";
    FILTER_RATE = "filter.rate", Real, Parameter, Fixed, "Hz", R(10.0), [0.001, 1000.0],
        "Covariance propagation and aiding rate";
    FILTER_ZUPT_SIGMA = "filter.zuptSigma", Real, Parameter, Fixed, "m/s", R(1.0e-3), [1.0e-9, 1.0e6],
        "ZUPT measurement noise (1 sigma)";
    FILTER_NHC_SIGMA = "filter.nhcSigma", Real, Parameter, Fixed, "m/s", R(5.0e-3), [1.0e-9, 1.0e6],
        "Non-holonomic constraint measurement noise (1 sigma)";
    FILTER_TALLY_SIGMA = "filter.tallySigma", Real, Parameter, Fixed, "m", R(5.0e-3), [1.0e-9, 1.0e6],
        "Measurement error of one pipe in the tally (1 sigma)";
    FILTER_GATE_SCALE = "filter.gateScale", Real, Parameter, Fixed, "1", R(1.0), [1.0e-9, 1.0e6],
        "Scale of the innovation gate (1 = the chi-square quantile at 1 - 1e-4)";

    // ---- inputs (held over each communication step) ----
    RATE_X = "imu.angularRate[1]", Real, Input, Continuous, "rad/s", R(0.0), [-20.0, 20.0],
        "External mode: body angular rate omega_ib^b, x (true motion, or the raw reading when sensor.enabled = false)";
    RATE_Y = "imu.angularRate[2]", Real, Input, Continuous, "rad/s", R(0.0), [-20.0, 20.0],
        "External mode: body angular rate, y (the tool axis, down-hole)";
    RATE_Z = "imu.angularRate[3]", Real, Input, Continuous, "rad/s", R(0.0), [-20.0, 20.0],
        "External mode: body angular rate, z (the high side at toolface 0)";
    FORCE_X = "imu.specificForce[1]", Real, Input, Continuous, "m/s2", R(0.0), [-196.133, 196.133],
        "External mode: body specific force f^b, x (true motion, or the raw reading when sensor.enabled = false)";
    FORCE_Y = "imu.specificForce[2]", Real, Input, Continuous, "m/s2", R(0.0), [-196.133, 196.133],
        "External mode: body specific force, y (the tool axis, down-hole)";
    FORCE_Z = "imu.specificForce[3]", Real, Input, Continuous, "m/s2", R(0.0), [-196.133, 196.133],
        "External mode: body specific force, z (the high side at toolface 0)";
    TALLY_MD = "tally.md", Real, Input, Continuous, "m", R(0.0), [0.0, 20000.0],
        "External mode: measured depth of the pipe tally; a change is a pipe connection (survey station) at the first sample of the step";
    ROP = "drilling.rop", Real, Input, Continuous, "m/s", R(0.0), [0.0, 1.0],
        "External mode: the rig's rate of penetration while drilling (0 = not known); M4 uses it until the pipe tally has given a stand's drilling speed";
    DRILLING = "drilling.active", Boolean, Input, Discrete, "", B(false), [0.0, 1.0],
        "External mode: true while drilling (string moving), false while stopped (named drilling before version 0.2.0: a name may not be both a variable and the parent of drilling.rop)";
    FRAME_W1 = "frame.word[1]", Integer, Input, Discrete, "", I(0), [-2147483648.0, 2147483647.0],
        "Frames mode: bytes 0-3 of the frame of this step, little-endian";
    FRAME_W2 = "frame.word[2]", Integer, Input, Discrete, "", I(0), [-2147483648.0, 2147483647.0],
        "Frames mode: bytes 4-7 of the frame of this step, little-endian";
    FRAME_W3 = "frame.word[3]", Integer, Input, Discrete, "", I(0), [-2147483648.0, 2147483647.0],
        "Frames mode: bytes 8-11 of the frame of this step, little-endian";
    FRAME_W4 = "frame.word[4]", Integer, Input, Discrete, "", I(0), [-2147483648.0, 2147483647.0],
        "Frames mode: bytes 12-15 of the frame of this step, little-endian";
    FRAME_W5 = "frame.word[5]", Integer, Input, Discrete, "", I(0), [-2147483648.0, 2147483647.0],
        "Frames mode: bytes 16-19 of the frame of this step, little-endian";
    FRAME_W6 = "frame.word[6]", Integer, Input, Discrete, "", I(0), [-2147483648.0, 2147483647.0],
        "Frames mode: bytes 20-23 of the frame of this step, little-endian";
    FRAME_W7 = "frame.word[7]", Integer, Input, Discrete, "", I(0), [-2147483648.0, 2147483647.0],
        "Frames mode: bytes 24-27 of the frame of this step, little-endian";
    FRAME_W8 = "frame.word[8]", Integer, Input, Discrete, "", I(0), [-2147483648.0, 2147483647.0],
        "Frames mode: bytes 28-31 of the frame of this step, little-endian";
    FRAME_W9 = "frame.word[9]", Integer, Input, Discrete, "", I(0), [-2147483648.0, 2147483647.0],
        "Frames mode: bytes 32-35 of the frame of this step, little-endian";
    FRAME_W10 = "frame.word[10]", Integer, Input, Discrete, "", I(0), [-2147483648.0, 2147483647.0],
        "Frames mode: bytes 36-39 of the frame of this step, little-endian";
    FRAME_W11 = "frame.word[11]", Integer, Input, Discrete, "", I(0), [-2147483648.0, 2147483647.0],
        "Frames mode: bytes 40-43 of the frame of this step, little-endian";
    FRAME_W12 = "frame.word[12]", Integer, Input, Discrete, "", I(0), [-2147483648.0, 2147483647.0],
        "Frames mode: bytes 44-47 of the frame of this step, little-endian";
    FRAME_W13 = "frame.word[13]", Integer, Input, Discrete, "", I(0), [-2147483648.0, 2147483647.0],
        "Frames mode: bytes 48-51 of the frame of this step, little-endian";
    FRAME_W14 = "frame.word[14]", Integer, Input, Discrete, "", I(0), [-2147483648.0, 2147483647.0],
        "Frames mode: bytes 52-55 of the frame of this step, little-endian";
    FRAME_W15 = "frame.word[15]", Integer, Input, Discrete, "", I(0), [-2147483648.0, 2147483647.0],
        "Frames mode: bytes 56-57 of the frame of this step, little-endian (high half unused)";

    // ---- outputs: the solution ----
    LATITUDE = "latitude", Real, Output, Continuous, "deg", NO, [-INF, INF], "Estimated latitude";
    LONGITUDE = "longitude", Real, Output, Continuous, "deg", NO, [-INF, INF], "Estimated longitude";
    HEIGHT = "height", Real, Output, Continuous, "m", NO, [-INF, INF], "Estimated height above the WGS-84 ellipsoid";
    VEL_E = "velocity[1]", Real, Output, Continuous, "m/s", NO, [-INF, INF], "Estimated velocity, east";
    VEL_N = "velocity[2]", Real, Output, Continuous, "m/s", NO, [-INF, INF], "Estimated velocity, north";
    VEL_U = "velocity[3]", Real, Output, Continuous, "m/s", NO, [-INF, INF], "Estimated velocity, up";
    INCLINATION = "inclination", Real, Output, Continuous, "deg", NO, [-INF, INF], "Estimated inclination";
    AZIMUTH = "azimuth", Real, Output, Continuous, "deg", NO, [-INF, INF], "Estimated azimuth";
    TOOLFACE = "toolface", Real, Output, Continuous, "deg", NO, [-INF, INF], "Estimated toolface";
    OFFSET_N = "offset.north", Real, Output, Continuous, "m", NO, [-INF, INF], "Estimated north displacement from the tie-in";
    OFFSET_E = "offset.east", Real, Output, Continuous, "m", NO, [-INF, INF], "Estimated east displacement from the tie-in";
    OFFSET_TVD = "offset.tvd", Real, Output, Continuous, "m", NO, [-INF, INF], "Estimated true vertical depth below the tie-in";
    GYRO_BIAS_X = "estimate.gyroBias[1]", Real, Output, Continuous, "deg/h", NO, [-INF, INF], "Estimated FOG bias, x";
    GYRO_BIAS_Y = "estimate.gyroBias[2]", Real, Output, Continuous, "deg/h", NO, [-INF, INF], "Estimated FOG bias, y";
    GYRO_BIAS_Z = "estimate.gyroBias[3]", Real, Output, Continuous, "deg/h", NO, [-INF, INF], "Estimated FOG bias, z";
    ACCEL_BIAS_X = "estimate.accelBias[1]", Real, Output, Continuous, "m/s2", NO, [-INF, INF], "Estimated accelerometer bias, x";
    ACCEL_BIAS_Y = "estimate.accelBias[2]", Real, Output, Continuous, "m/s2", NO, [-INF, INF], "Estimated accelerometer bias, y";
    ACCEL_BIAS_Z = "estimate.accelBias[3]", Real, Output, Continuous, "m/s2", NO, [-INF, INF], "Estimated accelerometer bias, z";
    SIGMA_POS_E = "sigma.position[1]", Real, Output, Continuous, "m", NO, [-INF, INF], "1 sigma of the position, east";
    SIGMA_POS_N = "sigma.position[2]", Real, Output, Continuous, "m", NO, [-INF, INF], "1 sigma of the position, north";
    SIGMA_POS_U = "sigma.position[3]", Real, Output, Continuous, "m", NO, [-INF, INF], "1 sigma of the position, up";
    SIGMA_ATT_E = "sigma.attitude[1]", Real, Output, Continuous, "deg", NO, [-INF, INF], "1 sigma of the misalignment, east";
    SIGMA_ATT_N = "sigma.attitude[2]", Real, Output, Continuous, "deg", NO, [-INF, INF], "1 sigma of the misalignment, north";
    SIGMA_ATT_U = "sigma.attitude[3]", Real, Output, Continuous, "deg", NO, [-INF, INF], "1 sigma of the misalignment, up";
    READING_GYRO_X = "reading.angularRate[1]", Real, Output, Continuous, "rad/s", NO, [-INF, INF], "Sensor reading of the last sample (after the sensor model), gyro x";
    READING_GYRO_Y = "reading.angularRate[2]", Real, Output, Continuous, "rad/s", NO, [-INF, INF], "Sensor reading of the last sample, gyro y";
    READING_GYRO_Z = "reading.angularRate[3]", Real, Output, Continuous, "rad/s", NO, [-INF, INF], "Sensor reading of the last sample, gyro z";
    READING_ACCEL_X = "reading.specificForce[1]", Real, Output, Continuous, "m/s2", NO, [-INF, INF], "Sensor reading of the last sample, accelerometer x";
    READING_ACCEL_Y = "reading.specificForce[2]", Real, Output, Continuous, "m/s2", NO, [-INF, INF], "Sensor reading of the last sample, accelerometer y";
    READING_ACCEL_Z = "reading.specificForce[3]", Real, Output, Continuous, "m/s2", NO, [-INF, INF], "Sensor reading of the last sample, accelerometer z";
    SAMPLES = "samples", Integer, Output, Discrete, "", NO, [-INF, INF], "Sensor samples integrated since the start";
    SAMPLES_REJECTED = "events.samplesRejected", Integer, Output, Discrete, "", NO, [-INF, INF], "Samples the engine refused (held over by the last good one)";
    UPDATES_REJECTED = "events.updatesRejected", Integer, Output, Discrete, "", NO, [-INF, INF], "Filter updates rejected by the innovation gate";
    FRAMES_RECEIVED = "frames.received", Integer, Output, Discrete, "", NO, [-INF, INF], "Frames mode: frames received (= accepted + repaired + rejected)";
    FRAMES_ACCEPTED = "frames.accepted", Integer, Output, Discrete, "", NO, [-INF, INF], "Frames mode: frames accepted";
    FRAMES_REPAIRED = "frames.repaired", Integer, Output, Discrete, "", NO, [-INF, INF], "Frames mode: frames after a gap, integrated over the true interval";
    FRAMES_REJECTED = "frames.rejected", Integer, Output, Discrete, "", NO, [-INF, INF], "Frames mode: frames rejected (the sum of the rejection counters)";
    FRAMES_MISSING = "frames.missing", Integer, Output, Discrete, "", NO, [-INF, INF], "Frames mode: frames missing inside bridged gaps";
    FRAMES_CRC = "frames.crcFailures", Integer, Output, Discrete, "", NO, [-INF, INF], "Frames mode: frames rejected for their CRC";
    FRAMES_MALFORMED = "frames.malformed", Integer, Output, Discrete, "", NO, [-INF, INF], "Frames mode: frames rejected for their sync word";
    FRAMES_DUPLICATES = "frames.duplicates", Integer, Output, Discrete, "", NO, [-INF, INF], "Frames mode: duplicate frames rejected";
    FRAMES_REORDERED = "frames.reordered", Integer, Output, Discrete, "", NO, [-INF, INF], "Frames mode: late (reordered) frames rejected";
    FRAMES_TIMESTAMP = "frames.timestampFaults", Integer, Output, Discrete, "", NO, [-INF, INF], "Frames mode: frames rejected for a timestamp not after the last";
    FRAMES_MUX = "frames.muxSkew", Integer, Output, Discrete, "", NO, [-INF, INF], "Frames mode: frames rejected for multiplexer offsets out of spec";
    FRAMES_GAPS = "frames.gapsTooLong", Integer, Output, Discrete, "", NO, [-INF, INF], "Frames mode: frames rejected after a gap too long to bridge";
    FRAMES_FLAGGED = "frames.flagged", Integer, Output, Discrete, "", NO, [-INF, INF], "Frames mode: usable frames flagging a saturated accelerometer or an A/D fault; the last good accelerometer reading is held over each";
    FRAMES_STATUS = "frames.lastStatus", Integer, Output, Discrete, "", NO, [-INF, INF], "Frames mode: status bits of the last usable frame (1,2,4 accelerometer x,y,z saturated; 8 A/D fault)";
    FRAMES_VERDICT = "frames.lastVerdict", Integer, Output, Discrete, "", NO, [-INF, INF], "Frames mode: the last frame was 0 accepted, 1 repaired, 2 rejected";
    FRAMES_JITTER_MAX = "frames.jitterMax", Real, Output, Continuous, "s", NO, [-INF, INF], "Frames mode: largest deviation of a frame interval from the nominal period";
    FRAMES_JITTER_STD = "frames.jitterStd", Real, Output, Continuous, "s", NO, [-INF, INF], "Frames mode: standard deviation of the frame interval";

    // ---- outputs: the built-in trajectory's truth, errors and running maxima ----
    TRUTH_LATITUDE = "truth.latitude", Real, Output, Continuous, "deg", NO, [-INF, INF], "Built-in trajectory: true latitude";
    TRUTH_LONGITUDE = "truth.longitude", Real, Output, Continuous, "deg", NO, [-INF, INF], "Built-in trajectory: true longitude";
    TRUTH_HEIGHT = "truth.height", Real, Output, Continuous, "m", NO, [-INF, INF], "Built-in trajectory: true height";
    TRUTH_INCLINATION = "truth.inclination", Real, Output, Continuous, "deg", NO, [-INF, INF], "Built-in trajectory: true inclination";
    TRUTH_AZIMUTH = "truth.azimuth", Real, Output, Continuous, "deg", NO, [-INF, INF], "Built-in trajectory: true azimuth";
    TRUTH_TOOLFACE = "truth.toolface", Real, Output, Continuous, "deg", NO, [-INF, INF], "Built-in trajectory: true toolface";
    TRUTH_MD = "truth.md", Real, Output, Continuous, "m", NO, [-INF, INF], "Built-in trajectory: true measured depth";
    TRUTH_DRILLING = "truth.drilling", Boolean, Output, Discrete, "", NO, [-INF, INF], "Built-in trajectory: the string is moving";
    ERR_INCLINATION = "error.inclination", Real, Output, Continuous, "deg", NO, [-INF, INF], "Built-in trajectory: inclination error (solution minus truth)";
    ERR_TOOLFACE = "error.toolface", Real, Output, Continuous, "deg", NO, [-INF, INF], "Built-in trajectory: toolface error";
    ERR_AZIMUTH = "error.azimuth", Real, Output, Continuous, "deg", NO, [-INF, INF], "Built-in trajectory: azimuth error";
    ERR_EAST = "error.east", Real, Output, Continuous, "m", NO, [-INF, INF], "Built-in trajectory: east position error";
    ERR_NORTH = "error.north", Real, Output, Continuous, "m", NO, [-INF, INF], "Built-in trajectory: north position error";
    ERR_VERTICAL = "error.vertical", Real, Output, Continuous, "m", NO, [-INF, INF], "Built-in trajectory: vertical position error";
    ERR_HORIZONTAL = "error.horizontal", Real, Output, Continuous, "m", NO, [-INF, INF], "Built-in trajectory: horizontal position error";
    MAX_INCLINATION = "maxError.inclination", Real, Output, Continuous, "deg", NO, [-INF, INF], "Built-in trajectory: running maximum of the absolute inclination error over every sample so far";
    MAX_TOOLFACE = "maxError.toolface", Real, Output, Continuous, "deg", NO, [-INF, INF], "Built-in trajectory: running maximum absolute toolface error";
    MAX_AZIMUTH = "maxError.azimuth", Real, Output, Continuous, "deg", NO, [-INF, INF], "Built-in trajectory: running maximum absolute azimuth error";
    MAX_EAST = "maxError.east", Real, Output, Continuous, "m", NO, [-INF, INF], "Built-in trajectory: running maximum absolute east error";
    MAX_NORTH = "maxError.north", Real, Output, Continuous, "m", NO, [-INF, INF], "Built-in trajectory: running maximum absolute north error";
    MAX_VERTICAL = "maxError.vertical", Real, Output, Continuous, "m", NO, [-INF, INF], "Built-in trajectory: running maximum absolute vertical error";
    MAX_HORIZONTAL = "maxError.horizontal", Real, Output, Continuous, "m", NO, [-INF, INF], "Built-in trajectory: running maximum horizontal error";
    MAX_VELOCITY = "maxError.velocity", Real, Output, Continuous, "m/s", NO, [-INF, INF], "Built-in trajectory: running maximum of the largest ENU velocity error component";
    MAXC_INCLINATION = "maxErrorAfterFirstConnection.inclination", Real, Output, Continuous, "deg", NO, [-INF, INF], "Built-in trajectory: as maxError.inclination, from the first pipe connection on";
    MAXC_TOOLFACE = "maxErrorAfterFirstConnection.toolface", Real, Output, Continuous, "deg", NO, [-INF, INF], "Built-in trajectory: as maxError.toolface, from the first pipe connection on";
    MAXC_AZIMUTH = "maxErrorAfterFirstConnection.azimuth", Real, Output, Continuous, "deg", NO, [-INF, INF], "Built-in trajectory: as maxError.azimuth, from the first pipe connection on";
    MAXC_EAST = "maxErrorAfterFirstConnection.east", Real, Output, Continuous, "m", NO, [-INF, INF], "Built-in trajectory: as maxError.east, from the first pipe connection on";
    MAXC_NORTH = "maxErrorAfterFirstConnection.north", Real, Output, Continuous, "m", NO, [-INF, INF], "Built-in trajectory: as maxError.north, from the first pipe connection on";
    MAXC_VERTICAL = "maxErrorAfterFirstConnection.vertical", Real, Output, Continuous, "m", NO, [-INF, INF], "Built-in trajectory: as maxError.vertical, from the first pipe connection on";
    MAXC_HORIZONTAL = "maxErrorAfterFirstConnection.horizontal", Real, Output, Continuous, "m", NO, [-INF, INF], "Built-in trajectory: as maxError.horizontal, from the first pipe connection on";
    MAXC_VELOCITY = "maxErrorAfterFirstConnection.velocity", Real, Output, Continuous, "m/s", NO, [-INF, INF], "Built-in trajectory: as maxError.velocity, from the first pipe connection on";
    // Appended, so that the value references above stay what they were.
    STEP_MAX_SAMPLES = "step.maxSamples", Integer, Parameter, Fixed, "", I(1000000), [1.0, 100000000.0],
        "The most sensor samples one fmi2DoStep may integrate (default 1e6: 10000 s at 100 Hz, about 2 s of work); a longer step is refused with fmi2Error before anything is done";
    // ---- the field hole (docs/field.md): the scenario and every field parameter ----
    SCENARIO = "scenario", Integer, Parameter, Fixed, "", I(0), [0.0, 2.0],
        "The hole: an item of the Scenario type (Ideal, Field = the preset of fogmwd --scenario field, Custom = the field.* values); FogMwd draws it from sensor.seed (as fogmwd simulate --seed), DrillModel from field.seed";
    FIELD_DEPTH_SCALE = field F::DEPTH_SCALE, Parameter, Fixed;
    FIELD_DEPTH_STRETCH = field F::DEPTH_STRETCH, Parameter, Fixed;
    FIELD_DEPTH_REFERENCE = field F::DEPTH_REFERENCE, Parameter, Fixed;
    FIELD_STAND_TALLY = field F::STAND_TALLY, Parameter, Fixed;
    FIELD_MISALIGNMENT = field F::MISALIGNMENT, Parameter, Fixed;
    FIELD_SAG = field F::SAG, Parameter, Fixed;
    FIELD_TORTUOSITY = field F::TORTUOSITY, Parameter, Fixed;
    FIELD_TORTUOSITY_WAVELENGTH = field F::TORTUOSITY_WAVELENGTH, Parameter, Fixed;
    FIELD_VIBRATION_LATERAL = field F::VIBRATION_LATERAL, Parameter, Fixed;
    FIELD_VIBRATION_REST = field F::VIBRATION_REST, Parameter, Fixed;
    FIELD_SHOCK_RATE = field F::SHOCK_RATE, Parameter, Fixed;
    FIELD_SHOCK_AXIAL = field F::SHOCK_AXIAL, Parameter, Fixed;
    FIELD_SHOCK_LATERAL = field F::SHOCK_LATERAL, Parameter, Fixed;
    FIELD_ROTARY_SPEED = field F::ROTARY_SPEED, Parameter, Fixed;
    FIELD_SLIDING_FRACTION = field F::SLIDING_FRACTION, Parameter, Fixed;
    FIELD_ACCEL_VRE = field F::ACCEL_VRE, Parameter, Fixed;
    FIELD_GYRO_G_SENSITIVITY = field F::GYRO_G_SENSITIVITY, Parameter, Fixed;
    FIELD_GYRO_G_QUADRATURE = field F::GYRO_G_QUADRATURE, Parameter, Fixed;
    FIELD_GYRO_G_COMPENSATION = field F::GYRO_G_COMPENSATION, Parameter, Fixed;
    // ---- external mode in a field hole ----
    PLAN_TOTAL_DEPTH = "plan.totalDepth", Real, Parameter, Fixed, "m", R(140.0), [0.0, 20000.0],
        "External mode in a field scenario: the measured depth the run drills from the tie-in to its last station, which sets the pipe stretch's share of the filter's depth-scale prior (the built-in trajectory takes its own; default: the standard well's 14 stands of 10 m)";
    VIBRATION_MS_X = "imu.vibrationMeanSquare[1]", Real, Input, Continuous, "m2/s4", R(0.0), [0.0, 1.0e6],
        "External mode in a field scenario: mean square of the vibratory acceleration along body x over the sample (DrillModel's output of the same name), for the accelerometers' vibration rectification; 0: none";
    VIBRATION_MS_Y = "imu.vibrationMeanSquare[2]", Real, Input, Continuous, "m2/s4", R(0.0), [0.0, 1.0e6],
        "External mode in a field scenario: mean square of the vibratory acceleration along body y (the tool axis)";
    VIBRATION_MS_Z = "imu.vibrationMeanSquare[3]", Real, Input, Continuous, "m2/s4", R(0.0), [0.0, 1.0e6],
        "External mode in a field scenario: mean square of the vibratory acceleration along body z";
}

/// The row of a value reference of the given type, if there is one.
pub fn lookup(vr: u32, ty: Ty) -> Option<&'static Var> {
    fmi2::lookup(VARIABLES, vr, ty)
}

/// The last method code (the `method` variable's max).
const LAST_METHOD: f64 = (Method::ALL.len() - 1) as f64;

/// The `Method` enumeration's items: the core's method table, in code order.
const METHOD_ITEMS: [EnumItem; Method::ALL.len()] = {
    let mut items = [EnumItem {
        name: "",
        description: "",
    }; Method::ALL.len()];
    let mut i = 0;
    while i < items.len() {
        items[i] = EnumItem {
            name: Method::ALL[i].name(),
            description: Method::ALL[i].summary(),
        };
        i += 1;
    }
    items
};

/// The `Scenario` enumeration's items: the core's FMU scenarios, in code order.
const SCENARIO_ITEMS: [EnumItem; 3] = {
    let s = F::FMU_SCENARIOS;
    [
        EnumItem {
            name: s[0].0,
            description: s[0].1,
        },
        EnumItem {
            name: s[1].0,
            description: s[1].1,
        },
        EnumItem {
            name: s[2].0,
            description: s[2].1,
        },
    ]
};

/// The `Scenario` type of the `scenario` parameter.
const SCENARIO_TYPE: Enumeration = Enumeration {
    type_name: "Scenario",
    description: "Which hole the built-in trajectory drills (docs/field.md)",
    variable: "scenario",
    items: &SCENARIO_ITEMS,
};

/// Units used by the table (FMI 2.0 §2.2.2).
const UNITS: &[Unit] = &[
    units::ONE,
    units::HZ,
    units::S,
    units::M,
    units::M_PER_S,
    units::M_PER_S2,
    units::M2_PER_S4,
    units::RAD_PER_S,
    units::DEG,
    units::DEG_PER_H,
    units::PER_M,
    units::RAD_PER_M,
    units::PER_H,
    units::G,
    units::RPM,
    units::UG_PER_G2,
    units::DEG_PER_H_PER_G,
];

/// Units with a half-integer power of time (random-walk densities): FMI 2.0 base units take
/// integer exponents only (§2.2.2), so these are declared by name without a `BaseUnit`.
const UNITS_WITHOUT_BASE: &[&str] = &["deg/h0.5", "m/s/s0.5"];

/// Everything of FogMwd's `modelDescription.xml` besides the variables.
pub const DESCRIPTION: fmi2::Description = fmi2::Description {
    model_identifier: "FogMwd",
    description: "FOG measurement-while-drilling surveying: sensor model, strapdown INS and drilling-feature Kalman filter (the aiding methods of the Method type)",
    generated_from: "fmu/src/variables.rs",
    units: UNITS,
    units_without_base: UNITS_WITHOUT_BASE,
    log_categories: &fmi2::description::log_categories(
        "Pipe connections, rejected samples and filter updates",
    ),
    // The standard run (paper §4.1): 5100 s; a 1 s communication step keeps a default run
    // small, and the running-maximum outputs make the result independent of it.
    default_experiment: (0.0, 5100.0, 1.0),
    variables: VARIABLES,
    enumerations: &[Enumeration {
        type_name: "Method",
        description: "Which drilling features aid the INS (paper Table 4, and ours)",
        variable: "method",
        items: &METHOD_ITEMS,
    }, SCENARIO_TYPE],
    checked_in: "../modelDescription/modelDescription.xml",
};

/// The GUID (FMI 2.0 §2.2.1): a hash of the table and its types ([`fmi2::description::guid`]).
pub fn guid() -> String {
    fmi2::description::guid(&DESCRIPTION)
}

/// The complete `modelDescription.xml` (FMI 2.0 §2.2).
pub fn model_description() -> String {
    fmi2::description::model_description(&DESCRIPTION)
}

fmi2::description_tests!(DESCRIPTION);
