/* SPDX-License-Identifier: BSD-2-Clause */
/* fmu3.c -- the FMI 3.0 co-simulation interface of the FMU (make fmu:
 * build/fmu/msk3.fmu; man/msk-fmu.7), over the FMI 2.0 functions of
 * fmu.c in the same msk.so: one implementation, two interfaces.
 *
 * FMI 3.0 gives every variable one value reference across types; the
 * model description (mkmd -3) numbers the Float64 variables as FMI 2.0's
 * Reals (0 .. nr-1), the Booleans after them (nr + FMI 2.0's Boolean
 * reference) and the independent variable time last (nr + nb).  The
 * logger adapter turns FMI 2.0's format-style messages (fmu.c doubles '%')
 * back into plain text for fmi3LogMessageCallback.  Event mode, model
 * exchange, scheduled execution, clocks and the integer, string and binary
 * types are not provided (the model has no such variables): those calls
 * are fmi3Error with a logged message. */
#include "fmi2Functions.h"
#include "fmi3Functions.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int fmu_counts(fmi2Component c, int *nr, int *nb);   /* fmu.c */

typedef struct inst3 {
	fmi2Component c;
	fmi3InstanceEnvironment env;
	fmi3LogMessageCallback log;
	fmi2CallbackFunctions cb;
	int nr, nb;             /* FMI 2.0's Real and Boolean variables */
} inst3;

/* fmu.c's messages start with the FMI 2.0 function's name: the FMI 3.0
 * one the host called instead */
static const char *const names[][2] = {
	{ "fmi2GetReal", "fmi3GetFloat64" }, { "fmi2SetReal", "fmi3SetFloat64" },
	{ "fmi2GetBoolean", "fmi3GetBoolean" }, { "fmi2SetBoolean", "fmi3SetBoolean" },
	{ "fmi2Instantiate", "fmi3InstantiateCoSimulation" }, { "fmi2SetupExperiment", "fmi3EnterInitializationMode" },
	{ "fmi2EnterInitializationMode", "fmi3EnterInitializationMode" }, { "fmi2ExitInitializationMode", "fmi3ExitInitializationMode" },
	{ "fmi2DoStep", "fmi3DoStep" }, { "fmi2GetFMUstate", "fmi3GetFMUState" }, { "fmi2SetFMUstate", "fmi3SetFMUState" },
	{ "fmi2SerializedFMUstateSize", "fmi3SerializedFMUStateSize" }, { "fmi2SerializeFMUstate", "fmi3SerializeFMUState" },
	{ "fmi2DeSerializeFMUstate", "fmi3DeserializeFMUState" }, { "fmi2GetRealStatus", "fmi3GetFloat64" },
};

static void adapter(fmi2ComponentEnvironment env, fmi2String name, fmi2Status st, fmi2String cat, fmi2String fmt, ...)
{
	inst3 *w = env;
	char buf[2400], out[2500];
	const char *rest = buf, *fn = NULL;
	size_t k;
	va_list ap;
	(void)name;
	if (!w || !w->log) return;
	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	for (k = 0; k < sizeof names / sizeof names[0]; k++) {
		size_t L = strlen(names[k][0]);
		if (!strncmp(buf, names[k][0], L) && buf[L] == ':') { fn = names[k][1]; rest = buf + L; break; }
	}
	snprintf(out, sizeof out, "%s%s", fn ? fn : "", rest);
	w->log(w->env, (fmi3Status)st, cat, out);
}

static fmi3Status say(fmi3Instance i, const char *fn, const char *msg)
{
	inst3 *w = i;
	if (w && w->log) {
		char buf[400];
		snprintf(buf, sizeof buf, "%s: %s", fn, msg);
		w->log(w->env, fmi3Error, "logStatusError", buf);
	}
	return fmi3Error;
}

