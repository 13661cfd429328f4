// fix_sand_contacts.cpp — fix ID all sand/contacts [MAXC]: each atom's
// contacts (partner tag and sand's contact state) in a per-atom list that
// moves with the atom between processors and into restart files; the
// law's velocity corrections after the step; and the energy books of
// sand's series as a global vector (f_ID[k], in the order of sand's
// series columns: E_kin_trans, E_kin_rot, E_pot of normal, roll, slide,
// twist, E_diss_break, E_diss of roll, slide, twist, asperity, damping,
// W_walls, W_external, E_total; then contacts, made, broken) [erg].
// MAXC (default 512) bounds the contacts of one atom (a wall sphere
// holds many): it sizes the exchange buffers only.
#include "sand_lammps.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mpi.h>

using namespace LAMMPS_NS;
using namespace FixConst;

FixSandContacts::FixSandContacts(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg)
{
    int iarg = 3;
    maxc = 512;
    if (iarg < narg && strcmp(arg[iarg], "compress") != 0) maxc = utils::inumeric(FLERR, arg[iarg++], false, lmp);
    if (iarg < narg) {
        if (strcmp(arg[iarg], "compress") != 0 || narg - iarg != 7 || strlen(arg[iarg + 2]) != 1 ||
            !strchr("xyz", arg[iarg + 2][0]))
            error->all(FLERR, sand_msg("fix ID all sand/contacts [MAXC] [compress TAG x|y|z SIGN AREA WINDOW FILE]"));
        c_tag = utils::tnumeric(FLERR, arg[iarg + 1], false, lmp);
        c_axis = arg[iarg + 2][0] - 'x';
        c_sign = utils::numeric(FLERR, arg[iarg + 3], false, lmp);
        c_area = utils::numeric(FLERR, arg[iarg + 4], false, lmp);
        c_window = utils::inumeric(FLERR, arg[iarg + 5], false, lmp);
        if (c_window < 1 || !(c_area > 0)) error->all(FLERR, sand_msg("fix sand/contacts compress: WINDOW >= 1, AREA > 0"));
        if (comm->me == 0) {
            c_fp = fopen(arg[iarg + 6], "w");
            if (!c_fp) error->one(FLERR, sand_msg("fix sand/contacts compress: cannot write %s", arg[iarg + 6]));
            fprintf(c_fp, "# sand-lammps: the push of wall atom %ld over %.17g cm^2, the largest in each window of %d "
                    "steps (sand's compression observer)\nstep,time_s,pressure_Pa,wall_contacts\n",
                    (long)c_tag, c_area, c_window);
        }
        c_fmax = -INFINITY;
    }
    if (maxc < 1) error->all(FLERR, sand_msg("fix sand/contacts: MAXC must be >= 1"));
    if (igroup != 0) error->all(FLERR, sand_msg("fix sand/contacts must be for group all"));
    restart_peratom = 1;
    restart_global = 1;
    maxexchange = 7 + maxc * REC;
    comm_forward = 3;
    vector_flag = 1;
    sand_energy e;
    memset(&e, 0, sizeof e);
    sand_energy_term t[SAND_ENERGY_TERMS_MAX];
    nterms = sand_energy_terms(&e, t);
    size_vector = nterms + 3;
    global_freq = 1;
    extvector = 1;
    memset(&tally, 0, sizeof tally);
    grow_arrays(atom->nmax);
    atom->add_callback(Atom::GROW);
    atom->add_callback(Atom::RESTART);
}

FixSandContacts::~FixSandContacts()
{
    if (c_fp) fclose(c_fp);
    atom->delete_callback(id, Atom::GROW);
    atom->delete_callback(id, Atom::RESTART);
}

int FixSandContacts::setmask() { return POST_FORCE | END_OF_STEP; }

void FixSandContacts::init()
{
    if (!pair) error->all(FLERR, sand_msg("fix sand/contacts needs pair_style sand (defined before the run)"));
}

double FixSandContacts::wall_power()
{
    double p = 0.0, **f = atom->f, **v = atom->v;
    for (int i = 0; i < atom->nlocal; i++)
        if (pair->is_wall(atom->type[i])) p += f[i][0] * v[i][0] + f[i][1] * v[i][1] + f[i][2] * v[i][2];
    return p;
}

