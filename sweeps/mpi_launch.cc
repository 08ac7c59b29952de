#include "sweeps/mpi_launch.h"

#include <cstdlib>

#include "core/common/csv.h"

namespace aerosens::sweeps {

int MpiLaunchSize() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"}) {
    if (const char* v = std::getenv(name)) {
      const auto n = ParseInt64(v);
      return n && *n > 0 ? static_cast<int>(*n) : 1;
    }
  }
  if (std::getenv("PMIX_RANK") || std::getenv("PMI_RANK")) return 1;
  return 0;
}

int SlurmStepTasks() {
  const char* v = std::getenv("SLURM_STEP_NUM_TASKS");
  if (v == nullptr) return 0;
  const auto n = ParseInt64(v);
  return n && *n > 0 ? static_cast<int>(*n) : 0;
}

}  // namespace aerosens::sweeps
