/* SPDX-License-Identifier: BSD-2-Clause */
/* valid.c -- the rules every model element obeys, whatever its source.
 *
 * One function per element kind; the table builder (build.c), the compiled
 * model reader (modelio.c) and the OpenSim importer (through
 * msk_model_validate) all call these, so that a rule lives in one place and
 * a model that one reader refuses is refused by all.  Besides the signs and
 * ranges the equations need, every number is bounded to a physically
 * meaningful magnitude for a human limb (MSK_MAX_*), so that nothing
 * downstream overflows (a path point at 1e308 gives NaN lengths; a mass or
 * gravity at 1e308 makes ODE abort).  A new element kind (markers, contact
 * spheres) gets its own msk_model_valid_<kind> here and a loop in
 * msk_model_validate.
 */
#include "msk.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static int no(msk_why *w, const char *field, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));
static int no(msk_why *w, const char *field, const char *fmt, ...)
{
	va_list ap;
	if (w) {
		w->field = field;
		va_start(ap, fmt);
		vsnprintf(w->msg, sizeof w->msg, fmt, ap);
		va_end(ap);
	}
	return MSK_ERANGE;
}

/* a number as msk_fmt_num prints it (all the digits that matter) */
#define N(v) msk_num(v)

/* v finite with |v| <= lim; who names the element ("body femur_r") */
static int bounded(msk_why *w, const char *field, const char *who, const char *what, double v, double lim, const char *unit)
{
	if (isfinite(v) && fabs(v) <= lim) return 0;
	return no(w, field, "%s%s%s %s%s%s is not physically meaningful (|value| must be at most %s%s%s)",
	          who, *who ? ": " : "", what, N(v).s, *unit ? " " : "", unit, N(lim).s, *unit ? " " : "", unit);
}

static int bounded3(msk_why *w, const char *const *field, const char *who, const char *what, const double *v, double lim, const char *unit)
{
	int k, rc;
	for (k = 0; k < 3; k++) if ((rc = bounded(w, field[k], who, what, v[k], lim, unit))) return rc;
	return 0;
}

/* f has the same value everywhere (its coordinate would move nothing) */
static int fn_constant(const msk_fn *f)
{
	int i;
	if (f->scale == 0 || f->n == 0 || f->type == MSK_FN_CONST) return 1;
	if (f->type == MSK_FN_LINEAR) return f->y[0] == 0;
	if (f->type == MSK_FN_POLY) { for (i = 1; i < f->n; i++) if (f->y[i] != 0) return 0; return 1; }
	for (i = 1; i < f->n; i++) if (f->y[i] != f->y[0]) return 0;
	return 1;
}

int msk_model_valid_name(const char *name, msk_why *w)
{
	const unsigned char *p;
	if (!name || !*name) return no(w, "name", "empty name");
	if (strlen(name) >= MSK_NAME)
		return no(w, "name", "name '%.*s...' is longer than %d characters", 40, name, MSK_NAME - 1);
	if (!strcmp(name, "-")) return no(w, "name", "'-' is not a name (it means none)");
	for (p = (const unsigned char *)name; *p; p++)
		if (*p <= ' ' || *p == 0x7f) return no(w, "name", "name '%s' contains a space or a control character", name);
	return 0;
}

int msk_model_valid_fn(const msk_fn *f, const char *field, const char *what, msk_why *w)
{
	int i;
	if (!f) return 0;
	if (!isfinite(f->scale) || fabs(f->scale) > MSK_MAX_FNVAL)
		return no(w, field, "%s: function scale %s out of range", what, N(f->scale).s);
	for (i = 0; i < f->n; i++) {
		if (f->x && !(isfinite(f->x[i]) && fabs(f->x[i]) <= MSK_MAX_FNVAL))
			return no(w, field, "%s: function knot %s out of range (|x| <= %s)", what, N(f->x[i]).s, N(MSK_MAX_FNVAL).s);
		if (f->y && !(isfinite(f->y[i]) && fabs(f->y[i]) <= MSK_MAX_FNVAL))
			return no(w, field, "%s: function value %s out of range (|y| <= %s)", what, N(f->y[i]).s, N(MSK_MAX_FNVAL).s);
	}
	return 0;
}

