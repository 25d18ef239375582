/* fmi3.c: FMI 3.0 glue shared by every sfjm FMI 3 FMU (written once): Co-Simulation
 * (INTERFACE_CS 1 in config.h, the stepping of fmu_common.h, no event mode) or Model Exchange.
 *
 * Model Exchange: continuous states are the value references STATE_VR[0..NX-1] (config.h), their
 * derivatives DER_VR[...].  Time events come from the model hook model_next_event; at
 * each event model_event moves the active scenario segments to the event time and
 * reports valuesOfContinuousStatesChanged so the importer restarts its integrator
 * at the discontinuity.  There are no event indicators; directional derivatives come from
 * model_directional (HAS_DIRECTIONAL 1).  FMU state get/set/serialize in both interfaces.
 *
 * Every misuse returns fmi3Error and logs a message; nothing is dereferenced unchecked.
 */
#include "fmi3Functions.h"

static void fmi3LogAdapter(ModelInstance *m, Status status, const char *category, const char *message) {
    fmi3LogMessageCallback cb = (fmi3LogMessageCallback)m->callbacks;
    if (cb) cb((fmi3InstanceEnvironment)m->environment, (fmi3Status)status, category, message);
}

#define GET_INSTANCE(f, mask)                         \
    ModelInstance *m = (ModelInstance *)instance;     \
    if (!m) return fmi3Error;                         \
    if (!allowedIn(m, f, (mask))) return fmi3Error;

#if INTERFACE_CS
#define RUNNING (StepComplete)
#else
#define RUNNING (EventMode | ContinuousTimeMode)
#endif
#define AFTER_INIT (InitializationMode | RUNNING | Terminated)

/* ------------------------------------------------------------------ inquiry, logging */
const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[]) {
    ModelInstance *m = (ModelInstance *)instance;
    (void)nCategories; (void)categories;
    if (!m) return fmi3Error;
    m->loggingOn = loggingOn ? 1 : 0;
    return fmi3OK;
}

/* ------------------------------------------------------------------ life cycle */
static fmi3Instance instantiate(const char *f, fmi3String instanceName, fmi3String instantiationToken,
                                fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment,
                                fmi3LogMessageCallback logMessage) {
    ModelInstance tmp, *m;
    memset(&tmp, 0, sizeof tmp);
    tmp.instanceName = (char *)(instanceName ? instanceName : "?");
    tmp.log = fmi3LogAdapter;
    tmp.callbacks = (const void *)logMessage;
    tmp.environment = instanceEnvironment;
    if (!instanceName || !*instanceName) {
        logError(&tmp, "%s: missing instance name", f);
        return NULL;
    }
    if (!instantiationToken || strcmp(instantiationToken, INSTANTIATION_TOKEN) != 0) {
        logError(&tmp, "%s: wrong instantiation token %s, expected %s", f,
                 instantiationToken ? instantiationToken : "NULL", INSTANTIATION_TOKEN);
        return NULL;
    }
    m = (ModelInstance *)calloc(1, sizeof(ModelInstance));
    if (!m) { logError(&tmp, "%s: out of memory", f); return NULL; }
    m->instanceName = (char *)malloc(strlen(instanceName) + 1);
    if (!m->instanceName) { free(m); logError(&tmp, "%s: out of memory", f); return NULL; }
    strcpy(m->instanceName, instanceName);
    m->log = fmi3LogAdapter;
    m->callbacks = (const void *)logMessage;
    m->environment = instanceEnvironment;
    m->loggingOn = loggingOn ? 1 : 0;
    m->state = Instantiated;
    setStartValues(m);
    return m;
}

