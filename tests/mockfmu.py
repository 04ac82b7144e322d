"""Build tiny FMI 2.0 Co-Simulation FMUs from C for testing the master without the Rust FMUs.

:func:`build_mock_fmu` writes C source for a model with the given Real/Integer/Boolean variables
and a step snippet, compiles it with the system C compiler against fmpy's FMI 2.0 headers and
zips it into an ``.fmu``. The mock checks the calls the way a careful FMU does (state machine,
communication point, step size, value references, causality, NaN) and logs every error through
the logger callback with a ``"%s"`` format, so fmpy's variadic-logger proxy is exercised too.

In the step snippet, ``${name}`` stands for the variable ``name`` and ``h`` for the step (s);
e.g. ``"${x} += h * ${u};"``.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import uuid
import zipfile
from dataclasses import dataclass
from pathlib import Path
from xml.sax.saxutils import escape

import fmpy


@dataclass
class Var:
    name: str
    causality: str  # parameter | input | output
    type: str = "Real"  # Real | Integer | Boolean
    start: float | int | bool = 0.0
    variability: str | None = None  # default: tunable for parameters, continuous/discrete else


_C_TEMPLATE = r"""
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"

#define NR %(nr)d
#define NI %(ni)d
#define NB %(nb)d
#define GUID "%(guid)s"

static const double R0[NR + 1] = {%(r0)s};
static const int I0[NI + 1] = {%(i0)s};
static const int B0[NB + 1] = {%(b0)s};
/* 0 parameter, 1 input, 2 output */
static const int CR[NR + 1] = {%(cr)s};
static const int CI[NI + 1] = {%(ci)s};
static const int CB[NB + 1] = {%(cb)s};

enum { INSTANTIATED, INIT, STEP, TERMINATED };

typedef struct {
    double r[NR + 1];
    int i[NI + 1];
    int b[NB + 1];
    double time, stop;
    int has_stop, state;
    fmi2CallbackFunctions cb;
    char name[256];
} M;

static void msg(M *m, fmi2Status s, const char *cat, const char *fmt, ...) {
    char buf[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    if (m->cb.logger) m->cb.logger(m->cb.componentEnvironment, m->name, s, cat, "%%s", buf);
}

static fmi2Status err(M *m, const char *fmt, const char *what) {
    msg(m, fmi2Error, "logStatusError", fmt, what);
    return fmi2Error;
}

static void reset(M *m) {
    memcpy(m->r, R0, sizeof m->r);
    memcpy(m->i, I0, sizeof m->i);
    memcpy(m->b, B0, sizeof m->b);
    m->time = 0; m->stop = 0; m->has_stop = 0; m->state = INSTANTIATED;
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String res,
                              const fmi2CallbackFunctions *cb, fmi2Boolean vis, fmi2Boolean log) {
    M *m = calloc(1, sizeof(M));
    m->cb = *cb;
    snprintf(m->name, sizeof m->name, "%%s", name ? name : "?");
    if (!guid || strcmp(guid, GUID) != 0) {
        msg(m, fmi2Error, "logStatusError", "fmi2Instantiate: wrong GUID '%%s'", guid ? guid : "");
        free(m);
        return NULL;
    }
    reset(m);
    return m;
}

void fmi2FreeInstance(fmi2Component c) { free(c); }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[]) {
    for (size_t k = 0; k < n; k++)
        if (strcmp(cats[k], "logEvents") && strcmp(cats[k], "logStatusError") && strcmp(cats[k], "logAll"))
            return err(c, "fmi2SetDebugLogging: unknown log category '%%s'", cats[k]);
    return fmi2OK;
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDef, fmi2Real tol, fmi2Real t0,
                               fmi2Boolean stopDef, fmi2Real stop) {
    M *m = c;
    if (m->state != INSTANTIATED) return err(m, "%%s: wrong state", "fmi2SetupExperiment");
    m->time = t0; m->has_stop = stopDef; m->stop = stop;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    M *m = c;
    if (m->state != INSTANTIATED) return err(m, "%%s: wrong state", "fmi2EnterInitializationMode");
    m->state = INIT; return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    M *m = c;
    if (m->state != INIT) return err(m, "%%s: wrong state", "fmi2ExitInitializationMode");
    m->state = STEP; return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component c) { ((M *)c)->state = TERMINATED; return fmi2OK; }
fmi2Status fmi2Reset(fmi2Component c) { reset(c); return fmi2OK; }

