<?xml version="1.0" encoding="UTF-8"?>
<!-- Fmi1.fmu: FirstOrderLag described as an FMI 1.0 co-simulation FMU, with the FirstOrderLag
     binary. The importer refuses it: it imports FMI 2.0 and 3.0 only. -->
<fmiModelDescription
  fmiVersion="1.0"
  modelName="FirstOrderLag"
  modelIdentifier="FirstOrderLag"
  guid="{3f1c9a62-5b7e-4d28-9a41-0c6e2b8d7f01}"
  description="First-order lag T*dy/dt = u - y, exact for an input held over the step"
  generationTool="cosim tests"
  variableNamingConvention="flat"
  numberOfContinuousStates="0"
  numberOfEventIndicators="0">

  <UnitDefinitions>
    <BaseUnit unit="1"/>
    <BaseUnit unit="s"/>
  </UnitDefinitions>

  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" description="Input" causality="input">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="y" valueReference="1" description="Output, the lagged input"
                    causality="output">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="T" valueReference="2" description="Time constant"
                    variability="parameter">
      <Real unit="s" start="1" fixed="true" min="0.001" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="y0" valueReference="3" description="Initial output"
                    variability="parameter">
      <Real unit="1" start="0" fixed="true"/>
    </ScalarVariable>
  </ModelVariables>

  <Implementation>
    <CoSimulation_StandAlone>
      <Capabilities canHandleVariableCommunicationStepSize="true"/>
    </CoSimulation_StandAlone>
  </Implementation>

</fmiModelDescription>
