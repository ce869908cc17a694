#include "postgres_server.hpp"

#include <fcntl.h>
#include <grp.h>
#include <pwd.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

namespace mpseq::testing {
namespace {

namespace fs = std::filesystem;

// The newest installed server's binaries (Debian: /usr/lib/postgresql/<major>/bin).
std::string find_bin() {
  std::string best;
  int best_major = 0;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator("/usr/lib/postgresql", ec)) {
    const int major = std::atoi(entry.path().filename().c_str());
    const auto bin = entry.path() / "bin";
    if (major > best_major && fs::exists(bin / "initdb") && fs::exists(bin / "postgres")) {
      best_major = major;
      best = bin.string();
    }
  }
  return best;
}

// Whom the server runs as: this user, or when that is root an unprivileged one from the system.
struct RunAs {
  bool switch_user = false;
  uid_t uid = 0;
  gid_t gid = 0;
};

RunAs run_as() {
  RunAs r;
  if (geteuid() != 0) return r;
  for (const char* name : {"postgres", "nobody"})
    if (const passwd* pw = getpwnam(name)) {
      r.switch_user = true;
      r.uid = pw->pw_uid;
      r.gid = pw->pw_gid;
      return r;
    }
  return r;
}

void give_to(const std::string& path, const RunAs& as) {
  if (as.switch_user && chown(path.c_str(), as.uid, as.gid) != 0) std::perror(path.c_str());
}

// Starts argv with stdout and stderr appended to `log`, as `as`; the child's pid.
pid_t spawn(const std::vector<std::string>& argv, const std::string& log, const RunAs& as) {
  const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  const pid_t pid = fork();
  if (pid == 0) {
    if (out >= 0) {
      dup2(out, 1);
      dup2(out, 2);
    }
    if (as.switch_user && (setgroups(0, nullptr) != 0 || setgid(as.gid) != 0 || setuid(as.uid) != 0))
      _exit(126);
    // A test killed by its timeout takes its server along (set after setuid, which clears it).
    prctl(PR_SET_PDEATHSIG, SIGINT);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  if (out >= 0) ::close(out);
  return pid;
}

int run(const std::vector<std::string>& argv, const std::string& log, const RunAs& as) {
  const pid_t pid = spawn(argv, log, as);
  int status = 0;
  if (pid < 0 || waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// initdb once per machine and server version; parallel test processes wait for the first.
std::string template_data(const std::string& bin, const RunAs& as, std::string& error) {
  const auto tmp = fs::temp_directory_path();
  const auto version = fs::path(bin).parent_path().filename().string();
  const auto dir = tmp / ("mpseq-pg-template-" + version + "-" + std::to_string(geteuid()));
  const auto data = dir / "data";
  const auto lock_path = tmp / ("mpseq-pg-template-" + version + ".lock");
  const int lock = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (lock < 0 || flock(lock, LOCK_EX) != 0) {
    error = "cannot lock " + lock_path.string();
    return "";
  }
  if (!fs::exists(data / "PG_VERSION")) {
    std::error_code ec;
    const auto building = tmp / ("mpseq-pg-template-" + version + ".building");
    fs::remove_all(building, ec);
    fs::create_directories(building, ec);
    give_to(building.string(), as);
    const auto log = (building / "initdb.log").string();
    const int rc = run({bin + "/initdb", "-D", (building / "data").string(), "-A", "trust", "-U", "mpseq",
                        "-E", "UTF8", "--locale=C", "-N"},
                       log, as);
    if (rc != 0) {
      error = "initdb failed (" + std::to_string(rc) + "): " + read_file(log);
      ::close(lock);
      return "";
    }
    fs::remove_all(dir, ec);
    fs::rename(building, dir, ec);
  }
  ::close(lock);
  return data.string();
}

}  // namespace

std::unique_ptr<PostgresServer> PostgresServer::start_new(std::string& error) {
  const auto bin = find_bin();
  if (bin.empty()) {
    error = "PostgreSQL is not installed (no /usr/lib/postgresql/*/bin/postgres): run scripts/setup.sh";
    return nullptr;
  }
  const RunAs as = run_as();
  const auto data = template_data(bin, as, error);
  if (data.empty()) return nullptr;
  std::string pattern = (fs::temp_directory_path() / "mpseq-pg-XXXXXX").string();
  if (!mkdtemp(pattern.data())) {
    error = "mkdtemp failed";
    return nullptr;
  }
  std::unique_ptr<PostgresServer> server(new PostgresServer());
  server->dir_ = pattern;
  server->bin_ = bin;
  give_to(server->dir_, as);
  if (run({"/bin/cp", "-a", data, server->dir_ + "/data"}, server->dir_ + "/log", RunAs{}) != 0) {
    error = "cannot copy the template data directory: " + server->log();
    return nullptr;
  }
  if (!server->start()) {
    error = "PostgreSQL did not start: " + server->log();
    return nullptr;
  }
  return server;
}

PostgresServer::~PostgresServer() {
  stop();
  std::error_code ec;
  if (!dir_.empty()) fs::remove_all(dir_, ec);
}

bool PostgresServer::start() {
  if (pid_ > 0) return true;
  const auto log_path = dir_ + "/log";
  const auto ready_before = count_of(read_file(log_path), "ready to accept connections");
  // Durability off: a test database is thrown away, and fsync would only make the tests slow.
  pid_ = spawn({bin_ + "/postgres", "-D", dir_ + "/data", "-k", dir_, "-c", "listen_addresses=", "-c",
                "fsync=off", "-c", "synchronous_commit=off", "-c", "full_page_writes=off", "-c",
                "max_connections=200", "-c", "shared_buffers=16MB"},
               log_path, run_as());
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < give_up) {
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      return false;
    }
    if (count_of(read_file(log_path), "ready to accept connections") > ready_before) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  stop();
  return false;
}

bool PostgresServer::stop() {
  if (pid_ <= 0) return true;
  kill(pid_, SIGINT);  // fast shutdown: sessions are ended, as in an outage
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(15);
  int status = 0;
  while (waitpid(pid_, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > give_up) {
      kill(pid_, SIGKILL);
      waitpid(pid_, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  pid_ = -1;
  return true;
}

std::string PostgresServer::uri(const std::string& database) const {
  return "postgresql://mpseq@/" + database + "?host=" + dir_;
}

std::string PostgresServer::create_database() {
  const std::string name = "test_" + std::to_string(++databases_);
  query("postgres", "CREATE DATABASE " + name);
  return name;
}

std::string PostgresServer::query(const std::string& database, const std::string& sql) const {
  const auto out = dir_ + "/psql-" + std::to_string(getpid()) + ".out";
  std::error_code ec;
  fs::remove(out, ec);
  const auto psql = fs::exists(bin_ + "/psql") ? bin_ + "/psql" : std::string("/usr/bin/psql");
  run({psql, "-X", "-q", "-At", "-h", dir_, "-U", "mpseq", "-d", database, "-c", sql}, out, RunAs{});
  auto text = read_file(out);
  while (!text.empty() && text.back() == '\n') text.pop_back();
  return text;
}

std::string PostgresServer::log() const {
  return read_file(dir_ + "/log");
}

}  // namespace mpseq::testing
