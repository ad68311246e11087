// Typed reads from PETSc's options database with validation: a value that
// does not parse, is not finite or is out of range is an error naming the
// option and the value.
#pragma once

#include <petscsys.h>

#include <string>
#include <vector>

namespace sdeu::opt {

PetscErrorCode get_real(const char *name, double *value, double lo = -1e300, double hi = 1e300, bool strict_lo = false);
PetscErrorCode get_int(const char *name, int *value, int lo = -2147483647, int hi = 2147483647);
PetscErrorCode get_bool(const char *name, bool *value);
PetscErrorCode get_string(const char *name, std::string *value);
PetscErrorCode get_real_list(const char *name, std::vector<double> *values, double lo = -1e300, double hi = 1e300);
PetscErrorCode get_string_list(const char *name, std::vector<std::string> *values);
PetscErrorCode get_choice(const char *name, const std::vector<std::string> &choices, std::string *value);
bool has(const char *name);

} // namespace sdeu::opt