void FixSandContacts::setup(int)
{
    kicks.clear();   // the set-up's evaluation corrects nothing
    if (ft_valid) {
        // a later run or a restart: the forces the last step left
        double **f = atom->f, **t = atom->torque;
        for (int i = 0; i < atom->nlocal; i++)
            for (int d = 0; d < 3; d++) {
                f[i][d] = ft[i][d];
                t[i][d] = ft[i][3 + d];
            }
    }
    power_prev = wall_power();
}

// The walls' work over the drift by the trapezoid rule (velocity Verlet,
// as the engine's): -(f_old + f_new)/2 . v_w dt.
void FixSandContacts::post_force(int)
{
    double **f = atom->f, **t = atom->torque;
    for (int i = 0; i < atom->nlocal; i++)
        for (int d = 0; d < 3; d++) {
            ft[i][d] = f[i][d];
            ft[i][3 + d] = t[i][d];
        }
    ft_valid = true;
    if (c_tag) compress_sample();
    double p = wall_power();
    tally.work_walls -= 0.5 * update->dt * (power_prev + p);
    power_prev = p;
}

void FixSandContacts::compress_sample()
{
    double loc[2] = {-INFINITY, 0.0}, all[2];
    int w = atom->map(c_tag);
    if (w >= 0 && w < atom->nlocal) {
        loc[0] = c_sign * atom->f[w][c_axis];
        loc[1] = (double)(hist[w].size() / REC);
    }
    MPI_Allreduce(loc, all, 2, MPI_DOUBLE, MPI_MAX, world);
    c_fmax = std::max(c_fmax, all[0]);
    c_contacts = all[1];
    if (++c_steps < c_window) return;
    if (c_fp)
        fprintf(c_fp, "%ld,%.17g,%.17g,%.0f\n", (long)update->ntimestep, update->atime + update->dt * (update->ntimestep - update->atimestep),
                0.1 * c_fmax / c_area, c_contacts);
    c_steps = 0;
    c_fmax = -INFINITY;
}

void FixSandContacts::end_of_step()
{
    if (kicks.empty()) {
        comm->forward_comm_fix(this);   // every processor takes part
        return;
    }
    // the velocities after the second half kick, ghosts' too
    comm->forward_comm_fix(this);
    std::sort(kicks.begin(), kicks.end(),
              [](const Kick &p, const Kick &q) { return p.ta != q.ta ? p.ta < q.ta : p.tb < q.tb; });
    double **x = atom->x, **v = atom->v, **omega = atom->omega;
    int *type = atom->type, nlocal = atom->nlocal;
    for (const Kick &k : kicks) {
        sand_law_body A, B;
        for (int d = 0; d < 3; d++) {
            A.x[d] = x[k.a][d]; A.v[d] = v[k.a][d]; A.w[d] = omega[k.a][d];
            B.x[d] = x[k.b][d]; B.v[d] = v[k.b][d]; B.w[d] = omega[k.b][d];
        }
        A.type = type[k.a] - 1;
        B.type = type[k.b] - 1;
        if (sand_law_kick_apply(pair->law, &k.k, &A, &B, k.a < nlocal ? &tally : nullptr))
            error->one(FLERR, sand_msg("fix sand/contacts: %s", sand_errmsg()));
        // ghosts too: a later kick on the same grain sees this one
        for (int d = 0; d < 3; d++) v[k.a][d] = A.v[d];
        if (!pair->is_wall(type[k.b]))
            for (int d = 0; d < 3; d++) v[k.b][d] = B.v[d];
    }
    kicks.clear();
}

int FixSandContacts::pack_forward_comm(int n, int *list, double *buf, int, int *)
{
    double **v = atom->v;
    int m = 0;
    for (int i = 0; i < n; i++) {
        int j = list[i];
        buf[m++] = v[j][0];
        buf[m++] = v[j][1];
        buf[m++] = v[j][2];
    }
    return m;
}

