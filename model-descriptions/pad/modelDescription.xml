<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="RailPad" guid="{6f1c1a52-3b7e-4d0a-9a55-70ad0000a001}" description="Rail pad between rail and crosstie: F = k_p (u_r - u_t) + c_p (v_r - v_t)" generationTool="track-cosim fmi crate 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="pad" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="N/m"><BaseUnit kg="1" s="-2"/></Unit>
    <Unit name="N.s/m"><BaseUnit kg="1" s="-1"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Log messages with status fmi2Warning"/>
    <Category name="logStatusError" description="Log messages with status fmi2Error or fmi2Discard"/>
    <Category name="logAll" description="Log everything, including debug messages of the model"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="1.0" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="k_p" valueReference="0" description="pad stiffness per rail seat (Zhai et al. 2004)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N/m" min="0.0" start="65000000.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="c_p" valueReference="1" description="pad damping per rail seat (Zhai et al. 2004)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.s/m" min="0.0" start="75000.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="u_rail" valueReference="10" description="rail displacement at the seat, up positive" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="v_rail" valueReference="11" description="rail velocity at the seat, up positive" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="u_tie" valueReference="12" description="crosstie displacement at the seat, up positive" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="v_tie" valueReference="13" description="crosstie velocity at the seat, up positive" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="F_tie" valueReference="20" description="force of the pad on the crosstie, up positive: k_p (u_r - u_t) + c_p (v_r - v_t)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="F_rail" valueReference="21" description="force of the pad on the rail, up positive: -F_tie" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="7" dependencies="3 4 5 6"/>
      <Unknown index="8" dependencies="3 4 5 6"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="7"/>
      <Unknown index="8"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
