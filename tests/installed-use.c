/* installed-use.c — a user's program against the installed libraries,
 * built by `make installcheck` with `pkg-config --cflags --libs sand`
 * (and, with -DUSE_SANDREF, `sandref` too). Prints TAP. */
#include <math.h>
#include <stdio.h>
#include <sand.h>
#ifdef USE_SANDREF
#include <sandref.h>
#endif

static int n, failed;

static void ok(int pass, const char *what)
{
    n++;
    if (!pass) failed++;
    printf("%sok %d - %s\n", pass ? "" : "not ", n, what);
}

int main(void)
{
    sand_material m;
    sand_pair p;
    ok(sand_material_preset("silica", &m) == 0, "libsand: the silica preset");
    ok(sand_pair_init(&p, &m, 0.6e-4, 0.6e-4) == 0, "libsand: a pair of 0.6 um grains");
    /* PD08 eq. 13 at eq. 5's radius: the equilibrium carries no force
     * (to rounding, relative to the pull-off force eq. 1). */
    ok(fabs(sand_jkr_force(&p, p.a0)) < 1e-9 * p.Fc, "libsand: F(a0) = 0");
#ifdef USE_SANDREF
    /* Far from the threshold on either side (a factor 2 from PD08's
     * energy-balance v_crit) the CVODE collision sticks, then bounces. */
    sandref_config cfg;
    sandref_result res;
    ok(sandref_config_init(&cfg, &p) == 0, "libsandref: a configuration");
    ok(sandref_collide(&cfg, 0.5 * p.v_crit, &res) == 0 && res.outcome == SANDREF_STICK,
       "libsandref: sticks at v_crit / 2");
    ok(sandref_collide(&cfg, 2.0 * p.v_crit, &res) == 0 && res.outcome == SANDREF_BOUNCE,
       "libsandref: bounces at 2 v_crit");
#endif
    printf("1..%d\n", n);
    return failed != 0;
}