#define GETTER(NAME, T, ARR, N) \
fmi2Status NAME(fmi2Component c, const fmi2ValueReference vr[], size_t n, T v[]) { \
    M *m = c; \
    for (size_t k = 0; k < n; k++) { \
        if (vr[k] >= N) return err(m, "%%s: unknown value reference", #NAME); \
        v[k] = m->ARR[vr[k]]; \
    } \
    return fmi2OK; \
}
GETTER(fmi2GetReal, fmi2Real, r, NR)
GETTER(fmi2GetInteger, fmi2Integer, i, NI)
GETTER(fmi2GetBoolean, fmi2Boolean, b, NB)

#define SETTER(NAME, T, ARR, N, CAUS, NANCHECK) \
fmi2Status NAME(fmi2Component c, const fmi2ValueReference vr[], size_t n, const T v[]) { \
    M *m = c; \
    for (size_t k = 0; k < n; k++) { \
        if (vr[k] >= N) return err(m, "%%s: unknown value reference", #NAME); \
        if (CAUS[vr[k]] == 2) return err(m, "%%s: variable is an output", #NAME); \
        if (CAUS[vr[k]] == 0 && m->state == STEP) return err(m, "%%s: parameter set after init", #NAME); \
        if (NANCHECK) return err(m, "%%s: value is not finite", #NAME); \
        m->ARR[vr[k]] = v[k]; \
    } \
    return fmi2OK; \
}
SETTER(fmi2SetReal, fmi2Real, r, NR, CR, !isfinite(v[k]))
SETTER(fmi2SetInteger, fmi2Integer, i, NI, CI, 0)
SETTER(fmi2SetBoolean, fmi2Boolean, b, NB, CB, 0)

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
    return n ? err(c, "%%s: no strings", "fmi2GetString") : fmi2OK;
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
    return n ? err(c, "%%s: no strings", "fmi2SetString") : fmi2OK;
}

#define UNSUPPORTED(NAME, ...) fmi2Status NAME(fmi2Component c, __VA_ARGS__) { return err(c, "%%s: not supported", #NAME); }
UNSUPPORTED(fmi2GetFMUstate, fmi2FMUstate *s)
UNSUPPORTED(fmi2SetFMUstate, fmi2FMUstate s)
UNSUPPORTED(fmi2FreeFMUstate, fmi2FMUstate *s)
UNSUPPORTED(fmi2SerializedFMUstateSize, fmi2FMUstate s, size_t *n)
UNSUPPORTED(fmi2SerializeFMUstate, fmi2FMUstate s, fmi2Byte b[], size_t n)
UNSUPPORTED(fmi2DeSerializeFMUstate, const fmi2Byte b[], size_t n, fmi2FMUstate *s)
UNSUPPORTED(fmi2GetDirectionalDerivative, const fmi2ValueReference a[], size_t na,
            const fmi2ValueReference b[], size_t nb, const fmi2Real dv[], fmi2Real r[])
UNSUPPORTED(fmi2SetRealInputDerivatives, const fmi2ValueReference vr[], size_t n,
            const fmi2Integer o[], const fmi2Real v[])
UNSUPPORTED(fmi2GetRealOutputDerivatives, const fmi2ValueReference vr[], size_t n,
            const fmi2Integer o[], fmi2Real v[])
fmi2Status fmi2CancelStep(fmi2Component c) { return err(c, "%%s: not supported", "fmi2CancelStep"); }
UNSUPPORTED(fmi2GetStatus, const fmi2StatusKind s, fmi2Status *v)
UNSUPPORTED(fmi2GetRealStatus, const fmi2StatusKind s, fmi2Real *v)
UNSUPPORTED(fmi2GetIntegerStatus, const fmi2StatusKind s, fmi2Integer *v)
UNSUPPORTED(fmi2GetBooleanStatus, const fmi2StatusKind s, fmi2Boolean *v)
UNSUPPORTED(fmi2GetStringStatus, const fmi2StatusKind s, fmi2String *v)

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noSet) {
    M *m = c;
    if (m->state != STEP) return err(m, "%%s: not initialised", "fmi2DoStep");
    if (fabs(t - m->time) > 1e-9 * fmax(1.0, fabs(m->time)))
        return err(m, "%%s: currentCommunicationPoint is not the end of the previous step", "fmi2DoStep");
    if (!(h > 0)) return err(m, "%%s: step size must be positive", "fmi2DoStep");
    if (m->has_stop && t + h > m->stop + 1e-9 * fmax(1.0, fabs(m->stop)))
        return err(m, "%%s: step passes the stop time", "fmi2DoStep");
    %(step)s
    m->time = t + h;
    return fmi2OK;
}
"""


def _c_list(values) -> str:
    return ", ".join(repr(float(v)) if isinstance(v, float) else str(int(v)) for v in values) or "0"


def build_mock_fmu(path: Path, model_name: str, variables: list[Var], step_code: str = "") -> Path:
    """Compile and zip a mock FMU to ``path``; returns ``path``."""
    path = Path(path)
    guid = "{" + str(uuid.uuid4()) + "}"
    by_type = {t: [v for v in variables if v.type == t] for t in ("Real", "Integer", "Boolean")}
    vr = {}
    for t, vs in by_type.items():
        for k, v in enumerate(vs):
            vr[v.name] = (t, k)
    caus = {"parameter": 0, "input": 1, "output": 2}
    array = {"Real": "r", "Integer": "i", "Boolean": "b"}

    def subst(match):
        t, k = vr[match.group(1)]
        return f"m->{array[t]}[{k}]"

    step = re.sub(r"\$\{([^}]+)\}", subst, step_code)
    source = _C_TEMPLATE % dict(
        nr=len(by_type["Real"]),
        ni=len(by_type["Integer"]),
        nb=len(by_type["Boolean"]),
        guid=guid,
        r0=_c_list([float(v.start) for v in by_type["Real"]]),
        i0=_c_list([int(v.start) for v in by_type["Integer"]]),
        b0=_c_list([int(bool(v.start)) for v in by_type["Boolean"]]),
        cr=_c_list([caus[v.causality] for v in by_type["Real"]]),
        ci=_c_list([caus[v.causality] for v in by_type["Integer"]]),
        cb=_c_list([caus[v.causality] for v in by_type["Boolean"]]),
        step=step,
    )
    # stdarg must come before its first use
    source = source.replace('#include "fmi2Functions.h"', '#include <stdarg.h>\n#include "fmi2Functions.h"')

    work = path.parent / f"{path.stem}.build"
    shutil.rmtree(work, ignore_errors=True)
    (work / "binaries" / "linux64").mkdir(parents=True)
    (work / "model.c").write_text(source)
    headers = Path(fmpy.__file__).parent / "c-code"
    lib = work / "binaries" / "linux64" / f"{model_name}.so"
    cmd = ["cc", "-shared", "-fPIC", "-O1", "-I", str(headers), "-o", str(lib), str(work / "model.c"), "-lm"]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"compiling the mock FMU failed:\n{done.stderr}")

    rows = []
    outputs = []
    for index, v in enumerate(variables, start=1):
        t, k = vr[v.name]
        variability = v.variability or (
            "tunable" if v.causality == "parameter" else "continuous" if t == "Real" else "discrete"
        )
        start = str(v.start).lower() if t == "Boolean" else repr(v.start) if t == "Real" else str(int(v.start))
        initial = ' initial="exact"' if v.causality == "output" else ""
        rows.append(
            f'    <ScalarVariable name="{escape(v.name)}" valueReference="{k}" causality="{v.causality}" '
            f'variability="{variability}"{initial}><{t} start="{start}"/></ScalarVariable>'
        )
        if v.causality == "output":
            outputs.append(f'      <Unknown index="{index}"/>')
    xml = f"""<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="{model_name}" guid="{guid}" generationTool="mockfmu" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="{model_name}" canHandleVariableCommunicationStepSize="true"/>
  <LogCategories>
    <Category name="logEvents"/>
    <Category name="logStatusError"/>
    <Category name="logAll"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.01"/>
  <ModelVariables>
{chr(10).join(rows)}
  </ModelVariables>
  <ModelStructure>
    <Outputs>
{chr(10).join(outputs)}
    </Outputs>
  </ModelStructure>
</fmiModelDescription>
"""
    (work / "modelDescription.xml").write_text(xml)
    with zipfile.ZipFile(path, "w") as z:
        z.write(work / "modelDescription.xml", "modelDescription.xml")
        z.write(work / "binaries" / "linux64" / f"{model_name}.so", f"binaries/linux64/{model_name}.so")
    shutil.rmtree(work, ignore_errors=True)
    return path


LEGS = range(1, 7)
JOINTS = ("rotating", "thigh", "shank")
#: gain of the mock controller: current = -MOCK_GAIN * angle (A/rad)
MOCK_GAIN = 2.0


def build_hexapod_mocks(folder: Path) -> dict[str, Path]:
    """Mock ``plant`` and ``controller`` FMUs carrying the names of the hexapod connection table.

    Plant: ``leg[i].<j>.angle`` integrates ``leg[i].<j>.current`` (angle' = current, rad/s per
    A), starting at ``0.01 * (3*(i-1) + joint index + 1)`` rad; ``body.y`` advances at 0.01 m/s;
    ``body.roll`` turns at ``mock.tilt_rate`` rad/s (default 0); ``body.x`` becomes NaN from the
    step that starts at ``mock.nan_time`` s on (default never); the other outputs stay at their
    start values. It refuses a step that is not a multiple of ``physics.step``. Controller: ``leg[i].<j>.current`` = -MOCK_GAIN * the angle input of the
    step (computed in doStep), ``gait.support_set`` (Integer) alternates each step.
    """
    folder = Path(folder)
    plant: list[Var] = [
        Var("physics.step", "parameter", start=0.001, variability="fixed"),
        Var("contact.friction", "parameter", start=0.5),
        Var("terrain.bump.enabled", "parameter", "Boolean", False, variability="fixed"),
        Var("mock.tilt_rate", "parameter", start=0.0, variability="fixed"),
        Var("mock.nan_time", "parameter", start=1e300, variability="fixed"),
    ]
    step = [
        "{ double n = h / ${physics.step};",
        "  if (fabs(n - round(n)) > 1e-6 * fmax(1.0, n))",
        '    return err(m, "%s: the step is not a multiple of physics.step", "fmi2DoStep"); }',
        "${body.roll} += h * ${mock.tilt_rate};",
        "if (t >= ${mock.nan_time}) ${body.x} = NAN;",
    ]
    for i in LEGS:
        for k, j in enumerate(JOINTS):
            plant.append(Var(f"leg[{i}].{j}.current", "input"))
            plant.append(Var(f"leg[{i}].{j}.angle", "output", start=0.01 * (3 * (i - 1) + k + 1)))
            plant.append(Var(f"leg[{i}].{j}.rate", "output"))
            step.append(f"${{leg[{i}].{j}.angle}} += h * ${{leg[{i}].{j}.current}};")
            step.append(f"${{leg[{i}].{j}.rate}} = ${{leg[{i}].{j}.current}};")
    for name, start in [
        ("body.x", 0.0),
        ("body.y", 0.0),
        ("body.z", 0.3),
        ("body.pitch", 0.0),
        ("body.roll", 0.0),
        ("body.yaw", 0.0),
        ("body.height", 0.3),
    ]:
        plant.append(Var(name, "output", start=start))
    step.append("${body.y} += h * 0.01;")
    for i in LEGS:
        plant.append(Var(f"leg[{i}].foot.force", "output", start=40.7))
        plant.append(Var(f"leg[{i}].foot.penetration", "output", start=0.0003))

    controller: list[Var] = [
        Var("control.period", "parameter", start=0.01, variability="fixed"),
        Var("control.mode", "parameter", "Integer", 1, variability="fixed"),
        Var("gait.stride", "parameter", start=0.1),
        Var("gait.cycles", "parameter", "Integer", 4),
        Var("gait.support_set", "output", "Integer", 1),
    ]
    cstep = ["${gait.support_set} = 3 - ${gait.support_set};"]
    for i in LEGS:
        for j in JOINTS:
            controller.append(Var(f"leg[{i}].{j}.angle", "input"))
            controller.append(Var(f"leg[{i}].{j}.current", "output"))
            controller.append(Var(f"leg[{i}].{j}.angle_ref", "output"))
            cstep.append(f"${{leg[{i}].{j}.current}} = -{MOCK_GAIN!r} * ${{leg[{i}].{j}.angle}};")
    for name in ("body.pitch", "body.roll", "body.yaw", "body.height", "body.x", "body.y"):
        controller.append(Var(name, "input"))
    for name in ("ref.x", "ref.y", "ref.yaw", "ref.height", "ref.pitch", "ref.roll"):
        controller.append(Var(name, "output", start=0.3 if name == "ref.height" else 0.0))
    for i in LEGS:
        controller.append(Var(f"leg[{i}].foot.force", "input"))
    cstep.append("${ref.y} = ${body.y};")

    return {
        "plant": build_mock_fmu(folder / "MockPlant.fmu", "MockPlant", plant, "\n    ".join(step)),
        "controller": build_mock_fmu(folder / "MockController.fmu", "MockController", controller, "\n    ".join(cstep)),
    }
