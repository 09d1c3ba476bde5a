/* SPDX-License-Identifier: BSD-2-Clause */
/* msk_sim.h -- forward dynamics of a model on ODE (lib/sim*.c).
 *
 * Include after msk.h.  (To be included by msk.h.)
 *
 * The skeleton is a set of ODE rigid bodies (double precision) joined by ODE
 * joints built from the model's joints:
 *   weld      no free coordinate (ground_pelvis, the locked lumbar joint, any
 *             joint whose coordinates are all locked): the child is merged
 *             into its parent's rigid body (masses and inertias composed);
 *   hinge     one free rotational coordinate driving every moving axis of the
 *             joint (ankle, subtalar, mtp, and the coupled walker knee): an
 *             ODE hinge about the instantaneous screw axis of the joint at the
 *             current coordinate, re-aimed every step, with coordinate
 *             projection (see lib/sim_kin.c: exact coupled kinematics, no drift);
 *   ball      three free rotations r1 r2 r3 (identity functions, orthonormal
 *             axes, no translation; the hip): ODE ball + Euler AMotor (stops);
 *   driven    every moving axis follows a coordinate of another joint (the
 *             patella): the body is placed from the coordinates, its mass is
 *             lumped into its parent, and forces on it are passed on by
 *             virtual work (to the parent body and to the driving coordinate);
 *   free      with msk_sim_opts.free_pelvis, the weld from ground to the root
 *             body becomes a free 6-DoF body; so does a joint from ground
 *             with six coordinates of its own, each axis an identity (or
 *             negated) function of one, three rotations about independent
 *             axes and three translations (OpenSim's ground_pelvis
 *             CustomJoint): an ODE free body whose coordinates are read
 *             back from its pose after every step (Newton on the joint's
 *             kinematics, lib/sim_kin.c); without free_pelvis that joint is
 *             welded at its coordinates' initial values.
 * Clamped coordinates get ODE joint stops at their range (soft, see
 * stop_k), passive joint moments act on the known lower-limb coordinates
 * (below).  Muscles and ligaments pull on the bodies at the points of their
 * paths (msk_path_eval, wrap tangent points included; wrapped muscle paths
 * are held on their bodies between exact evaluations, path_tol).  Muscle states: activation by
 * an exponential step, fibre length (elastic tendons) by implicit Euler with
 * a scalar safeguarded Newton per muscle.  Units SI/radians.
 *
 * Fast mode (msk_sim_opts.fast, simulate -f; default step MSK_SIM_FAST_STEP):
 * MTU and ligament lengths and moment arms come from a fit of the exact
 * paths over the coordinates each crosses (msk_surrogate.h: tensor-product
 * cubic B-splines, built at msk_sim_new in ~0.3 s for the default model, or
 * shared through msk_sim_opts.surr), and the generalised forces r_c F act
 * as joint torques (hinges about their axis, the ball hip as the torque
 * with those coordinate components), not as forces at the path points.
 * Joint motion is the same up to the fit (see test_sim: fast vs default
 * mode within 1.2 deg over 1 s of the Fig. 15 run); the joint reactions
 * (msk_sim_reaction) are not: they lack the compression of the muscle lines
 * of action across the joint.  The step is made second order where cheap:
 * a leapfrog start (the first step's velocity set to the half-step value,
 * the free root too), BDF2 for the fibre lengths, an exponential
 * activation step, and the passive moments and the stops of the re-aimed
 * hinges and ball joints as centred spring-damper motor rows
 * (lib/sim_passive.c, pas_motor; the stops' penetration averaged over the step's sweep;
 * fixed-axis hinges keep ODE's stop).  Step h vs h/4, every coordinate,
 * every step over 1 s (test_sim): the Fig. 15 run within 0.2 deg at 4 ms;
 * pulse trains on all muscles (the benchmark's run) within 0.29 deg at
 * 2.5 ms, 0.40 at 4 ms, 0.61 at 5 ms (the ankle's stop impacts), which is
 * why the default step is 4 ms. */
