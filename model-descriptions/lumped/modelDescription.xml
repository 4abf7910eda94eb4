<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="LumpedBallast" guid="{6f1c1a52-3b7e-4d0a-9a55-70ad0000a002}" description="Half crosstie on ballast and subgrade spring-dashpots (conventional mass-block support)" generationTool="track-cosim fmi crate 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="lumped" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="N/m"><BaseUnit kg="1" s="-2"/></Unit>
    <Unit name="N.s/m"><BaseUnit kg="1" s="-1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Log messages with status fmi2Warning"/>
    <Category name="logStatusError" description="Log messages with status fmi2Error or fmi2Discard"/>
    <Category name="logAll" description="Log everything, including debug messages of the model"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="1.0" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="tie_mass" valueReference="0" description="half crosstie mass per rail seat M_s (Zhai et al. 2004)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.0" start="125.5"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="ballast_mass" valueReference="1" description="ballast block mass M_b (Zhai et al. 2004)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.0" start="531.4"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="k_b" valueReference="2" description="ballast stiffness (seed paper: 120 MN/m)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="0.0" start="120000000.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="c_b" valueReference="3" description="ballast damping (Zhai et al. 2004)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0.0" start="58800.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="k_f" valueReference="4" description="subgrade stiffness (Zhai et al. 2004)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="0.0" start="77500000.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="c_f" valueReference="5" description="subgrade damping (Zhai et al. 2004)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0.0" start="31150.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="max_step" valueReference="6" description="largest inner step of the trapezoidal rule" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="0.0001"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="F_seat" valueReference="10" description="force on the crosstie at the rail seat, up positive" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="u_tie" valueReference="20" description="crosstie displacement, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="v_tie" valueReference="21" description="crosstie velocity, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="a_tie" valueReference="22" description="crosstie acceleration, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="u_ballast" valueReference="23" description="ballast block displacement, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="F_ballast" valueReference="24" description="force of the ballast on the crosstie, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies="8"/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
