/* ode.c — the two-body normal-contact ODE on CVODE (see ode.h for the
 * formulation and the choice of method). */
#include "config.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_config.h>
#include "ode.h"

/* Fixed-length vector operations. On this 3-component state CVODE's time
 * went to the N_Vector layer, not arithmetic (callgrind, bench-ref: 88 %;
 * N_VLinearSum_Serial ~160 instructions a call, the Adams predictor calls
 * it q(q+1)/2 times a step). These replace the serial vector's hot
 * operations by straight-line loops over REF_NEQ components doing the same
 * arithmetic in the same order and cases as SUNDIALS' nvector_serial.c, so
 * the results are unchanged bit for bit. CVODE's own vectors are clones of
 * y and copy its operations table (N_VCloneEmpty). */
#define VD(v) NV_DATA_S(v)

static void vec_linearsum(sunrealtype a, N_Vector xv, sunrealtype b, N_Vector yv, N_Vector zv)
{
    const sunrealtype *x = VD(xv), *y = VD(yv);
    sunrealtype *z = VD(zv);
    /* The serial cases, in its order: each one's rounding is kept. */
    if ((b == 1.0 && zv == yv) || (a == 1.0 && zv == xv)) {   /* axpy */
        const sunrealtype *u = zv == yv && b == 1.0 ? x : y;
        sunrealtype c = zv == yv && b == 1.0 ? a : b;
        if (c == 1.0) for (int i = 0; i < REF_NEQ; i++) z[i] += u[i];
        else if (c == -1.0) for (int i = 0; i < REF_NEQ; i++) z[i] -= u[i];
        else for (int i = 0; i < REF_NEQ; i++) z[i] += c * u[i];
        return;
    }
    if (a == 1.0 && b == 1.0) {
        for (int i = 0; i < REF_NEQ; i++) z[i] = x[i] + y[i];
        return;
    }
    int t;
    if ((t = (a == 1.0 && b == -1.0)) || (a == -1.0 && b == 1.0)) {
        const sunrealtype *p = t ? x : y, *m = t ? y : x;      /* p - m */
        for (int i = 0; i < REF_NEQ; i++) z[i] = p[i] - m[i];
        return;
    }
    if ((t = (a == 1.0)) || b == 1.0) {                         /* c v1 + v2 */
        sunrealtype c = t ? b : a;
        const sunrealtype *v1 = t ? y : x, *v2 = t ? x : y;
        for (int i = 0; i < REF_NEQ; i++) z[i] = c * v1[i] + v2[i];
        return;
    }
    if ((t = (a == -1.0)) || b == -1.0) {                       /* c v1 - v2 */
        sunrealtype c = t ? b : a;
        const sunrealtype *v1 = t ? y : x, *v2 = t ? x : y;
        for (int i = 0; i < REF_NEQ; i++) z[i] = c * v1[i] - v2[i];
        return;
    }
    if (a == b) {
        for (int i = 0; i < REF_NEQ; i++) z[i] = a * (x[i] + y[i]);
        return;
    }
    if (a == -b) {
        for (int i = 0; i < REF_NEQ; i++) z[i] = a * (x[i] - y[i]);
        return;
    }
    for (int i = 0; i < REF_NEQ; i++) z[i] = a * x[i] + b * y[i];
}

static void vec_scale(sunrealtype c, N_Vector xv, N_Vector zv)
{
    const sunrealtype *x = VD(xv);
    sunrealtype *z = VD(zv);
    for (int i = 0; i < REF_NEQ; i++) z[i] = c * x[i];      /* c = +-1 exact */
}

static void vec_const(sunrealtype c, N_Vector zv)
{
    sunrealtype *z = VD(zv);
    for (int i = 0; i < REF_NEQ; i++) z[i] = c;
}

static sunrealtype vec_wrmsnorm(N_Vector xv, N_Vector wv)
{
    const sunrealtype *x = VD(xv), *w = VD(wv);
    sunrealtype sum = 0.0;
    for (int i = 0; i < REF_NEQ; i++) {
        sunrealtype p = x[i] * w[i];
        sum += p * p;
    }
    return sqrt(sum / REF_NEQ);
}

static void vec_abs(N_Vector xv, N_Vector zv)
{
    const sunrealtype *x = VD(xv);
    sunrealtype *z = VD(zv);
    for (int i = 0; i < REF_NEQ; i++) z[i] = fabs(x[i]);
}

static void vec_inv(N_Vector xv, N_Vector zv)
{
    const sunrealtype *x = VD(xv);
    sunrealtype *z = VD(zv);
    for (int i = 0; i < REF_NEQ; i++) z[i] = 1.0 / x[i];
}

