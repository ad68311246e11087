// main() for GoogleTest programs that use PETSc: initialise, run, finalise.
#pragma once

#include <gtest/gtest.h>
#include <petscsys.h>

int main(int argc, char **argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (PetscInitialize(&argc, &argv, nullptr, nullptr)) return 1;
  PetscOptionsSetValue(nullptr, "-options_left", "0");
  const int rc = RUN_ALL_TESTS();
  PetscFinalize();
  return rc;
}
