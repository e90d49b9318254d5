<?xml version="1.0" encoding="UTF-8"?>
<!-- Generated from drillmodel/src/variables.rs by `fogmwd fmu`; do not edit by hand. -->
<fmiModelDescription fmiVersion="2.0" modelName="DrillModel" guid="{163e5de5-e691-abd1-fdf1-74993ed63a35}" description="Drilling model: a drilling plan (rate of penetration, build and turn rates, connections every stand, string rotation, toolface indexing at connections) turned into the bottom-hole assembly's true motion and ideal IMU signals for FogMwd's external inputs" version="0.2.0" generationTool="fogmwd 0.2.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="DrillModel" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true" canBeInstantiatedOnlyOncePerProcess="false" needsExecutionTool="false" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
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
  </UnitDefinitions>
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
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