/* The fused operations. Left NULL, SUNDIALS' generic N_VScaleAddMulti and
 * N_VLinearCombination loop over the linear sum (and scale) above, in that
 * library's unoptimised build (objdump: its wrappers spill every argument
 * to the stack). These are the same loops in one call; every case of the
 * serial linear sum with b = 1 rounds as a x + y, hence the single form. */
static int vec_scaleaddmulti(int nvec, sunrealtype *a, N_Vector xv, N_Vector *Y, N_Vector *Z)
{
    const sunrealtype *x = VD(xv);
    for (int k = 0; k < nvec; k++) {
        const sunrealtype *y = VD(Y[k]);
        sunrealtype *z = VD(Z[k]);
        for (int i = 0; i < REF_NEQ; i++) z[i] = a[k] * x[i] + y[i];
    }
    return 0;
}

static int vec_linearcombination(int nvec, sunrealtype *c, N_Vector *X, N_Vector zv)
{
    sunrealtype *z = VD(zv);
    vec_scale(c[0], X[0], zv);
    for (int k = 1; k < nvec; k++) {
        const sunrealtype *x = VD(X[k]);
        for (int i = 0; i < REF_NEQ; i++) z[i] += c[k] * x[i];
    }
    return 0;
}

static void vec_fast_ops(N_Vector v)
{
    v->ops->nvscaleaddmulti = vec_scaleaddmulti;
    v->ops->nvlinearcombination = vec_linearcombination;
    v->ops->nvlinearsum = vec_linearsum;
    v->ops->nvscale = vec_scale;
    v->ops->nvconst = vec_const;
    v->ops->nvwrmsnorm = vec_wrmsnorm;
    v->ops->nvabs = vec_abs;
    v->ops->nvinv = vec_inv;
}

/* A fixed-size direct linear solver for CVODE's Newton matrix
 * M = I - gamma J (3x3, held in the dense matrix o->A). SUNLinSol_Dense
 * spent ~270 instructions a solve in general-n loops and accessors
 * (callgrind: 7 % of bench-ref); this is the same LU with partial pivoting
 * (the gaxpy form of SUNDIALS' denseGETRF/GETRS: the same pivots, operations
 * and order), unrolled for REF_NEQ, so the results are unchanged bit for bit. */
typedef struct { int piv[REF_NEQ]; } ls3_content;

static SUNLinearSolver_Type ls3_type(SUNLinearSolver S)
{
    (void)S;
    return SUNLINEARSOLVER_DIRECT;
}

static SUNLinearSolver_ID ls3_id(SUNLinearSolver S)
{
    (void)S;
    return SUNLINEARSOLVER_CUSTOM;
}

static int ls3_setup(SUNLinearSolver S, SUNMatrix A)
{
    int *piv = ((ls3_content *)S->content)->piv;
    sunrealtype **a = SM_CONTENT_D(A)->cols;      /* a[j][i]: column j, row i */
    for (int k = 0; k < REF_NEQ; k++) {
        sunrealtype *ck = a[k];
        int l = k;
        for (int i = k + 1; i < REF_NEQ; i++)
            if (fabs(ck[i]) > fabs(ck[l])) l = i;
        piv[k] = l;
        if (ck[l] == 0.0) return SUNLS_LUFACT_FAIL;
        if (l != k)
            for (int j = 0; j < REF_NEQ; j++) {
                sunrealtype t = a[j][l];
                a[j][l] = a[j][k];
                a[j][k] = t;
            }
        sunrealtype mult = 1.0 / ck[k];
        for (int i = k + 1; i < REF_NEQ; i++) ck[i] *= mult;
        for (int j = k + 1; j < REF_NEQ; j++) {
            sunrealtype akj = a[j][k];
            if (akj != 0.0)
                for (int i = k + 1; i < REF_NEQ; i++) a[j][i] -= akj * ck[i];
        }
    }
    return 0;
}

static int ls3_solve(SUNLinearSolver S, SUNMatrix A, N_Vector xv, N_Vector bv, sunrealtype tol)
{
    (void)tol;
    const int *piv = ((ls3_content *)S->content)->piv;
    sunrealtype **a = SM_CONTENT_D(A)->cols;
    sunrealtype *b = NV_DATA_S(xv);
    if (xv != bv) memcpy(b, NV_DATA_S(bv), REF_NEQ * sizeof *b);
    for (int k = 0; k < REF_NEQ; k++)
        if (piv[k] != k) {
            sunrealtype t = b[k];
            b[k] = b[piv[k]];
            b[piv[k]] = t;
        }
    for (int k = 0; k < REF_NEQ - 1; k++)
        for (int i = k + 1; i < REF_NEQ; i++) b[i] -= a[k][i] * b[k];
    for (int k = REF_NEQ - 1; k > 0; k--) {
        b[k] /= a[k][k];
        for (int i = 0; i < k; i++) b[i] -= a[k][i] * b[k];
    }
    b[0] /= a[0][0];
    return 0;
}

