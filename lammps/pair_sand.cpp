// pair_sand.cpp — pair_style sand SCENE: sand's contact law (the scene's
// material, channels and parameters) on LAMMPS's atoms. Usage:
//   newton off
//   comm_modify vel yes
//   pair_style sand scene.cfg
//   pair_coeff T T grain R      (LAMMPS type T: grains of radius R [cm])
//   pair_coeff T T wall R       (a kinematic wall sphere of radius R)
//   fix ID all sand/contacts [MAXC]
// Units cgs. Every atom of type T must have radius R (its mass is set by
// the input deck to sand's); the time step must be one sand accepts.
#include "sand_lammps.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

PairSand::PairSand(LAMMPS *lmp) : Pair(lmp)
{
    single_enable = 0;
    restartinfo = 0;
    no_virial_fdotr_compute = 1;
    finitecutflag = 1;
}

PairSand::~PairSand()
{
    sand_law_free(law);
    delete scene;
    if (allocated) {
        memory->destroy(setflag);
        memory->destroy(cutsq);
    }
}

void PairSand::allocate()
{
    allocated = 1;
    int n = atom->ntypes;
    memory->create(setflag, n + 1, n + 1, "pair:setflag");
    for (int i = 1; i <= n; i++)
        for (int j = i; j <= n; j++) setflag[i][j] = 0;
    memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
    type_r.assign(n + 1, 0.0);
    type_wall.assign(n + 1, 0);
}

void PairSand::settings(int narg, char **arg)
{
    if (narg != 1) error->all(FLERR, sand_msg("pair_style sand SCENE: one argument, the scene file"));
    scene_path = arg[0];
    delete scene;
    scene = new sand_scene;
    sand_error_clear();
    if (sand_scene_load(scene, arg[0], nullptr, 0))
        error->all(FLERR, std::string("pair_style sand: ") + sand_errmsg());
}

void PairSand::coeff(int narg, char **arg)
{
    if (narg != 4 || (strcmp(arg[2], "grain") != 0 && strcmp(arg[2], "wall") != 0))
        error->all(FLERR, sand_msg("pair_coeff T T grain|wall RADIUS (a type with itself: the law pairs every two types)"));
    if (!allocated) allocate();
    int ilo, ihi, jlo, jhi;
    utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
    utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
    if (ilo != jlo || ihi != jhi) error->all(FLERR, sand_msg("pair_coeff sand: give each type with itself (T T)"));
    double r = utils::numeric(FLERR, arg[3], false, lmp);
    if (!(r > 0)) error->all(FLERR, sand_msg("pair_coeff sand: the radius must be > 0 cm"));
    for (int t = ilo; t <= ihi; t++) {
        type_r[t] = r;
        type_wall[t] = arg[2][0] == 'w';
        for (int u = 1; u <= atom->ntypes; u++) setflag[t][u] = setflag[u][t] = 1;
    }
}

void PairSand::init_style()
{
    if (!atom->sphere_flag) error->all(FLERR, sand_msg("pair_style sand needs atom_style sphere"));
    if (comm->ghost_velocity == 0) error->all(FLERR, sand_msg("pair_style sand needs comm_modify vel yes"));
    if (force->newton_pair) error->all(FLERR, sand_msg("pair_style sand needs newton off (each processor evaluates its own atoms' contacts)"));
    int n = atom->ntypes;
    for (int t = 1; t <= n; t++)
        if (!(type_r[t] > 0)) error->all(FLERR, sand_msg("pair_style sand: no pair_coeff for type %d", t));
    // every atom has its type's radius
    for (int i = 0; i < atom->nlocal; i++) {
        double r = atom->radius[i], R = type_r[atom->type[i]];
        if (std::fabs(r - R) > 1e-12 * R)
            error->one(FLERR, sand_msg("pair_style sand: atom %ld of type %d has radius %.17g cm, its pair_coeff %.17g cm",
                       (long)atom->tag[i], atom->type[i], r, R));
    }
    int id = modify->find_fix_by_style("^sand/contacts");
    if (id < 0) error->all(FLERR, sand_msg("pair_style sand needs fix sand/contacts (the contacts' history)"));
    fix = dynamic_cast<FixSandContacts *>(modify->fix[id]);
    fix->pair = this;
    if (!law) {
        sand_error_clear();
        law = sand_law_new(scene, n, &type_r[1], &type_wall[1], update->dt);
        if (!law) error->all(FLERR, std::string("pair_style sand: ") + sand_errmsg());
    } else if (sand_law_dt(law) != update->dt)
        error->all(FLERR, sand_msg("pair_style sand: the time step changed (%.17g s, the law's %.17g s)", update->dt,
                   sand_law_dt(law)));
    neighbor->request(this, instance_me);
}

