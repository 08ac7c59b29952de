// The name of the machine this process runs on, recorded with sweep results and by the MPI ranks.
#pragma once

#include <string>

namespace aerosens {

// gethostname(), or "unknown" when it fails.
std::string HostName();

}  // namespace aerosens
