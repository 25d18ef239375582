<?xml version="1.0" encoding="UTF-8"?>
<fmiBuildDescription fmiVersion="3.0">
  <BuildConfiguration modelIdentifier="sfjm_plant_fmi3" description="single translation unit: glue + model + CasADi code">
    <SourceFileSet language="C99" compilerOptions="-O2 -fvisibility=hidden -ffp-contract=off">
      <SourceFile name="sfjm_plant_fmi3.c"/>
    </SourceFileSet>
    <Library name="m" external="true" description="C math library (link with -lm)"/>
  </BuildConfiguration>
</fmiBuildDescription>
