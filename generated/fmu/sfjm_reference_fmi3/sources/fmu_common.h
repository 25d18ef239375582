/* fmu_common.h: the instance, logging and variable access shared by every sfjm FMU.
 *
 * Written once (codegen/fmu/templates), copied unchanged into each FMU's sources.
 * The per-FMU config.h defines the value references, the variable table VAR_INFO,
 * the work sizes of the CasADi functions and the fixed solver step; the per-FMU
 * model.c defines the model hooks: model_initialize, model_update and, for
 * co-simulation (INTERFACE_CS 1), model_step (one whole sample) and, with SUBSTEPS 1,
 * model_substep (a part of a sample); for model exchange model_next_event, model_event and,
 * with HAS_DIRECTIONAL 1, model_directional.  Everything here is static: the only symbols a
 * built FMU exports are the fmi2* / fmi3* functions of the glue (fmi2.c / fmi3.c).
 */
#ifndef SFJM_FMU_COMMON_H
#define SFJM_FMU_COMMON_H

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef enum { OK = 0, Warning = 1, Discard = 2, Error = 3, Fatal = 4 } Status;

/* instance states (bit masks, so a function can list the states it is allowed in) */
typedef enum {
    StartAndEnd = 1 << 0,
    Instantiated = 1 << 1,
    InitializationMode = 1 << 2,
    EventMode = 1 << 3,
    ContinuousTimeMode = 1 << 4,
    StepComplete = 1 << 5,
    Terminated = 1 << 6,
    ModelError = 1 << 7
} ModelState;

typedef enum { TYPE_FLOAT64 = 1, TYPE_BOOLEAN = 2 } VarType;

typedef struct {
    const char *name;   /* NULL: no variable has this value reference */
    VarType type;
    int settable;       /* mask of ModelState in which fmiXSet* may write it */
    double start;
    const char *kind;   /* causality/variability, for messages */
    double guard;       /* > 0: a guarded input (accepted with a warning when not finite or |v| > guard) */
} VarInfo;

static const VarInfo VAR_INFO[N_VR] = VAR_TABLE;  /* config.h */

struct ModelInstance;
typedef void (*LogFn)(struct ModelInstance *m, Status status, const char *category, const char *message);

typedef struct ModelInstance {
    char *instanceName;
    int loggingOn;
    ModelState state;
    double time;
    double sample;              /* co-simulation: the integer sample counter k (time = k * FIXED_SOLVER_STEP + tau) */
    double tau;                 /* co-simulation: time since sample k (0 on the sample grid; < FIXED_SOLVER_STEP) */
    double startTime;
    double stopTime;
    int stopTimeDefined;
    LogFn log;
    const void *callbacks;      /* FMI 2: fmi2CallbackFunctions*; FMI 3: log callback */
    void *environment;          /* FMI 3: instance environment */
    int dirty;                  /* calculated variables must be recomputed */
    /* model exchange */
    double gateTime;            /* time of the last event: selects the active scenario segments */
    int nextEventTimeDefined;
    double nextEventTime;
    int valuesOfContinuousStatesChanged;
    /* values of all variables, indexed by value reference (Booleans as 0/1) */
    double v[N_VR];
    /* CasADi work memory */
    const casadi_real *arg[SZ_ARG];
    casadi_real *res[SZ_RES];
    casadi_int iw[SZ_IW + 1];
    casadi_real w[SZ_W + 1];
} ModelInstance;

static const char *stateName(ModelState s) {
    switch (s) {
    case StartAndEnd: return "StartAndEnd";
    case Instantiated: return "Instantiated";
    case InitializationMode: return "InitializationMode";
    case EventMode: return "EventMode";
    case ContinuousTimeMode: return "ContinuousTimeMode";
    case StepComplete: return "StepComplete";
    case Terminated: return "Terminated";
    case ModelError: return "Error";
    }
    return "?";
}

static void sfjmLog(ModelInstance *m, Status status, const char *category, const char *fmt, ...) {
    char buf[1024];
    va_list ap;
    size_t i;
    if (!m || !m->log) return;
    if (status < Warning && !m->loggingOn) return;   /* warnings and errors are always reported */
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    /* the FMI 2 logger treats the message as a format string: neutralise '%' */
    for (i = 0; buf[i]; i++) if (buf[i] == '%') buf[i] = '#';
    m->log(m, status, category, buf);
}

