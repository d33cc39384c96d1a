#include "mps/petsc_runtime.h"

#include <petscsys.h>

#include "mps/error.h"

namespace mps {

void petsc_initialize(MPI_Comm world)
{
  PetscBool initialised = PETSC_FALSE;
  PetscInitialized(&initialised);
  if (initialised) return;
  PETSC_COMM_WORLD = world;
  // the host handles signals and errors itself
  PetscOptionsSetValue(nullptr, "-no_signal_handler", nullptr);
  if (PetscInitializeNoArguments() != 0) throw Error("PETSc failed to initialise");
  PetscPopSignalHandler();
  // report failures through return codes (turned into host errors), not as
  // PETSc's own multi-page traceback
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
}

void petsc_finalize()
{
  PetscBool initialised = PETSC_FALSE, finalised = PETSC_FALSE;
  PetscInitialized(&initialised);
  PetscFinalized(&finalised);
  if (initialised && !finalised) PetscFinalize();
}

void petsc_insert_options(const std::string &options)
{
  if (options.empty()) return;
  if (PetscOptionsInsertString(nullptr, options.c_str()) != 0)
    throw Error("PETSc could not parse the options '" + options + "'");
}

}  // namespace mps