int msk_model_valid_gravity(const double g[3], msk_why *w)
{
	static const char *f[3] = { "gravity_x", "gravity_y", "gravity_z" };
	int k;
	for (k = 0; k < 3; k++)
		if (!isfinite(g[k]) || fabs(g[k]) > MSK_MAX_GRAVITY)
			return no(w, f[k], "gravity %s m/s^2 out of range (|g| <= %s m/s^2 in each axis)", N(g[k]).s, N(MSK_MAX_GRAVITY).s);
	return 0;
}

int msk_model_valid_body(const msk_body *b, msk_why *w)
{
	static const char *fc[3] = { "com_x", "com_y", "com_z" };
	static const char *fi[6] = { "Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz" };
	int k;
	if (!(b->mass >= 0) || !(b->mass <= MSK_MAX_MASS))
		return no(w, "mass", "body %s: mass %s kg must be in [0, %s] kg", b->name, N(b->mass).s, N(MSK_MAX_MASS).s);
	char who[MSK_NAME + 8];
	snprintf(who, sizeof who, "body %s", b->name);
	if (bounded3(w, fc, who, "centre of mass", b->com, MSK_MAX_LENGTH, "m")) return MSK_ERANGE;
	for (k = 0; k < 6; k++) {
		double v = b->inertia[k];
		if (!isfinite(v) || fabs(v) > MSK_MAX_INERTIA || (k < 3 && v < 0))
			return no(w, fi[k], "body %s: inertia %s %s kg*m^2 must be %s %s kg*m^2", b->name, fi[k], N(v).s,
			          k < 3 ? "in [0," : "in magnitude at most", k < 3 ? N(MSK_MAX_INERTIA).s : N(MSK_MAX_INERTIA).s);
	}
	return 0;
}

int msk_model_valid_joint(const msk_model *m, const msk_joint *j, msk_why *w)
{
	static const char *fp[3] = { "px", "py", "pz" }, *fpr[3] = { "prx", "pry", "prz" };
	static const char *fcl[3] = { "cx", "cy", "cz" }, *fcr[3] = { "crx", "cry", "crz" };
	int k, i;
	char who[MSK_NAME + 8];
	snprintf(who, sizeof who, "joint %s", j->name);
	if (bounded3(w, fp, who, "location in parent", j->p_loc, MSK_MAX_LENGTH, "m") ||
	    bounded3(w, fcl, who, "location in child", j->c_loc, MSK_MAX_LENGTH, "m") ||
	    bounded3(w, fpr, who, "orientation in parent", j->p_ori, MSK_MAX_ANGLE, "rad") ||
	    bounded3(w, fcr, who, "orientation in child", j->c_ori, MSK_MAX_ANGLE, "rad"))
		return MSK_ERANGE;
	for (k = 0; k < 6; k++) {
		const msk_taxis *a = &j->ax[k];
		double n = sqrt(a->axis[0] * a->axis[0] + a->axis[1] * a->axis[1] + a->axis[2] * a->axis[2]);
		if (!(fabs(n - 1) < 1e-6))
			return no(w, "ax", "joint %s: axis %d is not a unit vector (length %s)", j->name, k + 1, N(n).s);
		if (msk_model_valid_fn(&a->fn, "function", who, w)) return MSK_ERANGE;
		if (a->coord >= 0) {
			int moves = 0;
			if (m && a->coord < m->ncoord && m->coord[a->coord].joint >= 0 && m->joint &&
			    m->coord[a->coord].joint < m->njoint && strcmp(m->joint[m->coord[a->coord].joint].name, j->name))
				return no(w, "coord", "joint %s: axis %d is driven by coordinate %s of joint %s", j->name, k + 1,
				          m->coord[a->coord].name, m->joint[m->coord[a->coord].joint].name);
			/* a coordinate whose every axis function is constant moves
			 * nothing (a hinge with a zero axis, which ODE aborts on) */
			for (i = 0; i < 6; i++) moves |= j->ax[i].coord == a->coord && !fn_constant(&j->ax[i].fn);
			if (!moves)
				return no(w, "function", "joint %s: axis %d: the function of coordinate %s is constant (scale %s): "
				          "the coordinate would move nothing", j->name, k + 1,
				          m && a->coord < m->ncoord ? m->coord[a->coord].name : "?", N(a->fn.scale).s);
		}
	}
	return 0;
}