const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance i, fmi3Boolean on, size_t n, const fmi3String cat[])
{
	return i ? (fmi3Status)fmi2SetDebugLogging(((inst3 *)i)->c, on, n, cat) : fmi3Error;
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String name, fmi3String token, fmi3String res, fmi3Boolean visible,
                                         fmi3Boolean logging, fmi3Boolean eventMode, fmi3Boolean earlyReturn,
                                         const fmi3ValueReference req[], size_t nreq, fmi3InstanceEnvironment env,
                                         fmi3LogMessageCallback log, fmi3IntermediateUpdateCallback upd)
{
	inst3 *w = calloc(1, sizeof *w);
	(void)earlyReturn; (void)req; (void)nreq; (void)upd;
	if (!w) return NULL;
	w->env = env; w->log = log;
	w->cb.logger = adapter;
	w->cb.componentEnvironment = w;
	if (eventMode) { say(w, "fmi3InstantiateCoSimulation", "event mode is not supported (hasEventMode = false)"); free(w); return NULL; }
	if (!(w->c = fmi2Instantiate(name, fmi2CoSimulation, token, res, &w->cb, visible, logging))) { free(w); return NULL; }
	fmu_counts(w->c, &w->nr, &w->nb);
	return w;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String name, fmi3String token, fmi3String res, fmi3Boolean visible,
                                          fmi3Boolean logging, fmi3InstanceEnvironment env, fmi3LogMessageCallback log)
{
	(void)name; (void)token; (void)res; (void)visible; (void)logging;
	if (log) log(env, fmi3Error, "logStatusError", "fmi3InstantiateModelExchange: only co-simulation is provided");
	return NULL;
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String name, fmi3String token, fmi3String res, fmi3Boolean visible,
                                               fmi3Boolean logging, fmi3InstanceEnvironment env, fmi3LogMessageCallback log,
                                               fmi3ClockUpdateCallback cu, fmi3LockPreemptionCallback lp, fmi3UnlockPreemptionCallback up)
{
	(void)name; (void)token; (void)res; (void)visible; (void)logging; (void)cu; (void)lp; (void)up;
	if (log) log(env, fmi3Error, "logStatusError", "fmi3InstantiateScheduledExecution: only co-simulation is provided");
	return NULL;
}

void fmi3FreeInstance(fmi3Instance i)
{
	inst3 *w = i;
	if (!w) return;
	fmi2FreeInstance(w->c);
	free(w);
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance i, fmi3Boolean tolDef, fmi3Float64 tol, fmi3Float64 start,
                                       fmi3Boolean stopDef, fmi3Float64 stop)
{
	inst3 *w = i;
	fmi2Status st;
	if (!w) return fmi3Error;
	if ((st = fmi2SetupExperiment(w->c, tolDef, tol, start, stopDef, stop)) != fmi2OK) return (fmi3Status)st;
	return (fmi3Status)fmi2EnterInitializationMode(w->c);
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance i) { return i ? (fmi3Status)fmi2ExitInitializationMode(((inst3 *)i)->c) : fmi3Error; }
fmi3Status fmi3EnterEventMode(fmi3Instance i) { return say(i, "fmi3EnterEventMode", "event mode is not supported (hasEventMode = false)"); }
fmi3Status fmi3Terminate(fmi3Instance i) { return i ? (fmi3Status)fmi2Terminate(((inst3 *)i)->c) : fmi3Error; }

fmi3Status fmi3Reset(fmi3Instance i) { return i ? (fmi3Status)fmi2Reset(((inst3 *)i)->c) : fmi3Error; }

/* ---- values: Float64 = FMI 2.0's Reals, then the Booleans, then time ---- */

