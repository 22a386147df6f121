<?xml version="1.0" encoding="UTF-8"?>
<!-- StringInput (string_input.c): a valid FMU with a String input, which the importer refuses. -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="StringInput"
  guid="{3f1c9a62-5b7e-4d28-9a41-0c6e2b8d7f05}"
  description="A String input and its length"
  generationTool="cosim tests"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">

  <CoSimulation modelIdentifier="StringInput" canHandleVariableCommunicationStepSize="true"/>

  <LogCategories>
    <Category name="logStatusError" description="Refused calls and failed steps"/>
  </LogCategories>

  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="label" valueReference="0" description="A text" causality="input"
                    variability="discrete">
      <String start=""/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="length" valueReference="1" description="The text's length in bytes"
                    causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies="1"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="2" dependencies="1"/>
    </InitialUnknowns>
  </ModelStructure>

</fmiModelDescription>
