<?xml version="1.0" encoding="UTF-8"?>
<!-- Generated from fmu/src/variables.rs by `fogmwd fmu`; do not edit by hand. -->
<fmiModelDescription fmiVersion="2.0" modelName="FogMwd" guid="{1428a436-33f0-1b76-7e2e-c2ac52fd96a6}" description="FOG measurement-while-drilling surveying: sensor model, strapdown INS and drilling-feature Kalman filter (the aiding methods of the Method type)" version="0.2.0" generationTool="fogmwd 0.2.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="FogMwd" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true" canBeInstantiatedOnlyOncePerProcess="false" needsExecutionTool="false" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="m2/s4">
      <BaseUnit m="2" s="-4"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="deg">
      <BaseUnit rad="1" factor="0.017453292519943295"/>
    </Unit>
    <Unit name="deg/h">
      <BaseUnit s="-1" rad="1" factor="4.84813681109536e-6"/>
    </Unit>
    <Unit name="1/m">
      <BaseUnit m="-1"/>
    </Unit>
    <Unit name="rad/m">
      <BaseUnit m="-1" rad="1"/>
    </Unit>
    <Unit name="1/h">
      <BaseUnit s="-1" factor="0.0002777777777777778"/>
    </Unit>
    <Unit name="g">
      <BaseUnit m="1" s="-2" factor="9.80665"/>
    </Unit>
    <Unit name="rpm">
      <BaseUnit s="-1" rad="1" factor="0.10471975511965977"/>
    </Unit>
    <Unit name="ug/g2">
      <BaseUnit m="-1" s="2" factor="1.0197162129779283e-7"/>
    </Unit>
    <Unit name="deg/h/g">
      <BaseUnit m="-1" s="1" rad="1" factor="4.94372370900905e-7"/>
    </Unit>
    <Unit name="deg/h0.5"/>
    <Unit name="m/s/s0.5"/>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Method" description="Which drilling features aid the INS (paper Table 4, and ours)">
      <Enumeration>
        <Item name="INS" value="0" description="free INS, no aiding"/>
        <Item name="M1" value="1" description="ZUPT in the stops (paper M1)"/>
        <Item name="M2" value="2" description="pipe speed from the stand length (paper M2)"/>
        <Item name="M3" value="3" description="NHC while drilling + minimum-curvature stations (paper M3)"/>
        <Item name="M4" value="4" description="ours: M3 with along-hole stations + ZUPT in the stops + the axial speed from the tally"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Scenario" description="Which hole the built-in trajectory drills (docs/field.md)">
      <Enumeration>
        <Item name="Ideal" value="0" description="The paper's ideal hole: every field magnitude 0"/>
        <Item name="Field" value="1" description="Every field effect at its preset value (fogmwd --scenario field)"/>
        <Item name="Custom" value="2" description="The field.* parameters' values (they start at the preset's)"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Pipe connections, rejected samples and filter updates"/>
    <Category name="logStatusWarning" description="Calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Calls that return fmi2Discard"/>
    <Category name="logStatusError" description="Calls that return fmi2Error"/>
    <Category name="logStatusFatal" description="Calls that return fmi2Fatal"/>
    <Category name="logAll" description="Every message"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="5100.0" stepSize="1.0"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="method" valueReference="0" causality="parameter" variability="fixed" initial="exact" description="Aiding method: an item of the Method type (its value the code, its name the method's in fogmwd simulate and the campaigns)">
      <Enumeration declaredType="Method" min="0" max="4" start="3"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="source" valueReference="1" causality="parameter" variability="fixed" initial="exact" description="Where the motion comes from: 0 = external inputs, 1 = the built-in standard trajectory (truth, errors and maxima outputs), 2 = FPGA frames (one 58-byte frame per communication step in frame.word[1..15]; raw sensor readings, sensor model bypassed; timing checked)">
      <Integer min="0" max="2" start="1"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="sensor.enabled" valueReference="2" causality="parameter" variability="fixed" initial="exact" description="true: the sensor error model turns the true motion into sensor readings; false: the inputs are raw sensor readings (model bypassed)">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="sensor.noise" valueReference="3" causality="parameter" variability="fixed" initial="exact" description="Sensor errors (as fogmwd simulate --noise): 0 = none, 1 = fixed biases only, 2 = synthetic noise (paper Table 3) + fixed biases from sensor.seed, 3 = recorded noise file + fixed biases">
      <Integer min="0" max="3" start="2"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="sensor.seed" valueReference="4" causality="parameter" variability="fixed" initial="exact" description="Seed of the synthetic noise">
      <Integer min="0" max="2147483647" start="1"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="sensor.noiseFile" valueReference="5" causality="parameter" variability="fixed" initial="exact" description="Recorded-noise file (fogmwd recorded format); a relative path is taken in the FMU's resources/ folder">
      <String start="noise_default.txt"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="sampleRate" valueReference="6" causality="parameter" variability="fixed" initial="exact" description="IMU sample rate: the FMU works in whole samples at this rate whatever the communication step (set the same on both FMUs)">
      <Real unit="Hz" min="1.0" max="10000.0" start="100.0"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="initial.latitude" valueReference="7" causality="parameter" variability="fixed" initial="exact" description="Latitude of the tie-in">
      <Real unit="deg" min="-89.0" max="89.0" start="35.0"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="initial.longitude" valueReference="8" causality="parameter" variability="fixed" initial="exact" description="Longitude of the tie-in">
      <Real unit="deg" min="-180.0" max="360.0" start="116.0"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="initial.height" valueReference="9" causality="parameter" variability="fixed" initial="exact" description="Height of the tie-in above the WGS-84 ellipsoid">
      <Real unit="m" min="-12000.0" max="9000.0" start="-1000.0"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="initial.inclination" valueReference="10" causality="parameter" variability="fixed" initial="exact" description="Inclination at the tie-in (0 = straight down)">
      <Real unit="deg" min="0.0" max="180.0" start="20.0"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="initial.azimuth" valueReference="11" causality="parameter" variability="fixed" initial="exact" description="Azimuth at the tie-in (from true north, clockwise)">
      <Real unit="deg" min="0.0" max="360.0" start="180.0"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="initial.toolface" valueReference="12" causality="parameter" variability="fixed" initial="exact" description="Toolface at the tie-in (from the high side)">
      <Real unit="deg" min="-360.0" max="360.0" start="0.0"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="initial.md" valueReference="13" causality="parameter" variability="fixed" initial="exact" description="Measured depth of the tie-in: the tally and the measured depths count from it">
      <Real unit="m" min="0.0" max="20000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="initial.velocity[1]" valueReference="14" causality="parameter" variability="fixed" initial="exact" description="External mode: velocity at the tie-in, east (the built-in trajectory starts with its own)">
      <Real unit="m/s" min="-10.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="initial.velocity[2]" valueReference="15" causality="parameter" variability="fixed" initial="exact" description="External mode: velocity at the tie-in, north">
      <Real unit="m/s" min="-10.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="initial.velocity[3]" valueReference="16" causality="parameter" variability="fixed" initial="exact" description="External mode: velocity at the tie-in, up">
      <Real unit="m/s" min="-10.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="plan.standLength" valueReference="17" causality="parameter" variability="fixed" initial="exact" description="Length drilled between connections; a pipe connection (survey station) at the start of each stop">
      <Real unit="m" min="1.0" max="50.0" start="10.0"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="plan.duration" valueReference="18" causality="parameter" variability="fixed" initial="exact" description="Length of the plan; stepping past it returns fmi2Discard">
      <Real unit="s" min="1.0" max="10000000.0" start="5100.0"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="sensor.gyro.constantBias" valueReference="19" causality="parameter" variability="fixed" initial="exact" description="Fixed FOG bias on every axis (paper section 4.2: 0.2 deg/h)">
      <Real unit="deg/h" min="-100.0" max="100.0" start="0.2"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="sensor.accel.constantBias" valueReference="20" causality="parameter" variability="fixed" initial="exact" description="Fixed accelerometer bias on every axis (paper section 4.2: 1.0e-3 m/s2)">
      <Real unit="m/s2" min="-1.0" max="1.0" start="0.001"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="sensor.gyro.noiseScale" valueReference="21" causality="parameter" variability="fixed" initial="exact" description="Multiplier on the synthetic FOG noise below (angle random walk and bias instability)">
      <Real unit="1" min="0.0" max="1000.0" start="1.0"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="sensor.accel.noiseScale" valueReference="22" causality="parameter" variability="fixed" initial="exact" description="Multiplier on the synthetic accelerometer noise below">
      <Real unit="1" min="0.0" max="1000.0" start="1.0"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="sensor.gyro.arw[1]" valueReference="23" causality="parameter" variability="fixed" initial="exact" description="Synthetic noise: FOG angle random walk, x (paper Table 3: 0.0198 deg/sqrt(h))">
      <Real unit="deg/h0.5" min="0.0" max="100.0" start="0.0198"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="sensor.gyro.arw[2]" valueReference="24" causality="parameter" variability="fixed" initial="exact" description="Synthetic noise: FOG angle random walk, y (paper Table 3: 0.0232 deg/sqrt(h))">
      <Real unit="deg/h0.5" min="0.0" max="100.0" start="0.0232"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="sensor.gyro.arw[3]" valueReference="25" causality="parameter" variability="fixed" initial="exact" description="Synthetic noise: FOG angle random walk, z (paper Table 3: 0.0193 deg/sqrt(h))">
      <Real unit="deg/h0.5" min="0.0" max="100.0" start="0.0193"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="sensor.gyro.biasInstability[1]" valueReference="26" causality="parameter" variability="fixed" initial="exact" description="Synthetic noise: stationary 1 sigma of the FOG's Gauss-Markov bias, x (default: Table 3's 0.287 deg/h bias stability over 30 s averages, with the ARW)">
      <Real unit="deg/h" min="0.0" max="1000.0" start="0.21911313397974677"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="sensor.gyro.biasInstability[2]" valueReference="27" causality="parameter" variability="fixed" initial="exact" description="Synthetic noise: Gauss-Markov FOG bias 1 sigma, y (default from Table 3's 0.324 deg/h)">
      <Real unit="deg/h" min="0.0" max="1000.0" start="0.23429019597748982"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="sensor.gyro.biasInstability[3]" valueReference="28" causality="parameter" variability="fixed" initial="exact" description="Synthetic noise: Gauss-Markov FOG bias 1 sigma, z (default from Table 3's 0.325 deg/h)">
      <Real unit="deg/h" min="0.0" max="1000.0" start="0.28776256040098536"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="sensor.gyro.biasCorrelationTime" valueReference="29" causality="parameter" variability="fixed" initial="exact" description="Synthetic noise: correlation time of the FOG Gauss-Markov biases (all axes)">
      <Real unit="s" min="0.01" max="10000000.0" start="30.0"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="sensor.accel.vrw[1]" valueReference="30" causality="parameter" variability="fixed" initial="exact" description="Synthetic noise: accelerometer white noise as velocity random walk, x (Table 3: 3.46e-4 m/s2 1 sigma at 100 Hz)">
      <Real unit="m/s/s0.5" min="0.0" max="1.0" start="3.46e-5"/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="sensor.accel.vrw[2]" valueReference="31" causality="parameter" variability="fixed" initial="exact" description="Synthetic noise: accelerometer velocity random walk, y (Table 3: 6.26e-4 m/s2 at 100 Hz)">
      <Real unit="m/s/s0.5" min="0.0" max="1.0" start="6.26e-5"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="sensor.accel.vrw[3]" valueReference="32" causality="parameter" variability="fixed" initial="exact" description="Synthetic noise: accelerometer velocity random walk, z (Table 3: 7.68e-4 m/s2 at 100 Hz)">
      <Real unit="m/s/s0.5" min="0.0" max="1.0" start="7.68e-5"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="filter.rate" valueReference="33" causality="parameter" variability="fixed" initial="exact" description="Covariance propagation and aiding rate">
      <Real unit="Hz" min="0.001" max="1000.0" start="10.0"/>
    </ScalarVariable>
    <!-- 35 -->
    <ScalarVariable name="filter.zuptSigma" valueReference="34" causality="parameter" variability="fixed" initial="exact" description="ZUPT measurement noise (1 sigma)">
      <Real unit="m/s" min="1e-9" max="1000000.0" start="0.001"/>
    </ScalarVariable>
    <!-- 36 -->
    <ScalarVariable name="filter.nhcSigma" valueReference="35" causality="parameter" variability="fixed" initial="exact" description="Non-holonomic constraint measurement noise (1 sigma)">
      <Real unit="m/s" min="1e-9" max="1000000.0" start="0.005"/>
    </ScalarVariable>
    <!-- 37 -->
    <ScalarVariable name="filter.tallySigma" valueReference="36" causality="parameter" variability="fixed" initial="exact" description="Measurement error of one pipe in the tally (1 sigma)">
      <Real unit="m" min="1e-9" max="1000000.0" start="0.005"/>
    </ScalarVariable>
    <!-- 38 -->
    <ScalarVariable name="filter.gateScale" valueReference="37" causality="parameter" variability="fixed" initial="exact" description="Scale of the innovation gate (1 = the chi-square quantile at 1 - 1e-4)">
      <Real unit="1" min="1e-9" max="1000000.0" start="1.0"/>
    </ScalarVariable>
    <!-- 39 -->
    <ScalarVariable name="imu.angularRate[1]" valueReference="38" causality="input" variability="continuous" description="External mode: body angular rate omega_ib^b, x (true motion, or the raw reading when sensor.enabled = false)">
      <Real unit="rad/s" min="-20.0" max="20.0" start="0.0"/>
    </ScalarVariable>
    <!-- 40 -->
    <ScalarVariable name="imu.angularRate[2]" valueReference="39" causality="input" variability="continuous" description="External mode: body angular rate, y (the tool axis, down-hole)">
      <Real unit="rad/s" min="-20.0" max="20.0" start="0.0"/>
    </ScalarVariable>
    <!-- 41 -->
    <ScalarVariable name="imu.angularRate[3]" valueReference="40" causality="input" variability="continuous" description="External mode: body angular rate, z (the high side at toolface 0)">
      <Real unit="rad/s" min="-20.0" max="20.0" start="0.0"/>
    </ScalarVariable>
    <!-- 42 -->
    <ScalarVariable name="imu.specificForce[1]" valueReference="41" causality="input" variability="continuous" description="External mode: body specific force f^b, x (true motion, or the raw reading when sensor.enabled = false)">
      <Real unit="m/s2" min="-196.133" max="196.133" start="0.0"/>
    </ScalarVariable>
    <!-- 43 -->
    <ScalarVariable name="imu.specificForce[2]" valueReference="42" causality="input" variability="continuous" description="External mode: body specific force, y (the tool axis, down-hole)">
      <Real unit="m/s2" min="-196.133" max="196.133" start="0.0"/>
    </ScalarVariable>
    <!-- 44 -->
    <ScalarVariable name="imu.specificForce[3]" valueReference="43" causality="input" variability="continuous" description="External mode: body specific force, z (the high side at toolface 0)">
      <Real unit="m/s2" min="-196.133" max="196.133" start="0.0"/>
    </ScalarVariable>
    <!-- 45 -->
    <ScalarVariable name="tally.md" valueReference="44" causality="input" variability="continuous" description="External mode: measured depth of the pipe tally; a change is a pipe connection (survey station) at the first sample of the step">
      <Real unit="m" min="0.0" max="20000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 46 -->
    <ScalarVariable name="drilling.rop" valueReference="45" causality="input" variability="continuous" description="External mode: the rig's rate of penetration while drilling (0 = not known); M4 uses it until the pipe tally has given a stand's drilling speed">
      <Real unit="m/s" min="0.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <!-- 47 -->
    <ScalarVariable name="drilling.active" valueReference="46" causality="input" variability="discrete" description="External mode: true while drilling (string moving), false while stopped (named drilling before version 0.2.0: a name may not be both a variable and the parent of drilling.rop)">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 48 -->
    <ScalarVariable name="frame.word[1]" valueReference="47" causality="input" variability="discrete" description="Frames mode: bytes 0-3 of the frame of this step, little-endian">
      <Integer min="-2147483648" max="2147483647" start="0"/>
    </ScalarVariable>
    <!-- 49 -->
    <ScalarVariable name="frame.word[2]" valueReference="48" causality="input" variability="discrete" description="Frames mode: bytes 4-7 of the frame of this step, little-endian">
      <Integer min="-2147483648" max="2147483647" start="0"/>
    </ScalarVariable>
    <!-- 50 -->
    <ScalarVariable name="frame.word[3]" valueReference="49" causality="input" variability="discrete" description="Frames mode: bytes 8-11 of the frame of this step, little-endian">
      <Integer min="-2147483648" max="2147483647" start="0"/>
    </ScalarVariable>
    <!-- 51 -->
    <ScalarVariable name="frame.word[4]" valueReference="50" causality="input" variability="discrete" description="Frames mode: bytes 12-15 of the frame of this step, little-endian">
      <Integer min="-2147483648" max="2147483647" start="0"/>
    </ScalarVariable>
    <!-- 52 -->
    <ScalarVariable name="frame.word[5]" valueReference="51" causality="input" variability="discrete" description="Frames mode: bytes 16-19 of the frame of this step, little-endian">
      <Integer min="-2147483648" max="2147483647" start="0"/>
    </ScalarVariable>
    <!-- 53 -->
    <ScalarVariable name="frame.word[6]" valueReference="52" causality="input" variability="discrete" description="Frames mode: bytes 20-23 of the frame of this step, little-endian">
      <Integer min="-2147483648" max="2147483647" start="0"/>
    </ScalarVariable>
    <!-- 54 -->
    <ScalarVariable name="frame.word[7]" valueReference="53" causality="input" variability="discrete" description="Frames mode: bytes 24-27 of the frame of this step, little-endian">
      <Integer min="-2147483648" max="2147483647" start="0"/>
    </ScalarVariable>
    <!-- 55 -->
    <ScalarVariable name="frame.word[8]" valueReference="54" causality="input" variability="discrete" description="Frames mode: bytes 28-31 of the frame of this step, little-endian">
      <Integer min="-2147483648" max="2147483647" start="0"/>
    </ScalarVariable>
    <!-- 56 -->
    <ScalarVariable name="frame.word[9]" valueReference="55" causality="input" variability="discrete" description="Frames mode: bytes 32-35 of the frame of this step, little-endian">
      <Integer min="-2147483648" max="2147483647" start="0"/>
    </ScalarVariable>
    <!-- 57 -->
    <ScalarVariable name="frame.word[10]" valueReference="56" causality="input" variability="discrete" description="Frames mode: bytes 36-39 of the frame of this step, little-endian">
      <Integer min="-2147483648" max="2147483647" start="0"/>
    </ScalarVariable>
    <!-- 58 -->
    <ScalarVariable name="frame.word[11]" valueReference="57" causality="input" variability="discrete" description="Frames mode: bytes 40-43 of the frame of this step, little-endian">
      <Integer min="-2147483648" max="2147483647" start="0"/>
    </ScalarVariable>
    <!-- 59 -->
    <ScalarVariable name="frame.word[12]" valueReference="58" causality="input" variability="discrete" description="Frames mode: bytes 44-47 of the frame of this step, little-endian">
      <Integer min="-2147483648" max="2147483647" start="0"/>
    </ScalarVariable>
    <!-- 60 -->
    <ScalarVariable name="frame.word[13]" valueReference="59" causality="input" variability="discrete" description="Frames mode: bytes 48-51 of the frame of this step, little-endian">
      <Integer min="-2147483648" max="2147483647" start="0"/>
    </ScalarVariable>
    <!-- 61 -->
    <ScalarVariable name="frame.word[14]" valueReference="60" causality="input" variability="discrete" description="Frames mode: bytes 52-55 of the frame of this step, little-endian">
      <Integer min="-2147483648" max="2147483647" start="0"/>
    </ScalarVariable>
    <!-- 62 -->
    <ScalarVariable name="frame.word[15]" valueReference="61" causality="input" variability="discrete" description="Frames mode: bytes 56-57 of the frame of this step, little-endian (high half unused)">
      <Integer min="-2147483648" max="2147483647" start="0"/>
    </ScalarVariable>
    <!-- 63 -->
    <ScalarVariable name="latitude" valueReference="62" causality="output" variability="continuous" description="Estimated latitude">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- 64 -->
    <ScalarVariable name="longitude" valueReference="63" causality="output" variability="continuous" description="Estimated longitude">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- 65 -->
    <ScalarVariable name="height" valueReference="64" causality="output" variability="continuous" description="Estimated height above the WGS-84 ellipsoid">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 66 -->
    <ScalarVariable name="velocity[1]" valueReference="65" causality="output" variability="continuous" description="Estimated velocity, east">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 67 -->
    <ScalarVariable name="velocity[2]" valueReference="66" causality="output" variability="continuous" description="Estimated velocity, north">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 68 -->
    <ScalarVariable name="velocity[3]" valueReference="67" causality="output" variability="continuous" description="Estimated velocity, up">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 69 -->
    <ScalarVariable name="inclination" valueReference="68" causality="output" variability="continuous" description="Estimated inclination">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- 70 -->
    <ScalarVariable name="azimuth" valueReference="69" causality="output" variability="continuous" description="Estimated azimuth">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- 71 -->
    <ScalarVariable name="toolface" valueReference="70" causality="output" variability="continuous" description="Estimated toolface">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- 72 -->
    <ScalarVariable name="offset.north" valueReference="71" causality="output" variability="continuous" description="Estimated north displacement from the tie-in">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 73 -->
    <ScalarVariable name="offset.east" valueReference="72" causality="output" variability="continuous" description="Estimated east displacement from the tie-in">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 74 -->
    <ScalarVariable name="offset.tvd" valueReference="73" causality="output" variability="continuous" description="Estimated true vertical depth below the tie-in">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 75 -->
    <ScalarVariable name="estimate.gyroBias[1]" valueReference="74" causality="output" variability="continuous" description="Estimated FOG bias, x">
      <Real unit="deg/h"/>
    </ScalarVariable>
    <!-- 76 -->
    <ScalarVariable name="estimate.gyroBias[2]" valueReference="75" causality="output" variability="continuous" description="Estimated FOG bias, y">
      <Real unit="deg/h"/>
    </ScalarVariable>
    <!-- 77 -->
    <ScalarVariable name="estimate.gyroBias[3]" valueReference="76" causality="output" variability="continuous" description="Estimated FOG bias, z">
      <Real unit="deg/h"/>
    </ScalarVariable>
    <!-- 78 -->
    <ScalarVariable name="estimate.accelBias[1]" valueReference="77" causality="output" variability="continuous" description="Estimated accelerometer bias, x">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 79 -->
    <ScalarVariable name="estimate.accelBias[2]" valueReference="78" causality="output" variability="continuous" description="Estimated accelerometer bias, y">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 80 -->
    <ScalarVariable name="estimate.accelBias[3]" valueReference="79" causality="output" variability="continuous" description="Estimated accelerometer bias, z">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 81 -->
    <ScalarVariable name="sigma.position[1]" valueReference="80" causality="output" variability="continuous" description="1 sigma of the position, east">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 82 -->
    <ScalarVariable name="sigma.position[2]" valueReference="81" causality="output" variability="continuous" description="1 sigma of the position, north">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 83 -->
    <ScalarVariable name="sigma.position[3]" valueReference="82" causality="output" variability="continuous" description="1 sigma of the position, up">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 84 -->
    <ScalarVariable name="sigma.attitude[1]" valueReference="83" causality="output" variability="continuous" description="1 sigma of the misalignment, east">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- 85 -->
    <ScalarVariable name="sigma.attitude[2]" valueReference="84" causality="output" variability="continuous" description="1 sigma of the misalignment, north">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- 86 -->
    <ScalarVariable name="sigma.attitude[3]" valueReference="85" causality="output" variability="continuous" description="1 sigma of the misalignment, up">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- 87 -->
    <ScalarVariable name="reading.angularRate[1]" valueReference="86" causality="output" variability="continuous" description="Sensor reading of the last sample (after the sensor model), gyro x">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 88 -->
    <ScalarVariable name="reading.angularRate[2]" valueReference="87" causality="output" variability="continuous" description="Sensor reading of the last sample, gyro y">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 89 -->
    <ScalarVariable name="reading.angularRate[3]" valueReference="88" causality="output" variability="continuous" description="Sensor reading of the last sample, gyro z">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 90 -->
    <ScalarVariable name="reading.specificForce[1]" valueReference="89" causality="output" variability="continuous" description="Sensor reading of the last sample, accelerometer x">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 91 -->
    <ScalarVariable name="reading.specificForce[2]" valueReference="90" causality="output" variability="continuous" description="Sensor reading of the last sample, accelerometer y">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 92 -->
    <ScalarVariable name="reading.specificForce[3]" valueReference="91" causality="output" variability="continuous" description="Sensor reading of the last sample, accelerometer z">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 93 -->
    <ScalarVariable name="samples" valueReference="92" causality="output" variability="discrete" description="Sensor samples integrated since the start">
      <Integer/>
    </ScalarVariable>
    <!-- 94 -->
    <ScalarVariable name="events.samplesRejected" valueReference="93" causality="output" variability="discrete" description="Samples the engine refused (held over by the last good one)">
      <Integer/>
    </ScalarVariable>
    <!-- 95 -->
    <ScalarVariable name="events.updatesRejected" valueReference="94" causality="output" variability="discrete" description="Filter updates rejected by the innovation gate">
      <Integer/>
    </ScalarVariable>
    <!-- 96 -->
    <ScalarVariable name="frames.received" valueReference="95" causality="output" variability="discrete" description="Frames mode: frames received (= accepted + repaired + rejected)">
      <Integer/>
    </ScalarVariable>
    <!-- 97 -->
    <ScalarVariable name="frames.accepted" valueReference="96" causality="output" variability="discrete" description="Frames mode: frames accepted">
      <Integer/>
    </ScalarVariable>
    <!-- 98 -->
    <ScalarVariable name="frames.repaired" valueReference="97" causality="output" variability="discrete" description="Frames mode: frames after a gap, integrated over the true interval">
      <Integer/>
    </ScalarVariable>
    <!-- 99 -->
    <ScalarVariable name="frames.rejected" valueReference="98" causality="output" variability="discrete" description="Frames mode: frames rejected (the sum of the rejection counters)">
      <Integer/>
    </ScalarVariable>
    <!-- 100 -->
    <ScalarVariable name="frames.missing" valueReference="99" causality="output" variability="discrete" description="Frames mode: frames missing inside bridged gaps">
      <Integer/>
    </ScalarVariable>
    <!-- 101 -->
    <ScalarVariable name="frames.crcFailures" valueReference="100" causality="output" variability="discrete" description="Frames mode: frames rejected for their CRC">
      <Integer/>
    </ScalarVariable>
    <!-- 102 -->
    <ScalarVariable name="frames.malformed" valueReference="101" causality="output" variability="discrete" description="Frames mode: frames rejected for their sync word">
      <Integer/>
    </ScalarVariable>
    <!-- 103 -->
    <ScalarVariable name="frames.duplicates" valueReference="102" causality="output" variability="discrete" description="Frames mode: duplicate frames rejected">
      <Integer/>
    </ScalarVariable>
    <!-- 104 -->
    <ScalarVariable name="frames.reordered" valueReference="103" causality="output" variability="discrete" description="Frames mode: late (reordered) frames rejected">
      <Integer/>
    </ScalarVariable>
    <!-- 105 -->
    <ScalarVariable name="frames.timestampFaults" valueReference="104" causality="output" variability="discrete" description="Frames mode: frames rejected for a timestamp not after the last">
      <Integer/>
    </ScalarVariable>
    <!-- 106 -->
    <ScalarVariable name="frames.muxSkew" valueReference="105" causality="output" variability="discrete" description="Frames mode: frames rejected for multiplexer offsets out of spec">
      <Integer/>
    </ScalarVariable>
    <!-- 107 -->
    <ScalarVariable name="frames.gapsTooLong" valueReference="106" causality="output" variability="discrete" description="Frames mode: frames rejected after a gap too long to bridge">
      <Integer/>
    </ScalarVariable>
    <!-- 108 -->
    <ScalarVariable name="frames.flagged" valueReference="107" causality="output" variability="discrete" description="Frames mode: usable frames flagging a saturated accelerometer or an A/D fault; the last good accelerometer reading is held over each">
      <Integer/>
    </ScalarVariable>
    <!-- 109 -->
    <ScalarVariable name="frames.lastStatus" valueReference="108" causality="output" variability="discrete" description="Frames mode: status bits of the last usable frame (1,2,4 accelerometer x,y,z saturated; 8 A/D fault)">
      <Integer/>
    </ScalarVariable>
    <!-- 110 -->
    <ScalarVariable name="frames.lastVerdict" valueReference="109" causality="output" variability="discrete" description="Frames mode: the last frame was 0 accepted, 1 repaired, 2 rejected">
      <Integer/>
    </ScalarVariable>
    <!-- 111 -->
    <ScalarVariable name="frames.jitterMax" valueReference="110" causality="output" variability="continuous" description="Frames mode: largest deviation of a frame interval from the nominal period">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- 112 -->
    <ScalarVariable name="frames.jitterStd" valueReference="111" causality="output" variability="continuous" description="Frames mode: standard deviation of the frame interval">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- 113 -->
    <ScalarVariable name="truth.latitude" valueReference="112" causality="output" variability="continuous" description="Built-in trajectory: true latitude">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- 114 -->
    <ScalarVariable name="truth.longitude" valueReference="113" causality="output" variability="continuous" description="Built-in trajectory: true longitude">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- 115 -->
    <ScalarVariable name="truth.height" valueReference="114" causality="output" variability="continuous" description="Built-in trajectory: true height">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 116 -->
    <ScalarVariable name="truth.inclination" valueReference="115" causality="output" variability="continuous" description="Built-in trajectory: true inclination">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- 117 -->
    <ScalarVariable name="truth.azimuth" valueReference="116" causality="output" variability="continuous" description="Built-in trajectory: true azimuth">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- 118 -->
    <ScalarVariable name="truth.toolface" valueReference="117" causality="output" variability="continuous" description="Built-in trajectory: true toolface">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- 119 -->
    <ScalarVariable name="truth.md" valueReference="118" causality="output" variability="continuous" description="Built-in trajectory: true measured depth">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 120 -->
    <ScalarVariable name="truth.drilling" valueReference="119" causality="output" variability="discrete" description="Built-in trajectory: the string is moving">
      <Boolean/>
    </ScalarVariable>
    <!-- 121 -->
    <ScalarVariable name="error.inclination" valueReference="120" causality="output" variability="continuous" description="Built-in trajectory: inclination error (solution minus truth)">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- 122 -->
    <ScalarVariable name="error.toolface" valueReference="121" causality="output" variability="continuous" description="Built-in trajectory: toolface error">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- 123 -->
    <ScalarVariable name="error.azimuth" valueReference="122" causality="output" variability="continuous" description="Built-in trajectory: azimuth error">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- 124 -->
    <ScalarVariable name="error.east" valueReference="123" causality="output" variability="continuous" description="Built-in trajectory: east position error">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 125 -->
    <ScalarVariable name="error.north" valueReference="124" causality="output" variability="continuous" description="Built-in trajectory: north position error">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 126 -->
    <ScalarVariable name="error.vertical" valueReference="125" causality="output" variability="continuous" description="Built-in trajectory: vertical position error">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 127 -->
    <ScalarVariable name="error.horizontal" valueReference="126" causality="output" variability="continuous" description="Built-in trajectory: horizontal position error">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 128 -->
    <ScalarVariable name="maxError.inclination" valueReference="127" causality="output" variability="continuous" description="Built-in trajectory: running maximum of the absolute inclination error over every sample so far">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- 129 -->
    <ScalarVariable name="maxError.toolface" valueReference="128" causality="output" variability="continuous" description="Built-in trajectory: running maximum absolute toolface error">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- 130 -->
    <ScalarVariable name="maxError.azimuth" valueReference="129" causality="output" variability="continuous" description="Built-in trajectory: running maximum absolute azimuth error">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- 131 -->
    <ScalarVariable name="maxError.east" valueReference="130" causality="output" variability="continuous" description="Built-in trajectory: running maximum absolute east error">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 132 -->
    <ScalarVariable name="maxError.north" valueReference="131" causality="output" variability="continuous" description="Built-in trajectory: running maximum absolute north error">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 133 -->
    <ScalarVariable name="maxError.vertical" valueReference="132" causality="output" variability="continuous" description="Built-in trajectory: running maximum absolute vertical error">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 134 -->
    <ScalarVariable name="maxError.horizontal" valueReference="133" causality="output" variability="continuous" description="Built-in trajectory: running maximum horizontal error">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 135 -->
    <ScalarVariable name="maxError.velocity" valueReference="134" causality="output" variability="continuous" description="Built-in trajectory: running maximum of the largest ENU velocity error component">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 136 -->
    <ScalarVariable name="maxErrorAfterFirstConnection.inclination" valueReference="135" causality="output" variability="continuous" description="Built-in trajectory: as maxError.inclination, from the first pipe connection on">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- 137 -->
    <ScalarVariable name="maxErrorAfterFirstConnection.toolface" valueReference="136" causality="output" variability="continuous" description="Built-in trajectory: as maxError.toolface, from the first pipe connection on">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- 138 -->
    <ScalarVariable name="maxErrorAfterFirstConnection.azimuth" valueReference="137" causality="output" variability="continuous" description="Built-in trajectory: as maxError.azimuth, from the first pipe connection on">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- 139 -->
    <ScalarVariable name="maxErrorAfterFirstConnection.east" valueReference="138" causality="output" variability="continuous" description="Built-in trajectory: as maxError.east, from the first pipe connection on">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 140 -->
    <ScalarVariable name="maxErrorAfterFirstConnection.north" valueReference="139" causality="output" variability="continuous" description="Built-in trajectory: as maxError.north, from the first pipe connection on">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 141 -->
    <ScalarVariable name="maxErrorAfterFirstConnection.vertical" valueReference="140" causality="output" variability="continuous" description="Built-in trajectory: as maxError.vertical, from the first pipe connection on">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 142 -->
    <ScalarVariable name="maxErrorAfterFirstConnection.horizontal" valueReference="141" causality="output" variability="continuous" description="Built-in trajectory: as maxError.horizontal, from the first pipe connection on">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 143 -->
    <ScalarVariable name="maxErrorAfterFirstConnection.velocity" valueReference="142" causality="output" variability="continuous" description="Built-in trajectory: as maxError.velocity, from the first pipe connection on">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 144 -->
    <ScalarVariable name="step.maxSamples" valueReference="143" causality="parameter" variability="fixed" initial="exact" description="The most sensor samples one fmi2DoStep may integrate (default 1e6: 10000 s at 100 Hz, about 2 s of work); a longer step is refused with fmi2Error before anything is done">
      <Integer min="1" max="100000000" start="1000000"/>
    </ScalarVariable>
    <!-- 145 -->
    <ScalarVariable name="scenario" valueReference="144" causality="parameter" variability="fixed" initial="exact" description="The hole: an item of the Scenario type (Ideal, Field = the preset of fogmwd --scenario field, Custom = the field.* values); FogMwd draws it from sensor.seed (as fogmwd simulate --seed), DrillModel from field.seed">
      <Enumeration declaredType="Scenario" min="0" max="2" start="0"/>
    </ScalarVariable>
    <!-- 146 -->
    <ScalarVariable name="field.depth.scaleSigma" valueReference="145" causality="parameter" variability="fixed" initial="exact" description="Depth scale factor error, 1 sigma, drawn per run (OWSG DSFS 5.6e-4): the tally's MD is (1 + s) times the true MD">
      <Real unit="1" min="0.0" max="0.01" start="0.00056"/>
    </ScalarVariable>
    <!-- 147 -->
    <ScalarVariable name="field.depth.stretchSigma" valueReference="146" causality="parameter" variability="fixed" initial="exact" description="Pipe stretch and thermal elongation, 1 sigma, drawn per run (OWSG DSTG 2.5e-7 /m): a depth error of k x MD x TVD">
      <Real unit="1/m" min="0.0" max="1e-5" start="2.5e-7"/>
    </ScalarVariable>
    <!-- 148 -->
    <ScalarVariable name="field.depth.referenceSigma" valueReference="147" causality="parameter" variability="fixed" initial="exact" description="Depth reference error, 1 sigma, drawn per run (OWSG DRFR 0.35 m): every tally depth offset by the same amount">
      <Real unit="m" min="0.0" max="5.0" start="0.35"/>
    </ScalarVariable>
    <!-- 149 -->
    <ScalarVariable name="field.depth.standSigma" valueReference="148" causality="parameter" variability="fixed" initial="exact" description="Measurement error of each stand in the tally, 1 sigma, drawn per stand (a steel tape on a stand: about 1 cm)">
      <Real unit="m" min="0.0" max="0.5" start="0.01"/>
    </ScalarVariable>
    <!-- 150 -->
    <ScalarVariable name="field.misalignment.sigma" valueReference="149" causality="parameter" variability="fixed" initial="exact" description="Tool-to-hole misalignment, 1 sigma of each of two constant angles, drawn per run (OWSG XYM1, XYM2 0.1 deg)">
      <Real unit="deg" min="0.0" max="2.0" start="0.1"/>
    </ScalarVariable>
    <!-- 151 -->
    <ScalarVariable name="field.misalignment.sagSigma" valueReference="150" causality="parameter" variability="fixed" initial="exact" description="BHA sag at 90 deg inclination, 1 sigma, drawn per run (OWSG SAGE 0.2 deg): the tool axis droops below the hole axis, growing with inclination">
      <Real unit="deg" min="0.0" max="2.0" start="0.2"/>
    </ScalarVariable>
    <!-- 152 -->
    <ScalarVariable name="field.tortuosity.curvature" valueReference="151" causality="parameter" variability="fixed" initial="exact" description="RMS curvature of the hole's wander about the planned arc between stations (OWSG XCL tortuosity 0.000573 rad/m, 1 deg per 100 ft)">
      <Real unit="rad/m" min="0.0" max="0.01" start="0.000573"/>
    </ScalarVariable>
    <!-- 153 -->
    <ScalarVariable name="field.tortuosity.wavelength" valueReference="152" causality="parameter" variability="fixed" initial="exact" description="Typical wavelength of the wander along the hole (spiralling holes: a few metres)">
      <Real unit="m" min="0.0" max="100.0" start="5.0"/>
    </ScalarVariable>
    <!-- 154 -->
    <ScalarVariable name="field.vibration.lateral" valueReference="153" causality="parameter" variability="fixed" initial="exact" description="RMS lateral velocity of the tool while drilling (the filter's NHC noise level)">
      <Real unit="m/s" min="0.0" max="1.0" start="0.005"/>
    </ScalarVariable>
    <!-- 155 -->
    <ScalarVariable name="field.vibration.rest" valueReference="154" causality="parameter" variability="fixed" initial="exact" description="RMS velocity of the tool at rest: mud pumps, a string never quite still (the ZUPT's noise level)">
      <Real unit="m/s" min="0.0" max="1.0" start="0.001"/>
    </ScalarVariable>
    <!-- 156 -->
    <ScalarVariable name="field.shocks.rate" valueReference="155" causality="parameter" variability="fixed" initial="exact" description="Mean rate of shocks while drilling (Poisson)">
      <Real unit="1/h" min="0.0" max="3600.0" start="30.0"/>
    </ScalarVariable>
    <!-- 157 -->
    <ScalarVariable name="field.shocks.axial" valueReference="156" causality="parameter" variability="fixed" initial="exact" description="Peak axial acceleration of a shock, 1 sigma">
      <Real unit="g" min="0.0" max="100.0" start="5.0"/>
    </ScalarVariable>
    <!-- 158 -->
    <ScalarVariable name="field.shocks.lateral" valueReference="157" causality="parameter" variability="fixed" initial="exact" description="Peak lateral acceleration of a shock, 1 sigma">
      <Real unit="g" min="0.0" max="100.0" start="10.0"/>
    </ScalarVariable>
    <!-- 159 -->
    <ScalarVariable name="field.rotation.rpm" valueReference="158" causality="parameter" variability="fixed" initial="exact" description="String rotation while rotary drilling (60 to 120 rpm is typical)">
      <Real unit="rpm" min="0.0" max="300.0" start="80.0"/>
    </ScalarVariable>
    <!-- 160 -->
    <ScalarVariable name="field.rotation.slidingFraction" valueReference="159" causality="parameter" variability="fixed" initial="exact" description="Fraction of the stands drilled sliding (no string rotation); the others are rotated">
      <Real unit="1" min="0.0" max="1.0" start="0.5"/>
    </ScalarVariable>
    <!-- 161 -->
    <ScalarVariable name="field.sensor.accelVre" valueReference="160" causality="parameter" variability="fixed" initial="exact" description="Accelerometer vibration rectification coefficient, 1 sigma per axis (quartz pendulous accelerometers: tens of ug/g2)">
      <Real unit="ug/g2" min="0.0" max="1000.0" start="20.0"/>
    </ScalarVariable>
    <!-- 162 -->
    <ScalarVariable name="field.sensor.gyroG" valueReference="161" causality="parameter" variability="fixed" initial="exact" description="FOG g-sensitivity (mass unbalance), in-phase part: 1 sigma of each gyro's coefficient to the specific force along its own axis, drawn per run (OWSG GXY-G1 0.4 deg/h per g)">
      <Real unit="deg/h/g" min="0.0" max="10.0" start="0.4"/>
    </ScalarVariable>
    <!-- 163 -->
    <ScalarVariable name="field.sensor.gyroGQuadrature" valueReference="162" causality="parameter" variability="fixed" initial="exact" description="FOG g-sensitivity, quadrature part: 1 sigma of each of the six cross-axis coefficients, drawn per run (OWSG GXY-G4 1.0 deg/h per g)">
      <Real unit="deg/h/g" min="0.0" max="10.0" start="1.0"/>
    </ScalarVariable>
    <!-- 164 -->
    <ScalarVariable name="field.sensor.gyroGCompensation" valueReference="163" causality="parameter" variability="fixed" initial="exact" description="Fraction of the FOG g-sensitivity the DSP removes with a calibrated coefficient from the measured specific force (0 = none, the preset: OWSG's figures are a calibrated tool's residual; 0.9 = a coefficient known to 10 %)">
      <Real unit="1" min="0.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <!-- 165 -->
    <ScalarVariable name="plan.totalDepth" valueReference="164" causality="parameter" variability="fixed" initial="exact" description="External mode in a field scenario: the measured depth the run drills from the tie-in to its last station, which sets the pipe stretch's share of the filter's depth-scale prior (the built-in trajectory takes its own; default: the standard well's 14 stands of 10 m)">
      <Real unit="m" min="0.0" max="20000.0" start="140.0"/>
    </ScalarVariable>
    <!-- 166 -->
    <ScalarVariable name="imu.vibrationMeanSquare[1]" valueReference="165" causality="input" variability="continuous" description="External mode in a field scenario: mean square of the vibratory acceleration along body x over the sample (DrillModel's output of the same name), for the accelerometers' vibration rectification; 0: none">
      <Real unit="m2/s4" min="0.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 167 -->
    <ScalarVariable name="imu.vibrationMeanSquare[2]" valueReference="166" causality="input" variability="continuous" description="External mode in a field scenario: mean square of the vibratory acceleration along body y (the tool axis)">
      <Real unit="m2/s4" min="0.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 168 -->
    <ScalarVariable name="imu.vibrationMeanSquare[3]" valueReference="167" causality="input" variability="continuous" description="External mode in a field scenario: mean square of the vibratory acceleration along body z">
      <Real unit="m2/s4" min="0.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="63"/>
      <Unknown index="64"/>
      <Unknown index="65"/>
      <Unknown index="66"/>
      <Unknown index="67"/>
      <Unknown index="68"/>
      <Unknown index="69"/>
      <Unknown index="70"/>
      <Unknown index="71"/>
      <Unknown index="72"/>
      <Unknown index="73"/>
      <Unknown index="74"/>
      <Unknown index="75"/>
      <Unknown index="76"/>
      <Unknown index="77"/>
      <Unknown index="78"/>
      <Unknown index="79"/>
      <Unknown index="80"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
      <Unknown index="83"/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
      <Unknown index="91"/>
      <Unknown index="92"/>
      <Unknown index="93"/>
      <Unknown index="94"/>
      <Unknown index="95"/>
      <Unknown index="96"/>
      <Unknown index="97"/>
      <Unknown index="98"/>
      <Unknown index="99"/>
      <Unknown index="100"/>
      <Unknown index="101"/>
      <Unknown index="102"/>
      <Unknown index="103"/>
      <Unknown index="104"/>
      <Unknown index="105"/>
      <Unknown index="106"/>
      <Unknown index="107"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="111"/>
      <Unknown index="112"/>
      <Unknown index="113"/>
      <Unknown index="114"/>
      <Unknown index="115"/>
      <Unknown index="116"/>
      <Unknown index="117"/>
      <Unknown index="118"/>
      <Unknown index="119"/>
      <Unknown index="120"/>
      <Unknown index="121"/>
      <Unknown index="122"/>
      <Unknown index="123"/>
      <Unknown index="124"/>
      <Unknown index="125"/>
      <Unknown index="126"/>
      <Unknown index="127"/>
      <Unknown index="128"/>
      <Unknown index="129"/>
      <Unknown index="130"/>
      <Unknown index="131"/>
      <Unknown index="132"/>
      <Unknown index="133"/>
      <Unknown index="134"/>
      <Unknown index="135"/>
      <Unknown index="136"/>
      <Unknown index="137"/>
      <Unknown index="138"/>
      <Unknown index="139"/>
      <Unknown index="140"/>
      <Unknown index="141"/>
      <Unknown index="142"/>
      <Unknown index="143"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="63"/>
      <Unknown index="64"/>
      <Unknown index="65"/>
      <Unknown index="66"/>
      <Unknown index="67"/>
      <Unknown index="68"/>
      <Unknown index="69"/>
      <Unknown index="70"/>
      <Unknown index="71"/>
      <Unknown index="72"/>
      <Unknown index="73"/>
      <Unknown index="74"/>
      <Unknown index="75"/>
      <Unknown index="76"/>
      <Unknown index="77"/>
      <Unknown index="78"/>
      <Unknown index="79"/>
      <Unknown index="80"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
      <Unknown index="83"/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
      <Unknown index="91"/>
      <Unknown index="92"/>
      <Unknown index="93"/>
      <Unknown index="94"/>
      <Unknown index="95"/>
      <Unknown index="96"/>
      <Unknown index="97"/>
      <Unknown index="98"/>
      <Unknown index="99"/>
      <Unknown index="100"/>
      <Unknown index="101"/>
      <Unknown index="102"/>
      <Unknown index="103"/>
      <Unknown index="104"/>
      <Unknown index="105"/>
      <Unknown index="106"/>
      <Unknown index="107"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="111"/>
      <Unknown index="112"/>
      <Unknown index="113"/>
      <Unknown index="114"/>
      <Unknown index="115"/>
      <Unknown index="116"/>
      <Unknown index="117"/>
      <Unknown index="118"/>
      <Unknown index="119"/>
      <Unknown index="120"/>
      <Unknown index="121"/>
      <Unknown index="122"/>
      <Unknown index="123"/>
      <Unknown index="124"/>
      <Unknown index="125"/>
      <Unknown index="126"/>
      <Unknown index="127"/>
      <Unknown index="128"/>
      <Unknown index="129"/>
      <Unknown index="130"/>
      <Unknown index="131"/>
      <Unknown index="132"/>
      <Unknown index="133"/>
      <Unknown index="134"/>
      <Unknown index="135"/>
      <Unknown index="136"/>
      <Unknown index="137"/>
      <Unknown index="138"/>
      <Unknown index="139"/>
      <Unknown index="140"/>
      <Unknown index="141"/>
      <Unknown index="142"/>
      <Unknown index="143"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