void FixSandContacts::unpack_forward_comm(int n, int first, double *buf)
{
    double **v = atom->v;
    int m = 0;
    for (int i = first; i < first + n; i++) {
        v[i][0] = buf[m++];
        v[i][1] = buf[m++];
        v[i][2] = buf[m++];
    }
}

double FixSandContacts::compute_vector(int n)
{
    if (vec_step != update->ntimestep) {
        // this processor's share: its grains, the contacts whose grain a it owns
        sand_energy e;
        memset(&e, 0, sizeof e);
        double **v = atom->v, **omega = atom->omega;
        int *type = atom->type;
        tagint *tag = atom->tag;
        double contacts = 0.0;
        for (int i = 0; i < atom->nlocal; i++) {
            int t = type[i];
            if (pair->is_wall(t)) continue;
            double m = sand_law_mass(pair->law, t - 1), I = sand_law_inertia(pair->law, t - 1);
            e.kin_trans += 0.5 * m * (v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2]);
            e.kin_rot += 0.5 * I * (omega[i][0] * omega[i][0] + omega[i][1] * omega[i][1] + omega[i][2] * omega[i][2]);
            const std::vector<double> &h = hist[i];
            for (size_t c = 0; c < h.size(); c += REC) {
                tagint other = (tagint)h[c];
                int j = atom->map(other);
                if (j < 0) error->one(FLERR, sand_msg("fix sand/contacts: the partner %ld of atom %ld is not known here", (long)other, (long)tag[i]));
                if (!pair->is_wall(type[j]) && other < tag[i]) continue;   // the lower tag's
                sand_law_state st;
                memcpy(&st, &h[c + 1], sizeof st);
                double pot[SAND_NCHANNELS];
                sand_law_pot(pair->law, t - 1, type[j] - 1, &st, pot);
                for (int k = 0; k < SAND_NCHANNELS; k++) e.pot[k] += pot[k];
                contacts += 1.0;
            }
        }
        for (int k = 0; k < SAND_NCHANNELS; k++) e.diss[k] = tally.diss[k];
        e.diss_break = tally.diss_break;
        e.work_walls = tally.work_walls;
        double loc[SAND_ENERGY_TERMS_MAX + 4], all[SAND_ENERGY_TERMS_MAX + 4];
        int m = 0;
        loc[m++] = e.kin_trans;
        loc[m++] = e.kin_rot;
        for (int k = 0; k < SAND_NCHANNELS; k++) loc[m++] = e.pot[k];
        for (int k = 0; k < SAND_NCHANNELS; k++) loc[m++] = e.diss[k];
        loc[m++] = e.diss_break;
        loc[m++] = e.work_walls;
        loc[m++] = contacts;
        loc[m++] = tally.made;
        loc[m++] = tally.broken;
        MPI_Allreduce(loc, all, m, MPI_DOUBLE, MPI_SUM, world);
        m = 0;
        e.kin_trans = all[m++];
        e.kin_rot = all[m++];
        for (int k = 0; k < SAND_NCHANNELS; k++) e.pot[k] = all[m++];
        for (int k = 0; k < SAND_NCHANNELS; k++) e.diss[k] = all[m++];
        e.diss_break = all[m++];
        e.work_walls = all[m++];
        // the sums as sand_sim_energy makes them
        e.kinetic = e.kin_trans + e.kin_rot;
        e.potential = 0.0;
        e.dissipated = e.diss_break;
        for (int k = 0; k < SAND_NCHANNELS; k++) {
            e.potential += e.pot[k];
            e.dissipated += e.diss[k];
        }
        e.total = e.kinetic + e.potential + e.dissipated - e.work_walls - e.work_external;
        sand_energy_term t[SAND_ENERGY_TERMS_MAX];
        nterms = sand_energy_terms(&e, t);
        for (int k = 0; k < nterms; k++) vec[k] = t[k].value;
        vec[nterms] = all[m++];
        vec[nterms + 1] = all[m++];
        vec[nterms + 2] = all[m++];
        vec_step = update->ntimestep;
    }
    return vec[n];
}

// ---- the per-atom lists ----

