<?xml version="1.0" encoding="UTF-8"?>
<!-- FailAt (fail_at.c): outputs the time; doStep returns fmi2Error at step fail_step. -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="FailAt"
  guid="{3f1c9a62-5b7e-4d28-9a41-0c6e2b8d7f03}"
  description="Outputs the time; doStep returns fmi2Error at step fail_step"
  generationTool="cosim tests"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">

  <CoSimulation modelIdentifier="FailAt" canHandleVariableCommunicationStepSize="true"/>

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
    <ScalarVariable name="fail_step" valueReference="0"
                    description="Step at which doStep fails (returns fmi2Error), the one starting at time fail_step*h"
                    causality="parameter" variability="fixed" initial="exact">
      <Integer start="5" min="0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="t" valueReference="1" description="The current time"
                    causality="output" variability="continuous" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="u" valueReference="2"
                    description="An input it ignores (for placing it in a chain)"
                    causality="input" variability="continuous">
      <Real unit="1" start="0"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="2" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>

</fmiModelDescription>
