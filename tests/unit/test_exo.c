/* SPDX-License-Identifier: BSD-2-Clause */
/* test_exo.c -- external joint torques (lib/sim_contact.c): the actuator
 * bounds against their closed forms, torques refused where a coordinate
 * cannot take one, a torque balancing gravity exactly, and the closed loop
 * of the exoskeleton example: a PD controller on LCM (memq://, one process:
 * it answers each msk_state_t with an msk_torque_t) holds the knee of the
 * hanging leg at 30 deg against gravity with every muscle off.
 * With "log PATH" it writes a file:// log of constant torque commands
 * for tests/simulate/exo.sh (simulate -E). */
#include "msk.h"
#include "msk_sim.h"
#include "tap.h"

#include <stdlib.h>

#include <lcm/lcm.h>
#include "msk_state_t.h"
#include "msk_torque_t.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180)

/* the controller: tau = kp (q* - q) - kd qd on knee_angle_r */
typedef struct pd { lcm_t *lc; double kp, kd, qref; int n; } pd;
static void on_state(const lcm_recv_buf_t *rb, const char *ch, const msk_state_t *st, void *user)
{
	pd *c = user;
	msk_torque_t cmd;
	char *name = "knee_angle_r";
	double tau = 0;
	int i;
	(void)rb; (void)ch;
	for (i = 0; i < st->nq; i++)
		if (!strcmp(st->coord[i], "knee_angle_r")) tau = c->kp * (c->qref - st->q[i]) - c->kd * st->qd[i];
	cmd.utime = 0; cmd.t = st->t; cmd.n = 1; cmd.coord = &name; cmd.tau = &tau;
	msk_torque_t_publish(c->lc, "MSK_TORQUE", &cmd);
	c->n++;
}
typedef struct plant { const msk_model *m; double *tau, t; int got; } plant;
static void on_torque(const lcm_recv_buf_t *rb, const char *ch, const msk_torque_t *msg, void *user)
{
	plant *p = user;
	int i;
	(void)rb; (void)ch;
	for (i = 0; i < msg->n; i++) {
		int c = msk_model_coord(p->m, msg->coord[i]);
		if (c >= 0) p->tau[c] = msg->tau[i];
	}
	p->t = msg->t;
	p->got++;
}

static msk_model *hanging(double *q, int *knee)
{
	msk_model *m = NULL;
	msk_err err;
	int c;
	if (msk_model_open("default", &m, &err)) { printf("# cannot open the default model: %s\n", err.msg); return NULL; }
	msk_model_default_q(m, q);
	/* pelvis fixed, every coordinate locked but the right knee: the shank
	 * and foot hang from it (gravity extends the knee; seated, the hip
	 * flexed, the stretched hamstrings would dominate) */
	for (c = 0; c < m->ncoord; c++) {
		const char *n = m->coord[c].name;
		if (m->coord[c].indep >= 0 || !strcmp(n, "knee_angle_r")) continue;
		m->coord[c].locked = 1;
		m->coord[c].def = q[c];
	}
	*knee = msk_model_coord(m, "knee_angle_r");
	q[*knee] = 30 * DEG;
	msk_model_couple(m, q);
	return m;
}

static int write_log(const char *path)
{
	char url[1200];
	lcm_t *lc;
	int k;
	snprintf(url, sizeof url, "file://%s?mode=w", path);
	if (!(lc = lcm_create(url))) return 1;
	for (k = 0; k <= 100; k++) {
		msk_torque_t cmd;
		char *name = "knee_angle_r";
		double tau = 12;
		cmd.utime = 0; cmd.t = 0.001 * k; cmd.n = 1; cmd.coord = &name; cmd.tau = &tau;
		msk_torque_t_publish(lc, "MSK_TORQUE", &cmd);
	}
	lcm_destroy(lc);
	return 0;
}