#define logError(m, ...) sfjmLog((m), Error, "logStatusError", __VA_ARGS__)
#define logWarning(m, ...) sfjmLog((m), Warning, "logStatusWarning", __VA_ARGS__)
#define logEvent(m, ...) sfjmLog((m), OK, "logEvents", __VA_ARGS__)

/* Is the instance in one of the states of `mask`?  Otherwise log and return 0. */
static int allowedIn(ModelInstance *m, const char *f, int mask) {
    if (!m) return 0;
    if (m->state & mask) return 1;
    logError(m, "%s: illegal call sequence: not allowed in state %s", f, stateName(m->state));
    return 0;
}

static void setStartValues(ModelInstance *m) {
    int vr;
    for (vr = 0; vr < N_VR; vr++) m->v[vr] = VAR_INFO[vr].start;
    m->dirty = 1;
}

static int checkVR(ModelInstance *m, const char *f, unsigned vr, VarType type) {
    if (vr >= (unsigned)N_VR || VAR_INFO[vr].name == NULL) {
        logError(m, "%s: unknown value reference %u", f, vr);
        return 0;
    }
    if (VAR_INFO[vr].type != type) {
        logError(m, "%s: variable %s (value reference %u) has another type", f, VAR_INFO[vr].name, vr);
        return 0;
    }
    return 1;
}

static Status model_update(ModelInstance *m);

static Status getValues(ModelInstance *m, const char *f, VarType type, const unsigned *vr, size_t n,
                        double *out) {
    size_t i;
    if (!allowedIn(m, f, InitializationMode | EventMode | ContinuousTimeMode | StepComplete | Terminated))
        return Error;
    if (n > 0 && (!vr || !out)) { logError(m, "%s: NULL array", f); return Error; }
    for (i = 0; i < n; i++) if (!checkVR(m, f, vr[i], type)) return Error;
    if (m->dirty) {
        if (model_update(m) != OK) return Error;
        m->dirty = 0;
    }
    for (i = 0; i < n; i++) out[i] = m->v[vr[i]];
    return OK;
}

static Status setValues(ModelInstance *m, const char *f, VarType type, const unsigned *vr, size_t n,
                        const double *in) {
    size_t i;
    Status status = OK;
    if (!allowedIn(m, f, Instantiated | InitializationMode | EventMode | ContinuousTimeMode | StepComplete))
        return Error;
    if (n > 0 && (!vr || !in)) { logError(m, "%s: NULL array", f); return Error; }
    for (i = 0; i < n; i++) {
        if (!checkVR(m, f, vr[i], type)) return Error;
        if (!(VAR_INFO[vr[i]].settable & m->state)) {
            logError(m, "%s: variable %s (value reference %u, %s) cannot be set in state %s", f,
                     VAR_INFO[vr[i]].name, vr[i], VAR_INFO[vr[i]].kind, stateName(m->state));
            return Error;
        }
        if (type == TYPE_FLOAT64 && VAR_INFO[vr[i]].guard > 0.0) {
            double g = VAR_INFO[vr[i]].guard;
            if (!(in[i] <= g && in[i] >= -g)) {  /* stored: the model holds its output and state (guard) */
                logWarning(m, "%s: input %s = %g is not finite or outside |%s| <= %g: the controller keeps its "
                           "state and holds its last good command while it stays bad", f, VAR_INFO[vr[i]].name,
                           in[i], VAR_INFO[vr[i]].name, g);
                status = Warning;
            }
            continue;
        }
        if (type == TYPE_FLOAT64 && !isfinite(in[i])) {
            logError(m, "%s: value of %s (value reference %u) is not finite", f, VAR_INFO[vr[i]].name, vr[i]);
            return Error;
        }
    }
    for (i = 0; i < n; i++) m->v[vr[i]] = in[i];
    m->dirty = 1;
    return status;
}

/* Evaluate a CasADi-generated function with the instance's work memory. */
typedef int (*CasadiFn)(const casadi_real **arg, casadi_real **res, casadi_int *iw, casadi_real *w, int mem);

static Status callCasadi(ModelInstance *m, CasadiFn f, const char *name) {
    if (f(m->arg, m->res, m->iw, m->w, 0) != 0) {
        logError(m, "CasADi function %s failed", name);
        return Error;
    }
    return OK;
}

