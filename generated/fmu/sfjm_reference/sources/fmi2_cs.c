/* fmi2_cs.c: FMI 2.0 Co-Simulation glue shared by every sfjm CS FMU (written once).
 *
 * The model advances in fixed steps of FIXED_SOLVER_STEP (config.h): fmi2DoStep accepts
 * communication steps that are positive integer multiples of it and runs model_step that
 * many times.  Time is never accumulated: an integer sample counter k (m->sample, exact in a
 * double up to 2^53) gives t_k = k * FIXED_SOLVER_STEP, the arithmetic of the Python reference
 * (sfjm_sym.simulation.sampled_loop.simulate_sampled); the start time must be a sample instant.
 *
 * Every misuse (unknown value reference, wrong type, a call in the wrong state, a
 * variable that may not be set now, a bad step size) returns fmi2Error and logs a
 * message through the logger; nothing is dereferenced before it is checked.
 */
#include "fmi2Functions.h"

#define CS_RUNNING (StepComplete)

static void fmi2LogAdapter(ModelInstance *m, Status status, const char *category, const char *message) {
    const fmi2CallbackFunctions *cb = (const fmi2CallbackFunctions *)m->callbacks;
    if (cb && cb->logger)
        cb->logger(cb->componentEnvironment, m->instanceName, (fmi2Status)status, category, message);
}

#define GET_INSTANCE(f, mask)                         \
    ModelInstance *m = (ModelInstance *)c;            \
    if (!m) return fmi2Error;                         \
    if (!allowedIn(m, f, (mask))) return fmi2Error;

static double stepTolerance(double t) { return 1e-9 * (fabs(t) > 1.0 ? fabs(t) : 1.0); }

/* ------------------------------------------------------------------ inquiry, logging */
const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
    ModelInstance *m = (ModelInstance *)c;
    (void)nCategories; (void)categories;
    if (!m) return fmi2Error;
    m->loggingOn = loggingOn ? 1 : 0;
    return fmi2OK;
}

/* ------------------------------------------------------------------ life cycle */
fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn) {
    ModelInstance tmp, *m;
    (void)fmuResourceLocation; (void)visible;
    memset(&tmp, 0, sizeof tmp);
    tmp.instanceName = (char *)(instanceName ? instanceName : "?");
    tmp.log = fmi2LogAdapter;
    tmp.callbacks = functions;
    if (!functions || !functions->logger) return NULL;
    if (!instanceName || !*instanceName) {
        logError(&tmp, "fmi2Instantiate: missing instance name");
        return NULL;
    }
    if (fmuType != fmi2CoSimulation) {
        logError(&tmp, "fmi2Instantiate: %s supports Co-Simulation only", MODEL_IDENTIFIER);
        return NULL;
    }
    if (!fmuGUID || strcmp(fmuGUID, INSTANTIATION_TOKEN) != 0) {
        logError(&tmp, "fmi2Instantiate: wrong GUID %s, expected %s", fmuGUID ? fmuGUID : "NULL",
                 INSTANTIATION_TOKEN);
        return NULL;
    }
    m = (ModelInstance *)calloc(1, sizeof(ModelInstance));
    if (!m) { logError(&tmp, "fmi2Instantiate: out of memory"); return NULL; }
    m->instanceName = (char *)malloc(strlen(instanceName) + 1);
    if (!m->instanceName) { free(m); logError(&tmp, "fmi2Instantiate: out of memory"); return NULL; }
    strcpy(m->instanceName, instanceName);
    m->log = fmi2LogAdapter;
    m->callbacks = functions;
    m->loggingOn = loggingOn ? 1 : 0;
    m->state = Instantiated;
    setStartValues(m);
    return m;
}

