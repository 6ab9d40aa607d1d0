/* FMI 2.0 co-simulation interface of the baseline control law (baseline_law.h).
 * Variables: see modelDescription2.xml (value references 0.. parameters, 100.. inputs,
 * 200.. outputs).  The FMU state can be got, set and serialized (a checkpoint of the run);
 * directional and input/output derivatives are not provided (the model description says so). */
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"
#include "baseline_law.h"

typedef enum { ST_INSTANTIATED, ST_INIT, ST_STEP, ST_TERMINATED, ST_ERROR, ST_FATAL } State;

typedef struct {
    Law law;
    State state;
    fmi2CallbackFunctions cb;
    char name[128];
    double time;
} Inst;

static fmi2Status fail(Inst *m, fmi2Status status, const char *what) {
    if (m->cb.logger) m->cb.logger(m->cb.componentEnvironment, m->name, status, "logStatusError", "%s", what);
    if (status >= fmi2Error) m->state = status == fmi2Fatal ? ST_FATAL : ST_ERROR;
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

/* FMI 2.0 (2.1.3): after fmi2Error only fmi2FreeInstance, fmi2Reset (or fmi2SetFMUstate) may be
 * called, after fmi2Fatal no function at all: a call the host should not make is logged (and the
 * instance after fatal not freed) so that the test sees it */
void fmi2FreeInstance(fmi2Component c) {
    Inst *m = (Inst *)c;
    if (m->state == ST_FATAL) {
        fail(m, fmi2Fatal, "fmi2FreeInstance: called after fmi2Fatal");
        return;
    }
    free(c);
}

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
    if (((Inst *)c)->state >= ST_ERROR)
        return fail((Inst *)c, ((Inst *)c)->state == ST_FATAL ? fmi2Fatal : fmi2Error,
                    "fmi2Terminate: called after fmi2Error or fmi2Fatal");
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

/* The FMU state (canGetAndSetFMUstate, canSerializeFMUstate; a model description may
 * declare them false, then the host does not call these): a copy of the law, the mode and
 * the time; serialized as a tagged copy of those bytes. */
#define SNAP_TAG 0x77747332u   /* "wts2" */
typedef struct { unsigned tag; Law law; State state; double time; } Snap;

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) {
    Inst *m = (Inst *)c;
    Snap *p = *s ? (Snap *)*s : (Snap *)calloc(1, sizeof(Snap));
    if (!p) return fail(m, fmi2Error, "fmi2GetFMUstate: out of memory");
    p->tag = SNAP_TAG; p->law = m->law; p->state = m->state; p->time = m->time;
    *s = p;
    return fmi2OK;
}
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) {
    Inst *m = (Inst *)c;
    const Snap *p = (const Snap *)s;
    if (!p || p->tag != SNAP_TAG) return fail(m, fmi2Error, "fmi2SetFMUstate: not a state of this FMU");
    m->law = p->law; m->state = p->state; m->time = p->time;
    return fmi2OK;
}
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) {
    (void)c;
    if (s && *s) { free(*s); *s = NULL; }
    return fmi2OK;
}
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n) {
    (void)c; (void)s; *n = sizeof(Snap); return fmi2OK;
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) {
    if (!s || n != sizeof(Snap)) return fail((Inst *)c, fmi2Error, "fmi2SerializeFMUstate: wrong size");
    memcpy(b, s, sizeof(Snap));
    return fmi2OK;
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s) {
    Snap *p;
    if (n != sizeof(Snap) || ((const Snap *)(const void *)b)->tag != SNAP_TAG)
        return fail((Inst *)c, fmi2Error, "fmi2DeSerializeFMUstate: not a serialized state of this FMU");
    p = *s ? (Snap *)*s : (Snap *)calloc(1, sizeof(Snap));
    if (!p) return fail((Inst *)c, fmi2Error, "fmi2DeSerializeFMUstate: out of memory");
    memcpy(p, b, sizeof(Snap));
    *s = p;
    return fmi2OK;
}
/* no derivatives */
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
    switch (law_step(&m->law, t, h)) {
    case 0: break;
    case 1: return fail(m, fmi2Error, m->law.msg);
    default: return fail(m, fmi2Fatal, m->law.msg);
    }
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
