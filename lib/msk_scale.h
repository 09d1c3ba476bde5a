/* SPDX-License-Identifier: BSD-2-Clause */
/* msk_scale.h -- scaling a model to a subject (included by msk.h only).
 *
 * OpenSim's ScaleTool, step by step:
 *  - scale factors per body, from measurements (the mean over a static
 *    trial's time range of the distance between marker pairs, divided by the
 *    same distance on the model at its default pose, averaged over the
 *    pairs of a measurement) or given by hand;
 *  - every length in a body's frame multiplied by its factors (per axis):
 *    the COM, joint frames located in the body (as parent and as child),
 *    path points, wrap surfaces (origin and size), ligament attachments,
 *    markers, moving-point functions; the joint-axis functions that carry
 *    translations (the knee's) scaled by the parent's factor;
 *  - masses: to the subject's total, either every body by the same factor
 *    (preserve_mass_distribution) or each body by its volume change s_x s_y
 *    s_z followed by one factor to reach the total; inertias with the mass
 *    and the squares of the factors (OpenSim's Body::scaleInertialProperties);
 *  - optimal fibre and tendon slack lengths times the ratio of the
 *    muscle-tendon length at the default pose after and before scaling;
 *    ligament reference and zero-load lengths likewise.
 * Then marker placement: IK on the static trial and the free markers moved
 * onto where they were measured (mean over the placement time range).
 */
#ifndef MSK_SCALE_H
#define MSK_SCALE_H

typedef struct msk_scale_pair { char a[MSK_NAME], b[MSK_NAME]; } msk_scale_pair;

typedef struct msk_scale_meas {
	char name[MSK_NAME];
	int apply;
	int npair;
	msk_scale_pair *pair;
	int nbody;
	char (*body)[MSK_NAME];
	int (*axes)[3];         /* which axes of each body it scales */
	long line;
} msk_scale_meas;

typedef struct msk_scale_manual {
	char body[MSK_NAME];
	double s[3];
	int apply;
	long line;
} msk_scale_manual;

typedef struct msk_scale_setup {
	char file[256];
	char name[MSK_NAME];
	double mass;            /* kg, <= 0: keep the model's */
	double height;
	char model_file[512], marker_set_file[512];
	int scaler_apply;
	int norder, order[2];   /* 0 measurements, 1 manualScale, in the order given */
	char marker_file[512];
	double t0, t1;
	int has_range;
	int preserve_mass;
	char output_model_file[512], output_scale_file[512];
	int nmeas;
	msk_scale_meas *meas;
	int nmanual;
	msk_scale_manual *manual;
	/* MarkerPlacer */
	int placer_apply;
	char placer_marker_file[512];
	double pt0, pt1;
	int placer_has_range;
	char placer_model_file[512], placer_motion_file[512];
	double max_marker_movement;   /* m, < 0: no limit */
	int ntask;
	msk_ik_task *task;
} msk_scale_setup;
/* Read a <ScaleTool> set-up (lib/ik_setup.c).  "Unassigned" and empty file
 * names read as "".  0 or MSK_EPARSE with file:line. */
int msk_scale_setup_read(const char *path, msk_scale_setup **out, msk_err *err);
void msk_scale_setup_free(msk_scale_setup *s);

/* Scale factors of every body (s[3 * nbody], 1 for bodies not scaled). */
/* Measured factor of one measurement: mean over its pairs of
 * (mean over frames t0..t1 of |x_a - x_b|) / (model distance at q0).
 * Frames where a pair has a gap are left out of that pair's mean; a pair
 * missing in every frame fails with MSK_EINVAL naming it.  Markers the model
 * or the trial lacks: MSK_ENOTFOUND naming them. */
int msk_scale_measure(const msk_model *m, const double *q0, const msk_trc *trc, double t0, double t1,
                      const msk_scale_meas *meas, double *factor, msk_err *err);
/* Apply factors s[3 * nbody] to m in place (lengths, muscles, ligaments,
 * inertias; masses unchanged here). */
int msk_scale_apply(msk_model *m, const double *s, msk_err *err);
/* Scale the masses to total mass M: preserve = 1 multiplies every mass by
 * M / total; preserve = 0 first scales each body's mass by its volume change
 * (sx sy sz) and then all by one factor to reach M.  Inertias follow the
 * masses.  s as given to msk_scale_apply (used when preserve = 0). */
int msk_scale_mass(msk_model *m, const double *s, double M, int preserve);

/* Marker placement: markers that are not fixed are moved to the mean, over
 * the frames, of their measured positions expressed in their body at the
 * pose q[f * ncoord] of that frame (the IK solution).  Frames where a marker
 * has a gap are left out; a marker never seen keeps its place.  max_move >= 0
 * limits how far a marker may move (m); a longer move is cut to it.
 * Returns the number of markers moved. */
int msk_scale_place_markers(msk_model *m, const msk_trc *trc, const long *frames, int nf,
                            const int *trc_of, const double *q, double max_move);

/* Scale factors s[3 * nbody] from a set-up: 1 everywhere, then the steps of
 * <scaling_order> in order: measurements (each applied measurement's factor
 * on the axes of the bodies it lists; trc over t0..t1 at the default pose)
 * and manual scales (each applied <Scale>).  A body the model lacks goes to
 * warn and is skipped.  0 or MSK_E* with err (file:line of the set-up). */
int msk_scale_factors(const msk_model *m, const msk_scale_setup *su, const msk_trc *trc, double t0, double t1,
                      double *s, msk_msgs *warn, msk_err *err);
/* Marker placement on the static trial: the markers' mean over frames
 * f0..f1 (OpenSim's MarkerPlacer), one IK solve with the given tasks (all
 * markers, weight 1 when ntask = 0; unknown names go to warn), the free
 * markers moved onto their measured places.  q[ncoord] receives the static
 * pose; res the IK's marker errors (before the move).  Returns the number
 * of markers moved or a negative MSK_E*. */
int msk_scale_place(msk_model *m, const msk_trc *trc, long f0, long f1, const msk_ik_task *task, int ntask,
                    const char *file, double max_move, double *q, msk_ik_frame *res, msk_msgs *warn, msk_err *err);

#endif