static int ls3_free(SUNLinearSolver S)
{
    if (!S) return 0;
    free(S->content);
    S->content = NULL;
    SUNLinSolFreeEmpty(S);
    return 0;
}

static SUNLinearSolver ls3_new(SUNContext ctx)
{
    SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
    if (!S) return NULL;
    S->content = calloc(1, sizeof(ls3_content));
    if (!S->content) {
        SUNLinSolFreeEmpty(S);
        return NULL;
    }
    S->ops->gettype = ls3_type;
    S->ops->getid = ls3_id;
    S->ops->setup = ls3_setup;
    S->ops->solve = ls3_solve;
    S->ops->free = ls3_free;
    return S;
}

/* Right-hand side (ode.h): free flight or JKR contact with damping. */
static int ode_rhs(sunrealtype t, N_Vector yv, N_Vector ydot, void *data)
{
    (void)t;
    ref_ode *o = data;
    const sunrealtype *y = N_VGetArrayPointer(yv);
    sunrealtype *f = N_VGetArrayPointer(ydot);
    double v = y[REF_V];
    f[REF_DELTA] = v;
    if (!o->in_contact) {
        f[REF_V] = 0.0;
        f[REF_D] = 0.0;
        return 0;
    }
    double yy = sandref_internal_curve_y(&o->curve, y[REF_DELTA] + o->offset);
    if (!isfinite(yy)) return 1;                 /* recoverable: CVODE cuts the step */
    double F = sandref_internal_curve_force_y(&o->curve, yy);
    f[REF_V] = -(F + o->c * v) / o->mu;          /* mu v' = -F - c v (PD08 eqs. 11, 13) */
    f[REF_D] = o->c * v * v;                     /* power of the damping force */
    return 0;
}

/* Analytic Jacobian. dF/d delta diverges at pull-off; it is clipped at
 * 1e3 k_n there (Newton needs only an approximation, and an unbounded
 * negative stiffness would make I - gamma J singular). */
static int ode_jac(sunrealtype t, N_Vector yv, N_Vector fy, SUNMatrix J,
                   void *data, N_Vector t1, N_Vector t2, N_Vector t3)
{
    (void)t; (void)fy; (void)t1; (void)t2; (void)t3;
    ref_ode *o = data;
    const sunrealtype *y = N_VGetArrayPointer(yv);
    SUNMatZero(J);
    SM_ELEMENT_D(J, REF_DELTA, REF_V) = 1.0;
    if (!o->in_contact) return 0;
    double yy = sandref_internal_curve_y(&o->curve, y[REF_DELTA] + o->offset);
    double k = sandref_internal_curve_stiffness_y(&o->curve, yy);
    double kmax = 1e3 * o->cfg->pair.k_n;
    if (!(fabs(k) <= kmax)) k = copysign(kmax, isnan(k) ? -1.0 : k);
    SM_ELEMENT_D(J, REF_V, REF_DELTA) = -k / o->mu;
    SM_ELEMENT_D(J, REF_V, REF_V) = -o->c / o->mu;
    SM_ELEMENT_D(J, REF_D, REF_V) = 2.0 * o->c * y[REF_V];
    return 0;
}

/* Root functions of each phase. */
static int ode_roots(sunrealtype t, N_Vector yv, sunrealtype *g, void *data)
{
    (void)t;
    ref_ode *o = data;
    const sunrealtype *y = N_VGetArrayPointer(yv);
    if (o->roots == REF_ROOTS_TOUCH) {
        g[0] = y[REF_DELTA] + o->offset;          /* touch at delta = 0 */
    } else if (o->roots == REF_ROOTS_CONTACT) {
        g[0] = y[REF_V];                          /* turning points */
        g[1] = y[REF_DELTA] + o->offset + o->curve.delta_c; /* pull-off at -delta_c */
        g[2] = y[REF_DELTA] + o->offset - o->delta_lim;     /* JKR validity limit */
    }
    return 0;
}

