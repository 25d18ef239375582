<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="sfjm_reference" description="Reference r = [x_r; dx_r/dt] of scenario case2-realistic (preset classic) sampled at t_k = k dt, dt = 0.001 s: the reference inputs of sfjm_controller; any communication step: the outputs are r(t_k) of the last sample instant t_k = k dt" author="sfjm-sym authors" version="0.2.0" license="MIT (generated code); FMI headers: 2-clause BSD (Modelica Association)" generationTool="sfjm-sym 0.2.0 sfjm_codegen.fmu (CasADi 3.8.2)" variableNamingConvention="structured" guid="{bf7c2bcd-9880-7c7d-0b4a-7ed5f00d58de}" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="sfjm_reference" canHandleVariableCommunicationStepSize="true" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false">
    <SourceFiles>
      <File name="sfjm_reference.c"/>
    </SourceFiles>
  </CoSimulation>
  <UnitDefinitions>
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
    <ScalarVariable name="theta_m_ref" valueReference="1" description="reference motor angle; r(t_k) at t_k = k dt, dt = 0.001 s, held between samples" causality="output" variability="discrete">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="theta_l_ref" valueReference="2" description="reference link angle; r(t_k) at t_k = k dt, dt = 0.001 s, held between samples" causality="output" variability="discrete">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="w_m_ref" valueReference="3" description="reference motor speed; r(t_k) at t_k = k dt, dt = 0.001 s, held between samples" causality="output" variability="discrete">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="w_l_ref" valueReference="4" description="reference link speed; r(t_k) at t_k = k dt, dt = 0.001 s, held between samples" causality="output" variability="discrete">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="theta_m_ref_dot" valueReference="5" description="rate of the reference motor angle; r(t_k) at t_k = k dt, dt = 0.001 s, held between samples" causality="output" variability="discrete">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="theta_l_ref_dot" valueReference="6" description="rate of the reference link angle; r(t_k) at t_k = k dt, dt = 0.001 s, held between samples" causality="output" variability="discrete">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="w_m_ref_dot" valueReference="7" description="rate of the reference motor speed; r(t_k) at t_k = k dt, dt = 0.001 s, held between samples" causality="output" variability="discrete">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="w_l_ref_dot" valueReference="8" description="rate of the reference link speed; r(t_k) at t_k = k dt, dt = 0.001 s, held between samples" causality="output" variability="discrete">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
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
    </Outputs>
    <InitialUnknowns>
      <Unknown index="1"/>
      <Unknown index="2"/>
      <Unknown index="3"/>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
