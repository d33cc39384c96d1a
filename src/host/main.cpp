// The launchers lmp_mps and liggghts_mps: the host's own main() plus
// mpsdem's styles.  Same command line as lmp / liggghts.
#include <dlfcn.h>
#include <mpi.h>

#include <cstdio>
#include <cstring>

#include "host/register_styles.h"
#include "input.h"
#include "lammps.h"
#include "mps/petsc_runtime.h"
#include "output.h"

using namespace LAMMPS_NS;

// The host calls LAMMPS::post_create() right after it builds Modify, Force and
// Output: at start-up and again inside 'clear'.  The launcher defines this
// symbol, so the dynamic linker sends the host's calls here first; it adds the
// styles to the fresh tables and then runs the host's own post_create.
void LAMMPS::post_create()
{
  using Original = void (*)(LAMMPS *);
  static Original original =
      reinterpret_cast<Original>(dlsym(RTLD_NEXT, "_ZN9LAMMPS_NS6LAMMPS11post_createEv"));
  mpsdem::register_styles(this);
  if (!original) {
    std::fprintf(stderr, "mpsdem: cannot find the host's LAMMPS::post_create (%s)\n", dlerror());
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  original(this);
}

#if defined(MPSDEM_HOST_LIGGGHTS)
#include "host/dump_mps_h5.h"
// LIGGGHTS builds dumps from a compiled-in if/else chain, with no table to add
// to.  For 'dump ID group mps/h5 N file ...' the host's own add_dump creates a
// plain xyz dump (LIGGGHTS 3.8 has no 'atom' style) so that every_dump, IDs
// and the rest of Output's bookkeeping are the host's; it is then replaced by
// the mps/h5 dump.
void Output::add_dump(int narg, char **arg)
{
  using Original = void (*)(Output *, int, char **);
  static Original original =
      reinterpret_cast<Original>(dlsym(RTLD_NEXT, "_ZN9LAMMPS_NS6Output8add_dumpEiPPc"));
  if (!original) {
    std::fprintf(stderr, "mpsdem: cannot find the host's Output::add_dump (%s)\n", dlerror());
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  if (narg < 3 || std::strcmp(arg[2], "mps/h5") != 0) {
    original(this, narg, arg);
    return;
  }
  if (narg < 5) error->all(FLERR, "dump mps/h5 needs: dump ID group-ID mps/h5 N file.h5 [keywords]");
  char placeholder_style[] = "xyz";
  char *plain[5] = {arg[0], arg[1], placeholder_style, arg[3], arg[4]};
  original(this, 5, plain);
  delete dump[ndump - 1];
  dump[ndump - 1] = new DumpMPSH5(lmp, narg, arg);
}
#endif

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  int me = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &me);
  for (int i = 1; i < argc; ++i)
    if ((std::strcmp(argv[i], "-h") == 0 || std::strcmp(argv[i], "-help") == 0) && me == 0)
      std::printf("\nmpsdem: MPS fluid for %s. Styles added by this launcher:\n%s\n",
#if defined(MPSDEM_HOST_LIGGGHTS)
                  "LIGGGHTS",
#else
                  "LAMMPS",
#endif
                  mpsdem::style_list());

  LAMMPS *lmp = new LAMMPS(argc, argv, MPI_COMM_WORLD);
  lmp->input->file();
  delete lmp;
  mps::petsc_finalize();
  MPI_Finalize();
  return 0;
}
