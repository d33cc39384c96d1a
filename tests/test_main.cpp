// GoogleTest main inside MPI with PETSc, as the launchers run.
#include <gtest/gtest.h>
#include <mpi.h>

#include "mps/petsc_runtime.h"

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  mps::petsc_initialize(MPI_COMM_WORLD);
  const int status = RUN_ALL_TESTS();
  mps::petsc_finalize();
  MPI_Finalize();
  return status;
}
