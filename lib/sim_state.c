/* SPDX-License-Identifier: BSD-2-Clause */
/* sim_state.c -- the state of a simulation as bytes (msk_sim.h:
 * msk_sim_state_size/save/restore), for hosts that roll back or restart
 * from a saved state (the FMU's fmi2GetFMUstate and fmi2SerializeFMUstate).
 *
 * A step of lib/sim.c depends on: the time and step counters, the
 * coordinates and speeds (and the last accelerations), the muscle and
 * ligament states and paths (held paths and the coordinates at their last
 * exact evaluation), the fast mode's moment arms, generalised forces and
 * the fibre lengths of the two previous steps (BDF2), the re-aimed hinge
 * axes and the ball joints' dual bases, the driven bodies' pose
 * derivatives, the joint feedback of the last step (msk_sim_reaction), the
 * contacts and applied torques of the last step (their outputs:
 * sim_contact_state), and ODE's bodies: position, quaternion, rotation matrix, linear and angular
 * velocity.  ODE's
 * dWorldStep keeps nothing else from one step to the next (no warm start:
 * the Dantzig LCP solver starts from zero; the force accumulators are
 * cleared at the end of a step; hinge anchors, axes and reference
 * rotations are set from the bodies at the start of every step or fixed at
 * build time, as are the motors' axes and parameters).  ODE's rotation
 * matrix is recomputed from the quaternion (dBodySetQuaternion), as
 * dWorldStep does at the end of every step, so the continuation is bit
 * for bit the same (tests/fmu/state.sh checks it through the FMU).
 *
 * The bytes are for the same model and options in the same build (a header
 * with the sizes guards against the rest); they are native-endian. */
#include "sim_impl.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define STATE_MAGIC 0x6d736b53u  /* "mskS" */
#define STATE_VERSION 4u  /* 2: the last step's contacts and applied torques; 3: also the bodies' w before the last step (sim_gyro); 4: the contacts' forces as applied instead of their rows' feedback */

struct hdr { uint32_t magic, version, nc, nmus, nlig, nbody, njoint, fast; uint64_t size; };

/* one walker for size, save and restore: dir 0 counts, 1 saves, 2 restores */
struct io { unsigned char *p; size_t n; int dir; };

static void blk(struct io *io, void *x, size_t n)
{
	if (io->dir == 1) memcpy(io->p + io->n, x, n);
	else if (io->dir == 2) memcpy(x, io->p + io->n, n);
	io->n += n;
}

static void blkv(void *io, void *x, size_t n) { blk(io, x, n); }

