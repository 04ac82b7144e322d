<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="HexapodPlant"
  guid="{6d479419-7888-8321-9566-c96e2c0a2aec}"
  description="Six-legged robot of the 6-DoF control paper (24.9 kg, 18 worm-gear joints, G(s) = b/(s(s+a))) moved by a reduced floating-base engine (the default) or rapier3d, with spring-damper foot contacts and Coulomb friction"
  author="hexapod-fmu developers"
  version="0.1.0"
  copyright="hexapod-fmu developers"
  license="Apache-2.0"
  generationTool="fmi2-export 0.1.0"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="HexapodPlant"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="A">
      <BaseUnit A="1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m/A">
      <BaseUnit kg="1" m="2" s="-2" A="-1"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Information messages of the model"/>
    <Category name="logStatusWarning" description="Warnings (fmi2Warning); always logged"/>
    <Category name="logStatusDiscard" description="Discarded steps and calls (fmi2Discard); always logged"/>
    <Category name="logStatusError" description="Errors (fmi2Error), e.g. a call in the wrong state or an invalid value; always logged"/>
    <Category name="logStatusFatal" description="Fatal errors (fmi2Fatal), e.g. a panic in the model; always logged"/>
    <Category name="logCalls" description="Trace of every FMI function call with its arguments"/>
    <Category name="logAll" description="All categories"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="10.0" stepSize="0.01"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable
      name="leg[1].rotating.current"
      valueReference="0"
      description="motor current command of the rotating joint of leg 1"
      causality="input"
      variability="continuous">
      <Real unit="A" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable
      name="leg[1].thigh.current"
      valueReference="1"
      description="motor current command of the thigh joint of leg 1"
      causality="input"
      variability="continuous">
      <Real unit="A" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable
      name="leg[1].shank.current"
      valueReference="2"
      description="motor current command of the shank joint of leg 1"
      causality="input"
      variability="continuous">
      <Real unit="A" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable
      name="leg[2].rotating.current"
      valueReference="3"
      description="motor current command of the rotating joint of leg 2"
      causality="input"
      variability="continuous">
      <Real unit="A" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable
      name="leg[2].thigh.current"
      valueReference="4"
      description="motor current command of the thigh joint of leg 2"
      causality="input"
      variability="continuous">
      <Real unit="A" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable
      name="leg[2].shank.current"
      valueReference="5"
      description="motor current command of the shank joint of leg 2"
      causality="input"
      variability="continuous">
      <Real unit="A" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable
      name="leg[3].rotating.current"
      valueReference="6"
      description="motor current command of the rotating joint of leg 3"
      causality="input"
      variability="continuous">
      <Real unit="A" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable
      name="leg[3].thigh.current"
      valueReference="7"
      description="motor current command of the thigh joint of leg 3"
      causality="input"
      variability="continuous">
      <Real unit="A" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable
      name="leg[3].shank.current"
      valueReference="8"
      description="motor current command of the shank joint of leg 3"
      causality="input"
      variability="continuous">
      <Real unit="A" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable
      name="leg[4].rotating.current"
      valueReference="9"
      description="motor current command of the rotating joint of leg 4"
      causality="input"
      variability="continuous">
      <Real unit="A" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable
      name="leg[4].thigh.current"
      valueReference="10"
      description="motor current command of the thigh joint of leg 4"
      causality="input"
      variability="continuous">
      <Real unit="A" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable
      name="leg[4].shank.current"
      valueReference="11"
      description="motor current command of the shank joint of leg 4"
      causality="input"
      variability="continuous">
      <Real unit="A" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable
      name="leg[5].rotating.current"
      valueReference="12"
      description="motor current command of the rotating joint of leg 5"
      causality="input"
      variability="continuous">
      <Real unit="A" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable
      name="leg[5].thigh.current"
      valueReference="13"
      description="motor current command of the thigh joint of leg 5"
      causality="input"
      variability="continuous">
      <Real unit="A" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable
      name="leg[5].shank.current"
      valueReference="14"
      description="motor current command of the shank joint of leg 5"
      causality="input"
      variability="continuous">
      <Real unit="A" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable
      name="leg[6].rotating.current"
      valueReference="15"
      description="motor current command of the rotating joint of leg 6"
      causality="input"
      variability="continuous">
      <Real unit="A" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable
      name="leg[6].thigh.current"
      valueReference="16"
      description="motor current command of the thigh joint of leg 6"
      causality="input"
      variability="continuous">
      <Real unit="A" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable
      name="leg[6].shank.current"
      valueReference="17"
      description="motor current command of the shank joint of leg 6"
      causality="input"
      variability="continuous">
      <Real unit="A" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable
      name="leg[1].rotating.angle"
      valueReference="18"
      description="joint angle (encoder)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable
      name="leg[1].rotating.rate"
      valueReference="19"
      description="joint rate"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable
      name="leg[1].thigh.angle"
      valueReference="20"
      description="joint angle (encoder)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable
      name="leg[1].thigh.rate"
      valueReference="21"
      description="joint rate"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable
      name="leg[1].shank.angle"
      valueReference="22"
      description="joint angle (encoder)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable
      name="leg[1].shank.rate"
      valueReference="23"
      description="joint rate"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable
      name="leg[2].rotating.angle"
      valueReference="24"
      description="joint angle (encoder)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable
      name="leg[2].rotating.rate"
      valueReference="25"
      description="joint rate"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable
      name="leg[2].thigh.angle"
      valueReference="26"
      description="joint angle (encoder)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable
      name="leg[2].thigh.rate"
      valueReference="27"
      description="joint rate"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable
      name="leg[2].shank.angle"
      valueReference="28"
      description="joint angle (encoder)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable
      name="leg[2].shank.rate"
      valueReference="29"
      description="joint rate"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable
      name="leg[3].rotating.angle"
      valueReference="30"
      description="joint angle (encoder)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable
      name="leg[3].rotating.rate"
      valueReference="31"
      description="joint rate"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable
      name="leg[3].thigh.angle"
      valueReference="32"
      description="joint angle (encoder)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable
      name="leg[3].thigh.rate"
      valueReference="33"
      description="joint rate"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable
      name="leg[3].shank.angle"
      valueReference="34"
      description="joint angle (encoder)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable
      name="leg[3].shank.rate"
      valueReference="35"
      description="joint rate"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable
      name="leg[4].rotating.angle"
      valueReference="36"
      description="joint angle (encoder)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable
      name="leg[4].rotating.rate"
      valueReference="37"
      description="joint rate"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable
      name="leg[4].thigh.angle"
      valueReference="38"
      description="joint angle (encoder)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable
      name="leg[4].thigh.rate"
      valueReference="39"
      description="joint rate"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable
      name="leg[4].shank.angle"
      valueReference="40"
      description="joint angle (encoder)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable
      name="leg[4].shank.rate"
      valueReference="41"
      description="joint rate"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable
      name="leg[5].rotating.angle"
      valueReference="42"
      description="joint angle (encoder)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable
      name="leg[5].rotating.rate"
      valueReference="43"
      description="joint rate"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable
      name="leg[5].thigh.angle"
      valueReference="44"
      description="joint angle (encoder)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable
      name="leg[5].thigh.rate"
      valueReference="45"
      description="joint rate"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable
      name="leg[5].shank.angle"
      valueReference="46"
      description="joint angle (encoder)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable
      name="leg[5].shank.rate"
      valueReference="47"
      description="joint rate"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable
      name="leg[6].rotating.angle"
      valueReference="48"
      description="joint angle (encoder)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable
      name="leg[6].rotating.rate"
      valueReference="49"
      description="joint rate"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable
      name="leg[6].thigh.angle"
      valueReference="50"
      description="joint angle (encoder)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable
      name="leg[6].thigh.rate"
      valueReference="51"
      description="joint rate"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable
      name="leg[6].shank.angle"
      valueReference="52"
      description="joint angle (encoder)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable
      name="leg[6].shank.rate"
      valueReference="53"
      description="joint rate"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable
      name="body.x"
      valueReference="54"
      description="CoG x (world; right of the travel direction)"
      causality="output"
      variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable
      name="body.y"
      valueReference="55"
      description="CoG y (world; travel direction)"
      causality="output"
      variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable
      name="body.z"
      valueReference="56"
      description="CoG z (world)"
      causality="output"
      variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable
      name="body.vx"
      valueReference="57"
      description="CoG velocity x"
      causality="output"
      variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable
      name="body.vy"
      valueReference="58"
      description="CoG velocity y"
      causality="output"
      variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable
      name="body.vz"
      valueReference="59"
      description="CoG velocity z"
      causality="output"
      variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable
      name="body.roll"
      valueReference="60"
      description="roll angle (positive: right side up)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable
      name="body.pitch"
      valueReference="61"
      description="pitch angle (positive: front up)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable
      name="body.yaw"
      valueReference="62"
      description="yaw angle (positive: counter-clockwise seen from above)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable
      name="body.roll_rate"
      valueReference="63"
      description="roll rate"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable
      name="body.pitch_rate"
      valueReference="64"
      description="pitch rate"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable
      name="body.yaw_rate"
      valueReference="65"
      description="yaw rate"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable
      name="body.height"
      valueReference="66"
      description="body-height sensor: CoG height above the starting ground level z = 0 (see docs/decisions.md)"
      causality="output"
      variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable
      name="leg[1].foot.force"
      valueReference="67"
      description="contact normal force on the sole (sum of its four points)"
      causality="output"
      variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable
      name="leg[1].foot.slip_speed"
      valueReference="68"
      description="tangential speed of the sole centre while in contact (0 in the air)"
      causality="output"
      variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable
      name="leg[1].foot.x"
      valueReference="69"
      description="sole centre x (world)"
      causality="output"
      variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable
      name="leg[1].foot.y"
      valueReference="70"
      description="sole centre y (world)"
      causality="output"
      variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable
      name="leg[1].foot.z"
      valueReference="71"
      description="sole centre z (world)"
      causality="output"
      variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable
      name="leg[1].foot.penetration"
      valueReference="72"
      description="deepest contact point below the ground surface (0 when none)"
      causality="output"
      variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable
      name="leg[2].foot.force"
      valueReference="73"
      description="contact normal force on the sole (sum of its four points)"
      causality="output"
      variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable
      name="leg[2].foot.slip_speed"
      valueReference="74"
      description="tangential speed of the sole centre while in contact (0 in the air)"
      causality="output"
      variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable
      name="leg[2].foot.x"
      valueReference="75"
      description="sole centre x (world)"
      causality="output"
      variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable
      name="leg[2].foot.y"
      valueReference="76"
      description="sole centre y (world)"
      causality="output"
      variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable
      name="leg[2].foot.z"
      valueReference="77"
      description="sole centre z (world)"
      causality="output"
      variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable
      name="leg[2].foot.penetration"
      valueReference="78"
      description="deepest contact point below the ground surface (0 when none)"
      causality="output"
      variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable
      name="leg[3].foot.force"
      valueReference="79"
      description="contact normal force on the sole (sum of its four points)"
      causality="output"
      variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable
      name="leg[3].foot.slip_speed"
      valueReference="80"
      description="tangential speed of the sole centre while in contact (0 in the air)"
      causality="output"
      variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable
      name="leg[3].foot.x"
      valueReference="81"
      description="sole centre x (world)"
      causality="output"
      variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable
      name="leg[3].foot.y"
      valueReference="82"
      description="sole centre y (world)"
      causality="output"
      variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable
      name="leg[3].foot.z"
      valueReference="83"
      description="sole centre z (world)"
      causality="output"
      variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable
      name="leg[3].foot.penetration"
      valueReference="84"
      description="deepest contact point below the ground surface (0 when none)"
      causality="output"
      variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable
      name="leg[4].foot.force"
      valueReference="85"
      description="contact normal force on the sole (sum of its four points)"
      causality="output"
      variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable
      name="leg[4].foot.slip_speed"
      valueReference="86"
      description="tangential speed of the sole centre while in contact (0 in the air)"
      causality="output"
      variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable
      name="leg[4].foot.x"
      valueReference="87"
      description="sole centre x (world)"
      causality="output"
      variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable
      name="leg[4].foot.y"
      valueReference="88"
      description="sole centre y (world)"
      causality="output"
      variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable
      name="leg[4].foot.z"
      valueReference="89"
      description="sole centre z (world)"
      causality="output"
      variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable
      name="leg[4].foot.penetration"
      valueReference="90"
      description="deepest contact point below the ground surface (0 when none)"
      causality="output"
      variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable
      name="leg[5].foot.force"
      valueReference="91"
      description="contact normal force on the sole (sum of its four points)"
      causality="output"
      variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable
      name="leg[5].foot.slip_speed"
      valueReference="92"
      description="tangential speed of the sole centre while in contact (0 in the air)"
      causality="output"
      variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable
      name="leg[5].foot.x"
      valueReference="93"
      description="sole centre x (world)"
      causality="output"
      variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable
      name="leg[5].foot.y"
      valueReference="94"
      description="sole centre y (world)"
      causality="output"
      variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable
      name="leg[5].foot.z"
      valueReference="95"
      description="sole centre z (world)"
      causality="output"
      variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable
      name="leg[5].foot.penetration"
      valueReference="96"
      description="deepest contact point below the ground surface (0 when none)"
      causality="output"
      variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable
      name="leg[6].foot.force"
      valueReference="97"
      description="contact normal force on the sole (sum of its four points)"
      causality="output"
      variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable
      name="leg[6].foot.slip_speed"
      valueReference="98"
      description="tangential speed of the sole centre while in contact (0 in the air)"
      causality="output"
      variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable
      name="leg[6].foot.x"
      valueReference="99"
      description="sole centre x (world)"
      causality="output"
      variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable
      name="leg[6].foot.y"
      valueReference="100"
      description="sole centre y (world)"
      causality="output"
      variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable
      name="leg[6].foot.z"
      valueReference="101"
      description="sole centre z (world)"
      causality="output"
      variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable
      name="leg[6].foot.penetration"
      valueReference="102"
      description="deepest contact point below the ground surface (0 when none)"
      causality="output"
      variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 104 -->
    <ScalarVariable
      name="physics.step"
      valueReference="103"
      description="internal physics step; the plant advances on the grid start time + k physics.step"
      causality="parameter"
      variability="fixed">
      <Real unit="s" min="1e-5" max="0.01" start="0.001"/>
    </ScalarVariable>
    <!-- index 105 -->
    <ScalarVariable
      name="contact.stiffness"
      valueReference="104"
      description="normal spring per contact point (4 per sole; paper: 1e5)"
      causality="parameter"
      variability="fixed">
      <Real unit="N/m" min="0.0" max="1000000000.0" start="100000.0"/>
    </ScalarVariable>
    <!-- index 106 -->
    <ScalarVariable
      name="contact.damping"
      valueReference="105"
      description="normal damper per contact point (paper: 1e4)"
      causality="parameter"
      variability="fixed">
      <Real unit="N.s/m" min="0.0" max="100000000.0" start="10000.0"/>
    </ScalarVariable>
    <!-- index 107 -->
    <ScalarVariable
      name="contact.friction"
      valueReference="106"
      description="Coulomb friction coefficient (paper: 0.35)"
      causality="parameter"
      variability="fixed">
      <Real unit="1" min="0.0" max="10.0" start="0.35"/>
    </ScalarVariable>
    <!-- index 108 -->
    <ScalarVariable
      name="contact.stick_damping"
      valueReference="107"
      description="tangential damping of a sticking point (creep speed = friction force / this)"
      causality="parameter"
      variability="fixed">
      <Real unit="N.s/m" min="0.0" max="100000000.0" start="1000000.0"/>
    </ScalarVariable>
    <!-- index 109 -->
    <ScalarVariable
      name="contact.damping_depth"
      valueReference="108"
      description="penetration over which the normal damper ramps in (cubic step, as the IMPACT contact function; 1e-6 lets the contact solve converge at slow landings); 0, the default: the literal law, whose force jumps by c|v| at the surface"
      causality="parameter"
      variability="fixed">
      <Real unit="m" min="0.0" max="0.01" start="0.0"/>
    </ScalarVariable>
    <!-- index 110 -->
    <ScalarVariable
      name="terrain.bump.enabled"
      valueReference="109"
      description="put a box bump on the ground (Sec. 5.2)"
      causality="parameter"
      variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 111 -->
    <ScalarVariable
      name="terrain.bump.height"
      valueReference="110"
      description="bump height (paper: 0.05)"
      causality="parameter"
      variability="fixed">
      <Real unit="m" min="0.0" max="0.5" start="0.05"/>
    </ScalarVariable>
    <!-- index 112 -->
    <ScalarVariable
      name="terrain.bump.start_y"
      valueReference="111"
      description="y of the bump&apos;s leading edge"
      causality="parameter"
      variability="fixed">
      <Real unit="m" min="-100.0" max="100.0" start="0.425"/>
    </ScalarVariable>
    <!-- index 113 -->
    <ScalarVariable
      name="terrain.bump.length"
      valueReference="112"
      description="bump extent along y"
      causality="parameter"
      variability="fixed">
      <Real unit="m" min="0.0" max="100.0" start="0.7"/>
    </ScalarVariable>
    <!-- index 114 -->
    <ScalarVariable
      name="terrain.bump.width"
      valueReference="113"
      description="bump extent along x, centred on x = 0"
      causality="parameter"
      variability="fixed">
      <Real unit="m" min="0.0" max="100.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 115 -->
    <ScalarVariable
      name="geometry.l1"
      valueReference="114"
      description="rotating-link length l_1 (blank in Table 1)"
      causality="parameter"
      variability="fixed">
      <Real unit="m" min="0.0" max="1.0" start="0.082"/>
    </ScalarVariable>
    <!-- index 116 -->
    <ScalarVariable
      name="geometry.lis"
      valueReference="115"
      description="knee offset l_is (blank in Table 1)"
      causality="parameter"
      variability="fixed">
      <Real unit="m" min="0.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 117 -->
    <ScalarVariable
      name="initial.x"
      valueReference="116"
      description="initial CoG x"
      causality="parameter"
      variability="fixed">
      <Real unit="m" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 118 -->
    <ScalarVariable
      name="initial.y"
      valueReference="117"
      description="initial CoG y"
      causality="parameter"
      variability="fixed">
      <Real unit="m" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 119 -->
    <ScalarVariable
      name="initial.yaw"
      valueReference="118"
      description="initial yaw"
      causality="parameter"
      variability="fixed">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    </ScalarVariable>
    <!-- index 120 -->
    <ScalarVariable
      name="leg[1].rotating.initial_angle"
      valueReference="119"
      description="initial joint angle (the body is placed so that the feet carry its weight)"
      causality="parameter"
      variability="fixed">
      <Real unit="rad" min="-0.5235987755982988" max="0.5235987755982988" start="0.2617993877991494"/>
    </ScalarVariable>
    <!-- index 121 -->
    <ScalarVariable
      name="leg[1].thigh.initial_angle"
      valueReference="120"
      description="initial joint angle (the body is placed so that the feet carry its weight)"
      causality="parameter"
      variability="fixed">
      <Real unit="rad" min="-0.5235987755982988" max="0.5235987755982988" start="0.0"/>
    </ScalarVariable>
    <!-- index 122 -->
    <ScalarVariable
      name="leg[1].shank.initial_angle"
      valueReference="121"
      description="initial joint angle (the body is placed so that the feet carry its weight)"
      causality="parameter"
      variability="fixed">
      <Real unit="rad" min="-1.0471975511965976" max="1.0471975511965976" start="0.0"/>
    </ScalarVariable>
    <!-- index 123 -->
    <ScalarVariable
      name="leg[2].rotating.initial_angle"
      valueReference="122"
      description="initial joint angle (the body is placed so that the feet carry its weight)"
      causality="parameter"
      variability="fixed">
      <Real unit="rad" min="-0.5235987755982988" max="0.5235987755982988" start="0.2617993877991494"/>
    </ScalarVariable>
    <!-- index 124 -->
    <ScalarVariable
      name="leg[2].thigh.initial_angle"
      valueReference="123"
      description="initial joint angle (the body is placed so that the feet carry its weight)"
      causality="parameter"
      variability="fixed">
      <Real unit="rad" min="-0.5235987755982988" max="0.5235987755982988" start="0.0"/>
    </ScalarVariable>
    <!-- index 125 -->
    <ScalarVariable
      name="leg[2].shank.initial_angle"
      valueReference="124"
      description="initial joint angle (the body is placed so that the feet carry its weight)"
      causality="parameter"
      variability="fixed">
      <Real unit="rad" min="-1.0471975511965976" max="1.0471975511965976" start="0.0"/>
    </ScalarVariable>
    <!-- index 126 -->
    <ScalarVariable
      name="leg[3].rotating.initial_angle"
      valueReference="125"
      description="initial joint angle (the body is placed so that the feet carry its weight)"
      causality="parameter"
      variability="fixed">
      <Real unit="rad" min="-0.5235987755982988" max="0.5235987755982988" start="0.0"/>
    </ScalarVariable>
    <!-- index 127 -->
    <ScalarVariable
      name="leg[3].thigh.initial_angle"
      valueReference="126"
      description="initial joint angle (the body is placed so that the feet carry its weight)"
      causality="parameter"
      variability="fixed">
      <Real unit="rad" min="-0.5235987755982988" max="0.5235987755982988" start="0.0"/>
    </ScalarVariable>
    <!-- index 128 -->
    <ScalarVariable
      name="leg[3].shank.initial_angle"
      valueReference="127"
      description="initial joint angle (the body is placed so that the feet carry its weight)"
      causality="parameter"
      variability="fixed">
      <Real unit="rad" min="-1.0471975511965976" max="1.0471975511965976" start="0.0"/>
    </ScalarVariable>
    <!-- index 129 -->
    <ScalarVariable
      name="leg[4].rotating.initial_angle"
      valueReference="128"
      description="initial joint angle (the body is placed so that the feet carry its weight)"
      causality="parameter"
      variability="fixed">
      <Real unit="rad" min="-0.5235987755982988" max="0.5235987755982988" start="0.0"/>
    </ScalarVariable>
    <!-- index 130 -->
    <ScalarVariable
      name="leg[4].thigh.initial_angle"
      valueReference="129"
      description="initial joint angle (the body is placed so that the feet carry its weight)"
      causality="parameter"
      variability="fixed">
      <Real unit="rad" min="-0.5235987755982988" max="0.5235987755982988" start="0.0"/>
    </ScalarVariable>
    <!-- index 131 -->
    <ScalarVariable
      name="leg[4].shank.initial_angle"
      valueReference="130"
      description="initial joint angle (the body is placed so that the feet carry its weight)"
      causality="parameter"
      variability="fixed">
      <Real unit="rad" min="-1.0471975511965976" max="1.0471975511965976" start="0.0"/>
    </ScalarVariable>
    <!-- index 132 -->
    <ScalarVariable
      name="leg[5].rotating.initial_angle"
      valueReference="131"
      description="initial joint angle (the body is placed so that the feet carry its weight)"
      causality="parameter"
      variability="fixed">
      <Real unit="rad" min="-0.5235987755982988" max="0.5235987755982988" start="-0.2617993877991494"/>
    </ScalarVariable>
    <!-- index 133 -->
    <ScalarVariable
      name="leg[5].thigh.initial_angle"
      valueReference="132"
      description="initial joint angle (the body is placed so that the feet carry its weight)"
      causality="parameter"
      variability="fixed">
      <Real unit="rad" min="-0.5235987755982988" max="0.5235987755982988" start="0.0"/>
    </ScalarVariable>
    <!-- index 134 -->
    <ScalarVariable
      name="leg[5].shank.initial_angle"
      valueReference="133"
      description="initial joint angle (the body is placed so that the feet carry its weight)"
      causality="parameter"
      variability="fixed">
      <Real unit="rad" min="-1.0471975511965976" max="1.0471975511965976" start="0.0"/>
    </ScalarVariable>
    <!-- index 135 -->
    <ScalarVariable
      name="leg[6].rotating.initial_angle"
      valueReference="134"
      description="initial joint angle (the body is placed so that the feet carry its weight)"
      causality="parameter"
      variability="fixed">
      <Real unit="rad" min="-0.5235987755982988" max="0.5235987755982988" start="-0.2617993877991494"/>
    </ScalarVariable>
    <!-- index 136 -->
    <ScalarVariable
      name="leg[6].thigh.initial_angle"
      valueReference="135"
      description="initial joint angle (the body is placed so that the feet carry its weight)"
      causality="parameter"
      variability="fixed">
      <Real unit="rad" min="-0.5235987755982988" max="0.5235987755982988" start="0.0"/>
    </ScalarVariable>
    <!-- index 137 -->
    <ScalarVariable
      name="leg[6].shank.initial_angle"
      valueReference="136"
      description="initial joint angle (the body is placed so that the feet carry its weight)"
      causality="parameter"
      variability="fixed">
      <Real unit="rad" min="-1.0471975511965976" max="1.0471975511965976" start="0.0"/>
    </ScalarVariable>
    <!-- index 138 -->
    <ScalarVariable
      name="actuator.rotating_load"
      valueReference="137"
      description="the ground&apos;s torque slows a rotating link that moves against it (never back-drives it); off: Eq. (1) alone"
      causality="parameter"
      variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 139 -->
    <ScalarVariable
      name="actuator.Kt"
      valueReference="138"
      description="motor torque constant for actuator.rotating_load (Table 2&apos;s K_t: 6.92)"
      causality="parameter"
      variability="fixed">
      <Real unit="N.m/A" min="0.0" max="100.0" start="6.92"/>
    </ScalarVariable>
    <!-- index 140 -->
    <ScalarVariable
      name="physics.engine"
      valueReference="139"
      description="physics engine: 1 = reduced floating-base engine (default), 2 = rapier3d multibody (the reference)"
      causality="parameter"
      variability="fixed">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 141 -->
    <ScalarVariable
      name="payload.mass"
      valueReference="140"
      description="payload carried rigidly on the body, a point mass (0: none; the controller is not told)"
      causality="parameter"
      variability="fixed">
      <Real unit="kg" min="0.0" max="50.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 142 -->
    <ScalarVariable
      name="payload.x"
      valueReference="141"
      description="payload position along the body&apos;s x axis (to the right), from the body&apos;s CoG"
      causality="parameter"
      variability="fixed">
      <Real unit="m" min="-0.3" max="0.3" start="0.0"/>
    </ScalarVariable>
    <!-- index 143 -->
    <ScalarVariable
      name="payload.y"
      valueReference="142"
      description="payload position along the body&apos;s y axis (forward), from the body&apos;s CoG"
      causality="parameter"
      variability="fixed">
      <Real unit="m" min="-0.3" max="0.3" start="0.0"/>
    </ScalarVariable>
    <!-- index 144 -->
    <ScalarVariable
      name="payload.z"
      valueReference="143"
      description="payload position along the body&apos;s z axis (up), from the body&apos;s CoG"
      causality="parameter"
      variability="fixed">
      <Real unit="m" min="-0.3" max="0.3" start="0.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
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
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="43" dependencies=""/>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies=""/>
      <Unknown index="47" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="52" dependencies=""/>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies=""/>
      <Unknown index="55" dependencies=""/>
      <Unknown index="56" dependencies=""/>
      <Unknown index="57" dependencies=""/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="60" dependencies=""/>
      <Unknown index="61" dependencies=""/>
      <Unknown index="62" dependencies=""/>
      <Unknown index="63" dependencies=""/>
      <Unknown index="64" dependencies=""/>
      <Unknown index="65" dependencies=""/>
      <Unknown index="66" dependencies=""/>
      <Unknown index="67" dependencies=""/>
      <Unknown index="68" dependencies=""/>
      <Unknown index="69" dependencies=""/>
      <Unknown index="70" dependencies=""/>
      <Unknown index="71" dependencies=""/>
      <Unknown index="72" dependencies=""/>
      <Unknown index="73" dependencies=""/>
      <Unknown index="74" dependencies=""/>
      <Unknown index="75" dependencies=""/>
      <Unknown index="76" dependencies=""/>
      <Unknown index="77" dependencies=""/>
      <Unknown index="78" dependencies=""/>
      <Unknown index="79" dependencies=""/>
      <Unknown index="80" dependencies=""/>
      <Unknown index="81" dependencies=""/>
      <Unknown index="82" dependencies=""/>
      <Unknown index="83" dependencies=""/>
      <Unknown index="84" dependencies=""/>
      <Unknown index="85" dependencies=""/>
      <Unknown index="86" dependencies=""/>
      <Unknown index="87" dependencies=""/>
      <Unknown index="88" dependencies=""/>
      <Unknown index="89" dependencies=""/>
      <Unknown index="90" dependencies=""/>
      <Unknown index="91" dependencies=""/>
      <Unknown index="92" dependencies=""/>
      <Unknown index="93" dependencies=""/>
      <Unknown index="94" dependencies=""/>
      <Unknown index="95" dependencies=""/>
      <Unknown index="96" dependencies=""/>
      <Unknown index="97" dependencies=""/>
      <Unknown index="98" dependencies=""/>
      <Unknown index="99" dependencies=""/>
      <Unknown index="100" dependencies=""/>
      <Unknown index="101" dependencies=""/>
      <Unknown index="102" dependencies=""/>
      <Unknown index="103" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="19" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="20" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="21" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="22" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="23" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="24" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="25" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="26" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="27" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="28" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="29" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="30" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="31" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="32" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="33" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="34" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="35" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="36" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="37" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="38" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="39" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="40" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="41" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="42" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="43" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="44" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="45" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="46" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="47" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="48" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="49" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="50" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="51" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="52" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="53" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="54" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="55" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="56" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="57" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="58" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="59" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="60" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="61" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="62" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="63" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="64" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="65" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="66" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="67" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="68" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="69" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="70" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="71" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="72" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="73" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="74" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="75" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="76" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="77" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="78" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="79" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="80" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="81" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="82" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="83" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="84" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="85" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="86" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="87" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="88" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="89" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="90" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="91" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="92" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="93" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="94" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="95" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="96" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="97" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="98" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="99" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="100" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="101" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="102" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="103" dependencies="104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
