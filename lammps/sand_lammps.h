// sand_lammps.h — sand's contact law inside LAMMPS: `pair_style sand`
// maps LAMMPS's arrays (atom_style sphere) to libsand's contact law
// (sand.h, "contact law"), and `fix sand/contacts` holds each atom's
// contacts (partner tag and the law's state) in per-atom lists that
// migrate with the atom and go into restart files, so a contact that
// crosses a processor boundary keeps its state. Registered by the driver
// (sand_lammps.cpp): Debian's LAMMPS has no plugin loader.
//
// The step is sand's velocity Verlet: fix nve/sphere gives the half kicks
// and the drift; pair_style sand turns each contact's pointers and twist
// with the spins of the half-kicked grains (the ghosts' arrive with
// `comm_modify vel yes`), then forms, breaks and evaluates contacts; fix
// sand/contacts applies the law's velocity corrections after the second
// half kick (end_of_step) and keeps the energy books.
//
// Contacts are stored on both atoms and every pair is evaluated on each
// processor that owns one of them (`newton off`): the same inputs give
// both copies the same state, with no reverse communication.
#pragma once

#include "fix.h"
#include "pair.h"

#include <array>
#include <cstdarg>
#include <cstdio>
#include <string>
#include <vector>

extern "C" {
#include "sand.h"
}

namespace LAMMPS_NS {

// A formatted message for Error::one/all: Debian's liblammps carries its
// own fmt (v7_lmp), so its formatting templates do not link against fmt 9;
// only the std::string forms are used.
__attribute__((format(printf, 1, 2))) inline std::string sand_msg(const char *fmt, ...)
{
    char buf[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    return buf;
}

class FixSandContacts;

class PairSand : public Pair {
 public:
    PairSand(class LAMMPS *);
    ~PairSand() override;
    void compute(int, int) override;
    void settings(int, char **) override;
    void coeff(int, char **) override;
    void init_style() override;
    double init_one(int, int) override;

    sand_law *law = nullptr;
    std::vector<double> type_r;     // [ntypes + 1]: radius of each LAMMPS type
    std::vector<int> type_wall;     // 1: a wall sphere (kinematic)
    bool is_wall(int t) const { return type_wall[t] != 0; }

 private:
    void allocate();
    std::string scene_path;
    struct sand_scene *scene = nullptr;
    FixSandContacts *fix = nullptr;
};

class FixSandContacts : public Fix {
 public:
    FixSandContacts(class LAMMPS *, int, char **);
    ~FixSandContacts() override;
    int setmask() override;
    void init() override;
    void setup(int) override;
    void post_force(int) override;
    void end_of_step() override;
    double compute_vector(int) override;

    void grow_arrays(int) override;
    void copy_arrays(int, int, int) override;
    void set_arrays(int) override;
    int pack_exchange(int, double *) override;
    int unpack_exchange(int, double *) override;
    int pack_restart(int, double *) override;
    void unpack_restart(int, int) override;
    int size_restart(int) override;
    int maxsize_restart() override;
    int pack_forward_comm(int, int *, double *, int, int *) override;
    void unpack_forward_comm(int, int, double *) override;
    void write_restart(FILE *) override;
    void restart(char *) override;
    double memory_usage() override;

    // One contact: the partner's tag, then the law's state.
    static constexpr int REC = 1 + (int)SAND_LAW_STATE_DOUBLES;
    // Atom i's contacts: REC doubles each.
    std::vector<std::vector<double>> hist;
    double *find(int i, tagint partner);
    double *add(int i, tagint partner);
    void remove(int i, tagint partner);

    // The law's velocity corrections of this step (pair_style sand), by
    // local index; applied in the order of their tags on every processor.
    struct Kick {
        tagint ta, tb;
        int a, b;
        sand_law_kick k;
    };
    std::vector<Kick> kicks;
    // Each atom's force and torque of the step (post_force), so that a
    // later run or a restart starts from them, as an uninterrupted run
    // would: LAMMPS's set-up recomputes them after the step's kicks, and
    // the damping force depends on the velocities the kicks changed.
    std::vector<std::array<double, 6>> ft;
    bool ft_valid = false;
    sand_law_tally tally;          // this processor's share (pairs whose grain a it owns)
    bool initialized = false;      // the contacts at t = 0 have formed
    PairSand *pair = nullptr;
    int maxc;                      // contacts per atom at most (exchange buffers)

 private:
    double wall_power();           // sum f.v over the owned wall atoms
    // `compress TAG AXIS SIGN AREA WINDOW FILE`: per window of steps, the
    // largest push of wall atom TAG (SIGN f[AXIS]) over AREA as a pressure
    // and its contacts, as sand's compression observer records them
    tagint c_tag = 0;
    int c_axis = 2, c_window = 10, c_steps = 0;
    double c_sign = 1.0, c_area = 1.0, c_fmax = 0.0, c_contacts = 0.0;
    FILE *c_fp = nullptr;
    void compress_sample();
    double power_prev = 0.0;
    double vec[SAND_ENERGY_TERMS_MAX + 4];
    bigint vec_step = -1;
    int nterms;
};

}  // namespace LAMMPS_NS
