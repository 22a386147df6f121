<?xml version="1.0" encoding="UTF-8"?>
<!-- FirstOrderLag (first_order_lag.c): T*dy/dt = u - y, solved exactly over each step. -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="FirstOrderLag"
  guid="{3f1c9a62-5b7e-4d28-9a41-0c6e2b8d7f01}"
  description="First-order lag T*dy/dt = u - y, exact for an input held over the step"
  generationTool="cosim tests"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">

  <CoSimulation modelIdentifier="FirstOrderLag" canHandleVariableCommunicationStepSize="true"/>

  <UnitDefinitions>
    <Unit name="1"/>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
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
    <ScalarVariable name="y" valueReference="1" description="Output, the lagged input"
                    causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="T" valueReference="2" description="Time constant"
                    causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="1" min="0.001" max="100"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="y0" valueReference="3" description="Initial output"
                    causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="2" dependencies="4"/>
    </InitialUnknowns>
  </ModelStructure>

</fmiModelDescription>
