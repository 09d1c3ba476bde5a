/* SPDX-License-Identifier: BSD-2-Clause */
/* msk_model.h -- the in-memory model (included by msk.h only).
 *
 * The model follows OpenSim's structure so that the shipped default model and
 * models imported from .osim files are the same kind of object:
 *   bodies (body 0 is always "ground"), joints (parent frame -> child frame
 *   through six transform axes, three rotations then three translations, each
 *   a function of one coordinate), coordinates (independent, or coupled to an
 *   independent one by a function, like the patella), muscle-tendon units with
 *   paths (fixed, conditional and moving points, wrap surfaces), ligaments,
 *   and named muscle groups.
 * Bodies are stored in topological order: a body's parent comes before it.
 */
#ifndef MSK_MODEL_H
#define MSK_MODEL_H

#define MSK_NAME 64

/* ---- functions of one variable (joint axes, couplers, moving points) ---- */
enum {
	MSK_FN_CONST = 0,   /* y = c[0]                                   */
	MSK_FN_LINEAR,      /* y = c[0]*x + c[1]                          */
	MSK_FN_POLY,        /* y = sum c[i] x^i, i = 0..n-1 (ascending)   */
	MSK_FN_SPLINE,      /* natural cubic spline through (x[i], y[i])  */
	MSK_FN_SIMM,        /* OpenSim SimmSpline through (x[i], y[i])    */
	MSK_FN_PWLINEAR     /* piecewise linear through (x[i], y[i])      */
};

typedef struct msk_fn {
	int type;
	int n;          /* number of coefficients or knots */
	double *x;      /* knots (spline, pwlinear), NULL otherwise */
	double *y;      /* knot values, or coefficients (const, linear, poly) */
	double *b, *c, *d; /* cubic coefficients on each interval (splines) */
	double scale;   /* result multiplied by scale (OpenSim MultiplierFunction) */
} msk_fn;

/* Value at x; first and second derivatives through d1, d2 when not NULL.
 * Splines extrapolate linearly beyond the end knots (as OpenSim does). */
double msk_fn_eval(const msk_fn *f, double x, double *d1, double *d2);
/* Build (or rebuild) spline coefficients after x/y are set.  0 or MSK_E*. */
int msk_fn_prepare(msk_fn *f);
int msk_fn_set(msk_fn *f, int type, int n, const double *x, const double *y);
int msk_fn_copy(msk_fn *dst, const msk_fn *src);
void msk_fn_clear(msk_fn *f);   /* frees the arrays, leaves a constant 0 */

/* ---- bodies ---- */
typedef struct msk_body {
	char name[MSK_NAME];
	double mass;            /* kg */
	double com[3];          /* centre of mass in the body frame, m */
	double inertia[6];      /* about the COM: Ixx Iyy Izz Ixy Ixz Iyz, kg m^2 */
	int joint;              /* index of the joint whose child this is, -1 for ground */
} msk_body;

/* ---- coordinates ---- */
enum { MSK_COORD_ROT = 0, MSK_COORD_TRANS = 1 };

typedef struct msk_coord {
	char name[MSK_NAME];
	int type;               /* MSK_COORD_ROT (rad) or MSK_COORD_TRANS (m) */
	int joint;              /* joint it belongs to */
	double lo, hi;          /* range */
	double def;             /* default value */
	int locked, clamped;
	int indep;              /* -1: independent; else index of the coordinate it follows */
	msk_fn couple;          /* q = couple(q[indep]) when indep >= 0 */
} msk_coord;

/* ---- joints ---- */
typedef struct msk_taxis {
	double axis[3];         /* unit axis, in the parent-side joint frame */
	int coord;              /* coordinate driving it, -1 for none (function of 0) */
	msk_fn fn;              /* value = fn(q[coord]) */
} msk_taxis;

typedef struct msk_joint {
	char name[MSK_NAME];
	char kind[32];          /* as imported or declared: custom, weld, pin, ball ... */
	int parent, child;      /* body indices */
	double p_loc[3], p_ori[3]; /* joint frame in the parent: position, xyz body-fixed angles */
	double c_loc[3], c_ori[3]; /* joint frame in the child */
	msk_taxis ax[6];        /* rotation 1..3 (body-fixed sequence), translation 1..3 */
} msk_joint;

/* ---- path points and wrap surfaces ---- */
enum { MSK_PT_FIXED = 0, MSK_PT_COND = 1, MSK_PT_MOVING = 2 };