int msk_model_valid_coord(const msk_coord *c, msk_why *w)
{
	const char *u = c->type == MSK_COORD_TRANS ? "m" : "rad";
	char who[MSK_NAME + 16];
	snprintf(who, sizeof who, "coordinate %s", c->name);
	if (c->joint < 0) return no(w, "joint", "coordinate %s has no joint (no 'coord' record?)", c->name);
	if (bounded(w, "min", who, "range", c->lo, MSK_MAX_COORD, u) ||
	    bounded(w, "max", who, "range", c->hi, MSK_MAX_COORD, u) ||
	    bounded(w, "default", who, "default", c->def, MSK_MAX_COORD, u))
		return MSK_ERANGE;
	if (!(c->lo <= c->hi))
		return no(w, "min", "coordinate %s: range min %s > max %s", c->name, N(c->lo).s, N(c->hi).s);
	if (c->indep < 0 && (c->def < c->lo - 1e-12 || c->def > c->hi + 1e-12))
		return no(w, "default", "coordinate %s: default %s outside its range [%s, %s]", c->name, N(c->def).s, N(c->lo).s, N(c->hi).s);
	if (c->indep >= 0 && msk_model_valid_fn(&c->couple, "function", who, w)) return MSK_ERANGE;
	return 0;
}

int msk_model_valid_wrap(const msk_wrap *wr, msk_why *w)
{
	static const char *ft[3] = { "tx", "ty", "tz" }, *fr[3] = { "rx", "ry", "rz" }, *fd[3] = { "r1", "r2", "r3" };
	static const int nd[4] = { 1, 2, 3, 2 };
	int k;
	char who[MSK_NAME + 8];
	snprintf(who, sizeof who, "wrap %s", wr->name);
	if (wr->type < MSK_WRAP_SPHERE || wr->type > MSK_WRAP_TORUS) return no(w, "type", "wrap %s: bad type", wr->name);
	if (bounded3(w, ft, who, "origin", wr->trans, MSK_MAX_LENGTH, "m") ||
	    bounded3(w, fr, who, "orientation", wr->rot, MSK_MAX_ANGLE, "rad"))
		return MSK_ERANGE;
	for (k = 0; k < nd[wr->type]; k++)
		if (!(wr->dim[k] > 0) || !(wr->dim[k] <= MSK_MAX_LENGTH))
			return no(w, fd[k], "wrap %s: wrap dimension %s m must be positive and at most %s m", wr->name,
			          N(wr->dim[k]).s, N(MSK_MAX_LENGTH).s);
	if (wr->type == MSK_WRAP_TORUS && !(wr->dim[1] > wr->dim[0]))
		return no(w, "r2", "wrap %s: torus outer radius must exceed inner radius", wr->name);
	return 0;
}

int msk_model_valid_point(const msk_ppoint *p, msk_why *w)
{
	static const char *fl[3] = { "x", "y", "z" }, *ff[3] = { "fx", "fy", "fz" };
	int k;
	if (bounded3(w, fl, "", "path point", p->loc, MSK_MAX_LENGTH, "m")) return MSK_ERANGE;
	if (p->type == MSK_PT_COND) {
		if (bounded(w, "lo", "", "conditional point range", p->lo, MSK_MAX_COORD, "") ||
		    bounded(w, "hi", "", "conditional point range", p->hi, MSK_MAX_COORD, ""))
			return MSK_ERANGE;
		if (!(p->lo <= p->hi)) return no(w, "lo", "conditional point range: lo %s > hi %s", N(p->lo).s, N(p->hi).s);
	}
	if (p->type == MSK_PT_MOVING)
		for (k = 0; k < 3; k++)
			if (p->mcoord[k] >= 0 && msk_model_valid_fn(&p->mfn[k], ff[k], "moving point", w)) return MSK_ERANGE;
	return 0;
}

