// A rename into place never replaces what is not a regular file: AtomicFileSink and
// atomic_write refuse a FIFO, a folder, a socket, a device node and links to them before
// writing anything, leave the destination exactly as it was (same kind, same inode) and no
// temporary behind. Works as root and unprivileged: FIFOs, sockets and links need no
// privilege; a device node is made only where mknod is allowed (root), else that case is
// left to the link to /dev/null, which exercises the same refusal without touching /dev.
#include <fcntl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/un.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "hal/storage/atomic_file.hpp"
#include "hal/storage/destination.hpp"
#include "hal/storage/file_ops.hpp"
#include "hal/storage/write_file.hpp"
#include "test/storage/storage_scratch.hpp"

namespace fs = std::filesystem;

namespace {

struct Identity {
  mode_t mode = 0;  // lstat: the entry itself (a link stays a link)
  ino_t ino = 0;
  dev_t rdev = 0;
};

Identity identity(const std::string& path) {
  struct stat st {};
  REQUIRE(::lstat(path.c_str(), &st) == 0);
  return {st.st_mode, st.st_ino, st.st_rdev};
}

std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    out.push_back(e.path().filename().string());
  }
  return out;
}

// A unix socket bound at `path` (the descriptor is kept open by the caller).
int bound_unix_socket(const std::string& path) {
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  REQUIRE(fd >= 0);
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  REQUIRE(path.size() < sizeof a.sun_path);
  std::memcpy(a.sun_path, path.c_str(), path.size());
  REQUIRE(::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0);
  return fd;
}

struct NonRegular {
  std::string name;
  std::string path;
  std::string kind;  // what non_regular_destination() must say
};

// Every kind of non-regular destination this user can make in `dir`.
std::vector<NonRegular> make_non_regular(const fs::path& dir, std::vector<int>& fds) {
  std::vector<NonRegular> v;
  const auto at = [&](const char* n) { return (dir / n).string(); };
  REQUIRE(::mkfifo(at("fifo").c_str(), 0600) == 0);
  v.push_back({"fifo", at("fifo"), "a FIFO"});
  fs::create_directory(at("folder"));
  v.push_back({"folder", at("folder"), "a directory"});
  fs::create_symlink("/dev/null", at("link-to-null"));
  v.push_back({"link to /dev/null", at("link-to-null"), "a character device"});
  fs::create_symlink(at("fifo"), at("link-to-fifo"));
  v.push_back({"link to a FIFO", at("link-to-fifo"), "a FIFO"});
  fs::create_symlink(at("folder"), at("link-to-folder"));
  v.push_back({"link to a folder", at("link-to-folder"), "a directory"});
  fs::create_symlink(at("loop"), at("loop"));
  v.push_back({"link loop", at("loop"), "a symbolic link loop"});
  fds.push_back(bound_unix_socket(at("sock")));
  v.push_back({"socket", at("sock"), "a socket"});
  // A device node of our own (the null device's numbers), where mknod is allowed.
  if (::mknod(at("null-node").c_str(), S_IFCHR | 0600, makedev(1, 3)) == 0) {
    v.push_back({"character device", at("null-node"), "a character device"});
  }
  return v;
}

const std::string kPayload = "new contents";

}  // namespace

