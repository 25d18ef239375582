<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="sfjm_reference_fmi3" description="Reference r = [x_r; dx_r/dt] of scenario case2-realistic (preset classic) sampled at t_k = k dt, dt = 0.001 s: the reference inputs of sfjm_controller; any communication step: the outputs are r(t_k) of the last sample instant t_k = k dt" author="sfjm-sym authors" version="0.2.0" license="MIT (generated code); FMI headers: 2-clause BSD (Modelica Association)" generationTool="sfjm-sym 0.2.0 sfjm_codegen.fmu (CasADi 3.8.2)" variableNamingConvention="structured" instantiationToken="{0a416f19-4433-a682-c999-a935988fad65}">
  <CoSimulation modelIdentifier="sfjm_reference_fmi3" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" canHandleVariableCommunicationStepSize="true" fixedInternalStepSize="0.001" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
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
    <Float64 name="theta_m_ref" valueReference="1" description="reference motor angle; r(t_k) at t_k = k dt, dt = 0.001 s, held between samples" causality="output" variability="discrete" unit="rad" displayUnit="deg"/>
    <Float64 name="theta_l_ref" valueReference="2" description="reference link angle; r(t_k) at t_k = k dt, dt = 0.001 s, held between samples" causality="output" variability="discrete" unit="rad" displayUnit="deg"/>
    <Float64 name="w_m_ref" valueReference="3" description="reference motor speed; r(t_k) at t_k = k dt, dt = 0.001 s, held between samples" causality="output" variability="discrete" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="w_l_ref" valueReference="4" description="reference link speed; r(t_k) at t_k = k dt, dt = 0.001 s, held between samples" causality="output" variability="discrete" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="theta_m_ref_dot" valueReference="5" description="rate of the reference motor angle; r(t_k) at t_k = k dt, dt = 0.001 s, held between samples" causality="output" variability="discrete" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="theta_l_ref_dot" valueReference="6" description="rate of the reference link angle; r(t_k) at t_k = k dt, dt = 0.001 s, held between samples" causality="output" variability="discrete" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="w_m_ref_dot" valueReference="7" description="rate of the reference motor speed; r(t_k) at t_k = k dt, dt = 0.001 s, held between samples" causality="output" variability="discrete" unit="rad/s2" displayUnit="deg/s2"/>
    <Float64 name="w_l_ref_dot" valueReference="8" description="rate of the reference link speed; r(t_k) at t_k = k dt, dt = 0.001 s, held between samples" causality="output" variability="discrete" unit="rad/s2" displayUnit="deg/s2"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1" dependencies=""/>
    <Output valueReference="2" dependencies=""/>
    <Output valueReference="3" dependencies=""/>
    <Output valueReference="4" dependencies=""/>
    <Output valueReference="5" dependencies=""/>
    <Output valueReference="6" dependencies=""/>
    <Output valueReference="7" dependencies=""/>
    <Output valueReference="8" dependencies=""/>
    <InitialUnknown valueReference="1"/>
    <InitialUnknown valueReference="2"/>
    <InitialUnknown valueReference="3"/>
    <InitialUnknown valueReference="4"/>
    <InitialUnknown valueReference="5"/>
    <InitialUnknown valueReference="6"/>
    <InitialUnknown valueReference="7"/>
    <InitialUnknown valueReference="8"/>
  </ModelStructure>
</fmiModelDescription>