typedef struct msk_ppoint {
	int body;
	double loc[3];          /* m, in the body frame (fixed/conditional) */
	int type;
	int coord;              /* conditional: active while lo <= q[coord] <= hi */
	double lo, hi;
	int mcoord[3];          /* moving: loc[i] = mfn[i](q[mcoord[i]]) when mcoord[i] >= 0 */
	msk_fn mfn[3];
} msk_ppoint;

enum { MSK_WRAP_SPHERE = 0, MSK_WRAP_CYLINDER, MSK_WRAP_ELLIPSOID, MSK_WRAP_TORUS };

typedef struct msk_wrap {
	char name[MSK_NAME];
	int type;
	int body;
	double trans[3];        /* origin in the body frame, m */
	double rot[3];          /* xyz body-fixed angles, rad */
	double dim[3];          /* sphere: r; cylinder: r, length; ellipsoid: rx ry rz; torus: inner, outer */
	int quad_axis;          /* -1: all quadrants; 0, 1, 2: x, y, z */
	int quad_sign;          /* +1 or -1 */
	int active;
} msk_wrap;

typedef struct msk_pathwrap {
	int wrap;               /* index into model->wrap */
	int method;             /* 0 hybrid (OpenSim's default), 1 midpoint, 2 axial */
	int range[2];           /* path-point range it applies to (1-based, -1 = all) */
	int allseg;             /* 0: OpenSim's rule, one segment per wrap object (the
	                         * first that crosses it); 1: every segment that crosses
	                         * it wraps, so that the length stays continuous when
	                         * the crossing moves from one segment to the next */
} msk_pathwrap;

/* ---- muscle-tendon units ---- */
enum { MSK_RECRUIT_NATURAL = 0, MSK_RECRUIT_FES = 1 };

/* ---- a muscle's own force curves (imported muscle classes; lib/muscle.c) ----
 * family MSK_CURVES_PAPER (0, what a zeroed muscle has): the paper's eq. 1-3
 * curves of lib/muscle.c.  The others are the OpenSim muscle classes:
 *   THELEN   Thelen2003Muscle: par[] = KshapeActive, KshapePassive,
 *            FmaxMuscleStrain, FmaxTendonStrain, Af, Flen
 *   SCHUTTE  Schutte1993Muscle(_Deprecated): the file's splines in fl, fpe,
 *            ft (x: tendon strain) and fv (n = 0: the paper's F^V)
 *   MILLARD  Millard2012EquilibriumMuscle: par[] = the 22 curve parameters
 *            (msk_mtu_curves_par names them); fl, fpe, ft, fv hold the
 *            quintic Bezier control points built from them
 *   DEGROOTE DeGrooteFregly2016Muscle: par[] =
 *            passive_fiber_strain_at_one_norm_force,
 *            tendon_strain_at_one_norm_force, active_force_width_scale
 * The arrays of fl/fpe/ft/fv other than the Schutte knots (x, y) are derived
 * by msk_mtu_curves_prepare. */
enum { MSK_CURVES_PAPER = 0, MSK_CURVES_THELEN, MSK_CURVES_SCHUTTE, MSK_CURVES_MILLARD,
       MSK_CURVES_DEGROOTE, MSK_CURVES_N };
#define MSK_CURVE_MAXPT 48
#define MSK_CURVES_NPAR 24
typedef struct msk_curve {
	int n;                  /* spline knots, or Bezier segments (6 points each); 0: none */
	double x[MSK_CURVE_MAXPT], y[MSK_CURVE_MAXPT];
	double b[MSK_CURVE_MAXPT], c[MSK_CURVE_MAXPT], d[MSK_CURVE_MAXPT]; /* spline coefficients */
	double x0, x1, y0, y1, dy0, dy1; /* Bezier: domain, end values and end slopes */
} msk_curve;
typedef struct msk_mcurves {
	int family;             /* MSK_CURVES_* */
	double par[MSK_CURVES_NPAR];
	msk_curve fl, fpe, ft, fv;
} msk_mcurves;

