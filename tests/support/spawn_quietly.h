#pragma once
// A program started in a child process with its output thrown away, for tests that kill a run.

#include <fcntl.h>
#include <unistd.h>

#include <string>
#include <vector>

namespace tumbler::test {

/// Starts `program` with `arguments`, stdout and stderr to /dev/null; returns the child's pid (or
/// -1 when no child could be made; a program that cannot start exits with 127).
inline pid_t spawn_quietly(const std::string& program, const std::vector<std::string>& arguments) {
  std::vector<char*> argv{const_cast<char*>(program.c_str())};
  for (const std::string& a : arguments)
    argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    execv(program.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

}  // namespace tumbler::test