#ifndef MSK_SIM_H
#define MSK_SIM_H

typedef struct msk_sim msk_sim;
struct msk_surr;

typedef struct msk_sim_opts {
	double step;            /* integration step, s [MSK_SIM_STEP] */
	int free_pelvis;        /* 1: the root weld to ground becomes a free body */
	int rigid_tendon;       /* 1: rigid tendons (no fibre state) */
	const double *q0;       /* initial coordinates [ncoord] (rad, m) or NULL: defaults */
	const double *qd0;      /* initial speeds [ncoord] (rad/s, m/s) or NULL: zero;
	                         * used on the free coordinates, coupled ones follow
	                         * their driver, locked ones are 0.  To hold a
	                         * coordinate, lock it in the model (coord.locked = 1,
	                         * coord.def = its value: what gaitfit and simulate -K
	                         * do) */
	double speed_max;       /* divergence: |coordinate speed| limit, rad/s [200] */
	double energy_max;      /* divergence: kinetic energy limit, J [1e5] */
	int no_passive;         /* 1: no passive joint moments (see below) [0: on] */
	double damping;         /* viscous joint damping, N m s/rad, on every free
	                         * rotational coordinate; < 0: the defaults of the
	                         * passive-moment table (0 elsewhere) [-1] */
	double stop_k, stop_d;  /* joint stops as spring-dampers: N m/rad, N m s/rad;
	                         * stop_k <= 0: rigid stops [MSK_SIM_STOP_K, _D] */
	double path_tol;        /* wrapped muscle paths: exact evaluation when a
	                         * coordinate the muscle crosses has moved by more
	                         * than path_tol (rad) since the last one, else the
	                         * tangent points are held on their bodies (lib/sim_path.c);
	                         * 0: exact every step [MSK_SIM_PATH_TOL] */
	int fast;               /* 1: fast mode (below) [0] */
	const struct msk_surr *surr;  /* fast mode: a fit of m to use (msk_surr_new;
	                         * not owned, must outlive the simulation) or
	                         * NULL: the simulation fits its own */
	struct msk_scene *scene; /* ground contact: the model's contact spheres
	                         * (msk_model.sphere) against this scene
	                         * (msk_contact.h; not owned, must outlive the
	                         * simulation), or NULL: no contact [NULL] */
	const double *root_v0;  /* free root: initial angular velocity (rad/s)
	                         * and velocity of its centre of mass (m/s),
	                         * ground axes [6], or NULL: at rest */
	double act_torque, act_speed, act_power; /* external joint torques
	                         * (msk_sim_set_torque): actuator bounds, N m,
	                         * rad/s, W; <= 0: none [0] */
} msk_sim_opts;

#define MSK_SIM_STEP 0.001
/* msk_sim_new refuses an initial coordinate beyond +-MSK_SIM_Q_MAX (rad or
 * m) and an initial speed beyond speed_max (MSK_ERANGE, naming it); an
 * error of the physics engine (ODE) is MSK_EDIVERGE with its message, never
 * an abort. */
#define MSK_SIM_Q_MAX 1000.0
/* The most steps a run takes (1e12: 31 years of simulated time at 1 ms):
 * the bound for step counts derived from user numbers (msk_step_count). */
#define MSK_SIM_MAX_STEPS 1000000000000L
#define MSK_SIM_FAST_STEP 0.004     /* default step of the fast mode, s */
#define MSK_SIM_PATH_TOL (0.5 * 3.14159265358979323846 / 180)
#define MSK_SIM_STOP_K MSK_PASSIVE_STOP_K
#define MSK_SIM_STOP_D MSK_PASSIVE_STOP_D