fmi3Status fmi3GetFloat64(fmi3Instance i, const fmi3ValueReference vr[], size_t n, fmi3Float64 v[], size_t nv)
{
	inst3 *w = i;
	size_t k;
	if (!w) return fmi3Error;
	if (nv != n) return say(i, "fmi3GetFloat64", "nValues differs from nValueReferences (the FMU has no arrays)");
	for (k = 0; k < n; k++) {
		fmi2Status st;
		if (vr[k] == (fmi3ValueReference)(w->nr + w->nb)) {
			fmi2Real t;
			if ((st = fmi2GetRealStatus(w->c, fmi2LastSuccessfulTime, &t)) != fmi2OK) return (fmi3Status)st;
			v[k] = t;
			continue;
		}
		if ((st = fmi2GetReal(w->c, &vr[k], 1, &v[k])) != fmi2OK) return (fmi3Status)st;
	}
	return fmi3OK;
}

fmi3Status fmi3SetFloat64(fmi3Instance i, const fmi3ValueReference vr[], size_t n, const fmi3Float64 v[], size_t nv)
{
	inst3 *w = i;
	size_t k;
	if (!w) return fmi3Error;
	if (nv != n) return say(i, "fmi3SetFloat64", "nValues differs from nValueReferences (the FMU has no arrays)");
	for (k = 0; k < n; k++)
		if (vr[k] == (fmi3ValueReference)(w->nr + w->nb)) return say(i, "fmi3SetFloat64", "time is the independent variable: not set");
	/* all at once: a rejected call changes nothing (fmu.c checks first) */
	return (fmi3Status)fmi2SetReal(w->c, vr, n, v);
}

fmi3Status fmi3GetBoolean(fmi3Instance i, const fmi3ValueReference vr[], size_t n, fmi3Boolean v[], size_t nv)
{
	inst3 *w = i;
	size_t k;
	if (!w) return fmi3Error;
	if (nv != n) return say(i, "fmi3GetBoolean", "nValues differs from nValueReferences (the FMU has no arrays)");
	for (k = 0; k < n; k++) {
		fmi2ValueReference r;
		fmi2Boolean b;
		fmi2Status st;
		if (vr[k] < (fmi3ValueReference)w->nr) return say(i, "fmi3GetBoolean", "not a Boolean value reference");
		r = vr[k] - (fmi3ValueReference)w->nr;
		if ((st = fmi2GetBoolean(w->c, &r, 1, &b)) != fmi2OK) return (fmi3Status)st;
		v[k] = b != fmi2False;
	}
	return fmi3OK;
}

fmi3Status fmi3SetBoolean(fmi3Instance i, const fmi3ValueReference vr[], size_t n, const fmi3Boolean v[], size_t nv)
{
	inst3 *w = i;
	fmi2ValueReference *r;
	fmi2Boolean *b;
	fmi3Status st;
	size_t k;
	if (!w) return fmi3Error;
	if (nv != n) return say(i, "fmi3SetBoolean", "nValues differs from nValueReferences (the FMU has no arrays)");
	for (k = 0; k < n; k++)
		if (vr[k] < (fmi3ValueReference)w->nr) return say(i, "fmi3SetBoolean", "not a Boolean value reference");
	r = malloc(sizeof *r * (n + 1));
	b = malloc(sizeof *b * (n + 1));
	if (!r || !b) { free(r); free(b); return say(i, "fmi3SetBoolean", "out of memory"); }
	for (k = 0; k < n; k++) { r[k] = vr[k] - (fmi3ValueReference)w->nr; b[k] = v[k] ? fmi2True : fmi2False; }
	st = (fmi3Status)fmi2SetBoolean(w->c, r, n, b);
	free(r); free(b);
	return st;
}

