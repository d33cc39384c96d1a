// LIGGGHTS 3.8's Error::all, one, universe_all, universe_one, fix_error and
// compute_error, without their "special message".  In the host's versions,
// one call in five (when the version string contains "PUBLIC") prints a
// comment or tip from SpecialMessages::generate_message (error_special.h),
// which returns the c_str() of a local std::string: the text is freed
// before it is printed, so the error's "(file:line)" came out a second time
// behind unreadable bytes.  The launcher defines these members, so the
// dynamic linker sends the host's own calls here (as for post_create in
// main.cpp); each does what the host's does otherwise: the same lines on
// the same streams, then the same shutdown.  LAMMPS needs none of this.
#if defined(MPSDEM_HOST_LIGGGHTS)

#include <mpi.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "compute.h"
#include "error.h"
#include "fix.h"
#include "output.h"
#include "universe.h"

using namespace LAMMPS_NS;

namespace {
// closes what the host closes and exits as it does; never returns
[[noreturn]] void shut_down(Output *&output, FILE *screen, FILE *&logfile, Universe *universe)
{
  if (output) delete output;
  output = nullptr;
  if (screen && screen != stdout) fclose(screen);
  if (logfile) fclose(logfile);
  logfile = nullptr;
  if (universe->nworlds > 1) MPI_Abort(universe->uworld, 1);
  MPI_Finalize();
  exit(1);
}

// the lines of fix_error and compute_error on the first rank ("Illegal ...
// command" for a message of two characters or less), then the shutdown
[[noreturn]] void style_error_of(MPI_Comm world, FILE *screen, FILE *&logfile, Output *&output,
                                 Universe *universe, const char *kind, const char *lower,
                                 const char *style, const char *id, const char *file, int line,
                                 const char *str)
{
  MPI_Barrier(world);
  int me = 0;
  MPI_Comm_rank(world, &me);
  if (me == 0) {
    for (FILE *out : {screen, logfile}) {
      if (!out) continue;
      if (std::strlen(str) > 2)
        fprintf(out, "ERROR: %s %s (id %s): %s (%s:%d)\n", kind, style, id, str, file, line);
      else
        fprintf(out, "ERROR: Illegal %s %s (id %s) command (%s:%d)\n", lower, style, id, file, line);
    }
  }
  shut_down(output, screen, logfile, universe);
}
}  // namespace

void Error::universe_all(const char *file, int line, const char *str)
{
  MPI_Barrier(universe->uworld);
  if (universe->me == 0) {
    if (universe->uscreen) fprintf(universe->uscreen, "ERROR: %s (%s:%d)\n", str, file, line);
    if (universe->ulogfile) fprintf(universe->ulogfile, "ERROR: %s (%s:%d)\n", str, file, line);
  }
  if (output) delete output;
  output = nullptr;
  if (universe->nworlds > 1) {
    if (screen && screen != stdout) fclose(screen);
    if (logfile) fclose(logfile);
  }
  if (universe->ulogfile) fclose(universe->ulogfile);
  MPI_Finalize();
  exit(1);
}

void Error::universe_one(const char *file, int line, const char *str)
{
  if (universe->uscreen)
    fprintf(universe->uscreen, "ERROR on proc %d: %s (%s:%d)\n", universe->me, str, file, line);
  MPI_Abort(universe->uworld, 1);
  exit(1);   // not reached
}

void Error::all(const char *file, int line, const char *str)
{
  MPI_Barrier(world);
  int me = 0;
  MPI_Comm_rank(world, &me);
  if (me == 0) {
    if (screen) fprintf(screen, "ERROR: %s (%s:%d)\n", str, file, line);
    if (logfile) fprintf(logfile, "ERROR: %s (%s:%d)\n", str, file, line);
  }
  shut_down(output, screen, logfile, universe);
}

void Error::one(const char *file, int line, const char *str)
{
  int me = 0;
  MPI_Comm_rank(world, &me);
  if (screen) fprintf(screen, "ERROR on proc %d: %s (%s:%d)\n", me, str, file, line);
  if (universe->nworlds > 1)
    fprintf(universe->uscreen, "ERROR on proc %d: %s (%s:%d)\n", universe->me, str, file, line);
  MPI_Abort(world, 1);
  exit(1);   // not reached
}

// the four-argument form passes the fix's style (the host's does the same)
void Error::fix_error(const char *file, int line, Fix *fix, const char *str)
{
  fix_error(file, line, fix, fix->style, str);
}

void Error::fix_error(const char *file, int line, Fix *fix, const char *style, const char *str)
{
  style_error_of(world, screen, logfile, output, universe, "Fix", "fix", style, fix->id, file, line,
                 str);
}

void Error::compute_error(const char *file, int line, Compute *compute, const char *str)
{
  style_error_of(world, screen, logfile, output, universe, "Compute", "compute", compute->style,
                 compute->id, file, line, str);
}

#endif
