<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Vehicle" guid="{a3f1c9e2-7d4b-4e8a-9c61-2b5d8f0e7a13}" description="Pitch-plane braking model of a small sports car: body, suspension, Magic Formula tyres, brake ramp with lock or ABS, rear-wing actuator" version="0.1.0" generationTool="fmi2 (Rust) 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Vehicle" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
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
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="BrakeMode" description="How the brakes are applied after the braking decision">
      <Enumeration>
        <Item name="lock" value="1" description="The study's simplified ABS: torque ramps past the tyre peak into lock"/>
        <Item name="abs" value="2" description="Slip-target controller holding each axle at its Magic Formula peak"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="WingMode" description="What the rear wing does at the braking decision">
      <Enumeration>
        <Item name="stationary" value="1" description="Scenario A: the wing stays at 0"/>
        <Item name="moving" value="2" description="Scenario B: the wing swings to its air-brake angle"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="AtStandstill" description="What the car does once it has stopped">
      <Enumeration>
        <Item name="terminate" value="1" description="The run ends: fmi2DoStep returns fmi2Discard with fmi2Terminated"/>
        <Item name="hold" value="2" description="The car stays at rest where it stopped and every step returns fmi2OK"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Initialization, reset, termination and other events of a run"/>
    <Category name="logStatusWarning" description="Messages returned with fmi2Warning"/>
    <Category name="logStatusDiscard" description="Why a step was discarded or the model asked to terminate"/>
    <Category name="logStatusError" description="Why a call failed with fmi2Error (always logged)"/>
    <Category name="logStatusFatal" description="Why a call failed with fmi2Fatal, panics included (always logged)"/>
    <Category name="logCalls" description="Every FMI function call with its arguments (verbose)"/>
    <Category name="logAll" description="Every category above"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.005"/>
  <ModelVariables>
    <ScalarVariable name="sprung_mass" valueReference="0" description="Sprung mass with two occupants (study: 1300 kg)" causality="parameter" variability="fixed">
      <Real unit="kg" min="5e-324" start="1300"/>
    </ScalarVariable>
    <ScalarVariable name="pitch_inertia" valueReference="1" description="Pitch moment of inertia of the sprung mass (study: 1200 kg m2)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="5e-324" start="1200"/>
    </ScalarVariable>
    <ScalarVariable name="wheelbase" valueReference="2" description="Wheelbase (CRX del Sol: 2.37 m)" causality="parameter" variability="fixed">
      <Real unit="m" min="5e-324" start="2.37"/>
    </ScalarVariable>
    <ScalarVariable name="cg_to_front_axle" valueReference="3" description="Distance from the front axle back to the sprung CG (0.44 L: 56 % front)" causality="parameter" variability="fixed">
      <Real unit="m" min="5e-324" start="1.0428"/>
    </ScalarVariable>
    <ScalarVariable name="cg_height" valueReference="4" description="Height of the sprung CG above the road at design position" causality="parameter" variability="fixed">
      <Real unit="m" min="5e-324" start="0.48"/>
    </ScalarVariable>
    <ScalarVariable name="unsprung_mass_front" valueReference="5" description="Unsprung mass of the front axle, both corners" causality="parameter" variability="fixed">
      <Real unit="kg" min="5e-324" start="70"/>
    </ScalarVariable>
    <ScalarVariable name="unsprung_mass_rear" valueReference="6" description="Unsprung mass of the rear axle, both corners" causality="parameter" variability="fixed">
      <Real unit="kg" min="5e-324" start="60"/>
    </ScalarVariable>
    <ScalarVariable name="wheel_inertia" valueReference="7" description="Spin inertia of one wheel with tyre and brake disc" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="5e-324" start="0.9"/>
    </ScalarVariable>
    <ScalarVariable name="spring_rate_front" valueReference="8" description="Suspension wheel rate per front corner (study: 61 N/mm)" causality="parameter" variability="fixed">
      <Real unit="N/m" min="5e-324" start="61000"/>
    </ScalarVariable>
    <ScalarVariable name="spring_rate_rear" valueReference="9" description="Suspension wheel rate per rear corner (study: 44 N/mm)" causality="parameter" variability="fixed">
      <Real unit="N/m" min="5e-324" start="44000"/>
    </ScalarVariable>
    <ScalarVariable name="damper_front_knee" valueReference="10" description="Front damper: speed where low-speed damping ends" causality="parameter" variability="fixed">
      <Real unit="m/s" min="5e-324" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="damper_front_bump_low" valueReference="11" description="Front damper per corner: low-speed bump damping" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="2500"/>
    </ScalarVariable>
    <ScalarVariable name="damper_front_bump_high" valueReference="12" description="Front damper per corner: high-speed bump damping" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="1000"/>
    </ScalarVariable>
    <ScalarVariable name="damper_front_rebound_low" valueReference="13" description="Front damper per corner: low-speed rebound damping" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="5000"/>
    </ScalarVariable>
    <ScalarVariable name="damper_front_rebound_high" valueReference="14" description="Front damper per corner: high-speed rebound damping" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="2000"/>
    </ScalarVariable>
    <ScalarVariable name="damper_rear_knee" valueReference="15" description="Rear damper: speed where low-speed damping ends" causality="parameter" variability="fixed">
      <Real unit="m/s" min="5e-324" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="damper_rear_bump_low" valueReference="16" description="Rear damper per corner: low-speed bump damping" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="1900"/>
    </ScalarVariable>
    <ScalarVariable name="damper_rear_bump_high" valueReference="17" description="Rear damper per corner: high-speed bump damping" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="760"/>
    </ScalarVariable>
    <ScalarVariable name="damper_rear_rebound_low" valueReference="18" description="Rear damper per corner: low-speed rebound damping" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="3800"/>
    </ScalarVariable>
    <ScalarVariable name="damper_rear_rebound_high" valueReference="19" description="Rear damper per corner: high-speed rebound damping" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="1520"/>
    </ScalarVariable>
    <ScalarVariable name="bump_stop_clearance" valueReference="20" description="Suspension travel from design before the bump stops engage" causality="parameter" variability="fixed">
      <Real unit="m" min="5e-324" start="0.07"/>
    </ScalarVariable>
    <ScalarVariable name="bump_stop_rate" valueReference="21" description="Bump-stop rate per corner once engaged" causality="parameter" variability="fixed">
      <Real unit="N/m" min="0" start="500000"/>
    </ScalarVariable>
    <ScalarVariable name="tyre_free_radius" valueReference="22" description="Tyre free radius (study: 261 mm)" causality="parameter" variability="fixed">
      <Real unit="m" min="5e-324" start="0.261"/>
    </ScalarVariable>
    <ScalarVariable name="tyre_vertical_stiffness" valueReference="23" description="Tyre vertical stiffness per tyre (study: 310 N/mm)" causality="parameter" variability="fixed">
      <Real unit="N/m" min="5e-324" start="310000"/>
    </ScalarVariable>
    <ScalarVariable name="tyre_vertical_damping" valueReference="24" description="Tyre vertical damping per tyre (study: 3.1 N s/mm)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="3100"/>
    </ScalarVariable>
    <ScalarVariable name="road_friction" valueReference="25" description="Road friction: scales the tyre's own peak friction as in Adams road files (study: 0.71)" causality="parameter" variability="fixed">
      <Real min="5e-324" start="0.71"/>
    </ScalarVariable>
    <ScalarVariable name="mf_B" valueReference="26" description="Magic Formula stiffness factor B of the tyre on a nominal road" causality="parameter" variability="fixed">
      <Real min="5e-324" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="mf_C" valueReference="27" description="Magic Formula shape factor C" causality="parameter" variability="fixed">
      <Real min="5e-324" start="1.65"/>
    </ScalarVariable>
    <ScalarVariable name="mf_D" valueReference="28" description="Magic Formula peak factor D: the tyre's own peak friction on a nominal road" causality="parameter" variability="fixed">
      <Real min="5e-324" start="1.241"/>
    </ScalarVariable>
    <ScalarVariable name="mf_E" valueReference="29" description="Magic Formula curvature factor E" causality="parameter" variability="fixed">
      <Real start="0.97"/>
    </ScalarVariable>
    <ScalarVariable name="rolling_resistance" valueReference="30" description="Rolling resistance coefficient" causality="parameter" variability="fixed">
      <Real min="0" start="0.012"/>
    </ScalarVariable>
    <ScalarVariable name="tyre_low_speed" valueReference="31" description="Speed below which the slip definition uses this speed as its denominator" causality="parameter" variability="fixed">
      <Real unit="m/s" min="5e-324" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="brake_torque_front" valueReference="32" description="Full brake torque of the front axle" causality="parameter" variability="fixed">
      <Real unit="N.m" min="0" start="3000"/>
    </ScalarVariable>
    <ScalarVariable name="brake_torque_rear" valueReference="33" description="Full brake torque of the rear axle" causality="parameter" variability="fixed">
      <Real unit="N.m" min="0" start="1500"/>
    </ScalarVariable>
    <ScalarVariable name="brake_start" valueReference="34" description="Time of the braking decision" causality="parameter" variability="fixed">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="brake_ramp_time" valueReference="35" description="Time for the brake torque to rise from zero to full (study: 0.5 s)" causality="parameter" variability="fixed">
      <Real unit="s" min="0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="abs_gain" valueReference="36" description="ABS: brake torque correction per unit slip error" causality="parameter" variability="fixed">
      <Real unit="N.m" min="0" start="20000"/>
    </ScalarVariable>
    <ScalarVariable name="wing_max_angle" valueReference="37" description="Air-brake wing angle (study: 50 degrees)" causality="parameter" variability="fixed">
      <Real unit="rad" min="0" start="0.8726646259971648"/>
    </ScalarVariable>
    <ScalarVariable name="wing_rotation_rate" valueReference="38" description="Wing rotation rate when moving (study: 5.82 rad/s)" causality="parameter" variability="fixed">
      <Real unit="rad/s" min="0" start="5.82"/>
    </ScalarVariable>
    <ScalarVariable name="wing_delay" valueReference="43" description="Time from the braking decision to the start of the wing's swing (moving wing)" causality="parameter" variability="fixed">
      <Real unit="s" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="v0" valueReference="39" description="Initial cruising speed (study: 40.31 m/s)" causality="parameter" variability="fixed">
      <Real unit="m/s" min="0" start="40.31"/>
    </ScalarVariable>
    <ScalarVariable name="friction_speed_decay" valueReference="42" description="Friction decay with sliding speed (MF-Tyre LMUV): mu / (1 + decay Vs / 16.7 m/s)" causality="parameter" variability="fixed">
      <Real min="0" start="0.13"/>
    </ScalarVariable>
    <ScalarVariable name="stop_speed" valueReference="40" description="Speed below which the car counts as stopped (at_standstill says what follows)" causality="parameter" variability="fixed">
      <Real unit="m/s" min="5e-324" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="substep" valueReference="41" description="Internal integration substep" causality="parameter" variability="fixed">
      <Real unit="s" min="5e-324" max="0.01" start="0.0002"/>
    </ScalarVariable>
    <ScalarVariable name="brake_mode" valueReference="0" description="How the brakes are applied" causality="parameter" variability="fixed">
      <Enumeration declaredType="BrakeMode" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="wing_mode" valueReference="1" description="What the rear wing does at the braking decision" causality="parameter" variability="fixed">
      <Enumeration declaredType="WingMode" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="at_standstill" valueReference="2" description="What the car does once stopped: end the run, or stay at rest with every step fmi2OK" causality="parameter" variability="fixed">
      <Enumeration declaredType="AtStandstill" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="aero_Fx" valueReference="100" description="Aerodynamic longitudinal force on the body (ISO 8855; drag is negative)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="aero_Fz" valueReference="101" description="Aerodynamic vertical force on the body (ISO 8855; downforce is negative)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="aero_My" valueReference="102" description="Aerodynamic pitching moment about the actual CG (nose-down positive)" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="x" valueReference="200" description="CG position along the road" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vx" valueReference="201" description="Forward speed" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="ax" valueReference="202" description="Longitudinal acceleration (braking is negative)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="heave" valueReference="203" description="CG vertical displacement from the design position (up)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="heave_rate" valueReference="204" description="Heave rate" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="pitch" valueReference="205" description="Pitch angle from design (nose-down positive)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="pitch_rate" valueReference="206" description="Pitch rate" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="wing_angle" valueReference="207" description="Wing angle relative to the body (0 = zero position)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="wing_rate" valueReference="208" description="Wing angular rate" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega_front" valueReference="209" description="Front wheel speed" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega_rear" valueReference="210" description="Rear wheel speed" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="slip_front" valueReference="211" description="Front longitudinal slip ratio (braking negative)" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="slip_rear" valueReference="212" description="Rear longitudinal slip ratio" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="Fz_front" valueReference="213" description="Front axle normal load from the road" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="Fz_rear" valueReference="214" description="Rear axle normal load from the road" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="load_ratio" valueReference="215" description="Front/rear axle normal load ratio" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="Fx_front" valueReference="216" description="Front axle longitudinal tyre force" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="Fx_rear" valueReference="217" description="Rear axle longitudinal tyre force" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="brake_front" valueReference="218" description="Front axle brake torque applied" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="brake_rear" valueReference="219" description="Rear axle brake torque applied" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="distance" valueReference="220" description="Distance travelled since the start" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="stopped" valueReference="0" description="The car has stopped" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="51" dependencies="" dependenciesKind=""/>
      <Unknown index="52" dependencies="" dependenciesKind=""/>
      <Unknown index="53"/>
      <Unknown index="54" dependencies="" dependenciesKind=""/>
      <Unknown index="55" dependencies="" dependenciesKind=""/>
      <Unknown index="56" dependencies="" dependenciesKind=""/>
      <Unknown index="57" dependencies="" dependenciesKind=""/>
      <Unknown index="58" dependencies="" dependenciesKind=""/>
      <Unknown index="59" dependencies="" dependenciesKind=""/>
      <Unknown index="60" dependencies="" dependenciesKind=""/>
      <Unknown index="61" dependencies="" dependenciesKind=""/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
      <Unknown index="65"/>
      <Unknown index="66"/>
      <Unknown index="67"/>
      <Unknown index="68"/>
      <Unknown index="69"/>
      <Unknown index="70"/>
      <Unknown index="71" dependencies="" dependenciesKind=""/>
      <Unknown index="72" dependencies="" dependenciesKind=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="51"/>
      <Unknown index="52"/>
      <Unknown index="53"/>
      <Unknown index="54"/>
      <Unknown index="55"/>
      <Unknown index="56"/>
      <Unknown index="57"/>
      <Unknown index="58"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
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
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