double *FixSandContacts::find(int i, tagint partner)
{
    std::vector<double> &h = hist[i];
    for (size_t c = 0; c < h.size(); c += REC)
        if ((tagint)h[c] == partner) return &h[c];
    return nullptr;
}

double *FixSandContacts::add(int i, tagint partner)
{
    std::vector<double> &h = hist[i];
    if ((int)(h.size() / REC) >= maxc) return nullptr;
    h.resize(h.size() + REC, 0.0);
    double *r = &h[h.size() - REC];
    r[0] = (double)partner;
    return r;
}

void FixSandContacts::remove(int i, tagint partner)
{
    std::vector<double> &h = hist[i];
    for (size_t c = 0; c < h.size(); c += REC)
        if ((tagint)h[c] == partner) {
            h.erase(h.begin() + (long)c, h.begin() + (long)(c + REC));
            return;
        }
}

void FixSandContacts::grow_arrays(int nmax)
{
    hist.resize(nmax);
    ft.resize(nmax);
}

void FixSandContacts::copy_arrays(int i, int j, int)
{
    hist[j] = hist[i];
    ft[j] = ft[i];
}

void FixSandContacts::set_arrays(int i)
{
    hist[i].clear();
    ft[i].fill(0.0);
}

int FixSandContacts::pack_exchange(int i, double *buf)
{
    const std::vector<double> &h = hist[i];
    std::copy(ft[i].begin(), ft[i].end(), buf);
    buf[6] = (double)(h.size() / REC);
    std::copy(h.begin(), h.end(), buf + 7);
    return 7 + (int)h.size();
}

int FixSandContacts::unpack_exchange(int nlocal, double *buf)
{
    std::copy(buf, buf + 6, ft[nlocal].begin());
    int n = (int)buf[6];
    hist[nlocal].assign(buf + 7, buf + 7 + (size_t)n * REC);
    return 7 + n * REC;
}

int FixSandContacts::pack_restart(int i, double *buf)
{
    const std::vector<double> &h = hist[i];
    int m = 8 + (int)h.size();   // its own length first, as LAMMPS reads it
    buf[0] = m;
    std::copy(ft[i].begin(), ft[i].end(), buf + 1);
    buf[7] = (double)(h.size() / REC);
    std::copy(h.begin(), h.end(), buf + 8);
    return m;
}

void FixSandContacts::unpack_restart(int nlocal, int nth)
{
    double **extra = atom->extra;
    int m = 0;
    for (int k = 0; k < nth; k++) m += (int)extra[nlocal][m];
    const double *b = &extra[nlocal][m];
    std::copy(b + 1, b + 7, ft[nlocal].begin());
    int n = (int)b[7];
    hist[nlocal].assign(b + 8, b + 8 + (size_t)n * REC);
}

int FixSandContacts::size_restart(int i) { return 8 + (int)hist[i].size(); }

int FixSandContacts::maxsize_restart() { return 8 + maxc * REC; }

// The global state: the books, and whether the contacts at t = 0 formed.
void FixSandContacts::write_restart(FILE *fp)
{
    // every processor calls this (Modify::write_restart): the books summed
    const int n = (int)(sizeof tally / sizeof(double)) + 2;
    double buf[n];
    MPI_Allreduce(&tally, buf, n - 2, MPI_DOUBLE, MPI_SUM, world);
    buf[n - 2] = initialized ? 1.0 : 0.0;
    buf[n - 1] = ft_valid ? 1.0 : 0.0;
    if (comm->me != 0) return;
    int size = n * (int)sizeof(double);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(buf, sizeof(double), n, fp);
}

void FixSandContacts::restart(char *buf)
{
    const int n = (int)(sizeof tally / sizeof(double)) + 2;
    double *b = (double *)buf;
    // the books, summed over the processors that wrote them: rank 0 keeps them
    if (comm->me == 0) memcpy(&tally, b, sizeof tally);
    else memset(&tally, 0, sizeof tally);
    initialized = b[n - 2] != 0.0;
    ft_valid = b[n - 1] != 0.0;
}

double FixSandContacts::memory_usage()
{
    double bytes = 0;
    for (const auto &h : hist) bytes += (double)h.capacity() * sizeof(double);
    return bytes;
}