void fmi2FreeInstance(fmi2Component c) {
    ModelInstance *m = (ModelInstance *)c;
    if (!m) return;
    free(m->instanceName);
    free(m);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    GET_INSTANCE("fmi2SetupExperiment", Instantiated)
    (void)toleranceDefined; (void)tolerance;
    if (!isfinite(startTime) || (stopTimeDefined && !(stopTime >= startTime))) {
        logError(m, "fmi2SetupExperiment: invalid start/stop time");
        return fmi2Error;
    }
    m->sample = floor(startTime / FIXED_SOLVER_STEP + 0.5);
    if (fabs(m->sample * FIXED_SOLVER_STEP - startTime) > stepTolerance(startTime)) {
        logError(m, "fmi2SetupExperiment: start time %.17g is not a multiple of the fixed step %.17g s",
                 startTime, FIXED_SOLVER_STEP);
        m->sample = 0.0;
        return fmi2Error;
    }
    m->startTime = m->sample * FIXED_SOLVER_STEP;
    m->time = m->startTime;
    m->stopTimeDefined = stopTimeDefined ? 1 : 0;
    m->stopTime = stopTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    GET_INSTANCE("fmi2EnterInitializationMode", Instantiated)
    m->state = InitializationMode;
    m->dirty = 1;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    GET_INSTANCE("fmi2ExitInitializationMode", InitializationMode)
    m->time = m->startTime;
    if (model_initialize(m) != OK) return fmi2Error;   /* stays in InitializationMode */
    m->dirty = 1;
    m->state = StepComplete;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component c) {
    GET_INSTANCE("fmi2Terminate", StepComplete | ModelError)
    m->state = Terminated;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) {
    GET_INSTANCE("fmi2Reset", Instantiated | InitializationMode | StepComplete | Terminated | ModelError)
    m->state = Instantiated;
    m->time = 0.0;
    m->sample = 0.0;
    m->startTime = 0.0;
    setStartValues(m);
    return fmi2OK;
}

/* ------------------------------------------------------------------ values */
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    ModelInstance *m = (ModelInstance *)c;
    if (!m) return fmi2Error;
    return (fmi2Status)getValues(m, "fmi2GetReal", TYPE_FLOAT64, vr, nvr, value);
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    ModelInstance *m = (ModelInstance *)c;
    if (!m) return fmi2Error;
    return (fmi2Status)setValues(m, "fmi2SetReal", TYPE_FLOAT64, vr, nvr, value);
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
    ModelInstance *m = (ModelInstance *)c;
    double tmp[N_VR];
    size_t i, done = 0;
    Status s = OK;
    if (!m) return fmi2Error;
    while (done < nvr && s == OK) {  /* in chunks: tmp holds at most N_VR values */
        size_t k = nvr - done > (size_t)N_VR ? (size_t)N_VR : nvr - done;
        s = getValues(m, "fmi2GetBoolean", TYPE_BOOLEAN, vr + done, k, tmp);
        if (s == OK) for (i = 0; i < k; i++) value[done + i] = tmp[i] != 0.0 ? fmi2True : fmi2False;
        done += k;
    }
    return (fmi2Status)s;
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[]) {
    ModelInstance *m = (ModelInstance *)c;
    double tmp[N_VR];
    size_t i;
    if (!m) return fmi2Error;
    if (nvr > (size_t)N_VR) { logError(m, "fmi2SetBoolean: too many value references"); return fmi2Error; }
    if (nvr > 0 && (!vr || !value)) { logError(m, "fmi2SetBoolean: NULL array"); return fmi2Error; }
    for (i = 0; i < nvr; i++) tmp[i] = value[i] ? 1.0 : 0.0;
    return (fmi2Status)setValues(m, "fmi2SetBoolean", TYPE_BOOLEAN, vr, nvr, tmp);
}

static fmi2Status noVariablesOfType(ModelInstance *m, const char *f, size_t nvr) {
    if (!m) return fmi2Error;
    if (nvr == 0) return fmi2OK;
    logError(m, "%s: %s has no variables of this type", f, MODEL_IDENTIFIER);
    return fmi2Error;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
    (void)vr; (void)value;
    return noVariablesOfType((ModelInstance *)c, "fmi2GetInteger", nvr);
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[]) {
    (void)vr; (void)value;
    return noVariablesOfType((ModelInstance *)c, "fmi2SetInteger", nvr);
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[]) {
    (void)vr; (void)value;
    return noVariablesOfType((ModelInstance *)c, "fmi2GetString", nvr);
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[]) {
    (void)vr; (void)value;
    return noVariablesOfType((ModelInstance *)c, "fmi2SetString", nvr);
}