/* Keep CVODE's last error message, on one line, for the caller's. */
static void keep_msg(ref_ode *o, const char *fn, const char *msg)
{
    size_t k = 0;
    int n = snprintf(o->cv_msg, sizeof o->cv_msg, "%s: ", fn ? fn : "CVODE");
    if (n > 0) k = (size_t)n < sizeof o->cv_msg ? (size_t)n : sizeof o->cv_msg - 1;
    for (const char *q = msg ? msg : ""; *q && k + 1 < sizeof o->cv_msg; q++)
        o->cv_msg[k++] = (unsigned char)*q < 0x20 ? ' ' : *q;
    o->cv_msg[k] = '\0';
}

/* SUNDIALS 7 replaced the per-solver handler (CVodeSetErrHandlerFn) by a
 * stack of handlers on the context; its default one prints to stderr. */
#if SUNDIALS_VERSION_MAJOR >= 7
static void ode_errh(int line, const char *fn, const char *file, const char *msg,
                     SUNErrCode code, void *data, SUNContext ctx)
{
    (void)line; (void)file; (void)ctx;
    if (code < 0) keep_msg(data, fn, msg);
}
#else
static void ode_errh(int code, const char *module, const char *fn, char *msg, void *data)
{
    (void)module;
    if (code < 0) keep_msg(data, fn, msg);
}
#endif

static int cv_check(ref_ode *o, int flag, const char *call)
{
    if (flag >= 0) return SAND_OK;
    return sand_error(SAND_ENOCONV, "reference: %s failed (CVODE flag %d)%s%s", call, flag,
                      o->cv_msg[0] ? ": " : "", o->cv_msg);
}

/* The SUNDIALS context, with errors to ode_errh and (7.x, whose logger
 * writes warnings to standard output) no warnings printed. */
static int ode_context(ref_ode *o)
{
#if SUNDIALS_VERSION_MAJOR >= 7
    if (SUNContext_Create(SUN_COMM_NULL, &o->sunctx) != 0)
        return sand_error(SAND_ENOMEM, "reference: SUNContext_Create failed");
    SUNLogger logger;
    if (SUNContext_ClearErrHandlers(o->sunctx) != 0 ||
        SUNContext_PushErrHandler(o->sunctx, ode_errh, o) != 0 ||
        SUNContext_GetLogger(o->sunctx, &logger) != 0 ||
        SUNLogger_SetWarningFilename(logger, "/dev/null") != 0)
        return sand_error(SAND_ENOMEM, "reference: cannot set the SUNDIALS error handler");
#else
    if (SUNContext_Create(NULL, &o->sunctx) != 0)
        return sand_error(SAND_ENOMEM, "reference: SUNContext_Create failed");
#endif
    return SAND_OK;
}

#define CV(call) do { int fl_ = (call); if (fl_ < 0) return cv_check(o, fl_, #call); } while (0)

static int ode_set_roots(ref_ode *o, ref_roots roots)
{
    o->roots = roots;
    if (roots == REF_ROOTS_TOUCH) {
        int dir[1] = {+1};
        CV(CVodeRootInit(o->cvode, 1, ode_roots));
        CV(CVodeSetRootDirection(o->cvode, dir));
    } else if (roots == REF_ROOTS_CONTACT) {
        int dir[3] = {0, -1, +1};
        CV(CVodeRootInit(o->cvode, 3, ode_roots));
        CV(CVodeSetRootDirection(o->cvode, dir));
    } else {
        CV(CVodeRootInit(o->cvode, 0, NULL));
    }
    return SAND_OK;
}

