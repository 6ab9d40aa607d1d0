/* FMI 2.0 co-simulation interface of the baseline control law (baseline_law.h).
 * Variables: see modelDescription2.xml (value references 0.. parameters, 100.. inputs,
 * 200.. outputs).  The FMU state cannot be saved; directional and input/output
 * derivatives are not provided (the model description says so). */
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"
#include "baseline_law.h"

typedef enum { ST_INSTANTIATED, ST_INIT, ST_STEP, ST_TERMINATED, ST_ERROR } State;

typedef struct {
    Law law;
    State state;
    fmi2CallbackFunctions cb;
    char name[128];
    double time;
} Inst;

static fmi2Status fail(Inst *m, fmi2Status status, const char *what) {
    if (m->cb.logger) m->cb.logger(m->cb.componentEnvironment, m->name, status, "logStatusError", "%s", what);
    if (status >= fmi2Error) m->state = ST_ERROR;
    return status;
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[]) {
    (void)c; (void)on; (void)n; (void)cat;
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String res,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging) {
    Inst *m;
    (void)res; (void)visible; (void)logging;
    if (type != fmi2CoSimulation || guid == NULL || strcmp(guid, "{6f3b2a52-wtsim-baseline-fmi2}") != 0)
        return NULL;
    m = (Inst *)calloc(1, sizeof(Inst));
    if (!m) return NULL;
    if (cb) m->cb = *cb;
    strncpy(m->name, name ? name : "baseline", sizeof m->name - 1);
    law_reset(&m->law);
    m->state = ST_INSTANTIATED;
    return m;
}

void fmi2FreeInstance(fmi2Component c) { free(c); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDef, fmi2Real tol, fmi2Real start,
                               fmi2Boolean stopDef, fmi2Real stop) {
    Inst *m = (Inst *)c;
    (void)tolDef; (void)tol; (void)stopDef; (void)stop;
    m->time = start;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    ((Inst *)c)->state = ST_INIT;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Inst *m = (Inst *)c;
    if (law_init(&m->law)) return fail(m, fmi2Error, m->law.msg);
    m->state = ST_STEP;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component c) {
    ((Inst *)c)->state = ST_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) {
    Inst *m = (Inst *)c;
    law_reset(&m->law);
    m->state = ST_INSTANTIATED;
    return fmi2OK;
}

static double *variable(Inst *m, fmi2ValueReference vr) {
    if (vr < N_PAR) return &m->law.p[vr];
    if (vr >= VR_IN && vr < VR_IN + N_IN) return &m->law.u[vr - VR_IN];
    if (vr >= VR_OUT && vr < VR_OUT + N_OUT) return &m->law.y[vr - VR_OUT];
    return NULL;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    Inst *m = (Inst *)c;
    size_t i;
    for (i = 0; i < n; i++) {
        double *x = variable(m, vr[i]);
        if (!x) return fail(m, fmi2Error, "fmi2GetReal: unknown value reference");
        v[i] = *x;
    }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    Inst *m = (Inst *)c;
    size_t i;
    for (i = 0; i < n; i++) {
        double *x = variable(m, vr[i]);
        if (!x || (vr[i] >= VR_OUT)) return fail(m, fmi2Error, "fmi2SetReal: not a parameter or input");
        if (vr[i] < N_PAR && m->state == ST_STEP) return fail(m, fmi2Error, "fmi2SetReal: parameters are fixed");
        *x = v[i];
    }
    return fmi2OK;
}

static fmi2Status none(Inst *m, size_t n, const char *what) {
    return n == 0 ? fmi2OK : fail(m, fmi2Error, what);
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    (void)vr; (void)v; return none((Inst *)c, n, "no Integer variables");
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    (void)vr; (void)v; return none((Inst *)c, n, "no Boolean variables");
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
    (void)vr; (void)v; return none((Inst *)c, n, "no String variables");
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    (void)vr; (void)v; return none((Inst *)c, n, "no Integer variables");
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    (void)vr; (void)v; return none((Inst *)c, n, "no Boolean variables");
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
    (void)vr; (void)v; return none((Inst *)c, n, "no String variables");
}

/* canGetAndSetFMUstate="false", canSerializeFMUstate="false", no derivatives */
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) {
    (void)s; return fail((Inst *)c, fmi2Error, "FMU state not supported");
}
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) {
    (void)s; return fail((Inst *)c, fmi2Error, "FMU state not supported");
}
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) {
    (void)s; return fail((Inst *)c, fmi2Error, "FMU state not supported");
}
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n) {
    (void)s; (void)n; return fail((Inst *)c, fmi2Error, "FMU state not supported");
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) {
    (void)s; (void)b; (void)n; return fail((Inst *)c, fmi2Error, "FMU state not supported");
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s) {
    (void)s; (void)b; (void)n; return fail((Inst *)c, fmi2Error, "FMU state not supported");
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                        const fmi2ValueReference z[], size_t nz, const fmi2Real du[],
                                        fmi2Real dz[]) {
    (void)u; (void)nu; (void)z; (void)nz; (void)du; (void)dz;
    return fail((Inst *)c, fmi2Error, "directional derivatives not provided");
}
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                       const fmi2Integer order[], const fmi2Real v[]) {
    (void)vr; (void)n; (void)order; (void)v;
    return fail((Inst *)c, fmi2Error, "input derivatives not supported");
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                        const fmi2Integer order[], fmi2Real v[]) {
    (void)vr; (void)n; (void)order; (void)v;
    return fail((Inst *)c, fmi2Error, "output derivatives not provided");
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noSetPrior) {
    Inst *m = (Inst *)c;
    (void)noSetPrior;
    if (m->state != ST_STEP) return fail(m, fmi2Error, "fmi2DoStep: not in step mode");
    if (!(h > 0.0)) return fail(m, fmi2Error, "fmi2DoStep: step size must be > 0");
    if (law_step(&m->law, t, h)) return fail(m, fmi2Error, m->law.msg);
    m->time = t + h;
    return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component c) {
    return fail((Inst *)c, fmi2Error, "fmi2CancelStep: steps are not asynchronous");
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *v) {
    (void)s; (void)v; return fail((Inst *)c, fmi2Discard, "fmi2GetStatus: steps are not asynchronous");
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *v) {
    Inst *m = (Inst *)c;
    if (s == fmi2LastSuccessfulTime) { *v = m->time; return fmi2OK; }
    return fail(m, fmi2Discard, "fmi2GetRealStatus: only fmi2LastSuccessfulTime");
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *v) {
    (void)s; (void)v; return fail((Inst *)c, fmi2Discard, "fmi2GetIntegerStatus: none");
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *v) {
    (void)s; (void)v; return fail((Inst *)c, fmi2Discard, "fmi2GetBooleanStatus: none");
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *v) {
    (void)s; (void)v; return fail((Inst *)c, fmi2Discard, "fmi2GetStringStatus: none");
}