static fmi3Instance wrongInterface(const char *f, fmi3InstanceEnvironment env, fmi3LogMessageCallback logMessage) {
    if (logMessage)
        logMessage(env, fmi3Error, "logStatusError", f);
    return NULL;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage) {
    (void)resourcePath; (void)visible;
#if INTERFACE_CS
    (void)instanceName; (void)instantiationToken; (void)loggingOn;
    return wrongInterface("fmi3InstantiateModelExchange: " MODEL_IDENTIFIER " supports Co-Simulation only",
                          instanceEnvironment, logMessage);
#else
    return instantiate("fmi3InstantiateModelExchange", instanceName, instantiationToken, loggingOn,
                       instanceEnvironment, logMessage);
#endif
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken,
                                         fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                         fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
                                         const fmi3ValueReference requiredIntermediateVariables[],
                                         size_t nRequiredIntermediateVariables,
                                         fmi3InstanceEnvironment instanceEnvironment,
                                         fmi3LogMessageCallback logMessage,
                                         fmi3IntermediateUpdateCallback intermediateUpdate) {
    (void)resourcePath; (void)visible; (void)earlyReturnAllowed; (void)requiredIntermediateVariables;
    (void)nRequiredIntermediateVariables; (void)intermediateUpdate;
#if INTERFACE_CS
    if (eventModeUsed)
        return wrongInterface("fmi3InstantiateCoSimulation: " MODEL_IDENTIFIER " has no event mode "
                              "(hasEventMode = false): instantiate with eventModeUsed = false",
                              instanceEnvironment, logMessage);
    return instantiate("fmi3InstantiateCoSimulation", instanceName, instantiationToken, loggingOn,
                       instanceEnvironment, logMessage);
#else
    (void)instanceName; (void)instantiationToken; (void)loggingOn; (void)eventModeUsed;
    return wrongInterface("fmi3InstantiateCoSimulation: " MODEL_IDENTIFIER " supports Model Exchange only",
                          instanceEnvironment, logMessage);
#endif
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String instantiationToken,
                                               fmi3String resourcePath, fmi3Boolean visible,
                                               fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment,
                                               fmi3LogMessageCallback logMessage,
                                               fmi3ClockUpdateCallback clockUpdate,
                                               fmi3LockPreemptionCallback lockPreemption,
                                               fmi3UnlockPreemptionCallback unlockPreemption) {
    (void)instanceName; (void)instantiationToken; (void)resourcePath; (void)visible; (void)loggingOn;
    (void)clockUpdate; (void)lockPreemption; (void)unlockPreemption;
    if (logMessage)
        logMessage(instanceEnvironment, fmi3Error, "logStatusError",
                   "fmi3InstantiateScheduledExecution: " MODEL_IDENTIFIER " does not support Scheduled Execution");
    return NULL;
}

void fmi3FreeInstance(fmi3Instance instance) { instanceFree((ModelInstance *)instance); }

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    GET_INSTANCE("fmi3EnterInitializationMode", Instantiated)
    (void)toleranceDefined; (void)tolerance;
    if (startExperiment(m, "fmi3EnterInitializationMode", startTime, stopTimeDefined, stopTime) != OK) return fmi3Error;
    m->state = InitializationMode;
    m->dirty = 1;
    return fmi3OK;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
    GET_INSTANCE("fmi3ExitInitializationMode", InitializationMode)
    m->gateTime = m->time;
    if (model_initialize(m) != OK) return fmi3Error;
    m->dirty = 1;
#if INTERFACE_CS
    m->state = StepComplete;   /* Step Mode */
#else
    m->nextEventTime = model_next_event(m, m->time);
    m->nextEventTimeDefined = isfinite(m->nextEventTime) ? 1 : 0;
    m->valuesOfContinuousStatesChanged = 0;
    m->state = EventMode;
#endif
    return fmi3OK;
}

#if !INTERFACE_CS
fmi3Status fmi3EnterEventMode(fmi3Instance instance) {
    GET_INSTANCE("fmi3EnterEventMode", ContinuousTimeMode)
    m->state = EventMode;
    return fmi3OK;
}
#endif

fmi3Status fmi3Terminate(fmi3Instance instance) {
    GET_INSTANCE("fmi3Terminate", RUNNING | ModelError)
    m->state = Terminated;
    return fmi3OK;
}

