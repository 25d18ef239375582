/* fmi2.c: FMI 2.0 glue shared by every sfjm FMI 2 FMU (written once): Co-Simulation
 * (INTERFACE_CS 1 in config.h) or Model Exchange (INTERFACE_CS 0).
 *
 * Co-Simulation: the stepping of fmu_common.h (csDoStep): an integer sample counter k,
 * t_k = k * FIXED_SOLVER_STEP (the arithmetic of the Python reference,
 * sfjm_sym.simulation.sampled_loop.simulate_sampled); the start time must be a sample instant.
 * Model Exchange: continuous states STATE_VR, derivatives DER_VR, time events from the model.
 * FMU state get/set/serialize (fmu_common.h) in both.
 *
 * Every misuse (unknown value reference, wrong type, a call in the wrong state, a
 * variable that may not be set now, a bad step size) returns fmi2Error and logs a
 * message through the logger; nothing is dereferenced before it is checked.
 */
#include "fmi2Functions.h"

#if INTERFACE_CS
#define RUNNING (StepComplete)
#define FMU_TYPE fmi2CoSimulation
#define TYPE_NAME "Co-Simulation"
#else
#define RUNNING (EventMode | ContinuousTimeMode)
#define FMU_TYPE fmi2ModelExchange
#define TYPE_NAME "Model Exchange"
#endif

static void fmi2LogAdapter(ModelInstance *m, Status status, const char *category, const char *message) {
    const fmi2CallbackFunctions *cb = (const fmi2CallbackFunctions *)m->callbacks;
    if (cb && cb->logger)
        cb->logger(cb->componentEnvironment, m->instanceName, (fmi2Status)status, category, message);
}

#define GET_INSTANCE(f, mask)                         \
    ModelInstance *m = (ModelInstance *)c;            \
    if (!m) return fmi2Error;                         \
    if (!allowedIn(m, f, (mask))) return fmi2Error;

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
    if (fmuType != FMU_TYPE) {
        logError(&tmp, "fmi2Instantiate: %s supports " TYPE_NAME " only", MODEL_IDENTIFIER);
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

void fmi2FreeInstance(fmi2Component c) { instanceFree((ModelInstance *)c); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    GET_INSTANCE("fmi2SetupExperiment", Instantiated)
    (void)toleranceDefined; (void)tolerance;
    return (fmi2Status)startExperiment(m, "fmi2SetupExperiment", startTime, stopTimeDefined, stopTime);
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
#if !INTERFACE_CS
    m->gateTime = m->time;
#endif
    if (model_initialize(m) != OK) return fmi2Error;   /* stays in InitializationMode */
    m->dirty = 1;
#if INTERFACE_CS
    m->state = StepComplete;
#else
    m->nextEventTime = model_next_event(m, m->time);
    m->nextEventTimeDefined = isfinite(m->nextEventTime) ? 1 : 0;
    m->state = EventMode;
#endif
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component c) {
    GET_INSTANCE("fmi2Terminate", RUNNING | ModelError)
    m->state = Terminated;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) {
    GET_INSTANCE("fmi2Reset", Instantiated | InitializationMode | RUNNING | Terminated | ModelError)
    m->state = Instantiated;
    m->time = 0.0;
    m->sample = 0.0;
    m->tau = 0.0;
    m->startTime = 0.0;
    m->gateTime = 0.0;
    m->nextEventTimeDefined = 0;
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

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) {
    GET_INSTANCE("fmi2GetFMUstate", InitializationMode | RUNNING | Terminated)
    return (fmi2Status)stateGet(m, "fmi2GetFMUstate", (void **)s);
}
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) {
    GET_INSTANCE("fmi2SetFMUstate", InitializationMode | RUNNING | Terminated | ModelError)
    return (fmi2Status)stateSet(m, "fmi2SetFMUstate", s);
}
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) {
    ModelInstance *m = (ModelInstance *)c;
    if (!m) return fmi2Error;
    return (fmi2Status)stateFree(m, "fmi2FreeFMUstate", (void **)s);
}
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n) {
    ModelInstance *m = (ModelInstance *)c;
    if (!m) return fmi2Error;
    if (!n || !snapshotValid(m, "fmi2SerializedFMUstateSize", (const Snapshot *)s)) return fmi2Error;
    *n = sizeof(Snapshot);
    return fmi2OK;
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) {
    ModelInstance *m = (ModelInstance *)c;
    if (!m) return fmi2Error;
    return (fmi2Status)stateSerialize(m, "fmi2SerializeFMUstate", s, (unsigned char *)b, n);
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s) {
    ModelInstance *m = (ModelInstance *)c;
    if (!m) return fmi2Error;
    return (fmi2Status)stateDeserialize(m, "fmi2DeSerializeFMUstate", (const unsigned char *)b, n, (void **)s);
}
#if INTERFACE_CS
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                        const fmi2ValueReference z[], size_t nz, const fmi2Real dv[],
                                        fmi2Real dz[]) {
    (void)u; (void)nu; (void)z; (void)nz; (void)dv; (void)dz;
    return unsupported(c, "fmi2GetDirectionalDerivative");
}
#else
/* the unknowns vUnknown_ref (derivatives, outputs, states) along the knowns vKnown_ref (states, inputs) */
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[], size_t nUnknown,
                                        const fmi2ValueReference vKnown_ref[], size_t nKnown,
                                        const fmi2Real dvKnown[], fmi2Real dvUnknown[]) {
    GET_INSTANCE("fmi2GetDirectionalDerivative", InitializationMode | RUNNING)
    return (fmi2Status)meDirectional(m, "fmi2GetDirectionalDerivative", vUnknown_ref, nUnknown, vKnown_ref, nKnown,
                                     dvKnown, dvUnknown);
}
#endif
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

