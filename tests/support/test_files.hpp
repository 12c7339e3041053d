#pragma once
// Helpers shared by the tests that read files or run the `hotbed` binary.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace hotbed::test {

// The whole file, bytes as they are ("" if it cannot be opened).
inline std::string read_file(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

struct CommandResult {
    int status;          // exit status; 128 + N when killed by signal N
    std::string output;  // stdout and stderr together
};

// Runs a shell command line and collects its output.
inline CommandResult run_command(const std::string& command) {
    FILE* pipe = popen((command + " 2>&1").c_str(), "r");
    if (pipe == nullptr) return {127, "popen failed"};
    std::string out;
    char buf[4096];
    while (std::size_t n = std::fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
    const int raw = pclose(pipe);
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + (WIFSIGNALED(raw) ? WTERMSIG(raw) : 0), out};
}

// Runs the built `hotbed` with the arguments, one OpenMP thread (ctest runs tests side by side).
inline CommandResult run_hotbed(const std::string& args) {
    return run_command("OMP_NUM_THREADS=1 " + std::string(HOTBED_BINARY) + " " + args);
}

}  // namespace hotbed::test
