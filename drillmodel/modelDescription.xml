<?xml version="1.0" encoding="UTF-8"?>
<!-- Generated from drillmodel/src/variables.rs by `fogmwd fmu`; do not edit by hand. -->
<fmiModelDescription fmiVersion="2.0" modelName="DrillModel" guid="{b74be28c-5e10-f414-927d-9c3640de302e}" description="Drilling model: a drilling plan (rate of penetration, build and turn rates, connections every stand, string rotation, toolface indexing at connections) turned into the bottom-hole assembly's true motion and ideal IMU signals for FogMwd's external inputs" version="0.2.0" generationTool="fogmwd 0.2.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="DrillModel" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true" canBeInstantiatedOnlyOncePerProcess="false" needsExecutionTool="false" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" providesDirectionalDerivative="false"/>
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
    <Unit name="m/min">
      <BaseUnit m="1" s="-1" factor="0.016666666666666666"/>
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
    <Unit name="deg/s">
      <BaseUnit s="-1" rad="1" factor="0.017453292519943295"/>
    </Unit>
    <Unit name="deg/30m">
      <BaseUnit m="-1" rad="1" factor="0.0005817764173314432"/>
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
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Scenario" description="Which hole the built-in trajectory drills (docs/field.md)">
      <Enumeration>
        <Item name="Ideal" value="0" description="The paper's ideal hole: every field magnitude 0"/>
        <Item name="Field" value="1" description="Every field effect at its preset value (fogmwd --scenario field)"/>
        <Item name="Custom" value="2" description="The field.* parameters' values (they start at the preset's)"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Pipe connections"/>
    <Category name="logStatusWarning" description="Calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Calls that return fmi2Discard"/>
    <Category name="logStatusError" description="Calls that return fmi2Error"/>
    <Category name="logStatusFatal" description="Calls that return fmi2Fatal"/>
    <Category name="logAll" description="Every message"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="5100.0" stepSize="0.01"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="sampleRate" valueReference="0" causality="parameter" variability="fixed" initial="exact" description="IMU sample rate: the FMU works in whole samples at this rate whatever the communication step (set the same on both FMUs)">
      <Real unit="Hz" min="1.0" max="10000.0" start="100.0"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="initial.latitude" valueReference="1" causality="parameter" variability="fixed" initial="exact" description="Latitude of the tie-in">
      <Real unit="deg" min="-89.0" max="89.0" start="35.0"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="initial.longitude" valueReference="2" causality="parameter" variability="fixed" initial="exact" description="Longitude of the tie-in">
      <Real unit="deg" min="-180.0" max="360.0" start="116.0"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="initial.height" valueReference="3" causality="parameter" variability="fixed" initial="exact" description="Height of the tie-in above the WGS-84 ellipsoid">
      <Real unit="m" min="-12000.0" max="9000.0" start="-1000.0"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="initial.inclination" valueReference="4" causality="parameter" variability="fixed" initial="exact" description="Inclination at the tie-in (0 = straight down)">
      <Real unit="deg" min="0.0" max="180.0" start="20.0"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="initial.azimuth" valueReference="5" causality="parameter" variability="fixed" initial="exact" description="Azimuth at the tie-in (from true north, clockwise)">
      <Real unit="deg" min="0.0" max="360.0" start="180.0"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="initial.toolface" valueReference="6" causality="parameter" variability="fixed" initial="exact" description="Toolface at the tie-in (from the high side)">
      <Real unit="deg" min="-360.0" max="360.0" start="0.0"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="initial.md" valueReference="7" causality="parameter" variability="fixed" initial="exact" description="Measured depth of the tie-in: the tally and the measured depths count from it">
      <Real unit="m" min="0.0" max="20000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="plan.buildRate" valueReference="8" causality="parameter" variability="fixed" initial="exact" description="Inclination change per 30 m of measured depth (default: the paper's 20 to 50 deg over 142 m)">
      <Real unit="deg/30m" min="-30.0" max="30.0" start="6.338028169014084"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="plan.turnRate" valueReference="9" causality="parameter" variability="fixed" initial="exact" description="Azimuth change per 30 m of measured depth">
      <Real unit="deg/30m" min="-30.0" max="30.0" start="0.0"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="plan.rateOfPenetration" valueReference="10" causality="parameter" variability="fixed" initial="exact" description="Rate of penetration: speed along the hole while drilling a stand">
      <Real unit="m/min" min="0.001" max="10.0" start="2.0"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="plan.standLength" valueReference="11" causality="parameter" variability="fixed" initial="exact" description="Length drilled between connections; a pipe connection (survey station) at the start of each stop">
      <Real unit="m" min="1.0" max="50.0" start="10.0"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="plan.connectionDuration" valueReference="12" causality="parameter" variability="fixed" initial="exact" description="Duration of each stop for a connection (at least two sample periods, more than plan.rampDuration)">
      <Real unit="s" min="0.0" max="86400.0" start="60.0"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="plan.rampDuration" valueReference="13" causality="parameter" variability="fixed" initial="exact" description="Duration of each start and stop of the string, a quintic ramp (at least two sample periods, less than the stop and the drilling time per stand)">
      <Real unit="s" min="0.0" max="86400.0" start="2.0"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="plan.stringRotation" valueReference="14" causality="parameter" variability="fixed" initial="exact" description="Rotation of the tool about its axis, constant">
      <Real unit="deg/s" min="-720.0" max="720.0" start="0.0"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="plan.toolfaceIndex" valueReference="15" causality="parameter" variability="fixed" initial="exact" description="Toolface indexing: the string is turned by this angle during every connection, 0 = none">
      <Real unit="deg" min="-360.0" max="360.0" start="0.0"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="plan.toolfaceIndexDuration" valueReference="16" causality="parameter" variability="fixed" initial="exact" description="Duration of each indexing turn, centred in the stop's zero-speed part (at least two sample periods, at most plan.connectionDuration - plan.rampDuration)">
      <Real unit="s" min="0.0" max="86400.0" start="20.0"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="plan.duration" valueReference="17" causality="parameter" variability="fixed" initial="exact" description="Length of the plan; stepping past it returns fmi2Discard">
      <Real unit="s" min="1.0" max="10000000.0" start="5100.0"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="imu.angularRate[1]" valueReference="18" causality="output" variability="continuous" description="Ideal body angular rate omega_ib^b, x: the mean over the last communication step (exactly the last sample's mean when the step is one sample)">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="imu.angularRate[2]" valueReference="19" causality="output" variability="continuous" description="Ideal body angular rate, y (the tool axis, down-hole), mean over the last step">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="imu.angularRate[3]" valueReference="20" causality="output" variability="continuous" description="Ideal body angular rate, z (the high side at toolface 0; y is the tool axis), mean over the last step">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="imu.specificForce[1]" valueReference="21" causality="output" variability="continuous" description="Ideal body specific force f^b, x (mean over the last step)">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="imu.specificForce[2]" valueReference="22" causality="output" variability="continuous" description="Ideal body specific force, y (the tool axis, down-hole), mean over the last step">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="imu.specificForce[3]" valueReference="23" causality="output" variability="continuous" description="Ideal body specific force, z (the high side at toolface 0; y is the tool axis), mean over the last step">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="tally.md" valueReference="24" causality="output" variability="continuous" description="Measured depth of the pipe tally: initial.md plus the stands drilled, changed at each connection">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="drilling.active" valueReference="25" causality="output" variability="discrete" description="The string is moving at the end of the last step (named drilling before version 0.2.0: a name may not be both a variable and the parent of drilling.rop)">
      <Boolean/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="drilling.rop" valueReference="26" causality="output" variability="continuous" description="The plan's rate of penetration (plan.rateOfPenetration in m/s), as the rig's set point for FogMwd's M4">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="connection" valueReference="27" causality="output" variability="discrete" description="A pipe connection (survey station) happened in the last step">
      <Boolean/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="connections" valueReference="28" causality="output" variability="discrete" description="Pipe connections so far">
      <Integer/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="samples" valueReference="29" causality="output" variability="discrete" description="Samples generated since the start">
      <Integer/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="truth.latitude" valueReference="30" causality="output" variability="continuous" description="True latitude">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="truth.longitude" valueReference="31" causality="output" variability="continuous" description="True longitude">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="truth.height" valueReference="32" causality="output" variability="continuous" description="True height above the WGS-84 ellipsoid">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="truth.velocity[1]" valueReference="33" causality="output" variability="continuous" description="True velocity, east">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 35 -->
    <ScalarVariable name="truth.velocity[2]" valueReference="34" causality="output" variability="continuous" description="True velocity, north">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 36 -->
    <ScalarVariable name="truth.velocity[3]" valueReference="35" causality="output" variability="continuous" description="True velocity, up">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 37 -->
    <ScalarVariable name="truth.inclination" valueReference="36" causality="output" variability="continuous" description="True inclination">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- 38 -->
    <ScalarVariable name="truth.azimuth" valueReference="37" causality="output" variability="continuous" description="True azimuth">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- 39 -->
    <ScalarVariable name="truth.toolface" valueReference="38" causality="output" variability="continuous" description="True toolface">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- 40 -->
    <ScalarVariable name="truth.md" valueReference="39" causality="output" variability="continuous" description="True measured depth drilled since the tie-in">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 41 -->
    <ScalarVariable name="scenario" valueReference="40" causality="parameter" variability="fixed" initial="exact" description="The hole: an item of the Scenario type (Ideal, Field = the preset of fogmwd --scenario field, Custom = the field.* values); FogMwd draws it from sensor.seed (as fogmwd simulate --seed), DrillModel from field.seed">
      <Enumeration declaredType="Scenario" min="0" max="2" start="0"/>
    </ScalarVariable>
    <!-- 42 -->
    <ScalarVariable name="field.seed" valueReference="41" causality="parameter" variability="fixed" initial="exact" description="Seed of the field effects' draws (FogMwd's built-in trajectory draws them from its sensor.seed)">
      <Integer min="0" max="2147483647" start="1"/>
    </ScalarVariable>
    <!-- 43 -->
    <ScalarVariable name="field.depth.scaleSigma" valueReference="42" causality="parameter" variability="fixed" initial="exact" description="Depth scale factor error, 1 sigma, drawn per run (OWSG DSFS 5.6e-4): the tally's MD is (1 + s) times the true MD">
      <Real unit="1" min="0.0" max="0.01" start="0.00056"/>
    </ScalarVariable>
    <!-- 44 -->
    <ScalarVariable name="field.depth.stretchSigma" valueReference="43" causality="parameter" variability="fixed" initial="exact" description="Pipe stretch and thermal elongation, 1 sigma, drawn per run (OWSG DSTG 2.5e-7 /m): a depth error of k x MD x TVD">
      <Real unit="1/m" min="0.0" max="1e-5" start="2.5e-7"/>
    </ScalarVariable>
    <!-- 45 -->
    <ScalarVariable name="field.depth.referenceSigma" valueReference="44" causality="parameter" variability="fixed" initial="exact" description="Depth reference error, 1 sigma, drawn per run (OWSG DRFR 0.35 m): every tally depth offset by the same amount">
      <Real unit="m" min="0.0" max="5.0" start="0.35"/>
    </ScalarVariable>
    <!-- 46 -->
    <ScalarVariable name="field.depth.standSigma" valueReference="45" causality="parameter" variability="fixed" initial="exact" description="Measurement error of each stand in the tally, 1 sigma, drawn per stand (a steel tape on a stand: about 1 cm)">
      <Real unit="m" min="0.0" max="0.5" start="0.01"/>
    </ScalarVariable>
    <!-- 47 -->
    <ScalarVariable name="field.misalignment.sigma" valueReference="46" causality="parameter" variability="fixed" initial="exact" description="Tool-to-hole misalignment, 1 sigma of each of two constant angles, drawn per run (OWSG XYM1, XYM2 0.1 deg)">
      <Real unit="deg" min="0.0" max="2.0" start="0.1"/>
    </ScalarVariable>
    <!-- 48 -->
    <ScalarVariable name="field.misalignment.sagSigma" valueReference="47" causality="parameter" variability="fixed" initial="exact" description="BHA sag at 90 deg inclination, 1 sigma, drawn per run (OWSG SAGE 0.2 deg): the tool axis droops below the hole axis, growing with inclination">
      <Real unit="deg" min="0.0" max="2.0" start="0.2"/>
    </ScalarVariable>
    <!-- 49 -->
    <ScalarVariable name="field.tortuosity.curvature" valueReference="48" causality="parameter" variability="fixed" initial="exact" description="RMS curvature of the hole's wander about the planned arc between stations (OWSG XCL tortuosity 0.000573 rad/m, 1 deg per 100 ft)">
      <Real unit="rad/m" min="0.0" max="0.01" start="0.000573"/>
    </ScalarVariable>
    <!-- 50 -->
    <ScalarVariable name="field.tortuosity.wavelength" valueReference="49" causality="parameter" variability="fixed" initial="exact" description="Typical wavelength of the wander along the hole (spiralling holes: a few metres)">
      <Real unit="m" min="0.0" max="100.0" start="5.0"/>
    </ScalarVariable>
    <!-- 51 -->
    <ScalarVariable name="field.vibration.lateral" valueReference="50" causality="parameter" variability="fixed" initial="exact" description="RMS lateral velocity of the tool while drilling (the filter's NHC noise level)">
      <Real unit="m/s" min="0.0" max="1.0" start="0.005"/>
    </ScalarVariable>
    <!-- 52 -->
    <ScalarVariable name="field.vibration.rest" valueReference="51" causality="parameter" variability="fixed" initial="exact" description="RMS velocity of the tool at rest: mud pumps, a string never quite still (the ZUPT's noise level)">
      <Real unit="m/s" min="0.0" max="1.0" start="0.001"/>
    </ScalarVariable>
    <!-- 53 -->
    <ScalarVariable name="field.shocks.rate" valueReference="52" causality="parameter" variability="fixed" initial="exact" description="Mean rate of shocks while drilling (Poisson)">
      <Real unit="1/h" min="0.0" max="3600.0" start="30.0"/>
    </ScalarVariable>
    <!-- 54 -->
    <ScalarVariable name="field.shocks.axial" valueReference="53" causality="parameter" variability="fixed" initial="exact" description="Peak axial acceleration of a shock, 1 sigma">
      <Real unit="g" min="0.0" max="100.0" start="5.0"/>
    </ScalarVariable>
    <!-- 55 -->
    <ScalarVariable name="field.shocks.lateral" valueReference="54" causality="parameter" variability="fixed" initial="exact" description="Peak lateral acceleration of a shock, 1 sigma">
      <Real unit="g" min="0.0" max="100.0" start="10.0"/>
    </ScalarVariable>
    <!-- 56 -->
    <ScalarVariable name="field.rotation.rpm" valueReference="55" causality="parameter" variability="fixed" initial="exact" description="String rotation while rotary drilling (60 to 120 rpm is typical)">
      <Real unit="rpm" min="0.0" max="300.0" start="80.0"/>
    </ScalarVariable>
    <!-- 57 -->
    <ScalarVariable name="field.rotation.slidingFraction" valueReference="56" causality="parameter" variability="fixed" initial="exact" description="Fraction of the stands drilled sliding (no string rotation); the others are rotated">
      <Real unit="1" min="0.0" max="1.0" start="0.5"/>
    </ScalarVariable>
    <!-- 58 -->
    <ScalarVariable name="field.sensor.accelVre" valueReference="57" causality="parameter" variability="fixed" initial="exact" description="Accelerometer vibration rectification coefficient, 1 sigma per axis (quartz pendulous accelerometers: tens of ug/g2)">
      <Real unit="ug/g2" min="0.0" max="1000.0" start="20.0"/>
    </ScalarVariable>
    <!-- 59 -->
    <ScalarVariable name="field.sensor.gyroG" valueReference="58" causality="parameter" variability="fixed" initial="exact" description="FOG g-sensitivity (mass unbalance), in-phase part: 1 sigma of each gyro's coefficient to the specific force along its own axis, drawn per run (OWSG GXY-G1 0.4 deg/h per g)">
      <Real unit="deg/h/g" min="0.0" max="10.0" start="0.4"/>
    </ScalarVariable>
    <!-- 60 -->
    <ScalarVariable name="field.sensor.gyroGQuadrature" valueReference="59" causality="parameter" variability="fixed" initial="exact" description="FOG g-sensitivity, quadrature part: 1 sigma of each of the six cross-axis coefficients, drawn per run (OWSG GXY-G4 1.0 deg/h per g)">
      <Real unit="deg/h/g" min="0.0" max="10.0" start="1.0"/>
    </ScalarVariable>
    <!-- 61 -->
    <ScalarVariable name="field.sensor.gyroGCompensation" valueReference="60" causality="parameter" variability="fixed" initial="exact" description="Fraction of the FOG g-sensitivity the DSP removes with a calibrated coefficient from the measured specific force (0 = none, the preset: OWSG's figures are a calibrated tool's residual; 0.9 = a coefficient known to 10 %)">
      <Real unit="1" min="0.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <!-- 62 -->
    <ScalarVariable name="imu.vibrationMeanSquare[1]" valueReference="61" causality="output" variability="continuous" description="Mean square of the vibratory acceleration (the vibration's tones and the shocks) along body x, the mean over the last step's samples of each sample's: what a pendulous accelerometer rectifies">
      <Real unit="m2/s4"/>
    </ScalarVariable>
    <!-- 63 -->
    <ScalarVariable name="imu.vibrationMeanSquare[2]" valueReference="62" causality="output" variability="continuous" description="Mean square of the vibratory acceleration along body y (the tool axis), mean over the last step">
      <Real unit="m2/s4"/>
    </ScalarVariable>
    <!-- 64 -->
    <ScalarVariable name="imu.vibrationMeanSquare[3]" valueReference="63" causality="output" variability="continuous" description="Mean square of the vibratory acceleration along body z, mean over the last step">
      <Real unit="m2/s4"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
