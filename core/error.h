#pragma once
// Two tiers of errors (OpenVDB Exceptions.h, pbrt-v4 util/check.h):
//  - condor::InvalidInput and friends: bad user input, thrown at library boundaries with a message
//    that names the parameter, file or field and the offending value; the CLI prints it as one line
//    and exits with code 2.
//  - CONDOR_CHECK: an internal invariant; failure is a bug (exit code 1), reported with operands.

#include <sstream>
#include <stdexcept>
#include <string>

namespace condor {

/// Bad input from the user: a parameter, a file, a field. Exit code 2.
class InvalidInput : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The user asked to stop (progress interface); work so far is kept where the caller can.
class Cancelled : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A broken internal invariant: a bug in condor. Exit code 1.
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

namespace detail {
[[noreturn]] void check_failed(const char* file, int line, const char* expr,
                               const std::string& msg);
}

}  // namespace condor

#define CONDOR_CHECK(cond)                                                      \
  do {                                                                          \
    if (!(cond)) ::condor::detail::check_failed(__FILE__, __LINE__, #cond, ""); \
  } while (false)

#define CONDOR_CHECK_MSG(cond, stream_expr)                                              \
  do {                                                                                   \
    if (!(cond)) {                                                                       \
      std::ostringstream condor_check_os_;                                               \
      condor_check_os_ << stream_expr;                                                   \
      ::condor::detail::check_failed(__FILE__, __LINE__, #cond, condor_check_os_.str()); \
    }                                                                                    \
  } while (false)

#ifdef NDEBUG
#define CONDOR_DCHECK(cond) \
  do {                      \
  } while (false)
#else
#define CONDOR_DCHECK(cond) CONDOR_CHECK(cond)
#endif
