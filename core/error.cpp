#include "core/error.h"

namespace condor::detail {

void check_failed(const char* file, int line, const char* expr, const std::string& msg) {
  std::ostringstream os;
  os << "internal error: " << file << ":" << line << ": check '" << expr << "' failed";
  if (!msg.empty()) os << ": " << msg;
  throw InternalError(os.str());
}

}  // namespace condor::detail
