/* fmu_vars.h -- the FMU's variables (fmu/fmu_vars.c): one table built from
 * the model, read by the modelDescription.xml writer (fmu/mkmd.c) and by
 * the FMU (fmu/fmu.c), so that value references cannot disagree. */
#ifndef MSK_FMU_VARS_H
#define MSK_FMU_VARS_H

#include "msk.h"

#include <stdint.h>

enum { FV_REAL = 0, FV_BOOL };
enum {
	/* Real parameters */
	FV_STEP, FV_Q0, FV_F0S,
	/* Real inputs */
	FV_EXC, FV_GEXC,
	/* Real outputs */
	FV_Q, FV_QD, FV_ACT, FV_LM, FV_FT, FV_LIGF,
	/* Boolean parameters */
	FV_FAST, FV_FREE, FV_PASSIVE
};

typedef struct fmu_var {
	char name[2 * MSK_NAME + 32];
	int type;               /* FV_REAL, FV_BOOL */
	int kind;               /* FV_* above */
	int idx;                /* coordinate, muscle, group or ligament index */
	unsigned vr;            /* value reference (per type) */
	double start;           /* parameters and inputs */
	const char *unit;       /* Real: unit or NULL */
	const char *desc;
} fmu_var;

/* The variables of model m in their order in modelDescription.xml; *n set.
 * NULL when out of memory.  free() the result. */
fmu_var *fmu_vars(const msk_model *m, int *n);
/* FNV-1a hash of the bytes of file path as the FMU's GUID
 * ("{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}", 39 bytes with the NUL). 0 or -1. */
int fmu_guid(const char *path, char guid[39]);

#define FMU_STEP_DEFAULT 0.001

#endif
