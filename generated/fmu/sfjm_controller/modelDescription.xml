<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="sfjm_controller" description="Implementable observer + sliding-mode controller (scheme implementable), sampled at 0.001 s; gains compiled in (gains hash 164518420fc01e73)" generationTool="sfjm-sym sfjm_codegen.fmu (CasADi 3.8.2)" variableNamingConvention="structured" guid="{9bc140ee-1aec-69e2-f2e0-ee7ea8177950}" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="sfjm_controller" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="false" canSerializeFMUstate="false" providesDirectionalDerivative="false">
    <SourceFiles>
      <File name="sfjm_controller.c"/>
    </SourceFiles>
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="1"><BaseUnit/></Unit>
    <Unit name="V"><BaseUnit kg="1" m="2" s="-3" A="-1"/></Unit>
    <Unit name="V/s"><BaseUnit kg="1" m="2" s="-4" A="-1"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="rad/s"><BaseUnit rad="1" s="-1"/></Unit>
    <Unit name="rad/s2"><BaseUnit rad="1" s="-2"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Time events (scenario switches)"/>
    <Category name="logStatusError" description="Errors: bad value references, call order, invalid values"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="20.0" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="y_theta_m" valueReference="1" description="measured output y_theta_m (held over the sample)" causality="input" variability="continuous">
      <Real start="0.0" unit="rad"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="y_theta_l" valueReference="2" description="measured output y_theta_l (held over the sample)" causality="input" variability="continuous">
      <Real start="0.0" unit="rad"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="y_w_m" valueReference="3" description="measured output y_w_m (held over the sample)" causality="input" variability="continuous">
      <Real start="0.0" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="y_w_l" valueReference="4" description="measured output y_w_l (held over the sample)" causality="input" variability="continuous">
      <Real start="0.0" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="theta_m_ref" valueReference="5" description="reference theta_m_ref (r = [x_r; dx_r/dt], held over the sample)" causality="input" variability="continuous">
      <Real start="0.0" unit="rad"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="theta_l_ref" valueReference="6" description="reference theta_l_ref (r = [x_r; dx_r/dt], held over the sample)" causality="input" variability="continuous">
      <Real start="0.0" unit="rad"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="w_m_ref" valueReference="7" description="reference w_m_ref (r = [x_r; dx_r/dt], held over the sample)" causality="input" variability="continuous">
      <Real start="0.0" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="w_l_ref" valueReference="8" description="reference w_l_ref (r = [x_r; dx_r/dt], held over the sample)" causality="input" variability="continuous">
      <Real start="0.0" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="theta_m_ref_dot" valueReference="9" description="reference theta_m_ref_dot (r = [x_r; dx_r/dt], held over the sample)" causality="input" variability="continuous">
      <Real start="0.0" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="theta_l_ref_dot" valueReference="10" description="reference theta_l_ref_dot (r = [x_r; dx_r/dt], held over the sample)" causality="input" variability="continuous">
      <Real start="0.0" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="w_m_ref_dot" valueReference="11" description="reference w_m_ref_dot (r = [x_r; dx_r/dt], held over the sample)" causality="input" variability="continuous">
      <Real start="0.0" unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="w_l_ref_dot" valueReference="12" description="reference w_l_ref_dot (r = [x_r; dx_r/dt], held over the sample)" causality="input" variability="continuous">
      <Real start="0.0" unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="u" valueReference="13" description="motor command u_k = u(z_k, y_k, r_k) of (51), zero-order hold" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="xhat_theta_m" valueReference="14" description="controller state: observer estimate of theta_m" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="xhat_theta_l" valueReference="15" description="controller state: observer estimate of theta_l" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="xhat_w_m" valueReference="16" description="controller state: observer estimate of w_m" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="xhat_w_l" valueReference="17" description="controller state: observer estimate of w_l" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="vhat" valueReference="18" description="controller state: estimate of the virtual fault v = d_m + b u_f" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="dhat_l" valueReference="19" description="controller state: estimate of the link disturbance d_l" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="uhat_s" valueReference="20" description="controller state: estimate of the sensor fault u_s" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="dhat_s" valueReference="21" description="controller state: estimate of the output disturbance d_s" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="int_s" valueReference="22" description="controller state: integral of the sliding variable s" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="u_n" valueReference="23" description="controller state: u_n of (52)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="k_xi_hat" valueReference="24" description="controller state: adaptive gain k_xi of (53)" causality="output" variability="continuous">
      <Real unit="V/s"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="phi" valueReference="25" description="controller state: sliding-surface offset phi = s(0) exp(-c t) (erratum E21)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="init_from_y" valueReference="26" description="true: z(0) = sfjm_ctrl_init(y(0), r(0)) (x_hat(0) = y(0), the paper's initialisation); false: z(0) = the *_start parameters" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="xhat_theta_m_start" valueReference="27" description="start value of xhat_theta_m if init_from_y = false" causality="parameter" variability="fixed">
      <Real start="0.0" unit="rad"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="xhat_theta_l_start" valueReference="28" description="start value of xhat_theta_l if init_from_y = false" causality="parameter" variability="fixed">
      <Real start="0.0" unit="rad"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="xhat_w_m_start" valueReference="29" description="start value of xhat_w_m if init_from_y = false" causality="parameter" variability="fixed">
      <Real start="0.0" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="xhat_w_l_start" valueReference="30" description="start value of xhat_w_l if init_from_y = false" causality="parameter" variability="fixed">
      <Real start="0.0" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="vhat_start" valueReference="31" description="start value of vhat if init_from_y = false" causality="parameter" variability="fixed">
      <Real start="0.0" unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="dhat_l_start" valueReference="32" description="start value of dhat_l if init_from_y = false" causality="parameter" variability="fixed">
      <Real start="0.0" unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="uhat_s_start" valueReference="33" description="start value of uhat_s if init_from_y = false" causality="parameter" variability="fixed">
      <Real start="0.0" unit="1"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="dhat_s_start" valueReference="34" description="start value of dhat_s if init_from_y = false" causality="parameter" variability="fixed">
      <Real start="0.0" unit="1"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="int_s_start" valueReference="35" description="start value of int_s if init_from_y = false" causality="parameter" variability="fixed">
      <Real start="0.0" unit="rad"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="u_n_start" valueReference="36" description="start value of u_n if init_from_y = false" causality="parameter" variability="fixed">
      <Real start="0.0" unit="V"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="k_xi_hat_start" valueReference="37" description="start value of k_xi_hat if init_from_y = false" causality="parameter" variability="fixed">
      <Real start="0.0" unit="V/s"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="phi_start" valueReference="38" description="start value of phi if init_from_y = false" causality="parameter" variability="fixed">
      <Real start="0.0" unit="rad/s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="13" dependencies="5 6 7 8 9 10 11 12" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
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
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