/* ------------------------------------------------------------------ life cycle (both FMI versions) */
static void instanceFree(ModelInstance *m) {
    if (!m) return;
    free(m->instanceName);
    free(m);
}

#if INTERFACE_CS
static Status csStart(ModelInstance *m, const char *f, double startTime);
#endif

/* start and stop time of the experiment (CS: the start time must be a sample instant) */
static Status startExperiment(ModelInstance *m, const char *f, double startTime, int stopTimeDefined, double stopTime) {
    if (!isfinite(startTime) || (stopTimeDefined && !(stopTime >= startTime))) {
        logError(m, "%s: invalid start/stop time", f);
        return Error;
    }
#if INTERFACE_CS
    if (csStart(m, f, startTime) != OK) return Error;
#else
    m->startTime = startTime;
    m->time = startTime;
#endif
    m->gateTime = m->time;
    m->stopTimeDefined = stopTimeDefined ? 1 : 0;
    m->stopTime = stopTime;
    return OK;
}

/* ------------------------------------------------------------------ FMU state (get / set / serialize)
 * A snapshot is a copy of everything that evolves (mode, times, sample counter, all variable values);
 * not the instance name, the callbacks or the CasADi work memory.  Serialized, it is these bytes: a
 * state can be restored into any instance of the same FMU (same instantiation token, same build). */
#define SNAPSHOT_MAGIC 0x53464a4du  /* "SFJM" */

typedef struct {
    unsigned magic;
    unsigned size;
    char token[48];
    ModelState state;
    double time, sample, tau, startTime, stopTime, gateTime, nextEventTime;
    int stopTimeDefined, dirty, nextEventTimeDefined, valuesOfContinuousStatesChanged;
    double v[N_VR];
} Snapshot;

static void snapshotFill(const ModelInstance *m, Snapshot *s) {
    memset(s, 0, sizeof *s);
    s->magic = SNAPSHOT_MAGIC;
    s->size = (unsigned)sizeof *s;
    strncpy(s->token, INSTANTIATION_TOKEN, sizeof s->token - 1);
    s->state = m->state;
    s->time = m->time; s->sample = m->sample; s->tau = m->tau; s->startTime = m->startTime;
    s->stopTime = m->stopTime; s->gateTime = m->gateTime; s->nextEventTime = m->nextEventTime;
    s->stopTimeDefined = m->stopTimeDefined; s->dirty = m->dirty;
    s->nextEventTimeDefined = m->nextEventTimeDefined;
    s->valuesOfContinuousStatesChanged = m->valuesOfContinuousStatesChanged;
    memcpy(s->v, m->v, sizeof s->v);
}

static int snapshotValid(ModelInstance *m, const char *f, const Snapshot *s) {
    if (!s) { logError(m, "%s: NULL FMU state", f); return 0; }
    if (s->magic != SNAPSHOT_MAGIC || s->size != (unsigned)sizeof *s
        || strncmp(s->token, INSTANTIATION_TOKEN, sizeof s->token) != 0) {
        logError(m, "%s: not an FMU state of %s %s", f, MODEL_IDENTIFIER, INSTANTIATION_TOKEN);
        return 0;
    }
    return 1;
}

static void snapshotApply(ModelInstance *m, const Snapshot *s) {
    m->state = s->state;
    m->time = s->time; m->sample = s->sample; m->tau = s->tau; m->startTime = s->startTime;
    m->stopTime = s->stopTime; m->gateTime = s->gateTime; m->nextEventTime = s->nextEventTime;
    m->stopTimeDefined = s->stopTimeDefined; m->dirty = 1;
    m->nextEventTimeDefined = s->nextEventTimeDefined;
    m->valuesOfContinuousStatesChanged = s->valuesOfContinuousStatesChanged;
    memcpy(m->v, s->v, sizeof m->v);
}

/* get: into *state (allocated on first use, overwritten after) */
static Status stateGet(ModelInstance *m, const char *f, void **state) {
    if (!state) { logError(m, "%s: NULL pointer", f); return Error; }
    if (!*state) {
        *state = calloc(1, sizeof(Snapshot));
        if (!*state) { logError(m, "%s: out of memory", f); return Error; }
    } else if (!snapshotValid(m, f, (const Snapshot *)*state)) {
        return Error;
    }
    snapshotFill(m, (Snapshot *)*state);
    return OK;
}