fmi3Status fmi3Reset(fmi3Instance instance) {
    GET_INSTANCE("fmi3Reset", Instantiated | InitializationMode | RUNNING | Terminated | ModelError)
    m->state = Instantiated;
    m->time = 0.0;
    m->sample = 0.0;
    m->tau = 0.0;
    m->startTime = 0.0;
    m->gateTime = 0.0;
    m->nextEventTimeDefined = 0;
    setStartValues(m);
    return fmi3OK;
}

/* ------------------------------------------------------------------ values */
fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                          fmi3Float64 values[], size_t nValues) {
    ModelInstance *m = (ModelInstance *)instance;
    if (!m) return fmi3Error;
    if (nValues != nValueReferences) {
        logError(m, "fmi3GetFloat64: nValues (%zu) != nValueReferences (%zu): all variables are scalars",
                 nValues, nValueReferences);
        return fmi3Error;
    }
    return (fmi3Status)getValues(m, "fmi3GetFloat64", TYPE_FLOAT64, valueReferences, nValueReferences, values);
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                          const fmi3Float64 values[], size_t nValues) {
    ModelInstance *m = (ModelInstance *)instance;
    if (!m) return fmi3Error;
    if (nValues != nValueReferences) {
        logError(m, "fmi3SetFloat64: nValues (%zu) != nValueReferences (%zu): all variables are scalars",
                 nValues, nValueReferences);
        return fmi3Error;
    }
    return (fmi3Status)setValues(m, "fmi3SetFloat64", TYPE_FLOAT64, valueReferences, nValueReferences, values);
}

fmi3Status fmi3GetBoolean(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                          fmi3Boolean values[], size_t nValues) {
    ModelInstance *m = (ModelInstance *)instance;
    double tmp[N_VR];
    size_t i;
    Status s;
    if (!m) return fmi3Error;
    if (nValues != nValueReferences || nValueReferences > (size_t)N_VR) {
        logError(m, "fmi3GetBoolean: bad array sizes (%zu value references, %zu values)", nValueReferences, nValues);
        return fmi3Error;
    }
    s = getValues(m, "fmi3GetBoolean", TYPE_BOOLEAN, valueReferences, nValueReferences, tmp);
    if (s == OK) for (i = 0; i < nValueReferences; i++) values[i] = tmp[i] != 0.0;
    return (fmi3Status)s;
}

fmi3Status fmi3SetBoolean(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                          const fmi3Boolean values[], size_t nValues) {
    ModelInstance *m = (ModelInstance *)instance;
    double tmp[N_VR];
    size_t i;
    if (!m) return fmi3Error;
    if (nValues != nValueReferences || nValueReferences > (size_t)N_VR || (nValues > 0 && !values)) {
        logError(m, "fmi3SetBoolean: bad arrays (%zu value references, %zu values)", nValueReferences, nValues);
        return fmi3Error;
    }
    for (i = 0; i < nValueReferences; i++) tmp[i] = values[i] ? 1.0 : 0.0;
    return (fmi3Status)setValues(m, "fmi3SetBoolean", TYPE_BOOLEAN, valueReferences, nValueReferences, tmp);
}

static fmi3Status noVariablesOfType(fmi3Instance instance, const char *f, size_t nvr) {
    ModelInstance *m = (ModelInstance *)instance;
    if (!m) return fmi3Error;
    if (nvr == 0) return fmi3OK;
    logError(m, "%s: %s has no variables of this type", f, MODEL_IDENTIFIER);
    return fmi3Error;
}

