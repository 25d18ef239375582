<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="sfjm_closed_loop" description="SFJM plant + implementable observer/sliding-mode controller, Case 2 built in (scenario case2-realistic; switch times, amplitudes, plant parameters, gains, the sliding surface and the observer gain L are parameters, own faults are inputs), sampled at 0.001 s; any communication step: whole samples as the sampled loop; a step that ends between sample instants: the controller's sample when leaving t_k, then RK4 pieces of the plant with u_k held; between sample instants x and z (already z_k+1) move, u, y, the references and w are held at their sample values" author="sfjm-sym authors" version="0.2.0" license="MIT (generated code); FMI headers: 2-clause BSD (Modelica Association)" generationTool="sfjm-sym 0.2.0 sfjm_codegen.fmu (CasADi 3.8.2)" variableNamingConvention="structured" guid="{67634300-56e2-eb0d-92f4-24620766705f}" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="sfjm_closed_loop" canHandleVariableCommunicationStepSize="true" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false">
    <SourceFiles>
      <File name="sfjm_closed_loop.c"/>
    </SourceFiles>
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="1"><BaseUnit/></Unit>
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
    <Unit name="1/s2"><BaseUnit s="-2"/></Unit>
    <Unit name="N.m/rad"><BaseUnit kg="1" m="2" s="-2" rad="-1"/></Unit>
    <Unit name="V"><BaseUnit kg="1" m="2" s="-3" A="-1"/></Unit>
    <Unit name="V/s"><BaseUnit kg="1" m="2" s="-4" A="-1"/></Unit>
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
    <ScalarVariable name="u" valueReference="5" description="motor command; u_k applied over [t_k, t_k + dt)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="y_theta_m" valueReference="6" description="measured motor angle; y = x + D_s u_s + D_N d_s" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="y_theta_l" valueReference="7" description="measured link angle; y = x + D_s u_s + D_N d_s" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="y_w_m" valueReference="8" description="measured motor speed; y = x + D_s u_s + D_N d_s" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="y_w_l" valueReference="9" description="measured link speed; y = x + D_s u_s + D_N d_s" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="theta_m_ref" valueReference="10" description="reference motor angle" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="theta_l_ref" valueReference="11" description="reference link angle" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="w_m_ref" valueReference="12" description="reference motor speed" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="w_l_ref" valueReference="13" description="reference link speed" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="u_f" valueReference="14" description="actuator fault; applied: built-in Case 2 signal + input" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="d_m" valueReference="15" description="motor-side disturbance; applied: built-in Case 2 signal + input" causality="output" variability="continuous">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="d_l" valueReference="16" description="link-side disturbance; applied: built-in Case 2 signal + input" causality="output" variability="continuous">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="u_s" valueReference="17" description="sensor fault; applied: built-in Case 2 signal + input" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="d_s" valueReference="18" description="output disturbance; applied: built-in Case 2 signal + input" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="dk" valueReference="19" description="stiffness uncertainty Delta k; applied: built-in Case 2 signal + input" causality="output" variability="continuous">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="dJ_m" valueReference="20" description="motor inertia uncertainty Delta J_m; applied: built-in Case 2 signal + input" causality="output" variability="continuous">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="dJ_l" valueReference="21" description="link inertia uncertainty Delta J_l; applied: built-in Case 2 signal + input" causality="output" variability="continuous">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="z_theta_m_hat" valueReference="22" description="observer estimate of the motor angle" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="z_theta_l_hat" valueReference="23" description="observer estimate of the link angle" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="z_w_m_hat" valueReference="24" description="observer estimate of the motor speed" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="z_w_l_hat" valueReference="25" description="observer estimate of the link speed" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="z_v_hat" valueReference="26" description="estimate of the virtual fault v = d_m + b u_f" causality="output" variability="continuous">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="z_d_l_hat" valueReference="27" description="estimate of the link-side disturbance d_l" causality="output" variability="continuous">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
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
      <Real unit="rad" displayUnit="deg"/>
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
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="u_f_in" valueReference="34" description="actuator fault; own fault/disturbance added to the built-in signal, held over the step" causality="input" variability="continuous">
      <Real start="0.0" unit="V"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="d_m_in" valueReference="35" description="motor-side disturbance; own fault/disturbance added to the built-in signal, held over the step" causality="input" variability="continuous">
      <Real start="0.0" unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="d_l_in" valueReference="36" description="link-side disturbance; own fault/disturbance added to the built-in signal, held over the step" causality="input" variability="continuous">
      <Real start="0.0" unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="u_s_in" valueReference="37" description="sensor fault; own fault/disturbance added to the built-in signal, held over the step" causality="input" variability="continuous">
      <Real start="0.0" unit="1"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="d_s_in" valueReference="38" description="output disturbance; own fault/disturbance added to the built-in signal, held over the step" causality="input" variability="continuous">
      <Real start="0.0" unit="1"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="dk_in" valueReference="39" description="stiffness uncertainty Delta k; own fault/disturbance added to the built-in signal, held over the step" causality="input" variability="continuous">
      <Real start="0.0" unit="N.m/rad"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="dJ_m_in" valueReference="40" description="motor inertia uncertainty Delta J_m; own fault/disturbance added to the built-in signal, held over the step" causality="input" variability="continuous">
      <Real start="0.0" unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="dJ_l_in" valueReference="41" description="link inertia uncertainty Delta J_l; own fault/disturbance added to the built-in signal, held over the step" causality="input" variability="continuous">
      <Real start="0.0" unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="exact_switches" valueReference="42" description="true: every RK4 stage of a step takes the signal segments active at the step's start, so a switch on the sample grid acts exactly at its time (as the ME plant); false: each stage selects the segment at its own time, the convention of the Python sampled loop and the embedded C SIL (sfjm_sil_sample: the last stage of the sample that ends at a switch already sees the new segment, an O(dt) error there)" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="a31" valueReference="43" description="k/J_m; plant parameter, preset classic; of the plant (the controller keeps its design model); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="48.6" unit="1/s2" min="0.0" nominal="48.6"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="a33" valueReference="44" description="G/J_m (motor viscous friction); plant parameter, preset classic; of the plant (the controller keeps its design model); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="1.25" unit="1/s" min="0.0" nominal="1.25"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="b" valueReference="45" description="k_tau/J_m (input gain); plant parameter, preset classic; of the plant (the controller keeps its design model); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="21.6" unit="rad/(V.s2)" min="0.0" nominal="21.6"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="a41" valueReference="46" description="k/J_l; plant parameter, preset classic; of the plant (the controller keeps its design model); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="19.5" unit="1/s2" min="0.0" nominal="19.5"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="c_g" valueReference="47" description="m g q/J_l (gravity coefficient); plant parameter, preset classic; of the plant (the controller keeps its design model); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="3.33" unit="1/s2" min="0.0" nominal="3.33"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="k" valueReference="48" description="joint stiffness (reference of Delta k); plant parameter, preset classic; of the plant (the controller keeps its design model); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="0.18" unit="N.m/rad" min="0.0" nominal="0.18"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="J_m" valueReference="49" description="motor inertia (reference of Delta J_m); plant parameter, preset classic; of the plant (the controller keeps its design model); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="0.0037" unit="kg.m2" min="0.0" nominal="0.0037"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="J_l" valueReference="50" description="link inertia (reference of Delta J_l); plant parameter, preset classic; of the plant (the controller keeps its design model); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="0.0093" unit="kg.m2" min="0.0" nominal="0.0093"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="switch_u_f_1" valueReference="51" description="switch time 1 of the actuator fault u_f (s), Case 2 value 2.0; a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="2.0" unit="s" min="0.0"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="switch_u_f_2" valueReference="52" description="switch time 2 of the actuator fault u_f (s), Case 2 value 3.0; a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="3.0" unit="s" min="0.0"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="switch_u_f_3" valueReference="53" description="switch time 3 of the actuator fault u_f (s), Case 2 value 14.0; a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="14.0" unit="s" min="0.0"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="switch_d_m_1" valueReference="54" description="switch time 1 of the motor-side disturbance d_m (s), Case 2 value 8.0; a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="8.0" unit="s" min="0.0"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="switch_d_m_2" valueReference="55" description="switch time 2 of the motor-side disturbance d_m (s), Case 2 value 10.0; a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="10.0" unit="s" min="0.0"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="switch_d_l_1" valueReference="56" description="switch time 1 of the link-side disturbance d_l (s), Case 2 value 8.0; a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="8.0" unit="s" min="0.0"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="switch_d_l_2" valueReference="57" description="switch time 2 of the link-side disturbance d_l (s), Case 2 value 13.0; a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="13.0" unit="s" min="0.0"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="switch_d_l_3" valueReference="58" description="switch time 3 of the link-side disturbance d_l (s), Case 2 value 15.0; a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="15.0" unit="s" min="0.0"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="switch_u_s_1" valueReference="59" description="switch time 1 of the sensor fault u_s (s), Case 2 value 4.0; a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="4.0" unit="s" min="0.0"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="switch_u_s_2" valueReference="60" description="switch time 2 of the sensor fault u_s (s), Case 2 value 10.0; a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="10.0" unit="s" min="0.0"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="switch_d_s_1" valueReference="61" description="switch time 1 of the output disturbance d_s (s), Case 2 value 9.0; a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="9.0" unit="s" min="0.0"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="switch_d_s_2" valueReference="62" description="switch time 2 of the output disturbance d_s (s), Case 2 value 14.0; a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="14.0" unit="s" min="0.0"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="u_f_2_sin" valueReference="63" description="amplitude of the sin term Sin(amplitude=0.6, omega=3.141592653589793, phase=0.0) of the actuator fault u_f on its segment 2 [2.0, 3.0) s (Case 2 value 0.6); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="0.6" unit="V"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="u_f_4_sin" valueReference="64" description="amplitude of the sin term Sin(amplitude=0.6, omega=3.141592653589793, phase=0.0) of the actuator fault u_f on its segment 4 [14.0, inf) s (Case 2 value 0.6); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="0.6" unit="V"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="d_m_1_sin1" valueReference="65" description="amplitude of the sin term Sin(amplitude=2.0, omega=3.0, phase=0.0) of the motor-side disturbance d_m on its segment 1 [0.0, 8.0) s (Case 2 value 2.0); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="2.0" unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="d_m_1_exp2" valueReference="66" description="amplitude of the exp term Exp(amplitude=1.0, rate=0.1, t_ref=0.0) of the motor-side disturbance d_m on its segment 1 [0.0, 8.0) s (Case 2 value 1.0); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="1.0" unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="d_m_2_exp" valueReference="67" description="amplitude of the exp term Exp(amplitude=1.0, rate=0.1, t_ref=0.0) of the motor-side disturbance d_m on its segment 2 [8.0, 10.0) s (Case 2 value 1.0); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="1.0" unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="d_m_3_constant" valueReference="68" description="value of the constant term Constant(value=2.0) of the motor-side disturbance d_m on its segment 3 [10.0, inf) s (Case 2 value 2.0); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="2.0" unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="d_l_1_sin" valueReference="69" description="amplitude of the sin term Sin(amplitude=5.0, omega=2.0, phase=0.0) of the link-side disturbance d_l on its segment 1 [0.0, 8.0) s (Case 2 value 5.0); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="5.0" unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="d_l_2_sin" valueReference="70" description="amplitude of the sin term Sin(amplitude=0.6, omega=1.0, phase=0.0) of the link-side disturbance d_l on its segment 2 [8.0, 13.0) s (Case 2 value 0.6); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="0.6" unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="d_l_3_polynomial_scale" valueReference="71" description="scale factor of the polynomial term Polynomial(coeffs=(0.0, 0.002), t_ref=0.0, scale=1.0) of the link-side disturbance d_l on its segment 3 [13.0, 15.0) s (Case 2 value 1.0); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="1.0" unit="1"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="u_s_2_cos" valueReference="72" description="amplitude of the cos term Cos(amplitude=2.0, omega=3.0, phase=0.0) of the sensor fault u_s on its segment 2 [4.0, 10.0) s (Case 2 value 2.0); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="2.0" unit="1"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="u_s_3_constant" valueReference="73" description="value of the constant term Constant(value=1.0) of the sensor fault u_s on its segment 3 [10.0, inf) s (Case 2 value 1.0); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="1.0" unit="1"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="d_s_1_sin" valueReference="74" description="amplitude of the sin term Sin(amplitude=3.0, omega=3.141592653589793, phase=0.0) of the output disturbance d_s on its segment 1 [0.0, 9.0) s (Case 2 value 3.0); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="3.0" unit="1"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="d_s_2_polynomial_scale" valueReference="75" description="scale factor of the polynomial term Polynomial(coeffs=(0.0, 1.0), t_ref=0.0, scale=1.0) of the output disturbance d_s on its segment 2 [9.0, 14.0) s (Case 2 value 1.0); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="1.0" unit="1"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="d_s_3_constant" valueReference="76" description="value of the constant term Constant(value=1.0) of the output disturbance d_s on its segment 3 [14.0, inf) s (Case 2 value 1.0); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="1.0" unit="1"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="dk_1_exp" valueReference="77" description="amplitude of the exp term Exp(amplitude=0.25, rate=-1.0, t_ref=0.0) of the stiffness uncertainty Delta k dk on its segment 1 [0.0, inf) s (Case 2 value 0.25); a change applies from the next step" causality="parameter" variability="tunable">
      <Real start="0.25" unit="N.m/rad"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="beta1" valueReference="78" description="controller gain beta_1 of (49), (51): weight of s in sigma (must be &gt; 0); a change applies from the next sample" causality="parameter" variability="tunable">
      <Real start="0.5" min="0.0" nominal="0.5"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="beta2" valueReference="79" description="controller gain beta_2 of (49), (51): weight of ds/dt in sigma (must be &gt; 0); a change applies from the next sample" causality="parameter" variability="tunable">
      <Real start="0.45" min="0.0" nominal="0.45"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="beta3" valueReference="80" description="controller gain beta_3 of (49), (51): weight of the integral of s in sigma (must be &gt; 0); a change applies from the next sample" causality="parameter" variability="tunable">
      <Real start="0.5" min="0.0" nominal="0.5"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="k_a" valueReference="81" description="controller gain k_a of (52): linear gain of u_n (must be &gt;= 0); a change applies from the next sample" causality="parameter" variability="tunable">
      <Real start="8.0" min="0.0" nominal="8.0"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="eta" valueReference="82" description="controller gain eta of (52): switching gain offset of u_n (must be &gt;= 0); a change applies from the next sample" causality="parameter" variability="tunable">
      <Real start="1.8" min="0.0" nominal="1.8"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="gamma" valueReference="83" description="controller gain gamma of (53): adaptation rate of k_xi (must be &gt;= 0); a change applies from the next sample" causality="parameter" variability="tunable">
      <Real start="1.0" min="0.0" nominal="1.0"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="rho" valueReference="84" description="controller gain rho of (57): deadzone of the adaptation (must be &gt;= 0); a change applies from the next sample" causality="parameter" variability="tunable">
      <Real start="0.05" min="0.0" nominal="0.05"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="eps" valueReference="85" description="controller gain boundary layer of the switching function tanh(sigma/eps) of (52) (Remark 15) (must be &gt; 0); a change applies from the next sample" causality="parameter" variability="tunable">
      <Real start="0.1" min="0.0" nominal="0.1"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="u_max" valueReference="86" description="controller gain actuator limit: u is clipped to [-u_max, u_max] with anti-windup (must be &gt; 0); a change applies from the next sample" causality="parameter" variability="tunable">
      <Real start="12.0" unit="V" min="0.0" nominal="12.0"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="zero_dynamics_a2" valueReference="87" description="sliding surface: a2 of the zero dynamics s^3 + a2 s^2 + a1 s + a0 of s = 0; lambda_theta_m = a2 (must be &gt; 0); a change applies from the next sample" causality="parameter" variability="tunable">
      <Real start="52.2" min="0.0" nominal="52.2"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="zero_dynamics_a1" valueReference="88" description="sliding surface: a1 of the zero dynamics of s = 0; lambda_w_l = (a1 - a41)/a41 (must be &gt; 0); a change applies from the next sample" causality="parameter" variability="tunable">
      <Real start="363.0" min="0.0" nominal="363.0"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="zero_dynamics_a0" valueReference="89" description="sliding surface: a0 of the zero dynamics of s = 0; lambda_theta_l = (a0 - a2 a41)/a41 (must be &gt; 0); a change applies from the next sample" causality="parameter" variability="tunable">
      <Real start="1755.0" min="0.0" nominal="1755.0"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="surface_offset_rate" valueReference="90" description="sliding surface: c of the surface offset phi(t) = s(0) exp(-c t) (E21); 0: the printed (48) (must be &gt;= 0); a change applies from the next sample" causality="parameter" variability="tunable">
      <Real start="6.0" min="0.0" nominal="6.0"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="L_1_1" valueReference="91" description="implementable observer gain L[1,1]: weight of the output error of y_theta_m in d/dt z_theta_m_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="2.0368268912748406" nominal="2.0368268912748406"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="L_1_2" valueReference="92" description="implementable observer gain L[1,2]: weight of the output error of y_theta_l in d/dt z_theta_m_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="1.3212526098821507" nominal="1.3212526098821507"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="L_1_3" valueReference="93" description="implementable observer gain L[1,3]: weight of the output error of y_w_m in d/dt z_theta_m_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="1.194206411403643" nominal="1.194206411403643"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="L_1_4" valueReference="94" description="implementable observer gain L[1,4]: weight of the output error of y_w_l in d/dt z_theta_m_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="0.1487104080724584" nominal="0.1487104080724584"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="L_2_1" valueReference="95" description="implementable observer gain L[2,1]: weight of the output error of y_theta_m in d/dt z_theta_l_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="0.6401995675141318" nominal="0.6401995675141318"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="L_2_2" valueReference="96" description="implementable observer gain L[2,2]: weight of the output error of y_theta_l in d/dt z_theta_l_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="0.6037675335724095" nominal="0.6037675335724095"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable name="L_2_3" valueReference="97" description="implementable observer gain L[2,3]: weight of the output error of y_w_m in d/dt z_theta_l_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="1.1554430959513595" nominal="1.1554430959513595"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable name="L_2_4" valueReference="98" description="implementable observer gain L[2,4]: weight of the output error of y_w_l in d/dt z_theta_l_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="-0.5755716647468994" nominal="0.5755716647468994"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable name="L_3_1" valueReference="99" description="implementable observer gain L[3,1]: weight of the output error of y_theta_m in d/dt z_w_m_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="-0.6596266182146505" nominal="0.6596266182146505"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable name="L_3_2" valueReference="100" description="implementable observer gain L[3,2]: weight of the output error of y_theta_l in d/dt z_w_m_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="5.2036356763719365" nominal="5.2036356763719365"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable name="L_3_3" valueReference="101" description="implementable observer gain L[3,3]: weight of the output error of y_w_m in d/dt z_w_m_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="22.706081775951155" nominal="22.706081775951155"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable name="L_3_4" valueReference="102" description="implementable observer gain L[3,4]: weight of the output error of y_w_l in d/dt z_w_m_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="0.1741518317704983" nominal="0.1741518317704983"/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable name="L_4_1" valueReference="103" description="implementable observer gain L[4,1]: weight of the output error of y_theta_m in d/dt z_w_l_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="3.8934816253447284" nominal="3.8934816253447284"/>
    </ScalarVariable>
    <!-- index 104 -->
    <ScalarVariable name="L_4_2" valueReference="104" description="implementable observer gain L[4,2]: weight of the output error of y_theta_l in d/dt z_w_l_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="4.238312599105731" nominal="4.238312599105731"/>
    </ScalarVariable>
    <!-- index 105 -->
    <ScalarVariable name="L_4_3" valueReference="105" description="implementable observer gain L[4,3]: weight of the output error of y_w_m in d/dt z_w_l_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="9.036248081631625" nominal="9.036248081631625"/>
    </ScalarVariable>
    <!-- index 106 -->
    <ScalarVariable name="L_4_4" valueReference="106" description="implementable observer gain L[4,4]: weight of the output error of y_w_l in d/dt z_w_l_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="0.6990117949100803" nominal="0.6990117949100803"/>
    </ScalarVariable>
    <!-- index 107 -->
    <ScalarVariable name="L_5_1" valueReference="107" description="implementable observer gain L[5,1]: weight of the output error of y_theta_m in d/dt z_v_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="56.18689182140033" nominal="56.18689182140033"/>
    </ScalarVariable>
    <!-- index 108 -->
    <ScalarVariable name="L_5_2" valueReference="108" description="implementable observer gain L[5,2]: weight of the output error of y_theta_l in d/dt z_v_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="97.83483511698712" nominal="97.83483511698712"/>
    </ScalarVariable>
    <!-- index 109 -->
    <ScalarVariable name="L_5_3" valueReference="109" description="implementable observer gain L[5,3]: weight of the output error of y_w_m in d/dt z_v_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="291.1362599974841" nominal="291.1362599974841"/>
    </ScalarVariable>
    <!-- index 110 -->
    <ScalarVariable name="L_5_4" valueReference="110" description="implementable observer gain L[5,4]: weight of the output error of y_w_l in d/dt z_v_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="33.939756379202336" nominal="33.939756379202336"/>
    </ScalarVariable>
    <!-- index 111 -->
    <ScalarVariable name="L_6_1" valueReference="111" description="implementable observer gain L[6,1]: weight of the output error of y_theta_m in d/dt z_d_l_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="-39.13204634600914" nominal="39.13204634600914"/>
    </ScalarVariable>
    <!-- index 112 -->
    <ScalarVariable name="L_6_2" valueReference="112" description="implementable observer gain L[6,2]: weight of the output error of y_theta_l in d/dt z_d_l_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="-18.316359319758416" nominal="18.316359319758416"/>
    </ScalarVariable>
    <!-- index 113 -->
    <ScalarVariable name="L_6_3" valueReference="113" description="implementable observer gain L[6,3]: weight of the output error of y_w_m in d/dt z_d_l_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="5.286219497348054" nominal="5.286219497348054"/>
    </ScalarVariable>
    <!-- index 114 -->
    <ScalarVariable name="L_6_4" valueReference="114" description="implementable observer gain L[6,4]: weight of the output error of y_w_l in d/dt z_d_l_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="-1.920624711495966" nominal="1.920624711495966"/>
    </ScalarVariable>
    <!-- index 115 -->
    <ScalarVariable name="L_7_1" valueReference="115" description="implementable observer gain L[7,1]: weight of the output error of y_theta_m in d/dt z_u_s_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="92.91044281161032" nominal="92.91044281161032"/>
    </ScalarVariable>
    <!-- index 116 -->
    <ScalarVariable name="L_7_2" valueReference="116" description="implementable observer gain L[7,2]: weight of the output error of y_theta_l in d/dt z_u_s_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="-186.50193866558868" nominal="186.50193866558868"/>
    </ScalarVariable>
    <!-- index 117 -->
    <ScalarVariable name="L_7_3" valueReference="117" description="implementable observer gain L[7,3]: weight of the output error of y_w_m in d/dt z_u_s_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="44.60138837618691" nominal="44.60138837618691"/>
    </ScalarVariable>
    <!-- index 118 -->
    <ScalarVariable name="L_7_4" valueReference="118" description="implementable observer gain L[7,4]: weight of the output error of y_w_l in d/dt z_u_s_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="-0.2648955205973617" nominal="0.2648955205973617"/>
    </ScalarVariable>
    <!-- index 119 -->
    <ScalarVariable name="L_8_1" valueReference="119" description="implementable observer gain L[8,1]: weight of the output error of y_theta_m in d/dt z_d_s_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="-4.009666737869638" nominal="4.009666737869638"/>
    </ScalarVariable>
    <!-- index 120 -->
    <ScalarVariable name="L_8_2" valueReference="120" description="implementable observer gain L[8,2]: weight of the output error of y_theta_l in d/dt z_d_s_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="-4.284093222657898" nominal="4.284093222657898"/>
    </ScalarVariable>
    <!-- index 121 -->
    <ScalarVariable name="L_8_3" valueReference="121" description="implementable observer gain L[8,3]: weight of the output error of y_w_m in d/dt z_d_s_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="-8.9945440101598" nominal="8.9945440101598"/>
    </ScalarVariable>
    <!-- index 122 -->
    <ScalarVariable name="L_8_4" valueReference="122" description="implementable observer gain L[8,4]: weight of the output error of y_w_l in d/dt z_d_s_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="94.76366987050325" nominal="94.76366987050325"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies=""/>
      <Unknown index="2" dependencies=""/>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies="37" dependenciesKind="dependent"/>
      <Unknown index="7" dependencies="37" dependenciesKind="dependent"/>
      <Unknown index="8" dependencies="37" dependenciesKind="dependent"/>
      <Unknown index="9" dependencies="38" dependenciesKind="dependent"/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies="34" dependenciesKind="dependent"/>
      <Unknown index="15" dependencies="35" dependenciesKind="dependent"/>
      <Unknown index="16" dependencies="36" dependenciesKind="dependent"/>
      <Unknown index="17" dependencies="37" dependenciesKind="dependent"/>
      <Unknown index="18" dependencies="38" dependenciesKind="dependent"/>
      <Unknown index="19" dependencies="39" dependenciesKind="dependent"/>
      <Unknown index="20" dependencies="40" dependenciesKind="dependent"/>
      <Unknown index="21" dependencies="41" dependenciesKind="dependent"/>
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
