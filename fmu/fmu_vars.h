/* SPDX-License-Identifier: BSD-2-Clause */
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
	FV_FAST, FV_FREE, FV_PASSIVE,
	/* added later (value references after the ones above, so that those
	 * stay): Real input, Real parameters, Real outputs, Boolean parameters */
	FV_TAU,                 /* external joint torque on a coordinate (msk_sim_set_torque) */
	FV_FLOOR,               /* floor: idx 0 height (m), 1 rz, 2 rx (rad) */
	FV_GRF,                 /* per foot (idx / 9: 0 right, 1 left) force, centre of pressure, free moment (idx % 9) */
	FV_LOCK,                /* coordinate held at its start value */
	FV_CONTACT              /* ground contact on */
};
enum { FC_PARAM, FC_INPUT, FC_OUTPUT };
/* The causality of a kind: FC_PARAM, FC_INPUT or FC_OUTPUT. */
int fmu_causality(int kind);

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
 * Torque inputs for the coordinates that take a joint torque
 * (msk_sim_torque_ok) in the simulation of the default parameters; ground
 * reactions per side when the model has contact spheres on bodies ending in
 * _r or _l.  NULL when out of memory.  free() the result. */
fmu_var *fmu_vars(const msk_model *m, int *n);
/* FNV-1a hash of the bytes of file path as the FMU's GUID
 * ("{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}", 39 bytes with the NUL). 0 or -1. */
int fmu_guid(const char *path, char guid[39]);

#define FMU_STEP_DEFAULT 0.001

#endif
