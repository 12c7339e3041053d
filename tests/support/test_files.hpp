#pragma once
// Helpers shared by the tests that read files or run the `hotbed` binary.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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

// Starts `hotbed ARGS` as a child with one OpenMP thread, stdout and stderr appended to `log`; returns its
// pid (for tests that kill it).
inline pid_t start_hotbed(const std::vector<std::string>& args, const std::filesystem::path& log) {
    std::vector<std::string> all = {HOTBED_BINARY};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) {
        const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
        if (fd >= 0) {
            ::dup2(fd, 1);
            ::dup2(fd, 2);
            ::close(fd);
        }
        ::setenv("OMP_NUM_THREADS", "1", 1);
        ::execv(argv[0], argv.data());
        ::_exit(127);
    }
    return pid;
}

}  // namespace hotbed::test
