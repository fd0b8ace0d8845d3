#include "recording_cache.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

namespace pointwise_lio::regression {
namespace fs = std::filesystem;

std::uint64_t fnv1a(const std::string& bytes, std::uint64_t hash) {
  for (const char c : bytes) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ull;
  }
  return hash;
}

namespace {

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string tail(const std::string& path, std::size_t bytes) {
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return text.size() > bytes ? "..." + text.substr(text.size() - bytes) : text;
}

std::string hex(std::uint64_t value) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(value));
  return buffer;
}

/// Removes <root>/<prefix>* folders other than `keep` (recordings of an older simulator).
void removeStale(const std::string& root, const std::string& prefix, const std::string& keep) {
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(root, error)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) == 0 && name != keep) fs::remove_all(entry.path(), error);
  }
}

}  // namespace

int runProgram(const std::vector<std::string>& argv, const std::string& log_path) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      close(fd);
    }
    execv(args[0], args.data());
    std::perror(args[0]);
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

RecordingCache::RecordingCache(std::string root, std::string simulate,
                               std::vector<std::string> version_files)
    : root_(std::move(root)), simulate_(std::move(simulate)) {
  version_hash_ = fnv1a("pointwise_lio bag cache v1");
  for (const std::string& file : version_files) version_hash_ = fnv1a(readAll(file), version_hash_);
}

RecordingCache RecordingCache::forThisBuild() {
  const char* env = std::getenv("PWLIO_BAG_CACHE");
  const std::string root = env && *env ? env : PWLIO_BAG_CACHE_DIR;
  return RecordingCache(root, PWLIO_SIMULATE_BIN,
                        {PWLIO_SIMULATE_BIN, PWLIO_SIM_LIBRARY, PWLIO_SIM_ROS_LIBRARY});
}

std::string RecordingCache::key(const SimulatedCase& c, int seed) const {
  std::string options;
  for (const std::string& word : c.simulate) options += word + " ";
  options += "--seed " + std::to_string(seed);
  return hex(fnv1a(options, version_hash_));
}

std::string RecordingCache::recording(const SimulatedCase& c, int seed) const {
  const std::string prefix = c.name + "_s" + std::to_string(seed) + "_";
  const std::string name = prefix + key(c, seed);
  const fs::path dir = fs::path(root_) / name;
  if (fs::exists(dir / "complete")) return dir.string();
  fs::create_directories(root_);
  removeStale(root_, prefix, name);
  const fs::path partial = fs::path(root_) / (name + ".partial." + std::to_string(::getpid()));
  fs::remove_all(partial);
  fs::create_directories(partial);
  std::vector<std::string> argv = {simulate_};
  argv.insert(argv.end(), c.simulate.begin(), c.simulate.end());
  argv.insert(argv.end(), {"--seed", std::to_string(seed), "--output", partial.string()});
  const std::string log = (partial / "simulate.log").string();
  const int status = runProgram(argv, log);
  if (status != 0) {
    const std::string message = tail(log, 1500);
    fs::remove_all(partial);
    throw std::runtime_error("simulate failed (exit " + std::to_string(status) + ") for case " +
                             c.name + " seed " + std::to_string(seed) + ":\n" + message);
  }
  std::string command;
  for (const std::string& a : argv) command += (command.empty() ? "" : " ") + a;
  std::ofstream(partial / "complete") << command << "\n";
  std::error_code error;
  fs::rename(partial, dir, error);  // another process may have finished it first
  if (error) fs::remove_all(partial);
  return dir.string();
}

bool RecordingCache::simulateHas(const std::string& option) const {
  const std::string log = root_ + "/simulate_help." + std::to_string(::getpid()) + ".txt";
  fs::create_directories(root_);
  runProgram({simulate_, "--help"}, log);
  const std::string help = readAll(log);
  fs::remove(log);
  return help.find(option) != std::string::npos;
}

}  // namespace pointwise_lio::regression
