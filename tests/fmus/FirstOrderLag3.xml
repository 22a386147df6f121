<?xml version="1.0" encoding="UTF-8"?>
<!-- FirstOrderLag3 (first_order_lag3.c): FirstOrderLag as FMI 3.0, with Int32 and Boolean
     variables. -->
<fmiModelDescription
  fmiVersion="3.0"
  modelName="FirstOrderLag3"
  instantiationToken="{3f1c9a62-5b7e-4d28-9a41-0c6e2b8d7f06}"
  description="First-order lag T*dy/dt = u - y, exact for an input held over the step"
  generationTool="cosim tests"
  variableNamingConvention="flat">

  <CoSimulation modelIdentifier="FirstOrderLag3" canHandleVariableCommunicationStepSize="true"/>

  <UnitDefinitions>
    <Unit name="1"/>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>

  <LogCategories>
    <Category name="logStatusError" description="Refused calls"/>
  </LogCategories>

  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time"
             causality="independent" variability="continuous" unit="s"/>
    <Float64 name="u" valueReference="1" description="Input"
             causality="input" variability="continuous" unit="1" start="0"/>
    <Float64 name="y" valueReference="2" description="Output, the lagged input"
             causality="output" variability="continuous" initial="calculated" unit="1"/>
    <Float64 name="T" valueReference="3" description="Time constant"
             causality="parameter" variability="fixed" initial="exact" unit="s"
             start="1" min="0.001" max="100"/>
    <Float64 name="y0" valueReference="4" description="Initial output"
             causality="parameter" variability="fixed" initial="exact" unit="1" start="0"/>
    <Int32 name="steps" valueReference="5" description="Number of doSteps done"
           causality="output" variability="discrete" initial="calculated"/>
    <Boolean name="settled" valueReference="6" description="|u - y| &lt; 1e-3"
             causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="unused_count" valueReference="7" description="A parameter the model only stores"
           causality="parameter" variability="fixed" initial="exact" start="3" min="0" max="10"/>
  </ModelVariables>

  <ModelStructure>
    <Output valueReference="2" dependencies=""/>
    <Output valueReference="5" dependencies=""/>
    <Output valueReference="6" dependencies="1"/>
    <InitialUnknown valueReference="2" dependencies="4"/>
    <InitialUnknown valueReference="5" dependencies=""/>
    <InitialUnknown valueReference="6" dependencies="1 4"/>
  </ModelStructure>

</fmiModelDescription>