/* Passive joint moments (msk_sim_opts.no_passive = 0): the coordinates
 * whose name (without _r/_l) is in msk_passive_table get its elastic moment
 * plus viscous damping (msk_passive.h), applied through ODE angular motors
 * as a linearly implicit spring-damper (stable at any step, see
 * lib/sim_passive.c).  Joint stops (clamped coordinates, paper Table 6) are
 * ODE stops that act as a one-sided spring-damper (stop_k, stop_d) beyond
 * the range.  The elastic passive moment of coordinate c of a model at q
 * (N m; 0 when not in the table or disabled): */
double msk_sim_passive_moment(const msk_sim *s, int c, double q);

void msk_sim_opts_default(msk_sim_opts *o);

/* Build the simulation of model m (m must outlive it).  Muscles start with
 * excitation and activation at their minimum and the fibres in static
 * equilibrium (msk_sim_start changes that).  0 or MSK_E* (err says why,
 * e.g. a joint kind that cannot be represented). */
int msk_sim_new(const msk_model *m, const msk_sim_opts *o, msk_sim **out, msk_err *err);
void msk_sim_free(msk_sim *s);

/* Excitations u[nmus] (placeholders ignored; values clipped to [0, 1]) held
 * over the next step.  For a second-order step pass the excitation's mean
 * over the step or its value at the step's midpoint (simulate does the
 * latter); the value at the step's end shifts the input by h/2 (an O(h)
 * error: under pulse trains 1.5 deg at 2.5 ms in fast mode). */
void msk_sim_set_excitation(msk_sim *s, const double *u);
/* The input rule of a step (the one place it is written): the step from
 * time t to t + h holds the input at its midpoint.  msk_sim_input_time is
 * that midpoint for the next step of s, msk_sim_time(s) + h / 2 (a tool
 * whose input clock starts at t0 adds t0).  msk_sim_input_at interpolates
 * the input there between two samples, ua at ta and ub at ta + span:
 * u[k] = (1 - w) ua[k] + w ub[k], w = (t - ta) / span clipped to [0, 1]
 * (1 when span <= 0), for k in idx[0..n-1], or 0..n-1 when idx is NULL. */
double msk_sim_input_time(const msk_sim *s);
void msk_sim_input_at(double t, double ta, const double *ua, double span, const double *ub,
                      int n, const int *idx, double *u);
/* Set excitations, activations = clip(u) and fibres in static equilibrium at
 * the current posture (the start of a run).  0 or MSK_E*. */
int msk_sim_start(msk_sim *s, const double *u, msk_err *err);
/* The same from a given muscle state (an OpenSim states file, simulate -I):
 * activations a[nmus] (NaN or a NULL array: clip(u)) in [amin, 1], fibre
 * lengths lm[nmus] in m (NaN or NULL: static equilibrium; ignored with
 * rigid tendons) in (0, 10 lopt).  0, MSK_ERANGE naming the muscle, or
 * MSK_E*. */
int msk_sim_start_state(msk_sim *s, const double *u, const double *a, const double *lm, msk_err *err);

/* Advance one step.  0, or MSK_EDIVERGE (NaN, absurd speed, runaway energy,
 * muscle state failure: err->msg names the time and the element), or another
 * MSK_E*.  After a failure the state is not valid. */
int msk_sim_step(msk_sim *s, msk_err *err);

double msk_sim_time(const msk_sim *s);
double msk_sim_step_size(const msk_sim *s);
/* Coordinates [ncoord] (rad or m), speeds, accelerations (backward difference
 * of the speeds over the last step; 0 before the first step). */
const double *msk_sim_q(const msk_sim *s);
const double *msk_sim_qd(const msk_sim *s);
const double *msk_sim_qdd(const msk_sim *s);
/* 1 when coordinate c is a degree of freedom of the simulation (not locked,
 * not coupled, not on a welded joint; a free root's own coordinates
 * included). */
int msk_sim_coord_free(const msk_sim *s, int c);

