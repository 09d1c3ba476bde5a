/* SPDX-License-Identifier: BSD-2-Clause */
/* fmu_vars.c -- the FMU's variables from the model (fmu_vars.h). */
#include "fmu_vars.h"
#include "msk_sim.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static fmu_var *add(fmu_var *v, int *n, int type, int kind, int idx, unsigned *vr, double start,
                    const char *unit, const char *desc, const char *a, const char *suffix)
{
	fmu_var *x = &v[(*n)++];
	memset(x, 0, sizeof *x);
	snprintf(x->name, sizeof x->name, "%s%s", a, suffix);
	x->type = type; x->kind = kind; x->idx = idx; x->vr = (*vr)++;
	x->start = start; x->unit = unit; x->desc = desc;
	return x;
}

fmu_var *fmu_vars(const msk_model *m, int *n)
{
	static const char *grf[9] = { "ground_force_vx", "ground_force_vy", "ground_force_vz",
	                              "ground_force_px", "ground_force_py", "ground_force_pz",
	                              "ground_torque_x", "ground_torque_y", "ground_torque_z" };
	static const char *floor[3] = { "floor_height", "floor_rz", "floor_rx" };
	int cap = 1 + 5 * m->ncoord + 5 * m->nmus + m->ngroup + m->nlig + 3 + 3 + 18 + 1, i;
	unsigned rv = 0, bv = 0;
	double *q = malloc(sizeof(double) * (size_t)(m->ncoord + 1));
	char *tok = calloc((size_t)m->ncoord + 1, 1);
	fmu_var *v = malloc(sizeof *v * (size_t)cap);
	*n = 0;
	if (!v || !q || !tok) { free(v); free(q); free(tok); return NULL; }
	msk_model_default_q(m, q);
	{
		/* which coordinates take a joint torque: the simulation's rule
		 * (msk_sim_torque_ok) with the default parameters */
		msk_sim_opts o;
		msk_sim *s = NULL;
		msk_err e;
		msk_sim_opts_default(&o);
		if (!msk_sim_new(m, &o, &s, &e))
			for (i = 0; i < m->ncoord; i++) tok[i] = (char)msk_sim_torque_ok(s, i);
		msk_sim_free(s);
	}
	add(v, n, FV_REAL, FV_STEP, 0, &rv, FMU_STEP_DEFAULT, "s", "integration step (the communication step is a multiple of it)", "step", "");
	for (i = 0; i < m->ncoord; i++)
		add(v, n, FV_REAL, FV_Q0, i, &rv, q[i], m->coord[i].type == MSK_COORD_ROT ? "rad" : "m", "initial value of the coordinate", m->coord[i].name, ".start");
	for (i = 0; i < m->nmus; i++)
		add(v, n, FV_REAL, FV_F0S, i, &rv, 1, NULL, "scale of the muscle's maximum isometric force", m->mus[i].name, ".F0_scale");
	for (i = 0; i < m->nmus; i++)
		add(v, n, FV_REAL, FV_EXC, i, &rv, 0, NULL, "muscle excitation in [0, 1] (the muscle takes the largest of this and its groups' inputs)", m->mus[i].name, ".excitation");
	for (i = 0; i < m->ngroup; i++)
		add(v, n, FV_REAL, FV_GEXC, i, &rv, 0, NULL, "excitation in [0, 1] of every muscle of the group (Table 7)", m->group[i].name, ".excitation");
	for (i = 0; i < m->ncoord; i++)
		add(v, n, FV_REAL, FV_Q, i, &rv, 0, m->coord[i].type == MSK_COORD_ROT ? "rad" : "m", "coordinate value", m->coord[i].name, "");
	for (i = 0; i < m->ncoord; i++)
		add(v, n, FV_REAL, FV_QD, i, &rv, 0, m->coord[i].type == MSK_COORD_ROT ? "rad/s" : "m/s", "coordinate speed", m->coord[i].name, ".speed");
	for (i = 0; i < m->nmus; i++)
		add(v, n, FV_REAL, FV_ACT, i, &rv, 0, NULL, "muscle activation", m->mus[i].name, ".activation");
	for (i = 0; i < m->nmus; i++)
		add(v, n, FV_REAL, FV_LM, i, &rv, 0, "m", "fibre length", m->mus[i].name, ".fibre_length");
	for (i = 0; i < m->nmus; i++)
		add(v, n, FV_REAL, FV_FT, i, &rv, 0, "N", "tendon force", m->mus[i].name, ".tendon_force");
	for (i = 0; i < m->nlig; i++)
		add(v, n, FV_REAL, FV_LIGF, i, &rv, 0, "N", "ligament force", m->lig[i].name, ".force");
	add(v, n, FV_BOOL, FV_FAST, 0, &bv, 0, NULL, "fast mode (fitted muscle paths, forces as joint torques)", "fast", "");
	add(v, n, FV_BOOL, FV_FREE, 0, &bv, 0, NULL, "free pelvis (a 6 DoF root body) instead of welded to ground", "free_pelvis", "");
	add(v, n, FV_BOOL, FV_PASSIVE, 0, &bv, 1, NULL, "passive joint moments and damping", "passive", "");
	for (i = 0; i < m->ncoord; i++)
		if (tok[i]) add(v, n, FV_REAL, FV_TAU, i, &rv, 0, "N.m", "external joint torque (an exoskeleton's), held over the communication step", m->coord[i].name, ".torque");
	if (m->nsphere) {
		for (i = 0; i < 3; i++)
			add(v, n, FV_REAL, FV_FLOOR, i, &rv, 0, i ? "rad" : "m", i == 0 ? "height of the floor plane at the origin (contact)" :
			    i == 1 ? "floor slope: rotation about the ground z axis (contact)" : "floor slope: then about the x axis (contact)", floor[i], "");
		for (i = 0; i < 18; i++)
			add(v, n, FV_REAL, FV_GRF, i, &rv, 0, i % 9 < 3 ? "N" : i % 9 < 6 ? "m" : "N.m",
			    i % 9 < 3 ? "ground reaction force on the foot (contact)" : i % 9 < 6 ? "centre of pressure on the floor (contact)" :
			    "free moment about the floor normal, as a vector (contact)", i < 9 ? "r_" : "l_", grf[i % 9]);
	}
	for (i = 0; i < m->ncoord; i++)
		if (m->coord[i].indep < 0)
			add(v, n, FV_BOOL, FV_LOCK, i, &bv, m->coord[i].locked, NULL, "held at its start value (welded)", m->coord[i].name, ".locked");
	if (m->nsphere)
		add(v, n, FV_BOOL, FV_CONTACT, 0, &bv, 0, NULL, "ground contact: the model's contact spheres against the floor", "contact", "");
	free(q);
	free(tok);
	return v;
}