/* the types the model has no variables of */
static fmi3Status novar(fmi3Instance i, const char *fn, size_t n, const fmi3ValueReference vr[])
{
	char msg[120];
	if (!n) return i ? fmi3OK : fmi3Error;
	snprintf(msg, sizeof msg, "unknown value reference %u (the FMU has no variables of this type)", vr ? (unsigned)vr[0] : 0u);
	return say(i, fn, msg);
}
#define NOVAR(T, CT) \
	fmi3Status fmi3Get##T(fmi3Instance i, const fmi3ValueReference vr[], size_t n, CT v[], size_t nv) \
	{ (void)v; (void)nv; return novar(i, "fmi3Get" #T, n, vr); } \
	fmi3Status fmi3Set##T(fmi3Instance i, const fmi3ValueReference vr[], size_t n, const CT v[], size_t nv) \
	{ (void)v; (void)nv; return novar(i, "fmi3Set" #T, n, vr); }
NOVAR(Float32, fmi3Float32)
NOVAR(Int8, fmi3Int8)
NOVAR(UInt8, fmi3UInt8)
NOVAR(Int16, fmi3Int16)
NOVAR(UInt16, fmi3UInt16)
NOVAR(Int32, fmi3Int32)
NOVAR(UInt32, fmi3UInt32)
NOVAR(Int64, fmi3Int64)
NOVAR(UInt64, fmi3UInt64)
NOVAR(String, fmi3String)

fmi3Status fmi3GetBinary(fmi3Instance i, const fmi3ValueReference vr[], size_t n, size_t sz[], fmi3Binary v[], size_t nv)
{
	(void)sz; (void)v; (void)nv;
	return novar(i, "fmi3GetBinary", n, vr);
}
fmi3Status fmi3SetBinary(fmi3Instance i, const fmi3ValueReference vr[], size_t n, const size_t sz[], const fmi3Binary v[], size_t nv)
{
	(void)sz; (void)v; (void)nv;
	return novar(i, "fmi3SetBinary", n, vr);
}
fmi3Status fmi3GetClock(fmi3Instance i, const fmi3ValueReference vr[], size_t n, fmi3Clock v[]) { (void)v; return novar(i, "fmi3GetClock", n, vr); }
fmi3Status fmi3SetClock(fmi3Instance i, const fmi3ValueReference vr[], size_t n, const fmi3Clock v[]) { (void)v; return novar(i, "fmi3SetClock", n, vr); }

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance i, fmi3ValueReference vr, size_t *n)
{
	(void)vr; (void)n;
	return say(i, "fmi3GetNumberOfVariableDependencies", "not provided (the model structure lists no dependencies)");
}
fmi3Status fmi3GetVariableDependencies(fmi3Instance i, fmi3ValueReference dep, size_t ed[], fmi3ValueReference ind[],
                                       size_t ei[], fmi3DependencyKind k[], size_t n)
{
	(void)dep; (void)ed; (void)ind; (void)ei; (void)k; (void)n;
	return say(i, "fmi3GetVariableDependencies", "not provided (the model structure lists no dependencies)");
}

/* ---- state ---- */

fmi3Status fmi3GetFMUState(fmi3Instance i, fmi3FMUState *s) { return i ? (fmi3Status)fmi2GetFMUstate(((inst3 *)i)->c, s) : fmi3Error; }
fmi3Status fmi3SetFMUState(fmi3Instance i, fmi3FMUState s) { return i ? (fmi3Status)fmi2SetFMUstate(((inst3 *)i)->c, s) : fmi3Error; }
fmi3Status fmi3FreeFMUState(fmi3Instance i, fmi3FMUState *s) { return i ? (fmi3Status)fmi2FreeFMUstate(((inst3 *)i)->c, s) : fmi3Error; }
fmi3Status fmi3SerializedFMUStateSize(fmi3Instance i, fmi3FMUState s, size_t *n)
{
	return i ? (fmi3Status)fmi2SerializedFMUstateSize(((inst3 *)i)->c, s, n) : fmi3Error;
}
fmi3Status fmi3SerializeFMUState(fmi3Instance i, fmi3FMUState s, fmi3Byte b[], size_t n)
{
	return i ? (fmi3Status)fmi2SerializeFMUstate(((inst3 *)i)->c, s, (fmi2Byte *)b, n) : fmi3Error;
}
fmi3Status fmi3DeserializeFMUState(fmi3Instance i, const fmi3Byte b[], size_t n, fmi3FMUState *s)
{
	return i ? (fmi3Status)fmi2DeSerializeFMUstate(((inst3 *)i)->c, (const fmi2Byte *)b, n, s) : fmi3Error;
}

/* ---- not provided ---- */

fmi3Status fmi3GetDirectionalDerivative(fmi3Instance i, const fmi3ValueReference u[], size_t nu, const fmi3ValueReference k[],
                                        size_t nk, const fmi3Float64 s[], size_t ns, fmi3Float64 d[], size_t nd)
{
	(void)u; (void)nu; (void)k; (void)nk; (void)s; (void)ns; (void)d; (void)nd;
	return say(i, "fmi3GetDirectionalDerivative", "not provided");
}
fmi3Status fmi3GetAdjointDerivative(fmi3Instance i, const fmi3ValueReference u[], size_t nu, const fmi3ValueReference k[],
                                    size_t nk, const fmi3Float64 s[], size_t ns, fmi3Float64 d[], size_t nd)
{
	(void)u; (void)nu; (void)k; (void)nk; (void)s; (void)ns; (void)d; (void)nd;
	return say(i, "fmi3GetAdjointDerivative", "not provided");
}
fmi3Status fmi3EnterConfigurationMode(fmi3Instance i) { return say(i, "fmi3EnterConfigurationMode", "the FMU has no structural parameters"); }
fmi3Status fmi3ExitConfigurationMode(fmi3Instance i) { return say(i, "fmi3ExitConfigurationMode", "the FMU has no structural parameters"); }
fmi3Status fmi3GetIntervalDecimal(fmi3Instance i, const fmi3ValueReference vr[], size_t n, fmi3Float64 iv[], fmi3IntervalQualifier q[])
{
	(void)iv; (void)q;
	return novar(i, "fmi3GetIntervalDecimal", n, vr);
}
fmi3Status fmi3GetIntervalFraction(fmi3Instance i, const fmi3ValueReference vr[], size_t n, fmi3UInt64 c[], fmi3UInt64 r[], fmi3IntervalQualifier q[])
{
	(void)c; (void)r; (void)q;
	return novar(i, "fmi3GetIntervalFraction", n, vr);
}
fmi3Status fmi3GetShiftDecimal(fmi3Instance i, const fmi3ValueReference vr[], size_t n, fmi3Float64 s[]) { (void)s; return novar(i, "fmi3GetShiftDecimal", n, vr); }
fmi3Status fmi3GetShiftFraction(fmi3Instance i, const fmi3ValueReference vr[], size_t n, fmi3UInt64 c[], fmi3UInt64 r[])
{
	(void)c; (void)r;
	return novar(i, "fmi3GetShiftFraction", n, vr);
}
fmi3Status fmi3SetIntervalDecimal(fmi3Instance i, const fmi3ValueReference vr[], size_t n, const fmi3Float64 iv[]) { (void)iv; return novar(i, "fmi3SetIntervalDecimal", n, vr); }
fmi3Status fmi3SetIntervalFraction(fmi3Instance i, const fmi3ValueReference vr[], size_t n, const fmi3UInt64 c[], const fmi3UInt64 r[])
{
	(void)c; (void)r;
	return novar(i, "fmi3SetIntervalFraction", n, vr);
}
fmi3Status fmi3SetShiftDecimal(fmi3Instance i, const fmi3ValueReference vr[], size_t n, const fmi3Float64 s[]) { (void)s; return novar(i, "fmi3SetShiftDecimal", n, vr); }
fmi3Status fmi3SetShiftFraction(fmi3Instance i, const fmi3ValueReference vr[], size_t n, const fmi3UInt64 c[], const fmi3UInt64 r[])
{
	(void)c; (void)r;
	return novar(i, "fmi3SetShiftFraction", n, vr);
}
fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance i) { return say(i, "fmi3EvaluateDiscreteStates", "event mode is not supported"); }
fmi3Status fmi3UpdateDiscreteStates(fmi3Instance i, fmi3Boolean *a, fmi3Boolean *b, fmi3Boolean *c, fmi3Boolean *d, fmi3Boolean *e, fmi3Float64 *f)
{
	(void)a; (void)b; (void)c; (void)d; (void)e; (void)f;
	return say(i, "fmi3UpdateDiscreteStates", "event mode is not supported");
}

/* model exchange: not provided */
fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance i) { return say(i, "fmi3EnterContinuousTimeMode", "only co-simulation is provided"); }
fmi3Status fmi3CompletedIntegratorStep(fmi3Instance i, fmi3Boolean a, fmi3Boolean *b, fmi3Boolean *c)
{
	(void)a; (void)b; (void)c;
	return say(i, "fmi3CompletedIntegratorStep", "only co-simulation is provided");
}
fmi3Status fmi3SetTime(fmi3Instance i, fmi3Float64 t) { (void)t; return say(i, "fmi3SetTime", "only co-simulation is provided"); }
fmi3Status fmi3SetContinuousStates(fmi3Instance i, const fmi3Float64 x[], size_t n) { (void)x; (void)n; return say(i, "fmi3SetContinuousStates", "only co-simulation is provided"); }
fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance i, fmi3Float64 x[], size_t n) { (void)x; (void)n; return say(i, "fmi3GetContinuousStateDerivatives", "only co-simulation is provided"); }
fmi3Status fmi3GetEventIndicators(fmi3Instance i, fmi3Float64 x[], size_t n) { (void)x; (void)n; return say(i, "fmi3GetEventIndicators", "only co-simulation is provided"); }
fmi3Status fmi3GetContinuousStates(fmi3Instance i, fmi3Float64 x[], size_t n) { (void)x; (void)n; return say(i, "fmi3GetContinuousStates", "only co-simulation is provided"); }
fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance i, fmi3Float64 x[], size_t n) { (void)x; (void)n; return say(i, "fmi3GetNominalsOfContinuousStates", "only co-simulation is provided"); }
fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance i, size_t *n) { (void)n; return say(i, "fmi3GetNumberOfEventIndicators", "only co-simulation is provided"); }
fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance i, size_t *n) { (void)n; return say(i, "fmi3GetNumberOfContinuousStates", "only co-simulation is provided"); }
fmi3Status fmi3ActivateModelPartition(fmi3Instance i, fmi3ValueReference c, fmi3Float64 t) { (void)c; (void)t; return say(i, "fmi3ActivateModelPartition", "only co-simulation is provided"); }

