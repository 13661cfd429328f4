// sand_lammps.cpp — sand-lammps: LAMMPS with sand's contact law
// registered (pair_style sand, fix sand/contacts); every argument is
// LAMMPS's (-in FILE, -var, -log, ...). Debian's LAMMPS has no plugin
// loader, so the styles go into the style maps before the input runs.
#include "sand_lammps.h"

#include "force.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"

#include <mpi.h>

using namespace LAMMPS_NS;

static Pair *pair_sand_creator(LAMMPS *lmp) { return new PairSand(lmp); }
static Fix *fix_sand_creator(LAMMPS *lmp, int narg, char **arg) { return new FixSandContacts(lmp, narg, arg); }

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    LAMMPS *lmp = new LAMMPS(argc, argv, MPI_COMM_WORLD);
    (*lmp->force->pair_map)["sand"] = pair_sand_creator;
    (*lmp->modify->fix_map)["sand/contacts"] = fix_sand_creator;
    lmp->input->file();
    delete lmp;
    MPI_Finalize();
    return 0;
}