#define NO_GETTER(NAME, T)                                                                               \
    fmi3Status fmi3Get##NAME(fmi3Instance instance, const fmi3ValueReference valueReferences[],          \
                             size_t nValueReferences, T values[], size_t nValues) {                      \
        (void)valueReferences; (void)values; (void)nValues;                                              \
        return noVariablesOfType(instance, "fmi3Get" #NAME, nValueReferences);                           \
    }
#define NO_SETTER(NAME, T)                                                                               \
    fmi3Status fmi3Set##NAME(fmi3Instance instance, const fmi3ValueReference valueReferences[],          \
                             size_t nValueReferences, const T values[], size_t nValues) {                \
        (void)valueReferences; (void)values; (void)nValues;                                              \
        return noVariablesOfType(instance, "fmi3Set" #NAME, nValueReferences);                           \
    }
NO_GETTER(Float32, fmi3Float32) NO_SETTER(Float32, fmi3Float32)
NO_GETTER(Int8, fmi3Int8)       NO_SETTER(Int8, fmi3Int8)
NO_GETTER(UInt8, fmi3UInt8)     NO_SETTER(UInt8, fmi3UInt8)
NO_GETTER(Int16, fmi3Int16)     NO_SETTER(Int16, fmi3Int16)
NO_GETTER(UInt16, fmi3UInt16)   NO_SETTER(UInt16, fmi3UInt16)
NO_GETTER(Int32, fmi3Int32)     NO_SETTER(Int32, fmi3Int32)
NO_GETTER(UInt32, fmi3UInt32)   NO_SETTER(UInt32, fmi3UInt32)
NO_GETTER(Int64, fmi3Int64)     NO_SETTER(Int64, fmi3Int64)
NO_GETTER(UInt64, fmi3UInt64)   NO_SETTER(UInt64, fmi3UInt64)
NO_GETTER(String, fmi3String)   NO_SETTER(String, fmi3String)

fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                         size_t valueSizes[], fmi3Binary values[], size_t nValues) {
    (void)valueReferences; (void)valueSizes; (void)values; (void)nValues;
    return noVariablesOfType(instance, "fmi3GetBinary", nValueReferences);
}
fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                         const size_t valueSizes[], const fmi3Binary values[], size_t nValues) {
    (void)valueReferences; (void)valueSizes; (void)values; (void)nValues;
    return noVariablesOfType(instance, "fmi3SetBinary", nValueReferences);
}
fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                        fmi3Clock values[]) {
    (void)valueReferences; (void)values;
    return noVariablesOfType(instance, "fmi3GetClock", nValueReferences);
}
fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                        const fmi3Clock values[]) {
    (void)valueReferences; (void)values;
    return noVariablesOfType(instance, "fmi3SetClock", nValueReferences);
}

