#include "trainer/runtime/launch_defaults/omp_defaults.h"

#include <unistd.h>

#include <cstdlib>

namespace mg {

namespace {

constexpr const char* kPolicy = "OMP_WAIT_POLICY";
constexpr const char* kDefaulted = "MG_OMP_WAIT_POLICY_DEFAULTED";

// The OMP_WAIT_POLICY value `work` gets, or nullptr for none.
const char* default_policy(OmpWork work) { return work == OmpWork::with_openblas ? "PASSIVE" : nullptr; }

// A policy in the environment that is not this project's default.
bool omp_policy_chosen_by_user() {
  const char* defaulted = std::getenv(kDefaulted);
  return std::getenv(kPolicy) && !(defaulted && std::string(defaulted) == "1");
}

}  // namespace

OmpWork omp_work_of(const std::string& verb) {
  return verb == "vqvae-train" ? OmpWork::mostly_openmp : OmpWork::with_openblas;
}

bool omp_defaults_differ(OmpWork work) {
  if (omp_policy_chosen_by_user()) return false;
  const char* now = std::getenv(kPolicy);
  const char* wanted = default_policy(work);
  return !now || !wanted ? now != wanted : std::string(now) != wanted;
}

bool set_omp_defaults(OmpWork work) {
  if (omp_policy_chosen_by_user()) return false;
  const bool differ = omp_defaults_differ(work);
  if (const char* wanted = default_policy(work)) setenv(kPolicy, wanted, 1);
  else unsetenv(kPolicy);
  setenv(kDefaulted, "1", 1);
  return differ;
}

void reexec_with_omp_defaults(char** argv, OmpWork work) {
  if (set_omp_defaults(work)) execv("/proc/self/exe", argv);
}

}  // namespace mg