double PairSand::init_one(int i, int j)
{
    // Wall with wall: no contact (exclude the pair from the neighbour list).
    if (is_wall(i) && is_wall(j)) return 0.0;
    return sand_law_reach(law, i - 1, j - 1);
}

static inline void body_of(sand_law_body &b, int k, int type, double **x, double **v, double **w)
{
    for (int d = 0; d < 3; d++) {
        b.x[d] = x[k][d];
        b.v[d] = v[k][d];
        b.w[d] = w[k][d];
    }
    b.type = type - 1;
}

void PairSand::compute(int eflag, int vflag)
{
    ev_init(eflag, vflag);
    double **x = atom->x, **v = atom->v, **omega = atom->omega;
    double **f = atom->f, **torque = atom->torque;
    double *radius = atom->radius;
    int *type = atom->type;
    tagint *tag = atom->tag;
    int nlocal = atom->nlocal;
    // The first set-up forms the contacts present at t = 0 silently; a
    // later one (a new `run`) evaluates the forces and leaves the state.
    const bool setup = update->setupflag != 0;
    const bool initial = setup && !fix->initialized;
    const bool reeval = setup && fix->initialized;
    fix->kicks.clear();

    int inum = list->inum, *ilist = list->ilist, *numneigh = list->numneigh, **firstneigh = list->firstneigh;
    for (int ii = 0; ii < inum; ii++) {
        int i = ilist[ii];
        int *jlist = firstneigh[i];
        for (int jj = 0; jj < numneigh[i]; jj++) {
            int j = jlist[jj] & NEIGHMASK;
            bool wi = is_wall(type[i]), wj = is_wall(type[j]);
            if (wi && wj) continue;
            // sand's orientation: a the grain of lower index (tag), b the
            // other grain or the wall
            int a, b;
            if (wi) { a = j; b = i; }
            else if (wj) { a = i; b = j; }
            else if (tag[i] < tag[j]) { a = i; b = j; }
            else { a = j; b = i; }
            double *rec = fix->find(i, tag[j]);
            int live = rec != nullptr;
            if (!live) {
                double dx = x[j][0] - x[i][0], dy = x[j][1] - x[i][1], dz = x[j][2] - x[i][2];
                // no touch yet, with a margin: the law decides at the
                // touch itself (r_i + r_j - |d| < 0, as the engine)
                double rr = (radius[i] + radius[j]) * (1.0 + 1e-9);
                if (dx * dx + dy * dy + dz * dz > rr * rr) continue;
            }
            sand_law_state st;
            if (live) memcpy(&st, rec + 1, sizeof st);
            else memset(&st, 0, sizeof st);
            bool bwall = is_wall(type[b]);
            if (live && !setup) sand_law_drift(law, &st, omega[a], bwall ? nullptr : omega[b]);
            sand_law_body A, B;
            body_of(A, a, type[a], x, v, omega);
            body_of(B, b, type[b], x, v, omega);
            double fa[3], ta[3], fb[3], tb[3];
            sand_law_kick kick;
            int nk = 0, was = live;
            sand_error_clear();
            int rc = sand_law_pair(law, &A, &B, initial, &st, &live, fa, ta, fb, tb, &kick, &nk,
                                   (a < nlocal && !reeval) ? &fix->tally : nullptr);
            if (rc)
                error->one(FLERR, sand_msg("pair_style sand: atoms %ld and %ld at step %ld: %s", (long)tag[a], (long)tag[b],
                           (long)update->ntimestep, sand_errmsg()));
            if (!reeval) {
                int ends[2] = {i, j};
                for (int e = 0; e < 2; e++) {
                    int k = ends[e];
                    if (k >= nlocal) continue;
                    tagint other = tag[ends[1 - e]];
                    if (live) {
                        double *r = was ? fix->find(k, other) : fix->add(k, other);
                        if (!r) error->one(FLERR, sand_msg("pair_style sand: atom %ld holds more than %d contacts (fix sand/contacts MAXC) or lost one",
                                           (long)tag[k], fix->maxc));
                        memcpy(r + 1, &st, sizeof st);
                    } else if (was)
                        fix->remove(k, other);
                }
                if (nk) fix->kicks.push_back({tag[a], tag[b], a, b, kick});
            }
            if (a < nlocal)
                for (int d = 0; d < 3; d++) { f[a][d] += fa[d]; torque[a][d] += ta[d]; }
            if (b < nlocal)
                for (int d = 0; d < 3; d++) { f[b][d] += fb[d]; torque[b][d] += tb[d]; }
            if (eflag_global && live && a < nlocal) {
                double pot[SAND_NCHANNELS];
                eng_vdwl += sand_law_pot(law, type[a] - 1, type[b] - 1, &st, pot);
            }
        }
    }
    if (initial) fix->initialized = true;
}
