#pragma once
// Starts a program without a shell and waits for it (gnuplot, for the figures).
#include <filesystem>
#include <string>
#include <vector>

namespace visforce {

/// Runs `program` (looked up in PATH) with `args` in the folder `cwd` and waits for it; returns its
/// exit status (128 + signal if it was killed). Its standard output goes into `*output` when given
/// (else to this process's). Throws std::runtime_error if it cannot be started.
int run_child_process(const std::string& program, const std::vector<std::string>& args,
                      const std::filesystem::path& cwd, std::string* output = nullptr);

}  // namespace visforce
