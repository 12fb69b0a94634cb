<?xml version="1.0" encoding="UTF-8"?>
<!-- A model description with a parameter, an input and an output of every base type, for
     the loader targets (packed with another FMU's binary: loading binds the FMI functions
     only) and as a seed of the modelDescription target. -->
<fmiModelDescription fmiVersion="2.0" modelName="Typed" guid="{7e1d2c3b-4a59-4e6f-8a7b-9c0d1e2f3a4b}" description="Every base type as parameter, input and output" generationTool="fuzz seeds" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Typed" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
      <DisplayUnit name="kN" factor="0.001"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Choice" description="Three choices">
      <Enumeration>
        <Item name="a" value="1"/>
        <Item name="b" value="2"/>
        <Item name="c" value="3"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Length">
      <Real unit="m" min="0"/>
    </SimpleType>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1" tolerance="1e-6"/>
  <ModelVariables>
    <ScalarVariable name="p_real" valueReference="0" causality="parameter" variability="fixed">
      <Real unit="m" min="-10" max="10" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="p_int" valueReference="0" causality="parameter" variability="fixed">
      <Integer min="0" max="5" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="p_bool" valueReference="0" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="p_enum" valueReference="1" causality="parameter" variability="fixed">
      <Enumeration declaredType="Choice" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="p_string" valueReference="0" causality="parameter" variability="fixed">
      <String start="text"/>
    </ScalarVariable>
    <ScalarVariable name="u_real" valueReference="1" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u_discrete" valueReference="2" causality="input" variability="discrete">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u_int" valueReference="2" causality="input" variability="discrete">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u_bool" valueReference="1" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="u_enum" valueReference="3" causality="input" variability="discrete">
      <Enumeration declaredType="Choice" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="u_string" valueReference="1" causality="input" variability="discrete">
      <String start=""/>
    </ScalarVariable>
    <ScalarVariable name="y_real" valueReference="3" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="y_int" valueReference="4" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="y_bool" valueReference="2" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="y_enum" valueReference="5" causality="output" variability="discrete">
      <Enumeration declaredType="Choice"/>
    </ScalarVariable>
    <ScalarVariable name="y_string" valueReference="2" causality="output" variability="discrete">
      <String/>
    </ScalarVariable>
    <ScalarVariable name="length" valueReference="4" causality="parameter" variability="tunable">
      <Real declaredType="Length" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="fixed_point" valueReference="5" causality="local" variability="constant">
      <Real start="3"/>
    </ScalarVariable>
    <ScalarVariable name="derived" valueReference="6" causality="calculatedParameter" variability="fixed">
      <Real/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="12" dependencies="6" dependenciesKind="fixed"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="19"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
