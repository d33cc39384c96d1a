// PETSc lives inside the host's MPI: initialised once on the host's world
// communicator, finalised by the launcher before MPI_Finalize.
#pragma once

#include <mpi.h>
#include <string>

namespace mps {

void petsc_initialize(MPI_Comm world);
void petsc_finalize();
// Adds "-option value" pairs to the PETSc options database.
void petsc_insert_options(const std::string &options);

}  // namespace mps
