<?xml version="1.0" encoding="UTF-8"?>
<!-- Gain (gain.c): y = enable ? k*u : 0 with direct feedthrough, and a doStep counter. -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Gain"
  guid="{3f1c9a62-5b7e-4d28-9a41-0c6e2b8d7f02}"
  description="Gain y = enable ? k*u : 0, with direct feedthrough"
  generationTool="cosim tests"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">

  <CoSimulation modelIdentifier="Gain" canHandleVariableCommunicationStepSize="true"/>

  <UnitDefinitions>
    <Unit name="1"/>
  </UnitDefinitions>

  <LogCategories>
    <Category name="logStatusError" description="Refused calls and failed steps"/>
  </LogCategories>

  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="u" valueReference="0" description="Input" causality="input"
                    variability="continuous">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="k" valueReference="1" description="Gain" causality="parameter"
                    variability="tunable" initial="exact">
      <Real unit="1" start="2"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="enable" valueReference="2" description="Output k*u when true, 0 when false"
                    causality="input" variability="discrete">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="y" valueReference="3" description="Output" causality="output"
                    variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="calls" valueReference="4" description="Number of doSteps done"
                    causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies="1 3"/>
      <Unknown index="5" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="4" dependencies="1 2 3"/>
      <Unknown index="5" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>

</fmiModelDescription>