TEST_CASE("a save refuses every destination that is not a regular file, untouched", "[storage]") {
  terrastat::test::Scratch dir("dest");
  std::vector<int> fds;
  const auto cases = make_non_regular(dir.path(), fds);
  const std::vector<std::string> before = names_in(dir.path());
  for (const NonRegular& c : cases) {
    INFO(c.name);
    const char* kind = terrastat::hal::non_regular_destination(c.path.c_str());
    REQUIRE(kind != nullptr);
    CHECK(std::string(kind) == c.kind);
    const Identity was = identity(c.path);
    {
      terrastat::hal::AtomicFileSink sink(c.path);
      CHECK_FALSE(sink.is_open());
      CHECK(sink.error() ==
            c.path + " exists and is " + c.kind + ", not a regular file: refused to replace it");
      CHECK_FALSE(sink.write(std::as_bytes(std::span(kPayload.data(), kPayload.size()))));
      CHECK_FALSE(sink.commit());
    }
    const char* call = nullptr;
    CHECK(terrastat::hal::atomic_write(terrastat::hal::posix_file_ops(), c.path.c_str(),
                                       kPayload.data(), kPayload.size(), -1, call) == EEXIST);
    CHECK(std::string(call) == "refused to replace a non-regular file");
    const Identity now = identity(c.path);
    CHECK(now.mode == was.mode);
    CHECK(now.ino == was.ino);
    CHECK(now.rdev == was.rdev);
    CHECK(names_in(dir.path()).size() == before.size());  // no temporary left
  }
  // /dev/null itself was reached only through the link, and is still the null device.
  struct stat null_st {};
  REQUIRE(::stat("/dev/null", &null_st) == 0);
  CHECK(S_ISCHR(null_st.st_mode));
  for (const int fd : fds) {
    ::close(fd);
  }
}

TEST_CASE("a FIFO that appears before the commit is not replaced either", "[storage]") {
  terrastat::test::Scratch dir("dest-race");
  const std::string path = (dir.path() / "out.bin").string();
  terrastat::hal::AtomicFileSink sink(path);
  REQUIRE(sink.is_open());
  REQUIRE(sink.write(std::as_bytes(std::span(kPayload.data(), kPayload.size()))));
  REQUIRE(::mkfifo(path.c_str(), 0600) == 0);  // between the open and the rename
  CHECK_FALSE(sink.commit());
  CHECK(sink.error().find("is a FIFO, not a regular file") != std::string::npos);
  CHECK(S_ISFIFO(identity(path).mode));
  CHECK(names_in(dir.path()) == std::vector<std::string>{"out.bin"});  // temporary removed
}

