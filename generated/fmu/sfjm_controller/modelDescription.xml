<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="sfjm_controller" description="Implementable observer + sliding-mode controller (scheme implementable), sampled at 0.001 s, u clipped at u_max with anti-windup, guarded inputs; the scalar gains, the sliding surface (zero-dynamics coefficients, offset rate) and the observer gain L are tunable parameters (defaults: design hash 7a775b9717199f12); sampled at t_k = k dt (integer sample counter k): any communication step; the sample k runs when a step leaves t_k (with the y, r inputs set at t_k), u and z are held between sample instants" author="sfjm-sym authors" version="0.2.0" license="MIT (generated code); FMI headers: 2-clause BSD (Modelica Association)" generationTool="sfjm-sym 0.2.0 sfjm_codegen.fmu (CasADi 3.8.2)" variableNamingConvention="structured" guid="{f0584f90-c901-7679-773b-a5747b614ee8}" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="sfjm_controller" canHandleVariableCommunicationStepSize="true" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false">
    <SourceFiles>
      <File name="sfjm_controller.c"/>
    </SourceFiles>
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="1"><BaseUnit/></Unit>
    <Unit name="V"><BaseUnit kg="1" m="2" s="-3" A="-1"/></Unit>
    <Unit name="V/s"><BaseUnit kg="1" m="2" s="-4" A="-1"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
    <Unit name="rad/s"><BaseUnit rad="1" s="-1"/><DisplayUnit name="deg/s" factor="57.29577951308232"/></Unit>
    <Unit name="rad/s2"><BaseUnit rad="1" s="-2"/><DisplayUnit name="deg/s2" factor="57.29577951308232"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Time events (scenario switches)"/>
    <Category name="logStatusWarning" description="Warnings: rejected (implausible) inputs"/>
    <Category name="logStatusError" description="Errors: bad value references, call order, invalid values"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="20.0" tolerance="1e-08" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="y_theta_m" valueReference="1" description="measured motor angle; read at the sample instants" causality="input" variability="continuous">
      <Real start="0.0" unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="y_theta_l" valueReference="2" description="measured link angle; read at the sample instants" causality="input" variability="continuous">
      <Real start="0.0" unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="y_w_m" valueReference="3" description="measured motor speed; read at the sample instants" causality="input" variability="continuous">
      <Real start="0.0" unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="y_w_l" valueReference="4" description="measured link speed; read at the sample instants" causality="input" variability="continuous">
      <Real start="0.0" unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="theta_m_ref" valueReference="5" description="reference motor angle; r = [x_r; dx_r/dt], read at the sample instants" causality="input" variability="continuous">
      <Real start="0.0" unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="theta_l_ref" valueReference="6" description="reference link angle; r = [x_r; dx_r/dt], read at the sample instants" causality="input" variability="continuous">
      <Real start="0.0" unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="w_m_ref" valueReference="7" description="reference motor speed; r = [x_r; dx_r/dt], read at the sample instants" causality="input" variability="continuous">
      <Real start="0.0" unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="w_l_ref" valueReference="8" description="reference link speed; r = [x_r; dx_r/dt], read at the sample instants" causality="input" variability="continuous">
      <Real start="0.0" unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="theta_m_ref_dot" valueReference="9" description="rate of the reference motor angle; r = [x_r; dx_r/dt], read at the sample instants" causality="input" variability="continuous">
      <Real start="0.0" unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="theta_l_ref_dot" valueReference="10" description="rate of the reference link angle; r = [x_r; dx_r/dt], read at the sample instants" causality="input" variability="continuous">
      <Real start="0.0" unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="w_m_ref_dot" valueReference="11" description="rate of the reference motor speed; r = [x_r; dx_r/dt], read at the sample instants" causality="input" variability="continuous">
      <Real start="0.0" unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="w_l_ref_dot" valueReference="12" description="rate of the reference link speed; r = [x_r; dx_r/dt], read at the sample instants" causality="input" variability="continuous">
      <Real start="0.0" unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="u" valueReference="13" description="motor command; u_k = u(z_k, y_k, r_k) of (51) clipped to +-u_max, zero-order hold" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="z_theta_m_hat" valueReference="14" description="observer estimate of the motor angle" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="z_theta_l_hat" valueReference="15" description="observer estimate of the link angle" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="z_w_m_hat" valueReference="16" description="observer estimate of the motor speed" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="z_w_l_hat" valueReference="17" description="observer estimate of the link speed" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="z_v_hat" valueReference="18" description="estimate of the virtual fault v = d_m + b u_f" causality="output" variability="continuous">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="z_d_l_hat" valueReference="19" description="estimate of the link-side disturbance d_l" causality="output" variability="continuous">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="z_u_s_hat" valueReference="20" description="estimate of the sensor fault u_s" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="z_d_s_hat" valueReference="21" description="estimate of the output disturbance d_s" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="z_int_s" valueReference="22" description="integral of the sliding variable s" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="z_u_n" valueReference="23" description="u_n of (52)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="z_k_xi_hat" valueReference="24" description="adaptive gain k_xi of (53)" causality="output" variability="continuous">
      <Real unit="V/s"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="z_phi" valueReference="25" description="sliding-surface offset phi = s(0) exp(-c t) (erratum E21)" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="input_status" valueReference="26" description="input guard of the last evaluation: 0, or the sum of 2^i for every rejected y entry i and 2^(4+j) for every rejected r entry j (not finite or beyond its plausibility range): then the state is kept and u is the last good command (sfjm_controller_step's return code)" causality="output" variability="discrete">
      <Real unit="1" min="0.0" max="4095.0"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="init_from_y" valueReference="27" description="true: z(0) = sfjm_ctrl_init(y(0), r(0)) (x_hat(0) = y(0), the paper's initialisation); false: z(0) = the *_start parameters" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="beta1" valueReference="28" description="controller gain beta_1 of (49), (51): weight of s in sigma (must be &gt; 0); a change applies from the next sample" causality="parameter" variability="tunable">
      <Real start="0.5" min="0.0" nominal="0.5"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="beta2" valueReference="29" description="controller gain beta_2 of (49), (51): weight of ds/dt in sigma (must be &gt; 0); a change applies from the next sample" causality="parameter" variability="tunable">
      <Real start="0.45" min="0.0" nominal="0.45"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="beta3" valueReference="30" description="controller gain beta_3 of (49), (51): weight of the integral of s in sigma (must be &gt; 0); a change applies from the next sample" causality="parameter" variability="tunable">
      <Real start="0.5" min="0.0" nominal="0.5"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="k_a" valueReference="31" description="controller gain k_a of (52): linear gain of u_n (must be &gt;= 0); a change applies from the next sample" causality="parameter" variability="tunable">
      <Real start="8.0" min="0.0" nominal="8.0"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="eta" valueReference="32" description="controller gain eta of (52): switching gain offset of u_n (must be &gt;= 0); a change applies from the next sample" causality="parameter" variability="tunable">
      <Real start="1.8" min="0.0" nominal="1.8"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="gamma" valueReference="33" description="controller gain gamma of (53): adaptation rate of k_xi (must be &gt;= 0); a change applies from the next sample" causality="parameter" variability="tunable">
      <Real start="1.0" min="0.0" nominal="1.0"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="rho" valueReference="34" description="controller gain rho of (57): deadzone of the adaptation (must be &gt;= 0); a change applies from the next sample" causality="parameter" variability="tunable">
      <Real start="0.05" min="0.0" nominal="0.05"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="eps" valueReference="35" description="controller gain boundary layer of the switching function tanh(sigma/eps) of (52) (Remark 15) (must be &gt; 0); a change applies from the next sample" causality="parameter" variability="tunable">
      <Real start="0.1" min="0.0" nominal="0.1"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="u_max" valueReference="36" description="controller gain actuator limit: u is clipped to [-u_max, u_max] with anti-windup (must be &gt; 0); a change applies from the next sample" causality="parameter" variability="tunable">
      <Real start="12.0" unit="V" min="0.0" nominal="12.0"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="z_theta_m_hat_start" valueReference="37" description="start value of z_theta_m_hat, the observer estimate of the motor angle, if init_from_y = false" causality="parameter" variability="fixed">
      <Real start="0.0" unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="z_theta_l_hat_start" valueReference="38" description="start value of z_theta_l_hat, the observer estimate of the link angle, if init_from_y = false" causality="parameter" variability="fixed">
      <Real start="0.0" unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="z_w_m_hat_start" valueReference="39" description="start value of z_w_m_hat, the observer estimate of the motor speed, if init_from_y = false" causality="parameter" variability="fixed">
      <Real start="0.0" unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="z_w_l_hat_start" valueReference="40" description="start value of z_w_l_hat, the observer estimate of the link speed, if init_from_y = false" causality="parameter" variability="fixed">
      <Real start="0.0" unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="z_v_hat_start" valueReference="41" description="start value of z_v_hat, the estimate of the virtual fault v = d_m + b u_f, if init_from_y = false" causality="parameter" variability="fixed">
      <Real start="0.0" unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="z_d_l_hat_start" valueReference="42" description="start value of z_d_l_hat, the estimate of the link-side disturbance d_l, if init_from_y = false" causality="parameter" variability="fixed">
      <Real start="0.0" unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="z_u_s_hat_start" valueReference="43" description="start value of z_u_s_hat, the estimate of the sensor fault u_s, if init_from_y = false" causality="parameter" variability="fixed">
      <Real start="0.0" unit="1"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="z_d_s_hat_start" valueReference="44" description="start value of z_d_s_hat, the estimate of the output disturbance d_s, if init_from_y = false" causality="parameter" variability="fixed">
      <Real start="0.0" unit="1"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="z_int_s_start" valueReference="45" description="start value of z_int_s, the integral of the sliding variable s, if init_from_y = false" causality="parameter" variability="fixed">
      <Real start="0.0" unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="z_u_n_start" valueReference="46" description="start value of z_u_n, the u_n of (52), if init_from_y = false" causality="parameter" variability="fixed">
      <Real start="0.0" unit="V"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="z_k_xi_hat_start" valueReference="47" description="start value of z_k_xi_hat, the adaptive gain k_xi of (53), if init_from_y = false" causality="parameter" variability="fixed">
      <Real start="0.0" unit="V/s"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="z_phi_start" valueReference="48" description="start value of z_phi, the sliding-surface offset phi = s(0) exp(-c t) (erratum E21), if init_from_y = false" causality="parameter" variability="fixed">
      <Real start="0.0" unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="zero_dynamics_a2" valueReference="49" description="sliding surface: a2 of the zero dynamics s^3 + a2 s^2 + a1 s + a0 of s = 0; lambda_theta_m = a2 (must be &gt; 0); a change applies from the next sample" causality="parameter" variability="tunable">
      <Real start="52.2" min="0.0" nominal="52.2"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="zero_dynamics_a1" valueReference="50" description="sliding surface: a1 of the zero dynamics of s = 0; lambda_w_l = (a1 - a41)/a41 (must be &gt; 0); a change applies from the next sample" causality="parameter" variability="tunable">
      <Real start="363.0" min="0.0" nominal="363.0"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="zero_dynamics_a0" valueReference="51" description="sliding surface: a0 of the zero dynamics of s = 0; lambda_theta_l = (a0 - a2 a41)/a41 (must be &gt; 0); a change applies from the next sample" causality="parameter" variability="tunable">
      <Real start="1755.0" min="0.0" nominal="1755.0"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="surface_offset_rate" valueReference="52" description="sliding surface: c of the surface offset phi(t) = s(0) exp(-c t) (E21); 0: the printed (48) (must be &gt;= 0); a change applies from the next sample" causality="parameter" variability="tunable">
      <Real start="6.0" min="0.0" nominal="6.0"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="L_1_1" valueReference="53" description="implementable observer gain L[1,1]: weight of the output error of y_theta_m in d/dt z_theta_m_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="2.0368268912748406" nominal="2.0368268912748406"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="L_1_2" valueReference="54" description="implementable observer gain L[1,2]: weight of the output error of y_theta_l in d/dt z_theta_m_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="1.3212526098821507" nominal="1.3212526098821507"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="L_1_3" valueReference="55" description="implementable observer gain L[1,3]: weight of the output error of y_w_m in d/dt z_theta_m_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="1.194206411403643" nominal="1.194206411403643"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="L_1_4" valueReference="56" description="implementable observer gain L[1,4]: weight of the output error of y_w_l in d/dt z_theta_m_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="0.1487104080724584" nominal="0.1487104080724584"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="L_2_1" valueReference="57" description="implementable observer gain L[2,1]: weight of the output error of y_theta_m in d/dt z_theta_l_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="0.6401995675141318" nominal="0.6401995675141318"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="L_2_2" valueReference="58" description="implementable observer gain L[2,2]: weight of the output error of y_theta_l in d/dt z_theta_l_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="0.6037675335724095" nominal="0.6037675335724095"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="L_2_3" valueReference="59" description="implementable observer gain L[2,3]: weight of the output error of y_w_m in d/dt z_theta_l_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="1.1554430959513595" nominal="1.1554430959513595"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="L_2_4" valueReference="60" description="implementable observer gain L[2,4]: weight of the output error of y_w_l in d/dt z_theta_l_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="-0.5755716647468994" nominal="0.5755716647468994"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="L_3_1" valueReference="61" description="implementable observer gain L[3,1]: weight of the output error of y_theta_m in d/dt z_w_m_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="-0.6596266182146505" nominal="0.6596266182146505"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="L_3_2" valueReference="62" description="implementable observer gain L[3,2]: weight of the output error of y_theta_l in d/dt z_w_m_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="5.2036356763719365" nominal="5.2036356763719365"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="L_3_3" valueReference="63" description="implementable observer gain L[3,3]: weight of the output error of y_w_m in d/dt z_w_m_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="22.706081775951155" nominal="22.706081775951155"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="L_3_4" valueReference="64" description="implementable observer gain L[3,4]: weight of the output error of y_w_l in d/dt z_w_m_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="0.1741518317704983" nominal="0.1741518317704983"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="L_4_1" valueReference="65" description="implementable observer gain L[4,1]: weight of the output error of y_theta_m in d/dt z_w_l_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="3.8934816253447284" nominal="3.8934816253447284"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="L_4_2" valueReference="66" description="implementable observer gain L[4,2]: weight of the output error of y_theta_l in d/dt z_w_l_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="4.238312599105731" nominal="4.238312599105731"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="L_4_3" valueReference="67" description="implementable observer gain L[4,3]: weight of the output error of y_w_m in d/dt z_w_l_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="9.036248081631625" nominal="9.036248081631625"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="L_4_4" valueReference="68" description="implementable observer gain L[4,4]: weight of the output error of y_w_l in d/dt z_w_l_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="0.6990117949100803" nominal="0.6990117949100803"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="L_5_1" valueReference="69" description="implementable observer gain L[5,1]: weight of the output error of y_theta_m in d/dt z_v_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="56.18689182140033" nominal="56.18689182140033"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="L_5_2" valueReference="70" description="implementable observer gain L[5,2]: weight of the output error of y_theta_l in d/dt z_v_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="97.83483511698712" nominal="97.83483511698712"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="L_5_3" valueReference="71" description="implementable observer gain L[5,3]: weight of the output error of y_w_m in d/dt z_v_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="291.1362599974841" nominal="291.1362599974841"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="L_5_4" valueReference="72" description="implementable observer gain L[5,4]: weight of the output error of y_w_l in d/dt z_v_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="33.939756379202336" nominal="33.939756379202336"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="L_6_1" valueReference="73" description="implementable observer gain L[6,1]: weight of the output error of y_theta_m in d/dt z_d_l_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="-39.13204634600914" nominal="39.13204634600914"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="L_6_2" valueReference="74" description="implementable observer gain L[6,2]: weight of the output error of y_theta_l in d/dt z_d_l_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="-18.316359319758416" nominal="18.316359319758416"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="L_6_3" valueReference="75" description="implementable observer gain L[6,3]: weight of the output error of y_w_m in d/dt z_d_l_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="5.286219497348054" nominal="5.286219497348054"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="L_6_4" valueReference="76" description="implementable observer gain L[6,4]: weight of the output error of y_w_l in d/dt z_d_l_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="-1.920624711495966" nominal="1.920624711495966"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="L_7_1" valueReference="77" description="implementable observer gain L[7,1]: weight of the output error of y_theta_m in d/dt z_u_s_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="92.91044281161032" nominal="92.91044281161032"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="L_7_2" valueReference="78" description="implementable observer gain L[7,2]: weight of the output error of y_theta_l in d/dt z_u_s_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="-186.50193866558868" nominal="186.50193866558868"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="L_7_3" valueReference="79" description="implementable observer gain L[7,3]: weight of the output error of y_w_m in d/dt z_u_s_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="44.60138837618691" nominal="44.60138837618691"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="L_7_4" valueReference="80" description="implementable observer gain L[7,4]: weight of the output error of y_w_l in d/dt z_u_s_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="-0.2648955205973617" nominal="0.2648955205973617"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="L_8_1" valueReference="81" description="implementable observer gain L[8,1]: weight of the output error of y_theta_m in d/dt z_d_s_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="-4.009666737869638" nominal="4.009666737869638"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="L_8_2" valueReference="82" description="implementable observer gain L[8,2]: weight of the output error of y_theta_l in d/dt z_d_s_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="-4.284093222657898" nominal="4.284093222657898"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="L_8_3" valueReference="83" description="implementable observer gain L[8,3]: weight of the output error of y_w_m in d/dt z_d_s_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="-8.9945440101598" nominal="8.9945440101598"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="L_8_4" valueReference="84" description="implementable observer gain L[8,4]: weight of the output error of y_w_l in d/dt z_d_s_hat (any finite value: the observer is the one set; a change applies from the next sample)" causality="parameter" variability="tunable">
      <Real start="94.76366987050325" nominal="94.76366987050325"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="13" dependencies="1 2 3 4 5 6 7 8 9 10 11 12" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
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
      <Unknown index="26" dependencies="1 2 3 4 5 6 7 8 9 10 11 12" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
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
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