typedef struct msk_muscle {
	char name[MSK_NAME];    /* e.g. bflh_r */
	char base[MSK_NAME];    /* side-free name, e.g. bflh */
	char side;              /* 'r', 'l' or 0 */
	int placeholder;        /* 1: a non-muscle element kept for completeness (patlig) */
	double f0;              /* maximum isometric force, N */
	double lopt;            /* optimal fibre length, m */
	double lts;             /* tendon slack length, m */
	double alpha0;          /* pennation at optimal length, rad */
	double lmt_max;         /* maximum MTU length, m (0 = unknown) */
	double mass;            /* kg (0 = unknown) */
	double pcsa;            /* m^2 (0 = unknown) */
	double vmax;            /* maximum shortening velocity, lopt/s */
	double tau_act, tau_deact; /* activation / deactivation time constants, s */
	double amin;            /* minimum activation */
	double damping;         /* parallel viscosity, normalised */
	/* recruitment (Virtual Muscle style) */
	double slow_frac;       /* fraction of PCSA in slow fibres (0..1) */
	int recruit;            /* MSK_RECRUIT_* */
	double u_rec;           /* excitation at which all motor units are recruited */
	int p0, np;             /* path points model->pt[p0 .. p0+np-1] */
	int w0, nw;             /* wraps model->pw[w0 .. w0+nw-1] */
	msk_mcurves cv;         /* its own force curves (family 0: the paper's) */
	int rigid_tendon;       /* 1: rigid tendon, no fibre state (an imported
	                         * Millard2012EquilibriumMuscle's ignore_tendon_compliance):
	                         * msk_mtu_equilibrium and the simulation use msk_mtu_rigid */
	double vmax0;           /* Thelen curves: maximum shortening velocity at low
	                         * activation, lopt/s (an OpenSim 2.x Thelen2003Muscle's
	                         * Vmax0: that class's force-velocity law, lib/muscle.c);
	                         * 0: none */
} msk_muscle;

/* ---- ligaments (Blankevoort 1991, eq. 4-5) ---- */
typedef struct msk_ligament {
	char name[MSK_NAME];
	char base[MSK_NAME];
	char side;
	double k;               /* stiffness, N (force per unit strain) */
	double lr;              /* reference length in the reference posture, m */
	double er;              /* reference strain (fraction) */
	double l0;              /* zero-load length, m = lr / (1 + er) */
	double el;              /* transition strain (0.03) */
	double damping;         /* N s (0 = none) */
	int p0, np;
	int w0, nw;
} msk_ligament;

typedef struct msk_group {
	char name[MSK_NAME];    /* e.g. hip-flexion_r */
	int n;
	int *mus;               /* muscle indices */
} msk_group;

/* ---- contact spheres (foot-ground contact, lib/contact.c) ---- */
/* Parameters of OpenSim's SmoothSphereHalfSpaceForce (msk_contact.h). */
typedef struct msk_contact_par {
	double stiffness;       /* plane-strain modulus E, N/m^2 */
	double dissipation;     /* Hunt-Crossley c, s/m */
	double mu_s, mu_d;      /* static and dynamic friction coefficients */
	double mu_v;            /* viscous friction, s/m */
	double vt;              /* transition velocity, m/s */
	double cf;              /* constant_contact_force (smoothing), OpenSim's 1e-5 */
	double bd, bv;          /* hertz_smoothing 300, hunt_crossley_smoothing 50 */
} msk_contact_par;

typedef struct msk_csphere {
	char name[MSK_NAME];    /* e.g. s1_r */
	int body;
	double loc[3];          /* centre in the body frame, m */
	double r;               /* radius, m */
	msk_contact_par par;
} msk_csphere;

/* ---- markers (markers.tsv, .osim MarkerSet) ---- */
typedef struct msk_marker {
	char name[MSK_NAME];    /* e.g. R.ASIS */
	int body;
	double loc[3];          /* m, in the body frame */
	int fixed;              /* 1: kept where it is by marker placement (scaling) */
} msk_marker;

typedef struct msk_model {
	char name[128];
	char source[256];       /* where it came from (tables folder, .osim file) */
	double gravity[3];
	int nbody, njoint, ncoord, nmus, nlig, nwrap, npt, npw, ngroup;
	msk_body *body;
	msk_joint *joint;
	msk_coord *coord;
	msk_muscle *mus;
	msk_ligament *lig;
	msk_wrap *wrap;
	msk_ppoint *pt;
	msk_pathwrap *pw;
	msk_group *group;
	/* capacities (growth by the msk_model_add_* functions) */
	int cap_body, cap_joint, cap_coord, cap_mus, cap_lig, cap_wrap, cap_pt, cap_pw, cap_group;
	/* contact spheres (contact.tsv; none in a model without one) */
	int nsphere, cap_sphere;
	msk_csphere *sphere;
	int nmark, cap_mark;    /* markers */
	msk_marker *mark;
} msk_model;

msk_model *msk_model_new(void);          /* empty model with body 0 = ground */
void msk_model_free(msk_model *m);

