<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Oscillator" guid="{5d6c4f1e-2b7a-4c1d-9e3f-0a8b7c6d5e41}" description="1-DOF mass-spring-damper m x'' + c x' + k x = force, integrated exactly over each communication step" version="0.1.0" generationTool="fmi2 (Rust) 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Oscillator" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="2" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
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
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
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
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="m" valueReference="0" description="Mass (must be &gt; 0)" causality="parameter" variability="fixed">
      <Real unit="kg" min="5e-324" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="k" valueReference="1" description="Spring stiffness" causality="parameter" variability="fixed">
      <Real unit="N/m" min="0" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="c" valueReference="2" description="Viscous damping coefficient" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="x0" valueReference="3" description="Initial position" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="v0" valueReference="4" description="Initial velocity" causality="parameter" variability="fixed">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="force" valueReference="5" description="External force, held over each communication step, or ramped with the slope set by fmi2SetRealInputDerivatives" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="x" valueReference="6" description="Position" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="v" valueReference="7" description="Velocity" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="a" valueReference="8" description="Acceleration (force - c v - k x) / m; depends directly on force" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="7" dependencies="" dependenciesKind=""/>
      <Unknown index="8" dependencies="" dependenciesKind=""/>
      <Unknown index="9" dependencies="6" dependenciesKind="dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