/* ------------------------------------------------------------------ unsupported capabilities */
static fmi3Status unsupported(fmi3Instance instance, const char *f) {
    ModelInstance *m = (ModelInstance *)instance;
    if (!m) return fmi3Error;
    logError(m, "%s: not supported by %s (see modelDescription.xml capability flags)", f, MODEL_IDENTIFIER);
    return fmi3Error;
}

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance, fmi3ValueReference valueReference,
                                               size_t *nDependencies) {
    (void)valueReference; (void)nDependencies;
    return unsupported(instance, "fmi3GetNumberOfVariableDependencies");
}
fmi3Status fmi3GetVariableDependencies(fmi3Instance instance, fmi3ValueReference dependent,
                                       size_t elementIndicesOfDependent[], fmi3ValueReference independents[],
                                       size_t elementIndicesOfIndependents[], fmi3DependencyKind dependencyKinds[],
                                       size_t nDependencies) {
    (void)dependent; (void)elementIndicesOfDependent; (void)independents; (void)elementIndicesOfIndependents;
    (void)dependencyKinds; (void)nDependencies;
    return unsupported(instance, "fmi3GetVariableDependencies");
}
fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *s) {
    GET_INSTANCE("fmi3GetFMUState", AFTER_INIT)
    return (fmi3Status)stateGet(m, "fmi3GetFMUState", (void **)s);
}
fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState s) {
    GET_INSTANCE("fmi3SetFMUState", AFTER_INIT | ModelError)
    return (fmi3Status)stateSet(m, "fmi3SetFMUState", s);
}
fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *s) {
    ModelInstance *m = (ModelInstance *)instance;
    if (!m) return fmi3Error;
    return (fmi3Status)stateFree(m, "fmi3FreeFMUState", (void **)s);
}
fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState s, size_t *size) {
    ModelInstance *m = (ModelInstance *)instance;
    if (!m) return fmi3Error;
    if (!size || !snapshotValid(m, "fmi3SerializedFMUStateSize", (const Snapshot *)s)) return fmi3Error;
    *size = sizeof(Snapshot);
    return fmi3OK;
}
fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState s, fmi3Byte b[], size_t size) {
    ModelInstance *m = (ModelInstance *)instance;
    if (!m) return fmi3Error;
    return (fmi3Status)stateSerialize(m, "fmi3SerializeFMUState", s, (unsigned char *)b, size);
}
fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte b[], size_t size, fmi3FMUState *s) {
    ModelInstance *m = (ModelInstance *)instance;
    if (!m) return fmi3Error;
    return (fmi3Status)stateDeserialize(m, "fmi3DeserializeFMUState", (const unsigned char *)b, size, (void **)s);
}
fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                        const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                        size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity) {
#if INTERFACE_CS
    (void)unknowns; (void)nUnknowns; (void)knowns; (void)nKnowns; (void)seed; (void)nSeed; (void)sensitivity;
    (void)nSensitivity;
    return unsupported(instance, "fmi3GetDirectionalDerivative");
#else
    GET_INSTANCE("fmi3GetDirectionalDerivative", AFTER_INIT)
    if (nSeed != nKnowns || nSensitivity != nUnknowns) {
        logError(m, "fmi3GetDirectionalDerivative: all variables are scalars: nSeed (%zu) must be nKnowns (%zu) and "
                    "nSensitivity (%zu) nUnknowns (%zu)", nSeed, nKnowns, nSensitivity, nUnknowns);
        return fmi3Error;
    }
    return (fmi3Status)meDirectional(m, "fmi3GetDirectionalDerivative", unknowns, nUnknowns, knowns, nKnowns, seed,
                                     sensitivity);
#endif
}
fmi3Status fmi3GetAdjointDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                    const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                    size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity) {
    (void)unknowns; (void)nUnknowns; (void)knowns; (void)nKnowns; (void)seed; (void)nSeed; (void)sensitivity;
    (void)nSensitivity;
    return unsupported(instance, "fmi3GetAdjointDerivative");
}
fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance) { return unsupported(instance, "fmi3EnterConfigurationMode"); }
fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance) { return unsupported(instance, "fmi3ExitConfigurationMode"); }
fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t n, fmi3Float64 i[],
                                  fmi3IntervalQualifier q[]) {
    (void)vr; (void)n; (void)i; (void)q; return unsupported(instance, "fmi3GetIntervalDecimal");
}
fmi3Status fmi3GetIntervalFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t n, fmi3UInt64 c[],
                                   fmi3UInt64 r[], fmi3IntervalQualifier q[]) {
    (void)vr; (void)n; (void)c; (void)r; (void)q; return unsupported(instance, "fmi3GetIntervalFraction");
}
fmi3Status fmi3GetShiftDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t n, fmi3Float64 s[]) {
    (void)vr; (void)n; (void)s; return unsupported(instance, "fmi3GetShiftDecimal");
}
fmi3Status fmi3GetShiftFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t n, fmi3UInt64 c[],
                                fmi3UInt64 r[]) {
    (void)vr; (void)n; (void)c; (void)r; return unsupported(instance, "fmi3GetShiftFraction");
}
fmi3Status fmi3SetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t n, const fmi3Float64 i[]) {
    (void)vr; (void)n; (void)i; return unsupported(instance, "fmi3SetIntervalDecimal");
}
fmi3Status fmi3SetIntervalFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t n, const fmi3UInt64 c[],
                                   const fmi3UInt64 r[]) {
    (void)vr; (void)n; (void)c; (void)r; return unsupported(instance, "fmi3SetIntervalFraction");
}
fmi3Status fmi3SetShiftDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t n, const fmi3Float64 s[]) {
    (void)vr; (void)n; (void)s; return unsupported(instance, "fmi3SetShiftDecimal");
}
fmi3Status fmi3SetShiftFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t n, const fmi3UInt64 c[],
                                const fmi3UInt64 r[]) {
    (void)vr; (void)n; (void)c; (void)r; return unsupported(instance, "fmi3SetShiftFraction");
}
fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance) { return unsupported(instance, "fmi3EvaluateDiscreteStates"); }
fmi3Status fmi3EnterStepMode(fmi3Instance instance) {
    return unsupported(instance, "fmi3EnterStepMode (no event mode: hasEventMode = false)");
}
fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                                    const fmi3Int32 orders[], fmi3Float64 values[], size_t nValues) {
    (void)vr; (void)n; (void)orders; (void)values; (void)nValues;
    return unsupported(instance, "fmi3GetOutputDerivatives");
}
#if INTERFACE_CS
fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 t, fmi3Float64 h, fmi3Boolean noSet, fmi3Boolean *ev,
                      fmi3Boolean *term, fmi3Boolean *early, fmi3Float64 *last) {
    Status s;
    GET_INSTANCE("fmi3DoStep", RUNNING)
    (void)noSet;
    s = csDoStep(m, "fmi3DoStep", t, h);
    if (ev) *ev = fmi3False;
    if (term) *term = fmi3False;
    if (early) *early = fmi3False;
    if (last) *last = m->time;
    if (s == Fatal) { m->state = ModelError; return fmi3Error; }
    return (fmi3Status)s;
}
#else
fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 t, fmi3Float64 h, fmi3Boolean noSet, fmi3Boolean *ev,
                      fmi3Boolean *term, fmi3Boolean *early, fmi3Float64 *last) {
    (void)t; (void)h; (void)noSet; (void)ev; (void)term; (void)early; (void)last;
    return unsupported(instance, "fmi3DoStep");
}
#endif
fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference clockReference, fmi3Float64 activationTime) {
    (void)clockReference; (void)activationTime;
    return unsupported(instance, "fmi3ActivateModelPartition");
}