/* Append an element (copied); return its index or a negative MSK_E*.
 * Function members are deep-copied; the caller keeps its own. */
int msk_model_add_body(msk_model *m, const msk_body *b);
int msk_model_add_joint(msk_model *m, const msk_joint *j);
int msk_model_add_coord(msk_model *m, const msk_coord *c);
int msk_model_add_wrap(msk_model *m, const msk_wrap *w);
int msk_model_add_point(msk_model *m, const msk_ppoint *p);
int msk_model_add_pathwrap(msk_model *m, const msk_pathwrap *pw);
int msk_model_add_muscle(msk_model *m, const msk_muscle *mu);   /* p0/np, w0/nw as set by caller */
int msk_model_add_ligament(msk_model *m, const msk_ligament *l);
int msk_model_add_group(msk_model *m, const char *name, int n, const int *mus);
int msk_model_add_sphere(msk_model *m, const msk_csphere *sp);

int msk_model_add_marker(msk_model *m, const msk_marker *k);
/* Marker index by name, -1 when absent. */
int msk_model_marker(const msk_model *m, const char *name);
/* Mirror a marker name to the left side: "R.ASIS" -> "L.ASIS" (lab style
 * "R." / "R_" prefix), else the "_r" rule of msk_side_mirror; 0 when the
 * name has no right-side marker. */
int msk_marker_mirror(const char *name, char *out, size_t n);

/* Index by name, -1 when absent. */
int msk_model_body(const msk_model *m, const char *name);
int msk_model_joint(const msk_model *m, const char *name);
int msk_model_coord(const msk_model *m, const char *name);
int msk_model_muscle(const msk_model *m, const char *name);
int msk_model_ligament(const msk_model *m, const char *name);
int msk_model_wrapobj(const msk_model *m, const char *name);
int msk_model_group(const msk_model *m, const char *name);

/* Defaults for the muscle fields the tables may leave out. */
void msk_muscle_defaults(msk_muscle *mu);

/* Fill q[] (length m->ncoord) with the default values. */
void msk_model_default_q(const msk_model *m, double *q);
/* Set coupled coordinates from the ones they follow (in place). */
void msk_model_couple(const msk_model *m, double *q);

double msk_model_total_mass(const msk_model *m);

/* The compiled model file (text, versioned: man/msk-model.5). */
#define MSK_MODEL_MAGIC "msk-model"
#define MSK_MODEL_FORMAT 1
int msk_model_write(const msk_model *m, FILE *fp);
/* Write to path through a temporary file and rename (no half-written file). */
int msk_model_save(const msk_model *m, const char *path, msk_err *err);
int msk_model_read(FILE *fp, const char *name, msk_model **out, msk_err *err);
int msk_model_load(const char *path, msk_model **out, msk_err *err);
/* A deep copy of m (through the compiled-model text, exact: %.17g).  0 or MSK_E*. */
int msk_model_copy(const msk_model *m, msk_model **out, msk_err *err);
/* Resolve a model argument: a name without '/' is looked up as
 * $MSK_SHAREDIR/models/<name>.msk (default MSK_SHAREDIR set at build time). */
int msk_model_resolve(const char *arg, char *path, size_t n);
const char *msk_sharedir(void);
/* Open a model given the way users name it: NAME (a compiled model under
 * $MSK_SHAREDIR/models/NAME.msk), a path to a compiled .msk file, a path
 * to a table folder (built on the fly, warnings dropped), or a path to an
 * OpenSim .osim file (imported on the fly). */
int msk_model_open(const char *arg, msk_model **out, msk_err *err);


/* ---- building a model from tables (lib/build.c), checks ---- */
/* Warnings collected by the builder and the checks, one line each. */
typedef struct msk_msgs { int n, cap; char **line; } msk_msgs;
int msk_msgs_add(msk_msgs *w, const char *fmt, ...)
#if defined(__GNUC__)
	__attribute__((format(printf, 2, 3)))
#endif
	;
void msk_msgs_clear(msk_msgs *w);

/* Build a model from the tables in folder dir (man/msk-tables.5): the right
 * leg as written, the left leg mirrored from it.  Data errors fail with
 * file:line:column in err; warnings go to warn (may be NULL). */
int msk_model_build(const char *dir, msk_model **out, msk_msgs *warn, msk_err *err);
/* Add the groups of a groups table (columns group, muscle; the format of a
 * model folder's groups.tsv; group names get the muscle's side, _r or _l)
 * to m.  A muscle m lacks: MSK_ENOTFOUND at file:line:col, or, with
 * optional set, 1 and nothing added. */
