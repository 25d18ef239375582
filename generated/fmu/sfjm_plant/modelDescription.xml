<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="sfjm_plant" description="SFJM plant eq (2)/(3), preset classic: fixed RK4 step of 0.001 s with the exogenous signals sampled at t, t+dt/2, t+dt inside the FMU (built-in Case 2) plus held w inputs" generationTool="sfjm-sym sfjm_codegen.fmu (CasADi 3.8.2)" variableNamingConvention="structured" guid="{8d7607c4-5084-6dc0-13e6-25101065d3e3}" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="sfjm_plant" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="false" canSerializeFMUstate="false" providesDirectionalDerivative="false">
    <SourceFiles>
      <File name="sfjm_plant.c"/>
    </SourceFiles>
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="1"><BaseUnit/></Unit>
    <Unit name="N.m/rad"><BaseUnit kg="1" m="2" s="-2" rad="-1"/></Unit>
    <Unit name="V"><BaseUnit kg="1" m="2" s="-3" A="-1"/></Unit>
    <Unit name="kg.m2"><BaseUnit kg="1" m="2"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="rad/s"><BaseUnit rad="1" s="-1"/></Unit>
    <Unit name="rad/s2"><BaseUnit rad="1" s="-2"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Time events (scenario switches)"/>
    <Category name="logStatusError" description="Errors: bad value references, call order, invalid values"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="20.0" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="theta_m" valueReference="1" description="motor angle; plant state, start value settable" causality="output" variability="continuous" initial="exact">
      <Real start="0.0" unit="rad"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="theta_l" valueReference="2" description="link angle; plant state, start value settable" causality="output" variability="continuous" initial="exact">
      <Real start="0.01" unit="rad"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="w_m" valueReference="3" description="motor speed; plant state, start value settable" causality="output" variability="continuous" initial="exact">
      <Real start="0.01" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="w_l" valueReference="4" description="link speed; plant state, start value settable" causality="output" variability="continuous" initial="exact">
      <Real start="0.01" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="y_theta_m" valueReference="5" description="measured motor angle; y = x + D_s u_s + D_N d_s" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="y_theta_l" valueReference="6" description="measured link angle; y = x + D_s u_s + D_N d_s" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="y_w_m" valueReference="7" description="measured motor speed; y = x + D_s u_s + D_N d_s" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="y_w_l" valueReference="8" description="measured link speed; y = x + D_s u_s + D_N d_s" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="u" valueReference="9" description="motor command; held over the communication step" causality="input" variability="continuous">
      <Real start="0.0" unit="V"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="u_f" valueReference="10" description="actuator fault; added to the built-in Case 2 value if scenario = true; held over the step" causality="input" variability="continuous">
      <Real start="0.0" unit="V"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="d_m" valueReference="11" description="motor-side disturbance; added to the built-in Case 2 value if scenario = true; held over the step" causality="input" variability="continuous">
      <Real start="0.0" unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="d_l" valueReference="12" description="link-side disturbance; added to the built-in Case 2 value if scenario = true; held over the step" causality="input" variability="continuous">
      <Real start="0.0" unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="u_s" valueReference="13" description="sensor fault; added to the built-in Case 2 value if scenario = true; held over the step" causality="input" variability="continuous">
      <Real start="0.0" unit="1"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="d_s" valueReference="14" description="output disturbance; added to the built-in Case 2 value if scenario = true; held over the step" causality="input" variability="continuous">
      <Real start="0.0" unit="1"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="dk" valueReference="15" description="stiffness uncertainty Delta k; added to the built-in Case 2 value if scenario = true; held over the step" causality="input" variability="continuous">
      <Real start="0.0" unit="N.m/rad"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="dJ_m" valueReference="16" description="motor inertia uncertainty Delta J_m; added to the built-in Case 2 value if scenario = true; held over the step" causality="input" variability="continuous">
      <Real start="0.0" unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="dJ_l" valueReference="17" description="link inertia uncertainty Delta J_l; added to the built-in Case 2 value if scenario = true; held over the step" causality="input" variability="continuous">
      <Real start="0.0" unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="scenario" valueReference="18" description="true: add the built-in Case 2 signals w(t) (with the switch times below) to the w inputs" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="switch_u_f_1" valueReference="19" description="switch time 1 of the actuator fault u_f (s), Case 2 value 2.0" causality="parameter" variability="fixed">
      <Real start="2.0" unit="s"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="switch_u_f_2" valueReference="20" description="switch time 2 of the actuator fault u_f (s), Case 2 value 3.0" causality="parameter" variability="fixed">
      <Real start="3.0" unit="s"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="switch_u_f_3" valueReference="21" description="switch time 3 of the actuator fault u_f (s), Case 2 value 14.0" causality="parameter" variability="fixed">
      <Real start="14.0" unit="s"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="switch_d_m_1" valueReference="22" description="switch time 1 of the motor-side disturbance d_m (s), Case 2 value 8.0" causality="parameter" variability="fixed">
      <Real start="8.0" unit="s"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="switch_d_m_2" valueReference="23" description="switch time 2 of the motor-side disturbance d_m (s), Case 2 value 10.0" causality="parameter" variability="fixed">
      <Real start="10.0" unit="s"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="switch_d_l_1" valueReference="24" description="switch time 1 of the link-side disturbance d_l (s), Case 2 value 8.0" causality="parameter" variability="fixed">
      <Real start="8.0" unit="s"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="switch_d_l_2" valueReference="25" description="switch time 2 of the link-side disturbance d_l (s), Case 2 value 13.0" causality="parameter" variability="fixed">
      <Real start="13.0" unit="s"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="switch_d_l_3" valueReference="26" description="switch time 3 of the link-side disturbance d_l (s), Case 2 value 15.0" causality="parameter" variability="fixed">
      <Real start="15.0" unit="s"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="switch_u_s_1" valueReference="27" description="switch time 1 of the sensor fault u_s (s), Case 2 value 4.0" causality="parameter" variability="fixed">
      <Real start="4.0" unit="s"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="switch_u_s_2" valueReference="28" description="switch time 2 of the sensor fault u_s (s), Case 2 value 10.0" causality="parameter" variability="fixed">
      <Real start="10.0" unit="s"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="switch_d_s_1" valueReference="29" description="switch time 1 of the output disturbance d_s (s), Case 2 value 9.0" causality="parameter" variability="fixed">
      <Real start="9.0" unit="s"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="switch_d_s_2" valueReference="30" description="switch time 2 of the output disturbance d_s (s), Case 2 value 14.0" causality="parameter" variability="fixed">
      <Real start="14.0" unit="s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies=""/>
      <Unknown index="2" dependencies=""/>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies="13" dependenciesKind="dependent"/>
      <Unknown index="6" dependencies="13" dependenciesKind="dependent"/>
      <Unknown index="7" dependencies="13" dependenciesKind="dependent"/>
      <Unknown index="8" dependencies="14" dependenciesKind="dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