typedef struct msk_sim_mus {
	double u;       /* excitation */
	double a;       /* activation */
	double lm;      /* fibre length, m */
	double lmt;     /* MTU length, m */
	double vmt;     /* MTU lengthening velocity, m/s */
	double ft;      /* tendon force, N */
} msk_sim_mus;
void msk_sim_muscle(const msk_sim *s, int i, msk_sim_mus *out);
/* Ligament i: length (m), strain (l - l0)/l0, force (N). */
void msk_sim_ligament(const msk_sim *s, int i, double *len, double *strain, double *force);

/* Reaction of joint j on its child during the last step, in ground axes:
 * force f (N) and moment mo (N m) about the joint centre (origin of the
 * child-side joint frame).  Returns 1 when the joint has an ODE joint, 0
 * (zeros) for welded/driven joints. */
int msk_sim_reaction(const msk_sim *s, int j, double f[3], double mo[3]);

/* Kinetic and gravitational potential energy (J) of the ODE bodies; returns
 * their sum. */
double msk_sim_energy(const msk_sim *s, double *kin, double *pot);

/* Pose of body b in ground at the current state. */
void msk_sim_body_pose(const msk_sim *s, int b, msk_pose *X);
/* 1 when body b is the free root body (free_pelvis), 2 when that root
 * carries its own six coordinates (an imported ground_pelvis CustomJoint:
 * they are the state, msk_sim_coord_free; see "free" above). */
int msk_sim_body_free(const msk_sim *s, int b);

/* z-x-y body-fixed angles (OpenSim pelvis tilt, list, rotation) of R. */
void msk_sim_angles_zxy(const double R[9], double a[3]);
/* x-y-z body-fixed angles (msk_rot_xyz's, a joint frame's orientation) of R. */
void msk_sim_angles_xyz(const double R[9], double a[3]);
/* Angular velocity w (rad/s) of body b and velocity v (m/s) of the ground
 * point x moving with it, ground axes, at the current state (ODE's body
 * velocities: after a step, the half-step ones of the leapfrog scheme). */
void msk_sim_body_vel(const msk_sim *s, int b, const double x[3], double v[3], double w[3]);
/* An external wrench on the free root body for the next step only (a
 * residual actuator): force f (N) at the ground point x plus a torque t
 * (N m), ground axes.  0, or MSK_EINVAL when the simulation has no free
 * root. */
int msk_sim_add_root_wrench(msk_sim *s, const double f[3], const double x[3], const double t[3], msk_err *err);

/* ---- the free root's start (lib/sim_root.c) ----
 * The six coordinates of OpenSim's free pelvis joint, as the free-root
 * skeleton names them (msk_invdyn_free_root: <root>_tilt, _list, _rotation,
 * z-x-y body-fixed angles in rad; _tx, _ty, _tz, the root body's origin in
 * ground, m), follow m's coordinates in qs[ncoord + 6] and their rates in
 * qds.  msk_sim_root_place sets m's welded root joint (the weld
 * msk_sim_opts.free_pelvis frees) to that pose (child frame at the body's
 * origin) and, when v0 is not NULL, gives the twist msk_sim_opts.root_v0
 * that goes with qds: the root body's angular velocity and the velocity of
 * the centre of mass of the bodies it carries rigidly (every joint between
 * locked), ground axes.  skel: the free-root skeleton of m with its root at
 * the ground frame (gaitfit's), or NULL: built here.  0, MSK_EINVAL (no
 * welded root), MSK_ERANGE (a value not finite) or MSK_ENOMEM.
 * msk_sim_root_pose gives the six coordinates of m's root weld as it is
 * (0, or MSK_EINVAL without a welded root). */