int msk_model_read_groups(msk_model *m, const char *file, int optional, msk_err *err);
/* Mirror name: "femur_r" -> "femur_l", "patellofemoral_r_tx" -> "patellofemoral_l_tx";
 * returns 0 when the name has no right-side marker. */
int msk_side_mirror(const char *name, char *out, size_t n);
/* Model-wide checks: positive masses/lengths/forces, MT length vs lts+lopt,
 * wrap bodies on the path's chain, ligament zero-load lengths, coordinate
 * defaults in range, left/right mirror symmetry (strict: errors, else
 * warnings).  Returns the number of errors; every finding goes to msgs. */
int msk_model_check(const msk_model *m, int strict_mirror, msk_msgs *msgs);

/* ---- seeded perturbation of the muscle parameters (lib/perturb.c) ----
 * Monte Carlo studies of Table 4's uncertainty: every muscle's F0, lopt and
 * lts multiplied by 1 + sd * z, z a standard normal truncated to |z| <= 3
 * (redrawn beyond), from msk_rng seeded with seed.  One draw per muscle
 * name without side (bflh_r and bflh_l get the same factors: Table 4 has one
 * value for both legs, and the model stays mirror-symmetric), in the model's
 * muscle order, three normals per muscle (F0, lopt, lts) whatever the SDs, so
 * a zero SD changes no other parameter's draw; placeholders are not drawn.
 * The same seed gives the same model bit for bit.  An MT length maximum
 * (lmt_max) below the perturbed lts + lopt cos(pennation) is raised to it,
 * with a warning in warn.  Each sd in [0, MSK_PERTURB_SD_MAX]; returns 0 or
 * MSK_ERANGE (err says which). */
#define MSK_PERTURB_SD_MAX 0.3      /* so a factor stays >= 0.1 */
typedef struct msk_perturb {
	unsigned long long seed;
	double sd_f0, sd_lopt, sd_lts;  /* relative standard deviations (0.1 = 10 %) */
} msk_perturb;
int msk_model_perturb(msk_model *m, const msk_perturb *p, msk_msgs *warn, msk_err *err);
/* Specific tension used to check F0 against PCSA, N/m^2 (31.8 N/cm^2: the
 * value Table 4 of the paper uses). */
#define MSK_SPECIFIC_TENSION 318000.0

/* ---- the rules every model element obeys, whatever its source (lib/valid.c) ----
 * The table builder, the compiled-model reader and the importers call these
 * (one rule, one place).  Each returns 0, or MSK_ERANGE with why->field (the
 * table column the rule concerns: "mass", "u_rec", "x" ...) and why->msg.
 * Beyond the signs the equations need, magnitudes are bounded to what is
 * physically meaningful for a human limb, so nothing downstream overflows. */
#define MSK_MAX_LENGTH 100.0        /* m: positions, lengths, wrap dimensions */
#define MSK_MAX_ANGLE 1000.0        /* rad: frame orientations */
#define MSK_MAX_COORD 1e6           /* coordinate ranges and defaults (rad or m) */
#define MSK_MAX_FNVAL 1e6           /* knots, values, coefficients, scales of functions */
#define MSK_MAX_MASS 1000.0         /* kg */
#define MSK_MAX_INERTIA 1000.0      /* kg m^2 */
#define MSK_MAX_GRAVITY 1000.0      /* m/s^2 per axis */
#define MSK_MAX_FORCE 1e6           /* N */
#define MSK_MAX_STIFFNESS 1e8       /* N per unit strain, N s */
typedef struct msk_why { const char *field; char msg[400]; } msk_why;
/* names: 1..MSK_NAME-1 characters, no space or control character, not "-" */
int msk_model_valid_name(const char *name, msk_why *why);
int msk_model_valid_fn(const msk_fn *f, const char *field, const char *what, msk_why *why);
int msk_model_valid_gravity(const double g[3], msk_why *why);
int msk_model_valid_body(const msk_body *b, msk_why *why);
/* m (may be NULL) gives the coordinates the axes name */
int msk_model_valid_joint(const msk_model *m, const msk_joint *j, msk_why *why);
int msk_model_valid_coord(const msk_coord *c, msk_why *why);
int msk_model_valid_wrap(const msk_wrap *w, msk_why *why);
int msk_model_valid_point(const msk_ppoint *p, msk_why *why);
int msk_model_valid_muscle(const msk_muscle *u, msk_why *why);
int msk_model_valid_ligament(const msk_ligament *l, msk_why *why);
/* Every element of m through the rules above; the first failure in err
 * (file fname, no line).  0 or MSK_ERANGE. */
