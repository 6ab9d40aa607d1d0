/* The control law of wtsim's built-in baseline controller (src/wtsim/control/baseline.py,
 * the NREL 5-MW baseline of Jonkman et al. 2009 ch. 7 as DISCON.F90 implements it), in C,
 * for the FMU the test suite builds (tests/control/test_fmu.py).  The arithmetic follows
 * baseline_update() operation by operation, so the FMU in the loop reproduces the built-in
 * controller to rounding.  The held commands start, as DISCON.F90's do, from the
 * measurements of the first sample (measured generator torque and blade pitch). */
#ifndef WTSIM_BASELINE_LAW_H
#define WTSIM_BASELINE_LAW_H

#include <math.h>
#include <stdio.h>

/* parameters: value references 0..N_PAR-1, in BaselineParams' order, then fail_at_s and
 * fail_fatal (the test of a failing FMU) */
enum {
    P_CORNER, P_KP, P_KI, P_KK, P_REF, P_PMIN, P_PMAX, P_PRATE, P_VS_RT, P_VS_PWR, P_VS_MAX,
    P_K2, P_VS_CI, P_VS_R2, P_SLIP, P_VS_RATE, P_R3MP, P_FAIL_AT, P_FAIL_FATAL, N_PAR
};
/* inputs: value references VR_IN + i */
enum { I_GEN_SPEED, I_PITCH1, I_PITCH2, I_PITCH3, I_GEN_TORQUE, N_IN };
/* outputs: value references VR_OUT + i */
enum { O_TORQUE, O_PITCH1, O_PITCH2, O_PITCH3, O_YAW_RATE, O_CONTACTOR, O_BRAKE, N_OUT };
#define VR_IN 100
#define VR_OUT 200

typedef struct {
    double p[N_PAR];
    double u[N_IN];
    double y[N_OUT];
    double filt, integ;         /* filtered generator speed, integral of the speed error */
    double sy, s15, s25, tr;    /* region boundaries derived as DISCON.F90 does */
    int initialised;
    char msg[256];              /* what went wrong, for the host's logger */
} Law;

static const double LAW_DEFAULTS[N_PAR] = {
    1.570796, 1.0, 1.0, 1.0, 1.0, 0.0, 1.570796, 0.1, 1.0, 1.0, 1.0,
    1.0, 0.5, 0.75, 10.0, 1.0, 0.01745, 0.0, 0.0};

static void law_reset(Law *L) {
    int i;
    for (i = 0; i < N_PAR; i++) L->p[i] = LAW_DEFAULTS[i];
    for (i = 0; i < N_IN; i++) L->u[i] = 0.0;
    for (i = 0; i < N_OUT; i++) L->y[i] = 0.0;
    L->y[O_CONTACTOR] = 1.0;
    L->filt = L->integ = 0.0;
    L->initialised = 0;
    L->msg[0] = '\0';
}

/* checks the parameters and derives the region boundaries; 0 when fine */
static int law_init(Law *L) {
    static const int positive[] = {P_CORNER, P_KP, P_KI, P_KK, P_REF, P_PMAX, P_PRATE, P_VS_RT,
                                   P_VS_PWR, P_VS_MAX, P_K2, P_VS_CI, P_VS_R2, P_SLIP, P_VS_RATE};
    static const char *names[N_PAR] = {
        "corner_freq_rad_s", "pc_kp_s", "pc_ki", "pc_kk_rad", "pc_ref_speed_rad_s", "pc_min_pitch_rad",
        "pc_max_pitch_rad", "pc_max_rate_rad_s", "vs_rated_gen_speed_rad_s", "vs_rated_power_w",
        "vs_max_torque_n_m", "vs_rgn2_k", "vs_cut_in_speed_rad_s", "vs_rgn2_speed_rad_s", "vs_slip_pc",
        "vs_max_rate_n_m_s", "vs_rgn3_min_pitch_rad", "fail_at_s", "fail_fatal"};
    const double *p = L->p;
    size_t i;
    for (i = 0; i < sizeof positive / sizeof positive[0]; i++) {
        if (!(p[positive[i]] > 0.0)) {
            snprintf(L->msg, sizeof L->msg, "parameter %s must be > 0, got %g", names[positive[i]],
                     p[positive[i]]);
            return 1;
        }
    }
    if (!(p[P_VS_R2] > p[P_VS_CI])) {
        snprintf(L->msg, sizeof L->msg, "vs_rgn2_speed_rad_s must exceed vs_cut_in_speed_rad_s");
        return 1;
    }
    L->sy = p[P_VS_RT] / (1.0 + 0.01 * p[P_SLIP]);
    L->s15 = p[P_K2] * pow(p[P_VS_R2], 2.0) / (p[P_VS_R2] - p[P_VS_CI]);
    L->s25 = (p[P_VS_PWR] / p[P_VS_RT]) / (p[P_VS_RT] - L->sy);
    L->tr = (L->s25 - sqrt(L->s25 * (L->s25 - 4.0 * p[P_K2] * L->sy))) / (2.0 * p[P_K2]);
    return 0;
}