/* ------------------------------------------------------------------ unsupported capabilities */
static fmi2Status unsupported(fmi2Component c, const char *f) {
    ModelInstance *m = (ModelInstance *)c;
    if (!m) return fmi2Error;
    logError(m, "%s: not supported by %s (see modelDescription.xml capability flags)", f, MODEL_IDENTIFIER);
    return fmi2Error;
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)s; return unsupported(c, "fmi2GetFMUstate"); }
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) { (void)s; return unsupported(c, "fmi2SetFMUstate"); }
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)s; return unsupported(c, "fmi2FreeFMUstate"); }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n) {
    (void)s; (void)n; return unsupported(c, "fmi2SerializedFMUstateSize");
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) {
    (void)s; (void)b; (void)n; return unsupported(c, "fmi2SerializeFMUstate");
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s) {
    (void)s; (void)b; (void)n; return unsupported(c, "fmi2DeSerializeFMUstate");
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                        const fmi2ValueReference z[], size_t nz, const fmi2Real dv[],
                                        fmi2Real dz[]) {
    (void)u; (void)nu; (void)z; (void)nz; (void)dv; (void)dz;
    return unsupported(c, "fmi2GetDirectionalDerivative");
}
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    (void)vr; (void)nvr; (void)order; (void)value;
    return unsupported(c, "fmi2SetRealInputDerivatives");
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[]) {
    (void)vr; (void)nvr; (void)order; (void)value;
    return unsupported(c, "fmi2GetRealOutputDerivatives");
}
fmi2Status fmi2CancelStep(fmi2Component c) { return unsupported(c, "fmi2CancelStep"); }

/* ------------------------------------------------------------------ stepping */
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    double nf;
    long k, n;
    int warned = 0;
    GET_INSTANCE("fmi2DoStep", CS_RUNNING)
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!(communicationStepSize > 0.0) || !isfinite(communicationStepSize)) {
        logError(m, "fmi2DoStep: communication step size %g must be > 0", communicationStepSize);
        return fmi2Error;
    }
    if (fabs(currentCommunicationPoint - m->time) > stepTolerance(m->time)) {
        logError(m, "fmi2DoStep: currentCommunicationPoint %.17g differs from the FMU time %.17g",
                 currentCommunicationPoint, m->time);
        return fmi2Error;
    }
    nf = communicationStepSize / FIXED_SOLVER_STEP;
    n = lround(nf);
    if (n < 1 || fabs(nf - (double)n) > 1e-6) {
        logError(m, "fmi2DoStep: communication step size %.17g is not a positive multiple of the fixed "
                    "step %.17g s", communicationStepSize, FIXED_SOLVER_STEP);
        return fmi2Error;
    }
    for (k = 0; k < n; k++) {
        Status s = model_step(m);
        if (s > Warning) { m->state = ModelError; return fmi2Error; }
        if (s == Warning) warned = 1;
        m->sample = m->sample + 1.0;
        m->time = m->sample * FIXED_SOLVER_STEP;   /* t_k = k * dt, never t += dt */
    }
    m->dirty = 1;
    return warned ? fmi2Warning : fmi2OK;
}

/* ------------------------------------------------------------------ status */
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value) {
    GET_INSTANCE("fmi2GetStatus", StepComplete | Terminated | ModelError)
    if (s == fmi2DoStepStatus && value) { *value = fmi2OK; return fmi2OK; }
    logError(m, "fmi2GetStatus: status kind %d is not available", (int)s);
    return fmi2Discard;
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value) {
    GET_INSTANCE("fmi2GetRealStatus", StepComplete | Terminated | ModelError)
    if (s == fmi2LastSuccessfulTime && value) { *value = m->time; return fmi2OK; }
    logError(m, "fmi2GetRealStatus: status kind %d is not available", (int)s);
    return fmi2Discard;
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value) {
    GET_INSTANCE("fmi2GetIntegerStatus", StepComplete | Terminated | ModelError)
    (void)value;
    logError(m, "fmi2GetIntegerStatus: status kind %d is not available", (int)s);
    return fmi2Discard;
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value) {
    GET_INSTANCE("fmi2GetBooleanStatus", StepComplete | Terminated | ModelError)
    if (s == fmi2Terminated && value) { *value = fmi2False; return fmi2OK; }
    logError(m, "fmi2GetBooleanStatus: status kind %d is not available", (int)s);
    return fmi2Discard;
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value) {
    GET_INSTANCE("fmi2GetStringStatus", StepComplete | Terminated | ModelError)
    (void)value;
    logError(m, "fmi2GetStringStatus: status kind %d is not available", (int)s);
    return fmi2Discard;
}
