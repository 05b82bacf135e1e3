#pragma once
/// Which RTPS participant slot (participant id) a participant with Fast DDS's shared-memory
/// transport takes, so that a process restarted after SIGKILL does not take its predecessor's.
///
/// Why (RELIABILITY.md finding 8): Fast DDS 2.9.1 names a participant's shared-memory port by its
/// user unicast port, i.e. by its slot, and by itself gives a restarted process the first slot
/// whose UDP ports are free: its dead predecessor's. The newcomer finds the port a zombie, removes
/// it and makes a new one of the same name, while its peers still hold the old one mapped and
/// keep writing there: the restarted process receives nothing from them over shared memory (seen
/// for a restarted twin, and for a robot process restarted at once, in fault_restart_loop_test).
/// Peers forget a dead participant, and the port they wrote to, after its participant lease.
///
/// So each swarmtwin participant with shared memory holds a lease on its slot: a file
/// `swarmtwin_slot_d<domain>_<slot>` in the shared-memory folder, locked (flock) while its process
/// lives, its modification time renewed every second by one thread of the process and set to the
/// epoch when the participant is deleted cleanly (its peers are told, and drop its port). A slot
/// is free when no process holds its lock, its holder exited cleanly or was last renewed longer
/// than `quarantine` ago (the participant lease plus a margin), and its UDP ports bind on
/// 127.0.0.1 (no other DDS process, e.g. a twin on UDP only, has it). Locking before the
/// participant exists makes two processes starting at once take different slots.
///
/// Threading: Acquire and the destructor may be called from any thread.

#include <chrono>
#include <optional>
#include <string>

namespace swarmtwin::dds {

/// The RTPS port mapping a slot's ports come from (Fast DDS's PortParameters).
struct SlotPorts {
  int port_base{7400};
  int domain_gain{250};
  int participant_gain{2};
  int metatraffic_unicast_offset{10};  // d1
  int user_unicast_offset{11};         // d3

  int Metatraffic(int domain_id, int slot) const {
    return port_base + domain_gain * domain_id + metatraffic_unicast_offset + participant_gain * slot;
  }
  int User(int domain_id, int slot) const {
    return port_base + domain_gain * domain_id + user_unicast_offset + participant_gain * slot;
  }
};

class SlotLease {
 public:
  /// The lowest free slot in [0, slots), leased until this object is destroyed; nullopt when
  /// every slot is held, quarantined or bound (the caller then lets Fast DDS choose).
  /// `folder`: the shared-memory folder Fast DDS uses (/dev/shm).
  static std::optional<SlotLease> Acquire(int domain_id, int slots, std::chrono::seconds quarantine,
                                          const SlotPorts& ports, const std::string& folder = "/dev/shm");

  SlotLease(SlotLease&& other) noexcept;
  SlotLease& operator=(SlotLease&& other) noexcept;
  SlotLease(const SlotLease&) = delete;
  SlotLease& operator=(const SlotLease&) = delete;
  /// Releases the slot: a clean exit, free at once. (A killed process keeps its last renewal,
  /// so its slot stays quarantined.)
  ~SlotLease();

  int slot() const { return slot_; }

 private:
  SlotLease(int fd, int slot) : fd_(fd), slot_(slot) {}
  int fd_{-1};
  int slot_{-1};
};

}  // namespace swarmtwin::dds
