// import_mesh_file_isolated: assimp in a child process, so that a mesh file
// that crashes assimp (tests/fuzz/known_crashes/mesh_import: SEGVs and
// overflows inside its IFC, glTF, Collada and PLY importers, which hx cannot
// fix) is an error that names the file, not the end of the scene service.
//
// The child imports with import_mesh_file and writes the result to a pipe;
// the parent reads it while the child runs (a large mesh does not fit the
// pipe), then reaps it. The child touches only the import and the pipe: no
// logging, no DDS (after fork only this thread exists in it).
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "hx/scene/scene_model.h"

namespace hx::scene {

namespace {

class Writer {
 public:
  template <class T>
  void put(const T& v) {
    const auto* p = reinterpret_cast<const char*>(&v);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  void put(const std::string& s) {
    put<uint64_t>(s.size());
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }
  template <class T>
  void put_array(const std::vector<T>& v) {
    put<uint64_t>(v.size());
    const auto* p = reinterpret_cast<const char*>(v.data());
    bytes_.insert(bytes_.end(), p, p + v.size() * sizeof(T));
  }
  const std::vector<char>& bytes() const { return bytes_; }

 private:
  std::vector<char> bytes_;
};

class Reader {
 public:
  explicit Reader(const std::vector<char>& bytes) : bytes_(bytes) {}
  template <class T>
  T get() {
    T v;
    take(&v, sizeof(T));
    return v;
  }
  std::string get_string() {
    std::string s(static_cast<std::size_t>(get<uint64_t>()), '\0');
    take(s.data(), s.size());
    return s;
  }
  template <class T>
  std::vector<T> get_array() {
    const auto n = static_cast<std::size_t>(get<uint64_t>());
    if (n > (bytes_.size() - at_) / sizeof(T)) throw std::runtime_error("truncated");
    std::vector<T> v(n);
    take(v.data(), n * sizeof(T));
    return v;
  }

 private:
  void take(void* out, std::size_t n) {
    if (n > bytes_.size() - at_) throw std::runtime_error("truncated");
    std::memcpy(out, bytes_.data() + at_, n);
    at_ += n;
  }
  const std::vector<char>& bytes_;
  std::size_t at_ = 0;
};

constexpr char kOk = 'K';
constexpr char kError = 'E';

void write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) _exit(4);
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

[[noreturn]] void child(const std::string& path, int fd) {
  Writer w;
  try {
    const ImportedFile file = import_mesh_file(path);
    w.put(kOk);
    w.put(file.path);
    w.put<uint64_t>(file.meshes.size());
    for (const ImportedMesh& m : file.meshes) {
      w.put(m.name);
      w.put_array(m.vertices);
      w.put_array(m.triangles);
    }
    for (int i = 0; i < 3; ++i) w.put(file.bounds.min()[i]);
    for (int i = 0; i < 3; ++i) w.put(file.bounds.max()[i]);
    w.put(file.import_seconds);
  } catch (const std::exception& e) {
    w = Writer();
    w.put(kError);
    w.put(std::string(e.what()));
  }
  write_all(fd, w.bytes().data(), w.bytes().size());
  _exit(0);
}

}  // namespace

ImportedFile import_mesh_file_isolated(const std::string& path, double timeout_s) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error(std::string("cannot import '") + path + "': pipe: " + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error(std::string("cannot import '") + path + "': fork: " + std::strerror(errno));
  }
  if (pid == 0) {
    ::close(fds[0]);
    child(path, fds[1]);
  }
  ::close(fds[1]);
  std::vector<char> bytes;
  char buffer[1 << 16];
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  bool timed_out = false;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(std::min<int64_t>(left.count(), 1000)));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;
    const ssize_t n = ::read(fds[0], buffer, sizeof(buffer));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // the child closed the pipe: done, or dead
    bytes.insert(bytes.end(), buffer, buffer + n);
  }
  ::close(fds[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out)
    throw std::runtime_error("importing '" + path + "' took longer than " + std::to_string(static_cast<int>(timeout_s)) +
                             " s: stopped (assimp looping on a damaged file?)");
  if (WIFSIGNALED(status))
    throw std::runtime_error("assimp crashed importing '" + path + "' (signal " + std::to_string(WTERMSIG(status)) + ", " +
                             strsignal(WTERMSIG(status)) +
                             "): the file is damaged or uses a form assimp cannot read; the import was isolated and "
                             "nothing else was affected");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || bytes.empty())
    throw std::runtime_error("importing '" + path + "' failed: the import process exited with status " +
                             std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1));
  try {
    Reader r(bytes);
    if (r.get<char>() == kError) throw std::runtime_error(r.get_string());
    ImportedFile file;
    file.path = r.get_string();
    const auto meshes = r.get<uint64_t>();
    for (uint64_t i = 0; i < meshes; ++i) {
      ImportedMesh m;
      m.name = r.get_string();
      m.vertices = r.get_array<Eigen::Vector3f>();
      m.triangles = r.get_array<Eigen::Vector3i>();
      file.meshes.push_back(std::move(m));
    }
    Eigen::Vector3d lo, hi;
    for (int i = 0; i < 3; ++i) lo[i] = r.get<double>();
    for (int i = 0; i < 3; ++i) hi[i] = r.get<double>();
    file.bounds = Eigen::AlignedBox3d(lo, hi);
    file.import_seconds = r.get<double>();
    return file;
  } catch (const std::runtime_error& e) {
    if (std::string(e.what()) == "truncated")
      throw std::runtime_error("importing '" + path + "' failed: the import process sent a truncated result");
    throw;
  }
}

}  // namespace hx::scene
