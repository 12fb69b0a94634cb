<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Flow" guid="{6e2b9d41-0c7f-4a53-b8e6-91d3f5a7c204}" description="2D unsteady lattice Boltzmann CFD of moving bodies (square beam rig, braking car with a rotating wing): forces and moment for co-simulation" version="0.1.0" generationTool="fmi2 (Rust) 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Flow" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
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
    <Unit name="m2/s">
      <BaseUnit m="2" s="-1"/>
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
  <LogCategories>
    <Category name="logEvents" description="Initialization, reset, termination and other events of a run"/>
    <Category name="logStatusWarning" description="Messages returned with fmi2Warning"/>
    <Category name="logStatusDiscard" description="Why a step was discarded or the model asked to terminate"/>
    <Category name="logStatusError" description="Why a call failed with fmi2Error (always logged)"/>
    <Category name="logStatusFatal" description="Why a call failed with fmi2Fatal, panics included (always logged)"/>
    <Category name="logCalls" description="Every FMI function call with its arguments (verbose)"/>
    <Category name="logAll" description="Every category above"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.005"/>
  <ModelVariables>
    <ScalarVariable name="resolution" valueReference="0" description="Grid spacing of the base lattice, refined boxes aside (0: the configuration's default, 2.5 mm for the beam, 75 mm for the car)" causality="parameter" variability="fixed">
      <Real unit="m" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="density" valueReference="1" description="Air density" causality="parameter" variability="fixed">
      <Real unit="kg/m3" min="5e-324" start="1.225"/>
    </ScalarVariable>
    <ScalarVariable name="viscosity" valueReference="2" description="Kinematic viscosity of the air" causality="parameter" variability="fixed">
      <Real unit="m2/s" min="5e-324" start="0.000015"/>
    </ScalarVariable>
    <ScalarVariable name="span" valueReference="3" description="Span every part's 2D forces per metre are multiplied by (0: each part's default, the beam's 0.54 m length, the car body's effective width and the car wing's span)" causality="parameter" variability="fixed">
      <Real unit="m" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="span_body" valueReference="17" description="The body's own span for its 2D forces per metre (0: span, or its default)" causality="parameter" variability="fixed">
      <Real unit="m" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="span_wing" valueReference="18" description="The wing's own span for its 2D forces per metre (0: span, or its default)" causality="parameter" variability="fixed">
      <Real unit="m" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mach_limit" valueReference="4" description="Lattice Mach number of the fastest free stream; sets the lattice time step" causality="parameter" variability="fixed">
      <Real min="5e-324" max="0.3" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="max_speed" valueReference="5" description="Fastest free-stream speed of the run (0: the initial speed input)" causality="parameter" variability="fixed">
      <Real unit="m/s" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="smagorinsky" valueReference="6" description="Smagorinsky constant of the subgrid model (0: none)" causality="parameter" variability="fixed">
      <Real min="0" max="0.5" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="hybrid_share" valueReference="19" description="Share of the non-equilibrium stress taken from central differences of the velocity (hybrid recursive regularized collision; 0: none, -1: the configuration's default)" causality="parameter" variability="fixed">
      <Real min="-1" max="1" start="-1"/>
    </ScalarVariable>
    <ScalarVariable name="domain_upstream" valueReference="7" description="Domain length ahead of the reference point (0: the configuration's default)" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="domain_downstream" valueReference="8" description="Domain length behind the reference point (0: the configuration's default)" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="domain_below" valueReference="9" description="Domain height below the reference point (0: the configuration's default)" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="domain_above" valueReference="10" description="Domain height above the reference point (0: the configuration's default)" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="warmup_time" valueReference="11" description="Flow time run at the initial inputs before the start, to develop the flow" causality="parameter" variability="fixed">
      <Real unit="s" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="output_interval" valueReference="12" description="Interval between flow-field outputs" causality="parameter" variability="fixed">
      <Real unit="s" min="0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="turbulence_intensity" valueReference="13" description="Inflow turbulence: rms velocity of each component over the speed (the study's tunnel: 0.04; 0: steady inflow)" causality="parameter" variability="fixed">
      <Real min="0" max="0.2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="turbulence_length" valueReference="14" description="Integral length scale of the inflow turbulence (the study's tunnel: 0.05 m)" causality="parameter" variability="fixed">
      <Real unit="m" min="0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="cg_to_front_axle" valueReference="15" description="Car: distance of the centre of gravity behind the front axle, as the Vehicle FMU's parameter (the moment reference)" causality="parameter" variability="fixed">
      <Real unit="m" min="5e-324" start="1.0428"/>
    </ScalarVariable>
    <ScalarVariable name="cg_height" valueReference="16" description="Car: height of the centre of gravity above the road, as the Vehicle FMU's parameter" causality="parameter" variability="fixed">
      <Real unit="m" min="5e-324" start="0.48"/>
    </ScalarVariable>
    <ScalarVariable name="refinement_levels" valueReference="0" description="Levels of the configuration's refined boxes used, each halving the grid spacing inside them (-1: the configuration's default; 0: a uniform grid at resolution)" causality="parameter" variability="fixed">
      <Integer min="-1" max="6" start="-1"/>
    </ScalarVariable>
    <ScalarVariable name="configuration" valueReference="0" description="Geometry: beam (the study's square-beam rig) or car (the study's car with splitter and rotating rear wing, over the road)" causality="parameter" variability="fixed">
      <String start="beam"/>
    </ScalarVariable>
    <ScalarVariable name="model" valueReference="3" description="Aerodynamics: cfd (the unsteady flow solved) or quasi-steady (steady CFD coefficients from resources/maps/ times the dynamic pressure: the car over wing angle, pitch and heave, the beam over the angle atan(heave_rate / speed) of its relative wind)" causality="parameter" variability="fixed">
      <String start="cfd"/>
    </ScalarVariable>
    <ScalarVariable name="wing_model" valueReference="5" description="Car: finite (the wing's 2D section corrected to its aspect ratio span_wing / chord: lifting line below stall, Hoerner's plates above) or section (the 2D section's loads times span_wing)" causality="parameter" variability="fixed">
      <String start="finite"/>
    </ScalarVariable>
    <ScalarVariable name="map_file" valueReference="4" description="model = quasi-steady: the coefficient map to use instead of the FMU's resources/maps/&lt;configuration&gt;-quasi-steady.json, a file of the same format (empty: the FMU's own)" causality="parameter" variability="fixed">
      <String start=""/>
    </ScalarVariable>
    <ScalarVariable name="cache_dir" valueReference="2" description="Directory of warmed-up flows, so a rerun with the same parameters skips the warm-up (empty: $XDG_CACHE_HOME/fmu-flow or ~/.cache/fmu-flow; off: no cache)" causality="parameter" variability="fixed">
      <String start=""/>
    </ScalarVariable>
    <ScalarVariable name="output_dir" valueReference="1" description="Directory for flow-field pictures (PNG, vorticity) and VTK image data (empty: none)" causality="parameter" variability="fixed">
      <String start=""/>
    </ScalarVariable>
    <ScalarVariable name="speed" valueReference="100" description="Forward speed through still air" causality="input" variability="continuous">
      <Real unit="m/s" min="0" start="4"/>
    </ScalarVariable>
    <ScalarVariable name="accel" valueReference="101" description="Longitudinal acceleration (braking is negative)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="heave" valueReference="102" description="Vertical displacement of the reference point (CG) from its design position" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="heave_rate" valueReference="103" description="Heave rate" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="pitch" valueReference="104" description="Pitch angle (nose-down positive)" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="pitch_rate" valueReference="105" description="Pitch rate" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="wing_angle" valueReference="106" description="Wing angle relative to the body, positive leading edge down like pitch (0: zero position; the beam has no wing)" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="wing_rate" valueReference="107" description="Wing angular rate" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Fx" valueReference="200" description="Longitudinal force on all parts (drag is negative), mean over the last step" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="Fz" valueReference="201" description="Vertical force on all parts (downforce is negative), mean over the last step" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="My" valueReference="202" description="Pitching moment on all parts about the actual reference point (CG), nose-down positive" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="Fx_body" valueReference="203" description="Longitudinal force on the body parts" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="Fz_body" valueReference="204" description="Vertical force on the body parts" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="My_body" valueReference="205" description="Pitching moment on the body parts about the actual CG" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="Fx_wing" valueReference="206" description="Longitudinal force on the wing" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="Fz_wing" valueReference="207" description="Vertical force on the wing" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="My_wing" valueReference="208" description="Pitching moment on the wing about the actual CG" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="lattice_time_step" valueReference="300" description="The lattice time step the Mach limit chose (0 before initialization)" causality="local" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="36" dependencies="" dependenciesKind=""/>
      <Unknown index="37" dependencies="" dependenciesKind=""/>
      <Unknown index="38" dependencies="" dependenciesKind=""/>
      <Unknown index="39" dependencies="" dependenciesKind=""/>
      <Unknown index="40" dependencies="" dependenciesKind=""/>
      <Unknown index="41" dependencies="" dependenciesKind=""/>
      <Unknown index="42" dependencies="" dependenciesKind=""/>
      <Unknown index="43" dependencies="" dependenciesKind=""/>
      <Unknown index="44" dependencies="" dependenciesKind=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="42"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