static void walk(msk_sim *s, struct io *io)
{
	const msk_model *m = s->m;
	size_t nc = (size_t)m->ncoord, nm = (size_t)m->nmus, nl = (size_t)m->nlig;
	int b, jj, k;
	blk(io, &s->t, sizeof s->t);
	blk(io, &s->nstep, sizeof s->nstep);
	blk(io, &s->nfib, sizeof s->nfib);
	blk(io, &s->nexact, sizeof s->nexact);
	blk(io, &s->nheld, sizeof s->nheld);
	blk(io, &s->started, sizeof s->started);
	blk(io, s->q, sizeof(double) * 5 * nc);
	blk(io, s->qs, sizeof(double) * 3 * nc);
	blk(io, s->P, sizeof(msk_pose) * 3 * (size_t)m->nbody);
	blk(io, s->u, sizeof(double) * 7 * nm);
	blk(io, s->ll, sizeof(double) * 3 * nl);
	blk(io, s->mp, sizeof(msk_path) * nm);
	blk(io, s->lp, sizeof(msk_path) * nl);
	blk(io, s->cp, sizeof *s->cp * nm);
	blk(io, s->cq, sizeof(double) * nm * nc);
	if (s->xr) blk(io, s->xr, sizeof(double) * (nm + nl) * MSK_SURR_MAXD);
	if (s->Q) blk(io, s->Q, sizeof(double) * nc);
	if (s->lmp) blk(io, s->lmp, sizeof(double) * 2 * nm);
	for (jj = 0; jj < m->njoint; jj++) {
		sjoint *J = &s->j[jj];
		blk(io, &J->s, sizeof J->s);
		blk(io, J->u, sizeof J->u);
		blk(io, J->xa, sizeof J->xa);
		blk(io, J->dual, sizeof J->dual);
		blk(io, &J->tau, sizeof J->tau);
		blk(io, &J->fb, sizeof J->fb);
		blk(io, &J->fbm, sizeof J->fbm);
	}
	sim_contact_state(s, blkv, io);
	for (b = 0; b < m->nbody; b++) {
		sbody *B = &s->b[b];
		double x[25];
		blk(io, B->dR, sizeof B->dR);
		blk(io, B->dp, sizeof B->dp);
		if (B->kind != B_DYN) continue;
		if (io->dir == 1) {
			const dReal *p = dBodyGetPosition(B->id), *q = dBodyGetQuaternion(B->id);
			const dReal *v = dBodyGetLinearVel(B->id), *w = dBodyGetAngularVel(B->id);
			for (k = 0; k < 3; k++) { x[k] = p[k]; x[7 + k] = v[k]; x[10 + k] = w[k]; }
			const dReal *R = dBodyGetRotation(B->id);
			for (k = 0; k < 4; k++) x[3 + k] = q[k];
			for (k = 0; k < 12; k++) x[13 + k] = R[k];
		}
		blk(io, x, sizeof x);
		blk(io, B->wp, sizeof B->wp);
		if (io->dir == 2) {
			dQuaternion q;
			for (k = 0; k < 4; k++) q[k] = x[3 + k];
			dBodySetPosition(B->id, x[0], x[1], x[2]);
			dBodySetQuaternion(B->id, q);
			/* dBodySetQuaternion normalises q again and recomputes R: a
			 * last-bit change that the knee's re-aimed hinge grows to
			 * 1e-11 rad in 0.5 s.  ODE's getters point into the body's
			 * own (non-const) storage: the saved bits go back there */
			{
				dReal *qb = (dReal *)dBodyGetQuaternion(B->id), *Rb = (dReal *)dBodyGetRotation(B->id);
				for (k = 0; k < 4; k++) qb[k] = x[3 + k];
				for (k = 0; k < 12; k++) Rb[k] = x[13 + k];
			}
			dBodySetLinearVel(B->id, x[7], x[8], x[9]);
			dBodySetAngularVel(B->id, x[10], x[11], x[12]);
			dBodySetForce(B->id, 0, 0, 0);
			dBodySetTorque(B->id, 0, 0, 0);
		}
	}
}

static void header(const msk_sim *s, struct hdr *h, size_t size)
{
	memset(h, 0, sizeof *h);
	h->magic = STATE_MAGIC; h->version = STATE_VERSION;
	h->nc = (uint32_t)s->m->ncoord; h->nmus = (uint32_t)s->m->nmus; h->nlig = (uint32_t)s->m->nlig;
	h->nbody = (uint32_t)s->m->nbody; h->njoint = (uint32_t)s->m->njoint; h->fast = s->surr != NULL;
	h->size = size;
}

size_t msk_sim_state_size(const msk_sim *s)
{
	struct io io = { NULL, sizeof(struct hdr), 0 };
	walk((msk_sim *)s, &io);
	return io.n;
}

int msk_sim_state_save(const msk_sim *s, void *buf, size_t n, msk_err *err)
{
	size_t need = msk_sim_state_size(s);
	struct io io = { buf, sizeof(struct hdr), 1 };
	struct hdr h;
	if (n < need) return msk_err_set(err, MSK_EINVAL, "", 0, 0, "state buffer of %zu bytes, %zu needed", n, need);
	header(s, &h, need);
	memcpy(buf, &h, sizeof h);
	walk((msk_sim *)s, &io);
	return 0;
}

int msk_sim_state_restore(msk_sim *s, const void *buf, size_t n, msk_err *err)
{
	size_t need = msk_sim_state_size(s);
	struct io io = { (unsigned char *)buf, sizeof(struct hdr), 2 };
	struct hdr h, mine;
	if (n < sizeof h) return msk_err_set(err, MSK_EINVAL, "", 0, 0, "state of %zu bytes: truncated", n);
	memcpy(&h, buf, sizeof h);
	header(s, &mine, need);
	if (h.magic != STATE_MAGIC || h.version != STATE_VERSION)
		return msk_err_set(err, MSK_EINVAL, "", 0, 0, "not a simulation state (bad magic or version)");
	if (memcmp(&h, &mine, sizeof h))
		return msk_err_set(err, MSK_EINVAL, "", 0, 0, "state of another model or mode (%u coordinates, %u muscles, fast %u; this one %u, %u, %u)",
		                   h.nc, h.nmus, h.fast, mine.nc, mine.nmus, mine.fast);
	if (n != need) return msk_err_set(err, MSK_EINVAL, "", 0, 0, "state of %zu bytes, %zu expected", n, need);
	walk(s, &io);
	return 0;
}
