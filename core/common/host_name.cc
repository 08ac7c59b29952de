#include "core/common/host_name.h"

#include <unistd.h>

namespace aerosens {

std::string HostName() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof(buf) - 1) != 0) return "unknown";
  return buf;
}

}  // namespace aerosens
