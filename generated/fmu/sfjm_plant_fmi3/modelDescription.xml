<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="sfjm_plant_fmi3" description="SFJM plant eq (2)/(3), preset classic: fixed RK4 step of 0.001 s with the exogenous signals sampled at t, t+dt/2, t+dt inside the FMU (built-in Case 2, switch times, amplitudes and plant parameters settable) plus held w inputs; any communication step: whole samples of dt are RK4 steps from t_k = k dt (integer sample counter k, the signals at t_k, t_k + dt/2, t_k + dt), a remainder is one RK4 step of its length; u and the w inputs are held over the step" author="sfjm-sym authors" version="0.2.0" license="MIT (generated code); FMI headers: 2-clause BSD (Modelica Association)" generationTool="sfjm-sym 0.2.0 sfjm_codegen.fmu (CasADi 3.8.2)" variableNamingConvention="structured" instantiationToken="{b5fe1901-4b25-d284-8c69-d0878377a932}">
  <CoSimulation modelIdentifier="sfjm_plant_fmi3" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" canHandleVariableCommunicationStepSize="true" fixedInternalStepSize="0.001" hasEventMode="false"/>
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
  <DefaultExperiment startTime="0" stopTime="20.0" tolerance="1e-08" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" description="Simulation time" unit="s"/>
    <Float64 name="theta_m" valueReference="1" description="motor angle; plant state, start value settable" causality="output" variability="continuous" initial="exact" start="0.0" unit="rad" displayUnit="deg" nominal="1.0"/>
    <Float64 name="theta_l" valueReference="2" description="link angle; plant state, start value settable" causality="output" variability="continuous" initial="exact" start="0.01" unit="rad" displayUnit="deg" nominal="1.0"/>
    <Float64 name="w_m" valueReference="3" description="motor speed; plant state, start value settable" causality="output" variability="continuous" initial="exact" start="0.01" unit="rad/s" displayUnit="deg/s" nominal="10.0"/>
    <Float64 name="w_l" valueReference="4" description="link speed; plant state, start value settable" causality="output" variability="continuous" initial="exact" start="0.01" unit="rad/s" displayUnit="deg/s" nominal="10.0"/>
    <Float64 name="y_theta_m" valueReference="5" description="measured motor angle; y = x + D_s u_s + D_N d_s" causality="output" variability="continuous" unit="rad" displayUnit="deg"/>
    <Float64 name="y_theta_l" valueReference="6" description="measured link angle; y = x + D_s u_s + D_N d_s" causality="output" variability="continuous" unit="rad" displayUnit="deg"/>
    <Float64 name="y_w_m" valueReference="7" description="measured motor speed; y = x + D_s u_s + D_N d_s" causality="output" variability="continuous" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="y_w_l" valueReference="8" description="measured link speed; y = x + D_s u_s + D_N d_s" causality="output" variability="continuous" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="u" valueReference="9" description="motor command; held over the communication step" causality="input" variability="continuous" start="0.0" unit="V"/>
    <Float64 name="u_f" valueReference="10" description="actuator fault; added to the built-in Case 2 value if scenario = true; held over the step" causality="input" variability="continuous" start="0.0" unit="V"/>
    <Float64 name="d_m" valueReference="11" description="motor-side disturbance; added to the built-in Case 2 value if scenario = true; held over the step" causality="input" variability="continuous" start="0.0" unit="rad/s2" displayUnit="deg/s2"/>
    <Float64 name="d_l" valueReference="12" description="link-side disturbance; added to the built-in Case 2 value if scenario = true; held over the step" causality="input" variability="continuous" start="0.0" unit="rad/s2" displayUnit="deg/s2"/>
    <Float64 name="u_s" valueReference="13" description="sensor fault; added to the built-in Case 2 value if scenario = true; held over the step" causality="input" variability="continuous" start="0.0" unit="1"/>
    <Float64 name="d_s" valueReference="14" description="output disturbance; added to the built-in Case 2 value if scenario = true; held over the step" causality="input" variability="continuous" start="0.0" unit="1"/>
    <Float64 name="dk" valueReference="15" description="stiffness uncertainty Delta k; added to the built-in Case 2 value if scenario = true; held over the step" causality="input" variability="continuous" start="0.0" unit="N.m/rad"/>
    <Float64 name="dJ_m" valueReference="16" description="motor inertia uncertainty Delta J_m; added to the built-in Case 2 value if scenario = true; held over the step" causality="input" variability="continuous" start="0.0" unit="kg.m2"/>
    <Float64 name="dJ_l" valueReference="17" description="link inertia uncertainty Delta J_l; added to the built-in Case 2 value if scenario = true; held over the step" causality="input" variability="continuous" start="0.0" unit="kg.m2"/>
    <Boolean name="scenario" valueReference="18" description="true: add the built-in Case 2 signals w(t) (with the switch times below) to the w inputs" causality="parameter" variability="fixed" start="true"/>
    <Boolean name="exact_switches" valueReference="19" description="true: every RK4 stage of a step takes the signal segments active at the step's start, so a switch on the sample grid acts exactly at its time (as the ME plant); false: each stage selects the segment at its own time, the convention of the Python sampled loop and the embedded C SIL (sfjm_sil_sample: the last stage of the sample that ends at a switch already sees the new segment, an O(dt) error there)" causality="parameter" variability="fixed" start="true"/>
    <Float64 name="a31" valueReference="20" description="k/J_m; plant parameter, preset classic; tunable: a change applies from the next step" causality="parameter" variability="tunable" start="48.6" unit="1/s2" min="0.0" nominal="48.6"/>
    <Float64 name="a33" valueReference="21" description="G/J_m (motor viscous friction); plant parameter, preset classic; tunable: a change applies from the next step" causality="parameter" variability="tunable" start="1.25" unit="1/s" min="0.0" nominal="1.25"/>
    <Float64 name="b" valueReference="22" description="k_tau/J_m (input gain); plant parameter, preset classic; tunable: a change applies from the next step" causality="parameter" variability="tunable" start="21.6" unit="rad/(V.s2)" min="0.0" nominal="21.6"/>
    <Float64 name="a41" valueReference="23" description="k/J_l; plant parameter, preset classic; tunable: a change applies from the next step" causality="parameter" variability="tunable" start="19.5" unit="1/s2" min="0.0" nominal="19.5"/>
    <Float64 name="c_g" valueReference="24" description="m g q/J_l (gravity coefficient); plant parameter, preset classic; tunable: a change applies from the next step" causality="parameter" variability="tunable" start="3.33" unit="1/s2" min="0.0" nominal="3.33"/>
    <Float64 name="k" valueReference="25" description="joint stiffness (reference of Delta k); plant parameter, preset classic; tunable: a change applies from the next step" causality="parameter" variability="tunable" start="0.18" unit="N.m/rad" min="0.0" nominal="0.18"/>
    <Float64 name="J_m" valueReference="26" description="motor inertia (reference of Delta J_m); plant parameter, preset classic; tunable: a change applies from the next step" causality="parameter" variability="tunable" start="0.0037" unit="kg.m2" min="0.0" nominal="0.0037"/>
    <Float64 name="J_l" valueReference="27" description="link inertia (reference of Delta J_l); plant parameter, preset classic; tunable: a change applies from the next step" causality="parameter" variability="tunable" start="0.0093" unit="kg.m2" min="0.0" nominal="0.0093"/>
    <Float64 name="switch_u_f_1" valueReference="28" description="switch time 1 of the actuator fault u_f (s), Case 2 value 2.0; a change applies from the next step" causality="parameter" variability="tunable" start="2.0" unit="s" min="0.0"/>
    <Float64 name="switch_u_f_2" valueReference="29" description="switch time 2 of the actuator fault u_f (s), Case 2 value 3.0; a change applies from the next step" causality="parameter" variability="tunable" start="3.0" unit="s" min="0.0"/>
    <Float64 name="switch_u_f_3" valueReference="30" description="switch time 3 of the actuator fault u_f (s), Case 2 value 14.0; a change applies from the next step" causality="parameter" variability="tunable" start="14.0" unit="s" min="0.0"/>
    <Float64 name="switch_d_m_1" valueReference="31" description="switch time 1 of the motor-side disturbance d_m (s), Case 2 value 8.0; a change applies from the next step" causality="parameter" variability="tunable" start="8.0" unit="s" min="0.0"/>
    <Float64 name="switch_d_m_2" valueReference="32" description="switch time 2 of the motor-side disturbance d_m (s), Case 2 value 10.0; a change applies from the next step" causality="parameter" variability="tunable" start="10.0" unit="s" min="0.0"/>
    <Float64 name="switch_d_l_1" valueReference="33" description="switch time 1 of the link-side disturbance d_l (s), Case 2 value 8.0; a change applies from the next step" causality="parameter" variability="tunable" start="8.0" unit="s" min="0.0"/>
    <Float64 name="switch_d_l_2" valueReference="34" description="switch time 2 of the link-side disturbance d_l (s), Case 2 value 13.0; a change applies from the next step" causality="parameter" variability="tunable" start="13.0" unit="s" min="0.0"/>
    <Float64 name="switch_d_l_3" valueReference="35" description="switch time 3 of the link-side disturbance d_l (s), Case 2 value 15.0; a change applies from the next step" causality="parameter" variability="tunable" start="15.0" unit="s" min="0.0"/>
    <Float64 name="switch_u_s_1" valueReference="36" description="switch time 1 of the sensor fault u_s (s), Case 2 value 4.0; a change applies from the next step" causality="parameter" variability="tunable" start="4.0" unit="s" min="0.0"/>
    <Float64 name="switch_u_s_2" valueReference="37" description="switch time 2 of the sensor fault u_s (s), Case 2 value 10.0; a change applies from the next step" causality="parameter" variability="tunable" start="10.0" unit="s" min="0.0"/>
    <Float64 name="switch_d_s_1" valueReference="38" description="switch time 1 of the output disturbance d_s (s), Case 2 value 9.0; a change applies from the next step" causality="parameter" variability="tunable" start="9.0" unit="s" min="0.0"/>
    <Float64 name="switch_d_s_2" valueReference="39" description="switch time 2 of the output disturbance d_s (s), Case 2 value 14.0; a change applies from the next step" causality="parameter" variability="tunable" start="14.0" unit="s" min="0.0"/>
    <Float64 name="u_f_2_sin" valueReference="40" description="amplitude of the sin term Sin(amplitude=0.6, omega=3.141592653589793, phase=0.0) of the actuator fault u_f on its segment 2 [2.0, 3.0) s (Case 2 value 0.6); a change applies from the next step" causality="parameter" variability="tunable" start="0.6" unit="V"/>
    <Float64 name="u_f_4_sin" valueReference="41" description="amplitude of the sin term Sin(amplitude=0.6, omega=3.141592653589793, phase=0.0) of the actuator fault u_f on its segment 4 [14.0, inf) s (Case 2 value 0.6); a change applies from the next step" causality="parameter" variability="tunable" start="0.6" unit="V"/>
    <Float64 name="d_m_1_sin1" valueReference="42" description="amplitude of the sin term Sin(amplitude=2.0, omega=3.0, phase=0.0) of the motor-side disturbance d_m on its segment 1 [0.0, 8.0) s (Case 2 value 2.0); a change applies from the next step" causality="parameter" variability="tunable" start="2.0" unit="rad/s2" displayUnit="deg/s2"/>
    <Float64 name="d_m_1_exp2" valueReference="43" description="amplitude of the exp term Exp(amplitude=1.0, rate=0.1, t_ref=0.0) of the motor-side disturbance d_m on its segment 1 [0.0, 8.0) s (Case 2 value 1.0); a change applies from the next step" causality="parameter" variability="tunable" start="1.0" unit="rad/s2" displayUnit="deg/s2"/>
    <Float64 name="d_m_2_exp" valueReference="44" description="amplitude of the exp term Exp(amplitude=1.0, rate=0.1, t_ref=0.0) of the motor-side disturbance d_m on its segment 2 [8.0, 10.0) s (Case 2 value 1.0); a change applies from the next step" causality="parameter" variability="tunable" start="1.0" unit="rad/s2" displayUnit="deg/s2"/>
    <Float64 name="d_m_3_constant" valueReference="45" description="value of the constant term Constant(value=2.0) of the motor-side disturbance d_m on its segment 3 [10.0, inf) s (Case 2 value 2.0); a change applies from the next step" causality="parameter" variability="tunable" start="2.0" unit="rad/s2" displayUnit="deg/s2"/>
    <Float64 name="d_l_1_sin" valueReference="46" description="amplitude of the sin term Sin(amplitude=5.0, omega=2.0, phase=0.0) of the link-side disturbance d_l on its segment 1 [0.0, 8.0) s (Case 2 value 5.0); a change applies from the next step" causality="parameter" variability="tunable" start="5.0" unit="rad/s2" displayUnit="deg/s2"/>
    <Float64 name="d_l_2_sin" valueReference="47" description="amplitude of the sin term Sin(amplitude=0.6, omega=1.0, phase=0.0) of the link-side disturbance d_l on its segment 2 [8.0, 13.0) s (Case 2 value 0.6); a change applies from the next step" causality="parameter" variability="tunable" start="0.6" unit="rad/s2" displayUnit="deg/s2"/>
    <Float64 name="d_l_3_polynomial_scale" valueReference="48" description="scale factor of the polynomial term Polynomial(coeffs=(0.0, 0.002), t_ref=0.0, scale=1.0) of the link-side disturbance d_l on its segment 3 [13.0, 15.0) s (Case 2 value 1.0); a change applies from the next step" causality="parameter" variability="tunable" start="1.0" unit="1"/>
    <Float64 name="u_s_2_cos" valueReference="49" description="amplitude of the cos term Cos(amplitude=2.0, omega=3.0, phase=0.0) of the sensor fault u_s on its segment 2 [4.0, 10.0) s (Case 2 value 2.0); a change applies from the next step" causality="parameter" variability="tunable" start="2.0" unit="1"/>
    <Float64 name="u_s_3_constant" valueReference="50" description="value of the constant term Constant(value=1.0) of the sensor fault u_s on its segment 3 [10.0, inf) s (Case 2 value 1.0); a change applies from the next step" causality="parameter" variability="tunable" start="1.0" unit="1"/>
    <Float64 name="d_s_1_sin" valueReference="51" description="amplitude of the sin term Sin(amplitude=3.0, omega=3.141592653589793, phase=0.0) of the output disturbance d_s on its segment 1 [0.0, 9.0) s (Case 2 value 3.0); a change applies from the next step" causality="parameter" variability="tunable" start="3.0" unit="1"/>
    <Float64 name="d_s_2_polynomial_scale" valueReference="52" description="scale factor of the polynomial term Polynomial(coeffs=(0.0, 1.0), t_ref=0.0, scale=1.0) of the output disturbance d_s on its segment 2 [9.0, 14.0) s (Case 2 value 1.0); a change applies from the next step" causality="parameter" variability="tunable" start="1.0" unit="1"/>
    <Float64 name="d_s_3_constant" valueReference="53" description="value of the constant term Constant(value=1.0) of the output disturbance d_s on its segment 3 [14.0, inf) s (Case 2 value 1.0); a change applies from the next step" causality="parameter" variability="tunable" start="1.0" unit="1"/>
    <Float64 name="dk_1_exp" valueReference="54" description="amplitude of the exp term Exp(amplitude=0.25, rate=-1.0, t_ref=0.0) of the stiffness uncertainty Delta k dk on its segment 1 [0.0, inf) s (Case 2 value 0.25); a change applies from the next step" causality="parameter" variability="tunable" start="0.25" unit="N.m/rad"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1" dependencies=""/>
    <Output valueReference="2" dependencies=""/>
    <Output valueReference="3" dependencies=""/>
    <Output valueReference="4" dependencies=""/>
    <Output valueReference="5" dependencies="13" dependenciesKind="dependent"/>
    <Output valueReference="6" dependencies="13" dependenciesKind="dependent"/>
    <Output valueReference="7" dependencies="13" dependenciesKind="dependent"/>
    <Output valueReference="8" dependencies="14" dependenciesKind="dependent"/>
    <InitialUnknown valueReference="5" dependencies="1 13 36 37 49 50 18" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="6" dependencies="2 13 36 37 49 50 18" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="7" dependencies="3 13 36 37 49 50 18" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="8" dependencies="4 14 38 39 51 52 53 18" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
  </ModelStructure>
</fmiModelDescription>