int msk_model_valid_muscle(const msk_muscle *u, msk_why *w)
{
	const char *n = u->name;
	if (!(u->f0 > 0) || !(u->f0 <= MSK_MAX_FORCE))
		return no(w, "f0", "muscle %s: maximum isometric force must be positive and at most %s N (found %s N)", n, N(MSK_MAX_FORCE).s, N(u->f0).s);
	if (!(u->lopt > 0) || !(u->lopt <= MSK_MAX_LENGTH))
		return no(w, "lopt", "muscle %s: optimal fibre length must be positive and at most %s m (found %s m)", n, N(MSK_MAX_LENGTH).s, N(u->lopt).s);
	if (!(u->lts > 0) || !(u->lts <= MSK_MAX_LENGTH))
		return no(w, "lts", "muscle %s: tendon slack length must be positive and at most %s m (found %s m)", n, N(MSK_MAX_LENGTH).s, N(u->lts).s);
	if (!(u->alpha0 >= 0 && u->alpha0 < 1.5707963267948966))
		return no(w, "pennation", "muscle %s: pennation %s rad must be in [0, pi/2)", n, N(u->alpha0).s);
	if (!(u->lmt_max >= 0) || !(u->lmt_max <= MSK_MAX_LENGTH))
		return no(w, "lmt_max", "muscle %s: maximum MT length %s m must be in [0, %s] m (0: unknown)", n, N(u->lmt_max).s, N(MSK_MAX_LENGTH).s);
	if (u->lmt_max > 0 && u->lmt_max < u->lts + u->lopt * cos(u->alpha0))
		return no(w, "lmt_max", "muscle %s: maximum MT length %s cm is shorter than slack + fibre length %s cm", n,
		          N(100 * u->lmt_max).s, N(100 * (u->lts + u->lopt * cos(u->alpha0))).s);
	if (!(u->mass >= 0) || !(u->mass <= MSK_MAX_MASS))
		return no(w, "mass", "muscle %s: mass %s kg must be in [0, %s] kg (0: unknown)", n, N(u->mass).s, N(MSK_MAX_MASS).s);
	if (!(u->pcsa >= 0) || !(u->pcsa <= 1))
		return no(w, "pcsa", "muscle %s: PCSA %s m^2 must be in [0, 1] m^2 (0: unknown)", n, N(u->pcsa).s);
	if (!(u->vmax > 0) || !(u->vmax <= 1000))
		return no(w, "vmax", "muscle %s: vmax %s lopt/s must be positive and at most 1000", n, N(u->vmax).s);
	if (!(u->tau_act > 0) || !(u->tau_act <= 10))
		return no(w, "tau_act", "muscle %s: tau_act %s s must be positive and at most 10 s", n, N(u->tau_act).s);
	if (!(u->tau_deact > 0) || !(u->tau_deact <= 10))
		return no(w, "tau_deact", "muscle %s: tau_deact %s s must be positive and at most 10 s", n, N(u->tau_deact).s);
	if (!(u->amin >= 0 && u->amin < 1))
		return no(w, "amin", "muscle %s: amin %s must be in [0, 1)", n, N(u->amin).s);
	if (!(u->damping >= 0) || !(u->damping <= 1000))
		return no(w, "damping", "muscle %s: damping %s must not be negative (and at most 1000)", n, N(u->damping).s);
	if (!(u->slow_frac >= 0 && u->slow_frac <= 1))
		return no(w, "slow_frac", "muscle %s: slow_frac %s must be in [0, 1]", n, N(u->slow_frac).s);
	if (u->recruit != MSK_RECRUIT_NATURAL && u->recruit != MSK_RECRUIT_FES)
		return no(w, "recruit", "muscle %s: bad recruitment order %d", n, u->recruit);
	if (!(u->u_rec > 0 && u->u_rec <= 1))
		return no(w, "u_rec", "muscle %s: u_rec %s must be in (0, 1]", n, N(u->u_rec).s);
	if (u->cv.family) {
		char why_[300];
		if (msk_mtu_curves_check(&u->cv, why_, sizeof why_))
			return no(w, "curves", "muscle %s: %s", n, why_);
	}
	return 0;
}

