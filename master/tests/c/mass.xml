<?xml version="1.0" encoding="UTF-8"?>
<!-- Hand-written description of the C test FMU; it carries elements and attributes the master
     does not use (vendor annotations, unit definitions), which must be tolerated. -->
<fmiModelDescription fmiVersion="2.0" modelName="FreeMass" guid="{c0ffee00-0000-4000-8000-00000000ma55}"
    generationTool="gcc by hand" variableNamingConvention="flat" someVendorAttribute="ignored">
  <CoSimulation modelIdentifier="mass" canHandleVariableCommunicationStepSize="true"
      canInterpolateInputs="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true"
      providesDirectionalDerivative="false">
    <SourceFiles><File name="mass.c"/></SourceFiles>
  </CoSimulation>
  <UnitDefinitions><Unit name="kg"><BaseUnit kg="1"/></Unit></UnitDefinitions>
  <VendorAnnotations><Tool name="test"><anything deep="yes"/></Tool></VendorAnnotations>
  <ModelVariables>
    <ScalarVariable name="m" valueReference="0" causality="parameter" variability="fixed" initial="exact"><Real unit="kg" start="50"/></ScalarVariable>
    <ScalarVariable name="x0" valueReference="1" causality="parameter" variability="fixed" initial="exact"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="v0" valueReference="2" causality="parameter" variability="fixed" initial="exact"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="F_ext" valueReference="3" causality="parameter" variability="fixed" initial="exact"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="nan_at" valueReference="4" causality="parameter" variability="fixed" initial="exact"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="fail_at" valueReference="5" causality="parameter" variability="fixed" initial="exact"><Real unit="s" start="0"/></ScalarVariable>
    <ScalarVariable name="fail_status" valueReference="6" causality="parameter" variability="fixed" initial="exact"><Real start="3"/></ScalarVariable>
    <ScalarVariable name="F" valueReference="10" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="x" valueReference="20" causality="output" variability="continuous" initial="exact"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="v" valueReference="21" causality="output" variability="continuous" initial="exact"><Real start="0"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
    </Outputs>
  </ModelStructure>
</fmiModelDescription>