static double clip(double v, double lo, double hi) {
    /* Python's min(max(v, lo), hi) */
    double m = (lo > v) ? lo : v;
    return (hi < m) ? hi : m;
}

/* one controller sample at time t over the interval dt; 0 when fine, 1 for an error, 2 for a
 * fatal error (from fail_at_s on: fatal if fail_fatal is not 0) */
static int law_step(Law *L, double t, double dt) {
    const double *p = L->p;
    const double fc = p[P_CORNER], kp = p[P_KP], ki = p[P_KI], kk = p[P_KK], ref = p[P_REF];
    const double pmin = p[P_PMIN], pmax = p[P_PMAX], prate = p[P_PRATE];
    const double vs_rt = p[P_VS_RT], vs_pwr = p[P_VS_PWR], vs_max = p[P_VS_MAX], k2 = p[P_K2];
    const double vs_ci = p[P_VS_CI], vs_r2 = p[P_VS_R2], vs_rate = p[P_VS_RATE], r3mp = p[P_R3MP];
    const double gen_speed = L->u[I_GEN_SPEED];
    const double *pm = &L->u[I_PITCH1];
    double alpha, w, pit_com_prev, q, dq, gk, err, com, r;
    int b;
    if (p[P_FAIL_AT] > 0.0 && t >= p[P_FAIL_AT]) {
        snprintf(L->msg, sizeof L->msg, "fail_at_s = %g s reached at t = %g s", p[P_FAIL_AT], t);
        return p[P_FAIL_FATAL] != 0.0 ? 2 : 1;
    }
    if (!L->initialised) {
        double pit0, gk0;
        L->filt = gen_speed;
        pit0 = (pm[0] + pm[1] + pm[2]) / 3.0;
        gk0 = 1.0 / (1.0 + pit0 / kk);
        L->integ = pit0 / (gk0 * ki);
        L->y[O_TORQUE] = L->u[I_GEN_TORQUE];
        for (b = 0; b < 3; b++) L->y[O_PITCH1 + b] = pm[b];
        L->initialised = 1;
    }
    alpha = exp(-dt * fc);
    w = (1.0 - alpha) * gen_speed + alpha * L->filt;
    L->filt = w;
    /* torque */
    pit_com_prev = (L->y[O_PITCH1] + L->y[O_PITCH2] + L->y[O_PITCH3]) / 3.0;
    if (w >= vs_rt || pit_com_prev >= r3mp) {
        q = (w > 1e-6) ? vs_pwr / w : vs_max;
    } else if (w <= vs_ci) {
        q = 0.0;
    } else if (w < vs_r2) {
        q = L->s15 * (w - vs_ci);
    } else if (w < L->tr) {
        q = k2 * w * w;
    } else {
        q = L->s25 * (w - L->sy);
    }
    q = (vs_max < q) ? vs_max : q;
    dq = clip(q - L->y[O_TORQUE], -vs_rate * dt, vs_rate * dt);
    L->y[O_TORQUE] = L->y[O_TORQUE] + dq;
    /* pitch */
    gk = 1.0 / (1.0 + pit_com_prev / kk);
    err = w - ref;
    L->integ = L->integ + err * dt;
    L->integ = clip(L->integ, pmin / (gk * ki), pmax / (gk * ki));
    com = gk * kp * err + gk * ki * L->integ;
    com = clip(com, pmin, pmax);
    for (b = 0; b < 3; b++) {
        r = clip((com - pm[b]) / dt, -prate, prate);
        L->y[O_PITCH1 + b] = clip(pm[b] + r * dt, pmin, pmax);
    }
    L->y[O_YAW_RATE] = 0.0;
    L->y[O_CONTACTOR] = 1.0;
    L->y[O_BRAKE] = 0.0;
    return 0;
}

#endif
