<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="sfjm_plant_me_fmi2" description="SFJM plant eq (2)/(3) in continuous time (sfjm_plant_rhs), parameters and amplitudes tunable; built-in Case 2 signals with time events at their switch times, plus w inputs; directional derivatives by CasADi forward mode" author="sfjm-sym authors" version="0.2.0" license="MIT (generated code); FMI headers: 2-clause BSD (Modelica Association)" generationTool="sfjm-sym 0.2.0 sfjm_codegen.fmu (CasADi 3.8.2)" variableNamingConvention="structured" guid="{39a19472-397e-6241-e87d-068f753baebf}" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="sfjm_plant_me_fmi2" completedIntegratorStepNotNeeded="true" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true">
    <SourceFiles>
      <File name="sfjm_plant_me_fmi2.c"/>
    </SourceFiles>
  </ModelExchange>
  <UnitDefinitions>
    <Unit name="1"><BaseUnit/></Unit>
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
    <Unit name="1/s2"><BaseUnit s="-2"/></Unit>
    <Unit name="N.m/rad"><BaseUnit kg="1" m="2" s="-2" rad="-1"/></Unit>
    <Unit name="V"><BaseUnit kg="1" m="2" s="-3" A="-1"/></Unit>
    <Unit name="kg.m2"><BaseUnit kg="1" m="2"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
    <Unit name="rad/(V.s2)"><BaseUnit rad="1" kg="-1" m="-2" s="1" A="1"/></Unit>
    <Unit name="rad/s"><BaseUnit rad="1" s="-1"/><DisplayUnit name="deg/s" factor="57.29577951308232"/></Unit>
    <Unit name="rad/s2"><BaseUnit rad="1" s="-2"/><DisplayUnit name="deg/s2" factor="57.29577951308232"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Time events (scenario switches)"/>
    <Category name="logStatusWarning" description="Warnings: rejected (implausible) inputs"/>
    <Category name="logStatusError" description="Errors: bad value references, call order, invalid values"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="20.0" tolerance="1e-08"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="theta_m" valueReference="1" description="motor angle; plant state, start value settable" causality="output" variability="continuous" initial="exact">
      <Real start="0.0" unit="rad" displayUnit="deg" nominal="1.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="theta_l" valueReference="2" description="link angle; plant state, start value settable" causality="output" variability="continuous" initial="exact">
      <Real start="0.01" unit="rad" displayUnit="deg" nominal="1.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="w_m" valueReference="3" description="motor speed; plant state, start value settable" causality="output" variability="continuous" initial="exact">
      <Real start="0.01" unit="rad/s" displayUnit="deg/s" nominal="10.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="w_l" valueReference="4" description="link speed; plant state, start value settable" causality="output" variability="continuous" initial="exact">
      <Real start="0.01" unit="rad/s" displayUnit="deg/s" nominal="10.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="der(theta_m)" valueReference="5" description="time derivative of the motor angle" causality="local" variability="continuous">
      <Real derivative="1" unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="der(theta_l)" valueReference="6" description="time derivative of the link angle" causality="local" variability="continuous">
      <Real derivative="2" unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="der(w_m)" valueReference="7" description="time derivative of the motor speed" causality="local" variability="continuous">
      <Real derivative="3" unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="der(w_l)" valueReference="8" description="time derivative of the link speed" causality="local" variability="continuous">
      <Real derivative="4" unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="y_theta_m" valueReference="9" description="measured motor angle; y = x + D_s u_s + D_N d_s" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="y_theta_l" valueReference="10" description="measured link angle; y = x + D_s u_s + D_N d_s" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="y_w_m" valueReference="11" description="measured motor speed; y = x + D_s u_s + D_N d_s" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="y_w_l" valueReference="12" description="measured link speed; y = x + D_s u_s + D_N d_s" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="u" valueReference="13" description="motor command" causality="input" variability="continuous">
      <Real start="0.0" unit="V"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="u_f" valueReference="14" description="actuator fault; added to the built-in Case 2 value if scenario = true" causality="input" variability="continuous">
      <Real start="0.0" unit="V"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="d_m" valueReference="15" description="motor-side disturbance; added to the built-in Case 2 value if scenario = true" causality="input" variability="continuous">
      <Real start="0.0" unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="d_l" valueReference="16" description="link-side disturbance; added to the built-in Case 2 value if scenario = true" causality="input" variability="continuous">
      <Real start="0.0" unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="u_s" valueReference="17" description="sensor fault; added to the built-in Case 2 value if scenario = true" causality="input" variability="continuous">
      <Real start="0.0" unit="1"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="d_s" valueReference="18" description="output disturbance; added to the built-in Case 2 value if scenario = true" causality="input" variability="continuous">
      <Real start="0.0" unit="1"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="dk" valueReference="19" description="stiffness uncertainty Delta k; added to the built-in Case 2 value if scenario = true" causality="input" variability="continuous">
      <Real start="0.0" unit="N.m/rad"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="dJ_m" valueReference="20" description="motor inertia uncertainty Delta J_m; added to the built-in Case 2 value if scenario = true" causality="input" variability="continuous">
      <Real start="0.0" unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="dJ_l" valueReference="21" description="link inertia uncertainty Delta J_l; added to the built-in Case 2 value if scenario = true" causality="input" variability="continuous">
      <Real start="0.0" unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="scenario" valueReference="22" description="true: add the built-in Case 2 signals w(t) (with the switch times below) to the w inputs" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="a31" valueReference="23" description="k/J_m; plant parameter, preset classic; tunable (in event mode)" causality="parameter" variability="tunable">
      <Real start="48.6" unit="1/s2" min="0.0" nominal="48.6"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="a33" valueReference="24" description="G/J_m (motor viscous friction); plant parameter, preset classic; tunable (in event mode)" causality="parameter" variability="tunable">
      <Real start="1.25" unit="1/s" min="0.0" nominal="1.25"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="b" valueReference="25" description="k_tau/J_m (input gain); plant parameter, preset classic; tunable (in event mode)" causality="parameter" variability="tunable">
      <Real start="21.6" unit="rad/(V.s2)" min="0.0" nominal="21.6"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="a41" valueReference="26" description="k/J_l; plant parameter, preset classic; tunable (in event mode)" causality="parameter" variability="tunable">
      <Real start="19.5" unit="1/s2" min="0.0" nominal="19.5"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="c_g" valueReference="27" description="m g q/J_l (gravity coefficient); plant parameter, preset classic; tunable (in event mode)" causality="parameter" variability="tunable">
      <Real start="3.33" unit="1/s2" min="0.0" nominal="3.33"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="k" valueReference="28" description="joint stiffness (reference of Delta k); plant parameter, preset classic; tunable (in event mode)" causality="parameter" variability="tunable">
      <Real start="0.18" unit="N.m/rad" min="0.0" nominal="0.18"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="J_m" valueReference="29" description="motor inertia (reference of Delta J_m); plant parameter, preset classic; tunable (in event mode)" causality="parameter" variability="tunable">
      <Real start="0.0037" unit="kg.m2" min="0.0" nominal="0.0037"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="J_l" valueReference="30" description="link inertia (reference of Delta J_l); plant parameter, preset classic; tunable (in event mode)" causality="parameter" variability="tunable">
      <Real start="0.0093" unit="kg.m2" min="0.0" nominal="0.0093"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="switch_u_f_1" valueReference="31" description="switch time 1 of the actuator fault u_f (s), Case 2 value 2.0; fixed: the time events are scheduled from it" causality="parameter" variability="fixed">
      <Real start="2.0" unit="s" min="0.0"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="switch_u_f_2" valueReference="32" description="switch time 2 of the actuator fault u_f (s), Case 2 value 3.0; fixed: the time events are scheduled from it" causality="parameter" variability="fixed">
      <Real start="3.0" unit="s" min="0.0"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="switch_u_f_3" valueReference="33" description="switch time 3 of the actuator fault u_f (s), Case 2 value 14.0; fixed: the time events are scheduled from it" causality="parameter" variability="fixed">
      <Real start="14.0" unit="s" min="0.0"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="switch_d_m_1" valueReference="34" description="switch time 1 of the motor-side disturbance d_m (s), Case 2 value 8.0; fixed: the time events are scheduled from it" causality="parameter" variability="fixed">
      <Real start="8.0" unit="s" min="0.0"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="switch_d_m_2" valueReference="35" description="switch time 2 of the motor-side disturbance d_m (s), Case 2 value 10.0; fixed: the time events are scheduled from it" causality="parameter" variability="fixed">
      <Real start="10.0" unit="s" min="0.0"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="switch_d_l_1" valueReference="36" description="switch time 1 of the link-side disturbance d_l (s), Case 2 value 8.0; fixed: the time events are scheduled from it" causality="parameter" variability="fixed">
      <Real start="8.0" unit="s" min="0.0"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="switch_d_l_2" valueReference="37" description="switch time 2 of the link-side disturbance d_l (s), Case 2 value 13.0; fixed: the time events are scheduled from it" causality="parameter" variability="fixed">
      <Real start="13.0" unit="s" min="0.0"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="switch_d_l_3" valueReference="38" description="switch time 3 of the link-side disturbance d_l (s), Case 2 value 15.0; fixed: the time events are scheduled from it" causality="parameter" variability="fixed">
      <Real start="15.0" unit="s" min="0.0"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="switch_u_s_1" valueReference="39" description="switch time 1 of the sensor fault u_s (s), Case 2 value 4.0; fixed: the time events are scheduled from it" causality="parameter" variability="fixed">
      <Real start="4.0" unit="s" min="0.0"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="switch_u_s_2" valueReference="40" description="switch time 2 of the sensor fault u_s (s), Case 2 value 10.0; fixed: the time events are scheduled from it" causality="parameter" variability="fixed">
      <Real start="10.0" unit="s" min="0.0"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="switch_d_s_1" valueReference="41" description="switch time 1 of the output disturbance d_s (s), Case 2 value 9.0; fixed: the time events are scheduled from it" causality="parameter" variability="fixed">
      <Real start="9.0" unit="s" min="0.0"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="switch_d_s_2" valueReference="42" description="switch time 2 of the output disturbance d_s (s), Case 2 value 14.0; fixed: the time events are scheduled from it" causality="parameter" variability="fixed">
      <Real start="14.0" unit="s" min="0.0"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="u_f_2_sin" valueReference="43" description="amplitude of the sin term Sin(amplitude=0.6, omega=3.141592653589793, phase=0.0) of the actuator fault u_f on its segment 2 [2.0, 3.0) s (Case 2 value 0.6); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="0.6" unit="V"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="u_f_4_sin" valueReference="44" description="amplitude of the sin term Sin(amplitude=0.6, omega=3.141592653589793, phase=0.0) of the actuator fault u_f on its segment 4 [14.0, inf) s (Case 2 value 0.6); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="0.6" unit="V"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="d_m_1_sin1" valueReference="45" description="amplitude of the sin term Sin(amplitude=2.0, omega=3.0, phase=0.0) of the motor-side disturbance d_m on its segment 1 [0.0, 8.0) s (Case 2 value 2.0); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="2.0" unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="d_m_1_exp2" valueReference="46" description="amplitude of the exp term Exp(amplitude=1.0, rate=0.1, t_ref=0.0) of the motor-side disturbance d_m on its segment 1 [0.0, 8.0) s (Case 2 value 1.0); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="1.0" unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="d_m_2_exp" valueReference="47" description="amplitude of the exp term Exp(amplitude=1.0, rate=0.1, t_ref=0.0) of the motor-side disturbance d_m on its segment 2 [8.0, 10.0) s (Case 2 value 1.0); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="1.0" unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="d_m_3_constant" valueReference="48" description="value of the constant term Constant(value=2.0) of the motor-side disturbance d_m on its segment 3 [10.0, inf) s (Case 2 value 2.0); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="2.0" unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="d_l_1_sin" valueReference="49" description="amplitude of the sin term Sin(amplitude=5.0, omega=2.0, phase=0.0) of the link-side disturbance d_l on its segment 1 [0.0, 8.0) s (Case 2 value 5.0); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="5.0" unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="d_l_2_sin" valueReference="50" description="amplitude of the sin term Sin(amplitude=0.6, omega=1.0, phase=0.0) of the link-side disturbance d_l on its segment 2 [8.0, 13.0) s (Case 2 value 0.6); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="0.6" unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="d_l_3_polynomial_scale" valueReference="51" description="scale factor of the polynomial term Polynomial(coeffs=(0.0, 0.002), t_ref=0.0, scale=1.0) of the link-side disturbance d_l on its segment 3 [13.0, 15.0) s (Case 2 value 1.0); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="1.0" unit="1"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="u_s_2_cos" valueReference="52" description="amplitude of the cos term Cos(amplitude=2.0, omega=3.0, phase=0.0) of the sensor fault u_s on its segment 2 [4.0, 10.0) s (Case 2 value 2.0); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="2.0" unit="1"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="u_s_3_constant" valueReference="53" description="value of the constant term Constant(value=1.0) of the sensor fault u_s on its segment 3 [10.0, inf) s (Case 2 value 1.0); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="1.0" unit="1"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="d_s_1_sin" valueReference="54" description="amplitude of the sin term Sin(amplitude=3.0, omega=3.141592653589793, phase=0.0) of the output disturbance d_s on its segment 1 [0.0, 9.0) s (Case 2 value 3.0); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="3.0" unit="1"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="d_s_2_polynomial_scale" valueReference="55" description="scale factor of the polynomial term Polynomial(coeffs=(0.0, 1.0), t_ref=0.0, scale=1.0) of the output disturbance d_s on its segment 2 [9.0, 14.0) s (Case 2 value 1.0); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="1.0" unit="1"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="d_s_3_constant" valueReference="56" description="value of the constant term Constant(value=1.0) of the output disturbance d_s on its segment 3 [14.0, inf) s (Case 2 value 1.0); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="1.0" unit="1"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="dk_1_exp" valueReference="57" description="amplitude of the exp term Exp(amplitude=0.25, rate=-1.0, t_ref=0.0) of the stiffness uncertainty Delta k dk on its segment 1 [0.0, inf) s (Case 2 value 0.25); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="0.25" unit="N.m/rad"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies="1" dependenciesKind="dependent"/>
      <Unknown index="2" dependencies="2" dependenciesKind="dependent"/>
      <Unknown index="3" dependencies="3" dependenciesKind="dependent"/>
      <Unknown index="4" dependencies="4" dependenciesKind="dependent"/>
      <Unknown index="9" dependencies="1 17" dependenciesKind="dependent dependent"/>
      <Unknown index="10" dependencies="2 17" dependenciesKind="dependent dependent"/>
      <Unknown index="11" dependencies="3 17" dependenciesKind="dependent dependent"/>
      <Unknown index="12" dependencies="4 18" dependenciesKind="dependent dependent"/>
    </Outputs>
    <Derivatives>
      <Unknown index="5" dependencies="3" dependenciesKind="dependent"/>
      <Unknown index="6" dependencies="4" dependenciesKind="dependent"/>
      <Unknown index="7" dependencies="1 2 3 13 14 15 19 20" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="8" dependencies="1 2 16 19 21" dependenciesKind="dependent dependent dependent dependent dependent"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="5" dependencies="3" dependenciesKind="dependent"/>
      <Unknown index="6" dependencies="4" dependenciesKind="dependent"/>
      <Unknown index="7" dependencies="1 2 3 13 14 15 19 20 23 24 25 28 29 31 32 33 34 35 43 44 45 46 47 48 57 22" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="8" dependencies="1 2 16 19 21 26 27 28 30 36 37 38 49 50 51 57 22" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="9" dependencies="1 17 39 40 52 53 22" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="10" dependencies="2 17 39 40 52 53 22" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="11" dependencies="3 17 39 40 52 53 22" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="12" dependencies="4 18 41 42 54 55 56 22" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