int msk_model_valid_ligament(const msk_ligament *l, msk_why *w)
{
	const char *n = l->name;
	if (!(l->k > 0) || !(l->k <= MSK_MAX_STIFFNESS))
		return no(w, "k", "ligament %s: stiffness %s N must be positive and at most %s N", n, N(l->k).s, N(MSK_MAX_STIFFNESS).s);
	if (!(l->l0 > 0) || !(l->l0 <= MSK_MAX_LENGTH))
		return no(w, "er", "ligament %s: zero-load length %s m must be positive and at most %s m", n, N(l->l0).s, N(MSK_MAX_LENGTH).s);
	if (!(l->lr >= 0) || !(l->lr <= MSK_MAX_LENGTH))
		return no(w, "lr", "ligament %s: reference length %s m must be in [0, %s] m", n, N(l->lr).s, N(MSK_MAX_LENGTH).s);
	if (!(l->er > -1) || !(l->er <= 10))
		return no(w, "er", "ligament %s: reference strain %s must be in (-1, 10]", n, N(l->er).s);
	if (!(l->el > 0) || !(l->el <= 1))
		return no(w, "el", "ligament %s: transition strain %s must be in (0, 1]", n, N(l->el).s);
	if (!(l->damping >= 0) || !(l->damping <= MSK_MAX_STIFFNESS))
		return no(w, "damping", "ligament %s: damping %s N*s must not be negative (and at most %s)", n, N(l->damping).s, N(MSK_MAX_STIFFNESS).s);
	return 0;
}

int msk_model_validate(const msk_model *m, const char *fname, msk_err *err)
{
	msk_why w;
	int i, k;
#define V(call, ...) do { if (call) return msk_err_set(err, MSK_ERANGE, fname, 0, 0, __VA_ARGS__); } while (0)
	memset(&w, 0, sizeof w);
	V(msk_model_valid_gravity(m->gravity, &w), "%s", w.msg);
	for (i = 1; i < m->nbody; i++) V(msk_model_valid_body(&m->body[i], &w), "%s", w.msg);
	for (i = 0; i < m->njoint; i++) V(msk_model_valid_joint(m, &m->joint[i], &w), "%s", w.msg);
	for (i = 0; i < m->ncoord; i++) V(msk_model_valid_coord(&m->coord[i], &w), "%s", w.msg);
	for (i = 0; i < m->nwrap; i++) V(msk_model_valid_wrap(&m->wrap[i], &w), "%s", w.msg);
	for (i = 0; i < m->nmus; i++) {
		V(msk_model_valid_muscle(&m->mus[i], &w), "%s", w.msg);
		for (k = m->mus[i].p0; k < m->mus[i].p0 + m->mus[i].np && k < m->npt; k++)
			V(k >= 0 && msk_model_valid_point(&m->pt[k], &w), "muscle %s: point %d: %s", m->mus[i].name, k - m->mus[i].p0 + 1, w.msg);
	}
	for (i = 0; i < m->nlig; i++) {
		V(msk_model_valid_ligament(&m->lig[i], &w), "%s", w.msg);
		for (k = m->lig[i].p0; k < m->lig[i].p0 + m->lig[i].np && k < m->npt; k++)
			V(k >= 0 && msk_model_valid_point(&m->pt[k], &w), "ligament %s: point %d: %s", m->lig[i].name, k - m->lig[i].p0 + 1, w.msg);
	}
#undef V
	return 0;
}