int main(int argc, char **argv)
{
	if (argc == 3 && !strcmp(argv[1], "log")) return write_log(argv[2]);
	/* 1. actuator bounds */
	near(msk_sim_act_limit(50, 0, 20, 0, 0), 20, 0, "torque bound: 50 -> 20 N m");
	near(msk_sim_act_limit(-50, 0, 20, 0, 0), -20, 0, "torque bound: -50 -> -20 N m");
	near(msk_sim_act_limit(15, 2, 20, 8, 0), 20 * (1 - 2.0 / 8), 1e-15, "torque-speed line while driving: 20 (1 - 2/8) = 15 -> 15");
	near(msk_sim_act_limit(18, 2, 20, 8, 0), 15, 1e-15, "torque-speed line while driving: 18 -> 15");
	near(msk_sim_act_limit(-18, 2, 20, 8, 0), -18, 1e-15, "braking (tau w < 0): the torque bound only");
	near(msk_sim_act_limit(5, 9, 20, 8, 0), 0, 0, "beyond the no-load speed: no driving torque");
	near(msk_sim_act_limit(18, 2, 20, 0, 30), 15, 1e-15, "power bound: |tau w| <= 30 W at 2 rad/s -> 15 N m");
	near(msk_sim_act_limit(-18, 2, 20, 0, 30), -15, 1e-15, "power bound while braking too");
	near(msk_sim_act_limit(7, 3, 0, 0, 0), 7, 0, "no bounds: the command");
	near(msk_sim_act_limit(NAN, 1, 0, 0, 0), 0, 0, "NaN command: no torque");
	{
		double q[256], tau[256];
		int knee, c, k, rc;
		msk_model *m = hanging(q, &knee);
		msk_sim_opts o;
		msk_sim *s = NULL;
		msk_err err;
		double *u;
		ok(m != NULL, "the default model, the right leg hanging");
		if (!m) return tap_done();
		u = calloc((size_t)m->nmus, sizeof(double));
		memset(tau, 0, sizeof tau);
		msk_sim_opts_default(&o);
		o.q0 = q;
		rc = msk_sim_new(m, &o, &s, &err) || msk_sim_start(s, u, &err);
		ok(!rc && msk_sim_torque_ok(s, knee), "knee_angle_r takes a torque");
		/* 2. refused: a locked coordinate, a coupled one */
		c = msk_model_coord(m, "hip_flexion_r");
		tau[c] = 5;
		memset(&err, 0, sizeof err);
		ok(msk_sim_set_torque(s, tau, &err) == MSK_EINVAL && strstr(err.msg, "hip_flexion_r") && strstr(err.msg, "locked"), "a locked coordinate: %s", err.msg);
		tau[c] = 0;
		for (c = 0; c < m->ncoord; c++) if (m->coord[c].indep >= 0) break;
		if (c < m->ncoord) {
			tau[c] = 1;
			ok(msk_sim_set_torque(s, tau, &err) == MSK_EINVAL && strstr(err.msg, "follows"), "a coupled coordinate: %s", err.msg);
			tau[c] = 0;
		}
		msk_sim_free(s);
		s = NULL;
		/* 3. the closed loop over LCM (memq://): every muscle off (their
		 * passive forces and the knee's passive moment stay) */
		{
			lcm_t *lc = lcm_create("memq://");
			pd ctl = { lc, 800, 20, 30 * DEG, 0 };
			plant pl = { m, tau, -1, 0 };
			double qmax = 0, qlast = 0, t = 0, err1 = 0, tl = 0;
			msk_state_t_subscription_t *s1 = NULL;
			msk_torque_t_subscription_t *s2 = NULL;
			ok(lc != NULL, "memq:// LCM");
			if (lc) {
				s1 = msk_state_t_subscribe(lc, "MSK_STATE", on_state, &ctl);
				s2 = msk_torque_t_subscribe(lc, "MSK_TORQUE", on_torque, &pl);
			}
			q[knee] = 60 * DEG;          /* start 30 deg away */
			o.act_torque = 60;           /* -U 60 */
			rc = !lc || msk_sim_new(m, &o, &s, &err) || msk_sim_start(s, u, &err);
			for (k = 0; k < 3000 && !rc; k++) {
				msk_state_t st;
				char *cn = "knee_angle_r";
				double qq = msk_sim_q(s)[knee], qd = msk_sim_qd(s)[knee];
				int guard;
				t = msk_sim_time(s);
				st.utime = 0; st.t = t; st.nq = 1; st.coord = &cn; st.q = &qq; st.qd = &qd;
				st.nm = 0; st.muscle = NULL; st.activation = NULL; st.force = NULL;
				msk_state_t_publish(lc, "MSK_STATE", &st);
				/* the state to the controller, its command back (bounded) */
				for (guard = 0; guard < 4 && pl.t < t; guard++) lcm_handle_timeout(lc, 100);
				if (pl.t < t) { rc = 1; break; }
				if ((rc = msk_sim_set_torque(s, tau, &err))) break;
				if ((rc = msk_sim_step(s, &err))) break;
				if (k > 2000 && fabs(msk_sim_q(s)[knee] - 30 * DEG) > qmax) qmax = fabs(msk_sim_q(s)[knee] - 30 * DEG);
				qlast = msk_sim_q(s)[knee];
				tl = msk_sim_torque(s)[knee];
			}
			ok(rc == 0 && ctl.n == 3000 && pl.got == 3000, "3 s of 1 ms steps, one state and one command each (%d, %d)", ctl.n, pl.got);
			err1 = qmax / DEG;
			ok(err1 < 1, "PD over LCM holds the knee at 30 deg against gravity, muscles off: within 1 deg over the last second (%.3f deg; at 3 s %.3f deg)", err1, qlast / DEG);
			/* the steady torque is the shank and foot's gravity moment: PD error kp e = tau */
			near(tl, 800 * (30 * DEG - qlast), 0.05, "steady command = kp times the error (%.3f N m)", tl);
			/* the shank and foot's gravity moment at 30 deg, m g d sin 30 with
			 * about 4.5 kg 0.25 m below the knee (~5.5 N m, flexing), plus the
			 * passive knee moment and the stretched quadriceps' passive force */
			ok(tl > 5 && tl < 12, "the torque that holds the shank and foot at 30 deg: %.2f N m (flexing)", tl);
			if (s1) msk_state_t_unsubscribe(lc, s1);
			if (s2) msk_torque_t_unsubscribe(lc, s2);
			if (lc) lcm_destroy(lc);
			msk_sim_free(s);
		}
		free(u);
		msk_model_free(m);
	}
	return tap_done();
}