int sandref_internal_ode_init(ref_ode *o, const sandref_config *cfg, double offset, double t0,
                              const double y0[REF_NEQ], const double scale[REF_NEQ],
                              double t_stop)
{
    memset(o, 0, sizeof *o);
    o->cfg = cfg;
    o->offset = offset;
    o->mu = cfg->pair.mu;
    o->c = cfg->damp_c;
    o->delta_lim = SANDREF_COMPRESSION_MAX * cfg->pair.R;
    int rc = sandref_internal_curve_init(&o->curve, &cfg->pair);
    if (rc) return rc;
    if ((rc = ode_context(o))) return rc;
    o->y = N_VNew_Serial(REF_NEQ, o->sunctx);
    o->atol = N_VNew_Serial(REF_NEQ, o->sunctx);
    if (!o->y || !o->atol) return sand_error(SAND_ENOMEM, "reference: N_VNew_Serial failed");
    vec_fast_ops(o->y);
    vec_fast_ops(o->atol);
    double atol = cfg->atol > 0 ? cfg->atol : cfg->rtol;
    for (int i = 0; i < REF_NEQ; i++) {
        NV_Ith_S(o->y, i) = y0[i];
        NV_Ith_S(o->atol, i) = atol * scale[i];
    }
    NV_Ith_S(o->y, REF_DELTA) -= offset;
    o->cvode = CVodeCreate(CV_ADAMS, o->sunctx);
    if (!o->cvode) return sand_error(SAND_ENOMEM, "reference: CVodeCreate failed");
#if SUNDIALS_VERSION_MAJOR < 7
    CV(CVodeSetErrHandlerFn(o->cvode, ode_errh, o));
#endif
    CV(CVodeInit(o->cvode, ode_rhs, t0, o->y));
    CV(CVodeSetUserData(o->cvode, o));
    CV(CVodeSVtolerances(o->cvode, cfg->rtol, o->atol));
    o->A = SUNDenseMatrix(REF_NEQ, REF_NEQ, o->sunctx);
    if (!o->A) return sand_error(SAND_ENOMEM, "reference: SUNDenseMatrix failed");
    o->LS = ls3_new(o->sunctx);
    if (!o->LS) return sand_error(SAND_ENOMEM, "reference: cannot create the linear solver");
    CV(CVodeSetLinearSolver(o->cvode, o->LS, o->A));
    CV(CVodeSetJacFn(o->cvode, ode_jac));
    CV(CVodeSetMaxNumSteps(o->cvode, 100000000L));
    CV(CVodeSetMaxConvFails(o->cvode, 50));
    CV(CVodeSetMaxErrTestFails(o->cvode, 50));
    CV(CVodeSetNoInactiveRootWarn(o->cvode));
    o->t_stop = t_stop;
    CV(CVodeSetStopTime(o->cvode, t_stop));
    return ode_set_roots(o, REF_ROOTS_TOUCH);
}

void sandref_internal_ode_free(ref_ode *o)
{
    if (o->cvode) CVodeFree(&o->cvode);
    if (o->LS) SUNLinSolFree(o->LS);
    if (o->A) SUNMatDestroy(o->A);
    if (o->y) N_VDestroy(o->y);
    if (o->atol) N_VDestroy(o->atol);
    if (o->sunctx) SUNContext_Free(&o->sunctx);
    memset(o, 0, sizeof *o);
}

int sandref_internal_ode_restart(ref_ode *o, double t, const double y[REF_NEQ],
                                 int in_contact, ref_roots roots, double t_stop)
{
    long ns, nf;
    sandref_internal_ode_stats(o, &ns, &nf);     /* CVodeReInit zeroes the counters */
    o->nsteps_done = ns;
    o->nrhs_done = nf;
    for (int i = 0; i < REF_NEQ; i++) NV_Ith_S(o->y, i) = y[i];
    NV_Ith_S(o->y, REF_DELTA) -= o->offset;
    o->in_contact = in_contact;
    o->t_stop = t_stop;
    CV(CVodeReInit(o->cvode, t, o->y));
    CV(CVodeSetStopTime(o->cvode, o->t_stop));  /* cleared by some versions' ReInit */
    return ode_set_roots(o, roots);
}

int sandref_internal_ode_advance(ref_ode *o, double tout, double *t, double y[REF_NEQ],
                                 int *root, int *dir)
{
    sunrealtype tret;
    *root = -1;
    *dir = 0;
    int flag = CVode(o->cvode, tout, o->y, &tret, CV_NORMAL);
    if (flag < 0) return cv_check(o, flag, "CVode");
    *t = tret;
    for (int i = 0; i < REF_NEQ; i++) y[i] = NV_Ith_S(o->y, i);
    y[REF_DELTA] += o->offset;
    if (flag == CV_ROOT_RETURN) {
        int found[3] = {0, 0, 0};
        CV(CVodeGetRootInfo(o->cvode, found));
        int n = o->roots == REF_ROOTS_CONTACT ? 3 : 1;
        /* The limit, then pull-off, take precedence if found in one step. */
        for (int i = n - 1; i >= 0; i--)
            if (found[i]) { *root = i; *dir = found[i]; break; }
    }
    return SAND_OK;
}

void sandref_internal_ode_stats(ref_ode *o, long *nsteps, long *nrhs)
{
    long a = 0, b = 0;
    if (o->cvode) {
        if (CVodeGetNumSteps(o->cvode, &a) != CV_SUCCESS) a = 0;
        if (CVodeGetNumRhsEvals(o->cvode, &b) != CV_SUCCESS) b = 0;
    }
    *nsteps = o->nsteps_done + a;
    *nrhs = o->nrhs_done + b;
}

double sandref_internal_ode_energy(ref_ode *o, double delta)
{
    double y = sandref_internal_curve_y(&o->curve, delta);
    return sandref_internal_curve_energy_y(&o->curve, y);
}
