#include "services/dds/participant_slot.hpp"

#include <arpa/inet.h>
#include <cerrno>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/file.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <mutex>
#include <set>
#include <thread>

namespace swarmtwin::dds {

namespace {
// Renews every lease of this process once a second. Never destroyed: a participant may outlive
// static destruction, and the thread ends with the process, whose death ends the leases' locks.
class Renewer {
 public:
  static Renewer& Get() {
    static Renewer* renewer = new Renewer;
    return *renewer;
  }
  void Add(int fd) {
    std::lock_guard lock(mutex_);
    fds_.insert(fd);
    if (!started_) {
      started_ = true;
      std::thread([this] { Run(); }).detach();
    }
  }
  void Remove(int fd) {
    std::lock_guard lock(mutex_);
    fds_.erase(fd);
  }

 private:
  void Run() {
    while (true) {
      std::this_thread::sleep_for(std::chrono::seconds(1));
      std::lock_guard lock(mutex_);
      for (const int fd : fds_) ::futimens(fd, nullptr);
    }
  }
  std::mutex mutex_;
  std::set<int> fds_;
  bool started_{false};
};

bool UdpPortFree(int port) {
  const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (s < 0) return false;
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool free = ::bind(s, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0;
  ::close(s);
  return free;
}
}  // namespace

std::optional<SlotLease> SlotLease::Acquire(int domain_id, int slots, std::chrono::seconds quarantine,
                                            const SlotPorts& ports, const std::string& folder) {
  for (int slot = 0; slot < slots; ++slot) {
    const std::string path = folder + "/swarmtwin_slot_d" + std::to_string(domain_id) + "_" + std::to_string(slot);
    // A file this call creates is a slot never leased; an existing one tells how its last holder
    // ended: its lock is held while it lives, and its time is the epoch after a clean exit (its
    // peers were told and dropped its port) or its last renewal after a crash.
    int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    bool free = fd >= 0;
    if (fd < 0) {
      if (errno != EEXIST) return std::nullopt;  // no shared-memory folder to lease in: Fast DDS chooses
      fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
      if (fd < 0) continue;
      struct stat last {};
      free = ::fstat(fd, &last) == 0 &&
             (last.st_mtim.tv_sec == 0 ||
              std::chrono::system_clock::now() - std::chrono::system_clock::time_point(
                                                     std::chrono::seconds(last.st_mtim.tv_sec)) >= quarantine);
    }
    free = free && ::flock(fd, LOCK_EX | LOCK_NB) == 0 && UdpPortFree(ports.Metatraffic(domain_id, slot)) &&
           UdpPortFree(ports.User(domain_id, slot));
    if (!free) {
      ::close(fd);  // also releases the lock, if this call took it
      continue;
    }
    ::futimens(fd, nullptr);
    Renewer::Get().Add(fd);
    return SlotLease(fd, slot);
  }
  return std::nullopt;
}

SlotLease::SlotLease(SlotLease&& other) noexcept : fd_(other.fd_), slot_(other.slot_) { other.fd_ = -1; }

SlotLease& SlotLease::operator=(SlotLease&& other) noexcept {
  if (this != &other) {
    this->~SlotLease();
    fd_ = other.fd_;
    slot_ = other.slot_;
    other.fd_ = -1;
  }
  return *this;
}

SlotLease::~SlotLease() {
  if (fd_ < 0) return;
  Renewer::Get().Remove(fd_);
  const timespec epoch[2] = {{0, 0}, {0, 0}};  // a clean exit: free again at once
  ::futimens(fd_, epoch);
  ::close(fd_);
}

}  // namespace swarmtwin::dds