static Status stateSet(ModelInstance *m, const char *f, const void *state) {
    if (!snapshotValid(m, f, (const Snapshot *)state)) return Error;
    snapshotApply(m, (const Snapshot *)state);
    return OK;
}

static Status stateFree(ModelInstance *m, const char *f, void **state) {
    if (!state) { logError(m, "%s: NULL pointer", f); return Error; }
    free(*state);
    *state = NULL;
    return OK;
}

static Status stateSerialize(ModelInstance *m, const char *f, const void *state, unsigned char *bytes, size_t n) {
    if (!snapshotValid(m, f, (const Snapshot *)state)) return Error;
    if (!bytes || n != sizeof(Snapshot)) {
        logError(m, "%s: buffer of %zu bytes, the serialized state has %zu", f, n, sizeof(Snapshot));
        return Error;
    }
    memcpy(bytes, state, sizeof(Snapshot));
    return OK;
}

static Status stateDeserialize(ModelInstance *m, const char *f, const unsigned char *bytes, size_t n, void **state) {
    Snapshot tmp;
    if (!bytes || !state || n != sizeof(Snapshot)) {
        logError(m, "%s: %zu bytes, a serialized state of %s has %zu", f, n, MODEL_IDENTIFIER, sizeof(Snapshot));
        return Error;
    }
    memcpy(&tmp, bytes, sizeof tmp);
    if (!snapshotValid(m, f, &tmp)) return Error;
    if (!*state) {
        *state = calloc(1, sizeof(Snapshot));
        if (!*state) { logError(m, "%s: out of memory", f); return Error; }
    }
    memcpy(*state, &tmp, sizeof tmp);
    return OK;
}

#if INTERFACE_CS
/* ------------------------------------------------------------------ co-simulation stepping
 * Whole samples: an integer sample counter k (exact in a double up to 2^53), t_k = k * FIXED_SOLVER_STEP
 * (never t += dt), model_step runs one sample.  With SUBSTEPS 1 any step is accepted: the step is cut at
 * the sample instants; a piece shorter than a sample runs model_substep (the plant: an RK4 step of that
 * length; a sampled model: its sample when leaving a sample instant, outputs held in between). */
static Status model_step(ModelInstance *m);
#if SUBSTEPS
static Status model_substep(ModelInstance *m, double h);
#endif

static double stepTolerance(double t) { return 1e-9 * (fabs(t) > 1.0 ? fabs(t) : 1.0); }

/* OK / Warning: done; Error: refused (nothing changed); Fatal: the model failed (instance unusable) */
static Status csDoStep(ModelInstance *m, const char *f, double t, double h) {
    double nf;
    long k, n;
    int warned = 0;
    Status s;
    if (!(h > 0.0) || !isfinite(h)) {
        logError(m, "%s: communication step size %g must be > 0", f, h);
        return Error;
    }
    if (fabs(t - m->time) > stepTolerance(m->time)) {
        logError(m, "%s: currentCommunicationPoint %.17g differs from the FMU time %.17g", f, t, m->time);
        return Error;
    }
    nf = h / FIXED_SOLVER_STEP;
    n = lround(nf);
    if (m->tau == 0.0 && n >= 1 && fabs(nf - (double)n) <= 1e-6) {  /* whole samples */
        for (k = 0; k < n; k++) {
            s = model_step(m);
            if (s > Warning) return Fatal;
            if (s == Warning) warned = 1;
            m->sample = m->sample + 1.0;
            m->time = m->sample * FIXED_SOLVER_STEP;
        }
        m->dirty = 1;
        return warned ? Warning : OK;
    }
#if SUBSTEPS
    {
        double end = m->time + h, tol = stepTolerance(end);
        while (end - m->time > tol) {
            double grid = (m->sample + 1.0) * FIXED_SOLVER_STEP;
            int whole = m->tau == 0.0 && grid <= end + tol;
            double t1 = grid <= end + tol ? grid : end;
            s = whole ? model_step(m) : model_substep(m, t1 - m->time);
            if (s > Warning) return Fatal;
            if (s == Warning) warned = 1;
            if (t1 == grid) {
                m->sample = m->sample + 1.0;
                m->tau = 0.0;
                m->time = m->sample * FIXED_SOLVER_STEP;
            } else {
                m->tau = t1 - m->sample * FIXED_SOLVER_STEP;
                m->time = t1;
            }
        }
        m->dirty = 1;
        return warned ? Warning : OK;
    }
#else
    logError(m, "%s: communication step size %.17g is not a positive multiple of the fixed step %.17g s (this "
                "FMU runs whole samples only)", f, h, FIXED_SOLVER_STEP);
    return Error;
#endif
}