int fmu_causality(int k)
{
	switch (k) {
	case FV_STEP: case FV_Q0: case FV_F0S: case FV_FAST: case FV_FREE: case FV_PASSIVE:
	case FV_FLOOR: case FV_LOCK: case FV_CONTACT: return FC_PARAM;
	case FV_EXC: case FV_GEXC: case FV_TAU: return FC_INPUT;
	default: return FC_OUTPUT;
	}
}

int fmu_guid(const char *path, char guid[39])
{
	FILE *fp = fopen(path, "rb");
	uint64_t h1 = 1469598103934665603ULL, h2 = 1099511628211ULL * 7;
	int c;
	if (!fp) return -1;
	while ((c = getc(fp)) != EOF) {
		h1 = (h1 ^ (unsigned)c) * 1099511628211ULL;
		h2 = (h2 ^ (unsigned)c) * 1099511628211ULL + 0x9e3779b97f4a7c15ULL;
	}
	fclose(fp);
	snprintf(guid, 39, "{%08x-%04x-%04x-%04x-%012llx}", (unsigned)(h1 >> 32), (unsigned)(h1 >> 16) & 0xffff,
	         (unsigned)h1 & 0xffff, (unsigned)(h2 >> 48), (unsigned long long)(h2 & 0xffffffffffffULL));
	return 0;
}
