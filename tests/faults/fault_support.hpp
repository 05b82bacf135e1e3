#pragma once
/// Helpers of the fault tests (tests/faults): processes with extra environment, the load
/// generator, nftables rules inside the test's private network namespace, /proc readings.

#include "services/dds/request_reply.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/process.hpp"

#include <nlohmann/json.hpp>

#include <sys/types.h>

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace swarmtwin::test {

inline const std::string kLoadgenExecutable = kBinaryDir + "/tests/bench/swarmtwin-loadgen";

/// argv run through /usr/bin/env with these variables set.
std::vector<std::string> WithEnv(const std::map<std::string, std::string>& env,
                                 std::vector<std::string> argv);

/// Runs swarmtwin-loadgen with `args` (and `env`) to completion and returns its JSON result.
/// @throws std::runtime_error with its output if it fails or prints no JSON within timeout.
nlohmann::json RunLoadgen(const std::vector<std::string>& args,
                          const std::map<std::string, std::string>& env,
                          std::chrono::milliseconds timeout, const std::string& log_file);

/// Runs `nft -f -` with the given script in this (the test's private) network namespace.
/// @throws std::runtime_error with nft's output if it fails.
void Nft(const std::string& script);

/// A field of /proc/PID/status in kB (VmRSS, VmHWM); 0 if the process is gone.
std::uint64_t ProcStatusKb(pid_t pid, const std::string& field);

/// The local UDP ports of every socket process `pid` owns (from /proc/PID/fd and /proc/net/udp).
std::vector<unsigned> UdpPortsOf(pid_t pid);

/// The twin's status once `condition` holds for it (queries every 10 ms, errors are retried).
/// @throws std::runtime_error naming `what` and the last status seen on timeout.
msg::MissionStatus WaitForStatus(dds::QueryClient& client,
                                 const std::function<bool(const msg::MissionStatus&)>& condition,
                                 std::chrono::milliseconds timeout, const std::string& what);

/// The twin's status once its sample counts (accepted, duplicate, gaps) have not moved for `quiet`:
/// the wait for "everything that will arrive has arrived" when what will arrive is not known.
/// @throws std::runtime_error as WaitForStatus when they keep moving past `timeout`.
msg::MissionStatus WaitForSettledStatus(dds::QueryClient& client, std::chrono::milliseconds quiet,
                                        std::chrono::milliseconds timeout, const std::string& what);

/// The same for a long wait under loss: after `silence` without a reply, `client` is replaced by
/// a fresh client on `participant`. A long-lived client once went unanswered for 300 s while the
/// twin ran on (RELIABILITY.md, "What was found" 3); the timeout's message counts the fresh
/// clients that were tried, so it tells a stalled twin (every client silent) from one silent
/// client, and each replacement is printed to stderr.
/// @throws std::runtime_error as WaitForStatus.
msg::MissionStatus WaitForStatus(dds::Participant& participant, std::unique_ptr<dds::QueryClient>& client,
                                 const std::function<bool(const msg::MissionStatus&)>& condition,
                                 std::chrono::milliseconds timeout, std::chrono::milliseconds silence,
                                 const std::string& what);


/// Whole file as bytes ("" if missing).
std::string ReadFileBytes(const std::string& path);

}  // namespace swarmtwin::test
