#include "cli/options.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace sdeu::opt {

bool has(const char *name) {
  PetscBool set = PETSC_FALSE;
  PetscOptionsHasName(nullptr, nullptr, name, &set);
  return set;
}

static PetscErrorCode get_raw(const char *name, std::string *raw, bool *set) {
  char buf[4096];
  PetscBool s = PETSC_FALSE;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsGetString(nullptr, nullptr, name, buf, sizeof buf, &s));
  *set = s;
  if (s) *raw = buf;
  PetscFunctionReturn(0);
}

// %g as C prints it (PETSc's printf writes 0 as "0.")
static std::string number_text(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

static bool parse_double(const std::string &s, double *x) {
  if (s.empty()) return false;
  char *end = nullptr;
  *x = std::strtod(s.c_str(), &end);
  return end && *end == 0;
}

PetscErrorCode get_real(const char *name, double *value, double lo, double hi, bool strict_lo) {
  std::string raw;
  bool set;
  PetscFunctionBeginUser;
  PetscCall(get_raw(name, &raw, &set));
  if (!set) PetscFunctionReturn(0);
  double x;
  PetscCheck(parse_double(raw, &x), PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "option %s: '%s' is not a number", name,
             raw.c_str());
  PetscCheck(std::isfinite(x), PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "option %s: '%s' is not a finite number", name,
             raw.c_str());
  PetscCheck(strict_lo ? x > lo : x >= lo, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
             "option %s = %s is out of range (must be %s %s)", name, raw.c_str(), strict_lo ? ">" : ">=",
             number_text(lo).c_str());
  PetscCheck(x <= hi, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "option %s = %s is out of range (must be <= %s)", name,
             raw.c_str(), number_text(hi).c_str());
  *value = x;
  PetscFunctionReturn(0);
}

PetscErrorCode get_int(const char *name, int *value, int lo, int hi) {
  std::string raw;
  bool set;
  PetscFunctionBeginUser;
  PetscCall(get_raw(name, &raw, &set));
  if (!set) PetscFunctionReturn(0);
  char *end = nullptr;
  const long x = std::strtol(raw.c_str(), &end, 10);
  PetscCheck(!raw.empty() && end && *end == 0, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
             "option %s: '%s' is not an integer", name, raw.c_str());
  PetscCheck(x >= lo && x <= hi, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
             "option %s = %ld is out of range [%d, %d]", name, x, lo, hi);
  *value = int(x);
  PetscFunctionReturn(0);
}

PetscErrorCode get_bool(const char *name, bool *value) {
  PetscBool b = *value ? PETSC_TRUE : PETSC_FALSE, set = PETSC_FALSE;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsGetBool(nullptr, nullptr, name, &b, &set));
  if (set) *value = b;
  PetscFunctionReturn(0);
}

PetscErrorCode get_string(const char *name, std::string *value) {
  std::string raw;
  bool set;
  PetscFunctionBeginUser;
  PetscCall(get_raw(name, &raw, &set));
  if (set) *value = raw;
  PetscFunctionReturn(0);
}

static std::vector<std::string> split(const std::string &s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

PetscErrorCode get_real_list(const char *name, std::vector<double> *values, double lo, double hi) {
  std::string raw;
  bool set;
  PetscFunctionBeginUser;
  PetscCall(get_raw(name, &raw, &set));
  if (!set) PetscFunctionReturn(0);
  std::vector<double> out;
  for (const auto &item : split(raw)) {
    double x;
    PetscCheck(parse_double(item, &x) && std::isfinite(x), PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
               "option %s: '%s' is not a finite number", name, item.c_str());
    PetscCheck(x >= lo && x <= hi, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
               "option %s: %s is out of range [%s, %s]", name, item.c_str(), number_text(lo).c_str(),
               number_text(hi).c_str());
    out.push_back(x);
  }
  PetscCheck(!out.empty(), PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "option %s: empty list", name);
  *values = out;
  PetscFunctionReturn(0);
}

PetscErrorCode get_string_list(const char *name, std::vector<std::string> *values) {
  std::string raw;
  bool set;
  PetscFunctionBeginUser;
  PetscCall(get_raw(name, &raw, &set));
  if (!set) PetscFunctionReturn(0);
  *values = split(raw);
  PetscCheck(!values->empty(), PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "option %s: empty list", name);
  PetscFunctionReturn(0);
}

PetscErrorCode get_choice(const char *name, const std::vector<std::string> &choices, std::string *value) {
  std::string raw;
  bool set;
  PetscFunctionBeginUser;
  PetscCall(get_raw(name, &raw, &set));
  if (!set) PetscFunctionReturn(0);
  std::string all;
  for (const auto &c : choices) {
    if (c == raw) {
      *value = raw;
      PetscFunctionReturn(0);
    }
    all += (all.empty() ? "" : ", ") + c;
  }
  SETERRQ(PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "option %s: '%s' is not one of %s", name, raw.c_str(), all.c_str());
}

} // namespace sdeu::opt
