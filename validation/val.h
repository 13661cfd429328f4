/* val.h — the validation driver's internal API: one row per case, the
 * tolerance rules, and the result files (written whole or not at all). */
#ifndef SAND_VAL_H
#define SAND_VAL_H

#include <stdio.h>
#include "sand.h"

/* How a case came out.
 *   PASS     the code agrees with the analytic value / the reference;
 *   FAIL     the code disagrees beyond a stated tolerance (make validate fails);
 *   FINDING  the code passes, but the paper (or the experiment) disagrees
 *            with the code and the analytic value beyond its own tolerance;
 *   SKIP     the case could not run here (named why). */
typedef enum { VAL_PASS = 0, VAL_FINDING, VAL_FAIL, VAL_SKIP } val_status;

typedef struct val_row {
    char id[48];
    char quantity[128];
    char unit[16];
    double analytic;          /* NAN when there is none */
    char formula[192];        /* where the analytic value comes from */
    double reference;         /* CVODE reference solver, NAN if none */
    double simulated;         /* libsand, NAN if none */
    double paper;             /* PD08 (or the experiment it quotes), NAN if none */
    double tol;               /* relative tolerance of the code checks */
    char tol_source[224];
    double paper_tol;         /* absolute tolerance on the paper value, row unit */
    char paper_tol_source[256];
    val_status status;
    char note[1024];          /* what failed, or the finding */
    double cpu;               /* CPU seconds */
} val_row;

typedef struct val_ctx {
    const char *outdir;       /* results directory */
    int quick;                /* the fast subset (make check) */
    sand_file wp;              /* workprecision.csv */
    sand_file ex;              /* extremes.csv */
    int wp_rows, ex_rows, ex_wrong;
} val_ctx;

/* A validation case: fills its row(s); returns 0, or -1 when it could
 * not run at all (the row then says why). */
typedef int (*val_case_fn)(val_ctx *ctx, val_row *row);

typedef struct val_case {
    const char *id;
    int quick;                /* part of --quick */
    val_case_fn fn;
} val_case;

/* Rows. */
void val_row_init(val_row *r, const char *id, const char *quantity,
                  const char *unit);
void val_note(val_row *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Code check: |got - want| <= tol |want|; on failure the row FAILs and the
 * note names `what`. Returns 1 when it holds. */
int val_check(val_row *r, const char *what, double got, double want, double tol);
/* Paper check: |value - paper| <= paper_tol (absolute). Disagreement is a
 * FINDING (the row still passes the code checks). */
int val_check_paper(val_row *r, const char *what, double value);
/* Relative difference |a - b| / |b|. */
double val_rel(double a, double b);

/* Result files: sand_file_open / sand_file_commit (libsand, written
 * whole or not at all). */
/* CSV: a field quoted when it needs to be; a number, empty when NAN. */
void val_csv_str(FILE *f, const char *s);
void val_csv_num(FILE *f, double x);

/* Work-precision and extremes rows (see sand-validate.c for columns). */
void val_wp_row(val_ctx *c, const char *study, const char *integrator,
                double steps_per_period, double dt, double value,
                double exact, const char *exact_source, double err,
                double cpu, double order);
/* outcome: "right", "refused", "stopped" or "WRONG". */
void val_ex_row(val_ctx *c, const char *id, const char *what, double param,
                const char *param_unit, double expected, double got,
                double tol, const char *outcome, const char *message);

double val_cpu_now(void);

/* A CSV file sand wrote (comment lines '#', a row of column names, rows
 * of numbers; 'nan' and text read as NAN), by column. */
typedef struct val_table {
    size_t nrow, ncol;
    char **names;
    double *v;            /* v[row * ncol + col] */
} val_table;
int val_table_read(val_table *t, const char *path);
void val_table_free(val_table *t);
/* The column named `name`, or -1 (with a message naming the file). */
int val_table_col(const val_table *t, const char *name);
static inline double val_table_at(const val_table *t, size_t row, int col)
{
    return t->v[row * t->ncol + (size_t)col];
}

/* The case groups. */
extern const val_case val_cases_analytic[];
extern const val_case val_cases_ref[];
extern const val_case val_cases_sim[];
extern const val_case val_cases_pair[];
extern const val_case val_cases_wp[];
extern const val_case val_cases_tangential[];
extern const val_case val_cases_lammps[];
extern const val_case val_cases_lammps_sand[];   /* issue 16: sand-lammps */
extern const val_case val_cases_calib[];
extern const val_case val_cases_compress[];
extern const val_case val_cases_sound[];
extern const val_case val_studies_compress[];
extern const val_case val_studies_sound[];
extern const val_case val_cases_box[];      /* issue 14: the shrinking box */
extern const val_case val_studies_box[];

#endif
