<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="TrainTrack" guid="{6f1c1a52-3b7e-4d0a-9a55-70ad0000a003}" description="Zhai-type train-track model (ACELA on 30 crossties) with a DEM coupling port at one crosstie" generationTool="track-cosim fmi crate 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="track" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="Pa"><BaseUnit kg="1" m="-1" s="-2"/></Unit>
    <Unit name="m4"><BaseUnit m="4"/></Unit>
    <Unit name="kg/m"><BaseUnit kg="1" m="-1"/></Unit>
    <Unit name="N/m"><BaseUnit kg="1" s="-2"/></Unit>
    <Unit name="N.s/m"><BaseUnit kg="1" s="-1"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Log messages with status fmi2Warning"/>
    <Category name="logStatusError" description="Log messages with status fmi2Error or fmi2Discard"/>
    <Category name="logAll" description="Log everything, including debug messages of the model"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="4.4" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="tie_spacing" valueReference="0" description="crosstie spacing a (seed paper: 0.61 m)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.61"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="rail_E" valueReference="1" description="rail Young&apos;s modulus (Zhai et al. 2004)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" min="0.0" start="205900000000.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="rail_I" valueReference="2" description="rail second moment of area (Zhai et al. 2004)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m4" min="0.0" start="3.217e-5"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="rail_mass" valueReference="3" description="rail mass per length (Zhai et al. 2004)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m" min="0.0" start="60.64"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="k_p" valueReference="4" description="rail pad stiffness per seat (Zhai et al. 2004)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="0.0" start="65000000.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="c_p" valueReference="5" description="rail pad damping per seat (Zhai et al. 2004)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0.0" start="75000.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="tie_mass" valueReference="6" description="half crosstie mass M_s (Zhai et al. 2004)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.0" start="125.5"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="ballast_mass" valueReference="7" description="ballast block mass M_b (Zhai et al. 2004)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.0" start="531.4"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="k_b" valueReference="8" description="ballast stiffness per seat (seed paper: 120 MN/m)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="0.0" start="120000000.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="c_b" valueReference="9" description="ballast damping (Zhai et al. 2004)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0.0" start="58800.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="k_w" valueReference="10" description="ballast shear stiffness between neighbouring blocks (Zhai et al. 2004, unverified)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="0.0" start="78400000.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="c_w" valueReference="11" description="ballast shear damping (Zhai et al. 2004, unverified)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0.0" start="80000.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="k_f" valueReference="12" description="subgrade stiffness (Zhai et al. 2004)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="0.0" start="77500000.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="c_f" valueReference="13" description="subgrade damping (Zhai et al. 2004)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0.0" start="31150.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="speed" valueReference="14" description="train speed (seed paper: 177 km/h)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.0" start="49.166666666666664"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="start_position" valueReference="15" description="first-axle position at the start time; the rail is pinned at 0 and (n_ties+1)*tie_spacing" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="inner_dt" valueReference="16" description="inner integration step (explicit limit about 4.5e-5 s with the defaults)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="1e-5"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="liftoff_limit" valueReference="17" description="a wheel out of contact longer than this ends the step with an error" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="0.1"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="n_ties" valueReference="30" description="number of crossties" causality="parameter" variability="fixed" initial="exact">
      <Integer start="30"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="coupled_tie" valueReference="31" description="crosstie (1-based) replaced by the input F_a; 0 = none" causality="parameter" variability="fixed" initial="exact">
      <Integer start="15"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="elements_per_bay" valueReference="32" description="rail finite elements per crosstie bay" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="coupled_shear" valueReference="33" description="neighbour ballast shear springs at the coupled crosstie: 0 dropped, 1 grounded" causality="parameter" variability="fixed" initial="exact">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="train" valueReference="40" description="preset (acela, acela-moving-loads) or TOML train file, relative to the FMU resources" causality="parameter" variability="fixed" initial="exact">
      <String start="acela"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="irregularity_file" valueReference="41" description="two-column x r file of vertical rail irregularity, relative to the resources; empty = smooth" causality="parameter" variability="fixed" initial="exact">
      <String start=""/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="F_a" valueReference="100" description="force on the rail bottom at the coupled seat, up positive (connect the pad&apos;s F_rail)" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="u_r" valueReference="200" description="rail displacement at the coupled seat, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="v_r" valueReference="201" description="rail velocity at the coupled seat, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="front_axle_position" valueReference="202" description="position of the first axle along the track" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="u_rail_1" valueReference="1001" description="rail displacement at crosstie 1, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="u_rail_2" valueReference="1002" description="rail displacement at crosstie 2, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="u_rail_3" valueReference="1003" description="rail displacement at crosstie 3, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="u_rail_4" valueReference="1004" description="rail displacement at crosstie 4, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="u_rail_5" valueReference="1005" description="rail displacement at crosstie 5, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="u_rail_6" valueReference="1006" description="rail displacement at crosstie 6, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="u_rail_7" valueReference="1007" description="rail displacement at crosstie 7, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="u_rail_8" valueReference="1008" description="rail displacement at crosstie 8, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="u_rail_9" valueReference="1009" description="rail displacement at crosstie 9, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="u_rail_10" valueReference="1010" description="rail displacement at crosstie 10, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="u_rail_11" valueReference="1011" description="rail displacement at crosstie 11, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="u_rail_12" valueReference="1012" description="rail displacement at crosstie 12, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="u_rail_13" valueReference="1013" description="rail displacement at crosstie 13, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="u_rail_14" valueReference="1014" description="rail displacement at crosstie 14, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="u_rail_15" valueReference="1015" description="rail displacement at crosstie 15, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="u_rail_16" valueReference="1016" description="rail displacement at crosstie 16, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="u_rail_17" valueReference="1017" description="rail displacement at crosstie 17, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="u_rail_18" valueReference="1018" description="rail displacement at crosstie 18, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="u_rail_19" valueReference="1019" description="rail displacement at crosstie 19, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="u_rail_20" valueReference="1020" description="rail displacement at crosstie 20, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="u_rail_21" valueReference="1021" description="rail displacement at crosstie 21, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="u_rail_22" valueReference="1022" description="rail displacement at crosstie 22, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="u_rail_23" valueReference="1023" description="rail displacement at crosstie 23, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="u_rail_24" valueReference="1024" description="rail displacement at crosstie 24, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="u_rail_25" valueReference="1025" description="rail displacement at crosstie 25, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="u_rail_26" valueReference="1026" description="rail displacement at crosstie 26, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="u_rail_27" valueReference="1027" description="rail displacement at crosstie 27, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="u_rail_28" valueReference="1028" description="rail displacement at crosstie 28, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="u_rail_29" valueReference="1029" description="rail displacement at crosstie 29, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="u_rail_30" valueReference="1030" description="rail displacement at crosstie 30, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="u_tie_1" valueReference="2001" description="displacement of crosstie 1, up positive (0 at the coupled crosstie)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="u_tie_2" valueReference="2002" description="displacement of crosstie 2, up positive (0 at the coupled crosstie)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="u_tie_3" valueReference="2003" description="displacement of crosstie 3, up positive (0 at the coupled crosstie)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="u_tie_4" valueReference="2004" description="displacement of crosstie 4, up positive (0 at the coupled crosstie)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="u_tie_5" valueReference="2005" description="displacement of crosstie 5, up positive (0 at the coupled crosstie)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="u_tie_6" valueReference="2006" description="displacement of crosstie 6, up positive (0 at the coupled crosstie)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="u_tie_7" valueReference="2007" description="displacement of crosstie 7, up positive (0 at the coupled crosstie)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="u_tie_8" valueReference="2008" description="displacement of crosstie 8, up positive (0 at the coupled crosstie)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="u_tie_9" valueReference="2009" description="displacement of crosstie 9, up positive (0 at the coupled crosstie)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="u_tie_10" valueReference="2010" description="displacement of crosstie 10, up positive (0 at the coupled crosstie)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="u_tie_11" valueReference="2011" description="displacement of crosstie 11, up positive (0 at the coupled crosstie)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="u_tie_12" valueReference="2012" description="displacement of crosstie 12, up positive (0 at the coupled crosstie)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="u_tie_13" valueReference="2013" description="displacement of crosstie 13, up positive (0 at the coupled crosstie)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="u_tie_14" valueReference="2014" description="displacement of crosstie 14, up positive (0 at the coupled crosstie)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="u_tie_15" valueReference="2015" description="displacement of crosstie 15, up positive (0 at the coupled crosstie)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="u_tie_16" valueReference="2016" description="displacement of crosstie 16, up positive (0 at the coupled crosstie)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="u_tie_17" valueReference="2017" description="displacement of crosstie 17, up positive (0 at the coupled crosstie)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="u_tie_18" valueReference="2018" description="displacement of crosstie 18, up positive (0 at the coupled crosstie)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="u_tie_19" valueReference="2019" description="displacement of crosstie 19, up positive (0 at the coupled crosstie)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="u_tie_20" valueReference="2020" description="displacement of crosstie 20, up positive (0 at the coupled crosstie)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="u_tie_21" valueReference="2021" description="displacement of crosstie 21, up positive (0 at the coupled crosstie)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="u_tie_22" valueReference="2022" description="displacement of crosstie 22, up positive (0 at the coupled crosstie)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="u_tie_23" valueReference="2023" description="displacement of crosstie 23, up positive (0 at the coupled crosstie)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="u_tie_24" valueReference="2024" description="displacement of crosstie 24, up positive (0 at the coupled crosstie)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="u_tie_25" valueReference="2025" description="displacement of crosstie 25, up positive (0 at the coupled crosstie)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="u_tie_26" valueReference="2026" description="displacement of crosstie 26, up positive (0 at the coupled crosstie)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="u_tie_27" valueReference="2027" description="displacement of crosstie 27, up positive (0 at the coupled crosstie)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="u_tie_28" valueReference="2028" description="displacement of crosstie 28, up positive (0 at the coupled crosstie)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="u_tie_29" valueReference="2029" description="displacement of crosstie 29, up positive (0 at the coupled crosstie)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="u_tie_30" valueReference="2030" description="displacement of crosstie 30, up positive (0 at the coupled crosstie)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="v_tie_1" valueReference="3001" description="velocity of crosstie 1, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="v_tie_2" valueReference="3002" description="velocity of crosstie 2, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="v_tie_3" valueReference="3003" description="velocity of crosstie 3, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="v_tie_4" valueReference="3004" description="velocity of crosstie 4, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="v_tie_5" valueReference="3005" description="velocity of crosstie 5, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="v_tie_6" valueReference="3006" description="velocity of crosstie 6, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="v_tie_7" valueReference="3007" description="velocity of crosstie 7, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="v_tie_8" valueReference="3008" description="velocity of crosstie 8, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable name="v_tie_9" valueReference="3009" description="velocity of crosstie 9, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable name="v_tie_10" valueReference="3010" description="velocity of crosstie 10, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable name="v_tie_11" valueReference="3011" description="velocity of crosstie 11, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable name="v_tie_12" valueReference="3012" description="velocity of crosstie 12, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable name="v_tie_13" valueReference="3013" description="velocity of crosstie 13, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable name="v_tie_14" valueReference="3014" description="velocity of crosstie 14, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable name="v_tie_15" valueReference="3015" description="velocity of crosstie 15, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 104 -->
    <ScalarVariable name="v_tie_16" valueReference="3016" description="velocity of crosstie 16, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 105 -->
    <ScalarVariable name="v_tie_17" valueReference="3017" description="velocity of crosstie 17, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 106 -->
    <ScalarVariable name="v_tie_18" valueReference="3018" description="velocity of crosstie 18, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 107 -->
    <ScalarVariable name="v_tie_19" valueReference="3019" description="velocity of crosstie 19, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 108 -->
    <ScalarVariable name="v_tie_20" valueReference="3020" description="velocity of crosstie 20, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 109 -->
    <ScalarVariable name="v_tie_21" valueReference="3021" description="velocity of crosstie 21, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 110 -->
    <ScalarVariable name="v_tie_22" valueReference="3022" description="velocity of crosstie 22, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 111 -->
    <ScalarVariable name="v_tie_23" valueReference="3023" description="velocity of crosstie 23, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 112 -->
    <ScalarVariable name="v_tie_24" valueReference="3024" description="velocity of crosstie 24, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 113 -->
    <ScalarVariable name="v_tie_25" valueReference="3025" description="velocity of crosstie 25, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 114 -->
    <ScalarVariable name="v_tie_26" valueReference="3026" description="velocity of crosstie 26, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 115 -->
    <ScalarVariable name="v_tie_27" valueReference="3027" description="velocity of crosstie 27, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 116 -->
    <ScalarVariable name="v_tie_28" valueReference="3028" description="velocity of crosstie 28, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 117 -->
    <ScalarVariable name="v_tie_29" valueReference="3029" description="velocity of crosstie 29, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 118 -->
    <ScalarVariable name="v_tie_30" valueReference="3030" description="velocity of crosstie 30, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 119 -->
    <ScalarVariable name="a_tie_1" valueReference="4001" description="acceleration of crosstie 1, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 120 -->
    <ScalarVariable name="a_tie_2" valueReference="4002" description="acceleration of crosstie 2, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 121 -->
    <ScalarVariable name="a_tie_3" valueReference="4003" description="acceleration of crosstie 3, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 122 -->
    <ScalarVariable name="a_tie_4" valueReference="4004" description="acceleration of crosstie 4, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 123 -->
    <ScalarVariable name="a_tie_5" valueReference="4005" description="acceleration of crosstie 5, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 124 -->
    <ScalarVariable name="a_tie_6" valueReference="4006" description="acceleration of crosstie 6, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 125 -->
    <ScalarVariable name="a_tie_7" valueReference="4007" description="acceleration of crosstie 7, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 126 -->
    <ScalarVariable name="a_tie_8" valueReference="4008" description="acceleration of crosstie 8, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 127 -->
    <ScalarVariable name="a_tie_9" valueReference="4009" description="acceleration of crosstie 9, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 128 -->
    <ScalarVariable name="a_tie_10" valueReference="4010" description="acceleration of crosstie 10, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 129 -->
    <ScalarVariable name="a_tie_11" valueReference="4011" description="acceleration of crosstie 11, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 130 -->
    <ScalarVariable name="a_tie_12" valueReference="4012" description="acceleration of crosstie 12, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 131 -->
    <ScalarVariable name="a_tie_13" valueReference="4013" description="acceleration of crosstie 13, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 132 -->
    <ScalarVariable name="a_tie_14" valueReference="4014" description="acceleration of crosstie 14, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 133 -->
    <ScalarVariable name="a_tie_15" valueReference="4015" description="acceleration of crosstie 15, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 134 -->
    <ScalarVariable name="a_tie_16" valueReference="4016" description="acceleration of crosstie 16, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 135 -->
    <ScalarVariable name="a_tie_17" valueReference="4017" description="acceleration of crosstie 17, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 136 -->
    <ScalarVariable name="a_tie_18" valueReference="4018" description="acceleration of crosstie 18, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 137 -->
    <ScalarVariable name="a_tie_19" valueReference="4019" description="acceleration of crosstie 19, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 138 -->
    <ScalarVariable name="a_tie_20" valueReference="4020" description="acceleration of crosstie 20, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 139 -->
    <ScalarVariable name="a_tie_21" valueReference="4021" description="acceleration of crosstie 21, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 140 -->
    <ScalarVariable name="a_tie_22" valueReference="4022" description="acceleration of crosstie 22, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 141 -->
    <ScalarVariable name="a_tie_23" valueReference="4023" description="acceleration of crosstie 23, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 142 -->
    <ScalarVariable name="a_tie_24" valueReference="4024" description="acceleration of crosstie 24, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 143 -->
    <ScalarVariable name="a_tie_25" valueReference="4025" description="acceleration of crosstie 25, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 144 -->
    <ScalarVariable name="a_tie_26" valueReference="4026" description="acceleration of crosstie 26, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 145 -->
    <ScalarVariable name="a_tie_27" valueReference="4027" description="acceleration of crosstie 27, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 146 -->
    <ScalarVariable name="a_tie_28" valueReference="4028" description="acceleration of crosstie 28, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 147 -->
    <ScalarVariable name="a_tie_29" valueReference="4029" description="acceleration of crosstie 29, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 148 -->
    <ScalarVariable name="a_tie_30" valueReference="4030" description="acceleration of crosstie 30, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 149 -->
    <ScalarVariable name="F_seat_1" valueReference="5001" description="pad force on crosstie 1, up positive (negative under load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 150 -->
    <ScalarVariable name="F_seat_2" valueReference="5002" description="pad force on crosstie 2, up positive (negative under load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 151 -->
    <ScalarVariable name="F_seat_3" valueReference="5003" description="pad force on crosstie 3, up positive (negative under load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 152 -->
    <ScalarVariable name="F_seat_4" valueReference="5004" description="pad force on crosstie 4, up positive (negative under load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 153 -->
    <ScalarVariable name="F_seat_5" valueReference="5005" description="pad force on crosstie 5, up positive (negative under load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 154 -->
    <ScalarVariable name="F_seat_6" valueReference="5006" description="pad force on crosstie 6, up positive (negative under load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 155 -->
    <ScalarVariable name="F_seat_7" valueReference="5007" description="pad force on crosstie 7, up positive (negative under load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 156 -->
    <ScalarVariable name="F_seat_8" valueReference="5008" description="pad force on crosstie 8, up positive (negative under load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 157 -->
    <ScalarVariable name="F_seat_9" valueReference="5009" description="pad force on crosstie 9, up positive (negative under load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 158 -->
    <ScalarVariable name="F_seat_10" valueReference="5010" description="pad force on crosstie 10, up positive (negative under load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 159 -->
    <ScalarVariable name="F_seat_11" valueReference="5011" description="pad force on crosstie 11, up positive (negative under load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 160 -->
    <ScalarVariable name="F_seat_12" valueReference="5012" description="pad force on crosstie 12, up positive (negative under load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 161 -->
    <ScalarVariable name="F_seat_13" valueReference="5013" description="pad force on crosstie 13, up positive (negative under load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 162 -->
    <ScalarVariable name="F_seat_14" valueReference="5014" description="pad force on crosstie 14, up positive (negative under load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 163 -->
    <ScalarVariable name="F_seat_15" valueReference="5015" description="pad force on crosstie 15, up positive (negative under load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 164 -->
    <ScalarVariable name="F_seat_16" valueReference="5016" description="pad force on crosstie 16, up positive (negative under load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 165 -->
    <ScalarVariable name="F_seat_17" valueReference="5017" description="pad force on crosstie 17, up positive (negative under load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 166 -->
    <ScalarVariable name="F_seat_18" valueReference="5018" description="pad force on crosstie 18, up positive (negative under load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 167 -->
    <ScalarVariable name="F_seat_19" valueReference="5019" description="pad force on crosstie 19, up positive (negative under load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 168 -->
    <ScalarVariable name="F_seat_20" valueReference="5020" description="pad force on crosstie 20, up positive (negative under load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 169 -->
    <ScalarVariable name="F_seat_21" valueReference="5021" description="pad force on crosstie 21, up positive (negative under load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 170 -->
    <ScalarVariable name="F_seat_22" valueReference="5022" description="pad force on crosstie 22, up positive (negative under load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 171 -->
    <ScalarVariable name="F_seat_23" valueReference="5023" description="pad force on crosstie 23, up positive (negative under load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 172 -->
    <ScalarVariable name="F_seat_24" valueReference="5024" description="pad force on crosstie 24, up positive (negative under load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 173 -->
    <ScalarVariable name="F_seat_25" valueReference="5025" description="pad force on crosstie 25, up positive (negative under load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 174 -->
    <ScalarVariable name="F_seat_26" valueReference="5026" description="pad force on crosstie 26, up positive (negative under load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 175 -->
    <ScalarVariable name="F_seat_27" valueReference="5027" description="pad force on crosstie 27, up positive (negative under load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 176 -->
    <ScalarVariable name="F_seat_28" valueReference="5028" description="pad force on crosstie 28, up positive (negative under load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 177 -->
    <ScalarVariable name="F_seat_29" valueReference="5029" description="pad force on crosstie 29, up positive (negative under load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 178 -->
    <ScalarVariable name="F_seat_30" valueReference="5030" description="pad force on crosstie 30, up positive (negative under load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 179 -->
    <ScalarVariable name="F_wheel_1" valueReference="6001" description="force of wheel 1 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 180 -->
    <ScalarVariable name="F_wheel_2" valueReference="6002" description="force of wheel 2 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 181 -->
    <ScalarVariable name="F_wheel_3" valueReference="6003" description="force of wheel 3 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 182 -->
    <ScalarVariable name="F_wheel_4" valueReference="6004" description="force of wheel 4 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 183 -->
    <ScalarVariable name="F_wheel_5" valueReference="6005" description="force of wheel 5 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 184 -->
    <ScalarVariable name="F_wheel_6" valueReference="6006" description="force of wheel 6 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 185 -->
    <ScalarVariable name="F_wheel_7" valueReference="6007" description="force of wheel 7 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 186 -->
    <ScalarVariable name="F_wheel_8" valueReference="6008" description="force of wheel 8 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 187 -->
    <ScalarVariable name="F_wheel_9" valueReference="6009" description="force of wheel 9 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 188 -->
    <ScalarVariable name="F_wheel_10" valueReference="6010" description="force of wheel 10 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 189 -->
    <ScalarVariable name="F_wheel_11" valueReference="6011" description="force of wheel 11 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 190 -->
    <ScalarVariable name="F_wheel_12" valueReference="6012" description="force of wheel 12 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 191 -->
    <ScalarVariable name="F_wheel_13" valueReference="6013" description="force of wheel 13 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 192 -->
    <ScalarVariable name="F_wheel_14" valueReference="6014" description="force of wheel 14 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 193 -->
    <ScalarVariable name="F_wheel_15" valueReference="6015" description="force of wheel 15 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 194 -->
    <ScalarVariable name="F_wheel_16" valueReference="6016" description="force of wheel 16 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 195 -->
    <ScalarVariable name="F_wheel_17" valueReference="6017" description="force of wheel 17 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 196 -->
    <ScalarVariable name="F_wheel_18" valueReference="6018" description="force of wheel 18 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 197 -->
    <ScalarVariable name="F_wheel_19" valueReference="6019" description="force of wheel 19 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 198 -->
    <ScalarVariable name="F_wheel_20" valueReference="6020" description="force of wheel 20 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 199 -->
    <ScalarVariable name="F_wheel_21" valueReference="6021" description="force of wheel 21 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 200 -->
    <ScalarVariable name="F_wheel_22" valueReference="6022" description="force of wheel 22 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 201 -->
    <ScalarVariable name="F_wheel_23" valueReference="6023" description="force of wheel 23 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 202 -->
    <ScalarVariable name="F_wheel_24" valueReference="6024" description="force of wheel 24 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 203 -->
    <ScalarVariable name="F_wheel_25" valueReference="6025" description="force of wheel 25 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 204 -->
    <ScalarVariable name="F_wheel_26" valueReference="6026" description="force of wheel 26 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 205 -->
    <ScalarVariable name="F_wheel_27" valueReference="6027" description="force of wheel 27 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 206 -->
    <ScalarVariable name="F_wheel_28" valueReference="6028" description="force of wheel 28 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 207 -->
    <ScalarVariable name="F_wheel_29" valueReference="6029" description="force of wheel 29 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 208 -->
    <ScalarVariable name="F_wheel_30" valueReference="6030" description="force of wheel 30 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 209 -->
    <ScalarVariable name="F_wheel_31" valueReference="6031" description="force of wheel 31 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 210 -->
    <ScalarVariable name="F_wheel_32" valueReference="6032" description="force of wheel 32 (front first) on the rail, up positive (negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 211 -->
    <ScalarVariable name="a_body_1" valueReference="7001" description="car body 1 bounce acceleration, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 212 -->
    <ScalarVariable name="a_body_2" valueReference="7002" description="car body 2 bounce acceleration, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 213 -->
    <ScalarVariable name="a_body_3" valueReference="7003" description="car body 3 bounce acceleration, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 214 -->
    <ScalarVariable name="a_body_4" valueReference="7004" description="car body 4 bounce acceleration, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 215 -->
    <ScalarVariable name="a_body_5" valueReference="7005" description="car body 5 bounce acceleration, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 216 -->
    <ScalarVariable name="a_body_6" valueReference="7006" description="car body 6 bounce acceleration, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 217 -->
    <ScalarVariable name="a_body_7" valueReference="7007" description="car body 7 bounce acceleration, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 218 -->
    <ScalarVariable name="a_body_8" valueReference="7008" description="car body 8 bounce acceleration, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="43" dependencies=""/>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies=""/>
      <Unknown index="47" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="52" dependencies=""/>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies=""/>
      <Unknown index="55" dependencies=""/>
      <Unknown index="56" dependencies=""/>
      <Unknown index="57" dependencies=""/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="60" dependencies=""/>
      <Unknown index="61" dependencies=""/>
      <Unknown index="62" dependencies=""/>
      <Unknown index="63" dependencies=""/>
      <Unknown index="64" dependencies=""/>
      <Unknown index="65" dependencies=""/>
      <Unknown index="66" dependencies=""/>
      <Unknown index="67" dependencies=""/>
      <Unknown index="68" dependencies=""/>
      <Unknown index="69" dependencies=""/>
      <Unknown index="70" dependencies=""/>
      <Unknown index="71" dependencies=""/>
      <Unknown index="72" dependencies=""/>
      <Unknown index="73" dependencies=""/>
      <Unknown index="74" dependencies=""/>
      <Unknown index="75" dependencies=""/>
      <Unknown index="76" dependencies=""/>
      <Unknown index="77" dependencies=""/>
      <Unknown index="78" dependencies=""/>
      <Unknown index="79" dependencies=""/>
      <Unknown index="80" dependencies=""/>
      <Unknown index="81" dependencies=""/>
      <Unknown index="82" dependencies=""/>
      <Unknown index="83" dependencies=""/>
      <Unknown index="84" dependencies=""/>
      <Unknown index="85" dependencies=""/>
      <Unknown index="86" dependencies=""/>
      <Unknown index="87" dependencies=""/>
      <Unknown index="88" dependencies=""/>
      <Unknown index="89" dependencies=""/>
      <Unknown index="90" dependencies=""/>
      <Unknown index="91" dependencies=""/>
      <Unknown index="92" dependencies=""/>
      <Unknown index="93" dependencies=""/>
      <Unknown index="94" dependencies=""/>
      <Unknown index="95" dependencies=""/>
      <Unknown index="96" dependencies=""/>
      <Unknown index="97" dependencies=""/>
      <Unknown index="98" dependencies=""/>
      <Unknown index="99" dependencies=""/>
      <Unknown index="100" dependencies=""/>
      <Unknown index="101" dependencies=""/>
      <Unknown index="102" dependencies=""/>
      <Unknown index="103" dependencies=""/>
      <Unknown index="104" dependencies=""/>
      <Unknown index="105" dependencies=""/>
      <Unknown index="106" dependencies=""/>
      <Unknown index="107" dependencies=""/>
      <Unknown index="108" dependencies=""/>
      <Unknown index="109" dependencies=""/>
      <Unknown index="110" dependencies=""/>
      <Unknown index="111" dependencies=""/>
      <Unknown index="112" dependencies=""/>
      <Unknown index="113" dependencies=""/>
      <Unknown index="114" dependencies=""/>
      <Unknown index="115" dependencies=""/>
      <Unknown index="116" dependencies=""/>
      <Unknown index="117" dependencies=""/>
      <Unknown index="118" dependencies=""/>
      <Unknown index="119" dependencies=""/>
      <Unknown index="120" dependencies=""/>
      <Unknown index="121" dependencies=""/>
      <Unknown index="122" dependencies=""/>
      <Unknown index="123" dependencies=""/>
      <Unknown index="124" dependencies=""/>
      <Unknown index="125" dependencies=""/>
      <Unknown index="126" dependencies=""/>
      <Unknown index="127" dependencies=""/>
      <Unknown index="128" dependencies=""/>
      <Unknown index="129" dependencies=""/>
      <Unknown index="130" dependencies=""/>
      <Unknown index="131" dependencies=""/>
      <Unknown index="132" dependencies=""/>
      <Unknown index="133" dependencies=""/>
      <Unknown index="134" dependencies=""/>
      <Unknown index="135" dependencies=""/>
      <Unknown index="136" dependencies=""/>
      <Unknown index="137" dependencies=""/>
      <Unknown index="138" dependencies=""/>
      <Unknown index="139" dependencies=""/>
      <Unknown index="140" dependencies=""/>
      <Unknown index="141" dependencies=""/>
      <Unknown index="142" dependencies=""/>
      <Unknown index="143" dependencies=""/>
      <Unknown index="144" dependencies=""/>
      <Unknown index="145" dependencies=""/>
      <Unknown index="146" dependencies=""/>
      <Unknown index="147" dependencies=""/>
      <Unknown index="148" dependencies=""/>
      <Unknown index="149" dependencies=""/>
      <Unknown index="150" dependencies=""/>
      <Unknown index="151" dependencies=""/>
      <Unknown index="152" dependencies=""/>
      <Unknown index="153" dependencies=""/>
      <Unknown index="154" dependencies=""/>
      <Unknown index="155" dependencies=""/>
      <Unknown index="156" dependencies=""/>
      <Unknown index="157" dependencies=""/>
      <Unknown index="158" dependencies=""/>
      <Unknown index="159" dependencies=""/>
      <Unknown index="160" dependencies=""/>
      <Unknown index="161" dependencies=""/>
      <Unknown index="162" dependencies=""/>
      <Unknown index="163" dependencies=""/>
      <Unknown index="164" dependencies=""/>
      <Unknown index="165" dependencies=""/>
      <Unknown index="166" dependencies=""/>
      <Unknown index="167" dependencies=""/>
      <Unknown index="168" dependencies=""/>
      <Unknown index="169" dependencies=""/>
      <Unknown index="170" dependencies=""/>
      <Unknown index="171" dependencies=""/>
      <Unknown index="172" dependencies=""/>
      <Unknown index="173" dependencies=""/>
      <Unknown index="174" dependencies=""/>
      <Unknown index="175" dependencies=""/>
      <Unknown index="176" dependencies=""/>
      <Unknown index="177" dependencies=""/>
      <Unknown index="178" dependencies=""/>
      <Unknown index="179" dependencies=""/>
      <Unknown index="180" dependencies=""/>
      <Unknown index="181" dependencies=""/>
      <Unknown index="182" dependencies=""/>
      <Unknown index="183" dependencies=""/>
      <Unknown index="184" dependencies=""/>
      <Unknown index="185" dependencies=""/>
      <Unknown index="186" dependencies=""/>
      <Unknown index="187" dependencies=""/>
      <Unknown index="188" dependencies=""/>
      <Unknown index="189" dependencies=""/>
      <Unknown index="190" dependencies=""/>
      <Unknown index="191" dependencies=""/>
      <Unknown index="192" dependencies=""/>
      <Unknown index="193" dependencies=""/>
      <Unknown index="194" dependencies=""/>
      <Unknown index="195" dependencies=""/>
      <Unknown index="196" dependencies=""/>
      <Unknown index="197" dependencies=""/>
      <Unknown index="198" dependencies=""/>
      <Unknown index="199" dependencies=""/>
      <Unknown index="200" dependencies=""/>
      <Unknown index="201" dependencies=""/>
      <Unknown index="202" dependencies=""/>
      <Unknown index="203" dependencies=""/>
      <Unknown index="204" dependencies=""/>
      <Unknown index="205" dependencies=""/>
      <Unknown index="206" dependencies=""/>
      <Unknown index="207" dependencies=""/>
      <Unknown index="208" dependencies=""/>
      <Unknown index="209" dependencies=""/>
      <Unknown index="210" dependencies=""/>
      <Unknown index="211" dependencies=""/>
      <Unknown index="212" dependencies=""/>
      <Unknown index="213" dependencies=""/>
      <Unknown index="214" dependencies=""/>
      <Unknown index="215" dependencies=""/>
      <Unknown index="216" dependencies=""/>
      <Unknown index="217" dependencies=""/>
      <Unknown index="218" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="42"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
      <Unknown index="45"/>
      <Unknown index="46"/>
      <Unknown index="47"/>
      <Unknown index="48"/>
      <Unknown index="49"/>
      <Unknown index="50"/>
      <Unknown index="51"/>
      <Unknown index="52"/>
      <Unknown index="53"/>
      <Unknown index="54"/>
      <Unknown index="55"/>
      <Unknown index="56"/>
      <Unknown index="57"/>
      <Unknown index="58"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
      <Unknown index="65"/>
      <Unknown index="66"/>
      <Unknown index="67"/>
      <Unknown index="68"/>
      <Unknown index="69"/>
      <Unknown index="70"/>
      <Unknown index="71"/>
      <Unknown index="72"/>
      <Unknown index="73"/>
      <Unknown index="74"/>
      <Unknown index="75"/>
      <Unknown index="76"/>
      <Unknown index="77"/>
      <Unknown index="78"/>
      <Unknown index="79"/>
      <Unknown index="80"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
      <Unknown index="83"/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
      <Unknown index="91"/>
      <Unknown index="92"/>
      <Unknown index="93"/>
      <Unknown index="94"/>
      <Unknown index="95"/>
      <Unknown index="96"/>
      <Unknown index="97"/>
      <Unknown index="98"/>
      <Unknown index="99"/>
      <Unknown index="100"/>
      <Unknown index="101"/>
      <Unknown index="102"/>
      <Unknown index="103"/>
      <Unknown index="104"/>
      <Unknown index="105"/>
      <Unknown index="106"/>
      <Unknown index="107"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="111"/>
      <Unknown index="112"/>
      <Unknown index="113"/>
      <Unknown index="114"/>
      <Unknown index="115"/>
      <Unknown index="116"/>
      <Unknown index="117"/>
      <Unknown index="118"/>
      <Unknown index="119"/>
      <Unknown index="120"/>
      <Unknown index="121"/>
      <Unknown index="122"/>
      <Unknown index="123"/>
      <Unknown index="124"/>
      <Unknown index="125"/>
      <Unknown index="126"/>
      <Unknown index="127"/>
      <Unknown index="128"/>
      <Unknown index="129"/>
      <Unknown index="130"/>
      <Unknown index="131"/>
      <Unknown index="132"/>
      <Unknown index="133"/>
      <Unknown index="134"/>
      <Unknown index="135"/>
      <Unknown index="136"/>
      <Unknown index="137"/>
      <Unknown index="138"/>
      <Unknown index="139"/>
      <Unknown index="140"/>
      <Unknown index="141"/>
      <Unknown index="142"/>
      <Unknown index="143"/>
      <Unknown index="144"/>
      <Unknown index="145"/>
      <Unknown index="146"/>
      <Unknown index="147"/>
      <Unknown index="148"/>
      <Unknown index="149"/>
      <Unknown index="150"/>
      <Unknown index="151"/>
      <Unknown index="152"/>
      <Unknown index="153"/>
      <Unknown index="154"/>
      <Unknown index="155"/>
      <Unknown index="156"/>
      <Unknown index="157"/>
      <Unknown index="158"/>
      <Unknown index="159"/>
      <Unknown index="160"/>
      <Unknown index="161"/>
      <Unknown index="162"/>
      <Unknown index="163"/>
      <Unknown index="164"/>
      <Unknown index="165"/>
      <Unknown index="166"/>
      <Unknown index="167"/>
      <Unknown index="168"/>
      <Unknown index="169"/>
      <Unknown index="170"/>
      <Unknown index="171"/>
      <Unknown index="172"/>
      <Unknown index="173"/>
      <Unknown index="174"/>
      <Unknown index="175"/>
      <Unknown index="176"/>
      <Unknown index="177"/>
      <Unknown index="178"/>
      <Unknown index="179"/>
      <Unknown index="180"/>
      <Unknown index="181"/>
      <Unknown index="182"/>
      <Unknown index="183"/>
      <Unknown index="184"/>
      <Unknown index="185"/>
      <Unknown index="186"/>
      <Unknown index="187"/>
      <Unknown index="188"/>
      <Unknown index="189"/>
      <Unknown index="190"/>
      <Unknown index="191"/>
      <Unknown index="192"/>
      <Unknown index="193"/>
      <Unknown index="194"/>
      <Unknown index="195"/>
      <Unknown index="196"/>
      <Unknown index="197"/>
      <Unknown index="198"/>
      <Unknown index="199"/>
      <Unknown index="200"/>
      <Unknown index="201"/>
      <Unknown index="202"/>
      <Unknown index="203"/>
      <Unknown index="204"/>
      <Unknown index="205"/>
      <Unknown index="206"/>
      <Unknown index="207"/>
      <Unknown index="208"/>
      <Unknown index="209"/>
      <Unknown index="210"/>
      <Unknown index="211"/>
      <Unknown index="212"/>
      <Unknown index="213"/>
      <Unknown index="214"/>
      <Unknown index="215"/>
      <Unknown index="216"/>
      <Unknown index="217"/>
      <Unknown index="218"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