int msk_sim_root_place(msk_model *m, const msk_model *skel, const double *qs, const double *qds, double v0[6], msk_err *err);
int msk_sim_root_pose(const msk_model *m, double q6[6]);
/* The residual actuators of the free root as a wrench in ground axes:
 * generalised forces r6 of its six coordinates (tilt, list, rotation in
 * N m; tx, ty, tz in N) at the angles ang[3] (z-x-y, rad) -> the force f
 * (N) at the root body's origin and the torque t (N m) that do that work
 * (t = E^-T r, E the angular velocity per unit angle rate), for
 * msk_sim_add_root_wrench. */
void msk_sim_root_wrench(const double ang[3], const double r6[6], double f[3], double t[3]);

/* ---- ground contact and external joint torques (lib/sim_contact.c) ----
 * Contact: every contact sphere of the model (msk_model.sphere) against
 * opts.scene, OpenSim's smooth Hunt-Crossley force with smooth Coulomb and
 * viscous friction (msk_contact.h), evaluated at the start of each step
 * (positions q_n, ODE's body velocities) and applied to the sphere's body at
 * the contact point.  msk_sim_new fails (MSK_ERANGE, the sphere named) when
 * a sphere starts below the floor or inside a box (indentation above
 * MSK_SIM_START_DEPTH times its radius: 16 mm for the default spheres, whose
 * share of standing weight needs 7.5 mm), or (MSK_EUNSUP) sits on a driven
 * body (the patella). */
#define MSK_SIM_START_DEPTH 0.5
/* Number of contact spheres (0 without a scene). */
int msk_sim_nsphere(const msk_sim *s);
/* Force on contact sphere i (model index) during the last step, ground axes:
 * f (N), the point x where it acts (the force-weighted mean of its contact
 * points; the sphere's lowest point when there is no force), and its
 * normal component fn (N). */
void msk_sim_sphere(const msk_sim *s, int i, double x[3], double f[3], double *fn);
/* Resultant on the spheres whose body name ends in "_<side>" (side 'r' or
 * 'l'), as OpenSim's external load on the floor plane (msk_contact_cop, no
 * centre of pressure below 1 N of normal force): force F, point P, free
 * moment T along the floor normal.  Returns the number of spheres of that
 * side. */
int msk_sim_grf(const msk_sim *s, char side, double F[3], double P[3], double *T);
/* Unit normal of the scene's floor (0 1 0 without a scene). */
const double *msk_sim_floor_normal(const msk_sim *s);

/* External joint torques tau[ncoord] (N m; 0 = none), held over the next
 * step on rotational coordinates of hinge and ball joints (not the free
 * root), each clipped by the actuator bounds of the options
 * (msk_sim_act_limit at the coordinate's current speed).  0, or MSK_EINVAL
 * when a nonzero torque is on a coordinate that cannot take one (err says
 * which and why). */
int msk_sim_set_torque(msk_sim *s, const double *tau, msk_err *err);
/* Applied torques [ncoord] (after the bounds) of the last step. */
const double *msk_sim_torque(const msk_sim *s);
/* 1 when coordinate c can take an external torque. */
int msk_sim_torque_ok(const msk_sim *s, int c);
/* An actuator's torque at speed w (rad/s) for a command tau: |tau| <=
 * tmax; while it drives the motion (tau w > 0) the torque-speed line
 * |tau| <= tmax (1 - |w| / wmax) (nothing beyond wmax; with no tmax, no
 * torque beyond wmax); |tau w| <= pmax.  A bound <= 0 is absent. */
double msk_sim_act_limit(double tau, double w, double tmax, double wmax, double pmax);

/* The state of a simulation as bytes (lib/sim_state.c): everything a step
 * reads, ODE's bodies included, so that a restored simulation continues bit
 * for bit as the saved one did.  For the same model and options in the same
 * build (a header checks the sizes).  0 or MSK_EINVAL (too small a buffer, a
 * state of another model or mode). */
size_t msk_sim_state_size(const msk_sim *s);
int msk_sim_state_save(const msk_sim *s, void *buf, size_t n, msk_err *err);
int msk_sim_state_restore(msk_sim *s, const void *buf, size_t n, msk_err *err);

#endif
