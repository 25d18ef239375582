/* fmu_common.h: the instance, logging and variable access shared by every sfjm FMU.
 *
 * Written once (codegen/fmu/templates), copied unchanged into each FMU's sources.
 * The per-FMU config.h defines the value references, the variable table VAR_INFO,
 * the work sizes of the CasADi functions and the fixed solver step; the per-FMU
 * model.c defines the model hooks (model_initialize, model_update, model_step /
 * model_next_event, model_event).  Everything here is static: the only symbols a
 * built FMU exports are the fmi2* / fmi3* functions of the glue.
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
    double sample;              /* co-simulation: the integer sample counter k (time = k * FIXED_SOLVER_STEP) */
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

#endif /* SFJM_FMU_COMMON_H */
