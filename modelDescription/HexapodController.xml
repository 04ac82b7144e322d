<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="HexapodController"
  guid="{38e451e0-2ffc-87ed-9ec9-bc719694c8ae}"
  description="Controller of the six-legged robot: tripod gait (Sec. 3), PD joint control (Eq. 22); posture LQI (Sec. 4.1; control.mode 2, 3) and walking-directional LQI with the reference corrections of Fig. 13 (Sec. 4.2-4.3; control.mode 3)"
  author="hexapod-fmu developers"
  version="0.1.0"
  copyright="hexapod-fmu developers"
  license="Apache-2.0"
  generationTool="fmi2-export 0.1.0"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="HexapodController"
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
    <Unit name="A.s/rad">
      <BaseUnit s="1" A="1" rad="-1"/>
    </Unit>
    <Unit name="A/rad">
      <BaseUnit A="1" rad="-1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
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
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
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
      name="leg[1].rotating.angle"
      valueReference="0"
      description="encoder: joint angle"
      causality="input"
      variability="continuous">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable
      name="leg[1].thigh.angle"
      valueReference="1"
      description="encoder: joint angle"
      causality="input"
      variability="continuous">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable
      name="leg[1].shank.angle"
      valueReference="2"
      description="encoder: joint angle"
      causality="input"
      variability="continuous">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable
      name="leg[2].rotating.angle"
      valueReference="3"
      description="encoder: joint angle"
      causality="input"
      variability="continuous">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable
      name="leg[2].thigh.angle"
      valueReference="4"
      description="encoder: joint angle"
      causality="input"
      variability="continuous">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable
      name="leg[2].shank.angle"
      valueReference="5"
      description="encoder: joint angle"
      causality="input"
      variability="continuous">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable
      name="leg[3].rotating.angle"
      valueReference="6"
      description="encoder: joint angle"
      causality="input"
      variability="continuous">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable
      name="leg[3].thigh.angle"
      valueReference="7"
      description="encoder: joint angle"
      causality="input"
      variability="continuous">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable
      name="leg[3].shank.angle"
      valueReference="8"
      description="encoder: joint angle"
      causality="input"
      variability="continuous">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable
      name="leg[4].rotating.angle"
      valueReference="9"
      description="encoder: joint angle"
      causality="input"
      variability="continuous">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable
      name="leg[4].thigh.angle"
      valueReference="10"
      description="encoder: joint angle"
      causality="input"
      variability="continuous">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable
      name="leg[4].shank.angle"
      valueReference="11"
      description="encoder: joint angle"
      causality="input"
      variability="continuous">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable
      name="leg[5].rotating.angle"
      valueReference="12"
      description="encoder: joint angle"
      causality="input"
      variability="continuous">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable
      name="leg[5].thigh.angle"
      valueReference="13"
      description="encoder: joint angle"
      causality="input"
      variability="continuous">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable
      name="leg[5].shank.angle"
      valueReference="14"
      description="encoder: joint angle"
      causality="input"
      variability="continuous">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable
      name="leg[6].rotating.angle"
      valueReference="15"
      description="encoder: joint angle"
      causality="input"
      variability="continuous">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable
      name="leg[6].thigh.angle"
      valueReference="16"
      description="encoder: joint angle"
      causality="input"
      variability="continuous">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable
      name="leg[6].shank.angle"
      valueReference="17"
      description="encoder: joint angle"
      causality="input"
      variability="continuous">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable
      name="body.pitch"
      valueReference="18"
      description="posture sensor: pitch (front up positive)"
      causality="input"
      variability="continuous">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable
      name="body.roll"
      valueReference="19"
      description="posture sensor: roll (right side up positive)"
      causality="input"
      variability="continuous">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable
      name="body.height"
      valueReference="20"
      description="body-height sensor: CoG height above the starting ground level"
      causality="input"
      variability="continuous">
      <Real unit="m" min="-1.0" max="2.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable
      name="body.x"
      valueReference="21"
      description="laser range finder: CoG x"
      causality="input"
      variability="continuous">
      <Real unit="m" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable
      name="body.y"
      valueReference="22"
      description="laser range finder: CoG y (travel direction)"
      causality="input"
      variability="continuous">
      <Real unit="m" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable
      name="body.yaw"
      valueReference="23"
      description="laser range finder: yaw"
      causality="input"
      variability="continuous">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable
      name="leg[1].foot.force"
      valueReference="24"
      description="foot force sensor: normal force"
      causality="input"
      variability="continuous">
      <Real unit="N" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable
      name="leg[2].foot.force"
      valueReference="25"
      description="foot force sensor: normal force"
      causality="input"
      variability="continuous">
      <Real unit="N" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable
      name="leg[3].foot.force"
      valueReference="26"
      description="foot force sensor: normal force"
      causality="input"
      variability="continuous">
      <Real unit="N" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable
      name="leg[4].foot.force"
      valueReference="27"
      description="foot force sensor: normal force"
      causality="input"
      variability="continuous">
      <Real unit="N" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable
      name="leg[5].foot.force"
      valueReference="28"
      description="foot force sensor: normal force"
      causality="input"
      variability="continuous">
      <Real unit="N" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable
      name="leg[6].foot.force"
      valueReference="29"
      description="foot force sensor: normal force"
      causality="input"
      variability="continuous">
      <Real unit="N" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable
      name="leg[1].rotating.current"
      valueReference="30"
      description="motor current command"
      causality="output"
      variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable
      name="leg[1].rotating.angle_ref"
      valueReference="31"
      description="joint-angle reference (gait through inverse kinematics)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable
      name="leg[1].rotating.rate_estimate"
      valueReference="32"
      description="joint rate estimated from the encoder angles"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable
      name="leg[1].thigh.current"
      valueReference="33"
      description="motor current command"
      causality="output"
      variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable
      name="leg[1].thigh.angle_ref"
      valueReference="34"
      description="joint-angle reference (gait through inverse kinematics)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable
      name="leg[1].thigh.rate_estimate"
      valueReference="35"
      description="joint rate estimated from the encoder angles"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable
      name="leg[1].shank.current"
      valueReference="36"
      description="motor current command"
      causality="output"
      variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable
      name="leg[1].shank.angle_ref"
      valueReference="37"
      description="joint-angle reference (gait through inverse kinematics)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable
      name="leg[1].shank.rate_estimate"
      valueReference="38"
      description="joint rate estimated from the encoder angles"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable
      name="leg[2].rotating.current"
      valueReference="39"
      description="motor current command"
      causality="output"
      variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable
      name="leg[2].rotating.angle_ref"
      valueReference="40"
      description="joint-angle reference (gait through inverse kinematics)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable
      name="leg[2].rotating.rate_estimate"
      valueReference="41"
      description="joint rate estimated from the encoder angles"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable
      name="leg[2].thigh.current"
      valueReference="42"
      description="motor current command"
      causality="output"
      variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable
      name="leg[2].thigh.angle_ref"
      valueReference="43"
      description="joint-angle reference (gait through inverse kinematics)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable
      name="leg[2].thigh.rate_estimate"
      valueReference="44"
      description="joint rate estimated from the encoder angles"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable
      name="leg[2].shank.current"
      valueReference="45"
      description="motor current command"
      causality="output"
      variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable
      name="leg[2].shank.angle_ref"
      valueReference="46"
      description="joint-angle reference (gait through inverse kinematics)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable
      name="leg[2].shank.rate_estimate"
      valueReference="47"
      description="joint rate estimated from the encoder angles"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable
      name="leg[3].rotating.current"
      valueReference="48"
      description="motor current command"
      causality="output"
      variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable
      name="leg[3].rotating.angle_ref"
      valueReference="49"
      description="joint-angle reference (gait through inverse kinematics)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable
      name="leg[3].rotating.rate_estimate"
      valueReference="50"
      description="joint rate estimated from the encoder angles"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable
      name="leg[3].thigh.current"
      valueReference="51"
      description="motor current command"
      causality="output"
      variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable
      name="leg[3].thigh.angle_ref"
      valueReference="52"
      description="joint-angle reference (gait through inverse kinematics)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable
      name="leg[3].thigh.rate_estimate"
      valueReference="53"
      description="joint rate estimated from the encoder angles"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable
      name="leg[3].shank.current"
      valueReference="54"
      description="motor current command"
      causality="output"
      variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable
      name="leg[3].shank.angle_ref"
      valueReference="55"
      description="joint-angle reference (gait through inverse kinematics)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable
      name="leg[3].shank.rate_estimate"
      valueReference="56"
      description="joint rate estimated from the encoder angles"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable
      name="leg[4].rotating.current"
      valueReference="57"
      description="motor current command"
      causality="output"
      variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable
      name="leg[4].rotating.angle_ref"
      valueReference="58"
      description="joint-angle reference (gait through inverse kinematics)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable
      name="leg[4].rotating.rate_estimate"
      valueReference="59"
      description="joint rate estimated from the encoder angles"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable
      name="leg[4].thigh.current"
      valueReference="60"
      description="motor current command"
      causality="output"
      variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable
      name="leg[4].thigh.angle_ref"
      valueReference="61"
      description="joint-angle reference (gait through inverse kinematics)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable
      name="leg[4].thigh.rate_estimate"
      valueReference="62"
      description="joint rate estimated from the encoder angles"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable
      name="leg[4].shank.current"
      valueReference="63"
      description="motor current command"
      causality="output"
      variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable
      name="leg[4].shank.angle_ref"
      valueReference="64"
      description="joint-angle reference (gait through inverse kinematics)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable
      name="leg[4].shank.rate_estimate"
      valueReference="65"
      description="joint rate estimated from the encoder angles"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable
      name="leg[5].rotating.current"
      valueReference="66"
      description="motor current command"
      causality="output"
      variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable
      name="leg[5].rotating.angle_ref"
      valueReference="67"
      description="joint-angle reference (gait through inverse kinematics)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable
      name="leg[5].rotating.rate_estimate"
      valueReference="68"
      description="joint rate estimated from the encoder angles"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable
      name="leg[5].thigh.current"
      valueReference="69"
      description="motor current command"
      causality="output"
      variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable
      name="leg[5].thigh.angle_ref"
      valueReference="70"
      description="joint-angle reference (gait through inverse kinematics)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable
      name="leg[5].thigh.rate_estimate"
      valueReference="71"
      description="joint rate estimated from the encoder angles"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable
      name="leg[5].shank.current"
      valueReference="72"
      description="motor current command"
      causality="output"
      variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable
      name="leg[5].shank.angle_ref"
      valueReference="73"
      description="joint-angle reference (gait through inverse kinematics)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable
      name="leg[5].shank.rate_estimate"
      valueReference="74"
      description="joint rate estimated from the encoder angles"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable
      name="leg[6].rotating.current"
      valueReference="75"
      description="motor current command"
      causality="output"
      variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable
      name="leg[6].rotating.angle_ref"
      valueReference="76"
      description="joint-angle reference (gait through inverse kinematics)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable
      name="leg[6].rotating.rate_estimate"
      valueReference="77"
      description="joint rate estimated from the encoder angles"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable
      name="leg[6].thigh.current"
      valueReference="78"
      description="motor current command"
      causality="output"
      variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable
      name="leg[6].thigh.angle_ref"
      valueReference="79"
      description="joint-angle reference (gait through inverse kinematics)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable
      name="leg[6].thigh.rate_estimate"
      valueReference="80"
      description="joint rate estimated from the encoder angles"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable
      name="leg[6].shank.current"
      valueReference="81"
      description="motor current command"
      causality="output"
      variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable
      name="leg[6].shank.angle_ref"
      valueReference="82"
      description="joint-angle reference (gait through inverse kinematics)"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable
      name="leg[6].shank.rate_estimate"
      valueReference="83"
      description="joint rate estimated from the encoder angles"
      causality="output"
      variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable
      name="ref.x"
      valueReference="84"
      description="body x reference"
      causality="output"
      variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable
      name="ref.y"
      valueReference="85"
      description="body y reference"
      causality="output"
      variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable
      name="ref.yaw"
      valueReference="86"
      description="yaw reference"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable
      name="ref.height"
      valueReference="87"
      description="body-height reference"
      causality="output"
      variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable
      name="ref.pitch"
      valueReference="88"
      description="pitch reference"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable
      name="ref.roll"
      valueReference="89"
      description="roll reference"
      causality="output"
      variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable
      name="gait.phase"
      valueReference="90"
      description="phase within the walking cycle, 0..1"
      causality="output"
      variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable
      name="gait.support_set"
      valueReference="91"
      description="support set: 1 = legs I, IV, V; 2 = legs II, III, VI"
      causality="output"
      variability="discrete">
      <Integer/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable
      name="leg[1].swinging"
      valueReference="92"
      description="the leg is in its swing phase"
      causality="output"
      variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable
      name="leg[1].rotating.fb_torque"
      valueReference="93"
      description="FB torque tau_i1 of the walking-directional control (Fig. 17); 0 in modes 1, 2"
      causality="output"
      variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable
      name="leg[1].thigh.fb_current"
      valueReference="94"
      description="thigh FB current i_ai2 of the posture control (Fig. 18); 0 in mode 1"
      causality="output"
      variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable
      name="leg[1].fb_force_xy"
      valueReference="95"
      description="FB force F_ixy of the walking-directional control (Fig. 19); 0 in modes 1, 2"
      causality="output"
      variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable
      name="leg[2].swinging"
      valueReference="96"
      description="the leg is in its swing phase"
      causality="output"
      variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable
      name="leg[2].rotating.fb_torque"
      valueReference="97"
      description="FB torque tau_i1 of the walking-directional control (Fig. 17); 0 in modes 1, 2"
      causality="output"
      variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable
      name="leg[2].thigh.fb_current"
      valueReference="98"
      description="thigh FB current i_ai2 of the posture control (Fig. 18); 0 in mode 1"
      causality="output"
      variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable
      name="leg[2].fb_force_xy"
      valueReference="99"
      description="FB force F_ixy of the walking-directional control (Fig. 19); 0 in modes 1, 2"
      causality="output"
      variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable
      name="leg[3].swinging"
      valueReference="100"
      description="the leg is in its swing phase"
      causality="output"
      variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable
      name="leg[3].rotating.fb_torque"
      valueReference="101"
      description="FB torque tau_i1 of the walking-directional control (Fig. 17); 0 in modes 1, 2"
      causality="output"
      variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable
      name="leg[3].thigh.fb_current"
      valueReference="102"
      description="thigh FB current i_ai2 of the posture control (Fig. 18); 0 in mode 1"
      causality="output"
      variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 104 -->
    <ScalarVariable
      name="leg[3].fb_force_xy"
      valueReference="103"
      description="FB force F_ixy of the walking-directional control (Fig. 19); 0 in modes 1, 2"
      causality="output"
      variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 105 -->
    <ScalarVariable
      name="leg[4].swinging"
      valueReference="104"
      description="the leg is in its swing phase"
      causality="output"
      variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 106 -->
    <ScalarVariable
      name="leg[4].rotating.fb_torque"
      valueReference="105"
      description="FB torque tau_i1 of the walking-directional control (Fig. 17); 0 in modes 1, 2"
      causality="output"
      variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 107 -->
    <ScalarVariable
      name="leg[4].thigh.fb_current"
      valueReference="106"
      description="thigh FB current i_ai2 of the posture control (Fig. 18); 0 in mode 1"
      causality="output"
      variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 108 -->
    <ScalarVariable
      name="leg[4].fb_force_xy"
      valueReference="107"
      description="FB force F_ixy of the walking-directional control (Fig. 19); 0 in modes 1, 2"
      causality="output"
      variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 109 -->
    <ScalarVariable
      name="leg[5].swinging"
      valueReference="108"
      description="the leg is in its swing phase"
      causality="output"
      variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 110 -->
    <ScalarVariable
      name="leg[5].rotating.fb_torque"
      valueReference="109"
      description="FB torque tau_i1 of the walking-directional control (Fig. 17); 0 in modes 1, 2"
      causality="output"
      variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 111 -->
    <ScalarVariable
      name="leg[5].thigh.fb_current"
      valueReference="110"
      description="thigh FB current i_ai2 of the posture control (Fig. 18); 0 in mode 1"
      causality="output"
      variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 112 -->
    <ScalarVariable
      name="leg[5].fb_force_xy"
      valueReference="111"
      description="FB force F_ixy of the walking-directional control (Fig. 19); 0 in modes 1, 2"
      causality="output"
      variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 113 -->
    <ScalarVariable
      name="leg[6].swinging"
      valueReference="112"
      description="the leg is in its swing phase"
      causality="output"
      variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 114 -->
    <ScalarVariable
      name="leg[6].rotating.fb_torque"
      valueReference="113"
      description="FB torque tau_i1 of the walking-directional control (Fig. 17); 0 in modes 1, 2"
      causality="output"
      variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 115 -->
    <ScalarVariable
      name="leg[6].thigh.fb_current"
      valueReference="114"
      description="thigh FB current i_ai2 of the posture control (Fig. 18); 0 in mode 1"
      causality="output"
      variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 116 -->
    <ScalarVariable
      name="leg[6].fb_force_xy"
      valueReference="115"
      description="FB force F_ixy of the walking-directional control (Fig. 19); 0 in modes 1, 2"
      causality="output"
      variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 117 -->
    <ScalarVariable
      name="control.period"
      valueReference="116"
      description="sample period (10 ms fits the CAN layout into 26 % of 1 Mbit/s; docs/decisions.md)"
      causality="parameter"
      variability="fixed">
      <Real unit="s" min="0.0" max="1.0" start="0.01"/>
    </ScalarVariable>
    <!-- index 118 -->
    <ScalarVariable
      name="control.mode"
      valueReference="117"
      description="1 = gait + PD only; 2 = gait + PD + posture control; 3 = 6-DoF control (posture + walking-directional)"
      causality="parameter"
      variability="fixed">
      <Integer min="1" max="3" start="1"/>
    </ScalarVariable>
    <!-- index 119 -->
    <ScalarVariable
      name="control.rate_filter"
      valueReference="118"
      description="time constant of the low-pass filter on the joint-rate estimate"
      causality="parameter"
      variability="fixed">
      <Real unit="s" min="0.0" max="10.0" start="0.02"/>
    </ScalarVariable>
    <!-- index 120 -->
    <ScalarVariable
      name="control.current_limit"
      valueReference="119"
      description="motor-driver current limit"
      causality="parameter"
      variability="fixed">
      <Real unit="A" min="0.0" max="100.0" start="10.0"/>
    </ScalarVariable>
    <!-- index 121 -->
    <ScalarVariable
      name="gait.period"
      valueReference="120"
      description="walking cycle period T"
      causality="parameter"
      variability="fixed">
      <Real unit="s" min="0.0" max="600.0" start="10.0"/>
    </ScalarVariable>
    <!-- index 122 -->
    <ScalarVariable
      name="gait.stride"
      valueReference="121"
      description="body travel per walking cycle (the paper&apos;s &apos;10 cm per step&apos;; docs/decisions.md)"
      causality="parameter"
      variability="fixed">
      <Real unit="m" min="0.0" max="1.0" start="0.1"/>
    </ScalarVariable>
    <!-- index 123 -->
    <ScalarVariable
      name="gait.swing_height"
      valueReference="122"
      description="height the sole rises in swing"
      causality="parameter"
      variability="fixed">
      <Real unit="m" min="0.0" max="0.3" start="0.055"/>
    </ScalarVariable>
    <!-- index 124 -->
    <ScalarVariable
      name="gait.switch_time"
      valueReference="123"
      description="support-switching interval with all six feet down"
      causality="parameter"
      variability="fixed">
      <Real unit="s" min="0.0" max="300.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 125 -->
    <ScalarVariable
      name="gait.start_time"
      valueReference="124"
      description="time walking starts"
      causality="parameter"
      variability="fixed">
      <Real unit="s" min="0.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 126 -->
    <ScalarVariable
      name="gait.neutral_front_angle"
      valueReference="125"
      description="neutral rotating angle of the front legs (rear: its negative)"
      causality="parameter"
      variability="fixed">
      <Real unit="rad" min="-1.5707963267948966" max="1.5707963267948966" start="0.2617993877991494"/>
    </ScalarVariable>
    <!-- index 127 -->
    <ScalarVariable
      name="gait.cycles"
      valueReference="126"
      description="number of walking cycles (0: stand still)"
      causality="parameter"
      variability="fixed">
      <Integer min="0" max="1000000" start="4"/>
    </ScalarVariable>
    <!-- index 128 -->
    <ScalarVariable
      name="gait.swing_rise"
      valueReference="127"
      description="fraction of the swing in which the sole rises"
      causality="parameter"
      variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="0.35"/>
    </ScalarVariable>
    <!-- index 129 -->
    <ScalarVariable
      name="gait.swing_descent"
      valueReference="128"
      description="fraction of the swing in which the sole comes down (at its end)"
      causality="parameter"
      variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="0.15"/>
    </ScalarVariable>
    <!-- index 130 -->
    <ScalarVariable
      name="gait.swing_travel_start"
      valueReference="129"
      description="fraction of the swing at which the sole starts to move forward"
      causality="parameter"
      variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="0.2"/>
    </ScalarVariable>
    <!-- index 131 -->
    <ScalarVariable
      name="gait.swing_travel_end"
      valueReference="130"
      description="fraction of the swing at which the sole stops moving forward (docs/decisions.md, Swing profile)"
      causality="parameter"
      variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="0.95"/>
    </ScalarVariable>
    <!-- index 132 -->
    <ScalarVariable
      name="gait.first_swing"
      valueReference="131"
      description="support set that swings first: 1 = legs I, IV, V; 2 = legs II, III, VI (Fig. 5)"
      causality="parameter"
      variability="fixed">
      <Integer min="1" max="2" start="2"/>
    </ScalarVariable>
    <!-- index 133 -->
    <ScalarVariable
      name="gait.height_offset"
      valueReference="132"
      description="body-height reference minus the nominal height l_is + l_3 + l_4"
      causality="parameter"
      variability="fixed">
      <Real unit="m" min="-0.3" max="0.3" start="0.0"/>
    </ScalarVariable>
    <!-- index 134 -->
    <ScalarVariable
      name="terrain.bump.enabled"
      valueReference="133"
      description="the robot&apos;s map has a bump (set as on the plant)"
      causality="parameter"
      variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 135 -->
    <ScalarVariable
      name="terrain.bump.start_y"
      valueReference="134"
      description="y of the bump&apos;s leading edge (as on the plant)"
      causality="parameter"
      variability="fixed">
      <Real unit="m" min="-100.0" max="100.0" start="0.425"/>
    </ScalarVariable>
    <!-- index 136 -->
    <ScalarVariable
      name="terrain.bump.length"
      valueReference="135"
      description="bump extent along y (as on the plant)"
      causality="parameter"
      variability="fixed">
      <Real unit="m" min="0.0" max="100.0" start="0.7"/>
    </ScalarVariable>
    <!-- index 137 -->
    <ScalarVariable
      name="gait.bump_height_offset"
      valueReference="136"
      description="added to the height reference while the CoG is over the bump (Sec. 5.2: 0.04)"
      causality="parameter"
      variability="fixed">
      <Real unit="m" min="-0.3" max="0.3" start="0.04"/>
    </ScalarVariable>
    <!-- index 138 -->
    <ScalarVariable
      name="gait.touchdown_force"
      valueReference="137"
      description="foot force above which a swing leg stops moving down"
      causality="parameter"
      variability="fixed">
      <Real unit="N" min="0.0" max="1000.0" start="20.0"/>
    </ScalarVariable>
    <!-- index 139 -->
    <ScalarVariable
      name="geometry.l1"
      valueReference="138"
      description="rotating-link length l_1 (blank in Table 1)"
      causality="parameter"
      variability="fixed">
      <Real unit="m" min="0.0" max="1.0" start="0.082"/>
    </ScalarVariable>
    <!-- index 140 -->
    <ScalarVariable
      name="geometry.lis"
      valueReference="139"
      description="knee offset l_is (blank in Table 1)"
      causality="parameter"
      variability="fixed">
      <Real unit="m" min="0.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 141 -->
    <ScalarVariable
      name="pd.kp[1]"
      valueReference="140"
      description="proportional gain K_p1 (joint 1: 1 rotating link, 2 thigh, 3 shank; Table 2)"
      causality="parameter"
      variability="fixed">
      <Real unit="A/rad" min="0.0" max="10000.0" start="26.7"/>
    </ScalarVariable>
    <!-- index 142 -->
    <ScalarVariable
      name="pd.kp[2]"
      valueReference="141"
      description="proportional gain K_p2 (joint 2: 1 rotating link, 2 thigh, 3 shank; Table 2)"
      causality="parameter"
      variability="fixed">
      <Real unit="A/rad" min="0.0" max="10000.0" start="33.3"/>
    </ScalarVariable>
    <!-- index 143 -->
    <ScalarVariable
      name="pd.kp[3]"
      valueReference="142"
      description="proportional gain K_p3 (joint 3: 1 rotating link, 2 thigh, 3 shank; Table 2)"
      causality="parameter"
      variability="fixed">
      <Real unit="A/rad" min="0.0" max="10000.0" start="42.5"/>
    </ScalarVariable>
    <!-- index 144 -->
    <ScalarVariable
      name="pd.kv[1]"
      valueReference="143"
      description="velocity gain K_v1 (joint 1: 1 rotating link, 2 thigh, 3 shank; Table 2)"
      causality="parameter"
      variability="fixed">
      <Real unit="A.s/rad" min="0.0" max="1000.0" start="0.267"/>
    </ScalarVariable>
    <!-- index 145 -->
    <ScalarVariable
      name="pd.kv[2]"
      valueReference="144"
      description="velocity gain K_v2 (joint 2: 1 rotating link, 2 thigh, 3 shank; Table 2)"
      causality="parameter"
      variability="fixed">
      <Real unit="A.s/rad" min="0.0" max="1000.0" start="0.333"/>
    </ScalarVariable>
    <!-- index 146 -->
    <ScalarVariable
      name="pd.kv[3]"
      valueReference="145"
      description="velocity gain K_v3 (joint 3: 1 rotating link, 2 thigh, 3 shank; Table 2)"
      causality="parameter"
      variability="fixed">
      <Real unit="A.s/rad" min="0.0" max="1000.0" start="0.425"/>
    </ScalarVariable>
    <!-- index 147 -->
    <ScalarVariable
      name="pd.case_a_scale"
      valueReference="146"
      description="factor on K_p1, K_v1 of legs II, IV, VI (Case A: 0.5)"
      causality="parameter"
      variability="fixed">
      <Real unit="1" min="0.0" max="10.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 148 -->
    <ScalarVariable
      name="posture.Ke"
      valueReference="147"
      description="imaginary spring K_e of Eq. (3) (Table 2)"
      causality="parameter"
      variability="fixed">
      <Real unit="N/m" min="0.0" max="1000000000.0" start="1000.0"/>
    </ScalarVariable>
    <!-- index 149 -->
    <ScalarVariable
      name="posture.Ce"
      valueReference="148"
      description="imaginary damper C_e of Eq. (3) (Table 2)"
      causality="parameter"
      variability="fixed">
      <Real unit="N.s/m" min="0.0" max="1000000000.0" start="100.0"/>
    </ScalarVariable>
    <!-- index 150 -->
    <ScalarVariable
      name="posture.J"
      valueReference="149"
      description="thigh drive inertia J of Eq. (5) (Table 2)"
      causality="parameter"
      variability="fixed">
      <Real unit="kg.m2" min="0.0" max="100.0" start="8.34"/>
    </ScalarVariable>
    <!-- index 151 -->
    <ScalarVariable
      name="posture.c"
      valueReference="150"
      description="thigh drive damping c of Eq. (5) (Table 2)"
      causality="parameter"
      variability="fixed">
      <Real unit="N.m.s/rad" min="0.0" max="10000.0" start="66.2"/>
    </ScalarVariable>
    <!-- index 152 -->
    <ScalarVariable
      name="posture.Kt"
      valueReference="151"
      description="torque constant K_t of Eq. (5) (Table 2: 6.92; Sec. 5 also uses 1)"
      causality="parameter"
      variability="fixed">
      <Real unit="N.m/A" min="0.0" max="100.0" start="6.92"/>
    </ScalarVariable>
    <!-- index 153 -->
    <ScalarVariable
      name="posture.q"
      valueReference="152"
      description="posture LQI weight on the integrated errors, Eq. (14) (Table 2: 1e3)"
      causality="parameter"
      variability="fixed">
      <Real unit="1" min="0.0" max="1000000000000.0" start="1000.0"/>
    </ScalarVariable>
    <!-- index 154 -->
    <ScalarVariable
      name="posture.r"
      valueReference="153"
      description="posture LQI weight on the inputs, Eq. (14) (Table 2: 1)"
      causality="parameter"
      variability="fixed">
      <Real unit="1" min="0.0" max="1000000000000.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 155 -->
    <ScalarVariable
      name="walking.q"
      valueReference="154"
      description="walking LQI weight on the integrated errors, Eq. (14) (Table 2: 1e2)"
      causality="parameter"
      variability="fixed">
      <Real unit="1" min="0.0" max="1000000000000.0" start="100.0"/>
    </ScalarVariable>
    <!-- index 156 -->
    <ScalarVariable
      name="walking.r"
      valueReference="155"
      description="walking LQI weight on the inputs, Eq. (14) (Table 2: 1)"
      causality="parameter"
      variability="fixed">
      <Real unit="1" min="0.0" max="1000000000000.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 157 -->
    <ScalarVariable
      name="correction.Kc1"
      valueReference="156"
      description="reference-correction gain K_c1 of Fig. 13 (Table 2)"
      causality="parameter"
      variability="fixed">
      <Real unit="1" min="0.0" max="1000.0" start="0.035"/>
    </ScalarVariable>
    <!-- index 158 -->
    <ScalarVariable
      name="correction.Kc3"
      valueReference="157"
      description="reference-correction gain K_c3 of Fig. 13 (Table 2)"
      causality="parameter"
      variability="fixed">
      <Real unit="1" min="0.0" max="1000.0" start="0.035"/>
    </ScalarVariable>
    <!-- index 159 -->
    <ScalarVariable
      name="pd.feedforward"
      valueReference="158"
      description="gain on the feedforward (theta_r&apos;&apos; + a theta_r&apos;)/b of Eq. (1)&apos;s inverse added to Eq. (22) (not in the paper; 0 = off)"
      causality="parameter"
      variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 160 -->
    <ScalarVariable
      name="gait.landing_preload"
      valueReference="159"
      description="soles aim this far below the ground at the end of their descent and in support (not in the paper; 0 = off)"
      causality="parameter"
      variability="fixed">
      <Real unit="m" min="0.0" max="0.02" start="0.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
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
      <Unknown index="104" dependencies=""/>
      <Unknown index="105" dependencies=""/>
      <Unknown index="106" dependencies=""/>
      <Unknown index="107" dependencies=""/>
      <Unknown index="108" dependencies=""/>
      <Unknown index="109" dependencies=""/>
      <Unknown index="110" dependencies=""/>
      <Unknown index="111" dependencies=""/>
      <Unknown index="112" dependencies=""/>
      <Unknown index="113" dependencies=""/>
      <Unknown index="114" dependencies=""/>
      <Unknown index="115" dependencies=""/>
      <Unknown index="116" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="31" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="32" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="33" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="34" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="35" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="36" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="37" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="38" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="39" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="40" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="41" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="42" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="43" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="44" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="45" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="46" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="47" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="48" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="49" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="50" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="51" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="52" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="53" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="54" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="55" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="56" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="57" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="58" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="59" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="60" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="61" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="62" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="63" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="64" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="65" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="66" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="67" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="68" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="69" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="70" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="71" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="72" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="73" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="74" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="75" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="76" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="77" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="78" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="79" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="80" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="81" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="82" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="83" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="84" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="85" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="86" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="87" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="88" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="89" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="90" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="91" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="92" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="93" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="94" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="95" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="96" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="97" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="98" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="99" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="100" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="101" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="102" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="103" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="104" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="105" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="106" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="107" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="108" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="109" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="110" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="111" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="112" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="113" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="114" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="115" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
      <Unknown index="116" dependencies="117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