/* ---- co-simulation ---- */

fmi3Status fmi3EnterStepMode(fmi3Instance i) { return say(i, "fmi3EnterStepMode", "event mode is not supported: the FMU is in step mode after fmi3ExitInitializationMode"); }

fmi3Status fmi3GetOutputDerivatives(fmi3Instance i, const fmi3ValueReference vr[], size_t n, const fmi3Int32 o[], fmi3Float64 v[], size_t nv)
{
	(void)vr; (void)n; (void)o; (void)v; (void)nv;
	return say(i, "fmi3GetOutputDerivatives", "not provided");
}

fmi3Status fmi3DoStep(fmi3Instance i, fmi3Float64 t, fmi3Float64 h, fmi3Boolean noPrior, fmi3Boolean *ev, fmi3Boolean *term,
                      fmi3Boolean *early, fmi3Float64 *last)
{
	inst3 *w = i;
	fmi2Status st;
	fmi2Real tl;
	if (!w) return fmi3Error;
	st = fmi2DoStep(w->c, t, h, noPrior);
	if (ev) *ev = 0;
	if (term) *term = st == fmi2Error;
	if (early) *early = 0;
	if (last && fmi2GetRealStatus(w->c, fmi2LastSuccessfulTime, &tl) == fmi2OK) *last = tl;
	return (fmi3Status)st;
}