/* the start time must be a sample instant */
static Status csStart(ModelInstance *m, const char *f, double startTime) {
    m->sample = floor(startTime / FIXED_SOLVER_STEP + 0.5);
    if (fabs(m->sample * FIXED_SOLVER_STEP - startTime) > stepTolerance(startTime)) {
        logError(m, "%s: start time %.17g is not a multiple of the fixed step %.17g s", f, startTime,
                 FIXED_SOLVER_STEP);
        m->sample = 0.0;
        return Error;
    }
    m->tau = 0.0;
    m->startTime = m->sample * FIXED_SOLVER_STEP;
    m->time = m->startTime;
    return OK;
}
#else
/* ------------------------------------------------------------------ model exchange */
static double model_next_event(ModelInstance *m, double after);
static int model_event(ModelInstance *m);
#if HAS_DIRECTIONAL
static Status model_directional(ModelInstance *m, const unsigned *unknowns, size_t nUnknowns, const unsigned *knowns,
                                size_t nKnowns, const double *seed, double *sensitivity);
#endif

static Status meSetStates(ModelInstance *m, const char *f, const double *x, size_t nx) {
    size_t i;
    if (nx != NX || !x) { logError(m, "%s: expected %d states, got %zu", f, NX, nx); return Error; }
    for (i = 0; i < NX; i++) {
        if (!isfinite(x[i])) { logError(m, "%s: state %zu is not finite", f, i); return Error; }
    }
    for (i = 0; i < NX; i++) m->v[STATE_VR[i]] = x[i];
    m->dirty = 1;
    return OK;
}

static Status meGetStates(ModelInstance *m, const char *f, double *x, size_t nx) {
    size_t i;
    if (nx != NX || !x) { logError(m, "%s: expected %d states, got %zu", f, NX, nx); return Error; }
    for (i = 0; i < NX; i++) x[i] = m->v[STATE_VR[i]];
    return OK;
}

static Status meGetDerivatives(ModelInstance *m, const char *f, double *dx, size_t nx) {
    size_t i;
    if (nx != NX || !dx) { logError(m, "%s: expected %d states, got %zu", f, NX, nx); return Error; }
    if (m->dirty) {
        if (model_update(m) != OK) return Error;
        m->dirty = 0;
    }
    for (i = 0; i < NX; i++) dx[i] = m->v[DER_VR[i]];
    return OK;
}

static Status meNominals(ModelInstance *m, const char *f, double *nominals, size_t nx) {
    size_t i;
    if (nx != NX || !nominals) { logError(m, "%s: expected %d states, got %zu", f, NX, nx); return Error; }
    for (i = 0; i < NX; i++) nominals[i] = STATE_NOMINAL[i];
    return OK;
}

/* an event at m->time: select the segments of [time, next event); returns 1 if a switch time was crossed */
static int meEvent(ModelInstance *m) {
    int changed = model_event(m);   /* moves gateTime to m->time */
    m->nextEventTime = model_next_event(m, m->time);
    m->nextEventTimeDefined = isfinite(m->nextEventTime) ? 1 : 0;
    m->dirty = 1;
    if (changed) logEvent(m, "time event at t = %.17g: scenario segments switched", m->time);
    return changed;
}

static Status meDirectional(ModelInstance *m, const char *f, const unsigned *unknowns, size_t nUnknowns,
                            const unsigned *knowns, size_t nKnowns, const double *seed, double *sensitivity) {
#if HAS_DIRECTIONAL
    if ((nUnknowns > 0 && (!unknowns || !sensitivity)) || (nKnowns > 0 && (!knowns || !seed))) {
        logError(m, "%s: NULL array", f);
        return Error;
    }
    return model_directional(m, unknowns, nUnknowns, knowns, nKnowns, seed, sensitivity);
#else
    (void)unknowns; (void)nUnknowns; (void)knowns; (void)nKnowns; (void)seed; (void)sensitivity;
    logError(m, "%s: not supported by %s", f, MODEL_IDENTIFIER);
    return Error;
#endif
}
#endif

#endif /* SFJM_FMU_COMMON_H */