#if INTERFACE_CS
/* ------------------------------------------------------------------ stepping */
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    Status s;
    GET_INSTANCE("fmi2DoStep", RUNNING)
    (void)noSetFMUStatePriorToCurrentPoint;
    s = csDoStep(m, "fmi2DoStep", currentCommunicationPoint, communicationStepSize);
    if (s == Fatal) { m->state = ModelError; return fmi2Error; }
    return (fmi2Status)s;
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

/* Model Exchange functions: not in a Co-Simulation FMU */
fmi2Status fmi2EnterEventMode(fmi2Component c) { return unsupported(c, "fmi2EnterEventMode"); }
fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *e) { (void)e; return unsupported(c, "fmi2NewDiscreteStates"); }
fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) { return unsupported(c, "fmi2EnterContinuousTimeMode"); }
fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean n, fmi2Boolean *e, fmi2Boolean *t) {
    (void)n; (void)e; (void)t; return unsupported(c, "fmi2CompletedIntegratorStep");
}
fmi2Status fmi2SetTime(fmi2Component c, fmi2Real t) { (void)t; return unsupported(c, "fmi2SetTime"); }
fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t n) {
    (void)x; (void)n; return unsupported(c, "fmi2SetContinuousStates");
}
fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real d[], size_t n) { (void)d; (void)n; return unsupported(c, "fmi2GetDerivatives"); }
fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real e[], size_t n) {
    (void)e; (void)n; return unsupported(c, "fmi2GetEventIndicators");
}
fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t n) {
    (void)x; (void)n; return unsupported(c, "fmi2GetContinuousStates");
}
fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x[], size_t n) {
    (void)x; (void)n; return unsupported(c, "fmi2GetNominalsOfContinuousStates");
}
#else
/* ------------------------------------------------------------------ model exchange */
fmi2Status fmi2EnterEventMode(fmi2Component c) {
    GET_INSTANCE("fmi2EnterEventMode", EventMode | ContinuousTimeMode)
    m->state = EventMode;
    return fmi2OK;
}

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *e) {
    int changed;
    GET_INSTANCE("fmi2NewDiscreteStates", EventMode)
    if (!e) { logError(m, "fmi2NewDiscreteStates: NULL eventInfo"); return fmi2Error; }
    changed = meEvent(m);
    e->newDiscreteStatesNeeded = fmi2False;
    e->terminateSimulation = fmi2False;
    e->nominalsOfContinuousStatesChanged = fmi2False;
    e->valuesOfContinuousStatesChanged = changed ? fmi2True : fmi2False;
    e->nextEventTimeDefined = m->nextEventTimeDefined ? fmi2True : fmi2False;
    e->nextEventTime = m->nextEventTimeDefined ? m->nextEventTime : 0.0;
    return fmi2OK;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) {
    GET_INSTANCE("fmi2EnterContinuousTimeMode", EventMode)
    m->state = ContinuousTimeMode;
    return fmi2OK;
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode, fmi2Boolean *terminateSimulation) {
    GET_INSTANCE("fmi2CompletedIntegratorStep", ContinuousTimeMode)
    (void)noSetFMUStatePriorToCurrentPoint;
    if (enterEventMode) *enterEventMode = fmi2False;
    if (terminateSimulation) *terminateSimulation = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time) {
    GET_INSTANCE("fmi2SetTime", EventMode | ContinuousTimeMode)
    if (!isfinite(time)) { logError(m, "fmi2SetTime: time is not finite"); return fmi2Error; }
    m->time = time;   /* the segments stay those selected at the last event (see fmi3.c) */
    m->dirty = 1;
    return fmi2OK;
}

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
    GET_INSTANCE("fmi2SetContinuousStates", EventMode | ContinuousTimeMode)
    return (fmi2Status)meSetStates(m, "fmi2SetContinuousStates", x, nx);
}

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx) {
    GET_INSTANCE("fmi2GetDerivatives", InitializationMode | RUNNING | Terminated)
    return (fmi2Status)meGetDerivatives(m, "fmi2GetDerivatives", derivatives, nx);
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real eventIndicators[], size_t ni) {
    GET_INSTANCE("fmi2GetEventIndicators", InitializationMode | RUNNING | Terminated)
    (void)eventIndicators;
    if (ni != 0) { logError(m, "fmi2GetEventIndicators: %s has no event indicators, got n = %zu", MODEL_IDENTIFIER, ni); return fmi2Error; }
    return fmi2OK;
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
    GET_INSTANCE("fmi2GetContinuousStates", InitializationMode | RUNNING | Terminated)
    return (fmi2Status)meGetStates(m, "fmi2GetContinuousStates", x, nx);
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[], size_t nx) {
    GET_INSTANCE("fmi2GetNominalsOfContinuousStates", InitializationMode | RUNNING | Terminated)
    return (fmi2Status)meNominals(m, "fmi2GetNominalsOfContinuousStates", x_nominal, nx);
}

/* Co-Simulation functions: not in a Model Exchange FMU */
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean n) {
    (void)t; (void)h; (void)n; return unsupported(c, "fmi2DoStep");
}
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value) {
    (void)s; (void)value; return unsupported(c, "fmi2GetStatus");
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value) {
    (void)s; (void)value; return unsupported(c, "fmi2GetRealStatus");
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value) {
    (void)s; (void)value; return unsupported(c, "fmi2GetIntegerStatus");
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value) {
    (void)s; (void)value; return unsupported(c, "fmi2GetBooleanStatus");
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value) {
    (void)s; (void)value; return unsupported(c, "fmi2GetStringStatus");
}
#endif