#if INTERFACE_CS
/* ------------------------------------------------------------------ Model Exchange functions: not in a CS FMU */
fmi3Status fmi3EnterEventMode(fmi3Instance instance) { return unsupported(instance, "fmi3EnterEventMode"); }
fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *a, fmi3Boolean *b, fmi3Boolean *c,
                                    fmi3Boolean *d, fmi3Boolean *e, fmi3Float64 *f) {
    (void)a; (void)b; (void)c; (void)d; (void)e; (void)f; return unsupported(instance, "fmi3UpdateDiscreteStates");
}
fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance) { return unsupported(instance, "fmi3EnterContinuousTimeMode"); }
fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance, fmi3Boolean n, fmi3Boolean *e, fmi3Boolean *t) {
    (void)n; (void)e; (void)t; return unsupported(instance, "fmi3CompletedIntegratorStep");
}
fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time) { (void)time; return unsupported(instance, "fmi3SetTime"); }
fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 x[], size_t nx) {
    (void)x; (void)nx; return unsupported(instance, "fmi3SetContinuousStates");
}
fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 x[], size_t nx) {
    (void)x; (void)nx; return unsupported(instance, "fmi3GetContinuousStates");
}
fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 dx[], size_t nx) {
    (void)dx; (void)nx; return unsupported(instance, "fmi3GetContinuousStateDerivatives");
}
fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[], size_t nx) {
    (void)nominals; (void)nx; return unsupported(instance, "fmi3GetNominalsOfContinuousStates");
}
fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 eventIndicators[], size_t n) {
    (void)eventIndicators; (void)n; return unsupported(instance, "fmi3GetEventIndicators");
}
#else
/* ------------------------------------------------------------------ events */
fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation, fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged, fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime) {
    int changed;
    GET_INSTANCE("fmi3UpdateDiscreteStates", EventMode)
    changed = meEvent(m);   /* moves gateTime to m->time; 1 if the right-hand side jumped */
    if (discreteStatesNeedUpdate) *discreteStatesNeedUpdate = fmi3False;
    if (terminateSimulation) *terminateSimulation = fmi3False;
    if (nominalsOfContinuousStatesChanged) *nominalsOfContinuousStatesChanged = fmi3False;
    if (valuesOfContinuousStatesChanged) *valuesOfContinuousStatesChanged = changed ? fmi3True : fmi3False;
    if (nextEventTimeDefined) *nextEventTimeDefined = m->nextEventTimeDefined ? fmi3True : fmi3False;
    if (nextEventTime) *nextEventTime = m->nextEventTimeDefined ? m->nextEventTime : 0.0;
    return fmi3OK;
}

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance) {
    GET_INSTANCE("fmi3EnterContinuousTimeMode", EventMode)
    m->state = ContinuousTimeMode;
    return fmi3OK;
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode, fmi3Boolean *terminateSimulation) {
    GET_INSTANCE("fmi3CompletedIntegratorStep", ContinuousTimeMode)
    (void)noSetFMUStatePriorToCurrentPoint;
    if (enterEventMode) *enterEventMode = fmi3False;
    if (terminateSimulation) *terminateSimulation = fmi3False;
    return fmi3OK;
}

fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time) {
    GET_INSTANCE("fmi3SetTime", EventMode | ContinuousTimeMode)
    if (!isfinite(time)) { logError(m, "fmi3SetTime: time is not finite"); return fmi3Error; }
    /* An integrator may evaluate past the next time event (CVode overshoots and interpolates):
       the segments stay those selected at the last event, i.e. the left-hand pieces extended. */
    m->time = time;
    m->dirty = 1;
    return fmi3OK;
}

fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 x[], size_t nx) {
    GET_INSTANCE("fmi3SetContinuousStates", EventMode | ContinuousTimeMode)
    return (fmi3Status)meSetStates(m, "fmi3SetContinuousStates", x, nx);
}

fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 x[], size_t nx) {
    GET_INSTANCE("fmi3GetContinuousStates", AFTER_INIT)
    return (fmi3Status)meGetStates(m, "fmi3GetContinuousStates", x, nx);
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 dx[], size_t nx) {
    GET_INSTANCE("fmi3GetContinuousStateDerivatives", AFTER_INIT)
    return (fmi3Status)meGetDerivatives(m, "fmi3GetContinuousStateDerivatives", dx, nx);
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[], size_t nx) {
    GET_INSTANCE("fmi3GetNominalsOfContinuousStates", AFTER_INIT)
    return (fmi3Status)meNominals(m, "fmi3GetNominalsOfContinuousStates", nominals, nx);
}

fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 eventIndicators[], size_t n) {
    GET_INSTANCE("fmi3GetEventIndicators", AFTER_INIT)
    (void)eventIndicators;
    if (n != 0) { logError(m, "fmi3GetEventIndicators: %s has no event indicators, got n = %zu", MODEL_IDENTIFIER, n); return fmi3Error; }
    return fmi3OK;
}
#endif

/* ------------------------------------------------------------------ sizes (CS: no continuous states) */
#if INTERFACE_CS
#define N_CONTINUOUS 0
#else
#define N_CONTINUOUS NX
#endif

static fmi3Status count(fmi3Instance instance, const char *f, size_t *n, size_t value) {
    ModelInstance *m = (ModelInstance *)instance;
    if (!m) return fmi3Error;
    if (!n) { logError(m, "%s: NULL pointer", f); return fmi3Error; }
    *n = value;
    return fmi3OK;
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t *n) {
    return count(instance, "fmi3GetNumberOfEventIndicators", n, 0);
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t *n) {
    return count(instance, "fmi3GetNumberOfContinuousStates", n, N_CONTINUOUS);
}
