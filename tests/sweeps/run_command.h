// Runs a program (fork + execv) for the cluster tests, capturing its stdout and stderr together.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace aerosens::testing {

struct CommandResult {
  int exit_code = -1;  // 128 + signal when killed by one
  std::string output;
};

inline CommandResult RunCommand(const std::vector<std::string>& argv, const std::string& log) {
  CommandResult result;
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    std::FILE* out = std::freopen(log.c_str(), "w", stdout);
    if (out == nullptr || ::dup2(::fileno(stdout), STDERR_FILENO) < 0) ::_exit(126);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  result.output = ss.str();
  return result;
}

// mpirun with the flags a CI container needs: run as root when root, more ranks than cores, no
// single-copy shared memory (ptrace is often forbidden in containers). In a sanitizer build
// (AEROSENS_SANITIZE) LeakSanitizer is off in the ranks: Open MPI 4.1 leaves its own allocations
// (its MCA components, ompi_op_base_op_select, opal_argv) at MPI_Finalize.
inline std::vector<std::string> MpirunPrefix(const std::string& mpirun, int ranks) {
  std::vector<std::string> argv = {mpirun};
  if (::geteuid() == 0) argv.push_back("--allow-run-as-root");
#ifdef AEROSENS_SANITIZED_BUILD
  for (const char* a : {"-x", "ASAN_OPTIONS=detect_leaks=0"}) argv.push_back(a);
#endif
  for (const char* a :
       {"--oversubscribe", "--mca", "btl_vader_single_copy_mechanism", "none", "-n"})
    argv.push_back(a);
  argv.push_back(std::to_string(ranks));
  return argv;
}

}  // namespace aerosens::testing