int msk_model_validate(const msk_model *m, const char *fname, msk_err *err);

/* ---- command-line helpers shared by the tools (lib/cli.c) ---- */
/* Parse "C=V,C=V,..." (V in degrees for rotational coordinates, metres for
 * translations) into q.  A value outside a coordinate's range is accepted
 * with a line in warn.  Returns 0, MSK_EPARSE (malformed: the tool's usage
 * error) or MSK_ENOTFOUND / MSK_EINVAL (unknown or coupled coordinate: a data
 * error); err->msg says which. */
int msk_cli_pose(const msk_model *m, const char *spec, double *q, msk_msgs *warn, msk_err *err);
/* The same with flags: MSK_CLI_STRICT refuses locked coordinates and values
 * outside a coordinate's range (MSK_ERANGE) instead of warning;
 * MSK_CLI_SPEED reads speeds (deg/s, m/s; no range check, free coordinates
 * only).  opt is the option letter named in messages ('p', 'w'). */
enum { MSK_CLI_STRICT = 1, MSK_CLI_SPEED = 2 };
int msk_cli_pose_ex(const msk_model *m, const char *spec, double *q, int flags, int opt,
                    msk_msgs *warn, msk_err *err);
/* One number of an option: the whole of s a finite number (strtod, the C
 * locale's syntax) in [lo, hi].  0, MSK_EPARSE (not a finite number, or
 * trailing text) or MSK_ERANGE (outside [lo, hi]; *v is set).  Every tool's
 * numeric options go through it, so "1e3", " 5", "5x", "nan" and "inf" mean
 * the same everywhere. */
int msk_cli_num(const char *s, double lo, double hi, double *v);
/* Parse "LO:HI[:STEP]" (STEP 1 when absent).  0 or MSK_EPARSE. */
int msk_cli_range(const char *s, double *lo, double *hi, double *step);
/* The sweep grid of coordinate c from a -r spec (NULL: its whole range, step
 * 1 deg or 1 mm), in degrees (metres): *lo, *step and the count *nk.  A range
 * beyond c's limits is clipped to them, keeping the grid, with a line in
 * warn.  Returns 0, MSK_EPARSE (malformed), MSK_ERANGE (empty range, or more
 * than MSK_CLI_MAXGRID points) -- both usage errors -- or MSK_EINVAL (nothing
 * left after clipping, or a coordinate without finite limits). */
#define MSK_CLI_MAXGRID 10000000
int msk_cli_grid(const msk_coord *c, const char *spec, double *lo, double *step, int *nk,
                 msk_msgs *warn, msk_err *err);
/* Exit status after printing help or version text to stdout: 0, or 1 when
 * the text could not be written (the caller prints the message). */
int msk_cli_stdout_status(void);

/* The state a table's simulation starts from, carried in the table itself
 * ("## msk-state: OPTIONS" comment lines, msk-tables(5)): the options of
 * simulate(1) that set it: -k STEP, -d DT (output interval), -p C=V,...,
 * -w C=V,... and -K C,..., and for gaitfit -W's walking the model (-m),
 * the ground scene (-G) and the flags -F (free pelvis), -f (fast mode), -T
 * (rigid tendons).
 * gaitfit -F writes it so that simulate reproduces the fit.  The strings
 * are the caller's (msk_cli_state_free); of several lines, later ones
 * replace -k and -d, -p/-w values add up, -K lists join. */
#define MSK_CLI_STATE "msk-state:"
typedef struct msk_cli_state {
	double step, dt;        /* 0: not given */
	char *pose, *speeds, *lock;     /* NULL: not given */
	char *model, *scene;    /* -m MODEL (a path: relative to the table's
	                         * folder), -G SCENE; NULL: not given */
	int free_pelvis, fast, rigid;   /* -F, -f, -T: 1 when given */
} msk_cli_state;
/* Read every msk-state line of the comments c[n] (other lines are ignored)
 * into st (msk_cli_state_free after use).  0, or MSK_EPARSE naming the
 * file and the line's text when a line has an unknown option or a bad
 * value, or MSK_ENOMEM. */
int msk_cli_state_read(const char *file, const char *const *c, int n, msk_cli_state *st, msk_err *err);
void msk_cli_state_free(msk_cli_state *st);

#endif
