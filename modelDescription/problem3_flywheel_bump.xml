<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="APLDYN problem 3: flywheel-powered family car over a 3.5-in bump at 45 mph (5 kWh rotor, 30,000 rpm, vertical spin axis)" guid="{2166bbf3-6392-384a-7a8c-5ee4eea6de09}" description="APLDYN problem 3: flywheel-powered family car over a 3.5-in bump at 45 mph (5 kWh rotor, 30,000 rpm, vertical spin axis)" generationTool="guideway 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="problem3_flywheel_bump" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="1" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
  <UnitDefinitions>
    <Unit name="in">
      <BaseUnit m="1" factor="0.0254"/>
    </Unit>
    <Unit name="in/s">
      <BaseUnit m="1" s="-1" factor="0.0254"/>
    </Unit>
    <Unit name="lbf">
      <BaseUnit kg="1" m="1" s="-2" factor="4.4482216152605"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rev/min">
      <BaseUnit s="-1" rad="1" factor="0.10471975511965977"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Angle">
      <Real quantity="Angle" unit="rad"/>
    </SimpleType>
    <SimpleType name="Force">
      <Real quantity="Force" unit="lbf"/>
    </SimpleType>
    <SimpleType name="Length">
      <Real quantity="Length" unit="in"/>
    </SimpleType>
    <SimpleType name="RotationalSpeed">
      <Real quantity="RotationalSpeed" unit="rev/min"/>
    </SimpleType>
    <SimpleType name="Velocity">
      <Real quantity="Velocity" unit="in/s"/>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Calls that return fmi2Discard (a failed step)"/>
    <Category name="logStatusError" description="Calls that return fmi2Error (misuse or a broken state)"/>
    <Category name="logStatusFatal" description="Calls that return fmi2Fatal"/>
    <Category name="logEvents" description="Mode changes, communication steps, state save and restore"/>
    <Category name="logAll" description="Every category above"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="2.5" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="spin_rpm" valueReference="0" description="flywheel speed" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="RotationalSpeed" unit="rev/min" start="30000.0"/>
    </ScalarVariable>
    <ScalarVariable name="speed" valueReference="1" description="vehicle speed" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Velocity" unit="in/s" start="792.0"/>
    </ScalarVariable>
    <ScalarVariable name="body.z" valueReference="2" description="displacement of body.z" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length" unit="in"/>
    </ScalarVariable>
    <ScalarVariable name="body.rx" valueReference="3" description="displacement of body.rx" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="body.ry" valueReference="4" description="displacement of body.ry" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="front_left_road.z" valueReference="5" description="displacement of front_left_road.z" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length" unit="in"/>
    </ScalarVariable>
    <ScalarVariable name="front_left_tire.force" valueReference="6" description="tension in front_left_tire (negative in compression)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force" unit="lbf"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies="" dependenciesKind=""/>
      <Unknown index="4" dependencies="" dependenciesKind=""/>
      <Unknown index="5" dependencies="" dependenciesKind=""/>
      <Unknown index="6" dependencies="" dependenciesKind=""/>
      <Unknown index="7" dependencies="" dependenciesKind=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3"/>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