TEST_CASE("regular destinations and links to them are still replaced (control)", "[storage]") {
  terrastat::test::Scratch dir("dest-ok");
  const std::string file = (dir.path() / "file").string();
  const std::string target = (dir.path() / "target").string();
  const std::string link = (dir.path() / "link").string();
  std::ofstream(file) << "old";
  std::ofstream(target) << "old";
  fs::create_symlink(target, link);
  CHECK(terrastat::hal::non_regular_destination(file.c_str()) == nullptr);
  CHECK(terrastat::hal::non_regular_destination(link.c_str()) == nullptr);
  CHECK(terrastat::hal::non_regular_destination((dir.path() / "absent").c_str()) == nullptr);
  for (const std::string& p : {file, link, (dir.path() / "absent").string()}) {
    INFO(p);
    terrastat::hal::AtomicFileSink sink(p);
    REQUIRE(sink.is_open());
    REQUIRE(sink.write(std::as_bytes(std::span(kPayload.data(), kPayload.size()))));
    REQUIRE(sink.commit());
    std::ifstream in(p);
    const std::string got((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    CHECK(got == kPayload);
  }
  // The link itself was replaced by the new file; its target kept the old bytes.
  CHECK(S_ISREG(identity(link).mode));
  std::ifstream t(target);
  CHECK(std::string((std::istreambuf_iterator<char>(t)), std::istreambuf_iterator<char>()) ==
        "old");
  const char* call = nullptr;
  CHECK(terrastat::hal::atomic_write(terrastat::hal::posix_file_ops(), file.c_str(), "x", 1, -1,
                                     call) == 0);
  // What the refusal prevents: a bare rename(2) does replace a FIFO with a regular file, so
  // the first test would fail on a writer without the check.
  const std::string fifo = (dir.path() / "fifo").string();
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  REQUIRE(std::rename(file.c_str(), fifo.c_str()) == 0);
  CHECK(S_ISREG(identity(fifo).mode));
}

// Whatever sits at the temporary's own name ("<path>.tmp.<pid>") is never opened: a FIFO
// there used to block the open (O_WRONLY on a FIFO without a reader waits for one), a link
// there must not be written through. The exclusive create refuses the existing entry; it is
// unlinked (the name carries this process's PID, so no live writer owns it) and the create
// retried. Negative control: the same FIFO opened the old way, without O_EXCL, does block
// (shown with O_NONBLOCK, which turns the wait into ENXIO).
TEST_CASE("an entry planted at the temporary's name neither blocks nor is written through",
          "[storage]") {
  terrastat::test::Scratch dir("dest-tmpname");
  const std::string path = (dir.path() / "out.bin").string();
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  const std::string victim = (dir.path() / "victim").string();
  std::ofstream(victim) << "keep";

  REQUIRE(::mkfifo(tmp.c_str(), 0600) == 0);
  errno = 0;
  CHECK(::open(tmp.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC) < 0);
  CHECK(errno == ENXIO);  // control: a writer without O_EXCL would wait for a reader here

  const auto plant = [&](const std::string& kind) {
    if (kind == "fifo") {
      REQUIRE(::mkfifo(tmp.c_str(), 0600) == 0);
    } else if (kind == "link") {
      fs::create_symlink(victim, tmp);
    } else {
      std::ofstream(tmp) << "left by a killed run";
    }
  };
  for (const char* kind : {"fifo", "link", "stale file"}) {
    INFO(kind);
    ::unlink(tmp.c_str());
    plant(kind);
    {
      terrastat::hal::AtomicFileSink sink(path);
      REQUIRE(sink.is_open());
      REQUIRE(sink.write(std::as_bytes(std::span(kPayload.data(), kPayload.size()))));
      REQUIRE(sink.commit());
    }
    std::ifstream in(path);
    const std::string got((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    CHECK(got == kPayload);
    std::ifstream v(victim);
    const std::string kept((std::istreambuf_iterator<char>(v)), std::istreambuf_iterator<char>());
    CHECK(kept == "keep");
    CHECK_FALSE(fs::exists(fs::symlink_status(tmp)));

    // atomic_write takes the same path through open_temporary.
    plant(kind);
    const char* call = nullptr;
    CHECK(terrastat::hal::atomic_write(terrastat::hal::posix_file_ops(), path.c_str(),
                                       kPayload.data(), kPayload.size(), -1, call) == 0);
    CHECK_FALSE(fs::exists(fs::symlink_status(tmp)));
  }
  // A folder at the temporary's name cannot be unlinked: a clear failure, the folder stays.
  fs::create_directory(tmp);
  terrastat::hal::AtomicFileSink sink(path);
  CHECK_FALSE(sink.is_open());
  CHECK(sink.error().find("cannot create temporary file") != std::string::npos);
  CHECK(fs::is_directory(tmp));
}

// write_file_atomic, the tools' whole-file writer over atomic_write: writes, replaces a
// regular file whole, names the kind it refuses, and fails cleanly for a missing folder.
TEST_CASE("write_file_atomic writes whole files and refuses what is not one", "[storage]") {
  terrastat::test::Scratch dir("write-file");
  const std::string path = (dir.path() / "report.md").string();
  const std::span bytes(reinterpret_cast<const std::uint8_t*>(kPayload.data()), kPayload.size());
  std::ofstream(path) << "old contents, longer than the payload that replaces them";
  CHECK(terrastat::hal::write_file_atomic(path, bytes).empty());
  std::ifstream in(path);
  const std::string got((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(got == kPayload);
  CHECK(names_in(dir.path()) == std::vector<std::string>{"report.md"});

  const std::string fifo = (dir.path() / "pipe").string();
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  CHECK(terrastat::hal::write_file_atomic(fifo, bytes) ==
        fifo + " exists and is a FIFO, not a regular file: refused to replace it");
  CHECK(S_ISFIFO(identity(fifo).mode));

  const std::string nowhere = (dir.path() / "absent" / "x.png").string();
  const std::string e = terrastat::hal::write_file_atomic(nowhere, bytes);
  CHECK(e.find("its folder") != std::string::npos);
  CHECK_FALSE(fs::exists(dir.path() / "absent"));
}
