<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="sfjm_closed_loop" description="SFJM plant + implementable observer/sliding-mode controller, Case 2 built in (scenario case2-realistic; switch times are parameters), sampled at 0.001 s" generationTool="sfjm-sym sfjm_codegen.fmu (CasADi 3.8.2)" variableNamingConvention="structured" guid="{80465ca3-bab6-1b2c-4b9f-cfe3e7349a5f}" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="sfjm_closed_loop" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="false" canSerializeFMUstate="false" providesDirectionalDerivative="false">
    <SourceFiles>
      <File name="sfjm_closed_loop.c"/>
    </SourceFiles>
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="1"><BaseUnit/></Unit>
    <Unit name="N.m/rad"><BaseUnit kg="1" m="2" s="-2" rad="-1"/></Unit>
    <Unit name="V"><BaseUnit kg="1" m="2" s="-3" A="-1"/></Unit>
    <Unit name="V/s"><BaseUnit kg="1" m="2" s="-4" A="-1"/></Unit>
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
    <ScalarVariable name="u" valueReference="5" description="motor command; u_k applied over [t_k, t_k + dt)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="y_theta_m" valueReference="6" description="measured motor angle; y = x + D_s u_s + D_N d_s" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="y_theta_l" valueReference="7" description="measured link angle; y = x + D_s u_s + D_N d_s" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="y_w_m" valueReference="8" description="measured motor speed; y = x + D_s u_s + D_N d_s" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="y_w_l" valueReference="9" description="measured link speed; y = x + D_s u_s + D_N d_s" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="theta_m_ref" valueReference="10" description="reference motor angle" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="theta_l_ref" valueReference="11" description="reference link angle" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="w_m_ref" valueReference="12" description="reference motor speed" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="w_l_ref" valueReference="13" description="reference link speed" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="u_f" valueReference="14" description="actuator fault; built-in Case 2 signal" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="d_m" valueReference="15" description="motor-side disturbance; built-in Case 2 signal" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="d_l" valueReference="16" description="link-side disturbance; built-in Case 2 signal" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="u_s" valueReference="17" description="sensor fault; built-in Case 2 signal" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="d_s" valueReference="18" description="output disturbance; built-in Case 2 signal" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="dk" valueReference="19" description="stiffness uncertainty Delta k; built-in Case 2 signal" causality="output" variability="continuous">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="dJ_m" valueReference="20" description="motor inertia uncertainty Delta J_m; built-in Case 2 signal" causality="output" variability="continuous">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="dJ_l" valueReference="21" description="link inertia uncertainty Delta J_l; built-in Case 2 signal" causality="output" variability="continuous">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="z_theta_m_hat" valueReference="22" description="observer estimate of the motor angle" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="z_theta_l_hat" valueReference="23" description="observer estimate of the link angle" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="z_w_m_hat" valueReference="24" description="observer estimate of the motor speed" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="z_w_l_hat" valueReference="25" description="observer estimate of the link speed" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="z_v_hat" valueReference="26" description="estimate of the virtual fault v = d_m + b u_f" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="z_d_l_hat" valueReference="27" description="estimate of the link-side disturbance d_l" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="z_u_s_hat" valueReference="28" description="estimate of the sensor fault u_s" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="z_d_s_hat" valueReference="29" description="estimate of the output disturbance d_s" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="z_int_s" valueReference="30" description="integral of the sliding variable s" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="z_u_n" valueReference="31" description="u_n of (52)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="z_k_xi_hat" valueReference="32" description="adaptive gain k_xi of (53)" causality="output" variability="continuous">
      <Real unit="V/s"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="z_phi" valueReference="33" description="sliding-surface offset phi = s(0) exp(-c t) (erratum E21)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="switch_u_f_1" valueReference="34" description="switch time 1 of the actuator fault u_f (s), Case 2 value 2.0" causality="parameter" variability="fixed">
      <Real start="2.0" unit="s"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="switch_u_f_2" valueReference="35" description="switch time 2 of the actuator fault u_f (s), Case 2 value 3.0" causality="parameter" variability="fixed">
      <Real start="3.0" unit="s"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="switch_u_f_3" valueReference="36" description="switch time 3 of the actuator fault u_f (s), Case 2 value 14.0" causality="parameter" variability="fixed">
      <Real start="14.0" unit="s"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="switch_d_m_1" valueReference="37" description="switch time 1 of the motor-side disturbance d_m (s), Case 2 value 8.0" causality="parameter" variability="fixed">
      <Real start="8.0" unit="s"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="switch_d_m_2" valueReference="38" description="switch time 2 of the motor-side disturbance d_m (s), Case 2 value 10.0" causality="parameter" variability="fixed">
      <Real start="10.0" unit="s"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="switch_d_l_1" valueReference="39" description="switch time 1 of the link-side disturbance d_l (s), Case 2 value 8.0" causality="parameter" variability="fixed">
      <Real start="8.0" unit="s"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="switch_d_l_2" valueReference="40" description="switch time 2 of the link-side disturbance d_l (s), Case 2 value 13.0" causality="parameter" variability="fixed">
      <Real start="13.0" unit="s"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="switch_d_l_3" valueReference="41" description="switch time 3 of the link-side disturbance d_l (s), Case 2 value 15.0" causality="parameter" variability="fixed">
      <Real start="15.0" unit="s"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="switch_u_s_1" valueReference="42" description="switch time 1 of the sensor fault u_s (s), Case 2 value 4.0" causality="parameter" variability="fixed">
      <Real start="4.0" unit="s"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="switch_u_s_2" valueReference="43" description="switch time 2 of the sensor fault u_s (s), Case 2 value 10.0" causality="parameter" variability="fixed">
      <Real start="10.0" unit="s"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="switch_d_s_1" valueReference="44" description="switch time 1 of the output disturbance d_s (s), Case 2 value 9.0" causality="parameter" variability="fixed">
      <Real start="9.0" unit="s"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="switch_d_s_2" valueReference="45" description="switch time 2 of the output disturbance d_s (s), Case 2 value 14.0" causality="parameter" variability="fixed">
      <Real start="14.0" unit="s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies=""/>
      <Unknown index="2" dependencies=""/>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
